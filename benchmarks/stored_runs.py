"""What the benchmarks whose runs are kept in benchmarks/control-runs/ share: reading a stored JSON-lines file, and
the command line that either measures and writes one (`--out FILE`) or prints the table of one (`--table FILE`).

Imported by name: a benchmark run as `python benchmarks/NAME.py` has this folder on its path, and
scripts/control_figures.py puts it there before it loads one.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable
from pathlib import Path


def read(path: Path) -> list[dict]:
    """The rows of a JSON-lines file, a dict a non-blank line."""
    return [json.loads(line) for line in Path(path).read_text().splitlines() if line.strip()]


def main(doc: str, out: str, measure: Callable[[], list[dict]], table: Callable[[list[dict]], str]) -> None:
    """A benchmark's command line (its module docstring `doc`): `--table FILE` prints `table` of a stored file;
    otherwise `measure()`'s rows are written to `--out` (default `out`) as JSON lines and their table printed."""
    ap = argparse.ArgumentParser(description=" ".join(doc.split("\n\n")[0].split()))
    ap.add_argument("--out", type=Path, default=Path(out))
    ap.add_argument("--table", type=Path, default=None, metavar="FILE", help="only print the table of FILE")
    args = ap.parse_args()
    if args.table is not None:
        print(table(read(args.table)))
        return
    rows = measure()
    args.out.write_text("".join(json.dumps(r) + "\n" for r in rows))
    print(table(rows))
