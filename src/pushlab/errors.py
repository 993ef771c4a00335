"""The one exception type the command line turns into a single line and exit code 2, and the wording of
unreadable data files."""

from __future__ import annotations

from pathlib import Path


class PushlabError(ValueError):
    """Bad input: the message names the value and what is allowed."""


def missing_file(path: Path, what: str) -> PushlabError:
    """The error for a data file that is not there; `what` says what was expected."""
    return PushlabError(f"{path}: file not found (expected {what})")


def corrupt_file(path: Path, what: str, detail: str) -> PushlabError:
    """The error for a data file that is there but unreadable; `detail` says what is wrong."""
    return PushlabError(f"{path}: not a valid {what}: {detail}")
