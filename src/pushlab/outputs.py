"""Checks of output paths, made before any long work starts so a bad --out fails at once, not after it."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from pushlab.errors import PushlabError

# What every JSON file and stored record pushlab writes is measured in (its "units" entry).
UNITS = "SI: m, kg, s, rad; poses [x m, y m, theta rad] in the world frame, outlines in the object frame (m)"


def check_output_folder(path, flag: str = "--out") -> Path:
    """The output folder, created if missing and checked writable by writing a scratch file in it;
    refuses (PushlabError) a path that is a file or cannot be created or written."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise PushlabError(f"{flag} {str(path)!r} is an existing file: expected a folder")
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=path):
            pass
    except OSError as exc:
        raise PushlabError(f"{flag} {str(path)!r} cannot be created or written: {exc.strerror}") from None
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
