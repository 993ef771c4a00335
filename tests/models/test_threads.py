"""Batches spread over threads: the same numbers for any thread count; bad counts refused by name."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, Pose
from pushlab.models import MODEL_NAMES, get_model
from pushlab.models.base import expand
from pushlab.models.threads import MIN_CHUNK, get_threads, parse_threads, run_chunked, set_threads
from pushlab.params import ParamPrior, PhysicalParams
from pushlab.planning.planner import Planner, PlannerConfig

BOX = Polygon.box(0.10, 0.15)
POSE, GOAL = Pose(0.0, 0.0, 0.0), Pose(0.30, 0.05, 0.2)


@pytest.fixture(autouse=True)
def _one_thread_after():
    yield
    set_threads(1)


def _planning_batch(samples: int, seed: int = 0):
    planner = Planner(BOX, ParamPrior.table_4_2(0.10), PlannerConfig(samples=samples), np.random.default_rng(seed))
    cands = planner.candidates(POSE, GOAL)
    return planner.rollout_batch(POSE, cands, planner.samples_for(POSE, None))


@pytest.mark.parametrize("name", MODEL_NAMES)
def test_rollout_is_the_same_for_any_thread_count(name):
    batch = _planning_batch(30)  # 100 candidates x 30 samples: several chunks of MIN_CHUNK
    assert len(batch[2]) >= 3 * MIN_CHUNK  # the starts: one per push
    model = get_model(name)
    results = []
    for n in (1, 2, 3):
        set_threads(n)
        results.append(model.rollout(*batch, record_modes=True))
    for other in results[1:]:
        np.testing.assert_array_equal(other.poses, results[0].poses)
        np.testing.assert_array_equal(other.slip_rule_steps, results[0].slip_rule_steps)
        np.testing.assert_array_equal(other.modes, results[0].modes)
    assert np.any(results[0].poses != expand(batch[1], len(batch[2])))  # the pushes moved the object


@pytest.mark.parametrize("name", ["thesis", "limit-surface"])
def test_plan_is_the_same_for_any_thread_count(name):
    plans = []
    for n in (1, 2):
        set_threads(n)
        planner = Planner(BOX, ParamPrior.table_4_2(0.10), PlannerConfig(model=name), np.random.default_rng(5))
        plans.append([planner.plan(POSE, GOAL) for _ in range(2)])
    for a, b in zip(*plans, strict=True):
        assert a.edge_push == b.edge_push
        np.testing.assert_array_equal(a.costs, b.costs)


@settings(max_examples=60, deadline=None)
@given(n=st.integers(0, 5 * MIN_CHUNK), threads=st.integers(1, 6))
def test_chunks_cover_the_batch_in_order(n, threads):
    set_threads(threads)
    chunks = run_chunked(n, lambda lo, hi: (lo, hi))
    assert chunks[0][0] == 0 and chunks[-1][1] == n
    assert all(a[1] == b[0] and a[0] < a[1] for a, b in zip(chunks, chunks[1:], strict=False))
    assert len(chunks) <= threads


@pytest.mark.parametrize("bad", [0, -1, 1.5, True, "2"])
def test_bad_thread_counts_are_refused_by_name(bad):
    with pytest.raises(PushlabError, match="--threads"):
        set_threads(bad)
    assert get_threads() == 1


@pytest.mark.parametrize("text", ["0", "x", "1.5", "-2", ""])
def test_bad_threads_text_is_refused_by_name(text):
    with pytest.raises(PushlabError, match="--threads must be a whole number >= 1"):
        parse_threads(text)
    assert parse_threads("3") == 3


def _chunks_in_child(queue):
    queue.put(run_chunked(4 * MIN_CHUNK, lambda lo, hi: (lo, hi)))


def test_a_forked_child_starts_its_own_pool():
    """A child forked after the parent used its pool (whose threads it does not have) still runs batches."""
    import multiprocessing

    set_threads(2)
    assert len(run_chunked(4 * MIN_CHUNK, lambda lo, hi: (lo, hi))) == 2  # the parent's pool exists
    ctx = multiprocessing.get_context("fork")
    queue = ctx.Queue()
    child = ctx.Process(target=_chunks_in_child, args=(queue,))
    child.start()
    child.join(120)  # a guard against a hang, not a speed limit
    if child.is_alive():
        child.terminate()
        child.join()
    assert child.exitcode == 0
    assert queue.get(timeout=10) == [(0, 2 * MIN_CHUNK), (2 * MIN_CHUNK, 4 * MIN_CHUNK)]


@pytest.mark.parametrize("name", MODEL_NAMES)
def test_a_repeated_block_of_poses_and_parameters_is_the_full_batch(name):
    """The planner passes its samples' poses and parameters once, the model repeating them for every
    candidate (push b takes entry b mod the block's size): the same numbers as the arrays written out."""
    planner = Planner(BOX, ParamPrior.table_4_2(0.10), PlannerConfig(samples=7), np.random.default_rng(3))
    cands = planner.candidates(POSE, GOAL)[:9]
    samples = planner.samples_for(POSE, None)
    samples.poses[:, 0] += np.linspace(-0.002, 0.002, 7)  # poses that differ, within the run-up margin
    shape, poses, starts, dirs, dists, params, tip = planner.rollout_batch(POSE, cands, samples)
    n = len(starts)
    model = get_model(name)
    block = model.rollout(shape, samples.poses, starts, dirs, dists, samples.params, tip, record_modes=True)
    full = model.rollout(shape, expand(samples.poses, n), starts, dirs, dists,
                         PhysicalParams.tile(samples.params, n // 7), tip, record_modes=True)
    np.testing.assert_array_equal(block.poses, full.poses)
    np.testing.assert_array_equal(block.modes, full.modes)
    assert len(np.unique(block.poses[:, 0].round(9))) > 7  # the samples and candidates push differently
    with pytest.raises(PushlabError, match="poses must have shape"):
        model.rollout(shape, samples.poses[:5], starts, dirs, dists, samples.params, tip)
