"""Parameter sweeps, in parallel over the machine's cores, with a progress bar on stderr."""

from __future__ import annotations

import multiprocessing
import os
import sys
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from typing import TypeVar

T = TypeVar("T")
R = TypeVar("R")


def _progress(done: int, total: int, label: str) -> None:
    if not sys.stderr.isatty():
        return
    width = 30
    filled = int(width * done / max(total, 1))
    sys.stderr.write(f"\r{label} [{'#' * filled}{'.' * (width - filled)}] {done}/{total}")
    if done == total:
        sys.stderr.write("\n")
    sys.stderr.flush()


def sweep(
    fn: Callable[[T], R],
    points: Sequence[T],
    processes: int | None = None,
    label: str = "sweep",
) -> list[R]:
    """Evaluate ``fn`` at every point, in order.

    Args:
        fn: A picklable (module-level) function of one point.
        points: The points.
        processes: Worker processes (default: the number of cores, at most the points);
            1 runs in this process.
        label: Progress-bar label (shown on a terminal only).
    """
    n = len(points)
    processes = min(processes or os.cpu_count() or 1, n) if n else 1
    out: list[R] = []
    if processes <= 1:
        for k, p in enumerate(points):
            out.append(fn(p))
            _progress(k + 1, n, label)
        return out
    # spawn, not fork: Pinocchio's batched calls start OpenMP threads, and a forked child of a
    # threaded process can deadlock
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=processes, mp_context=ctx) as pool:
        for k, r in enumerate(pool.map(fn, points, chunksize=max(1, n // (4 * processes)))):
            out.append(r)
            _progress(k + 1, n, label)
    return out
