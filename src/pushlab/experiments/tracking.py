"""One continuous-pushing run, assembled from its configuration: world, sensor, edge, reference, controller.

The world is the MuJoCo world of the material (its truth as in the campaign: the material's friction and mass,
the support's pressure) with a velocity-stream tip, or (`world="model"`) the limit-surface model world with the
campaign's ModelWorld truth (`pushlab.experiments.worlds.world_truth`). The controller knows only the prior's
mean (`ParamPrior.for_shape`): the centre of friction at the area centroid, mu_p 0.6, c from uniform pressure;
the MPC runs with the online torque-ratio estimator (`pushlab.control.ratio_estimator`) unless `estimate` is
off. The start pose is the origin, or for a goal path the thesis's start distribution (4.1.1) from the seed.
The edge pushed first is the one whose reference is shortest among the edges facing the centre of friction that can
follow the path (for line, circle and eight: the edge whose inward normal is the object's +x when there is one) and
keep the object on the world's table all along it; the MPC's goal path may later switch to another of those edges
(`switch`, `pushlab.control.continuous`).

Perception: `perfect` (the truth, no latency), `mocap` (the truth plus the camera's measured noise, 30 Hz, one
frame late), `camera` (the overhead camera rendered and its tag detected, 30 Hz, one frame late) or `laser`
(one sweep a second, its fit released a second later).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from pushlab.control.contact_curves import MIN_EDGE
from pushlab.control.continuous import OpenLoop, Shove, TrackRecord, run_tracking, summary
from pushlab.control.mpc import MPC, MPCConfig
from pushlab.control.pusher_slider import PusherSlider
from pushlab.control.ratio_estimator import RatioEstimator
from pushlab.control.references import Reference, make_reference, parse_path
from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, Pose
from pushlab.params import ParamPrior, PhysicalParams

PERCEPTIONS = ("laser", "camera", "mocap", "perfect")
CONTROLLERS = ("mpc", "open-loop")
PUSHERS = ("tip", "panda")


@dataclass(frozen=True)
class TrackConfig:
    """A run: path text, speed (m/s), shape text, material, perception, controller, seed, world ("mujoco" or
    "model"), estimate (the torque-ratio estimator on), shove (time s, dx m, dy m, dtheta rad) or None, switch (the
    MPC's goal path may switch to another edge), pusher ("tip": the kinematic `StreamTip`; "panda": the arm
    following the same stream, `pushlab.world.arm.stream_arm.StreamPanda`, MuJoCo world only)."""

    path: str
    speed: float = 0.05
    shape: str = "box:0.10x0.15"
    material: str = "paper"
    perception: str = "mocap"
    controller: str = "mpc"
    seed: int = 0
    world: str = "mujoco"
    estimate: bool = True
    shove: tuple[float, float, float, float] | None = None
    switch: bool = True
    pusher: str = "tip"

    def check(self) -> None:
        """Refuse (PushlabError, naming the value) a bad configuration before any work: a path no edge of the
        shape can follow included."""
        parse_path(self.path)
        if self.perception not in PERCEPTIONS:
            raise PushlabError(f"--perception {self.perception!r}: allowed {', '.join(PERCEPTIONS)}")
        if self.controller not in CONTROLLERS:
            raise PushlabError(f"--controller {self.controller!r}: allowed {', '.join(CONTROLLERS)}")
        if self.world not in ("mujoco", "model"):
            raise PushlabError(f"world {self.world!r}: allowed mujoco, model")
        if self.pusher not in PUSHERS:
            raise PushlabError(f"--pusher {self.pusher!r}: allowed {', '.join(PUSHERS)}")
        if self.world == "model" and self.pusher == "panda":
            raise PushlabError("--pusher panda needs the MuJoCo world (the model world has only the tip)")
        if self.world == "model" and self.perception in ("camera", "laser"):
            raise PushlabError(f"--perception {self.perception} needs the MuJoCo world")
        if not (isinstance(self.seed, int) and self.seed >= 0):
            raise PushlabError(f"--seed must be an integer >= 0, got {self.seed}")
        if not (math.isfinite(self.speed) and 0.0 < self.speed <= 0.2):
            raise PushlabError(f"--speed must be in (0, 0.2] m/s, got {self.speed}")
        from pushlab.shapes import parse_shape

        shape = parse_shape(self.shape)
        choose_edge(shape, ParamPrior.for_shape(shape).mean(), self.path, _start(self), self.speed,
                    table_of(self.world))


def table_of(world: str) -> tuple[float, float, float, float] | None:
    """The table top (x min, x max, y min, y max; world m) that paths in `world` ("mujoco" or "model") must keep
    the object on: the MuJoCo world's, as its `table`; None for the model world, which has no edge."""
    if world != "mujoco":
        return None
    from pushlab.world.scene import TABLE_TOP  # imported late: MuJoCo is only needed here

    return TABLE_TOP


def choose_edge(shape: Polygon, mean: PhysicalParams, path: str, start: Pose, speed: float,
                table: tuple[float, float, float, float] | None = None) -> tuple[PusherSlider, Reference]:
    """The pushed edge and its reference (module docstring), among those whose path keeps the object on `table`
    (x min, x max, y min, y max; world m; `Reference.within`) when one is given."""
    kind, values = parse_path(path)
    faces = PusherSlider.facing_edges(shape, mean)
    if not faces:
        raise PushlabError("this outline has no face one contact can steer it by: no straight edge of at least "
                           f"{MIN_EDGE * 100:g} cm facing its centre of friction, and no curved face whose normal "
                           "turns past it (a near-round outline: every normal passes close to the centre)")
    options, off_table = [], False
    for slider in faces:
        try:
            ref = make_reference(path, slider, start, speed)
        except PushlabError:
            continue
        if not ref.within(shape, table):
            off_table = True
            continue
        along_x = float(slider.n @ [1.0, 0.0])
        options.append(((ref.length if kind == "goal" else -along_x, -slider.s_range[1] + slider.s_range[0]),
                        slider, ref))
    if not options and off_table:
        x0, x1, y0, y1 = table
        raise PushlabError(f"no edge of this outline can follow {path!r} on the table (x {x0:.2f} to {x1:.2f} m, "
                           f"y {y0:.2f} to {y1:.2f} m): its path takes the object over the edge")
    if not options:
        raise PushlabError(f"no edge of this outline can follow {path!r}")
    _, slider, ref = min(options, key=lambda o: o[0])
    return slider, ref


def _start(config: TrackConfig) -> Pose:
    if parse_path(config.path)[0] != "goal":
        return Pose(0.0, 0.0, 0.0)
    rng = np.random.default_rng(np.random.SeedSequence([config.seed, 4011]))  # 4.1.1: x +-1 cm, y +-2 cm
    return Pose(float(rng.uniform(-0.01, 0.01)), float(rng.uniform(-0.02, 0.02)), 0.0)


def _world_and_sensor(config: TrackConfig, shape: Polygon, start: Pose, rng: np.random.Generator):
    from pushlab.perception.stream_sensors import MocapSensor, PerfectSensor, camera_noise

    if config.world == "model":
        from pushlab.experiments.config import Cell
        from pushlab.experiments.worlds import true_params
        from pushlab.world.stream import ContinuousModelWorld

        truth = true_params(Cell(material=config.material, method="mean", cost="distance", shape=config.shape,
                                 outline=tuple(map(tuple, shape.vertices)), world="model"))
        world = ContinuousModelWorld(shape, start, truth)
    else:
        from pushlab.world import World
        from pushlab.world.stream import ContinuousWorld, StreamTip
        from pushlab.world.tag_marker import add_camera_and_tag

        if config.pusher == "panda":
            from pushlab.world.arm.stream_arm import StreamPanda

            pusher = StreamPanda(seed=config.seed)
        else:
            pusher = StreamTip()
        world = ContinuousWorld(World(material=config.material, seed=config.seed, start_pose=start,
                                      perception="perfect", actuation_noise=False, pusher=pusher, shape=shape,
                                      decorate=add_camera_and_tag if config.perception == "camera" else None))
    if config.perception == "perfect":
        return world, PerfectSensor()
    if config.perception == "mocap":
        return world, MocapSensor(rng, camera_noise(shape))
    if config.perception == "camera":
        from pushlab.perception.camera import CameraSensor, OverheadCamera
        from pushlab.world.tag_marker import tag_top

        return world, CameraSensor(OverheadCamera(world.sim.model, shape, tag_top(world.world.config)))
    from pushlab.perception.stream_sensors import LaserSensor

    inner = world.world
    return world, LaserSensor(inner.scanner, inner.tracker, rng, start)


def run(config: TrackConfig, mpc_config: MPCConfig | None = None) -> tuple[TrackRecord, dict, Reference]:
    """Run `config`; returns the record, its summary (`pushlab.control.continuous.summary`) and the reference."""
    from pushlab.shapes import parse_shape

    config.check()
    shape = parse_shape(config.shape)
    start = _start(config)
    rng = np.random.default_rng(np.random.SeedSequence([config.seed, 19]))
    world, sensor = _world_and_sensor(config, shape, start, rng)
    shove = None if config.shove is None else Shove(*config.shove)
    record, out, reference, slider = track(world, sensor, shape, start, config.path, config.speed, config.controller,
                                           config.estimate, shove, mpc_config, config.switch)
    out.update(config=asdict(config), edge=slider.edge, shove_recovery_s=shove_recovery(record, shove))
    if config.pusher == "panda":
        out.update(arm_summary(world.tip))
    return record, out, reference


def arm_summary(arm) -> dict:
    """The streaming arm's figures (a `StreamPanda` after a run): the push point's lag behind its commanded target
    (median and max over every streamed physics step, mm) and its unwanted-contact faults (one-line texts)."""
    lag = np.asarray(arm.lag) * 1000.0
    return {"arm_lag_median_mm": float(np.median(lag)) if len(lag) else None,
            "arm_lag_max_mm": float(np.max(lag)) if len(lag) else None,
            "arm_faults": list(arm.faults)}


def track(world, sensor, shape: Polygon, start: Pose, path: str, speed: float, controller: str = "mpc",
          estimate: bool = True, shove: Shove | None = None, mpc_config: MPCConfig | None = None,
          switch: bool = True):
    """Push `shape` (at `start`, world frame) along `path` at `speed` m/s in `world` seen by `sensor`, knowing only
    the prior's mean (module docstring); with `switch` the MPC's goal path may switch to another edge facing the
    centre of friction (`pushlab.control.continuous.run_tracking`). Returns the record, its summary, the reference
    and the first edge's slider."""
    mean = ParamPrior.for_shape(shape).mean()
    slider, reference = choose_edge(shape, mean, path, start, speed, world.table)
    mpc_config = mpc_config or MPCConfig()
    if controller == "mpc":
        control, estimator = MPC(slider, reference, mpc_config), (RatioEstimator(slider) if estimate else None)
    else:
        control, estimator = OpenLoop(slider, reference), None
    record = run_tracking(world, sensor, slider, reference, control, mpc_config.period, shove=shove,
                          estimator=estimator, replan=controller == "mpc",
                          edges=PusherSlider.facing_edges(shape, mean) if switch else ())
    return record, summary(record, reference, shape.symmetry_order), reference, slider


def shove_recovery(record: TrackRecord, shove: Shove | None, within: float = 0.005) -> float | None:
    """Seconds from the shove until the true position is back within `within` m of the reference and stays there
    for the rest of the run (None without a shove or if it never gets back)."""
    if shove is None or record.shove_time is None:
        return None
    a = record.arrays()
    after = a["time"] >= record.shove_time
    err = np.hypot(*(a["true"][after, :2] - a["reference"][after, :2]).T)
    outside = np.nonzero(err > within)[0]
    if len(outside) == 0:
        return 0.0
    last = outside[-1]
    if last == len(err) - 1:
        return None
    return float(a["time"][after][last + 1] - record.shove_time)
