"""``pinleg report``: every study, its figures, findings and 3D animations in one HTML page.

``DIR/index.html`` links everything it shows (figures as PNG, data as CSV/npz, the findings
as Markdown/JSON, 3D animations as self-contained meshcat pages in iframes), so the folder can
be opened with no server. Every number on the page comes from the code: computed by this run,
or read from the results cache (:mod:`pinleg.studies.cache`), which holds only what the
current code and robot files compute. The page opens with a summary: per study its verdict
counts, run time, and whether it was computed or read from the cache.

Studies run in parallel worker processes (``jobs``, default: the machine's cores), longest
first (by the last run's times), each worker with one BLAS/OpenMP thread; a study's own pool
(the points of its sweeps) may use every core, its processes single-threaded too, so the
machine runs a few single-threaded processes per core at most, never a multiple of the BLAS
threads. A line per study says when it starts (with the last run's time as an estimate) and
when it ends.
"""

from __future__ import annotations

import dataclasses
import html
import resource
import sys
import time
from collections import Counter
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, wait
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pinleg._parallel import cores, process_pool, stop
from pinleg._version import __version__
from pinleg.app.demo import run as demo_table
from pinleg.exceptions import InvalidInput, UnknownName
from pinleg.model.loader import load
from pinleg.model.registry import bundled_robots
from pinleg.studies import STUDIES, Study
from pinleg.studies.cache import ResultsCache, compute
from pinleg.studies.findings import Finding
from pinleg.viz import Viewer

_CSS = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1150px; color: #222; }
h1 { margin-bottom: 0.2em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: 0.2em; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
td, th { border: 1px solid #ccc; padding: 0.3em 0.6em; vertical-align: top; text-align: left; }
th { background: #f3f3f3; } img { max-width: 100%; border: 1px solid #eee; margin: 0.5em 0; }
.agree, .n-agree { background: #e3f6e3; } .n-disagree { background: #fbe3e3; }
.n-partly { background: #fff5d6; } td.num { text-align: right; }
.agree { background: #e3f6e3; } .disagree { background: #fbe3e3; } .partly { background: #fff5d6; }
iframe { width: 100%; height: 480px; border: 1px solid #ccc; }
pre { background: #f7f7f7; padding: 1em; }
"""


def _findings_html(rows: list[Finding]) -> str:
    out = [
        "<table><tr><th>claim (paper)</th><th>pinleg measures</th><th>verdict</th><th>why</th></tr>"
    ]
    for r in rows:
        out.append(
            f"<tr><td>{html.escape(r.claim)}</td><td>{html.escape(r.measured)}</td>"
            f"<td class='{html.escape(r.verdict)}'>{html.escape(r.verdict)}</td>"
            f"<td>{html.escape(r.why)}</td></tr>"
        )
    return "\n".join(out) + "</table>"


def _value_text(value: Any) -> str:
    """A setting as text: numbers with ``g``, tuples (nested too) in brackets."""
    if isinstance(value, tuple | list):
        return "(" + ", ".join(_value_text(v) for v in value) + ")"
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating | np.integer):
        return str(value)
    return f"{float(value):g}"


def _settings_html(settings: Any) -> str:
    rows = []
    for f in dataclasses.fields(settings):
        value = _value_text(getattr(settings, f.name))
        rows.append(f"<tr><td>{f.name}</td><td>{html.escape(value)}</td></tr>")
    return "<table><tr><th>parameter</th><th>value (SI)</th></tr>" + "".join(rows) + "</table>"


def _animation(study: Study, results: Any, out: Path) -> Path | None:
    """A 3D page of the study's main motion, if it has one."""
    anim = study.animation(results)
    if anim is None:
        return None
    with Viewer(load(anim.robot)) as view:  # its meshcat server ends with the page written
        view.animate(
            anim.q,
            dt=anim.dt,
            forces=dict(anim.forces),
            stance=dict(anim.stance),
            tau_act=anim.tau_act,
        )
        return view.save_html(out / "walk.html")


#: The verdicts a findings row can carry, in the summary's column order.
VERDICTS = ("agree", "partly", "disagree", "n/a")


@dataclass(frozen=True)
class Section:
    """One study's part of the report, as a worker returns it.

    Attributes:
        name: The study.
        html: Its section of the page.
        verdicts: How many findings rows carry each verdict.
        seconds: The study's computation time [s] (a cached result: the original run's).
        cached: Whether its results came from the cache.
        wall: This run's time for the study, writing its files included [s].
    """

    name: str
    html: str
    verdicts: dict[str, int]
    seconds: float
    cached: bool
    wall: float


def _section(
    name: str,
    quick: bool,
    out: Path,
    processes: int | None,
    cache_folder: str | None,
    refresh: bool,
) -> Section:
    """Compute (or read) one study and write its folder; what the index shows of it."""
    start = time.perf_counter()
    study = STUDIES[name]
    cache = None if cache_folder is None else ResultsCache(cache_folder)
    entry = compute(study, quick, processes, cache, refresh)
    folder = out / name
    files = study.write(entry.results, folder)
    anim = _animation(study, entry.results, folder)
    rows = study.findings(entry.results)
    parts = [f"<h2 id='{html.escape(name)}'>{html.escape(name)}: {html.escape(study.summary)}</h2>"]
    origin = "read from the results cache" if entry.cached else "computed by this run"
    parts.append(f"<p><em>{_duration(entry.seconds)} of computation, {origin}.</em></p>")
    parts.append("".join(f"<p>{html.escape(p)}</p>" for p in study.description.split("\n\n")))
    parts.append("<h3>Findings</h3>" + _findings_html(rows))
    parts.append("<h3>Figures</h3>")
    parts += [f"<img src='{name}/{f.name}' alt='{f.stem}'>" for f in files if f.suffix == ".png"]
    if anim is not None:
        parts.append(f"<h3>3D animation</h3><iframe src='{name}/{anim.name}'></iframe>")
    parts.append("<h3>Parameters</h3>" + _settings_html(study.make_settings(quick)))
    data = sorted(p.name for p in folder.iterdir() if p.suffix in (".csv", ".npz", ".json", ".md"))
    parts.append(
        "<h3>Data</h3><ul>"
        + "".join(f"<li><a href='{name}/{d}'>{d}</a></li>" for d in data)
        + "</ul>"
    )
    counts = Counter(r.verdict for r in rows)
    return Section(
        name,
        "\n".join(parts),
        {v: counts.get(v, 0) for v in VERDICTS},
        entry.seconds,
        entry.cached,
        time.perf_counter() - start,
    )


def _robots_section() -> str:
    return (
        "<h2 id='robots'>Robots</h2><pre>"
        + html.escape(demo_table(list(bundled_robots())))
        + "</pre>"
    )


def _duration(seconds: float) -> str:
    """``12.3 s``, ``4 min 05 s``."""
    if seconds < 60:
        return f"{seconds:.1f} s"
    minutes, rest = divmod(round(seconds), 60)
    return f"{minutes} min {rest:02d} s"


def _expected(study: Study, last: float | None) -> float:
    """A study's expected run time [s]: its last run here, else its typical full run.

    Only the order matters: quick runs keep the full runs' order.
    """
    if last is not None:
        return last
    return study.typical or 0.0


def _summary_html(sections: list[Section], jobs: int, wall: float, quick: bool) -> str:
    head = "".join(f"<th>{v}</th>" for v in VERDICTS)
    rows = []
    for s in sections:
        cells = "".join(
            f"<td class='num{' n-' + v if s.verdicts[v] else ''}'>{s.verdicts[v]}</td>"
            for v in VERDICTS
        )
        origin = "cache" if s.cached else "computed"
        rows.append(
            f"<tr><td><a href='#{html.escape(s.name)}'>{html.escape(s.name)}</a></td>"
            f"<td>{html.escape(STUDIES[s.name].summary)}</td>{cells}"
            f"<td class='num'>{_duration(s.seconds)}</td><td>{origin}</td></tr>"
        )
    return (
        f"<h2>Summary</h2><p>pinleg {__version__} on a machine with {cores()} cores, "
        f"{jobs} worker process{'es' if jobs > 1 else ''}; the report took "
        f"{_duration(wall)}{' (quick mode: coarse grids)' if quick else ''}.</p>"
        f"<table><tr><th>study</th><th>reproduces</th>{head}<th>run time</th>"
        f"<th>results</th></tr>" + "".join(rows) + "</table>"
    )


def _say(line: str) -> None:
    """Print a progress line, on a terminal first clearing the line of a worker's bar.

    The bars write to stderr, the same terminal: the line would start inside a bar.
    """
    if sys.stdout.isatty() and sys.stderr.isatty():
        sys.stderr.write("\r\033[K")
        sys.stderr.flush()
    print(line, flush=True)


def write_report(
    out: str | Path,
    quick: bool = False,
    studies: list[str] | None = None,
    *,
    jobs: int | None = None,
    cache: bool = True,
    cache_dir: str | Path | None = None,
    progress: Callable[[str], None] | None = _say,
) -> Path:
    """Run the studies and write ``out/index.html``.

    Args:
        out: Output folder (created).
        quick: Coarse study grids (a check that everything runs, not the results).
        studies: Which studies (default: all of :data:`pinleg.studies.STUDIES`).
        jobs: Studies run at once in worker processes (default: the machine's cores; 1 runs
            them in this process).
        cache: Read results from the cache when it holds them; False recomputes every study
            (and replaces its entry).
        cache_dir: The cache's folder (default: :func:`pinleg.studies.cache.default_folder`).
        progress: Called with one line per study as it starts and as it ends (None: quiet).

    Returns:
        The path of ``index.html``.

    Raises:
        UnknownName: A study that is not registered.
        InvalidInput: ``jobs`` below 1.
    """
    names = list(studies or STUDIES)
    for name in names:
        if name not in STUDIES:
            raise UnknownName("study", name, STUDIES)
    if jobs is not None and jobs < 1:
        raise InvalidInput("jobs", f"must be at least 1, got {jobs}")
    say = progress or (lambda line: None)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    store = ResultsCache(cache_dir)
    folder = str(store.folder)
    jobs = min(jobs or cores(), max(1, len(names)))
    # A study's own pool (its sweep's points) may use every core: the longest study (seed
    # 004, whose points are independent optimizations) would otherwise run its points one by
    # one on one core while the other workers, done with the short studies, sit idle. The
    # processes are single-threaded (one BLAS/OpenMP thread each), so while another study
    # runs the OS shares the cores between a few processes instead of multiplying threads.
    processes = cores()
    # longest first (by the last run's times, else the study's typical time), so the last
    # study to finish is a short one
    last = {n: store.last_time(STUDIES[n], quick) for n in names}
    order = sorted(names, key=lambda n: -_expected(STUDIES[n], last.get(n)))
    start = time.perf_counter()
    say(
        f"pinleg report: {len(names)} {'quick ' if quick else ''}stud"
        f"{'ies' if len(names) != 1 else 'y'} on {jobs} worker process"
        f"{'es' if jobs > 1 else ''} ({cores()} cores); results cache "
        f"{folder if cache else 'not read (--no-cache)'}"
    )

    def started(name: str) -> None:
        seconds = last.get(name)
        estimate = f" (last run {_duration(seconds)})" if seconds is not None else ""
        say(f"  {name} started{estimate}")

    def finished(s: Section) -> None:
        counts = ", ".join(f"{s.verdicts[v]} {v}" for v in VERDICTS if s.verdicts[v])
        origin = "read from the cache" if s.cached else "computed"
        say(f"  {s.name} done in {_duration(s.wall)} ({origin}): {counts or 'no findings'}")

    args = (quick, out, processes, folder, not cache)
    done: dict[str, Section] = {}
    if jobs == 1:
        for name in order:
            started(name)
            done[name] = _section(name, *args)
            finished(done[name])
        robots = _robots_section()
    else:
        with process_pool(jobs) as pool:
            try:
                robots_job = pool.submit(_robots_section)
                queue = list(order)
                running: dict[Future, str] = {}
                while queue or running:
                    while queue and len(running) < jobs:
                        name = queue.pop(0)
                        running[pool.submit(_section, name, *args)] = name
                        started(name)
                    ready, _ = wait(running, return_when=FIRST_COMPLETED)
                    for future in ready:
                        section = future.result()
                        del running[future]
                        done[section.name] = section
                        finished(section)
                robots = robots_job.result()
            except BaseException:
                stop(pool)  # a worker ends its own pool and meshcat servers on SIGTERM
                raise
    sections = [done[n] for n in names]
    wall = time.perf_counter() - start
    page = [
        f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>pinleg report</title>"
        f"<style>{_CSS}</style></head><body>",
        f"<h1>pinleg report</h1><p>pinleg {__version__}. Every number on this page was "
        "computed by pinleg's code: by this run, or read from the results cache, which holds "
        "only what the current code and robot files compute"
        + (" (quick mode: coarse grids)." if quick else ".")
        + "</p>",
        _summary_html(sections, jobs, wall, quick),
        *(s.html for s in sections),
        robots,
        "</body></html>",
    ]
    index = out / "index.html"
    index.write_text("\n".join(page))
    usage = [resource.getrusage(who) for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)]
    cpu = sum(u.ru_utime + u.ru_stime for u in usage)
    say(f"wrote {index} in {_duration(wall)} ({_duration(cpu)} of CPU time)")
    return index
