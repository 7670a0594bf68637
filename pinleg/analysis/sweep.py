"""Parameter sweeps on any executor, with a progress bar, that resume after an interruption.

:func:`sweep` evaluates a function at every point of a list and returns the results in the
points' order, whatever runs them: this process, local worker processes (the default, over
the machine's cores), or any ``concurrent.futures.Executor`` (a Dask cluster's
``Client.get_executor()``). Each point's result depends on the point alone, so the results
are the same on every executor. A progress bar (tqdm: a terminal or a notebook) counts the
points done. With a ``checkpoint`` file every result is appended to it as it arrives; a
sweep run again with the same file computes only the points it lacks, so an interrupted
sweep keeps what it computed.
"""

from __future__ import annotations

import pickle
from collections.abc import Callable, Sequence
from concurrent.futures import Executor, Future, as_completed
from pathlib import Path
from typing import Any, TypeVar

from pinleg._api import keyword_only
from pinleg._parallel import cores, process_pool, progress_bar, stop
from pinleg.exceptions import InvalidInput

T = TypeVar("T")
R = TypeVar("R")


def _read_checkpoint(path: Path, keys: list[str]) -> dict[int, Any]:
    """The results a checkpoint holds, by point index.

    Raises:
        InvalidInput: The file holds a point this sweep does not have at that index (it
            belongs to another sweep).
    """
    done: dict[int, Any] = {}
    if not path.exists():
        return done
    with path.open("r+b") as f:
        while True:
            good = f.tell()
            try:
                index, key, result = pickle.load(f)
            except (EOFError, pickle.UnpicklingError, ValueError, TypeError, AttributeError):
                f.truncate(good)  # the end, or a record cut short by an interruption
                break
            if index >= len(keys) or keys[index] != key:
                raise InvalidInput(
                    "checkpoint",
                    f"{path} holds point {key} at index {index}, "
                    "which this sweep does not have: another "
                    "sweep's file",
                )
            done[index] = result
    return done


@keyword_only
def sweep(
    fn: Callable[[T], R],
    points: Sequence[T],
    *,
    processes: int | None = None,
    label: str = "sweep",
    executor: Executor | None = None,
    checkpoint: str | Path | None = None,
) -> list[R]:
    """Evaluate ``fn`` at every point; the results in the points' order.

    Args:
        fn: A picklable (module-level) function of one point.
        points: The points (their ``repr`` identifies them in a checkpoint).
        processes: Local worker processes when no executor is given (default: the number of
            cores, at most the points); 1 runs in this process.
        label: Progress-bar label.
        executor: Where the points run (instead of local processes).
        checkpoint: A file that keeps every result as it arrives; a sweep run again with it
            computes only the points it lacks.

    Raises:
        InvalidInput: A checkpoint written by another sweep.
    """
    n = len(points)
    keys = [repr(p) for p in points]
    path = None if checkpoint is None else Path(checkpoint)
    done = {} if path is None else _read_checkpoint(path, keys)
    todo = [k for k in range(n) if k not in done]
    bar = progress_bar(total=n, initial=len(done), desc=label)
    sink = None if path is None else path.open("ab")

    def keep(k: int, result: R) -> None:
        done[k] = result
        if sink is not None:
            pickle.dump((k, keys[k], result), sink)
            sink.flush()
        bar.update(1)

    try:
        workers = min(processes or cores(), len(todo)) if todo else 1
        if executor is None and workers <= 1:
            for k in todo:
                keep(k, fn(points[k]))
        elif executor is not None:
            _run_on(executor, fn, points, todo, keep)
        else:
            with process_pool(workers) as pool:  # spawned, one BLAS thread each
                try:
                    _run_on(pool, fn, points, todo, keep)
                except BaseException:  # an interruption: end the workers, do not wait
                    stop(pool)
                    raise
    finally:
        bar.close()
        if sink is not None:
            sink.close()
    return [done[k] for k in range(n)]


def _run_on(
    executor: Executor,
    fn: Callable[[T], R],
    points: Sequence[T],
    todo: list[int],
    keep: Callable[[int, R], None],
) -> None:
    """Submit every point left, keep each result as it completes."""
    futures: dict[Future, int] = {executor.submit(fn, points[k]): k for k in todo}
    try:
        for future in as_completed(futures):
            keep(futures[future], future.result())
    finally:
        for future in futures:
            future.cancel()
