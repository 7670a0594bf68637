"""The report's runner: the results cache, per-study progress, worker processes, signals."""

from __future__ import annotations

import dataclasses
import multiprocessing
import multiprocessing.queues
import os
import pickle
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest
from test_studies import _Settings  # the toy study's settings

from pinleg.app import report
from pinleg.exceptions import InvalidInput, UnknownName
from pinleg.studies import STUDIES, Finding, ResultsCache, Study
from pinleg.studies.base import describe
from pinleg.studies.cache import compute, source_hash
from pinleg.studies.findings import Check

ROOT = Path(__file__).resolve().parent.parent


calls: list[int] = []


def _run(settings: _Settings, processes: int | None = None) -> dict:
    calls.append(settings.n)
    return {"value": settings.n}


def _toy() -> Study:
    return Study(
        "toy",
        "999",
        "ostrich_leg",
        *describe("A toy study.\n\nIt checks the cache."),
        settings=_Settings,
        run=_run,
        write=lambda r, out: (out.mkdir(parents=True, exist_ok=True), [])[1],
        findings=lambda r: [
            Finding.judge("c", f"v {r['value']}", [Check("computed", True)]),
            Finding.judge("d", "x", [Check("computed", False)]),
        ],
    )


def test_a_study_is_computed_once_then_read_back(tmp_path):
    cache, toy = ResultsCache(tmp_path), _toy()
    calls.clear()
    first = compute(toy, True, cache=cache)
    again = compute(toy, True, cache=cache)
    assert (first.cached, again.cached) == (False, True) and calls == [2]
    assert again.results == first.results and again.seconds == pytest.approx(first.seconds)
    full = compute(toy, False, cache=cache)  # other settings: another key
    assert not full.cached and calls == [2, 3]
    fresh = compute(toy, True, cache=cache, refresh=True)
    assert not fresh.cached and calls == [2, 3, 2]
    # one entry per study and mode; the last run's time is kept for the estimates
    assert len(list((tmp_path / "studies").glob("toy-quick-*.pkl"))) == 1
    assert cache.last_time(toy, True) == pytest.approx(fresh.seconds, abs=1e-3)


def _slow_run(settings: _Settings, processes: int | None = None) -> dict:
    with open(os.environ["TOY_RUNS"], "a") as f:
        f.write("run\n")
    time.sleep(1.0)
    return {"value": settings.n}


def _compute_in_child(folder: str, out: multiprocessing.queues.Queue) -> None:
    toy = dataclasses.replace(_toy(), run=_slow_run)
    out.put(compute(toy, True, cache=ResultsCache(folder)).cached)


def test_two_processes_asking_for_one_entry_compute_it_once(tmp_path, monkeypatch):
    """The second waits on the first's lock and reads its entry (the docs build beside the
    tests asks for the quick studies the tests compute)."""
    monkeypatch.setenv("TOY_RUNS", str(tmp_path / "runs.txt"))
    ctx = multiprocessing.get_context("fork")
    out = ctx.Queue()
    children = [ctx.Process(target=_compute_in_child, args=(str(tmp_path), out)) for _ in "ab"]
    for c in children:
        c.start()
    for c in children:
        c.join(30)
    assert sorted(out.get(timeout=5) for _ in children) == [False, True]
    assert (tmp_path / "runs.txt").read_text() == "run\n"


def test_a_damaged_entry_is_recomputed(tmp_path):
    cache, toy = ResultsCache(tmp_path), _toy()
    compute(toy, True, cache=cache)
    (entry,) = (tmp_path / "studies").glob("toy-quick-*.pkl")
    entry.write_bytes(b"not a pickle")
    calls.clear()
    assert not compute(toy, True, cache=cache).cached and calls == [2]
    with entry.open("rb") as f:
        assert pickle.load(f)[1] == {"value": 2}


def test_the_key_follows_settings_version_and_source(tmp_path, monkeypatch):
    cache, toy = ResultsCache(tmp_path), _toy()
    key = cache.key(toy, _Settings())
    assert key == cache.key(toy, _Settings()) != cache.key(toy, _Settings(n=4))
    assert len(source_hash()) == 64
    monkeypatch.setattr("pinleg.studies.cache.source_hash", lambda: "edited")
    assert cache.key(toy, _Settings()) != key


def test_the_longest_study_starts_first_on_a_first_run(tmp_path, monkeypatch):
    """With no run to go by, the studies' typical times order them; then the last run's."""
    import dataclasses

    monkeypatch.setitem(STUDIES, "toy", _toy())
    monkeypatch.setitem(STUDIES, "long", dataclasses.replace(_toy(), name="long", typical=500.0))
    lines: list[str] = []
    kw = {"quick": True, "studies": ["toy", "long"], "jobs": 1, "cache_dir": tmp_path / "c"}
    report.write_report(tmp_path / "r", progress=lines.append, **kw)
    assert [x for x in lines if x.endswith("started")] == ["  long started", "  toy started"]
    assert report._expected(STUDIES["long"], 3.0) == 3.0  # a run here wins over the hint


def test_the_report_says_per_study_what_it_runs_and_sums_it_up(tmp_path, monkeypatch):
    monkeypatch.setitem(STUDIES, "toy", _toy())
    lines: list[str] = []
    out = tmp_path / "r"
    report.write_report(
        out, quick=True, studies=["toy"], jobs=1, cache_dir=tmp_path / "c", progress=lines.append
    )
    assert lines[1] == "  toy started" and lines[2].startswith("  toy done in ")
    assert "(computed): 1 agree, 1 disagree" in lines[2]
    page = (out / "index.html").read_text()
    assert "<h2>Summary</h2>" in page and "<a href='#toy'>toy</a>" in page and "computed" in page
    lines.clear()
    report.write_report(
        out, quick=True, studies=["toy"], jobs=1, cache_dir=tmp_path / "c", progress=lines.append
    )
    assert lines[1].startswith("  toy started (last run ") and "(read from the cache)" in lines[2]
    assert "read from the results cache" in (out / "index.html").read_text()
    with pytest.raises(UnknownName):
        report.write_report(out, studies=["nope"])
    with pytest.raises(InvalidInput):
        report.write_report(out, studies=["toy"], jobs=0)


def _report_command(out: Path, cache: Path, *extra: str) -> list[str]:
    return [
        sys.executable,
        "-m",
        "pinleg.app.cli",
        "report",
        "--quick",
        "--out",
        str(out),
        "--studies",
        "seed001,seed000",
        *extra,
    ]


def test_two_workers_run_the_studies_and_a_rerun_reads_the_cache(tmp_path):
    """``--no-cache`` computes both studies on two workers whatever the session's results
    cache (``make test``'s, where it gives one) holds, and stores them: a second report
    into the same folder is refused without ``--force`` before any work, and with it reads
    both from the cache."""
    cache = os.environ.get("PINLEG_CACHE_DIR") or str(tmp_path / "cache")
    env = {**os.environ, "PINLEG_CACHE_DIR": cache}
    out = tmp_path / "r"

    def report(*extra: str) -> subprocess.CompletedProcess:
        return subprocess.run(
            _report_command(out, tmp_path, *extra),
            env=env,
            cwd=ROOT,
            capture_output=True,
            text=True,
            timeout=600,
        )

    fresh = report("--jobs", "2", "--no-cache")
    assert fresh.returncode == 0, fresh.stderr
    assert "on 2 worker processes" in fresh.stdout and fresh.stdout.count("(computed)") == 2
    for name in ("seed000", "seed001"):
        assert f"  {name} started" in fresh.stdout and f"  {name} done in " in fresh.stdout
    refused = report()
    assert refused.returncode == 2 and "pass --force" in refused.stderr  # before any work
    assert "started" not in refused.stdout
    again = report("--jobs", "2", "--force")
    assert again.returncode == 0 and again.stdout.count("(read from the cache)") == 2
    assert "started (last run " in again.stdout


def test_sigterm_ends_the_report_its_workers_their_pools_and_servers_at_once(tmp_path):
    """SIGTERM in the middle of a long study whose own pool is busy: the report exits within
    seconds and leaves no worker, pool process or meshcat server behind (a finished study's
    server was left running; a study waiting on its pool's long task kept the report alive)."""
    env = {**os.environ, "PINLEG_CACHE_DIR": str(tmp_path / "cache")}
    command = [
        sys.executable,
        "-m",
        "pinleg.app.cli",
        "report",
        "--quick",
        "--out",
        str(tmp_path / "r"),
        "--studies",
        "seed004,seed001",
        "--jobs",
        "2",
        "--no-cache",
    ]
    proc = subprocess.Popen(command, env=env, cwd=ROOT, stdout=subprocess.PIPE, text=True)
    assert proc.stdout is not None
    seen: set[int] = set()
    finished = False
    deadline = time.monotonic() + 180
    while time.monotonic() < deadline:
        tree = psutil.Process(proc.pid).children(recursive=True)
        seen |= {c.pid for c in tree}
        # seed004's own pool: grandchildren of the report
        pool = [c for c in tree if c.ppid() != proc.pid]
        if finished and len(pool) >= 2:
            break
        line = proc.stdout.readline()
        finished = finished or "seed001 done in" in line
    assert finished and seen, "no study finished, or no pool started"
    proc.send_signal(signal.SIGTERM)
    start = time.monotonic()
    proc.wait(timeout=60)
    assert time.monotonic() - start < 30
    time.sleep(1.0)
    alive = [
        p
        for p in seen
        if psutil.pid_exists(p) and psutil.Process(p).status() != psutil.STATUS_ZOMBIE
    ]
    assert alive == []
