"""The store under faults while a campaign runs: deleted, its folder deleted, replaced, moved, the disk full.
Each stops the campaign with one line and exit 3 naming what is kept and the command that resumes."""

from __future__ import annotations

import errno
import os
import shutil
from pathlib import Path

import pytest
from helpers import FAST, run_cli

from pushlab.experiments import runner
from pushlab.experiments import store as store_module
from pushlab.experiments.store import ResultStore

SIX = ["--trials", "3", "--materials", "paper,acrylic", "--methods", "baseline", "--workers", "1", *FAST]


def _after_first_trial(monkeypatch, action) -> None:
    """Run `action()` once, right after the campaign's first trial is written (workers=1: in this process)."""
    original, calls = runner.run_trial, []

    def run_trial(cell_dict, index):
        if len(calls) == 1:
            action()
        calls.append(index)
        return original(cell_dict, index)

    monkeypatch.setattr(runner, "run_trial", run_trial)


def _fault_line(capsys) -> str:
    err = capsys.readouterr().err
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    return lines[0]


def _trials_in(path: Path) -> int:
    store = ResultStore.open(path)
    try:
        return len(store.done_keys())
    finally:
        store.close()


def test_a_deleted_store_is_rescued_and_the_campaign_stops_with_exit_3(tmp_path, capsys, monkeypatch):
    out = tmp_path / "r.sqlite"
    _after_first_trial(monkeypatch, out.unlink)
    assert run_cli("campaign", "--out", str(out), *SIX) == 3
    line = _fault_line(capsys)
    rescued = tmp_path / "r.rescued.sqlite"
    assert "was deleted while the campaign ran" in line and f"rescued to '{rescued}'" in line, line
    assert f"--out {rescued}" in line and "--resume" in line
    assert _trials_in(rescued) == 1
    assert run_cli("campaign", "--out", str(rescued), "--resume", *SIX) == 0  # the hint's command goes on
    assert _trials_in(rescued) == 6


def test_a_deleted_folder_is_rescued_into_the_working_folder(tmp_path, capsys, monkeypatch):
    folder = tmp_path / "gone"
    folder.mkdir()
    here = tmp_path / "here"
    here.mkdir()
    monkeypatch.chdir(here)
    _after_first_trial(monkeypatch, lambda: shutil.rmtree(folder))
    assert run_cli("campaign", "--out", str(folder / "r.sqlite"), *SIX) == 3
    line = _fault_line(capsys)
    assert "was deleted" in line and "its 1 trials are rescued to" in line, line
    assert _trials_in(here / "r.rescued.sqlite") == 1


def test_a_replaced_store_is_left_alone_and_its_trials_rescued(tmp_path, capsys, monkeypatch):
    out = tmp_path / "r.sqlite"
    other = tmp_path / "other"
    other.write_text("someone else's file")
    _after_first_trial(monkeypatch, lambda: other.replace(out))
    assert run_cli("campaign", "--out", str(out), *SIX) == 3
    line = _fault_line(capsys)
    assert "was replaced by another file" in line and "rescued to" in line, line
    assert out.read_text() == "someone else's file"
    assert _trials_in(tmp_path / "r.rescued.sqlite") == 1


def test_a_moved_store_keeps_its_trials_where_it_went(tmp_path, capsys, monkeypatch):
    out, moved = tmp_path / "r.sqlite", tmp_path / "moved.sqlite"
    _after_first_trial(monkeypatch, lambda: out.rename(moved))
    assert run_cli("campaign", "--out", str(out), *SIX) == 3
    line = _fault_line(capsys)
    assert f"was moved to '{moved}'" in line and f"--out {moved}" in line, line
    assert _trials_in(moved) == 1 and not out.exists()


def test_a_full_disk_stops_at_once_keeping_the_stored_trials(tmp_path, capsys, monkeypatch):
    out = tmp_path / "r.sqlite"
    create = ResultStore.create

    def nearly_full(path, resume):  # SQLite's own "database or disk is full" (SQLITE_FULL) after a few pages
        store = create(path, resume)
        pages = store.conn.execute("PRAGMA page_count").fetchone()[0]
        store.conn.execute(f"PRAGMA max_page_count = {pages + 1}")
        return store

    monkeypatch.setattr(store_module.ResultStore, "create", staticmethod(nearly_full))
    assert run_cli("campaign", "--out", str(out), *SIX) == 3
    line = _fault_line(capsys)
    assert line.startswith("pushlab campaign: fault: the disk is full: the campaign stopped; the ")
    stored = int(line.split("the campaign stopped; the ")[1].split(" trials")[0])
    assert "(6 in the campaign); continue with: pushlab campaign --out" in line and "--resume" in line
    assert _trials_in(out) == stored < 6


def test_every_write_is_checked(tmp_path):
    store = ResultStore.create(tmp_path / "r.sqlite", resume=False)
    try:
        store.conn.execute(f"PRAGMA max_page_count = {store.conn.execute('PRAGMA page_count').fetchone()[0]}")
        with pytest.raises(store_module.StoreFault, match="the disk is full"):
            store.set_meta("campaign", {"x": "y" * 10_000})
    finally:
        store.close()


def test_a_report_that_cannot_finish_removes_what_it_wrote(small_store, tmp_path, capsys, monkeypatch):
    from matplotlib.figure import Figure

    savefig, calls = Figure.savefig, []

    def fills_the_disk(self, *args, **kwargs):  # the third figure meets a full disk
        calls.append(1)
        if len(calls) == 3:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return savefig(self, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", fills_the_disk)
    out = tmp_path / "report"
    assert run_cli("report", str(small_store), "--out", str(out)) == 3
    line = _fault_line(capsys)
    assert "No space left on device; nothing of it was left behind" in line, line
    assert not out.exists() and len(calls) == 3
