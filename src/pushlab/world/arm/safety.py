"""Beyond the thesis (5.1.3): reject candidate pushes whose arm motion would touch the box elsewhere.

`ArmSafetyFilter` is a `candidate_filter(pose, push) -> bool` for `pushlab.planning.planner.Planner`:
for a box at `pose` (world frame, m, rad) and a candidate `push`, it solves the pre-push
pose (mink IK) and the straight stroke (Alg 3.6) on its own copy of the world, and
accepts the push only when the arm, save the stylus, keeps `clearance` (m) from the box
at the pre-push pose and along the whole stroke. The box is held at `pose` during the
check (it moves ahead of the stylus in truth, away from the rest of the arm), and the
approach path is not planned: Alg 3.5's back-off and fallback take care of it.

    planner = Planner(shape, prior, candidate_filter=ArmSafetyFilter(scene_config))
"""

from __future__ import annotations

import numpy as np

from pushlab.geometry import Pose
from pushlab.push import Push
from pushlab.world.arm.collision import ArmCollision
from pushlab.world.arm.ik import PushPointIK
from pushlab.world.arm.model import RETRACT_Q, PandaMount
from pushlab.world.arm.push import StraightPushPlanner
from pushlab.world.scene import SceneConfig, build_scene, compile_scene
from pushlab.world.sim import Sim


class ArmSafetyFilter:
    """Callable (pose, push) -> bool: True when the arm can make the push touching the box only with its stylus."""

    def __init__(self, config: SceneConfig | None = None, mount: PandaMount | None = None,
                 clearance: float = 0.005):
        from pushlab.world.arm.panda import PandaPusher, PandaSettings

        self.config = config or SceneConfig.make()
        spec = build_scene(self.config)
        pusher = PandaPusher(PandaSettings(mount=mount or PandaMount()))
        pusher.attach(spec, self.config)
        self.sim = Sim(*compile_scene(spec))
        self.checker = ArmCollision(self.sim.model, self.sim.box_geoms, clearance)
        self.ik = PushPointIK(self.sim.model)
        self.stroke = StraightPushPlanner(self.ik, self.checker)
        self.height = self.config.box_size[2] / 2
        self.calls = 0
        self.rejected = 0

    def __call__(self, pose: Pose, push: Push) -> bool:
        self.calls += 1
        ok = self.is_safe(pose, push)
        self.rejected += not ok
        return ok

    def is_safe(self, pose: Pose, push: Push) -> bool:
        """See the module docstring; pose of the box, push in the world frame."""
        self.sim.set_box_pose(pose)
        self.checker.set_world(self.sim.data.qpos)
        start = np.array([push.start[0], push.start[1], self.height])
        end = np.array([*push.end, self.height])
        q0 = None
        for seed in (RETRACT_Q, np.array([0.0, 0.3, 0.0, -2.2, 0.0, 2.5, 0.785])):
            res = self.ik.solve(seed, start, push.direction)
            if res.ok and self.checker.is_free(res.q):
                q0 = res.q
                break
        if q0 is None:
            return False
        plan = self.stroke.plan(q0, start, end, push.direction)
        if plan is None:
            return False
        return self.checker.path_is_free(plan.waypoints, step=0.005, with_box=True, stylus_box_ok=True)
