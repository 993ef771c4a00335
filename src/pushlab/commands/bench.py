"""`pushlab bench [--threads N] [--json]`: the speed figures (see `pushlab.experiments.bench`), and the
Gymnasium environments' steps/s (`gym_steps_per_s`)."""

from __future__ import annotations

import json
import math
import sys
import time

import numpy as np

from pushlab.errors import PushlabError
from pushlab.limits import MAX_MUJOCO_PUSHES, MAX_REPEATS, MAX_THREADS, check_count

# The environments measured: (id, label, options). An L-shaped outline with a goal that turns it.
GYM_TURN = {"shape": "polygon:-0.05,-0.06,0.05,-0.06,0.05,-0.01,0,-0.01,0,0.06,-0.05,0.06",
            "goal": (0.10, 0.10, math.pi / 2)}
GYM_ROWS = (("pushlab/PushModel-v0", "defaults", {}), ("pushlab/PushModel-v0", "L shape, turning goal", GYM_TURN),
            ("pushlab/Push-v0", "defaults", {}), ("pushlab/Push-v0", "L shape, turning goal", GYM_TURN),
            ("pushlab/PushStream-v0", "defaults (20 ms steps)", {}))
GYM_VECTOR_ENVS = 4

HELP = ("Measure planning speed (101 candidates x 100 samples, one core) per model, rollouts/s of the models, "
        "the scalar reference and the MuJoCo world, scaling with samples and candidates, one MPC step, and "
        "101 x 1000 on --threads threads.")


def add_arguments(parser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    parser.add_argument("--mujoco-pushes", type=int, default=5,
                        help=f"pushes simulated in MuJoCo, 1 to {MAX_MUJOCO_PUSHES} (default 5)")
    parser.add_argument("--repeats", type=int, default=15,
                        help=f"repeats per planning measurement (median), 1 to {MAX_REPEATS}")
    parser.add_argument("--threads", default="1",
                        help=f"threads for the 101 x 1000 planning step, 1 to {MAX_THREADS} (default 1)")
    parser.add_argument("--gym-seconds", type=float, default=3.0,
                        help="wall time per Gymnasium environment measured (default 3; 0 skips them)")


def steps_per_s(env, seconds: float, n_envs: int = 1) -> tuple[float, int, int]:
    """(steps/s, episodes ended, steps) of seeded random actions for about `seconds` of wall time, after a
    15-step warm-up (compiled kernels, the first world); resets count in the time, as in training."""
    rng = np.random.default_rng(0)
    shape = env.action_space.shape  # a vector environment's is batched: (n_envs, ...)

    def step() -> int:
        """One step of every copy, a single environment reset when its episode ended; episodes ended."""
        _, _, terminated, truncated, _ = env.step(rng.uniform(-1, 1, shape))
        done = int(np.sum(np.logical_or(terminated, truncated)))
        if n_envs == 1 and done:
            env.reset(seed=int(rng.integers(2**31)))
        return done  # a vector environment resets its copies by itself

    env.reset(seed=0)
    for _ in range(15):
        step()
    env.reset(seed=1)
    steps, episodes, t0 = 0, 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        episodes += step()
        steps += n_envs
    return steps / (time.perf_counter() - t0), episodes, steps


def gym_steps_per_s(seconds: float, progress=lambda msg: None) -> list[dict]:
    """Steps/s of each environment of GYM_ROWS and of PushModel-v0 as a synchronous vector environment (its
    steps count every copy, gymnasium's autoreset steps included)."""
    import gymnasium

    import pushlab.gym  # noqa: F401  (registers the environments)

    rows = []
    for env_id, label, options in GYM_ROWS:
        progress(f"gym {env_id} ({label})")
        rate, episodes, steps = steps_per_s(gymnasium.make(env_id, **options), seconds)
        rows.append({"id": env_id, "options": label, "steps_per_s": rate, "episodes": episodes, "steps": steps})
    progress(f"gym make_vec x {GYM_VECTOR_ENVS}")
    vec = gymnasium.make_vec("pushlab/PushModel-v0", num_envs=GYM_VECTOR_ENVS, vectorization_mode="sync")
    rate, episodes, steps = steps_per_s(vec, seconds, GYM_VECTOR_ENVS)
    rows.append({"id": "pushlab/PushModel-v0", "options": f"make_vec, {GYM_VECTOR_ENVS} copies, sync",
                 "steps_per_s": rate, "episodes": episodes, "steps": steps})
    return rows


def gym_table(rows: list[dict]) -> str:
    return "\n".join(f"{r['id']:22s} {r['options']:28s} {r['steps_per_s']:8.1f} steps/s ({r['steps']} steps, "
                     f"{r['episodes']} episodes)" for r in rows)


def run(args) -> int:
    from pushlab.experiments.bench import run_all, table
    from pushlab.models.threads import parse_threads

    check_count(args.mujoco_pushes, "--mujoco-pushes", 1, MAX_MUJOCO_PUSHES)
    check_count(args.repeats, "--repeats", 1, MAX_REPEATS)
    if not (math.isfinite(args.gym_seconds) and 0 <= args.gym_seconds <= 600):
        raise PushlabError(f"--gym-seconds must be a number of seconds in [0, 600], got {args.gym_seconds}")
    threads = parse_threads(args.threads)
    progress = lambda msg: print(f"bench: {msg}", file=sys.stderr, flush=True)  # noqa: E731
    res = run_all(progress, mujoco_pushes=args.mujoco_pushes, repeats=args.repeats, threads=threads)
    if args.gym_seconds > 0:
        res["gym"] = gym_steps_per_s(args.gym_seconds, progress)
    print(json.dumps(res) if args.json else table(res) + ("\n\n" + gym_table(res["gym"]) if "gym" in res else ""))
    return 0
