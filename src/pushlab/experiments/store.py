"""The campaign's result store: one SQLite file (stdlib sqlite3), a row per finished trial.

Rows are keyed by (configuration hash, trial index) as the primary key and each
is written in its own transaction as the trial finishes, so a run killed at any
moment (kill -9) keeps every finished trial exactly once and loses at most the
ones still running; `--resume` skips the keys present. Only the campaign's main
process writes, and only one campaign at a time: the writer holds an exclusive
flock on the file, which the kernel drops when the process dies, so a resume
after kill -9 is never refused. The writer runs in WAL mode and turns the file
back into a plain rollback-journal database when it closes, so a finished store
is one file that `ResultStore.open` reads without write access (even in a
read-only folder).

Nothing is lost silently: every write is checked, and after every write the
writer checks that the file at the store's path is still the one it opened.
A store deleted, replaced or moved while the campaign runs stops it with a
StoreFault (exit 3) naming what is kept: a moved store keeps its trials where
it went; a deleted or replaced one is rescued, from the still-open file, into a
new file beside it (or in the working folder when its folder went too). A full
disk or any other failed write stops it at once, the trials stored before it
intact.
"""

from __future__ import annotations

import fcntl
import json
import math
import os
import sqlite3
from pathlib import Path
from urllib.parse import quote

from pushlab.errors import PushlabError, PushlabFault
from pushlab.outputs import UNITS, check_output_file

# What every stored result holds (see `pushlab.experiments.trial.run_trial`) and its record.
RESULT_KEYS = ("cell_hash", "trial_index", "record")
RECORD_KEYS = ("reached", "fault", "final_true_distance", "final_perceived_distance", "start_true", "goal", "pushes")
RECORD_LISTS = ("start_true", "goal", "pushes")  # record fields that are lists (pushes: of objects)
CELL_KEYS = ("material", "method", "cost")  # what every cell row's configuration names

SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS cells (hash TEXT PRIMARY KEY, config TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS trials (
    cell_hash TEXT NOT NULL REFERENCES cells(hash),
    trial_index INTEGER NOT NULL,
    seed TEXT NOT NULL,
    result TEXT NOT NULL,
    wall_s REAL NOT NULL,
    finished_at TEXT NOT NULL DEFAULT (datetime('now')),
    PRIMARY KEY (cell_hash, trial_index)
);
"""


def _connect(path: Path) -> sqlite3.Connection:
    conn = sqlite3.connect(str(path), timeout=30.0)
    conn.execute("PRAGMA journal_mode=WAL")
    conn.execute("PRAGMA synchronous=FULL")
    return conn


def _connect_readonly(path: Path) -> sqlite3.Connection:
    """Read without write access: never changes the file's journal mode or creates files beside it.

    A store left in WAL mode (an older pushlab, or a campaign killed before it closed) in a folder
    this process cannot write needs SQLite's -shm file; when there is no write-ahead log beside it
    (nothing uncommitted to read), it is opened as immutable instead."""
    uri = f"file:{quote(str(path.resolve()))}"
    conn = sqlite3.connect(f"{uri}?mode=ro", uri=True, timeout=30.0)
    try:
        conn.execute("SELECT count(*) FROM sqlite_master").fetchone()
    except sqlite3.OperationalError:
        conn.close()
        if Path(f"{path}-wal").exists():
            raise
        conn = sqlite3.connect(f"{uri}?immutable=1", uri=True)
    return conn


class StoreFault(PushlabFault):
    """The store could not take a trial (gone, moved, replaced, the disk full, a failed write).

    `stored` trials are kept at `kept` (None when none could be kept); the message says what happened."""

    def __init__(self, message: str, stored: int, kept: Path | None):
        super().__init__(message)
        self.stored, self.kept = stored, kept


class ResultStore:
    """Open with `ResultStore.create(path, resume)` to run a campaign or `ResultStore.open(path)` to read."""

    def __init__(self, conn: sqlite3.Connection, path: Path, lock_fd: int | None = None):
        self.conn = conn
        self.path = path
        self._lock_fd = lock_fd
        self._identity = _identity(os.fstat(lock_fd)) if lock_fd is not None else None

    @classmethod
    def create(cls, path, resume: bool) -> ResultStore:
        """A store for writing; an existing file without `resume` is refused, never overwritten, and so
        is a file another running campaign writes to, or (with `resume`) one that is not a pushlab store."""
        path = Path(path)
        check_output_file(path)
        existed = path.exists()
        if existed and not resume:
            raise PushlabError(f"--out {str(path)!r} already exists: pass --resume to continue it, "
                               "or choose another file")
        if existed:
            _check_sqlite(path)
            _check_pushlab_tables(path, allow_empty=True)
        try:
            conn = _connect(path)
        except sqlite3.Error as exc:
            raise PushlabError(f"--out {str(path)!r}: cannot open it as SQLite: {exc}") from None
        lock_fd = _lock(path, conn)
        try:
            with conn:
                conn.executescript(SCHEMA)
        except sqlite3.Error as exc:
            conn.close()
            os.close(lock_fd)
            raise PushlabError(f"--out {str(path)!r}: cannot write it: {exc}") from None
        return cls(conn, path, lock_fd)

    @classmethod
    def open(cls, path) -> ResultStore:
        """A store for reading (no write access needed); a missing, foreign or damaged file raises PushlabError."""
        path = Path(path)
        try:
            found = path.is_file()
        except OSError as exc:
            raise PushlabError(f"{str(path)!r} cannot be read: {exc.strerror}") from None
        if not found:
            raise PushlabError(f"no result store at {str(path)!r}")
        _check_sqlite(path)
        _check_pushlab_tables(path, allow_empty=False)
        return cls(_connect_readonly(path), path)

    def set_meta(self, key: str, value) -> None:
        try:
            with self.conn:
                self.conn.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)", (key, json.dumps(value)))
        except sqlite3.Error as exc:
            raise self._write_fault(exc) from None

    def meta(self) -> dict:
        try:
            return {k: json.loads(v) for k, v in self._rows("SELECT key, value FROM meta")}
        except json.JSONDecodeError:
            raise PushlabError(f"{str(self.path)!r}: a meta row is not valid JSON: the store is damaged") from None

    def claim_campaign(self, config: dict) -> None:
        """Record the campaign's configuration, or, resuming, refuse one that differs from the stored one
        (naming each difference): trials of two configurations must never mix in one store."""
        stored = self.meta().get("campaign")
        given = json.loads(json.dumps(config))
        if stored is not None:
            keys = [k for k in dict.fromkeys([*given, *stored]) if k != "argv" and stored.get(k) != given.get(k)]
            if keys:
                diffs = "; ".join(f"{k} {_shown(given.get(k))} here, {_shown(stored.get(k))} in the store"
                                  for k in keys)
                raise PushlabError(f"--resume of {str(self.path)!r} with another configuration ({diffs}): "
                                   "resume with the stored settings or choose another --out")
        self.set_meta("campaign", given)
        self.set_meta("units", UNITS)

    def add_cells(self, cells) -> None:
        try:
            with self.conn:
                self.conn.executemany("INSERT OR IGNORE INTO cells VALUES (?, ?)",
                                      [(c.hash, json.dumps(c.to_dict(), sort_keys=True)) for c in cells])
        except sqlite3.Error as exc:
            raise self._write_fault(exc) from None

    def done_keys(self) -> set[tuple[str, int]]:
        return {(h, int(i)) for h, i in self._rows("SELECT cell_hash, trial_index FROM trials")}

    def write_trial(self, result: dict) -> bool:
        """Write one finished trial in one transaction; False when its key was already there.

        Raises StoreFault when the write fails (the disk full, an I/O error) or when the store's file is no
        longer at its path (deleted, replaced, moved), checked before and after the write."""
        self.check_in_place()
        try:
            with self.conn:
                cur = self.conn.execute(
                    "INSERT OR IGNORE INTO trials (cell_hash, trial_index, seed, result, wall_s) "
                    "VALUES (?, ?, ?, ?, ?)",
                    (result["cell_hash"], int(result["trial_index"]), json.dumps(result["seed"]),
                     json.dumps(result, default=float), float(result["wall_s"])))
        except sqlite3.Error as exc:
            raise self._write_fault(exc) from None
        self.check_in_place()
        return cur.rowcount == 1

    def stored_count(self) -> int:
        """How many trials the open file holds (readable even when the disk is full or the path is gone)."""
        return int(self.conn.execute("SELECT count(*) FROM trials").fetchone()[0])

    def check_in_place(self) -> None:
        """Raise StoreFault unless the file at the store's path is the one this writer opened."""
        if self._identity is None:
            return
        try:
            now = _identity(os.stat(self.path))
        except OSError:
            now = None
        if now == self._identity:
            return
        stored = self.stored_count()
        linked = os.fstat(self._lock_fd).st_nlink > 0
        where = _fd_path(self._lock_fd) if linked else None
        if where is not None and where != self.path.resolve():  # moved (or its folder renamed): kept where it is
            raise StoreFault(f"the store {str(self.path)!r} was moved to {str(where)!r} while the campaign ran; "
                             f"its {stored} trials are kept there", stored, where)
        what = "deleted" if now is None else "replaced by another file"
        rescue = self._rescue()
        if rescue is None:
            raise StoreFault(f"the store {str(self.path)!r} was {what} while the campaign ran and could not be "
                             f"rescued: its {stored} trials are lost", 0, None)
        raise StoreFault(f"the store {str(self.path)!r} was {what} while the campaign ran; its {stored} trials "
                         f"are rescued to {str(rescue)!r}", stored, rescue)

    def _write_fault(self, exc: sqlite3.Error) -> StoreFault:
        stored = self.stored_count()
        if getattr(exc, "sqlite_errorcode", None) == sqlite3.SQLITE_FULL:
            why = "the disk is full"
        else:
            why = f"a write failed ({exc})"
        return StoreFault(f"{why}: the campaign stopped; the {stored} trials stored before it are kept in "
                          f"{str(self.path)!r}", stored, self.path)

    def _rescue(self) -> Path | None:
        """Copy the open (unlinked) database into a new file beside the old path, else in the working folder."""
        folder = self.path.parent if self.path.parent.is_dir() else Path.cwd()
        for n in range(1000):
            target = folder / f"{self.path.stem}.rescued{'' if n == 0 else f'-{n}'}{self.path.suffix}"
            if not target.exists():
                break
        else:
            return None
        try:
            dest = sqlite3.connect(str(target))
            try:
                self.conn.backup(dest)
            finally:
                dest.close()
        except (sqlite3.Error, OSError):
            target.unlink(missing_ok=True)
            return None
        return target

    def cells(self) -> dict[str, dict]:
        """Every cell's configuration by hash; a row that is not JSON or lacks a CELL_KEYS field raises
        PushlabError naming it."""
        try:
            cells = {h: json.loads(c) for h, c in self._rows("SELECT hash, config FROM cells")}
        except json.JSONDecodeError:
            raise PushlabError(f"{str(self.path)!r}: a cell row is not valid JSON: the store is damaged") from None
        for h, config in cells.items():
            missing = [k for k in CELL_KEYS if not isinstance(config, dict) or k not in config]
            if missing:
                raise PushlabError(f"{str(self.path)!r}: cell {h!r} lacks {', '.join(missing)}: the store is damaged")
        return cells

    def trials(self) -> list[dict]:
        """Every stored trial result, each with its cell's configuration under "cell", in key order.

        A row that is not a complete trial result (bad JSON, missing fields, an unknown cell, a
        non-finite number) raises PushlabError naming it: a report must not average damaged rows."""
        cells = self.cells()
        out = []
        for h, i, result in self._rows("SELECT cell_hash, trial_index, result FROM trials "
                                       "ORDER BY cell_hash, trial_index"):
            r = _parse_result(self.path, h, i, result)
            if h not in cells:
                raise PushlabError(f"{str(self.path)!r}: trial {i} names cell {h!r}, which the store does not hold")
            r["cell"] = cells[h]
            out.append(r)
        return out

    def _rows(self, sql: str) -> list:
        try:
            return self.conn.execute(sql).fetchall()
        except sqlite3.DatabaseError as exc:
            raise PushlabError(f"{str(self.path)!r} cannot be read: {exc}") from None

    def close(self) -> None:
        if self._lock_fd is not None:
            # Back to a single self-contained file (no -wal/-shm), readable without write access.
            try:
                self.conn.execute("PRAGMA journal_mode=DELETE")
            except sqlite3.OperationalError:  # another reader still has it open: it stays WAL
                pass
        self.conn.close()
        if self._lock_fd is not None:
            os.close(self._lock_fd)
            self._lock_fd = None


def _identity(st: os.stat_result) -> tuple[int, int]:
    return st.st_dev, st.st_ino


def _fd_path(fd: int) -> Path | None:
    """Where an open file is now (Linux /proc), or None when that cannot be told."""
    try:
        return Path(os.readlink(f"/proc/self/fd/{fd}"))
    except OSError:
        return None


def _lock(path: Path, conn: sqlite3.Connection) -> int:
    """An exclusive flock on the store file, held while the writer lives (the kernel drops it on any exit)."""
    fd = os.open(path, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        os.close(fd)
        conn.close()
        raise PushlabError(f"--out {str(path)!r} is in use by another running campaign: wait for it to end, "
                           "or choose another file") from None
    return fd


def _shown(value) -> str:
    return "absent" if value is None else json.dumps(value)


def _parse_result(path: Path, cell_hash: str, index: int, text: str) -> dict:
    where = f"{str(path)!r}: trial {index} of cell {cell_hash!r}"
    try:
        r = json.loads(text)
    except json.JSONDecodeError:
        raise PushlabError(f"{where} is not valid JSON: the store is damaged") from None
    record = r.get("record") if isinstance(r, dict) else None
    missing = [k for k in RESULT_KEYS if not isinstance(r, dict) or k not in r] or [
        f"record.{k}" for k in RECORD_KEYS if not isinstance(record, dict) or k not in record]
    if missing:
        raise PushlabError(f"{where} lacks {', '.join(missing)}: the store is damaged")
    wrong = [f"record.{k}" for k in RECORD_LISTS if not isinstance(record[k], list)]
    if not wrong and not all(isinstance(push, dict) for push in record["pushes"]):
        wrong = ["record.pushes"]
    if wrong:
        raise PushlabError(f"{where}: {', '.join(wrong)} is not a list of the right kind: the store is damaged")
    bad = _first_non_finite(record, "record")
    if bad:
        raise PushlabError(f"{where} holds a non-finite number at {bad}: it cannot be reported")
    return r


def _first_non_finite(value, where: str) -> str | None:
    """The path of the first NaN or infinity in a JSON value, or None."""
    if isinstance(value, float):
        return None if math.isfinite(value) else where
    items = value.items() if isinstance(value, dict) else enumerate(value) if isinstance(value, list) else ()
    for key, item in items:
        found = _first_non_finite(item, f"{where}.{key}" if isinstance(value, dict) else f"{where}[{key}]")
        if found:
            return found
    return None


def _check_sqlite(path: Path) -> None:
    try:
        with open(path, "rb") as f:
            head = f.read(16)
    except OSError as exc:
        raise PushlabError(f"{str(path)!r} cannot be read: {exc.strerror}") from None
    if head and head != b"SQLite format 3\x00":
        raise PushlabError(f"{str(path)!r} is not an SQLite file")


def _check_pushlab_tables(path: Path, allow_empty: bool) -> None:
    """Refuse an SQLite file that is damaged or holds other tables than a pushlab store's."""
    try:
        conn = _connect_readonly(path)
        try:
            tables = {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        finally:
            conn.close()
    except sqlite3.DatabaseError as exc:
        raise PushlabError(f"{str(path)!r} cannot be read as SQLite: {exc}") from None
    if (tables or not allow_empty) and not {"cells", "trials"} <= tables:
        raise PushlabError(f"{str(path)!r} is not a pushlab campaign store")
