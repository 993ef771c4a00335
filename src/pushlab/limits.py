"""The documented bounds on every count and size the user chooses, and the checks that refuse a value
beyond them before anything is allocated (PushlabError naming the value and the limit).

The bounds keep every batch within a few GB and every run within hours on one machine: a planning batch is
candidates x samples pushes, so samples, particles and one rollout's batch are capped here; outlines by
their vertex count (a 2000-vertex outline is checked in about 0.15 s; the MIT butter has 636).
"""

from __future__ import annotations

import numbers

import numpy as np

from pushlab.errors import PushlabError

MAX_SAMPLES = 10_000  # parameter samples per candidate (PlannerConfig.samples, ParamPrior.sample, --samples)
MAX_PARTICLES = 100_000  # particles of the belief filter (FilterConfig.particles)
MAX_BATCH = 10_000_000  # pushes in one rollout call (Model.rollout)
MAX_VERTICES = 2_000  # vertices of one outline (Polygon)
MAX_CANDIDATES = 1_000  # planner contact locations and angles per edge, and look-ahead first pushes
MAX_REPEATS = 1_000  # bench --repeats
MAX_MUJOCO_PUSHES = 10_000  # bench --mujoco-pushes, evaluate --mujoco-sample (MuJoCo pushes, 12-18 a second)
MAX_TRAIN_PUSHES = 100_000  # fit --pushes
MAX_EPISODE_PUSHES = 1_000  # pushes of one experiment or episode (max_pushes)
MAX_EPISODE_STEPS = 1_000_000  # control steps of one continuous episode (PushStream-v0 max_steps; 20 ms each)
MAX_SEED = 2**63 - 1  # --seed: numpy's seed sequence takes any integer >= 0; this keeps it one word
MAX_THREADS = 256  # --threads: threads for one process's batches
MAX_TRIALS = 10_000  # campaign --trials (per cell): the campaign's trial list is sized by it
MAX_WORKERS = 256  # campaign --workers: local worker processes


def check_count(value, name: str, low: int, high: int) -> int:
    """`value` as an int in [low, high]; refuses (PushlabError) a non-integer, a bool and a value outside,
    naming the value and the limit."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise PushlabError(f"{name} must be an integer, got {value!r}")
    value = int(value)
    if not low <= value <= high:
        raise PushlabError(f"{name} must be between {low} and {high:,}, got {value:,}")
    return value


def check_rng(rng, name: str = "rng"):
    """Refuse (TypeError naming the argument) anything but a numpy Generator: every draw takes one."""
    if not isinstance(rng, np.random.Generator):
        raise TypeError(f"{name} must be a numpy.random.Generator (numpy.random.default_rng(seed)), "
                        f"got {type(rng).__name__}")
    return rng


def real_array(value, name: str) -> np.ndarray:
    """`value` as a float array; refuses (PushlabError) complex, text, object and boolean data rather than
    let numpy drop an imaginary part or fail deep inside a model."""
    arr = np.asarray(value)
    if arr.dtype.kind not in "iuf":
        raise PushlabError(f"{name} must be real numbers, got an array of {arr.dtype}")
    return arr.astype(float, copy=False)
