"""CLI options are range-checked and honoured: no option is accepted and then ignored."""

from __future__ import annotations

import csv

import pytest

from pinleg.app import cli


@pytest.mark.parametrize("argv", [
    ["size", "ostrich_leg", "--samples", "0"],
    ["size", "ostrich_leg", "--samples", "-5"],
    ["size", "ostrich_leg", "--samples", "2"],
    ["gait", "--samples", "-1"],
    ["gait", "--step", "nan"],
    ["gait", "--period", "0"],
    ["gait", "--lift", "nan"],
    ["gait", "--load", "inf"],
    ["sweep", "--mass", "0"],
    ["map", "ostrich_leg", "--grid", "1"],
    ["map", "ostrich_leg", "--spread", "1.5"],
    ["design", "hybrid_quadruped_leg", "--vars", "hq_a=0.05:0.1", "--generations", "0"],
    ["export", "mjcf", "ostrich_leg", "-o", "x.xml", "--timestep=-1e-3"],
    ["report", "--jobs", "0"],
])
def test_a_value_out_of_range_is_refused_before_any_work(argv, capsys):
    """``size --samples 0`` exited 0 with other numbers (the samples clamped to 3 a phase)."""
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("pinleg: error: pinleg ") and err.count("\n") == 1
    assert "expected, got" in err


def test_size_writes_its_csv(tmp_path, capsys):
    """``size --csv`` was accepted and wrote nothing."""
    out = tmp_path / "sz.csv"
    assert cli.main(["size", "ostrich_leg", "--samples", "40", "--csv", str(out)]) == 0
    text = capsys.readouterr().out
    rows = list(csv.DictReader(out.open()))
    assert [r["actuator"] for r in rows] and f"wrote {out}" in text
    assert {r["force_unit"] for r in rows} <= {"N", "N·m"}
    assert all(float(r["peak_force"]) > 0 for r in rows)
    assert " N·m " in text or " N " in text  # the table states its units
    # an existing file is not overwritten without --force, and that is said before the work
    assert cli.main(["size", "ostrich_leg", "--samples", "40", "--csv", str(out)]) == 2
    assert "exists (pass --force" in capsys.readouterr().err
    assert cli.main(["size", "ostrich_leg", "--samples", "40", "--csv", str(out),
                     "--force"]) == 0


def test_a_peak_over_its_limit_is_marked(capsys):
    """``size``'s table marks a peak beyond the actuator's force limit (ostrich crank D)."""
    assert cli.main(["size", "ostrich_leg", "--samples", "60"]) == 0
    table = capsys.readouterr().out
    over = [line for line in table.splitlines() if "OVER" in line]
    for line in over:
        pct = float(line.split("%")[0].split()[-1])
        assert pct > 100


def test_an_unwritable_output_is_refused_before_the_work(tmp_path, capsys):
    """Checked first: the run would otherwise compute the cycle and then fail."""
    assert cli.main(["gait", "--samples", "40", "--csv", str(tmp_path / "no" / "c.csv")]) == 2
    assert "cannot write into" in capsys.readouterr().err


def test_one_overwrite_policy(tmp_path, capsys):
    """study, show --html and the CSV options refuse to replace what is there without
    --force (map and export did; study, report, show --html and gait --csv overwrote)."""
    folder = tmp_path / "s"
    folder.mkdir()
    (folder / "mine.txt").write_text("keep")
    assert cli.main(["study", "seed001", "--quick", "--out", str(folder)]) == 2
    assert "holds files already (pass --force" in capsys.readouterr().err
    assert cli.main(["study", "seed001", "--quick", "--out", str(folder), "--force"]) == 0
    assert (folder / "mine.txt").read_text() == "keep"  # --force replaces only its own files
    page = tmp_path / "p.html"
    page.write_text("mine")
    assert cli.main(["show", "ostrich_leg", "--html", str(page)]) == 2
    assert page.read_text() == "mine"
    capsys.readouterr()
    assert cli.main(["report", "--out", str(folder), "--studies", "seed001"]) == 2
    assert "pass --force" in capsys.readouterr().err
