"""The seed 002 study (ostrich five-bar statics, wheel-legged LQR balance)."""

from __future__ import annotations

import numpy as np
import pytest

from pinleg.app import cli
from pinleg.studies import seed002, wheeled


@pytest.fixture(scope="module")
def quick():
    return seed002.run(seed002.Settings.quick())


def test_lqr_is_stable_at_every_leg_height(quick):
    for h, eig in quick.eigs.items():
        assert np.all(eig.real < 0), h
        assert np.all(quick.eigs_point[h].real < 0), h


def test_cart_pole_comes_from_the_full_model():
    """The pendulum carries every body but the wheels; its CoM rises with the leg height."""
    import pinocchio as pin

    import pinleg

    total = pin.computeTotalMass(pinleg.load("ostrich").model)
    low, _, _ = wheeled.cart_pole(0.30)
    high, point, _ = wheeled.cart_pole(0.38)
    assert low.m_pend + point.m_cart == pytest.approx(total)  # pendulum + wheels = robot
    assert high.l > low.l and high.inertia > 0 and point.inertia == 0
    a, b = high.matrices()
    assert np.max(np.linalg.eigvals(a).real) > 0  # upright is unstable without control


def test_scenarios_settle(quick):
    s = quick.settings
    t, push = quick.runs["push recovery"]
    assert abs(push[-1, 1]) < 1e-2 and abs(push[-1, 3]) < 1e-2
    _, speed = quick.runs["speed change"]
    assert speed[-1, 2] == pytest.approx(s.speed, rel=0.02)
    _, stop = quick.runs["emergency stop"]
    assert abs(stop[-1, 2]) < 0.02 * s.speed


def test_statics_map_and_findings(quick):
    ok = np.isfinite(quick.tau).all(axis=2)
    assert ok.mean() > 0.5  # most of the crank box assembles on the working branch
    assert abs(quick.dead_point_tau_d) < 1e-9
    claims = " ".join(f.claim for f in quick.findings)
    for key in ("M_O = x_E F", "dead point", "LQR", "Kinetostatics", "inverted pendulum"):
        assert key in claims
    assert set(quick.hinge_reactions) == {"O", "D", "A", "C", "B"}
    assert np.abs(quick.lipm.zmp - quick.lipm.feet[quick.lipm.step]).max() < 1e-9


def test_cli_study_seed002(tmp_path):
    assert cli.main(["study", "seed002", "--quick", "--out", str(tmp_path)]) == 0
    for name in (
        "workspace.png",
        "balance.png",
        "kinetostatics_lipm.png",
        "findings.md",
        "seed002.npz",
    ):
        assert (tmp_path / name).stat().st_size > 0


def test_full_multibody_model_is_the_composite_cart_pole(quick):
    """With the legs held, the rolling robot's identified state matrix equals the composite
    cart-pole's (both from the full model, by different routes)."""
    for h, gap in quick.a_gap.items():
        assert gap < 1e-5, h
    assert quick.wheel_drift < 1e-3


def test_the_servo_row_is_the_sizing_of_the_run(quick):
    """The crank servos' row: peaks of the running gait over the cranks' stall torque."""
    import dataclasses

    sz = quick.run_sizing
    row = next(f for f in quick.findings if "servos" in f.claim)
    cranks = [sz.actuators.index(n) for n in ("crank_O", "crank_D")]
    assert sz.peak_force[cranks] == pytest.approx(np.abs(quick.run_tau).max(axis=0))
    holds = bool(sz.limit_use[cranks].max() <= 1)
    assert row.verdict == ("agree" if holds else "disagree")
    flipped = dataclasses.replace(sz, limit_use=sz.limit_use * (0.5 if not holds else 2.0))
    other = seed002.findings(dataclasses.replace(quick, run_sizing=flipped))[-1]
    assert other.verdict == ("disagree" if holds else "agree")


def test_the_crank_formula_row_follows_its_criterion(quick):
    """Were the seed's moments the chain's torques, the row would agree; as they are not,
    it does not."""
    import dataclasses

    def row(results):
        return next(f for f in seed002.findings(results) if "M_O = x_E F" in f.claim)

    exact = dataclasses.replace(quick, seed_moments=-quick.tau)
    assert row(exact).verdict == "agree"
    assert row(quick).verdict in ("partly", "disagree")
    assert next(f for f in quick.findings if "dead point" in f.claim).verdict == "n/a"
