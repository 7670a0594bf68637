"""Worker processes that share the machine's cores instead of multiplying their threads.

Every process pool pinleg starts (sweeps, design searches, the report's studies) comes from
:func:`process_pool`. Its workers are spawned (not forked: Pinocchio's batched calls start
OpenMP threads, and a forked child of a threaded process can deadlock) and each runs
:func:`limit_threads` first, so BLAS and OpenMP use one thread per worker: ``n`` workers on
``n`` cores, not ``n`` workers times ``n`` BLAS threads. Oversubscribed, a 7 x 7 solve took
3-7 ms instead of 16 µs, and a loaded machine doubled the CPU time of the whole report.
"""

from __future__ import annotations

import atexit
import multiprocessing
import os
import signal
from concurrent.futures import ProcessPoolExecutor
from typing import Any

#: Environment variables the usual BLAS and OpenMP runtimes read for their thread count.
THREAD_VARIABLES = (
    "OMP_NUM_THREADS",
    "OPENBLAS_NUM_THREADS",
    "MKL_NUM_THREADS",
    "BLIS_NUM_THREADS",
    "VECLIB_MAXIMUM_THREADS",
    "NUMEXPR_NUM_THREADS",
)


def _exit_on_sigterm(signum: int, frame: object) -> None:
    """End this worker now, and what it started.

    That is its own pool's workers (which do the same with theirs) and, through the
    ``atexit`` handlers, meshcat's server processes.

    Not ``sys.exit``: a pool worker would catch the ``SystemExit`` as its task's failure and
    go on, and a study waiting on its own pool's long task would keep the report alive.
    """
    for child in multiprocessing.active_children():
        child.terminate()
    atexit._run_exitfuncs()
    os._exit(128 + signum)


def limit_threads() -> None:
    """Pin this process's BLAS and OpenMP pools to one thread (a worker's initializer).

    Also makes SIGTERM exit through Python, so the worker's own children (a meshcat server)
    are ended by their ``atexit`` handlers.
    """
    for var in THREAD_VARIABLES:
        os.environ[var] = "1"  # runtimes loaded later, and this worker's own children
    from threadpoolctl import threadpool_limits

    threadpool_limits(1)  # runtimes already loaded (numpy's BLAS)
    signal.signal(signal.SIGTERM, _exit_on_sigterm)


def process_pool(workers: int) -> ProcessPoolExecutor:
    """``workers`` spawned worker processes, one BLAS/OpenMP thread each."""
    return ProcessPoolExecutor(
        max_workers=max(1, workers),
        mp_context=multiprocessing.get_context("spawn"),
        initializer=limit_threads,
    )


def stop(pool: ProcessPoolExecutor) -> None:
    """End a pool's workers now, on an interruption.

    Queued tasks are cancelled and running ones terminated, instead of ``shutdown`` waiting
    for a long task to finish.
    """
    workers = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in workers:
        proc.terminate()


def cores() -> int:
    """The cores this process may run on (its affinity mask where the OS has one)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - macOS, Windows
        return max(1, os.cpu_count() or 1)


def progress_bar(**kwargs: Any) -> Any:
    """A tqdm bar (terminal or notebook; off when stderr is not a terminal), or a stand-in.

    ``kwargs`` go to ``tqdm`` (``total``, ``desc``, ...); ``disable=None`` and
    ``leave=False`` unless given. A terminal that reports no size (a pseudo-terminal such as
    ``script``'s, where tqdm hides every bar) gets 80 columns and 24 rows. Worker processes
    share the parent's terminal, so their bars show too.
    """
    try:
        from tqdm.auto import tqdm  # noqa: PLC0415 (optional: pinleg[studies])
    except ImportError:
        return _NoBar()
    kwargs.setdefault("disable", None)
    kwargs.setdefault("leave", False)
    try:
        size = os.get_terminal_size(2)
    except OSError:  # not a terminal: tqdm turns itself off
        size = None
    if size is not None and size.columns == 0:  # tqdm would hide every bar
        kwargs.setdefault("ncols", 80)
    if size is not None and size.lines == 0:
        kwargs.setdefault("nrows", 24)
    return tqdm(**kwargs)


class _NoBar:
    """Stands in for a tqdm bar where tqdm is not installed (``pinleg[studies]`` has it)."""

    def update(self, n: int = 1) -> None:
        """Count nothing."""

    def set_postfix_str(self, s: str = "") -> None:
        """Show nothing."""

    def close(self) -> None:
        """Nothing to close."""
