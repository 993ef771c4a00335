"""The campaign of thesis Chapter 4: its configuration, its grid of cells, and each trial's seed.

A *cell* is one combination of the grid (material x method x cost x centre-of-
friction offset x calibration offset x push-distance set); the baseline (4.1.4)
is one cell per material and offsets, with no cost and no push distance. The
planning model and the estimator are campaign-wide and hashed into every cell.
A trial is (cell, trial index); its seed is `SeedSequence([seed, world code,
trial index])`, the world code a stable hash of what the world is made of
(material and the two offsets) only, not of the method, cost, push distances,
model or estimator: common random numbers, so every row of a comparison sees the
same start poses and the same world noise, and filtering the grid never changes
any other cell's numbers. Worker and cluster settings are not part of the
configuration and never enter a hash.

Shapes and goals: `--shape` is a grid dimension (repeated, one cell per value; a
name is resolved to its outline here, so the workers need no shapes file); the goal
is campaign-wide, a `--task` preset (thesis: (0.20, 0, 0), turn: (0.10, 0.10, 90
deg)) or `--goal X,Y,THETA_DEG`, anywhere in the scanner's workspace (WORKSPACE).
The default shape and goal are left out of a cell's hash and seed, so Chapter 4's
cells keep theirs.

Push distances (5.2.2): `--push-distances 0.02,0.04,0.08` is a grid dimension,
one cell per comma-separated item, so the report can compare lengths and
success by push distance; an item may itself be a `+`-joined candidate list
(`0.04,0.02+0.04+0.08`), in which case the planner chooses among those
distances each push (the "more freedom" 5.2.2 speaks of).
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict, dataclass

import numpy as np

from pushlab.errors import PushlabError
from pushlab.estimation import ESTIMATORS
from pushlab.geometry import Polygon, Pose
from pushlab.models import MODEL_NAMES
from pushlab.obstacles import Layout, check_layout
from pushlab.planning.planner import LOOKAHEADS
from pushlab.push import check_calibration_offset
from pushlab.shapes import parse_shape

MATERIALS = ("paper", "acrylic", "cotton", "rubber")
METHODS = ("sampling", "mean", "belief", "baseline", "mpc")  # mpc: the continuous controller (pushlab.control.mpc)
CONTROLLERS = ("stop-and-look", "mpc", "both")  # campaign --controller: which loops run the methods
DEFAULT_METHODS = ("sampling", "mean", "baseline")  # Chapter 4's protocol
COSTS = ("distance", "safety")
PUSHERS = ("tip", "panda")
WORLDS = ("mujoco", "model")
PERCEPTIONS = ("laser", "perfect")
PLANNING_MODELS = MODEL_NAMES
# The model the belief filter works best with (the planner's and the filter's motion model when
# `--estimator filter` is given without `--model`); the thesis loop keeps the thesis model.
FILTER_DEFAULT_MODEL = "limit-surface"
DEFAULT_PUSH_DISTANCES = ((0.04,),)  # 4.1.3: one fixed 4 cm push
DEFAULT_SHAPE = "box:0.10x0.15"  # the thesis's box (DESIGN.md)
TASKS = {"thesis": (0.20, 0.0, 0.0), "turn": (0.10, 0.10, math.radians(90.0))}  # goals (m, m, rad)
START_HALF_RANGE = (0.01, 0.02)  # m: 4.1.1, x within +-1 cm and y within +-2 cm of the origin
GOAL_TEXT = "0.20,0,0"
# Goals the scanner sees the whole object at (m, world frame): x in [-0.05, 0.30], |y| <= 0.20.
WORKSPACE = ((-0.05, 0.30), 0.20)
WORKSPACE_TEXT = "goals within x in [-0.05, 0.30] m and |y| <= 0.20 m, where the scanner sees the whole object"


@dataclass(frozen=True)
class Cell:
    """One cell of the grid plus the campaign-wide settings a trial needs (all hashed).

    cof_offset: true centre of friction offset in the box frame (m); push_distances: the
    planner's candidate push distances (m), empty for the baseline; samples: parameter
    samples per candidate for the sampling method.
    """

    material: str
    method: str
    cost: str | None
    cof_offset: tuple[float, float] = (0.0, 0.0)
    push_distances: tuple[float, ...] = (0.04,)
    pusher: str = "tip"
    world: str = "mujoco"
    perception: str = "laser"
    samples: int = 100
    max_pushes: int = 15
    seed: int = 0
    calibration_offset: tuple[float, float] = (0.0, 0.0)
    model: str = "thesis"
    estimator: str = "none"
    shape: str = DEFAULT_SHAPE
    outline: tuple[tuple[float, float], ...] = ()  # the shape's vertices (object frame, m); () for the default
    goal: tuple[float, float, float] = TASKS["thesis"]
    lookahead: str = "greedy"  # the planner's look-ahead (pushlab.planning.planner.LOOKAHEADS)
    prior_centre: tuple[tuple[str, float], ...] = ()  # a fitted object's (name, value): the prior's centres
    scene: str = ""  # the obstacles, a scene file's JSON (pushlab.obstacles); "" for the empty table
    start_range: tuple[float, float] = START_HALF_RANGE  # m: the start's half ranges in x and y (4.1.1)

    def layout(self) -> Layout:
        """The obstacles on the table (an empty layout for the empty table)."""
        return Layout.from_dict(json.loads(self.scene)) if self.scene else Layout()

    def grid_values(self) -> dict:
        """The values that name the cell within a campaign (no seed, no campaign-wide settings)."""
        return {"material": self.material, "method": self.method, "cost": self.cost,
                "cof_offset": list(self.cof_offset), "calibration_offset": list(self.calibration_offset),
                "push_distances": list(self.push_distances), **self._shape_values()}

    def world_values(self) -> dict:
        """What the trial's world is made of: the part of the grid values that seeds a trial."""
        return {"material": self.material, "cof_offset": list(self.cof_offset),
                "calibration_offset": list(self.calibration_offset), **self._shape_values()}

    def _shape_values(self) -> dict:
        out = {} if self.shape == DEFAULT_SHAPE else {"shape": self.shape}
        if self.scene:  # the obstacles are part of the world; the empty table keeps Chapter 4's seeds
            out.update(scene=self.scene, start_range=list(self.start_range))
        return out

    def polygon(self) -> Polygon:
        """The object's outline (object frame, m)."""
        return parse_shape(DEFAULT_SHAPE) if not self.outline else Polygon(self.outline, name=self.shape)

    def to_dict(self) -> dict:
        d = asdict(self)
        for name in ("cof_offset", "calibration_offset", "push_distances", "goal", "start_range"):
            d[name] = list(getattr(self, name))
        d["outline"] = [list(v) for v in self.outline]
        # The default shape and goal stay out of the dict, so Chapter 4's cells keep their hashes.
        d["prior_centre"] = [list(v) for v in self.prior_centre]
        for name, default in (("shape", DEFAULT_SHAPE), ("outline", []), ("goal", list(TASKS["thesis"])),
                              ("lookahead", "greedy"), ("prior_centre", []), ("scene", ""),
                              ("start_range", list(START_HALF_RANGE))):
            if d[name] == default:
                del d[name]
        return d

    @classmethod
    def from_dict(cls, d: dict) -> Cell:
        d = dict(d)
        for name in ("cof_offset", "calibration_offset", "push_distances", "goal", "start_range"):
            if name in d:
                d[name] = tuple(float(v) for v in d[name])
        if "outline" in d:
            d["outline"] = tuple(tuple(float(c) for c in v) for v in d["outline"])
        if "prior_centre" in d:
            d["prior_centre"] = tuple((str(k), float(v)) for k, v in d["prior_centre"])
        return cls(**d)

    @property
    def hash(self) -> str:
        """The configuration hash: sha256 (hex, 16 chars) of every field, seed included."""
        return hashlib.sha256(json.dumps(self.to_dict(), sort_keys=True).encode()).hexdigest()[:16]

    @property
    def world_code(self) -> int:
        """A stable 32-bit code of the world values, the cell's part of every trial seed."""
        digest = hashlib.sha256(json.dumps(self.world_values(), sort_keys=True).encode()).digest()
        return int.from_bytes(digest[:4], "little")

    def label(self) -> str:
        parts = [self.material, self.method]
        if self.cost:
            parts.append(self.cost)
        if self.cof_offset != (0.0, 0.0):
            parts.append(f"cof{self.cof_offset[0]:+.3f},{self.cof_offset[1]:+.3f}")
        if self.calibration_offset != (0.0, 0.0):
            parts.append(f"cal{self.calibration_offset[0]:+.3f},{self.calibration_offset[1]:+.3f}")
        if self.push_distances and self.push_distances != (0.04,):
            parts.append("d" + "+".join(f"{d:g}" for d in self.push_distances))
        if self.shape != DEFAULT_SHAPE:
            parts.append(self.shape)
        return "/".join(parts)

    def trial_seed(self, index: int) -> np.random.SeedSequence:
        """The seed of trial `index` of this cell: SeedSequence([seed, world code, index])."""
        return np.random.SeedSequence([self.seed, self.world_code, int(index)])


@dataclass(frozen=True)
class CampaignConfig:
    """The whole campaign; `trials` is per cell (thesis: 152 physics-based and 40 baseline)."""

    materials: tuple[str, ...] = MATERIALS
    methods: tuple[str, ...] = DEFAULT_METHODS
    costs: tuple[str, ...] = COSTS
    trials: int = 10
    seed: int = 0
    pusher: str = "tip"
    cof_offsets: tuple[tuple[float, float], ...] = ((0.0, 0.0),)
    push_distance_sets: tuple[tuple[float, ...], ...] = DEFAULT_PUSH_DISTANCES
    world: str = "mujoco"
    perception: str = "laser"
    samples: int = 100
    max_pushes: int = 15
    calibration_offsets: tuple[tuple[float, float], ...] = ((0.0, 0.0),)
    model: str = "thesis"
    estimator: str = "none"
    # (shape text, its vertices (object frame, m)), one cell each; () vertices for the default box
    shapes: tuple[tuple[str, tuple[tuple[float, float], ...]], ...] = ((DEFAULT_SHAPE, ()),)
    goal: tuple[float, float, float] = TASKS["thesis"]
    lookahead: str = "greedy"
    prior_centre: tuple[tuple[str, float], ...] = ()
    scene: str = ""  # the obstacles (a scene file's JSON), "" for none
    start_range: tuple[float, float] = START_HALF_RANGE

    def __post_init__(self):
        _check_names("material", self.materials, MATERIALS)
        _check_names("method", self.methods, METHODS)
        _check_names("cost", self.costs, COSTS)
        _check_names("pusher", (self.pusher,), PUSHERS)
        _check_names("world", (self.world,), WORLDS)
        _check_names("perception", (self.perception,), PERCEPTIONS)
        _check_names("model", (self.model,), PLANNING_MODELS)
        _check_names("estimator", (self.estimator,), ESTIMATORS)
        if "mpc" in self.methods and (self.scene or self.pusher != "tip"):
            raise PushlabError("the continuous controller (--controller mpc) drives the tip on the empty table: "
                               "no --scene, obstacle task or --pusher panda with it")
        if "belief" in self.methods and self.estimator != "filter":
            raise PushlabError("method 'belief' plans on the posterior: it needs --estimator filter")
        for off in self.calibration_offsets:
            check_calibration_offset(off)
        if self.trials < 1:
            raise PushlabError(f"--trials must be at least 1, got {self.trials}")
        if self.samples < 1 or self.max_pushes < 1:
            raise PushlabError("samples and max pushes must be at least 1")
        for off in self.cof_offsets:
            if any(abs(v) > 0.05 for v in off):
                raise PushlabError(f"--cof-offset {off} is outside the box: allowed |dx|, |dy| <= 0.05 m")
        for ds in self.push_distance_sets:
            if not ds or any(not (0.0 < d <= 0.3) for d in ds):
                raise PushlabError(f"push distances must be in (0, 0.3] m, got {list(ds)}")
        check_goal(self.goal)
        _check_names("look-ahead", (self.lookahead,), LOOKAHEADS)
        if self.scene:
            layout = Layout.from_dict(json.loads(self.scene))
            for _text, outline in self.shapes:
                shape = Polygon(outline) if outline else parse_shape(DEFAULT_SHAPE)
                check_layout(layout, shape, (0.0, 0.0, 0.0), self.start_range, self.goal)

    def cells(self) -> list[Cell]:
        """Every cell of the grid, shape by shape: physics-based cells first, then the baseline, then the
        continuous controller's (the same world codes as the others': the same starts)."""
        common = {"pusher": self.pusher, "world": self.world, "perception": self.perception,
                  "samples": self.samples, "max_pushes": self.max_pushes, "seed": self.seed,
                  "model": self.model, "estimator": self.estimator, "goal": tuple(self.goal),
                  "lookahead": self.lookahead, "prior_centre": tuple(self.prior_centre), "scene": self.scene,
                  "start_range": tuple(self.start_range)}
        out = []
        for shape, outline in self.shapes:
            out += self._cells_of_shape({**common, "shape": shape, "outline": tuple(outline)})
        return out

    def _cells_of_shape(self, common: dict) -> list[Cell]:
        out = []
        for cal in self.calibration_offsets:
            for off in self.cof_offsets:
                for material in self.materials:
                    for method in self.methods:
                        if method in ("baseline", "mpc"):
                            continue
                        for cost in self.costs:
                            for ds in self.push_distance_sets:
                                out.append(Cell(material, method, cost, off, ds, calibration_offset=cal, **common))
        for method in ("baseline", "mpc"):  # no cost or push distances: one cell a material
            if method in self.methods:
                for cal in self.calibration_offsets:
                    for off in self.cof_offsets:
                        for material in self.materials:
                            out.append(Cell(material, method, None, off, (), calibration_offset=cal, **common))
        return out

    def trials_list(self) -> list[tuple[Cell, int]]:
        """Every (cell, trial index), interleaved over cells so partial results span the grid."""
        cells = self.cells()
        return [(c, i) for i in range(self.trials) for c in cells]


def resolve_shape(text: str, shapes_file=None) -> tuple[str, tuple[tuple[float, float], ...]]:
    """A --shape value and its vertices (object frame, m; () for the default box), checked now."""
    polygon = parse_shape(text, shapes_file)
    return text, (() if text == DEFAULT_SHAPE else tuple((float(x), float(y)) for x, y in polygon.vertices))


def check_goal(goal) -> None:
    """Refuse a goal (x, y m, theta rad) outside the scanner's workspace (WORKSPACE)."""
    (x_lo, x_hi), y_max = WORKSPACE
    x, y, theta = (float(v) for v in goal)
    if not (x_lo <= x <= x_hi and abs(y) <= y_max and math.isfinite(theta)):
        raise PushlabError(f"goal ({x:g}, {y:g}) m is outside the workspace: {WORKSPACE_TEXT}")


def parse_goal(text: str) -> Pose:
    """`X,Y,THETA_DEG` (m, m, degrees; world frame) as a Pose, checked against the workspace."""
    parts = text.split(",")
    if len(parts) != 3:
        raise PushlabError(f"malformed --goal {text!r}: expected X,Y,THETA_DEG (m, m, degrees)")
    x, y, theta = (parse_float(v, "--goal") for v in parts)
    goal = Pose(x, y, math.radians(theta))
    check_goal(goal.as_array())
    return goal


def planning_model(model: str | None, estimator: str) -> str:
    """The planning model: as given, else the thesis's model, or the filter's best with the filter."""
    if model is not None:
        return model
    return FILTER_DEFAULT_MODEL if estimator == "filter" else "thesis"


def _check_names(what: str, given, allowed) -> None:
    if not given:
        raise PushlabError(f"no {what} given: allowed {', '.join(allowed)}")
    for name in given:
        if name not in allowed:
            raise PushlabError(f"unknown {what} {name!r}: allowed {', '.join(allowed)}")


def parse_names(text: str, what: str, allowed) -> tuple[str, ...]:
    """A comma-separated list of names, each checked against `allowed`; duplicates dropped, an empty item
    (`a,,b`, a trailing comma) refused."""
    items = [s.strip() for s in text.split(",")]
    if not all(items):
        raise PushlabError(f"{what} list {text!r} has an empty item: allowed {', '.join(allowed)}, comma-separated")
    names = tuple(dict.fromkeys(items))
    _check_names(what, names, allowed)
    return names


def parse_float(text: str, what: str) -> float:
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise PushlabError(f"malformed number {text!r} in {what}") from None
    if not math.isfinite(value):
        raise PushlabError(f"{what} must be finite, got {text!r}")
    return value


def parse_cof_offset(text: str, flag: str = "--cof-offset") -> tuple[float, float]:
    """`DX,DY` in m, for example `0.005,0` (`flag` names the option in messages)."""
    parts = text.split(",")
    if len(parts) != 2:
        raise PushlabError(f"malformed {flag} {text!r}: expected DX,DY in m")
    return (parse_float(parts[0], flag), parse_float(parts[1], flag))


def parse_push_distances(text: str) -> tuple[tuple[float, ...], ...]:
    """`0.02,0.04,0.08` (one cell each) or with `+`-joined candidate lists, `0.04,0.02+0.08` (m)."""
    sets = []
    for item in text.split(","):
        if not item.strip():
            raise PushlabError(f"malformed --push-distances {text!r}: empty item")
        sets.append(tuple(parse_float(d, "--push-distances") for d in item.split("+")))
    return tuple(dict.fromkeys(sets))
