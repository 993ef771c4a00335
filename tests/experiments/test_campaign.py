import json
import os
import signal
import sqlite3
import subprocess
import sys
import time

import pytest
from helpers import FAST, run_cli, stored_records

from pushlab.experiments import runner
from pushlab.experiments.config import CampaignConfig
from pushlab.experiments.store import ResultStore
from pushlab.experiments.trial import run_trial

KILL_ARGS = ["--trials", "4", "--materials", "paper,acrylic,cotton", "--methods", "sampling,baseline",
             "--costs", "distance", "--workers", "1", "--seed", "7", *FAST]


def _rows(path):
    """The stored keys, read-only (a plain connect would create the file the campaign must create)."""
    if not path.exists():
        return []
    conn = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    try:
        return conn.execute("SELECT cell_hash, trial_index FROM trials").fetchall()
    except sqlite3.OperationalError:
        return []
    finally:
        conn.close()


def _expected_keys():
    cfg = CampaignConfig(materials=("paper", "acrylic", "cotton"), methods=("sampling", "baseline"),
                         costs=("distance",), trials=4, seed=7, world="model", samples=5, max_pushes=8)
    return cfg, {(c.hash, i) for c, i in cfg.trials_list()}


def test_sigkill_then_resume_holds_every_trial_exactly_once(tmp_path):
    out = tmp_path / "killed.sqlite"
    cmd = [sys.executable, "-m", "pushlab.cli", "campaign", "--out", str(out), *KILL_ARGS]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 90
    while len(_rows(out)) < 3 and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    cfg, expected = _expected_keys()
    partial = _rows(out)
    assert 3 <= len(partial) < len(expected), "the kill must land mid-run"
    rc = subprocess.run(cmd + ["--resume"], capture_output=True, text=True)
    assert rc.returncode == 0, rc.stderr
    summary = json.loads(rc.stdout.strip().splitlines()[-1])
    assert summary["skipped"] == len(partial) and summary["ran"] == len(expected) - len(partial)
    rows = _rows(out)
    assert len(rows) == len(expected) and set(rows) == expected
    # The resumed trials are the same pure function of (configuration, seed).
    store = ResultStore.open(out)
    stored = {(t["cell_hash"], t["trial_index"]): t for t in store.trials()}
    store.close()
    cell, index = cfg.trials_list()[-1]
    assert stored[(cell.hash, index)]["record"] == run_trial(cell.to_dict(), index)["record"]


def test_existing_out_is_refused_and_untouched(tmp_path, capsys):
    out = tmp_path / "taken.sqlite"
    out.write_bytes(b"precious")
    assert run_cli("campaign", "--out", str(out), *FAST) == 2
    assert "already exists" in capsys.readouterr().err
    assert out.read_bytes() == b"precious"


@pytest.mark.parametrize("argv, word", [(["--materials", "wood"], "wood"), (["--trials", "ten"], "ten"),
                                        (["--cof-offset", "0.01"], "cof-offset"),
                                        (["--push-distances", "0.04,x"], "'x'"), (["--workers", "0"], "workers"),
                                        (["--shape", "polygon:0,0,0.1,0.1,0.1,0,0,0.1"], "not a simple polygon"),
                                        (["--goal", "0.1,0.5,0"], "outside the workspace"),
                                        (["--task", "turn", "--goal", "0.1,0.1,0"], "not both")])
def test_bad_input_exits_2_naming_it(tmp_path, capsys, argv, word):
    out = tmp_path / "bad.sqlite"
    assert run_cli("campaign", "--out", str(out), *argv, *FAST) == 2
    assert word in capsys.readouterr().err
    assert not out.exists()


def test_unreachable_dask_scheduler_is_bad_input(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(runner, "DASK_CONNECT_TIMEOUT", 2.0)
    rc = run_cli("campaign", "--out", str(tmp_path / "d.sqlite"), "--trials", "1", "--materials", "paper",
                 "--methods", "baseline", "--dask", "tcp://127.0.0.1:1", *FAST)
    assert rc == 2
    assert "Dask scheduler" in capsys.readouterr().err


def test_a_turn_campaign_over_two_shapes(tmp_path):
    out = tmp_path / "turn.sqlite"
    assert run_cli("campaign", "--out", str(out), "--trials", "1", "--materials", "paper", "--methods", "sampling",
                   "--costs", "distance", "--workers", "1", "--task", "turn", "--shape", "box:0.10x0.15",
                   "--shape", "polygon:-0.05,-0.05,0.07,-0.05,-0.05,0.07", *FAST) == 0
    trials = stored_records(out)
    assert len(trials) == 2
    goals = {tuple(round(v, 6) for v in r["goal"]) for r in trials.values()}
    assert goals == {(0.1, 0.1, round(1.5707963267948966, 6))}
    assert sorted(r["symmetry_order"] for r in trials.values()) == [1, 2]
    from pushlab.experiments.tables import effect_tables

    store = ResultStore.open(out)
    try:
        by_shape = effect_tables(store.trials())["shape"]
    finally:
        store.close()
    assert sorted(row[0] for row in by_shape["rows"]) == ["box:0.10x0.15", "polygon:-0.05,-0.05,0.07,-0.05,-0.05,0.07"]
