"""The one rule for outputs: every output path is checked before any work, nothing is created until every
input is checked, and files are written through a temporary name renamed into place, so a failed write
leaves nothing half-written.

`check_output_folder` / `check_output_file` refuse (PushlabError, exit 2) an empty path, a name too long
for the file system, a folder where a file is expected and the reverse, a device or other special file,
a missing folder (files only) and a place that cannot be written (permissions, a read-only mount, an
immutable file), probing with a scratch file that is removed at once. They create nothing.
`write_atomically` and `staged_folder` do the writing; a failed write (the disk full) raises PushlabFault
(exit 3) after removing what it wrote.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import stat
import tempfile
from pathlib import Path

from pushlab.errors import PushlabError, PushlabFault

# What every JSON file and stored record pushlab writes is measured in (its "units" entry).
UNITS = "SI: m, kg, s, rad; poses [x m, y m, theta rad] in the world frame, outlines in the object frame (m)"


def _name_max(folder: Path) -> int:
    try:
        return os.pathconf(folder, "PC_NAME_MAX")
    except (OSError, ValueError):
        return 255


def _checked_path(path, flag: str) -> Path:
    """The path, refusing an empty one and any part of it longer than the file system allows."""
    text = os.fspath(path)
    if not text.strip():
        raise PushlabError(f"{flag} is empty: give a path")
    path = Path(text)
    for part in path.parts:
        size = len(os.fsencode(part))
        if size > _name_max(_existing_ancestor(path)):
            raise PushlabError(f"{flag} {text[:40]!r}...: a name of {size} bytes is too long "
                               f"(at most {_name_max(_existing_ancestor(path))} bytes)")
    return path


def _existing_ancestor(path: Path) -> Path:
    """The nearest folder at or above `path` that exists (the working folder for a relative path)."""
    for candidate in (path, *path.parents):
        try:
            if candidate.exists():
                return candidate
        except OSError:
            continue
    return Path.cwd()


def _probe_writable(folder: Path, flag: str, path: Path) -> None:
    """Create and remove a scratch file in `folder`: the only test that sees read-only mounts and the like."""
    try:
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        raise PushlabError(f"{flag} {str(path)!r} cannot be written: {exc.strerror} ({str(folder)!r})") from None


def check_output_folder(path, flag: str = "--out") -> Path:
    """The output folder, checked but not created: refuses (PushlabError) an empty path, an existing file
    or device, a name too long, and a place where the folder cannot be created or written."""
    path = _checked_path(path, flag)
    if path.exists() and not path.is_dir():
        raise PushlabError(f"{flag} {str(path)!r} is an existing file: expected a folder")
    base = _existing_ancestor(path)
    if not base.is_dir():
        raise PushlabError(f"{flag} {str(path)!r} cannot be created: {str(base)!r} is a file")
    _probe_writable(base, flag, path)
    return path


def check_output_file(path, flag: str = "--out", suffix: str | None = None) -> Path:
    """Refuse (PushlabError) an output file path that is empty, a folder, a device or other special file,
    too long a name, without `suffix` (when given), or whose folder is missing or cannot be written."""
    path = _checked_path(path, flag)
    if path.is_dir():
        raise PushlabError(f"{flag} {str(path)!r} is a folder: expected a file path")
    if path.exists() and not stat.S_ISREG(path.stat().st_mode):
        raise PushlabError(f"{flag} {str(path)!r} is a device or special file: expected a regular file path")
    if suffix is not None and path.suffix.lower() != suffix:
        raise PushlabError(f"{flag} {str(path)!r}: expected a file name ending in {suffix}")
    folder = path.parent
    if folder.exists() and not folder.is_dir():
        raise PushlabError(f"{flag} {str(path)!r} cannot be created: {str(folder)!r} is a file")
    if not folder.is_dir():
        raise PushlabError(f"{flag} {str(path)!r}: folder {str(folder)!r} does not exist")
    _probe_writable(folder, flag, path)
    if path.exists():
        try:  # an existing file that cannot be opened for writing (read-only, immutable); appends nothing
            os.close(os.open(path, os.O_WRONLY | os.O_APPEND))
        except OSError as exc:
            raise PushlabError(f"{flag} {str(path)!r} is not writable: {exc.strerror}") from None
    return path


def _write_fault(path: Path, exc: OSError) -> PushlabFault:
    return PushlabFault(f"cannot write {str(path)!r}: {exc.strerror or exc}; nothing of it was left behind")


@contextlib.contextmanager
def write_atomically(path):
    """Yield a temporary path beside `path` (same suffix, so writers that go by it work); on success it is
    renamed onto `path`, on any failure removed. An OSError (the disk full) becomes PushlabFault."""
    path = Path(path)
    fd, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem[:40]}.", suffix=f".tmp{path.suffix}")
    os.close(fd)
    temp = Path(name)
    try:
        yield temp
        os.replace(temp, path)
    except OSError as exc:
        temp.unlink(missing_ok=True)
        raise _write_fault(path, exc) from None
    except BaseException:
        temp.unlink(missing_ok=True)
        raise


def write_text_atomically(path, text: str) -> None:
    """Write `text` (UTF-8) to `path` through a temporary file renamed into place."""
    with write_atomically(path) as temp:
        temp.write_text(text, encoding="utf-8")


@contextlib.contextmanager
def staged_folder(out):
    """Yield a staging folder inside `out` (created with its parents if missing); on success its files move
    into `out` (replacing those of the same name), on any failure the staging folder, and `out` itself if
    this created it, are removed. An OSError (the disk full) becomes PushlabFault."""
    out = Path(out)
    created = [p for p in (out, *out.parents) if not p.exists()]
    try:
        out.mkdir(parents=True, exist_ok=True)
        stage = Path(tempfile.mkdtemp(prefix=".staging-", dir=out))
    except OSError as exc:
        raise _write_fault(out, exc) from None
    try:
        yield stage
        for item in sorted(stage.rglob("*")):
            target = out / item.relative_to(stage)
            if item.is_dir():
                target.mkdir(exist_ok=True)
            else:
                os.replace(item, target)
        shutil.rmtree(stage)
    except BaseException as exc:
        shutil.rmtree(stage, ignore_errors=True)
        for folder in created:  # deepest first: only the folders this call made, if nothing else is in them
            with contextlib.suppress(OSError):
                folder.rmdir()
        if isinstance(exc, OSError):
            raise _write_fault(out, exc) from None
        raise
