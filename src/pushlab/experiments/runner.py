"""Run a campaign's pending trials in-process, on a local process pool, or on a Dask cluster.

Every trial is `run_trial(cell_dict, index)`, a pure function, so where it runs
never changes its numbers. Results come back to this process, which alone
writes them to the store, one transaction per trial, as they finish.

Local workers die with this process: they ask Linux for SIGKILL when their
parent dies (prctl PR_SET_PDEATHSIG), so a `kill -9` of the campaign leaves
none behind; they ignore Ctrl-C, which this process handles (it stops them).
"""

from __future__ import annotations

import asyncio
import ctypes
import multiprocessing
import os
import signal
import sys
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor, as_completed

from tqdm import tqdm

from pushlab.errors import PushlabError, PushlabFault
from pushlab.experiments.config import CampaignConfig, Cell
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
    """A client of the Dask scheduler at `address`, after `check_dask_scheduler`; PushlabError when it fails."""
    check_dask_scheduler(address)
    from distributed import Client

    try:
        return Client(address, timeout=DASK_CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as exc:
        raise PushlabError(f"cannot reach the Dask scheduler at {address!r}: {exc}") from None


def check_dask_scheduler(address: str, timeout: float | None = None) -> None:
    """Refuse (PushlabError, within `timeout` s, DASK_CONNECT_TIMEOUT by default) an address where no Dask
    scheduler answers: nothing listening, a peer that never speaks (a silent listener, an HTTP server) or
    that speaks another protocol (garbage frames, a frame claiming exabytes). The check is Dask's own
    handshake and an `identity` request whose reply must say "Scheduler", under one deadline, in a thread
    of its own (so it also works when the caller runs an event loop)."""
    try:
        from distributed.comm import connect
    except ImportError:  # pragma: no cover - distributed is a dependency
        raise PushlabError("--dask needs the 'distributed' package") from None
    timeout = DASK_CONNECT_TIMEOUT if timeout is None else timeout

    async def identity():
        comm = await connect(address, timeout=timeout)
        try:
            await comm.write({"op": "identity", "reply": True})
            return await comm.read()
        finally:
            comm.abort()

    def probe():
        return asyncio.run(asyncio.wait_for(identity(), timeout))

    with ThreadPoolExecutor(1, thread_name_prefix="pushlab-dask-check") as pool:
        try:
            reply = pool.submit(probe).result()
        except TimeoutError:
            raise PushlabError(f"no Dask scheduler at {address!r}: nothing answered Dask's handshake within "
                               f"{timeout:g} s (a scheduler listens at tcp://HOST:8786 by default)") from None
        except Exception as exc:  # noqa: BLE001 - whatever a foreign peer makes the reader raise is a refusal
            raise PushlabError(f"no Dask scheduler at {address!r}: {type(exc).__name__}: "
                               f"{str(exc).splitlines()[0] if str(exc) else 'the peer does not speak Dask'}") from None
    if not isinstance(reply, dict) or reply.get("type") != "Scheduler":
        raise PushlabError(f"no Dask scheduler at {address!r}: the peer answered as "
                           f"{reply.get('type') if isinstance(reply, dict) else type(reply).__name__!r}, "
                           "not as a scheduler")


def trial_key(cell_hash: str, index: int) -> str:
    """The Dask task key of one trial: `trial-<cell hash>-<index>` (one task per trial of a run)."""
    return f"trial-{cell_hash}-{index}"


def _run_dask(pending, client, finish, threads: int) -> None:
    """Each trial a task; each result stored, then released at once, so a worker killed later holds no
    stored result the scheduler would compute again (and workers' memory stays flat). A task lost with its
    worker runs again on another; the cluster's failure to run one (KilledWorker, the scheduler gone)
    stops the campaign with a PushlabFault, the stored trials kept."""
    from distributed import KilledWorker
    from distributed import as_completed as dask_completed

    try:
        tasks = (client.submit(_trial_on_threads, cell_dict, index, threads,
                               key=trial_key(Cell.from_dict(cell_dict).hash, index))
                 for cell_dict, index in pending)  # no list of the futures: each is released once stored
        done = dask_completed(tasks, loop=client.loop)  # this client's loop, not the default client's
        for fut in done:
            try:
                result = fut.result()
            except (KilledWorker, OSError) as exc:
                raise PushlabFault(f"the Dask cluster stopped the campaign: {type(exc).__name__}: {exc}") from None
            finish(result)
            fut.release()
    finally:
        client.close()
