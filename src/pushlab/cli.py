"""The `pushlab` command: one sub-command per module in `pushlab.commands`.

Each command module defines HELP, `add_arguments(parser)` and `run(args) -> int`.
Bad input (a PushlabError) prints one line on stderr and exits 2; a fault that stopped a run part-way (a
PushlabFault: the store gone, the disk full) prints one line naming what is kept and exits 3; `--help` shows
every default.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
from importlib.metadata import version

from pushlab.errors import EXIT_BAD_INPUT, EXIT_FAULT, PushlabError, PushlabFault

COMMANDS = ("demo", "predict", "campaign", "report", "evaluate", "fit", "calibrate", "track", "bench")


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", _DefaultsFormatter)
        super().__init__(*args, **kwargs)

    def error(self, message):  # one line, exit 2, as for every other bad input
        print(f"pushlab: error: {message}", file=sys.stderr)
        raise SystemExit(EXIT_BAD_INPUT)


class _DefaultsFormatter(argparse.HelpFormatter):
    """Appends "(default: X)" to an option's help unless the help already names its default;
    flags (default False) and options without a default are left as written."""

    def _get_help_string(self, action):
        text = action.help or ""
        if "default" in text or action.default in (None, False, argparse.SUPPRESS) or not action.option_strings:
            return text
        return f"{text} (default: %(default)s)"


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The parser; with `only`, just that command's module is imported (heavy modules load lazily)."""
    parser = _Parser(prog="pushlab", description="Planar pushing with a physics-based model.")
    parser.add_argument("--version", action="version", version=f"pushlab {version('pushlab')}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name in COMMANDS:
        if only is not None and name != only:
            sub.add_parser(name)
            continue
        module = importlib.import_module(f"pushlab.commands.{name}")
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


def _empty_value(argv: list[str]) -> str | None:
    """The option (or argument) given an empty value, if any: an empty string never silently means the default."""
    for i, token in enumerate(argv):
        name, eq, value = token.partition("=")
        if token.startswith("--") and eq and not value.strip():
            return name
        if not token.strip():
            previous = argv[i - 1] if i > 0 else ""
            return previous if previous.startswith("--") else f"argument {i + 1}"
    return None


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    command = argv[0] if argv and argv[0] in COMMANDS else None
    empty = _empty_value(argv)
    if empty is not None:
        print(f"pushlab{' ' + command if command else ''}: error: {empty} is empty: give a value (or leave the "
              "option out for its default)", file=sys.stderr)
        return EXIT_BAD_INPUT
    args = build_parser(command).parse_args(_attach_negative_values(argv))
    args.argv = list(argv)  # as typed, for messages that repeat the command (campaign's --resume hint)
    try:
        return int(args.run(args) or 0)
    except PushlabError as exc:
        print(f"pushlab {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except PushlabFault as exc:
        print(f"pushlab {args.command}: fault: {exc}", file=sys.stderr)
        return EXIT_FAULT
    except KeyboardInterrupt:  # Ctrl-C: one line, no traceback (campaign says more: what is stored)
        print(f"\npushlab {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
