"""Run a campaign's pending trials in-process, on a local process pool, or on a Dask cluster.

Every trial is `run_trial(cell_dict, index)`, a pure function, so where it runs
never changes its numbers. Results come back to this process, which alone
writes them to the store, one transaction per trial, as they finish.

Local workers die with this process: they ask Linux for SIGKILL when their
parent dies (prctl PR_SET_PDEATHSIG), so a `kill -9` of the campaign leaves
none behind; they ignore Ctrl-C, which this process handles (it stops them).
"""

from __future__ import annotations

import ctypes
import multiprocessing
import os
import signal
import sys
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor, as_completed

from tqdm import tqdm

from pushlab.errors import PushlabError
from pushlab.experiments.config import CampaignConfig
from pushlab.experiments.outcomes import final_distances
from pushlab.experiments.store import ResultStore
from pushlab.experiments.trial import run_trial
from pushlab.models.threads import set_threads

# One BLAS/OpenMP thread per worker: the pool is the parallelism (the machine is shared).
DASK_CONNECT_TIMEOUT = 5.0  # s to reach the scheduler before giving up
_PR_SET_PDEATHSIG = 1  # from <linux/prctl.h>

_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS")


def _single_threaded() -> None:
    for name in _THREAD_VARS:
        os.environ.setdefault(name, "1")


def run_campaign(config: CampaignConfig, store: ResultStore, workers: int = 1, dask_address: str | None = None,
                 progress: bool = True, on_result: Callable[[dict], None] | None = None, threads: int = 1) -> dict:
    """Run every trial of `config` not yet in `store`; returns counts {"total", "skipped", "ran"}.
    threads: threads per worker for the models' batches (`pushlab.models.threads`; same numbers for any)."""
    if workers < 1:
        raise PushlabError(f"--workers must be at least 1, got {workers}")
    cells = config.cells()
    store.add_cells(cells)
    done = store.done_keys()
    everything = config.trials_list()
    pending = [(c.to_dict(), i) for c, i in everything if (c.hash, i) not in done]
    client = _dask_client(dask_address) if dask_address else None  # an unreachable scheduler fails here, first
    bar = tqdm(total=len(everything), initial=len(everything) - len(pending), file=sys.stderr, unit="trial",
               disable=not progress, dynamic_ncols=True, desc="campaign")
    ok = [0, 0]  # successes (true pose <= 0.05), trials finished in this run

    def finish(result: dict) -> None:
        store.write_trial(result)
        _, true_d = final_distances(result["record"])
        ok[0] += int(true_d <= 0.05)
        ok[1] += 1
        bar.update(1)
        bar.set_postfix_str(f"success(true<=0.05) {ok[0]}/{ok[1]}")
        if on_result is not None:
            on_result(result)

    try:
        if client is not None:
            _run_dask(pending, client, finish, threads)
        elif workers == 1 or len(pending) <= 1:
            set_threads(threads)
            for cell_dict, index in pending:
                finish(run_trial(cell_dict, index))
        else:
            _run_pool(pending, workers, finish, threads)
    finally:
        bar.close()
    return {"total": len(everything), "skipped": len(everything) - len(pending), "ran": ok[1]}


def _worker_init(parent_pid: int, threads: int) -> None:
    """In each pool worker: die with the parent (even on its kill -9), leave Ctrl-C to the parent, and run
    the models' batches on `threads` threads."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if sys.platform.startswith("linux"):
        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    if os.getppid() != parent_pid:  # the parent died before the request took effect
        os._exit(1)
    set_threads(threads)


def _run_pool(pending, workers: int, finish, threads: int) -> None:
    _single_threaded()
    ctx = multiprocessing.get_context("spawn")  # no forked MuJoCo or thread state
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_worker_init,
                               initargs=(os.getpid(), threads))
    futures = [pool.submit(run_trial, cell_dict, index) for cell_dict, index in pending]
    try:
        for fut in as_completed(futures):
            finish(fut.result())
    except BaseException:
        # Interrupted or failed: stop at once rather than wait for the running trials to finish.
        running = list((getattr(pool, "_processes", None) or {}).values())  # no public way to stop them
        for proc in running:
            proc.kill()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown()


def _trial_on_threads(cell_dict: dict, index: int, threads: int) -> dict:
    """`run_trial` with the models' batches on `threads` threads (a Dask worker's process)."""
    set_threads(threads)
    return run_trial(cell_dict, index)


def _dask_client(address: str):
    """A client of the Dask scheduler at `address`; PushlabError within DASK_CONNECT_TIMEOUT when none answers."""
    try:
        from distributed import Client
    except ImportError:  # pragma: no cover - distributed is a dependency
        raise PushlabError("--dask needs the 'distributed' package") from None
    try:
        return Client(address, timeout=DASK_CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as exc:
        raise PushlabError(f"cannot reach the Dask scheduler at {address!r}: {exc}") from None


def _run_dask(pending, client, finish, threads: int) -> None:
    from distributed import as_completed as dask_completed

    try:
        futures = [client.submit(_trial_on_threads, cell_dict, index, threads, pure=False)
                   for cell_dict, index in pending]
        for fut in dask_completed(futures):
            finish(fut.result())
    finally:
        client.close()
