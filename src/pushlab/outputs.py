"""Checks of output paths, made before any long work starts so a bad --out fails at once, not after it."""

from __future__ import annotations

import os
from pathlib import Path

from pushlab.errors import PushlabError


def _nearest_existing(path: Path) -> Path:
    path = path.absolute()
    while not path.exists() and path != path.parent:
        path = path.parent
    return path


def check_output_folder(path, flag: str = "--out") -> Path:
    """Refuse (PushlabError) an output folder that is a file or cannot be created or written; creates nothing."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise PushlabError(f"{flag} {str(path)!r} is an existing file: expected a folder")
    base = _nearest_existing(path)
    if not base.is_dir():
        raise PushlabError(f"{flag} {str(path)!r} cannot be created: {str(base)!r} is a file")
    if not os.access(base, os.W_OK | os.X_OK):
        raise PushlabError(f"{flag} {str(path)!r} is not writable")
    return path


def check_output_file(path, flag: str = "--out") -> Path:
    """Refuse (PushlabError) an output file path that is a folder, or whose folder is missing or not writable."""
    path = Path(path)
    if path.is_dir():
        raise PushlabError(f"{flag} {str(path)!r} is a folder: expected a file path")
    folder = path.parent
    if folder.exists() and not folder.is_dir():
        raise PushlabError(f"{flag} {str(path)!r} cannot be created: {str(folder)!r} is a file")
    if not folder.is_dir():
        raise PushlabError(f"{flag} {str(path)!r}: folder {str(folder)!r} does not exist")
    if not os.access(folder, os.W_OK | os.X_OK) or (path.exists() and not os.access(path, os.W_OK)):
        raise PushlabError(f"{flag} {str(path)!r} is not writable")
    return path
