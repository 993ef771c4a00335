"""The campaign's result store: one SQLite file (stdlib sqlite3, WAL), a row per finished trial.

Rows are keyed by (configuration hash, trial index) as the primary key and each
is written in its own transaction as the trial finishes, so a run killed at any
moment (kill -9) keeps every finished trial exactly once and loses at most the
ones still running; `--resume` skips the keys present. Only the campaign's main
process writes.
"""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path

from pushlab.errors import PushlabError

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


class ResultStore:
    """Open with `ResultStore.create(path, resume)` to run a campaign or `ResultStore.open(path)` to read."""

    def __init__(self, conn: sqlite3.Connection, path: Path):
        self.conn = conn
        self.path = path

    @classmethod
    def create(cls, path, resume: bool) -> ResultStore:
        """A store for writing; an existing file without `resume` is refused, never overwritten."""
        path = Path(path)
        if path.exists() and not resume:
            raise PushlabError(f"--out {str(path)!r} already exists: pass --resume to continue it, "
                               "or choose another file")
        if path.exists():
            _check_sqlite(path)
        conn = _connect(path)
        with conn:
            conn.executescript(SCHEMA)
        return cls(conn, path)

    @classmethod
    def open(cls, path) -> ResultStore:
        """A store for reading; a missing or foreign file raises PushlabError."""
        path = Path(path)
        if not path.is_file():
            raise PushlabError(f"no result store at {str(path)!r}")
        _check_sqlite(path)
        conn = _connect(path)
        tables = {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        if not {"cells", "trials"} <= tables:
            raise PushlabError(f"{str(path)!r} is not a pushlab campaign store")
        return cls(conn, path)

    def set_meta(self, key: str, value) -> None:
        with self.conn:
            self.conn.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)", (key, json.dumps(value)))

    def meta(self) -> dict:
        return {k: json.loads(v) for k, v in self.conn.execute("SELECT key, value FROM meta")}

    def add_cells(self, cells) -> None:
        with self.conn:
            self.conn.executemany("INSERT OR IGNORE INTO cells VALUES (?, ?)",
                                  [(c.hash, json.dumps(c.to_dict(), sort_keys=True)) for c in cells])

    def done_keys(self) -> set[tuple[str, int]]:
        return {(h, int(i)) for h, i in self.conn.execute("SELECT cell_hash, trial_index FROM trials")}

    def write_trial(self, result: dict) -> bool:
        """Write one finished trial in one transaction; False when its key was already there."""
        with self.conn:
            cur = self.conn.execute(
                "INSERT OR IGNORE INTO trials (cell_hash, trial_index, seed, result, wall_s) VALUES (?, ?, ?, ?, ?)",
                (result["cell_hash"], int(result["trial_index"]), json.dumps(result["seed"]),
                 json.dumps(result, default=float), float(result["wall_s"])))
        return cur.rowcount == 1

    def cells(self) -> dict[str, dict]:
        return {h: json.loads(c) for h, c in self.conn.execute("SELECT hash, config FROM cells")}

    def trials(self) -> list[dict]:
        """Every stored trial result, each with its cell's configuration under "cell", in key order."""
        cells = self.cells()
        out = []
        for h, result in self.conn.execute("SELECT cell_hash, result FROM trials ORDER BY cell_hash, trial_index"):
            r = json.loads(result)
            r["cell"] = cells[h]
            out.append(r)
        return out

    def close(self) -> None:
        self.conn.close()


def _check_sqlite(path: Path) -> None:
    with open(path, "rb") as f:
        head = f.read(16)
    if head and head != b"SQLite format 3\x00":
        raise PushlabError(f"{str(path)!r} is not an SQLite file")
