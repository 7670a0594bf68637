"""The study protocol and registry (pinleg.studies.base): the report and the CLI use only it."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from conftest import mech

from pinleg.app import report
from pinleg.model.registry import bundled_robots
from pinleg.studies import STUDIES, Animation, Finding, Study
from pinleg.studies.base import describe
from pinleg.studies.findings import Check


def test_every_study_is_registered_with_its_robot():
    assert list(STUDIES) == [
        "seed000",
        "seed001",
        "seed002",
        "seed003",
        "seed004",
        "design000",
        "design001",
    ]
    for name, study in STUDIES.items():
        assert isinstance(study, Study) and study.name == name
        assert study.robot in bundled_robots()
        assert study.summary and study.description
        assert study.make_settings(quick=True) != study.make_settings()


@dataclass(frozen=True)
class _Settings:
    n: int = 3

    @classmethod
    def quick(cls) -> _Settings:
        return cls(n=2)


@dataclass(frozen=True)
class _Results:
    value: float


def test_a_new_study_reaches_the_report_through_the_protocol_alone(tmp_path, monkeypatch):
    """A study whose results have none of the built-in studies' attributes still reports."""

    def write(r: _Results, out: Path) -> list[Path]:
        out.mkdir(parents=True, exist_ok=True)
        path = out / "data.csv"
        path.write_text(f"{r.value}\n")
        return [path]

    q0 = np.tile(mech("ostrich_leg").q0, (2, 1))
    fake = Study(
        "toy",
        "999",
        "ostrich_leg",
        *describe("A toy study.\n\nIt checks the protocol."),
        settings=_Settings,
        run=lambda s, processes=None: _Results(float(s.n)),
        write=write,
        findings=lambda r: [
            Finding.judge("claim", f"measured {r.value:g}", [Check("computed", True)])
        ],
        animation=lambda r: Animation("ostrich_leg", q0 + 0.0, 0.1),
    )
    monkeypatch.setitem(STUDIES, "toy", fake)
    index = report.write_report(tmp_path, quick=True, studies=["toy"])
    page = index.read_text()
    assert "toy: A toy study." in page and "measured 2" in page  # quick settings reached run
    assert (tmp_path / "toy" / "walk.html").exists()


def test_every_study_settings_table_renders():
    """The report's parameter table takes every study's settings, nested tuples too."""
    for study in STUDIES.values():
        for quick in (False, True):
            settings = study.make_settings(quick)
            table = report._settings_html(settings)
            assert table.count("<tr>") == 1 + len(dataclasses.fields(settings))
    assert report._value_text(((0.1, 0.05), (0.2, 0.1))) == "((0.1, 0.05), (0.2, 0.1))"
    assert report._value_text("spline") == "spline" and report._value_text(True) == "True"
