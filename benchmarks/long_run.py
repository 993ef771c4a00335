"""Long runs stay flat: a 500-trial ModelWorld campaign, in this process, with its resident memory (VmRSS)
and the store's size (its database pages) taken after every 50th stored trial.

Prints one JSON object: the RSS (MiB) and store size (bytes) at each checkpoint, the RSS at trial 500
over the RSS at trial 50, and the store's bytes per trial in each 50-trial stretch (linear growth: the
same in every stretch). Run it with `nice` on a shared machine:

    nice -n 10 python benchmarks/long_run.py --trials 500 --out /tmp/long_run.sqlite
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from pushlab.experiments.config import CampaignConfig
from pushlab.experiments.runner import run_campaign
from pushlab.experiments.store import ResultStore

EVERY = 50


def rss_mib() -> float:
    """This process's resident set size (MiB), from /proc/self/status."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    raise RuntimeError("no VmRSS in /proc/self/status")


def store_bytes(store: ResultStore) -> int:
    """The store's database size (bytes: pages x page size, the write-ahead log's committed pages included;
    the files on disk grow in steps as the log is checkpointed)."""
    pages = store.conn.execute("PRAGMA page_count").fetchone()[0]
    return int(pages) * int(store.conn.execute("PRAGMA page_size").fetchone()[0])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=500, help="trials in the campaign (one cell; default 500)")
    ap.add_argument("--out", type=Path, required=True, help="the store to create (must not exist)")
    ap.add_argument("--samples", type=int, default=20, help="parameter samples per candidate (default 20)")
    args = ap.parse_args()
    cfg = CampaignConfig(materials=("paper",), methods=("sampling",), costs=("distance",), trials=args.trials,
                         seed=0, world="model", samples=args.samples, max_pushes=15)
    store = ResultStore.create(args.out, resume=False)
    points: list[dict] = []
    t0 = time.perf_counter()

    def checkpoint(_result: dict) -> None:
        n = store.stored_count()
        if n % EVERY == 0:
            points.append({"trials": n, "rss_mib": round(rss_mib(), 1), "store_bytes": store_bytes(store),
                           "wall_s": round(time.perf_counter() - t0, 1)})

    try:
        run_campaign(cfg, store, progress=False, on_result=checkpoint)
    finally:
        store.close()
    first, last = points[0], points[-1]
    stretches = [(b["store_bytes"] - a["store_bytes"]) / (b["trials"] - a["trials"])
                 for a, b in zip(points, points[1:], strict=False)]
    print(json.dumps({"points": points, "rss_last_over_first": round(last["rss_mib"] / first["rss_mib"], 4),
                      "store_bytes_per_trial_by_stretch": [round(s) for s in stretches],
                      "store_bytes_per_trial_overall": round(last["store_bytes"] / last["trials"])}, indent=1))


if __name__ == "__main__":
    main()
