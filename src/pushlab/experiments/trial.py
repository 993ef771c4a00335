"""One trial of the campaign: a pure function of (cell configuration, trial index).

Protocol (thesis 4.1): the box starts at x ~ U(-1, 1) cm, y ~ U(-2, 2) cm,
theta 0 (world frame); the goal is (0.20 m, 0, 0); the loop stops by machine
termination (perceived distance < 0.03, or with the particle filter the
posterior's P(distance < 0.03) >= 0.85), by a fault (manual termination: an
unwanted contact or a failed motion plan, the faulted push then being left out
of the accuracy figures), or after `max_pushes`. The trial's SeedSequence is
spawned into four streams: the start pose, the planner's parameter samples,
the world's own noise, and the filter's particles.
"""

from __future__ import annotations

import time

import numpy as np

from pushlab import __version__
from pushlab.control.stop_and_look import GOAL_TOLERANCE, run_experiment
from pushlab.estimation import FilterConfig, ParticleFilter
from pushlab.experiments.config import START_HALF_RANGE, Cell
from pushlab.experiments.continuous_trial import run_continuous
from pushlab.experiments.worlds import make_world, world_truth
from pushlab.geometry import Pose
from pushlab.params import ParamPrior
from pushlab.planning.obstacle_planner import ObstaclePlanner
from pushlab.planning.planner import BaselinePlanner, Planner, PlannerConfig
from pushlab.planning.prior import planning_prior_and_model


def start_pose(rng: np.random.Generator, half_range=START_HALF_RANGE) -> Pose:
    """The starting pose of 4.1.1 (world frame, m, rad): uniform within `half_range` (m) of the origin in x
    and y (a zero half range is not drawn), heading 0."""
    x, y = (float(rng.uniform(-h, h)) if h > 0 else 0.0 for h in half_range)
    return Pose(x, y, 0.0)


def make_planner(cell: Cell, shape, prior: ParamPrior, model, rng: np.random.Generator):
    """The cell's planner on `prior` with the batched `model` (the baseline uses neither); among obstacles
    the thesis planner inside the obstacle planner (`pushlab.planning.obstacle_planner`)."""
    if cell.method == "baseline":
        return BaselinePlanner(shape)
    config = PlannerConfig(method=cell.method, cost=cell.cost, push_distances=tuple(cell.push_distances),
                           samples=cell.samples, model=cell.model, lookahead=cell.lookahead)
    planner = Planner(shape, prior, config, rng, model=model)
    layout = cell.layout()
    return ObstaclePlanner(planner, layout) if layout else planner


def filters(cell: Cell) -> bool:
    """Whether the cell's loop keeps a belief filter: not the thesis's loop, and never the baseline, which plans
    one long push from the scan."""
    return cell.estimator != "none" and cell.method != "baseline"


def make_estimator(cell: Cell, shape, prior: ParamPrior, model, rng: np.random.Generator) -> ParticleFilter | None:
    """The cell's belief filter (its motion model the planning model), or None when it `filters` not."""
    return ParticleFilter(shape, prior, model, FilterConfig(), rng) if filters(cell) else None


def run_trial(cell_dict: dict, index: int) -> dict:
    """Run trial `index` of the cell given as `Cell.to_dict()`; returns a JSON-ready result.

    The result holds the cell hash, the trial index, the seed's entropy, the box outline
    (object frame, m), the ExperimentRecord as a dict (SI units, radians: `pushlab.outputs.UNITS`), the
    world's true parameters and offsets (`worlds.world_truth`), the pushlab version, and the wall time
    (s, not part of the outcome).
    """
    t0 = time.perf_counter()
    cell = Cell.from_dict(cell_dict)
    seq = cell.trial_seed(index)
    start_seq, planner_seq, world_seq, filter_seq = seq.spawn(4)
    start = start_pose(np.random.default_rng(start_seq), cell.start_range)
    if cell.method == "mpc":  # pushed without stopping, in its own world with the velocity-stream tip
        shape = cell.polygon()
        record = run_continuous(cell, start, int(world_seq.generate_state(1)[0]), np.random.default_rng(filter_seq))
    else:
        world, shape = make_world(cell, start, int(world_seq.generate_state(1)[0]))
        prior, model = planning_prior_and_model(ParamPrior.for_shape(shape), cell.model, dict(cell.prior_centre),
                                                learning=filters(cell))
        planner = make_planner(cell, shape, prior, model, np.random.default_rng(planner_seq))
        estimator = make_estimator(cell, shape, prior, model, np.random.default_rng(filter_seq))
        record = run_experiment(world, planner, Pose(*cell.goal), mean_params=prior.mean(),
                                max_pushes=cell.max_pushes, tolerance=GOAL_TOLERANCE, estimator=estimator,
                                state_model=model)
    return {
        "cell_hash": cell.hash,
        "trial_index": int(index),
        "seed": [int(v) for v in seq.entropy],
        "shape": shape.vertices.tolist(),
        "record": record.to_dict(),
        "truth": world_truth(cell),
        "pushlab": __version__,
        "wall_s": time.perf_counter() - t0,
    }
