"""The command line: each command once on a small case; user errors are one line."""

from __future__ import annotations

import subprocess
import sys

from pinleg.app import cli


def test_demo_prints_a_table(capsys):
    assert cli.main(["demo", "ostrich_leg"]) == 0
    out = capsys.readouterr().out
    for key in ("loops (rows, rank)", "1 (3, 2)", "crank_O", "foot_E", "cond(J_p)"):
        assert key in out


def test_urdf_check_passes(capsys):
    assert cli.main(["urdf", "--check"]) == 0


def test_user_error_is_one_line_and_exit_2():
    proc = subprocess.run(
        [sys.executable, "-m", "pinleg.app.cli", "demo", "no_such_robot"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert proc.stderr.strip().count("\n") == 0
    assert proc.stderr.startswith("pinleg: error: unknown robot 'no_such_robot'")
    assert "Traceback" not in proc.stderr


def test_help_has_examples(capsys):
    try:
        cli.main(["--help"])
    except SystemExit as exc:
        assert exc.code == 0
    assert "pinleg urdf --check" in capsys.readouterr().out


def test_gait_command(tmp_path, capsys):
    csv = tmp_path / "cycle.csv"
    assert (
        cli.main(
            ["gait", "--gait", "lateral", "--step", "0.1", "--samples", "40", "--csv", str(csv)]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "cyl8" in out and "peak" in out
    assert csv.read_text().startswith("t [s],phase,stance")


def test_sweep_command(tmp_path, capsys):
    csv = tmp_path / "sweep.csv"
    assert (
        cli.main(
            [
                "sweep",
                "--param",
                "lift",
                "--values",
                "0.03,0.06",
                "--samples",
                "30",
                "--csv",
                str(csv),
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "eta_positive" in out and "0.0300" in out
    assert len(csv.read_text().strip().splitlines()) == 3  # header and two rows
    assert cli.main(["sweep", "--param", "period", "--values", "0.8,1.2", "--samples", "30"]) == 0
    out = capsys.readouterr().out
    rows = [line.split() for line in out.splitlines()[1:3]]
    # (the peaks are set by the quasi-static 1200 N stance load, so they barely move with it)
    assert [r[0] for r in rows] == ["0.8000", "1.2000"] and all(len(r) == 5 for r in rows)


def test_bad_arguments_are_one_line(capsys):
    assert cli.main(["sweep", "--values", "a,b"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("pinleg: error: --values") and err.count("\n") == 1
    assert cli.main(["gait", "--robot", "nowhere_leg"]) == 2
    assert "unknown robot 'nowhere_leg'" in capsys.readouterr().err
    assert cli.main(["gait", "--step", "5.0", "--samples", "20"]) == 2  # far out of reach
    assert "outside the workspace" in capsys.readouterr().err
