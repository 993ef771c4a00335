"""The `pushlab` command: one sub-command per module in `pushlab.commands`.

Each command module defines HELP, `add_arguments(parser)` and `run(args) -> int`.
Bad input (a PushlabError) prints one line on stderr and exits 2.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys

from pushlab.errors import PushlabError

COMMANDS = ("demo", "predict", "campaign", "report", "evaluate", "bench")


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2, as for every other bad input
        print(f"pushlab: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="pushlab", description="Planar pushing with a physics-based model.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"pushlab.commands.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"pushlab.commands.{name}":
                raise
            continue  # a command not built yet
        p = sub.add_parser(name, help=module.HELP, description=module.HELP)
        module.add_arguments(p)
        p.set_defaults(run=module.run)
    return parser


def _attach_negative_values(argv: list[str]) -> list[str]:
    """`--from -0.10,0` -> `--from=-0.10,0`: argparse would take a negative list for an option."""
    out: list[str] = []
    for token in argv:
        if out and out[-1].startswith("--") and "=" not in out[-1] and re.match(r"^-[\d.]", token):
            out[-1] = f"{out[-1]}={token}"
        else:
            out.append(token)
    return out


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    args = build_parser().parse_args(_attach_negative_values(argv))
    try:
        return int(args.run(args) or 0)
    except PushlabError as exc:
        print(f"pushlab {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
