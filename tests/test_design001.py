"""The whole quadruped's trot against seed 000's prescribed gait (pinleg.studies.design001)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pinleg import dynamics as dyn
from pinleg import kinematics as kin
from pinleg import studies
from pinleg.model.loader import load
from pinleg.studies import design001


@pytest.fixture(scope="module")
def quick():
    return studies.results("design001", quick=True, processes=1)


def test_the_guess_is_the_prescribed_path_as_a_trot():
    """The prescribed trot: every pose on its loops, FL and HR fixed on the ground, the
    swing pair at the path's lift at mid-swing and a step ahead at its end, the body a
    step on; its mirror after the swing pair lands is the start with the pairs swapped."""
    m = load("hybrid_quadruped")
    s = design001.Settings()
    qs, vs = design001._prescribed_trot(m, s, np.array([0.0, 0.5, 1.0]))
    for q in qs:
        assert np.abs(kin.loop_residual(m, q)).max() <= 1e-8
    for foot in design001.STANCE:
        assert np.allclose(kin.foot_position(m, qs[0], foot), kin.foot_position(m, qs[2], foot))
        assert abs(kin.foot_position(m, qs[1], foot)[2]) <= 1e-8
    assert np.allclose(kin.foot_position(m, qs[0], "FL_foot"), 0.0, atol=1e-8)
    for foot in design001.SWING:
        assert kin.foot_position(m, qs[1], foot)[2] == pytest.approx(s.lift, abs=1e-6)
        moved = kin.foot_position(m, qs[2], foot) - kin.foot_position(m, qs[0], foot)
        assert moved == pytest.approx([2 * s.step, 0.0, 0.0], abs=1e-6)
    assert qs[2][0] - qs[0][0] == pytest.approx(s.step / s.duty / 2)
    rq, _ = dyn.mirror_twins(m, design001.TWINS)
    mirrored = rq @ qs[2]
    for a, b in (("FL_foot", "FR_foot"), ("HR_foot", "HL_foot")):
        ahead = kin.foot_position(m, mirrored, a) - kin.foot_position(m, mirrored, "FL_foot")
        start = kin.foot_position(m, qs[0], a) - kin.foot_position(m, qs[0], "FL_foot")
        assert ahead == pytest.approx(start, abs=1e-6), (a, b)


def test_the_supply_energy_is_the_cost_it_minimised(quick):
    """The reported supply energy (the sizing's flows on the trot's velocities) is the
    solve's objective but the small effort term, and the forces stay within what the
    prescribed gait's supply pressure can push or pull."""
    last = quick.solves[-1]
    assert quick.supply <= last.objective + 1e-9
    assert quick.supply >= 0.95 * last.objective
    cyl = next(iter(quick.sizing.cylinders.values())).cylinder
    assert np.abs(quick.tau).max() <= quick.pressure * cyl.cap_area * (1 + 1e-6)
    assert quick.tau.min() >= -quick.pressure * cyl.annulus_area * (1 + 1e-6)


def test_the_verdicts_follow_the_measurements(quick):
    """The re-simulation row agrees when the simulated touchdown is where the collocation
    says, and fails on the base's position alone; the solve row needs a status-0 run."""
    at = dataclasses.replace(
        quick,
        touchdown=float(quick.t[-1]),
        base_error=np.zeros(3),
        attitude_error=0.0,
    )
    assert design001._resimulation_row(at).verdict == "agree"
    off = dataclasses.replace(at, base_error=np.array([0.0, 0.02, 0.0]))
    assert design001._resimulation_row(off).verdict == "disagree"
    done = dataclasses.replace(
        quick, solves=(dataclasses.replace(quick.solves[0], status=0, violation=1e-10),)
    )
    assert design001._solves_row(done).verdict == "agree"
    assert design001._forces_row(quick).verdict == "n/a"


def test_the_quick_verdicts_are_the_recorded_ones(quick):
    """tests/data/quick_verdicts.json."""
    from helpers import assert_recorded_verdicts

    assert_recorded_verdicts("design001", quick)


def test_the_study_writes_its_figure_and_animation(quick, tmp_path):
    files = design001.write(quick, tmp_path)
    assert (tmp_path / "forces.png") in files and (tmp_path / "findings.md").exists()
    anim = design001.animation(quick)
    assert anim.robot == "hybrid_quadruped" and anim.q.shape[1] == load(anim.robot).nq


@pytest.mark.slow
def test_the_full_trot_is_found_and_confirmed_by_resimulation():
    """Issue 35's acceptance: at full resolution the trot is a verified optimum, the
    re-simulation lands it within its tolerances, and it takes less supply energy than the
    prescribed path it starts from."""
    full = studies.results("design001", processes=1)
    rows = design001.findings(full)
    assert [row.verdict for row in rows[:2]] == ["agree", "agree"], rows
    assert full.supply < full.guess_supply
