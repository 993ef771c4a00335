"""The campaign on a real Dask cluster (a `dask scheduler` and two `dask worker` processes started here):
the same records as a local process pool, a worker killed with kill -9 mid-campaign loses no trial and repeats no
stored one, and an address where something that is not Dask answers is refused with one line, no store."""

from __future__ import annotations

import http.server
import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from helpers import stored_records

from pushlab.experiments.config import CampaignConfig
from pushlab.experiments.runner import run_campaign, trial_key
from pushlab.experiments.store import ResultStore

DASK = Path(sys.executable).with_name("dask")
CFG = CampaignConfig(materials=("paper",), methods=("baseline", "sampling"), costs=("distance",), trials=4, seed=5,
                     world="model", samples=5, max_pushes=6)
START_LIMIT_S = 120  # a hang guard for the cluster's start, not a speed check


@pytest.fixture
def cluster(tmp_path):
    """(scheduler address, {worker address: its process}) of a scheduler and two single-thread workers."""
    env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
    info = tmp_path / "scheduler.json"
    procs = [subprocess.Popen([str(DASK), "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                               "--scheduler-file", str(info)], env=env, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)]
    try:
        deadline = time.monotonic() + START_LIMIT_S
        while not (info.exists() and info.read_text().strip()):
            assert time.monotonic() < deadline and procs[0].poll() is None, "the dask scheduler did not start"
            time.sleep(0.2)
        address = json.loads(info.read_text())["address"]
        for _ in range(2):
            procs.append(subprocess.Popen([str(DASK), "worker", address, "--nthreads", "1", "--no-nanny",
                                           "--no-dashboard"], env=env, stdout=subprocess.DEVNULL,
                                          stderr=subprocess.DEVNULL))
        from distributed import Client

        with Client(address, timeout=30) as client:
            client.wait_for_workers(2, timeout=START_LIMIT_S)
            pids = client.run(os.getpid)
        by_pid = {p.pid: p for p in procs[1:]}
        yield address, {addr: by_pid[pid] for addr, pid in pids.items()}
    finally:
        for proc in procs:
            proc.kill()
            proc.wait()


def test_a_worker_killed_mid_campaign_loses_no_trial_and_repeats_no_stored_one(tmp_path, cluster):
    from distributed import Client

    address, workers = cluster
    reference = ResultStore.create(tmp_path / "pool.sqlite", resume=False)
    run_campaign(CFG, reference, workers=2, progress=False)
    reference.close()

    def memory_keys(dask_scheduler) -> dict:  # run on the scheduler (nested: pickled by value)
        return {ws.address: len(ws.has_what) for ws in dask_scheduler.workers.values()}

    def finished_runs(dask_scheduler) -> dict:  # {task key: times it finished computing}
        runs: dict = {}
        for t in dask_scheduler.transition_log:
            if t.start == "processing" and t.finish == "memory":
                runs[t.key] = runs.get(t.key, 0) + 1
        return runs

    stored_before_kill: list[str] = []
    killed: list[str] = []
    with Client(address, timeout=30) as watcher:
        def kill_a_worker_after_two(result: dict) -> None:
            if killed:
                return
            stored_before_kill.append(trial_key(result["cell_hash"], result["trial_index"]))
            if len(stored_before_kill) == 2:  # kill -9 the worker holding most results (any, when none holds one)
                held = watcher.run_on_scheduler(memory_keys)
                victim = max(workers, key=lambda addr: held.get(addr, 0))
                workers[victim].send_signal(signal.SIGKILL)
                workers[victim].wait()
                killed.append(victim)

        store = ResultStore.create(tmp_path / "dask.sqlite", resume=False)
        counts = run_campaign(CFG, store, dask_address=address, progress=False, on_result=kill_a_worker_after_two)
        store.close()
        runs = watcher.run_on_scheduler(finished_runs)

    assert killed and counts == {"total": 8, "skipped": 0, "ran": 8}
    assert stored_records(tmp_path / "dask.sqlite") == stored_records(tmp_path / "pool.sqlite")  # none lost
    assert {key: runs[key] for key in stored_before_kill} == {key: 1 for key in stored_before_kill}  # none redone


class _Silent(threading.Thread):
    """A listener that accepts connections and never says a word."""

    def __init__(self):
        super().__init__(daemon=True)
        self.sock = socket.create_server(("127.0.0.1", 0))
        self.port, self.conns = self.sock.getsockname()[1], []

    def run(self):
        while True:
            try:
                self.conns.append(self.sock.accept()[0])
            except OSError:
                return

    def close(self):
        self.sock.close()


class _Garbage(_Silent):
    """A listener that answers every connection with bytes that are not a Dask frame (a frame header that
    claims an absurd size made an older client try to allocate exabytes)."""

    def run(self):
        while True:
            try:
                conn = self.sock.accept()[0]
            except OSError:
                return
            conn.sendall(b"\xff" * 64)
            self.conns.append(conn)


class _Http(threading.Thread):
    """An HTTP server (it answers a Dask handshake with a 400 page)."""

    def __init__(self):
        super().__init__(daemon=True)
        self.server = http.server.HTTPServer(("127.0.0.1", 0), http.server.BaseHTTPRequestHandler)
        self.port = self.server.server_address[1]

    def run(self):
        self.server.serve_forever()

    def close(self):
        self.server.shutdown()
        self.server.server_close()


@pytest.mark.parametrize("peer, why", [
    (_Silent, "nothing answered Dask's handshake within 1 s (a scheduler listens at tcp://HOST:8786 by default)"),
    (_Http, "nothing answered Dask's handshake within 1 s (a scheduler listens at tcp://HOST:8786 by default)"),
    (_Garbage, "ValueError: "),
])
def test_a_peer_that_is_not_dask_is_refused_with_one_line_and_no_store(tmp_path, peer, why):
    server = peer()
    server.start()
    out = tmp_path / "campaign.sqlite"
    code = ("import sys; from pushlab.experiments import runner; runner.DASK_CONNECT_TIMEOUT = 1.0; "
            "from pushlab.cli import main; sys.exit(main(sys.argv[1:]))")
    try:
        proc = subprocess.run([sys.executable, "-c", code, "campaign", "--out", str(out), "--trials", "1",
                               "--materials", "paper", "--methods", "baseline", "--world", "model", "--no-progress",
                               "--dask", f"tcp://127.0.0.1:{server.port}"],
                              capture_output=True, text=True, timeout=START_LIMIT_S)  # a hang guard
    finally:
        server.close()
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(
        f"pushlab campaign: error: no Dask scheduler at 'tcp://127.0.0.1:{server.port}': {why}"), lines
    assert proc.stdout == "" and list(tmp_path.iterdir()) == []
