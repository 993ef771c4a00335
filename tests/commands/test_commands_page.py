"""docs/commands.md lists every command and every option a user can give (options hidden from --help, kept for
the tests, excepted), so the page cannot fall behind the parsers."""

import argparse
import re
from pathlib import Path

from pushlab.cli import COMMANDS, build_parser

PAGE = Path(__file__).resolve().parents[2] / "docs" / "commands.md"


def _sections() -> dict[str, str]:
    block = PAGE.read_text().split("```")[1]
    return {m[1]: m[0] for m in re.finditer(r"^pushlab (\w+)\s.*?(?=^pushlab |\Z)", block, re.S | re.M)}


def test_every_command_and_option_is_on_the_commands_page():
    sections = _sections()
    assert set(COMMANDS) <= set(sections), f"commands missing from {PAGE.name}: {set(COMMANDS) - set(sections)}"
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    missing = {name: [o for a in parser._actions if a.help != argparse.SUPPRESS for o in a.option_strings
                      if o.startswith("--") and o != "--help" and not re.search(rf"{o}\b", sections[name])]
               for name, parser in sub.choices.items()}
    assert {name: options for name, options in missing.items() if options} == {}
