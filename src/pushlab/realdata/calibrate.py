"""Calibrate a simulator's friction settings to real pushes of one surface (`pushlab calibrate`).

The engine (`mujoco`: the MuJoCo world, `pybullet`: the same object, support and tip in PyBullet; see
`pushlab.realdata.evaluate.ENGINES`) replays a seeded sample of TRAIN_SAMPLE pushes of each shape's
training half (`evaluate.split`, the same seeded halves as `evaluate --fit`), at one speed, all shapes
of the surface together. Its pusher friction mu_p (tip on the object's side) and support friction mu_s
(object on the surface) are searched by coordinates, minimising mean position error (mm) plus mean
angle error (deg): mu_p over MU_P_GRID at the default mu_s, then mu_s over MU_S_GRID at the best mu_p,
starting from the defaults (the files' mu_p, MU_S_STEEL_ABS); a setting replaces the best so far only
if it gains more than SIGNIFICANCE paired standard errors on the same training pushes (on a small
sample a lucky setting otherwise wins: with 3 pushes a shape the chosen one was worse held out).
One material for the surface (not per shape): the world's settings, not an object's.

Before and after are measured on the held-out half: the engine sample (`evaluate.mujoco_sample`, the
pushes `evaluate --fit --model ENGINE --mujoco-sample N` replays) of each shape's test half, beside the
exact limit surface of uniform pressure (physics defaults) on the same pushes.

The material file (`write_calibrated`) is a `pushlab.world.materials.read_material` file: the steel
objects' areal density as a mass of the world's default box footprint, mu_s, mu_p, support grid, and the
record (engine, surface, speed, the search, before/after). `World(material=FILE)` and every command
taking `--material` read it; `evaluate --material FILE` replays its engine with it.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from pushlab.errors import PushlabError
from pushlab.realdata.evaluate import (
    ENGINES,
    EXACT_MODEL,
    MIT_TIP_RADIUS,
    engine_replay,
    errors,
    mujoco_sample,
    predict,
    prepare,
    replay_model,
    split,
)
from pushlab.realdata.mit_replay import MU_S_STEEL_ABS, STEEL_DENSITY, STEEL_THICKNESS
from pushlab.world.materials import Material, read_material

MU_P_GRID = (0.1, 0.15, 0.2, 0.25, 0.35)
MU_S_GRID = (0.15, 0.25, 0.4)
TRAIN_SAMPLE = 8  # training pushes per shape simulated for each setting
TEST_SAMPLE = 10  # held-out pushes per shape for before/after
SIGNIFICANCE = 2.0  # paired standard errors a setting must gain over the best so far to replace it


def _groups(data_dir, speed: int):
    from pushlab.realdata import load_eval_dir
    from pushlab.shapes import read_shapes

    root = Path(data_dir)
    shapes_path = root / "shapes.json" if (root / "shapes.json").is_file() else root.parent / "shapes.json"
    outlines = read_shapes(shapes_path)
    groups = [g for g in load_eval_dir(root) if int(g.vel) == int(speed)]
    if not groups:
        raise PushlabError(f"no push group at {speed} mm/s in {root}")
    surfaces = sorted({g.surface for g in groups})
    if len(surfaces) != 1:
        raise PushlabError(f"calibrate fits one surface at a time: {root} holds {', '.join(surfaces)}")
    for g in groups:
        if g.shape not in outlines:
            raise PushlabError(f"shape {g.shape!r} of the eval files is not in {shapes_path}")
    return groups, outlines


def _per_push(engine: str, items, mu_p: float, mu_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Per-push position (mm) and angle (deg) errors of the engine over items [(replay, outline, index)]."""
    run = engine_replay(engine)
    pos, ang = [], []
    for rep, outline, idx in items:
        g = rep.group
        pred = run(outline, g.init_pose[idx], rep.starts[idx], rep.directions[idx], rep.distances[idx],
                   g.vel / 1000.0, mu_p, MIT_TIP_RADIUS, mu_s=mu_s)
        p, a = errors(pred, g.final_pose[idx])
        pos.append(p)
        ang.append(a)
    return np.concatenate(pos), np.concatenate(ang)


def _score(engine: str, items, mu_p: float, mu_s: float) -> tuple[float, float]:
    """Mean position (mm) and angle (deg) error of the engine over items [(replay, outline, index)]."""
    pos, ang = _per_push(engine, items, mu_p, mu_s)
    return float(pos.mean()), float(ang.mean())


def better(challenger: np.ndarray, incumbent: np.ndarray) -> bool:
    """Whether per-push objectives `challenger` beat `incumbent` on the same pushes by more than SIGNIFICANCE
    paired standard errors of the mean difference (a noisy small sample keeps the incumbent)."""
    d = np.asarray(incumbent, float) - np.asarray(challenger, float)
    if len(d) < 2:
        return bool(d.mean() > 0)
    return bool(d.mean() > SIGNIFICANCE * d.std(ddof=1) / np.sqrt(len(d)))


def calibrate(data_dir, engine: str, speed: int = 10, seed: int = 0, train_sample: int = TRAIN_SAMPLE,
              test_sample: int = TEST_SAMPLE, log=None) -> dict:
    """The calibration record (see the module docstring): {"engine", "surface", "speed", "mu_p", "mu_s",
    "search": [{"mu_p", "mu_s", "pos_mm", "angle_deg"}...], "train_pushes", "test_pushes", "before",
    "after", "exact"} with before/after/exact {"pos_mm", "angle_deg"} on the held-out sample.
    `log`: optional callable taking one line of progress."""
    if engine not in ENGINES:
        raise PushlabError(f"unknown engine {engine!r}: allowed {', '.join(ENGINES)}")
    for name, n in (("train sample", train_sample), ("test sample", test_sample)):
        if int(n) != n or n < 1:
            raise PushlabError(f"the {name} must be a whole number of pushes >= 1 per shape, got {n}")
    groups, outlines = _groups(data_dir, speed)
    train_items, test_items = [], []
    for g in groups:
        rep = prepare(g, outlines[g.shape])
        key = f"{g.surface}/{g.shape}/{g.vel}"
        train, test = split(len(g), seed, key)
        train_items.append((rep, outlines[g.shape], train[mujoco_sample(len(train), int(train_sample), seed + 1, key)]))
        test_items.append((rep, outlines[g.shape], test[mujoco_sample(len(test), int(test_sample), seed, key)]))
    search: dict[tuple, dict] = {}
    per_push: dict[tuple, np.ndarray] = {}

    def tried(mu_p, mu_s):
        if (mu_p, mu_s) not in search:
            pos, ang = _per_push(engine, train_items, mu_p, mu_s)
            per_push[(mu_p, mu_s)] = pos + ang
            search[(mu_p, mu_s)] = {"mu_p": float(mu_p), "mu_s": float(mu_s), "pos_mm": float(pos.mean()),
                                    "angle_deg": float(ang.mean())}
            if log is not None:
                log(f"{engine} mu_p {mu_p:.2f} mu_s {mu_s:.2f}: train {pos.mean():.2f} mm / {ang.mean():.2f} deg")
        return per_push[(mu_p, mu_s)]

    default_mu_p = float(groups[0].mu)
    best = (default_mu_p, MU_S_STEEL_ABS)
    for m in MU_P_GRID:
        if better(tried(m, best[1]), tried(*best)):
            best = (m, best[1])
    for m in MU_S_GRID:  # then the support friction at the best pusher friction
        if better(tried(best[0], m), tried(*best)):
            best = (best[0], m)
    best_p, best_s = best
    before = _score(engine, test_items, default_mu_p, MU_S_STEEL_ABS)
    after = before if best == (default_mu_p, MU_S_STEEL_ABS) else _score(engine, test_items, best_p, best_s)
    exact = replay_model(EXACT_MODEL)
    pos, ang = zip(*(errors(predict(exact, rep, {}, idx), rep.group.final_pose[idx]) for rep, _, idx in test_items),
                   strict=True)
    pair = lambda t: {"pos_mm": float(t[0]), "angle_deg": float(t[1])}  # noqa: E731
    return {"engine": engine, "surface": groups[0].surface, "speed": int(speed), "mu_p": float(best_p),
            "mu_s": float(best_s), "default_mu_p": default_mu_p, "default_mu_s": MU_S_STEEL_ABS,
            "search": list(search.values()),
            "train_pushes": int(sum(len(i) for *_, i in train_items)),
            "test_pushes": int(sum(len(i) for *_, i in test_items)), "shapes": [g.shape for g in groups],
            "before": pair(before), "after": pair(after),
            "exact": pair((np.mean(np.concatenate(pos)), np.mean(np.concatenate(ang))))}


def write_calibrated(record: dict, path) -> None:
    """Write the material file of a calibration record (see the module docstring)."""
    from pushlab.world.scene import DEFAULT_BOX_SIZE

    mass = STEEL_DENSITY * STEEL_THICKNESS * DEFAULT_BOX_SIZE[0] * DEFAULT_BOX_SIZE[1]
    data = {"name": f"steel-on-{record['surface']}-{record['engine']}", "mass": mass, "mu_s": record["mu_s"],
            "mu_p": record["mu_p"], "support": "grid", "calibration": record}
    Path(path).write_text(json.dumps(data, indent=1) + "\n")


def read_calibrated(path) -> tuple[str, Material]:
    """(engine, material) of a material file `write_calibrated` wrote; PushlabError if it names no engine."""
    material = read_material(path)
    engine = json.loads(Path(path).read_text()).get("calibration", {}).get("engine")
    if engine not in ENGINES:
        raise PushlabError(f"material file {path} names no engine of {', '.join(ENGINES)} (write it with "
                           "pushlab calibrate)")
    return engine, material


def format_calibration(record: dict) -> str:
    """Readable lines: the chosen settings and before/after on the held-out pushes beside the exact surface."""
    r = record
    lines = [f"calibrate {r['engine']} on {r['surface']} at {r['speed']} mm/s: {r['train_pushes']} training pushes "
             f"({len(r['shapes'])} shapes), {len(r['search'])} settings tried"]
    for s in r["search"]:
        lines.append(f"  mu_p {s['mu_p']:.2f} mu_s {s['mu_s']:.2f}: {s['pos_mm']:.2f} mm / {s['angle_deg']:.2f} deg")
    lines.append(f"chosen mu_p {r['mu_p']:.2f}, mu_s {r['mu_s']:.2f} (defaults {r['default_mu_p']:.2f}, "
                 f"{r['default_mu_s']:.2f})")
    lines.append(f"held-out {r['test_pushes']} pushes: before {r['before']['pos_mm']:.2f} / "
                 f"{r['before']['angle_deg']:.2f}, after {r['after']['pos_mm']:.2f} / {r['after']['angle_deg']:.2f}, "
                 f"exact limit surface {r['exact']['pos_mm']:.2f} / {r['exact']['angle_deg']:.2f} (mm / deg)")
    return "\n".join(lines)
