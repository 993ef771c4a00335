"""Joint-space approach paths with OMPL's RRTConnect, collision-checked in MuJoCo.

States are the arm's joint1..7 angles (rad) within the model's joint limits; a state is
valid when `ArmCollision.is_free` says so. OMPL's own random numbers are seeded from the
process-wide seed (see below); `rng` is kept for a sampler of our own.
"""

from __future__ import annotations

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from pushlab.world.arm.collision import ArmCollision

ou.setLogLevel(ou.LOG_WARN)
# OMPL seeds every sampler from one process-wide generator that can be seeded only once,
# before its first use: fixed here. Paths then depend on the process's planning history,
# which does not reach the box: approach and retract paths are collision-free, and the
# stroke (IK, deterministic) alone moves the box.
ou.RNG.setSeed(20110901)


def plan_joint_path(checker: ArmCollision, q_start, q_goal, rng: np.random.Generator, time_limit: float = 5.0,
                    with_box: bool = True, resolution: float = 0.02, dense_step: float = 0.01):
    """A collision-free joint path (N, 7) in rad from q_start to q_goal, or None.

    RRTConnect with OMPL's motion checks every `resolution` rad, then shortcut, then
    checked again every `dense_step` rad; a path that fails the dense check is dropped.
    """
    q_start, q_goal = np.asarray(q_start, float), np.asarray(q_goal, float)
    if not (checker.is_free(q_start, with_box) and checker.is_free(q_goal, with_box)):
        return None
    if checker.path_is_free(np.stack([q_start, q_goal]), dense_step, with_box):
        return np.stack([q_start, q_goal])
    lo, hi = checker.index.lower, checker.index.upper
    space = ob.RealVectorStateSpace(7)
    bounds = ob.RealVectorBounds(7)
    for i in range(7):
        bounds.setLow(i, float(lo[i]))
        bounds.setHigh(i, float(hi[i]))
    space.setBounds(bounds)
    setup = og.SimpleSetup(space)

    def valid(state) -> bool:
        return checker.is_free([state[i] for i in range(7)], with_box)

    setup.setStateValidityChecker(valid)
    info = setup.getSpaceInformation()
    info.setStateValidityCheckingResolution(resolution / space.getMaximumExtent())
    start, goal = space.allocState(), space.allocState()
    for i in range(7):
        start[i] = float(q_start[i])
        goal[i] = float(q_goal[i])
    setup.setStartAndGoalStates(start, goal)
    setup.setPlanner(og.RRTConnect(info))
    solved = setup.solve(float(time_limit))
    if not (solved and setup.haveExactSolutionPath()):
        return None
    setup.simplifySolution(min(1.0, float(time_limit)))
    path = setup.getSolutionPath()
    out = np.array([[path.getState(k)[i] for i in range(7)] for k in range(path.getStateCount())])
    out[0], out[-1] = q_start, q_goal
    if not checker.path_is_free(out, dense_step, with_box):
        return None
    return out
