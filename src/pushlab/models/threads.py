"""How many threads the batched models spread one batch of pushes over (`--threads N`, default 1).

A batch is cut into contiguous chunks, each pushed by the model's compiled kernel on its own
thread (the kernels release the GIL). Every push is computed from its own inputs alone, so the
numbers are the same for any N. The setting is process-wide, like numba's thread count: the
commands set it once, a campaign in each worker process.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import TypeVar

from pushlab.errors import PushlabError
from pushlab.limits import MAX_THREADS

# Pushes per chunk at the least: a smaller batch (one prediction, a short filter update) is not worth a thread.
MIN_CHUNK = 512

T = TypeVar("T")

_threads = 1
_pool: ThreadPoolExecutor | None = None
_lock = threading.Lock()  # callers on several threads (a Dask worker's tasks) share one pool


def _forget_pool_in_child() -> None:
    """A forked child has none of the parent's pool threads: it starts its own when it needs one."""
    global _pool, _lock
    _pool, _lock = None, threading.Lock()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_forget_pool_in_child)


def set_threads(n: int) -> None:
    """Use n >= 1 threads for every later batch; bad n raises PushlabError naming it."""
    global _threads, _pool
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise PushlabError(f"--threads must be a whole number >= 1, got {n!r}")
    with _lock:
        if n != _threads and _pool is not None:
            _pool.shutdown()
            _pool = None
        _threads = n


def get_threads() -> int:
    """The number of threads a batch is spread over."""
    return _threads


def parse_threads(text) -> int:
    """`--threads`'s value (text or int) as an int in [1, MAX_THREADS]; bad input raises PushlabError naming it."""
    try:
        value = int(text)
    except (TypeError, ValueError):
        value = 0
    if value < 1 or str(value) != str(text).strip():
        raise PushlabError(f"--threads must be a whole number >= 1, got {text!r}")
    if value > MAX_THREADS:
        raise PushlabError(f"--threads must be between 1 and {MAX_THREADS}, got {value:,}")
    return value


def run_chunked(n: int, push_chunk: Callable[[int, int], T]) -> list[T]:
    """push_chunk(lo, hi) over contiguous chunks covering range(n), on up to get_threads() threads (this
    one included); the results in chunk order."""
    global _pool
    chunks = max(1, min(_threads, n // MIN_CHUNK))
    if chunks == 1:
        return [push_chunk(0, n)]
    bounds = [n * i // chunks for i in range(chunks + 1)]
    with _lock:
        if _pool is None:
            _pool = ThreadPoolExecutor(max_workers=_threads - 1, thread_name_prefix="pushlab-batch")
        pool = _pool
    futures = [pool.submit(push_chunk, lo, hi) for lo, hi in zip(bounds[1:-1], bounds[2:], strict=True)]
    return [push_chunk(bounds[0], bounds[1])] + [f.result() for f in futures]
