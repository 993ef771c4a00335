"""Shared settings of the experiment tests: a fast campaign in the ModelWorld."""

from __future__ import annotations

from pushlab.cli import main

# A fast campaign: ModelWorld (the thesis model as the hidden truth), 5 parameter samples, <= 8 pushes.
FAST = ["--world", "model", "--samples", "5", "--max-pushes", "8", "--no-progress"]


def run_cli(*argv: str) -> int:
    return main(list(argv))


def stored_records(path) -> dict:
    """Every stored trial's record without its planning times (what the same seed repeats), by (cell hash,
    trial index)."""
    from pushlab.control.stop_and_look import without_timings
    from pushlab.experiments.store import ResultStore

    store = ResultStore.open(path)
    try:
        return {(t["cell_hash"], t["trial_index"]): without_timings(t["record"]) for t in store.trials()}
    finally:
        store.close()
