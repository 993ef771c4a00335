"""Faults around the campaign and its store: bad --out, foreign or damaged stores, a second writer, another
configuration on --resume, kill -9 and Ctrl-C (no process left behind), reading without write access."""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest
from helpers import FAST, run_cli

from pushlab.experiments.store import ResultStore

TINY = ["--trials", "1", "--materials", "paper", "--methods", "baseline", *FAST]
SLOW = ["--trials", "50", "--materials", "paper,acrylic,cotton,rubber", "--methods", "sampling", "--costs", "distance",
        "--workers", "2", "--seed", "5", *FAST]


def _refused(capsys, argv, needle) -> str:
    assert run_cli(*argv) == 2
    err = capsys.readouterr().err
    assert needle in err, err
    assert len(err.strip().splitlines()) == 1, err
    return err


@pytest.fixture(scope="module")
def store_path(tmp_path_factory) -> Path:
    """A finished one-trial store (baseline, ModelWorld)."""
    path = tmp_path_factory.mktemp("store") / "r.sqlite"
    assert run_cli("campaign", "--out", str(path), *TINY) == 0
    return path


def _copy(store_path: Path, tmp_path: Path, sql: str | None = None, params=()) -> Path:
    copy = tmp_path / "copy.sqlite"
    shutil.copy(store_path, copy)
    if sql:
        conn = sqlite3.connect(copy)
        with conn:
            conn.execute(sql, params)
        conn.close()
    return copy


def test_campaign_refuses_bad_out_paths(tmp_path, capsys):
    a_file = tmp_path / "file"
    a_file.write_text("x")
    _refused(capsys, ["campaign", "--out", str(tmp_path), "--resume", *TINY], "is a folder: expected a file path")
    _refused(capsys, ["campaign", "--out", "/nonexistent/r.sqlite", *TINY], "folder '/nonexistent' does not exist")
    _refused(capsys, ["campaign", "--out", str(a_file / "r.sqlite"), *TINY], "is a file")
    assert not Path("/nonexistent").exists()


def test_resume_refuses_a_foreign_sqlite_file(tmp_path, capsys):
    foreign = tmp_path / "other.sqlite"
    conn = sqlite3.connect(foreign)
    conn.execute("CREATE TABLE songs (title TEXT)")
    conn.close()
    before = foreign.read_bytes()
    _refused(capsys, ["campaign", "--out", str(foreign), "--resume", *TINY], "is not a pushlab campaign store")
    assert foreign.read_bytes() == before


def test_resume_with_another_configuration_is_refused_naming_it(store_path, tmp_path, capsys):
    copy = _copy(store_path, tmp_path)
    before = ResultStore.open(copy)
    rows = len(before.done_keys())
    before.close()
    err = _refused(capsys, ["campaign", "--out", str(copy), "--resume", *TINY, "--seed", "3"],
                   "with another configuration")
    assert "seed 3 here, 0 in the store" in err
    err = _refused(capsys, ["campaign", "--out", str(copy), "--resume", *TINY[:-len(FAST)], *FAST[:-1],
                            "--materials", "rubber", "--no-progress"], "materials")
    after = ResultStore.open(copy)
    assert len(after.done_keys()) == rows and after.meta()["campaign"]["seed"] == 0
    after.close()


def test_a_second_campaign_on_one_store_is_refused(store_path, tmp_path, capsys):
    copy = _copy(store_path, tmp_path)
    running = ResultStore.create(copy, resume=True)  # holds the writer's lock, as a running campaign does
    try:
        _refused(capsys, ["campaign", "--out", str(copy), "--resume", *TINY], "in use by another running campaign")
    finally:
        running.close()
    assert run_cli("campaign", "--out", str(copy), "--resume", *TINY) == 0  # the lock went with its holder


def test_a_refused_fresh_campaign_leaves_no_file(tmp_path, capsys, monkeypatch):
    from pushlab.experiments import runner

    monkeypatch.setattr(runner, "DASK_CONNECT_TIMEOUT", 1.0)
    out = tmp_path / "d.sqlite"
    _refused(capsys, ["campaign", "--out", str(out), "--dask", "tcp://127.0.0.1:1", *TINY], "Dask scheduler")
    assert not out.exists()


@pytest.mark.parametrize("sql, params, needle", [
    ("UPDATE trials SET result = ?", ("{not json",), "is not valid JSON"),
    ("UPDATE trials SET result = ?", ("{}",), "lacks cell_hash, trial_index, record"),
    ("UPDATE trials SET cell_hash = ?", ("0123456789abcdef",), "names cell '0123456789abcdef', which the store"),
    ("UPDATE trials SET result = replace(result, '\"final_true_distance\": ', '\"final_true_distance\": NaN, "
     "\"x\": ')", (), "holds a non-finite number at record.final_true_distance"),
    ("DELETE FROM trials", (), "holds no trials yet: nothing to report"),
    ("UPDATE trials SET result = json_set(result, '$.record.pushes', 'x')", (),
     "record.pushes is not a list of the right kind"),
    ("UPDATE trials SET result = json_set(result, '$.record.pushes', json('[1, 2]'))", (),
     "record.pushes is not a list of the right kind"),
    ("UPDATE cells SET config = json_remove(config, '$.method')", (), "lacks method: the store is damaged"),
    ("UPDATE meta SET value = ?", ("{",), "a meta row is not valid JSON"),
])
def test_report_refuses_damaged_rows_and_creates_nothing(store_path, tmp_path, capsys, sql, params, needle):
    copy = _copy(store_path, tmp_path, sql, params)
    out = tmp_path / "report"
    _refused(capsys, ["report", str(copy), "--out", str(out)], needle)
    assert not out.exists()


def test_report_refuses_truncated_or_overwritten_files_and_bad_outs(store_path, tmp_path, capsys):
    data = store_path.read_bytes()
    truncated = tmp_path / "truncated.sqlite"
    truncated.write_bytes(data[: len(data) // 3])
    out = tmp_path / "report"
    _refused(capsys, ["report", str(truncated), "--out", str(out)], "truncated.sqlite")
    overwritten = tmp_path / "overwritten.sqlite"
    overwritten.write_bytes(os.urandom(len(data)))
    _refused(capsys, ["report", str(overwritten), "--out", str(out)], "is not an SQLite file")
    assert not out.exists()
    a_file = tmp_path / "taken"
    a_file.write_text("precious")
    _refused(capsys, ["report", str(store_path), "--out", str(a_file)], "is an existing file: expected a folder")
    _refused(capsys, ["report", str(store_path), "--out", str(a_file / "sub")], "cannot be created")
    assert a_file.read_text() == "precious"


def _without_override() -> list[str]:
    """A command prefix running the child without root's power to ignore file modes, when the tests run as
    root: the child keeps root's identity (so it can read the checkout and its .venv wherever they are, a
    0700 home folder included) but loses CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH and CAP_FOWNER, so a
    read-only folder and file are as read-only to it as to any user."""
    if os.geteuid() != 0:
        return []
    setpriv = shutil.which("setpriv")
    if setpriv is None:
        pytest.skip("running as root without setpriv (util-linux): cannot drop root's file-mode override")
    return [setpriv, "--bounding-set=-dac_override,-dac_read_search,-fowner", "--"]


@pytest.mark.parametrize("journal", ["delete", "wal"])  # wal: an older store, or one whose campaign was killed
def test_report_reads_a_store_in_a_read_only_folder(store_path, journal):
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        folder = root / "readonly"
        folder.mkdir()
        store = folder / "r.sqlite"
        shutil.copy(store_path, store)
        conn = sqlite3.connect(store)
        assert conn.execute(f"PRAGMA journal_mode={journal}").fetchone()[0] == journal
        conn.close()
        before = store.read_bytes()
        out = root / "out"
        out.mkdir()
        os.chmod(out, 0o777)
        os.chmod(root, 0o755)
        os.chmod(store, 0o444)
        os.chmod(folder, 0o555)
        try:
            proc = subprocess.run([*_without_override(), sys.executable, "-m", "pushlab.cli", "report", str(store),
                                   "--out", str(out / "report"), "--json"], capture_output=True, text=True, cwd=out,
                                  env={**os.environ, "MPLCONFIGDIR": str(out / ".mpl"), "HOME": str(out)})
        finally:
            os.chmod(folder, 0o755)
        assert proc.returncode == 0, proc.stderr
        assert json.loads(proc.stdout)["overall"]["trials"] == 1
        assert sorted(p.name for p in folder.iterdir()) == ["r.sqlite"] and store.read_bytes() == before


def _children(pid: int) -> list[int]:
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def _start_campaign(out: Path) -> tuple[subprocess.Popen, list[int]]:
    proc = subprocess.Popen([sys.executable, "-m", "pushlab.cli", "campaign", "--out", str(out), *SLOW],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    workers: list[int] = []
    while len(workers) < 2 and time.monotonic() < deadline:
        # the spawn context's resource tracker is a child too; the workers are the ones running Python trials
        workers = [p for p in _children(proc.pid) if "spawn_main" in Path(f"/proc/{p}/cmdline").read_text()]
        time.sleep(0.1)
    assert len(workers) == 2, "the pool's two workers must have started"
    return proc, workers


def _gone_within(pids: list[int], seconds: float) -> bool:
    deadline = time.monotonic() + seconds
    while any(_alive(p) for p in pids) and time.monotonic() < deadline:
        time.sleep(0.1)
    return not any(_alive(p) for p in pids)


def test_kill_9_of_the_campaign_leaves_no_worker_behind(tmp_path):
    proc, workers = _start_campaign(tmp_path / "k.sqlite")
    time.sleep(1.0)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    proc.stdout.close()
    proc.stderr.close()
    gone = _gone_within(workers, 10.0)
    left = [p for p in workers if _alive(p)]
    for p in left:  # a failing run must not leave them running either
        os.kill(p, signal.SIGKILL)
    assert gone, f"workers {left} outlived the campaign"


def test_ctrl_c_prints_the_stored_count_and_the_resume_command(tmp_path):
    out = tmp_path / "c.sqlite"
    proc, workers = _start_campaign(out)
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr
    line = [s for s in stderr.splitlines() if "interrupted" in s]
    assert len(line) == 1 and "trials are stored in" in line[0] and "--resume" in line[0]
    stored = int(line[0].split("interrupted; ")[1].split(" of ")[0])
    assert stored == len(ResultStore.open(out).done_keys())
    assert _gone_within(workers, 10.0)


@pytest.mark.parametrize("argv, needle", [
    (["--trials", "1000000000"], "--trials must be between 1 and 10000"),
    (["--workers", "100000"], "--workers must be between 1 and 256"),
    (["--samples", "0"], "--samples must be between 1 and 10000"),
])
def test_sizes_that_would_allocate_by_input_are_refused(tmp_path, capsys, argv, needle):
    out = tmp_path / "big.sqlite"
    _refused(capsys, ["campaign", "--out", str(out), *TINY, *argv], needle)
    assert not out.exists()


def test_the_report_opens_with_a_summary_and_the_overall_table_beside_the_thesis(store_path, tmp_path):
    out = tmp_path / "report"
    assert run_cli("report", str(store_path), "--out", str(out)) == 0
    page = (out / "report.html").read_text()
    summary = page.index("class='summary'")
    assert summary < page.index("<h2>Overall</h2>") < page.index("<h2>Tables</h2>")
    assert "1 trials stored" in page[summary:summary + 200]
    overall = page[page.index("<h2>Overall</h2>"):page.index("<h2>Tables</h2>")]
    assert "<table class='overall'>" in overall and "<pre>" not in overall and "{" not in overall
    assert "<th>thesis</th>" in overall and "49.3 % / 73.7 %" in overall  # Table 4.7's published rates
    assert re.search(r"\bnan\b", (out / "report.md").read_text(), re.IGNORECASE) is None
