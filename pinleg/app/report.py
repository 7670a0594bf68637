"""``pinleg report``: every study, its figures, findings and 3D animations in one HTML page.

``DIR/index.html`` links everything it shows (figures as PNG, data as CSV/npz, the findings
as Markdown/JSON, 3D animations as self-contained meshcat pages in iframes), so the folder can
be opened with no server. Every number on the page comes from the run that wrote it.
"""

from __future__ import annotations

import dataclasses
import html
from pathlib import Path
from typing import Any

import numpy as np

from pinleg._version import __version__
from pinleg.app.demo import run as demo_table
from pinleg.exceptions import UnknownName
from pinleg.model.loader import load
from pinleg.model.registry import bundled_robots
from pinleg.studies import STUDIES, Study
from pinleg.studies.findings import Finding
from pinleg.viz import Viewer

_CSS = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1150px; color: #222; }
h1 { margin-bottom: 0.2em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: 0.2em; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
td, th { border: 1px solid #ccc; padding: 0.3em 0.6em; vertical-align: top; text-align: left; }
th { background: #f3f3f3; } img { max-width: 100%; border: 1px solid #eee; margin: 0.5em 0; }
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
    view = Viewer(load(anim.robot))
    view.animate(
        anim.q, dt=anim.dt, forces=dict(anim.forces), stance=dict(anim.stance), tau_act=anim.tau_act
    )
    return view.save_html(out / "walk.html")


def write_report(out: str | Path, quick: bool = False, studies: list[str] | None = None) -> Path:
    """Run the studies and write ``out/index.html``.

    Args:
        out: Output folder (created).
        quick: Coarse study grids (a check that everything runs, not the results).
        studies: Which studies (default: all of :data:`pinleg.studies.STUDIES`).

    Returns:
        The path of ``index.html``.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    parts = [
        f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>pinleg report</title>"
        f"<style>{_CSS}</style></head><body>",
        f"<h1>pinleg report</h1><p>pinleg {__version__}. Every number on this page was "
        "computed by the run that wrote it"
        + (" (quick mode: coarse grids)." if quick else ".")
        + "</p>",
    ]
    for name in studies or list(STUDIES):
        if name not in STUDIES:
            raise UnknownName("study", name, STUDIES)
        study = STUDIES[name]
        settings = study.make_settings(quick)
        results = study.run(settings)
        folder = out / name
        files = study.write(results, folder)
        anim = _animation(study, results, folder)
        parts.append(f"<h2>{html.escape(name)}: {html.escape(study.summary)}</h2>")
        parts.append(
            "".join(f"<p>{html.escape(p)}</p>" for p in study.description.split("\n\n"))
        )
        parts.append("<h3>Findings</h3>" + _findings_html(study.findings(results)))
        parts.append("<h3>Figures</h3>")
        parts += [
            f"<img src='{name}/{f.name}' alt='{f.stem}'>" for f in files if f.suffix == ".png"
        ]
        if anim is not None:
            parts.append(f"<h3>3D animation</h3><iframe src='{name}/{anim.name}'></iframe>")
        parts.append("<h3>Parameters</h3>" + _settings_html(settings))
        data = sorted(
            p.name for p in folder.iterdir() if p.suffix in (".csv", ".npz", ".json", ".md")
        )
        parts.append(
            "<h3>Data</h3><ul>"
            + "".join(f"<li><a href='{name}/{d}'>{d}</a></li>" for d in data)
            + "</ul>"
        )
    table = demo_table(list(bundled_robots()))
    parts.append("<h2>Robots</h2><pre>" + html.escape(table) + "</pre>")
    parts.append("</body></html>")
    index = out / "index.html"
    index.write_text("\n".join(parts))
    return index
