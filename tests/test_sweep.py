"""Sweeps on any executor, resumable from a checkpoint (pinleg.analysis.sweep)."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import pytest

from pinleg.analysis import sweep
from pinleg.exceptions import InvalidInput


def _square(x: float) -> float:
    return x * x


class _Flaky:
    """Counts its calls; raises at one point (an interruption)."""

    def __init__(self, fail_at: float | None = None):
        self.calls: list[float] = []
        self.fail_at = fail_at

    def __call__(self, x: float) -> float:
        if x == self.fail_at:
            raise KeyboardInterrupt
        self.calls.append(x)
        return x * x


def test_the_results_are_in_order_on_every_executor():
    points = [3.0, 1.0, 2.0, 5.0, 4.0]
    expected = [9.0, 1.0, 4.0, 25.0, 16.0]
    assert sweep(_square, points, processes=1) == expected
    assert sweep(_square, points, processes=2) == expected  # local spawned processes
    with ThreadPoolExecutor(3) as pool:
        assert sweep(_square, points, executor=pool) == expected


def test_an_interrupted_sweep_resumes_from_its_checkpoint(tmp_path):
    points = [0.5, 1.0, 1.5, 2.0, 2.5]
    checkpoint = tmp_path / "sweep.pkl"
    first = _Flaky(fail_at=2.0)
    with pytest.raises(KeyboardInterrupt):
        sweep(first, points, processes=1, checkpoint=checkpoint)
    assert first.calls == [0.5, 1.0, 1.5]  # kept in the file
    again = _Flaky()
    assert sweep(again, points, processes=1, checkpoint=checkpoint) == [p * p for p in points]
    assert again.calls == [2.0, 2.5]  # only what was missing
    done = _Flaky()
    assert sweep(done, points, processes=1, checkpoint=checkpoint) == [p * p for p in points]
    assert done.calls == []
    with pytest.raises(InvalidInput, match="another sweep"):
        sweep(_square, [7.0, 8.0], processes=1, checkpoint=checkpoint)


def test_a_record_cut_short_is_recomputed(tmp_path):
    checkpoint = tmp_path / "sweep.pkl"
    sweep(_square, [1.0, 2.0], processes=1, checkpoint=checkpoint)
    data = checkpoint.read_bytes()
    checkpoint.write_bytes(data[:-3])  # the last record half-written
    again = _Flaky()
    assert sweep(again, [1.0, 2.0], processes=1, checkpoint=checkpoint) == [1.0, 4.0]
    assert again.calls == [2.0]
    last = _Flaky()  # the broken record was cut off, the new one kept
    assert sweep(last, [1.0, 2.0], processes=1, checkpoint=checkpoint) == [1.0, 4.0]
    assert last.calls == []


def _captured(code: str, terminal: bool) -> bytes:
    """What a Python process running ``code`` writes to its stderr: a fresh pseudo-terminal
    (it reports no size, like ``script``'s) or a pipe."""
    import os
    import pty
    import subprocess
    import sys

    if not terminal:
        done = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, check=True, timeout=120
        )
        return done.stderr
    master, slave = pty.openpty()
    try:
        subprocess.run([sys.executable, "-c", code], stderr=slave, check=True, timeout=120)
    finally:
        os.close(slave)
    out = b""
    while True:
        try:
            chunk = os.read(master, 4096)
        except OSError:  # the other end is closed: everything is read
            break
        if not chunk:
            break
        out += chunk
    os.close(master)
    return out


def test_a_progress_bar_shows_on_a_terminal_of_no_size_and_not_on_a_pipe():
    """tqdm hides every bar on a terminal that reports 0 x 0 (``script -q -c "make demo"``,
    the issue's own check, showed no bar at all); pinleg's bars take 80 columns there."""
    code = (
        "from pinleg._parallel import progress_bar\n"
        "b = progress_bar(total=2, desc='the bar')\n"
        "b.update(2)\n"
        "b.close()\n"
    )
    assert b"the bar" in _captured(code, terminal=True)
    assert b"the bar" not in _captured(code, terminal=False)
