"""The optimisation layer: exact derivatives, the collocation's dynamics, solved gaits."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from conftest import mech

from pinleg import dynamics as dyn
from pinleg import kinematics as kin
from pinleg import optimize as opt
from pinleg.exceptions import InvalidInput, OptimizationFailed, UnknownName, UnsupportedModel
from pinleg.model import registry
from pinleg.optimize import derivatives as d


def fd(f, x, h=1e-6):
    return np.array([(f(x + h * e) - f(x - h * e)) / (2 * h) for e in np.eye(len(x))]).T


@pytest.mark.parametrize(
    "name",
    [
        "ostrich_leg",
        "hybrid_quadruped_leg",
        "demirel_leg",
        "parallel_ankle",
        "three_link_biped_floating",
    ],
)
def test_kinematic_and_dynamic_derivatives_match_finite_differences(name, rng):
    """Every piece against central differences, loops and a foot against a world point."""
    m = mech(name)
    world = d.Point(0, pin.SE3(np.eye(3), np.array([0.1, 0.2, 0.3])))
    pts = d.Points(m, d.loop_points(m) + [(d.foot_point(m, m.feet[0]), world)])
    q = m.q0 + 0.1 * rng.normal(size=m.nq)
    v, a = rng.normal(size=m.nv), rng.normal(size=m.nv)
    f = rng.normal(size=pts.size)
    jac = pts.jacobian(q)
    assert np.abs(jac - fd(pts.position, q)).max() <= 1e-8
    assert np.abs(pts.d_jac_times(q, v) - fd(lambda x: pts.jacobian(x) @ v, q)).max() <= 1e-8
    assert (
        np.abs(pts.d_jac_transpose_times(q, f) - fd(lambda x: pts.jacobian(x).T @ f, q)).max()
        <= 1e-8
    )
    val, dq, dv, da = pts.acceleration(q, v, a)

    def jv(t):  # d/dt (J v) along q(t) = q + v t + a t²/2
        return pts.jacobian(q + v * t + 0.5 * a * t * t) @ (v + a * t)

    assert np.abs(val - (jv(1e-6) - jv(-1e-6)) / 2e-6).max() <= 1e-7
    assert np.abs(dq - fd(lambda x: pts.acceleration(x, v, a)[0], q)).max() <= 1e-7
    assert np.abs(dv - fd(lambda x: pts.acceleration(q, x, a)[0], v)).max() <= 1e-7
    assert np.abs(da - jac).max() <= 1e-12
    rnea = d.InverseDynamics(m)
    tau, tq, tv, ta = rnea(q, v, a)
    scale = max(1.0, np.abs(tq).max())
    assert np.abs(tq - fd(lambda x: rnea(x, v, a)[0], q)).max() <= 1e-7 * scale
    assert np.abs(tv - fd(lambda x: rnea(q, x, a)[0], v)).max() <= 1e-7 * scale
    assert np.abs(ta - fd(lambda x: rnea(q, v, x)[0], a)).max() <= 1e-7 * scale
    mx, dmx = rnea.mass_times(q, a)
    assert np.abs(dmx - fd(lambda x: rnea.mass_times(x, a)[0], q)).max() <= 1e-7 * scale


def biped_problem(nodes=4):
    m = mech("three_link_biped_floating")
    spec = registry.bundled("three_link_biped").relabel
    relabel = dyn.relabel_matrix(m, spec["joints"], spec["matrix"])
    t = opt.Transcription(
        m,
        [opt.Phase("step", ("stance_foot",), nodes, (0.2, 1.5), guess=0.6)],
        cycle=opt.Impact(("swing_foot",), relabel=relabel),
        free=["base_x"],
    )
    pv = t.vars["step"]
    for k in range(nodes + 1):  # a symmetric step: stance leg from +0.25 to -0.25 rad
        phi = 0.25 - 0.5 * k / nodes
        q = np.array([0.0, 0.0, phi, -2 * phi, 0.1 - phi])
        p = kin.foot_position(m, q, "stance_foot")
        q[0] -= p[0]
        q[1] -= p[2]
        t.problem.set_guess(pv.q[k], q)
        t.problem.set_guess(pv.v[k], [0.8, 0.0, -0.8, 1.6, 0.8])
    opt.terms.displacement(t, "base_x", 0.5)
    opt.terms.clearance(t, "step", "swing_foot", 0.03)
    opt.terms.friction_cone(t, 0.7)
    return m, t, relabel


def every_cost(t):
    opt.terms.effort(t)
    opt.terms.effort(t, weight=0.1, power=1, per_distance="base_x")
    opt.terms.cost_of_transport(t, "base_x")
    opt.terms.average_speed(t, "base_x", 0.6)


def test_every_transcription_derivative_matches_finite_differences(rng):
    """Jacobian, gradient and the Lagrangian Hessian of a hybrid, periodic transcription with
    every cost and constraint, away from feasibility."""
    _, t, _ = biped_problem()
    every_cost(t)
    p = t.problem
    x = p.guess + 0.1 * rng.normal(size=p.n)
    check = opt.check_derivatives(p, x)
    assert check.jacobian_error <= 1e-6 * max(1.0, check.scale), check
    assert check.gradient_error <= 1e-6, check
    lam = rng.normal(size=p.m)
    rows, cols = p.hessian_structure()
    hess = np.zeros((p.n, p.n))
    np.add.at(hess, (rows, cols), p.hessian_values(x, lam, 0.7))
    hess += np.tril(hess, -1).T

    def lagrangian_gradient(z):
        return 0.7 * p.gradient(z) + p.jacobian(z).T @ lam

    exact = fd(lagrangian_gradient, x, 1e-5)
    assert np.abs(hess - exact).max() <= 1e-4 * max(1.0, np.abs(exact).max())


def test_a_loop_closing_swing_is_the_real_dynamics():
    """A rest-to-rest crank swing of the five-bar: the loops close at every node, and at
    every node the optimised actuator forces are what pinleg's own inverse dynamics (a
    separate implementation, the loops eliminated by the velocity basis) gives for the
    node's motion."""
    m = mech("ostrich_leg")
    qa0 = m.q0[m.actuated_q]
    start = kin.assemble(m, q_act=qa0, q_guess=m.q0)
    end = kin.assemble(m, q_act=qa0 + np.array([0.3, -0.2, 0.0]), q_guess=m.q0)
    nodes = 10
    t = opt.Transcription(m, [opt.Phase("swing", nodes=nodes, duration=0.4)])
    pv, p = t.vars["swing"], t.problem
    for k, x in enumerate(pv.q):
        p.set_guess(x, start + (end - start) * k / nodes)
    p.set_bounds(pv.q[0], start, start)
    p.set_bounds(pv.q[-1], end, end)
    for v in (pv.v[0], pv.v[-1]):
        p.set_bounds(v, 0.0, 0.0)
    opt.terms.effort(t)
    sol = opt.solve(p)
    assert sol.success and sol.violation <= 1e-8 and sol.iterations > 0
    tr = t.trajectory(sol.values, "swing")
    assert np.all(np.abs(tr["tau"]) <= m.actuator_effort_limits + 1e-9)
    for q, v, a, tau in zip(tr["q"], tr["v"], tr["a"], tr["tau"], strict=True):
        assert np.abs(kin.loop_residual(m, q)).max() <= 1e-8
        ref = dyn.inverse_dynamics(m, q, v, a)
        assert np.abs(ref.tau_act - tau).max() <= 1e-7


def test_a_periodic_biped_gait_with_its_impact():
    """The floating three-link biped: one step, the swing foot's inelastic impact and the
    leg relabelling close the cycle. The impact the optimiser found is pinleg's impact map,
    the ground pushes inside the friction cone, and the swing foot clears the ground."""
    m, t, relabel = biped_problem(nodes=12)
    opt.terms.effort(t)
    sol = opt.solve(t.problem)
    assert sol.success and sol.violation <= 1e-8
    tr = t.trajectory(sol.values, "step")
    q_minus, v_minus = tr["q"][-1], tr["v"][-1]
    v_plus = sol.values["cycle.v_plus"]
    ref = dyn.impact(m, q_minus, v_minus, ["swing_foot"], actuators="free")
    assert np.abs(ref.v_plus - v_plus).max() <= 1e-6
    assert np.abs(relabel @ v_plus - tr["v"][0]).max() <= 1e-8
    forces = tr["forces"]  # (x, z) of the stance foot
    assert forces[:, 1].min() > 0 and np.all(np.abs(forces[:, 0]) <= 0.7 * forces[:, 1] + 1e-8)
    swing = np.array([kin.foot_position(m, q, "swing_foot")[2] for q in tr["q"]])
    assert abs(swing[-1]) <= 1e-8 and swing[1:-1].min() > 0
    step = q_minus[0] - tr["q"][0][0]
    assert abs(step - 0.5) <= 1e-8


def test_a_failed_solve_keeps_its_last_iterate():
    _, t, _ = biped_problem()
    opt.terms.effort(t)
    with pytest.raises(OptimizationFailed, match="did not converge") as err:
        opt.solve(t.problem, options={"max_iter": 2})
    sol = err.value.solution
    assert sol.status == -1 and sol.x.shape == (t.problem.n,) and not sol.success


def test_optimisation_input_errors():
    with pytest.raises(UnsupportedModel, match="nq = 67"):
        opt.Transcription(mech("hybrid_quadruped"), [opt.Phase("stand")])
    m = mech("ostrich_leg")
    with pytest.raises(InvalidInput, match="joins"):
        opt.Transcription(m, [opt.Phase("a"), opt.Phase("b")])
    with pytest.raises(InvalidInput, match="unique"):
        opt.Transcription(m, [opt.Phase("a"), opt.Phase("a")], [None])
    with pytest.raises(UnknownName, match="toe"):
        opt.Transcription(m, [opt.Phase("a", ("toe",))])
    with pytest.raises(InvalidInput, match="interval"):
        opt.Phase("a", nodes=0)
    t = opt.Transcription(m, [opt.Phase("a", nodes=2)])
    with pytest.raises(InvalidInput, match="power"):
        opt.terms.effort(t, power=3)
    with pytest.raises(InvalidInput, match="already"):
        t.problem.variable("a.T", 1)
    with pytest.raises(InvalidInput, match="guess"):
        opt.solve(t.problem, guess=np.zeros(3))
