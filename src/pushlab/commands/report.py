"""`pushlab report`: Markdown and a self-contained HTML page with Tables 4.3-4.19 and the Chapter 4 figures."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from pushlab.experiments.report import json_summary, write_report

HELP = "Report a campaign store: every table of thesis 4.4 beside the published numbers, and the figures."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("store", help="the campaign's result store (SQLite)")
    parser.add_argument("--out", required=True, help="output folder (report.md, report.html, figures/)")
    parser.add_argument("--json", action="store_true", help="print the overall numbers and the tables as JSON")


def run(args) -> int:
    data = write_report(args.store, args.out)
    if args.json:
        print(json.dumps(json_summary(data)))
    else:
        out = Path(args.out)
        print(f"wrote {out / 'report.md'} and {out / 'report.html'} ({len(data['trials'])} trials, "
              f"{len(data['figures'])} figures)")
    return 0
