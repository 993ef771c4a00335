"""Steps per second of the Gymnasium environments alone (what `pushlab bench` adds under "gym").

    python benchmarks/gym_steps.py [--json] [--seconds S]

Rows (`pushlab.commands.bench.GYM_ROWS`): pushlab/PushModel-v0 (the ModelWorld) and pushlab/Push-v0
(MuJoCo, laser perception), each with the default options and with an L shape and a turning goal, and
PushModel-v0 as a synchronous vector environment of 4 copies (`gymnasium.make_vec`; its steps count
every copy). Each row runs for about --seconds of wall time after a warm-up; resets count in the time.
"""

from __future__ import annotations

import argparse
import json

from pushlab.commands.bench import gym_steps_per_s, gym_table


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--seconds", type=float, default=10.0, help="wall time per row (default 10)")
    args = p.parse_args()
    rows = gym_steps_per_s(args.seconds)
    print(json.dumps({"rows": rows, "seconds": args.seconds}) if args.json else gym_table(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
