"""`World`: the MuJoCo truth the feedback loop acts on (observe, execute, true_pose).

Deterministic for a seed: every random draw (actuation noise, scan phase, pointing jitter and range
noise) comes from one `numpy.random.Generator` seeded by `seed`.

Actuation noise (on by default as in the experiments, off in tests): the push
start gets Gaussian noise of `pushlab.push.START_NOISE` m per axis and the direction
`DIRECTION_NOISE` rad -- the order of a PR2 arm's repeatability under Cartesian
control of the gripper knuckle.
"""

from __future__ import annotations

import math
import os

import numpy as np

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, Pose, angle_difference
from pushlab.obstacles import Layout
from pushlab.perception.obstacle_beams import drop_obstacle_beams
from pushlab.perception.scan_registration import registered
from pushlab.perception.scanner import DEFAULT_RANGE_NOISE, LaserScanner
from pushlab.perception.tracker import TopFaceTracker
from pushlab.push import DEFAULT_TIP_RADIUS, DIRECTION_NOISE, START_NOISE, Push, check_calibration_offset
from pushlab.world.obstacle_contacts import ObstacleContactMonitor
from pushlab.world.pusher import Pusher, TipPusher
from pushlab.world.scene import DEFAULT_BOX_SIZE, SceneConfig, add_obstacles, build_scene, compile_scene
from pushlab.world.sim import Sim
from pushlab.world.video import add_markers, render_top, with_caption

SCANS_PER_OBSERVATION = 5  # thesis 4.2 averages five perceived poses
SWEEP_SECONDS = 1.0  # s of simulated time one tilting-laser sweep takes (the world does not step during it)
PERCEPTIONS = ("laser", "perfect")
ORIGIN = Pose(0.0, 0.0, 0.0)


def video_available() -> tuple[bool, str]:
    """Whether offscreen rendering works here: (True, "") or (False, one-line reason)."""
    if os.environ.get("MUJOCO_GL", "") not in ("egl", "osmesa", "glfw"):
        return False, "no GL backend: set MUJOCO_GL=egl (or osmesa) to record video"
    try:
        import mujoco

        model = mujoco.MjModel.from_xml_string("<mujoco><worldbody><geom size='0.1'/></worldbody></mujoco>")
        with mujoco.Renderer(model, 16, 16) as r:
            r.update_scene(mujoco.MjData(model))
            r.render()
    except Exception as exc:  # any backend failure means no video, reported in one line
        first = str(exc).splitlines()[0] if str(exc) else ""
        return False, f"offscreen rendering failed ({type(exc).__name__}: {first})"
    return True, ""


class World:
    """The table, the box and a pusher in MuJoCo; the loop's world interface.

    material: paper | acrylic | cotton | rubber; seed: int; start_pose: world frame
    (m, rad); perception: "laser" (scanner + tracker, 5 scans averaged) or
    "perfect" (the true pose); actuation_noise: bool; tip_radius (m); box_size
    (width, length, height) in m (only the height when `shape` is given); support: "grid" | "feet" | None
    (feet for rubber); cof_offset: centre of friction from the outline's area centroid, object frame (m);
    pusher: "tip" or a `Pusher` object; video: record frames for `save_gif`; calibration_offset: (dx, dy) m,
    world frame, a constant error of the robot's calibration: every push's whole path lands
    displaced by it from where it was commanded, unknown to the planner (thesis 5.1.2); shape: the object's
    outline (a `pushlab.geometry.Polygon`, default the box of box_size); mass: kg (default the material's
    areal density times the outline's area, see `pushlab.world.scene`);
    the push number is drawn over each video frame;
    goal_marker: a pose (world frame) to draw the box's outline at, flat on the table, with
    lights for the camera (inert: `pushlab.world.video`);
    decorate: a function of (spec, config) run on the scene before it compiles, for inert additions (the
    overhead camera and its tag: `pushlab.world.tag_marker.add_camera_and_tag`);
    obstacles: a `pushlab.obstacles.Layout` of fixed obstacles on the table: the laser sees them, the
    tracker drops the beams that may have hit one (`pushlab.perception.obstacle_beams`), and every contact
    of the object or the pusher with one is recorded (`obstacle_contacts`).
    """

    def __init__(self, material: str = "paper", seed: int = 0, start_pose: Pose = ORIGIN,
                 perception: str = "laser", actuation_noise: bool = True, tip_radius: float = DEFAULT_TIP_RADIUS,
                 box_size=DEFAULT_BOX_SIZE, support: str | None = None, cof_offset=(0.0, 0.0),
                 pusher: str | Pusher = "tip", video: bool = False, range_noise: float = DEFAULT_RANGE_NOISE,
                 grid_n: int = 6, calibration_offset=(0.0, 0.0), shape: Polygon | None = None,
                 mass: float | None = None, goal_marker: Pose | None = None, decorate=None,
                 obstacles: Layout | None = None):
        if perception not in PERCEPTIONS:
            raise PushlabError(f"unknown perception {perception!r}: allowed {', '.join(PERCEPTIONS)}")
        self.config = SceneConfig.make(material, box_size, support, grid_n, cof_offset, shape, mass)
        self.calibration_offset = check_calibration_offset(calibration_offset)
        if pusher == "tip":
            pusher = TipPusher(tip_radius)
        elif pusher == "panda":  # the Franka Panda arm (pushlab.world.arm.panda)
            from pushlab.world.arm.panda import PandaPusher

            pusher = PandaPusher(seed=seed, tip_radius=tip_radius)
        elif not isinstance(pusher, Pusher):
            raise PushlabError(f"unknown pusher {pusher!r}: allowed 'tip', 'panda' or a pushlab.world.pusher.Pusher")
        self.pusher = pusher
        self.rng = np.random.default_rng(seed)
        self.perception, self.actuation_noise = perception, bool(actuation_noise)
        self.shape = self.config.footprint
        self.spec = build_scene(self.config)
        self.obstacles = obstacles if obstacles is not None else Layout()
        obstacle_names = add_obstacles(self.spec, self.obstacles)
        self.pusher.attach(self.spec, self.config)
        if goal_marker is not None:
            add_markers(self.spec, self.shape, goal_marker)
        if decorate is not None:
            decorate(self.spec, self.config)
        model, data = compile_scene(self.spec)
        self.sim = Sim(model, data)
        self.contact_monitor = ObstacleContactMonitor(model, obstacle_names)
        if obstacle_names:
            self.sim.after_step.append(self.contact_monitor)
        self.pusher.bind(self.sim)
        self.scanner = LaserScanner(range_noise)
        self.tracker = TopFaceTracker(self.shape, self.config.box_size[2], origin=self.scanner.position,
                                      range_noise=range_noise, obstacles=self.obstacles)
        self.frames: list[np.ndarray] = []
        self.pushes = 0  # pushes executed, shown over the video frames
        self._sweeps = 0  # laser sweeps taken (simulated_time)
        self._renderer = None
        if video:
            ok, reason = video_available()
            if not ok:
                raise RuntimeError(reason)
            import mujoco

            self._renderer = mujoco.Renderer(model, 240, 320)
            self.sim.frame_hook = self._grab
        self.reset(start_pose)

    def reset(self, pose: Pose) -> None:
        """Put the box at rest at `pose` (world, m, rad), pusher parked; the tracker starts from `pose`."""
        self.pusher.park(self.sim)
        self.sim.set_box_pose(pose)
        self.sim.settle(max_time=0.3)
        self._estimate = pose
        self._lost = False
        self.last_scans: list[np.ndarray] = []  # see observe()

    def true_pose(self) -> Pose:
        """The box's true planar pose (world frame, m, rad)."""
        return self.sim.box_pose()

    def simulated_time(self) -> float:
        """Seconds of simulated time since the world was made: the physics' plus `SWEEP_SECONDS` for each laser
        sweep taken (the physics stands still while the laser sweeps)."""
        return float(self.sim.time) + self._sweeps * SWEEP_SECONDS

    def observe(self) -> Pose:
        """The perceived pose (world frame): 5 tracker fits averaged, or the true pose when perfect."""
        if self.perception == "perfect":
            self._estimate = self.true_pose()
            return self._estimate
        m, d = self.sim.model, self.sim.data
        # the observation's hit points (world frame, m; obstacle beams dropped), kept for logs (demo --mcap)
        self.last_scans = [self._scan(m, d) for _ in range(SCANS_PER_OBSERVATION)]
        self._sweeps += SCANS_PER_OBSERVATION
        fits = [self.tracker.fit(points, self._estimate) for points in self.last_scans]
        found = [f for f in fits if f is not None]
        self._lost = not found  # no scan saw enough of the top face: out of view, not a pose to fit
        self._estimate = self.tracker.average(found, self._estimate)
        return self._estimate

    def _scan(self, model, data) -> np.ndarray:
        """One laser sweep's points (N, 3; world, m): among obstacles pointed by them
        (`pushlab.perception.scan_registration`), then without the beams that may have hit one."""
        origin, noise = self.scanner.position, self.scanner.range_noise
        points = registered(self.scanner.scan(model, data, self.rng), origin, self.obstacles, noise)
        return drop_obstacle_beams(points, origin, self.obstacles, noise)

    def obstacle_contacts(self) -> list[dict]:
        """Every contact event of the object or the pusher with an obstacle so far (`ObstacleContact` dicts)."""
        return self.contact_monitor.summary()

    def perception_errors(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """`perception_error` at n random table poses (x in [-0.05, 0.3] m, |y| <= 0.1 m, any heading), the
        tracker each time started N(0, 1 cm) in x and y and N(0, 0.05 rad) in heading off: errors (n, 3)."""
        errors = []
        for _ in range(n):
            true = Pose(rng.uniform(-0.05, 0.3), rng.uniform(-0.1, 0.1), rng.uniform(-math.pi, math.pi))
            start = Pose(true.x + rng.normal(0, 0.01), true.y + rng.normal(0, 0.01), true.theta + rng.normal(0, 0.05))
            errors.append(self.perception_error(true, start))
        return np.array(errors).reshape(n, 3)

    def perception_error(self, true_pose: Pose, tracker_start: Pose, settle: bool = False) -> np.ndarray:
        """For measuring the tracker: one `observe()` of the box placed at `true_pose` (at rest there first
        when `settle`), the tracker starting from `tracker_start` (both world frame); returns perceived
        minus true (m, m, rad, the heading modulo the object's symmetry)."""
        if settle:
            self.reset(true_pose)
        else:
            self.sim.set_box_pose(true_pose)
        self._estimate = tracker_start
        seen, true = self.observe(), self.true_pose()
        return np.array([seen.x - true.x, seen.y - true.y,
                         float(angle_difference(seen.theta - true.theta, self.shape.symmetry_order))])

    def object_lost(self) -> bool:
        """Whether the last observation lost the box (no scan saw its top face); the loop then stops."""
        return self._lost

    def noisy(self, push: Push) -> Push:
        """The push the pusher really makes: displaced by the calibration offset, and start and direction
        perturbed when actuation noise is on."""
        dx, dy = self.calibration_offset
        ddir = 0.0
        if self.actuation_noise:
            nx, ny = self.rng.normal(0.0, START_NOISE, 2)
            dx, dy, ddir = dx + nx, dy + ny, self.rng.normal(0.0, DIRECTION_NOISE)
        return Push((push.start[0] + dx, push.start[1] + dy), push.direction + ddir, push.distance)

    def execute(self, push: Push) -> str | None:
        """Run one push, retract, let the box settle; a fault text or None."""
        self.pushes += 1
        # The pusher plans on what the robot perceived last, as the PR2 did (3.3).
        fault = self.pusher.execute(self.sim, self.noisy(push), believed_box=self._estimate)
        self.sim.settle()
        return fault

    def rollout(self, pose: Pose, push: Push) -> Pose:
        """Reset the box to `pose`, run `push` (with the world's actuation noise setting), return the settled pose."""
        self.reset(pose)
        self.execute(push)
        return self.true_pose()

    def _grab(self, sim: Sim) -> None:
        self._renderer.update_scene(sim.data, camera="overview")
        self.frames.append(with_caption(self._renderer.render(), f"push {self.pushes}"))

    def render_top(self) -> np.ndarray:
        """A top view of the table now (H, W, 3 uint8); needs `video_available()`."""
        return render_top(self.sim.model, self.sim.data)

    def save_gif(self, path, fps: int = 25) -> None:
        """Write the recorded frames (World(video=True)) as a GIF at `path`."""
        if not self.frames:
            raise PushlabError("no video frames recorded: create the World with video=True and run a push")
        import imageio.v2 as imageio

        imageio.mimsave(path, self.frames, duration=1.0 / fps, loop=0)
