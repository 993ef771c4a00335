"""The exception types the command line turns into a single line (PushlabError: exit 2, PushlabFault: exit 3),
and the wording of unreadable data files."""

from __future__ import annotations

from pathlib import Path

EXIT_BAD_INPUT = 2  # a PushlabError: nothing was run or written
EXIT_FAULT = 3  # a PushlabFault: a run stopped part-way; the message names what is kept


class PushlabError(ValueError):
    """Bad input: the message names the value and what is allowed."""


class PushlabFault(RuntimeError):
    """A fault that stopped a run part-way (the store gone, the disk full): the message names what was
    lost, what is kept and how to go on."""


def missing_file(path: Path, what: str) -> PushlabError:
    """The error for a data file that is not there; `what` says what was expected."""
    return PushlabError(f"{path}: file not found (expected {what})")


def corrupt_file(path: Path, what: str, detail: str) -> PushlabError:
    """The error for a data file that is there but unreadable; `detail` says what is wrong."""
    return PushlabError(f"{path}: not a valid {what}: {detail}")
