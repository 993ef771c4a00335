"""--threads on campaign (per worker), demo and bench: the same trials for any count, bad counts refused."""

from __future__ import annotations

import pytest
from helpers import FAST, run_cli, stored_records

from pushlab.experiments.config import CampaignConfig
from pushlab.experiments.runner import run_campaign
from pushlab.experiments.store import ResultStore
from pushlab.models.threads import MIN_CHUNK, get_threads, set_threads


@pytest.fixture(autouse=True)
def _one_thread_after():
    yield
    set_threads(1)


def test_worker_threads_give_the_same_trials(tmp_path):
    # 101 candidates x 20 samples: batches of several chunks, so two threads really split them.
    cfg = CampaignConfig(materials=("paper",), methods=("sampling",), costs=("distance",), trials=2, seed=4,
                         world="model", samples=20, max_pushes=4)
    assert 101 * cfg.samples >= 2 * MIN_CHUNK
    runs = {}
    for label, workers, threads in (("one", 1, 1), ("pool", 2, 2), ("inproc", 1, 3)):
        store = ResultStore.create(tmp_path / f"{label}.sqlite", resume=False)
        run_campaign(cfg, store, workers=workers, progress=False, threads=threads)
        store.close()
        runs[label] = stored_records(tmp_path / f"{label}.sqlite")
    assert len(runs["one"]) == 2
    assert runs["pool"] == runs["one"] and runs["inproc"] == runs["one"]
    assert get_threads() == 3  # the in-process run used its threads


@pytest.mark.parametrize("command, extra", [("campaign", ["--out", "OUT", *FAST]), ("demo", ["--out", "OUT"]),
                                            ("bench", [])])
@pytest.mark.parametrize("bad", ["0", "two", "1.5"])
def test_bad_threads_exit_2_naming_it(tmp_path, capsys, command, extra, bad):
    out = tmp_path / "out"
    argv = [str(out) if a == "OUT" else a for a in extra]
    assert run_cli(command, *argv, "--threads", bad) == 2
    err = capsys.readouterr().err.strip()
    assert "--threads" in err and repr(bad) in err and len(err.splitlines()) == 1
    assert not out.exists()
