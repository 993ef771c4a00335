"""Steps per second of the Gymnasium environments (random actions, episodes reset as they end).

    python benchmarks/gym_steps.py [--json] [--seconds S]

Rows: pushlab/PushModel-v0 (the ModelWorld), pushlab/Push-v0 (MuJoCo, laser perception), each with the
default options and with a shape and a turning goal, and PushModel-v0 as a synchronous vector
environment of 4 copies (`gymnasium.make_vec`; its steps count every copy). Each row runs for about
--seconds of wall time after one warm-up episode; resets count in the time, as in training.
"""

from __future__ import annotations

import argparse
import json
import math
import time

import gymnasium
import numpy as np

import pushlab.gym  # noqa: F401  (registers the environments)

TURN = {"shape": "polygon:-0.05,-0.06,0.05,-0.06,0.05,-0.01,0,-0.01,0,0.06,-0.05,0.06",
        "goal": (0.10, 0.10, math.pi / 2)}
ROWS = [("pushlab/PushModel-v0", "defaults", {}), ("pushlab/PushModel-v0", "L shape, turning goal", TURN),
        ("pushlab/Push-v0", "defaults", {}), ("pushlab/Push-v0", "L shape, turning goal", TURN)]
VECTOR_ENVS = 4


def steps_per_s(env, seconds: float, n_envs: int = 1) -> tuple[float, int, int]:
    """(steps/s, episodes, steps) of random actions for about `seconds`, after a warm-up episode."""
    rng = np.random.default_rng(0)
    shape = (n_envs, 3) if n_envs > 1 else (3,)
    env.reset(seed=0)
    for _ in range(15):  # warm-up: compile the kernels, build the first world
        env.step(rng.uniform(-1, 1, shape))
    env.reset(seed=1)
    steps, episodes, t0 = 0, 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        _, _, terminated, truncated, _ = env.step(rng.uniform(-1, 1, shape))
        steps += n_envs
        done = np.logical_or(terminated, truncated)
        if n_envs == 1 and done:
            episodes += 1
            env.reset(seed=int(rng.integers(2**31)))
        elif n_envs > 1:
            episodes += int(np.sum(done))  # the vector environment resets its copies by itself
    return steps / (time.perf_counter() - t0), episodes, steps


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--seconds", type=float, default=10.0, help="wall time per row (default 10)")
    args = p.parse_args()
    rows = []
    for env_id, label, options in ROWS:
        rate, episodes, steps = steps_per_s(gymnasium.make(env_id, **options), args.seconds)
        rows.append({"id": env_id, "options": label, "steps_per_s": rate, "episodes": episodes, "steps": steps})
    vec = gymnasium.make_vec("pushlab/PushModel-v0", num_envs=VECTOR_ENVS, vectorization_mode="sync")
    rate, episodes, steps = steps_per_s(vec, args.seconds, VECTOR_ENVS)
    rows.append({"id": "pushlab/PushModel-v0", "options": f"make_vec, {VECTOR_ENVS} copies, sync",
                 "steps_per_s": rate, "episodes": episodes, "steps": steps})
    if args.json:
        print(json.dumps({"rows": rows, "seconds": args.seconds}))
    else:
        for r in rows:
            print(f"{r['id']:22s} {r['options']:28s} {r['steps_per_s']:8.1f} steps/s ({r['steps']} steps, "
                  f"{r['episodes']} episodes)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
