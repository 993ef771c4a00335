"""Shared wording for unreadable data files."""

from __future__ import annotations

from pathlib import Path

from pushlab.errors import PushlabError


def missing(path: Path, what: str) -> PushlabError:
    return PushlabError(f"{path}: file not found (expected {what})")


def corrupt(path: Path, what: str, detail: str) -> PushlabError:
    return PushlabError(f"{path}: not a valid {what}: {detail}")
