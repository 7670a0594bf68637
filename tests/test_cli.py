"""The command line: each command once on a small case; user errors are one line."""

from __future__ import annotations

import subprocess
import sys

from pinleg import cli


def test_demo_prints_a_table(capsys):
    assert cli.main(["demo", "ostrich_leg"]) == 0
    out = capsys.readouterr().out
    for key in ("loops (rows, rank)", "1 (3, 2)", "crank_O", "foot_E", "cond(J_p)"):
        assert key in out


def test_urdf_check_passes(capsys):
    assert cli.main(["urdf", "--check"]) == 0


def test_user_error_is_one_line_and_exit_2():
    proc = subprocess.run(
        [sys.executable, "-m", "pinleg.cli", "demo", "no_such_robot"],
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
