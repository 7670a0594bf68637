"""The user's first answers: the report fresh and from the cache, and the test suite.

Issue 29's figures in one place, measured in this run on this machine:

- ``pinleg report`` into a scratch folder with an empty results cache (every study
  computed, the main job of ``make demo`` without its install), then again with nothing
  changed (every study read back from the cache; target ≤ 30 s), each with its wall and CPU
  time (the children's included) and the per-study lines the report prints;
- the fast test suite as ``make test`` runs it (``pytest -m "not slow" -n auto``, no lint
  and no docs build), wall and CPU.

Run ``python benchmarks/bench_report.py [--quick] [--no-suite]`` (``--quick``: the coarse
studies, a minute or two). Figures, not tests; the full run takes as long as the demo and
the suite together, so run it alone on the machine: a second CPU-bound job changes every
number.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _timed(command: list[str], env: dict[str, str]) -> tuple[float, float, str]:
    """Wall and CPU time [s] of a command (its children's CPU included) and its output."""
    before = os.times()
    start = time.perf_counter()
    done = subprocess.run(command, env=env, cwd=ROOT, capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = os.times()
    cpu = (after.children_user - before.children_user) + (
        after.children_system - before.children_system
    )
    if done.returncode != 0:
        sys.exit(f"{' '.join(command)} failed (exit {done.returncode}):\n{done.stderr[-3000:]}")
    return wall, cpu, done.stdout


def _minutes(seconds: float) -> str:
    return (
        f"{int(seconds // 60)} min {seconds % 60:4.1f} s" if seconds >= 60 else f"{seconds:.1f} s"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="the coarse studies")
    parser.add_argument("--no-suite", action="store_true", help="leave the test suite out")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        env = {**os.environ, "PINLEG_CACHE_DIR": str(Path(scratch) / "cache")}
        report = [sys.executable, "-m", "pinleg.app.cli", "report", "--out"]
        report += [str(Path(scratch) / "report"), "--force"] + (["--quick"] if args.quick else [])
        what = "quick report" if args.quick else "report"
        fresh = _timed(report, env)
        cached = _timed(report, env)
        print(f"pinleg {what}, empty cache:  {_minutes(fresh[0])} wall, {_minutes(fresh[1])} CPU")
        for line in fresh[2].splitlines():
            if " done in " in line:
                print("   " + line.strip())
        print(
            f"pinleg {what}, nothing changed: {_minutes(cached[0])} wall, "
            f"{_minutes(cached[1])} CPU (target ≤ 30 s); studies read back from the cache: "
            f"{cached[2].count('(read from the cache)')}"
        )
    if not args.no_suite:
        suite = [sys.executable, "-m", "pytest", "-q", "-m", "not slow", "-n", "auto"]
        suite += ["--dist", "loadfile", "-p", "no:randomly", "tests"]
        with tempfile.TemporaryDirectory() as scratch:
            env = {**os.environ, "PINLEG_CACHE_DIR": scratch}
            wall, cpu, out = _timed(suite, env)
        last = out.strip().splitlines()[-1] if out.strip() else ""
        print(
            f"test suite (not slow, {os.cpu_count()} cores): {_minutes(wall)} wall, "
            f"{_minutes(cpu)} CPU: {last}"
        )


if __name__ == "__main__":
    main()
