"""Shared settings of the experiment tests: a fast campaign in the ModelWorld."""

from __future__ import annotations

from pushlab.cli import main

# A fast campaign: ModelWorld (the thesis model as the hidden truth), 5 parameter samples, <= 8 pushes.
FAST = ["--world", "model", "--samples", "5", "--max-pushes", "8", "--no-progress"]


def run_cli(*argv: str) -> int:
    return main(list(argv))
