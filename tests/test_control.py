"""Virtual constraints and the input-output linearising controller."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import mech

from pinleg import control
from pinleg import dynamics as dyn
from pinleg import kinematics as kin
from pinleg.exceptions import InvalidInput, SingularConfiguration, UnknownName

CURVES = np.array([[-0.4, 0.15], [-0.2, 0.1], [0.1, 0.1], [0.4, 0.15]])  # (swing_hip, torso_hip)
KP, KD = 100.0, 20.0  # critically damped, ω = 10 rad/s


def outputs_along(sim, out):
    y = np.array([out.value(q) for q in sim.q])
    yd = np.array([out.jacobian(q) @ v for q, v in zip(sim.q, sim.v, strict=True)])
    return y, yd


def critically_damped(t, y0, yd0, w=10.0):
    t = t[:, None]
    return (y0 + (yd0 + w * y0) * t) * np.exp(-w * t)


def test_outputs_follow_the_linear_response_on_the_pinned_biped():
    m = mech("three_link_biped")
    out = control.virtual_constraints(m, control.phase(m, {"stance": 1.0}, 0.2, -0.2), CURVES)
    ctl = control.OutputController(m, out, KP, KD)
    sim = dyn.simulate(m, [0.15, -0.3, 0.2], [-1.0, 0.5, 0.3], 0.4, 1e-3, tau_act=ctl)
    y, yd = outputs_along(sim, out)
    assert np.abs(y[0]).max() > 0.05  # it starts off the constraint surface
    assert np.abs(y - critically_damped(sim.t, y[0], yd[0])).max() <= 1e-8


def test_outputs_follow_the_linear_response_in_single_support():
    """The floating biped held on its stance foot: the contact enters the decoupling."""
    m = mech("three_link_biped_floating")
    q = np.array([0.0, 0.0, 0.15, -0.3, 0.2])
    q[1] -= kin.foot_position(m, q, "stance_foot")[2]
    jf = kin.foot_jacobian(m, q, "stance_foot")[[0, 2]]
    v = np.array([0.0, 0.0, -1.0, 0.5, 0.3])
    v[:2] = -np.linalg.solve(jf[:, :2], jf[:, 2:] @ v[2:])
    out = control.virtual_constraints(m, control.phase(m, {"stance": 1.0}, 0.2, -0.2), CURVES)
    ctl = control.OutputController(m, out, KP, KD, contacts=["stance_foot"])
    sim = dyn.simulate(m, q, v, 0.4, 1e-3, tau_act=ctl, contacts=["stance_foot"])
    y, yd = outputs_along(sim, out)
    assert np.abs(y - critically_damped(sim.t, y[0], yd[0])).max() <= 1e-8
    feet = np.array([kin.foot_position(m, qk, "stance_foot") for qk in sim.q])
    assert np.abs(feet - feet[0]).max() <= 1e-8


def test_a_motion_on_the_constraint_surface_stays_there():
    m = mech("three_link_biped")
    ph = control.phase(m, {"stance": 1.0}, 0.2, -0.2)
    out = control.virtual_constraints(m, ph, CURVES)
    from pinleg.gait.curves import Bezier

    theta, dtheta = 0.1, -1.2
    s = ph.s(np.array([theta, 0, 0]))
    hd, dhd, _ = Bezier(CURVES)(s)
    q = np.concatenate([[theta], hd])
    v = np.concatenate([[dtheta], dhd * dtheta / (ph.end - ph.start)])
    sim = dyn.simulate(m, q, v, 0.3, 1e-3, tau_act=control.OutputController(m, out, KP, KD))
    y, _ = outputs_along(sim, out)
    assert np.abs(y).max() <= 1e-9


def test_control_input_errors():
    m = mech("three_link_biped")
    with pytest.raises(UnknownName, match="knee"):
        control.phase(m, {"knee": 1.0}, 0.0, 1.0)
    with pytest.raises(InvalidInput, match="start"):
        control.phase(m, {"stance": 1.0}, 0.2, 0.2)
    with pytest.raises(InvalidInput, match="coordinates"):
        quad = mech("hybrid_quadruped")
        control.phase(quad, {quad.model.names[1]: 1.0}, 0.0, 1.0)  # the free flyer
    ph = control.phase(m, {"stance": 1.0}, 0.2, -0.2)
    with pytest.raises(InvalidInput, match="curves"):
        control.virtual_constraints(m, ph, CURVES[:, :1])
    with pytest.raises(InvalidInput, match="gains"):
        control.OutputController(m, control.virtual_constraints(m, ph, CURVES), np.nan, 1.0)
    blind = control.Outputs(  # outputs no actuator can move
        value=lambda q: np.zeros(2),
        jacobian=lambda q: np.zeros((2, 3)),
        drift=lambda q, v: np.zeros(2),
    )
    with pytest.raises(SingularConfiguration, match="decoupling"):
        control.OutputController(m, blind, KP, KD)(0.0, m.q0, np.zeros(3))


def test_the_biped_walks_on_its_virtual_constraints():
    """Seed 003's loop: single support under the virtual-constraint controller, touchdown,
    impact and relabelling, again. Every impact leaves the position outputs on the surface
    (the curves are impact-consistent) and the controller brings the velocities back."""
    m = mech("three_link_biped_floating")
    ph = control.phase(m, {"stance": 1.0}, 0.2, -0.2)
    # swing leg: the mirror of the stance leg plus a bump ahead; torso leaning 0.05 rad
    curves = np.array([[-0.4, -0.15], [-0.15, -0.05], [0.1, 0.05], [0.25, 0.15], [0.4, 0.25]])
    out = control.virtual_constraints(m, ph, curves)
    ctl = control.OutputController(m, out, 2500.0, 100.0, contacts=["stance_foot"])  # ω = 50
    from pinleg.gait.curves import Bezier

    theta, dtheta = 0.0, -1.3  # mid-step, on the constraint surface
    hd, dhd, _ = Bezier(curves)(ph.s(np.array([0, 0, theta, 0, 0])))
    q = np.array([0.0, 0.0, theta, *hd])
    q[1] -= kin.foot_position(m, q, "stance_foot")[2]
    v = np.concatenate([[0.0, 0.0, dtheta], dhd * dtheta / (ph.end - ph.start)])
    jf = kin.foot_jacobian(m, q, "stance_foot")[[0, 2]]
    v[:2] = -np.linalg.solve(jf[:, :2], jf[:, 2:] @ v[2:])
    height = dyn.foot_height(m, "swing_foot")

    def touchdown(t, q, v):
        p = kin.foot_positions(m, q)
        return max(height(t, q, v), p["stance_foot"][0] - p["swing_foot"][0])

    reset = dyn.impact_reset(m, ["swing_foot"], relabel=dyn.swap_legs_three_link)
    step = dyn.Transition("touchdown", touchdown, "single", reset)
    modes = {"single": dyn.Mode(("stance_foot",), [step], tau_act=ctl)}
    sim = dyn.simulate_hybrid(m, modes, "single", q, v, 2.0, 2e-3)
    assert len(sim.events) >= 4
    for e in sim.events:
        assert abs(kin.foot_position(m, e.q_minus, "swing_foot")[2]) <= 1e-9
        assert np.abs(out.value(e.q_minus)).max() <= 1e-3  # back on the surface
        assert np.abs(out.value(e.q_plus)).max() <= 1e-3  # the reset keeps positions on it
        assert e.q_plus[2] > 0.19  # the new stance leg starts ahead of the hip
    assert np.all(np.diff([e.q_minus[0] for e in sim.events]) > 0.2)  # it walks forward
    assert sim.contact_drift.max() <= 1e-8
