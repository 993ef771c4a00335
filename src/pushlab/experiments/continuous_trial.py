"""A campaign trial pushed without stopping: the continuous MPC (`pushlab track`'s) from the trial's start to
the cell's goal.

The trial's start and world seed are those of the cell's stop-and-look trials (neither depends on the method),
so a campaign with `--controller both` compares the two loops on the same starts. The world is the cell's
(MuJoCo, or the limit-surface model world) with the velocity-stream tip; the pose is seen at the camera's rate by
its noise model (`mocap`; the truth for a "perfect" cell); the torque-ratio estimator is on; the path is the
Dubins goal path (`goal:X,Y,DEG`) at `SPEED`. The record is an `ExperimentRecord` without pushes: reached when
the loop stopped at the goal (the perceived pose within `GOAL_REACHED` after the path's end), its final true
and perceived poses, and its simulated time (to the goal, or of the whole run); its fault when the object left the
table (the run stopped there).
"""

from __future__ import annotations

import math

import numpy as np

from pushlab.control.continuous import GOAL_REACHED
from pushlab.control.stop_and_look import ExperimentRecord, pose_list
from pushlab.experiments.config import Cell
from pushlab.experiments.tracking import choose_edge, table_of, track
from pushlab.geometry import Pose, pose_distance
from pushlab.params import ParamPrior

SPEED = 0.05  # m/s along the path


def goal_path(goal) -> str:
    """The `goal:X,Y,DEG` path text of a goal pose (m, m, rad)."""
    return f"goal:{goal[0]:.6g},{goal[1]:.6g},{math.degrees(goal[2]):.6g}"


def check_continuous_cells(cells) -> None:
    """Refuse (PushlabError, one line) before any trial runs a continuous cell (method "mpc") whose goal no face of
    its outline can reach from the nominal start (the origin) keeping the object on the table: the first plan
    `run_continuous` would make (`pushlab.experiments.tracking.choose_edge`)."""
    seen = set()
    for cell in cells:
        key = (cell.shape, tuple(cell.outline), tuple(cell.goal), cell.world)
        if cell.method != "mpc" or key in seen:
            continue
        seen.add(key)
        shape = cell.polygon()
        choose_edge(shape, ParamPrior.for_shape(shape).mean(), goal_path(cell.goal), Pose(0.0, 0.0, 0.0), SPEED,
                    table_of(cell.world))


def run_continuous(cell: Cell, start: Pose, world_seed: int, sensor_rng: np.random.Generator) -> ExperimentRecord:
    """One continuous trial of `cell` from `start` (world frame; see the module docstring)."""
    from pushlab.perception.stream_sensors import MocapSensor, PerfectSensor, camera_noise

    shape = cell.polygon()
    world = _world(cell, shape, start, world_seed)
    sensor = PerfectSensor() if cell.perception == "perfect" else MocapSensor(sensor_rng, camera_noise(shape))
    record, summary, _, _ = track(world, sensor, shape, start, goal_path(cell.goal), SPEED)
    goal, order = Pose(*cell.goal), shape.symmetry_order
    true, perceived = np.asarray(record.true[-1]), np.asarray(record.perceived[-1])
    return ExperimentRecord(
        reached=record.goal_time is not None,
        fault=None if record.left_table is None else f"the object left the table at {record.left_table:.2f} s",
        final_true_distance=float(pose_distance(true, goal, order)),
        final_perceived_distance=float(pose_distance(perceived, goal, order)),
        start_true=pose_list(start),
        goal=pose_list(goal),
        symmetry_order=order,
        termination_rule=f"perceived distance < {GOAL_REACHED} after the path's end",
        estimator="torque ratio",
        sim_time_s=summary["time_to_goal_s"] if record.goal_time is not None else summary["duration_s"],
        controller="mpc",
        final_true=true.tolist(),
        final_perceived=perceived.tolist(),
    )


def _world(cell: Cell, shape, start: Pose, seed: int):
    if cell.world == "model":
        from pushlab.experiments.worlds import true_params
        from pushlab.world.stream import ContinuousModelWorld

        return ContinuousModelWorld(shape, start, true_params(cell))
    from pushlab.world import World
    from pushlab.world.stream import ContinuousWorld, StreamTip

    return ContinuousWorld(World(material=cell.material, seed=seed, start_pose=start, perception="perfect",
                                 actuation_noise=False, pusher=StreamTip(), cof_offset=tuple(cell.cof_offset),
                                 calibration_offset=tuple(cell.calibration_offset), shape=shape))
