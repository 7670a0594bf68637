"""The optimization layer: exact derivatives, the collocation's dynamics, solved gaits."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from conftest import mech
from helpers import assert_directional_derivatives, lagrangian_hessian

from pinleg import dynamics as dyn
from pinleg import kinematics as kin
from pinleg import optimize as opt
from pinleg.exceptions import InvalidInput, OptimizationFailed, UnknownName, UnsupportedModel
from pinleg.model import registry
from pinleg.numerics.bezier import bernstein
from pinleg.optimize import derivatives as d
from pinleg.optimize.outputs import VirtualConstraints


def fd(f, x, h=1e-6):
    return np.array([(f(x + h * e) - f(x - h * e)) / (2 * h) for e in np.eye(len(x))]).T


@pytest.mark.parametrize(
    ("name", "roll"),
    [
        ("ostrich_leg", 0.0),
        ("hybrid_quadruped_leg", 0.0),
        ("demirel_leg", 0.0),
        ("parallel_ankle", 0.0),
        ("three_link_biped_floating", 0.0),
        ("sea_hopper", 0.05),  # a round foot rolling on the ground (seed 004, Eq. 2)
    ],
)
def test_kinematic_and_dynamic_derivatives_match_finite_differences(name, roll, rng):
    """Every piece against central differences, loops and a foot against a world point."""
    m = mech(name)
    world = d.Point(0, pin.SE3(np.eye(3), np.array([0.1, 0.2, 0.3])))
    foot = d.foot_point(m, m.feet[0])
    foot = d.Point(foot.joint, foot.placement, roll)
    pts = d.Points(m, d.loop_points(m) + [(foot, world)])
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
    rnea = d.RneaDerivatives(m)
    tau, tq, tv, ta = rnea(q, v, a)
    scale = max(1.0, np.abs(tq).max())
    assert np.abs(tq - fd(lambda x: rnea(x, v, a)[0], q)).max() <= 1e-7 * scale
    assert np.abs(tv - fd(lambda x: rnea(q, x, a)[0], v)).max() <= 1e-7 * scale
    assert np.abs(ta - fd(lambda x: rnea(q, v, x)[0], a)).max() <= 1e-7 * scale
    mx, dmx = rnea.mass_times(q, a)
    assert np.abs(dmx - fd(lambda x: rnea.mass_times(x, a)[0], q)).max() <= 1e-7 * scale


def biped_problem(nodes=4, method="trapezoidal", hessian="exact"):
    m = mech("three_link_biped_floating")
    spec = registry.bundled("three_link_biped").relabel
    relabel = dyn.relabel_matrix(m, spec["joints"], spec["matrix"])
    t = opt.Transcription(
        m,
        [opt.Phase("step", ("stance_foot",), nodes, (0.2, 1.5), guess=0.6)],
        cycle=opt.ImpactJoin(("swing_foot",), relabel=relabel),
        free=["base_x"],
        hessian=hessian,
        method=method,
    )
    pv = t.vars["step"]
    for k, s in enumerate(pv.fractions):  # a symmetric step: stance leg from +0.25 to -0.25 rad
        phi = 0.25 - 0.5 * s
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


@pytest.mark.parametrize("method", opt.METHODS)
def test_every_transcription_derivative_matches_finite_differences(method, rng):
    """Jacobian, gradient and the Lagrangian Hessian of a hybrid, periodic transcription with
    every cost and constraint, away from feasibility."""
    _, t, _ = biped_problem(method=method)
    every_cost(t)
    p = t.problem
    x = p.guess + 0.1 * rng.normal(size=p.n)
    check = opt.check_derivatives(p, x)
    assert check.jacobian_error <= 1e-6 * max(1.0, check.scale), check
    assert check.gradient_error <= 1e-6, check
    assert_hessian_matches(p, x, rng)


SUFFIXES = (".q", ".v", ".q_mid", ".v_mid")  # an interval's defects: "step[0:1].q", ...


@pytest.mark.parametrize("method", opt.METHODS)
def test_the_defects_hessian_in_closed_form_is_their_differences(method, rng):
    """``Transcription(hessian=)``: the collocation defects' second derivatives in closed
    form (the default) and by differences of their exact Jacobians are one Hessian; any
    other value is refused by name."""
    values = []
    for hessian in ("exact", "differences"):
        _, t, _ = biped_problem(method=method, hessian=hessian)
        every_cost(t)
        p = t.problem
        x = p.guess + 0.1 * np.random.default_rng(3).normal(size=p.n)
        lam = np.random.default_rng(4).normal(size=p.m)
        defects = [c for c in p.constraints if ":" in c.name and c.name.endswith(SUFFIXES)]
        assert defects and all((c.hessian is not None) == (hessian == "exact") for c in defects)
        values.append(p.hessian_values(x, lam, 0.7))
    assert np.abs(values[0] - values[1]).max() <= 1e-5 * max(1.0, np.abs(values[1]).max())
    with pytest.raises(InvalidInput, match="hessian"):
        biped_problem(hessian="bfgs")


def assert_hessian_matches(p, x, rng):
    """The Lagrangian Hessian (upper triangle stored) against differences of its gradient."""
    hess, lagrangian_gradient = lagrangian_hessian(p, x, rng.normal(size=p.m), 0.7)
    exact = fd(lagrangian_gradient, x, 1e-5)
    assert np.abs(hess - exact).max() <= 1e-4 * max(1.0, np.abs(exact).max())


def five_bar_swing(nodes, method="trapezoidal"):
    """The five-bar's rest-to-rest crank swing in 0.4 s, for ∫‖τ‖² dt."""
    m = mech("ostrich_leg")
    qa0 = m.q0[m.actuated_q]
    start = kin.assemble(m, q_act=qa0, q_guess=m.q0)
    end = kin.assemble(m, q_act=qa0 + np.array([0.3, -0.2, 0.0]), q_guess=m.q0)
    t = opt.Transcription(m, [opt.Phase("swing", nodes=nodes, duration=0.4)], method=method)
    pv, p = t.vars["swing"], t.problem
    for x, s in zip(pv.q, pv.fractions, strict=True):
        p.set_guess(x, start + (end - start) * s)
    p.set_bounds(pv.q[0], start, start)
    p.set_bounds(pv.q[-1], end, end)
    for v in (pv.v[0], pv.v[-1]):
        p.set_bounds(v, 0.0, 0.0)
    opt.terms.effort(t)
    return m, t


@pytest.mark.parametrize("method", opt.METHODS)
def test_a_loop_closing_swing_is_the_real_dynamics(method):
    """A rest-to-rest crank swing of the five-bar: the loops close at every sample (nodes and
    Hermite–Simpson midpoints), and at every sample the optimized actuator forces are what
    pinleg's own inverse dynamics (a separate implementation, the loops eliminated by the
    velocity basis) gives for the sample's motion."""
    m, t = five_bar_swing(10, method)
    sol = opt.solve(t.problem)
    assert sol.success and sol.violation <= 1e-8 and sol.iterations > 0
    tr = t.trajectory(sol.values, "swing")
    assert np.all(np.abs(tr["tau"]) <= m.actuator_effort_limits + 1e-9)
    for q, v, a, tau in zip(tr["q"], tr["v"], tr["a"], tr["tau"], strict=True):
        assert np.abs(kin.loop_residual(m, q)).max() <= 1e-8
        ref = dyn.inverse_dynamics(m, q, v, a)
        assert np.abs(ref.tau_act - tau).max() <= 1e-7


def passive_fall(method, nodes, duration=0.3):
    """The parallel ankle released from rest with its actuators unpowered: the transcription
    is then an integrator of the closed-loop dynamics, with nothing to optimize."""
    m = mech("parallel_ankle")
    t = opt.Transcription(m, [opt.Phase("fall", nodes=nodes, duration=duration)], method=method)
    pv, p = t.vars["fall"], t.problem
    p.set_bounds(pv.q[0], m.q0, m.q0)
    p.set_bounds(pv.v[0], 0.0, 0.0)
    for tau in pv.tau:
        p.set_bounds(tau, 0.0, 0.0)
    for x in pv.q[1:] + pv.v[1:]:  # the simulation passes the joint and speed limits too
        p.set_bounds(x, -np.inf, np.inf)
    for x in pv.q:
        p.set_guess(x, m.q0)
    sol = opt.solve(p)
    return m, t.trajectory(sol.values, "fall")


def test_the_collocation_rules_converge_at_their_orders():
    """Against an independent error-controlled simulation (DOP853 at 1e-11, loops projected):
    halving the step divides the final-state error by about 4 (trapezoidal, second order)
    and 16 (Hermite–Simpson, fourth order), on closed loops."""
    m = mech("parallel_ankle")
    ref = dyn.simulate(
        m, m.q0, np.zeros(m.nv), duration=0.3, dt=0.3, rtol=1e-11, atol=1e-12, joint_limits="ignore"
    )
    assert np.abs(ref.q[-1] - m.q0).max() > 0.3  # a real motion, not a rest state [rad]
    for method, order in (("trapezoidal", 2), ("hermite-simpson", 4)):
        errors = []
        for nodes in (4, 8):
            _, tr = passive_fall(method, nodes)
            errors.append(np.abs(tr["q"][-1] - ref.q[-1]).max())
            for q in tr["q"]:
                assert np.abs(kin.loop_residual(m, q)).max() <= 1e-8
        ratio = errors[0] / errors[1]
        assert 0.85 * 2**order <= ratio <= 1.15 * 2**order, (method, errors)
    assert errors[1] <= 1e-4  # Hermite–Simpson, 8 intervals over 0.3 s [rad]


@pytest.mark.parametrize("method", opt.METHODS)
def test_a_periodic_biped_gait_with_its_impact(method):
    """The floating three-link biped: one step, the swing foot's inelastic impact and the
    leg relabelling close the cycle. The impact the optimizer found is pinleg's impact map,
    the ground pushes inside the friction cone, and the swing foot clears the ground."""
    m, t, relabel = biped_problem(nodes=12, method=method)
    opt.terms.effort(t)
    sol = opt.solve(t.problem)
    assert sol.success and sol.violation <= 1e-8
    tr = t.trajectory(sol.values, "step")
    q_minus, v_minus = tr["q"][-1], tr["v"][-1]
    v_plus = sol.values["cycle.v_plus"]
    ref = dyn.impact(m, q_minus, v_minus, contacts=["swing_foot"], actuators="free")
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


def test_optimization_input_errors():
    with pytest.raises(InvalidInput, match="the pair"):  # quaternions: R_q and R_v
        q4 = mech("hybrid_quadruped")
        opt.Transcription(
            q4, [opt.Phase("stand", q4.feet)], cycle=opt.ImpactJoin(q4.feet, np.eye(q4.nv))
        )
    m = mech("ostrich_leg")
    with pytest.raises(InvalidInput, match="joins"):
        opt.Transcription(m, [opt.Phase("a"), opt.Phase("b")])
    with pytest.raises(InvalidInput, match="unique"):
        opt.Transcription(m, [opt.Phase("a"), opt.Phase("a")], joins=[None])
    with pytest.raises(UnknownName, match="toe"):
        opt.Transcription(m, [opt.Phase("a", ("toe",))])
    with pytest.raises(InvalidInput, match="interval"):
        opt.Phase("a", nodes=0)
    with pytest.raises(InvalidInput, match="method"):
        opt.Transcription(m, [opt.Phase("a")], method="euler")
    t = opt.Transcription(m, [opt.Phase("a", nodes=2)])
    with pytest.raises(InvalidInput, match="power"):
        opt.terms.effort(t, power=3)
    with pytest.raises(InvalidInput, match="already"):
        t.problem.variable("a.T", 1)
    with pytest.raises(InvalidInput, match="guess"):
        opt.solve(t.problem, guess=np.zeros(3))


def test_the_acceleration_term_is_the_integral_of_the_squares(rng):
    """``terms.acceleration``: ``weight · T Σ w_k ‖a_k‖²`` by the rule's quadrature weights,
    exact derivatives off feasibility."""
    _, t = five_bar_swing(4)
    p, pv = t.problem, t.vars["swing"]
    x = p.guess + 0.1 * rng.normal(size=p.n)
    before = p.objective(x)
    opt.terms.acceleration(t, weight=0.5)
    squares = [float(p.value(x, a) @ p.value(x, a)) for a in pv.a]
    duration = float(p.value(x, pv.duration)[0])  # x moved it off its fixed 0.4 s
    assert p.objective(x) - before == pytest.approx(0.5 * duration * (pv.weights @ squares))
    assert_directional_derivatives(p, x, rng)


def leg_stroke(pressure: float) -> tuple[opt.Transcription, int]:
    """hybrid_quadruped_leg (three cylinders, loops, hip fixed) rest to rest in 0.3 s: cyl2
    extends 1 cm, for the supply energy at ``pressure`` (a small effort term fixes the rest)."""
    m = mech("hybrid_quadruped_leg")
    t = opt.Transcription(m, [opt.Phase("stroke", (), 3, 0.3)])
    opt.terms.hydraulic_supply(t, pressure)
    opt.terms.effort(t, weight=1e-6)
    p, pv = t.problem, t.vars["stroke"]
    for x in pv.q:
        p.set_guess(x, m.q0)
    i = t.coordinate("cyl2")
    lo, hi = p.bounds
    for x, stroke in ((pv.q[0], 0.0), (pv.q[-1], 0.01)):
        lower, upper = lo[x.index].copy(), hi[x.index].copy()
        lower[i] = upper[i] = m.q0[i] + stroke
        p.set_bounds(x, lower, upper)
    for x in (pv.v[0], pv.v[-1]):
        p.set_bounds(x, 0.0, 0.0)
    return t, i


def test_the_supply_energy_is_the_pressure_times_the_swept_volume(rng):
    """``hydraulic_supply``: exact derivatives (off feasibility), force bounds within the
    supply pressure, flow slacks guessed at the flows, and at the optimum the least supply
    energy a 1 cm extension can take: ``p_s A_cap Δx`` (any monotone stroke sweeps the cap
    chamber once), the slacks tight on the flows."""
    pressure = 5e6
    t, _ = leg_stroke(pressure)
    p, pv = t.problem, t.vars["stroke"]
    cyl = [t.mech.drives[a].cylinder for a in t.mech.actuators]
    cap = np.array([c.cap_area for c in cyl])
    ann = np.array([c.annulus_area for c in cyl])
    lo, hi = p.bounds
    for tau in pv.tau:
        assert np.allclose(lo[tau.index], -pressure * ann)
        assert np.allclose(hi[tau.index], pressure * cap)
    assert_directional_derivatives(p, p.guess + 0.05 * rng.normal(size=p.n), rng)
    for x in pv.v:
        p.set_guess(x, rng.normal(size=t.nv))  # within the bounds (rest at both ends)
    opt.terms.guess_slacks(t)
    act = np.asarray(t.mech.actuated_v)
    speeds = np.array([p.value(p.guess, x) for x in pv.v])
    flows = np.maximum(speeds[:, act], -ann / cap * speeds[:, act])  # over the cap area
    guessed = [p.value(p.guess, v) for n, v in p.variables.items() if n.endswith(".flow")]
    assert np.allclose(guessed, np.maximum(flows, 0.0))
    sol = opt.solve(p, options={"hessian_approximation": "auto", "max_iter": 300})
    tr = t.trajectory(sol.values, "stroke")
    v = np.array(tr["v"])[:, act]
    supply = pressure * tr["t"][-1] * pv.weights @ np.maximum(cap * v, -ann * v)
    assert supply.sum() == pytest.approx(pressure * cap[0] * 0.01, rel=1e-3)
    assert sol.objective == pytest.approx(supply.sum(), rel=1e-3)
    with pytest.raises(InvalidInput, match="pressure"):
        leg_stroke(0.0)
    with pytest.raises(InvalidInput, match="no hydraulic cylinder"):
        opt.terms.hydraulic_supply(opt.Transcription(mech("ostrich_leg"), [opt.Phase("a")]), 1e6)


def test_guessed_inputs_solve_the_equations_of_motion_of_a_guessed_motion(rng):
    """``Transcription.guess_inputs``: from a guessed motion of the loop-closed leg (the loops
    closed at every sample), accelerations by differences and efforts and loop forces that
    satisfy every sample's equations of motion (the actuators and loops span the leg's
    dofs); the phase by name."""
    t, _ = leg_stroke(5e6)
    m, p, pv = t.mech, t.problem, t.vars["stroke"]
    lengths = m.q0[m.actuated_q] + np.outer(pv.fractions, [0.01, -0.005, 0.002])
    for k, x in enumerate(pv.q):
        p.set_guess(x, kin.assemble(m, lengths[k]))
    qs = np.array([p.value(p.guess, x) for x in pv.q])
    times = pv.fractions * 0.3
    for x, v in zip(pv.v, np.gradient(qs, times, axis=0), strict=True):
        p.set_guess(x, v)
    t.guess_inputs("stroke")
    for con in p.constraints:
        if con.name.endswith(".dynamics"):
            assert np.abs(con.fn(*p._args(p.guess, con.blocks))[0]).max() <= 1e-7
    acc = np.gradient([p.value(p.guess, x) for x in pv.v], times, axis=0)
    assert np.allclose([p.value(p.guess, x) for x in pv.a], acc)
    assert np.abs(p.value(p.guess, pv.tau[1])).max() > 1.0  # the leg's weight is carried
    with pytest.raises(UnknownName, match="swing"):
        t.guess_inputs("swing")


# -- hybrid zero dynamics (seed 003) ------------------------------------------------------


def hzd_setup(nodes, min_rate=0.05):
    from pinleg.control.zero_dynamics import ZeroDynamics
    from pinleg.optimize import hzd

    pinned, floating = mech("three_link_biped"), mech("three_link_biped_floating")
    spec = registry.bundled("three_link_biped").relabel
    relabel = dyn.relabel_matrix(pinned, spec["joints"], spec["matrix"])
    zd = ZeroDynamics(pinned, floating, relabel, "swing_foot", "stance_foot")
    gait = hzd.ZeroDynamicsGait(
        pinned,
        floating,
        relabel,
        "stance_foot",
        "swing_foot",
        degree=5,
        nodes=nodes,
        min_rate=min_rate,
    )
    # the seed's initial guess: z⁻ = (−0.2618, −1.2); α₃..₅ of q2 and of q3 (= torso_hip + π)
    theta_minus = -0.2618
    interior = np.array([[0.2, 0.40, 0.5236], [2.3 - np.pi, 2.5 - np.pi, 2.618 - np.pi]]).T
    end = np.array([-2 * theta_minus, 2.618 - np.pi])
    alpha, theta_plus = gait.invariant_curves(zd, theta_minus, interior, end)
    return zd, gait, alpha, theta_plus, theta_minus


def test_bezier_derivatives_match_finite_differences(rng):
    s = rng.uniform(0.05, 0.95, 7)
    b = bernstein(5, s, 3)
    for order in range(3):
        num = (bernstein(5, s + 1e-6, 3)[order] - bernstein(5, s - 1e-6, 3)[order]) / 2e-6
        assert np.abs(b[order + 1] - num).max() <= 1e-6
    assert np.allclose(b[0].sum(axis=1), 1.0)  # partition of unity


def test_the_zero_dynamics_are_the_full_dynamics_on_the_surface():
    """Start the pinned biped on the surface of invariant curves and drive it with the
    linearizing controller: the outputs stay at zero (‖y‖ ≤ 1e-8) and its (θ, θ̇) follow the
    zero dynamics' ζ(θ) = ½θ̇² computed from κ₁, κ₂ alone."""
    from pinleg import control

    zd, _, alpha, thp, thm = hzd_setup(4)
    m = zd.pinned
    step = zd.step(alpha, thp, thm, zeta_plus=0.5 * 1.4**2)
    assert step.invariance <= 1e-12  # the completed curves are impact invariant
    phase = control.phase(m, {"stance": 1.0}, thp, thm)
    out = control.virtual_constraints(m, phase, alpha)
    ctl = control.OutputController(m, out, kp=400.0, kd=40.0)
    q, d1, _ = zd.surface(alpha, thp, thm, 0.0)
    sim = dyn.simulate(m, q, -1.4 * d1, duration=0.12, dt=1e-3, law=ctl, rtol=1e-11, atol=1e-12)
    y = np.array([out.value(qk) for qk in sim.q])
    assert np.abs(y).max() <= 1e-8
    theta, rate = sim.q[:, 0], sim.v[:, 0]
    from scipy.interpolate import CubicSpline

    zeta = CubicSpline(step.theta[::-1], step.zeta[::-1])(theta)
    assert np.abs(0.5 * rate**2 - zeta).max() <= 1e-6 * zeta.max()  # spline of 101 samples


def test_hzd_transcription_derivatives_match_finite_differences(rng):
    _, gait, alpha, thp, thm = hzd_setup(3)
    gait.friction(0.7)
    gait.clearance(0.02)
    gait.minimize_effort(power=1, smoothing=1e-2)
    gait.minimize_effort(power=2, per_step_length=True)
    gait.minimize_cost_of_transport()
    p = gait.problem
    x = p.guess + 0.01 * rng.normal(size=p.n)
    check = opt.check_derivatives(p, x)
    assert check.jacobian_error <= 1e-6 * check.scale, check
    assert check.gradient_error <= 1e-6 * max(1.0, np.abs(p.gradient(x)).max()), check


def test_an_hzd_gait_is_a_periodic_orbit_of_the_zero_dynamics():
    """Optimize the biped's curves for ∫‖u‖² dt per step length from the seed's initial
    guess, GRF inside μ = 0.7, |θ̇| ≥ 0.5 rad/s: the result is impact invariant, its
    restricted Poincaré map has a stable fixed point, and the optimizer's pre-impact rate
    converges to that fixed point (integrated from κ₁, κ₂ at 1e-12) at the trapezoidal
    rule's second order."""
    errors = []
    for nodes in (10, 20):
        zd, gait, alpha, thp, thm = hzd_setup(nodes, min_rate=0.5)  # away from a crawl
        gait.set_guess(zd, alpha, thp, thm)
        gait.friction(0.7)
        gait.minimize_effort(power=2, per_step_length=True)
        sol = opt.solve(gait.problem)
        assert sol.success and sol.violation <= 1e-8
        g = gait.gait(sol.values)
        step = zd.step(g["alpha"], g["theta_plus"], g["theta_minus"])
        assert step.invariance <= 1e-8
        assert 0.0 < step.eigenvalue < 1.0
        assert np.all(np.diff(g["theta"]) < 0)
        errors.append(abs(g["theta_dot"][-1] + np.sqrt(2 * step.fixed_point)))
    assert errors[1] <= 0.05 * np.sqrt(2 * step.fixed_point)
    assert 3.0 <= errors[0] / errors[1] <= 5.5


def walk_setup():
    from pinleg.control.zero_dynamics import walking_modes

    zd, gait, alpha, thp, thm = hzd_setup(20, min_rate=0.5)
    gait.set_guess(zd, alpha, thp, thm)
    gait.friction(0.7)
    gait.clearance(0.02, start=0.5)  # no knees: clearance once the swing foot is ahead
    gait.minimize_effort(power=2, per_step_length=True)
    g = gait.gait(opt.solve(gait.problem).values)
    al, tp, tm = g["alpha"], g["theta_plus"], g["theta_minus"]
    step = zd.step(al, tp, tm)
    rate_minus = -np.sqrt(2 * step.fixed_point)
    modes = walking_modes(zd, al, theta_plus=tp, theta_minus=tm, kp=400.0, kd=40.0)
    q, d1, _ = zd.surface(al, tp, tm, 0.0)

    def walk(rate_factor, steps):
        qf, vf = zd.floating_state(q, d1 * step.delta * rate_minus * rate_factor)
        sim = dyn.simulate_hybrid(
            zd.floating, modes, "single", qf, vf, duration=(steps + 0.5) * 1.3 * g["t"][-1], dt=2e-3
        )
        rates = np.array([e.v_minus[zd.cols[zd.i_theta]] for e in sim.events])
        return sim, np.abs(rates - rate_minus)

    return zd, step, walk


def test_feedback_linearization_walks_onto_the_optimized_orbit():
    """Seed 003's closed loop on the floating biped (linearizing control, impacts,
    relabelling): a walk started 20 % fast converges to the optimized orbit, the distance
    shrinking each step by the restricted Poincaré map's eigenvalue."""
    _, step, walk = walk_setup()
    _, d = walk(1.2, 6)
    assert len(d) >= 6
    ratios = d[2:] / d[1:-1]
    assert np.all(np.abs(ratios - step.eigenvalue) <= 0.03), (ratios, step.eigenvalue)


@pytest.mark.slow
def test_twenty_steps_from_the_orbit_and_from_a_perturbed_start():
    _, _, walk = walk_setup()
    sim, d = walk(1.0, 20)
    assert len(d) >= 20 and d.max() <= 1e-6
    assert sim.contact_drift.max() <= 1e-8
    _, d = walk(1.2, 20)
    assert len(d) >= 20 and d[-1] <= d[0] / 10


def full_order_hzd(nodes, min_rate=0.5, method="trapezoidal"):
    """The floating biped's step on Bezier curves of degree 5, by full-order collocation."""
    m = mech("three_link_biped_floating")
    spec = registry.bundled("three_link_biped").relabel
    relabel = dyn.relabel_matrix(m, spec["joints"], spec["matrix"])
    t = opt.Transcription(
        m,
        [opt.Phase("step", ("stance_foot",), nodes, (0.1, 3.0))],
        cycle=opt.ImpactJoin(("swing_foot",), relabel=relabel),
        free=["base_x"],
        method=method,
    )
    vc = VirtualConstraints(t, "step", "stance", ["swing_hip", "torso_hip"], min_rate=min_rate)
    return t, vc


@pytest.mark.parametrize(("scuff", "method"), [(False, "trapezoidal"), (True, "hermite-simpson")])
def test_virtual_constraint_derivatives_match_finite_differences(scuff, method, rng):
    """Outputs, their rate and acceleration, clearance in the phase variable (with and
    without the mid-step scuff allowed), lift-off: Jacobian, gradient and Hessian (the
    curves held at the Hermite–Simpson midpoints too)."""
    t, vc = full_order_hzd(3, method=method)
    vc.clearance("swing_foot", 0.02, start=0.4, scuff=scuff)
    vc.lifts_off("cycle", "stance_foot")
    opt.terms.friction_cone(t, 0.7)
    opt.terms.effort(t, power=1, smoothing=1e-2)
    p = t.problem
    p.set_guess(vc.theta_plus, 0.25)
    p.set_guess(vc.theta_minus, -0.25)
    p.set_guess(vc.alpha, rng.normal(size=(6, 2)) * 0.3)
    x = p.guess + 0.05 * rng.normal(size=p.n)
    check = opt.check_derivatives(p, x)
    assert check.jacobian_error <= 1e-6 * max(1.0, check.scale), check
    assert check.gradient_error <= 1e-6, check
    assert_hessian_matches(p, x, rng)


def test_virtual_constraint_input_errors():
    t, _ = full_order_hzd(2)
    with pytest.raises(UnknownName):
        VirtualConstraints(t, "flight", "stance", ["swing_hip"])
    with pytest.raises(UnknownName):
        VirtualConstraints(t, "step", "knee", ["swing_hip"])
    with pytest.raises(InvalidInput):
        VirtualConstraints(t, "step", "stance", ["swing_hip"], degree=2)
    _, vc = full_order_hzd(2)
    with pytest.raises(InvalidInput):
        vc.clearance("swing_foot", 0.02, start=1.0)
    with pytest.raises(UnknownName):
        vc.clearance("hand", 0.02)
    with pytest.raises(UnknownName):
        vc.lifts_off("landing", "stance_foot")


def test_a_sweep_warm_starts_each_solve_from_the_previous_one():
    """Step lengths 0.40 … 0.50 m of the biped: each warm-started solve reaches the optimum a
    cold solve finds, in fewer iterations in total."""

    def build(length):
        _, t, _ = biped_problem(nodes=6)
        t.problem.constraints[:] = [
            c for c in t.problem.constraints if not c.name.startswith("displacement")
        ]
        opt.terms.displacement(t, "base_x", length)
        opt.terms.effort(t)
        return t.problem

    lengths = [0.40, 0.45, 0.50]
    swept = opt.sweep(build, lengths)
    cold = [opt.solve(build(x)) for x in lengths]
    for a, b in zip(swept, cold, strict=True):
        assert a.success and a.violation <= 1e-8
        assert abs(a.objective - b.objective) <= 1e-6 * abs(b.objective)
    assert sum(s.iterations for s in swept[1:]) < sum(s.iterations for s in cold[1:])
    with pytest.raises(InvalidInput):
        opt.solve(biped_problem(nodes=4)[1].problem, warm=swept[0])  # another layout


def design_problem(nodes):
    """∫‖u‖² dt on the zero dynamics, μ = 0.7, |θ̇| ≥ 0.5 rad/s, clearance once ahead."""
    zd, gait, alpha, thp, thm = hzd_setup(nodes, min_rate=0.5)
    gait.set_guess(zd, alpha, thp, thm)
    gait.friction(0.7)
    gait.clearance(0.02, start=0.5, scuff=True)
    gait.minimize_effort(power=2)
    return zd, gait


def full_order_design_problem(zd, gait, nodes):
    """The same design by full-order collocation, guessed from a zero-dynamics gait."""
    t, vc = full_order_hzd(nodes, min_rate=0.5)
    vc.clearance("swing_foot", 0.02, start=0.5, scuff=True)
    vc.lifts_off("cycle", "stance_foot")
    opt.terms.friction_cone(t, 0.7)
    opt.terms.effort(t, power=2)
    vc.set_guess(zd, gait)
    return t, vc


def test_full_order_collocation_finds_the_zero_dynamics_optimum():
    """One design problem (∫‖u‖² dt, μ = 0.7, |θ̇| ≥ 0.5 rad/s, clearance ahead) solved in
    the zero dynamics and by full-order collocation of the floating biped with the curves
    held at every node: the optima agree to the transcriptions' O(h²) at 20 intervals (the
    two grids, uniform in s and in t, differ), the full-order one holds its curves and
    its ground force is inside the cone."""
    zd, gait = design_problem(20)
    zsol = opt.solve(gait.problem)
    g = gait.gait(zsol.values)
    t, vc = full_order_design_problem(zd, g, 20)
    fsol = opt.solve(t.problem)
    assert fsol.success and fsol.violation <= 1e-8
    al, tp, tm = vc.curves(fsol.values)
    assert abs(fsol.objective / zsol.objective - 1) <= 0.06
    assert np.abs(al - g["alpha"]).max() <= 0.015
    assert abs(tp - g["theta_plus"]) <= 5e-3 and abs(tm - g["theta_minus"]) <= 5e-3
    tr = t.trajectory(fsol.values, "step")
    assert abs(tr["v"][-1][2] - g["theta_dot"][-1]) <= 0.03  # θ̇⁻, stance coordinate
    forces = tr["forces"]
    assert forces[:, 1].min() > 0 and np.all(np.abs(forces[:, 0]) <= 0.7 * forces[:, 1] + 1e-8)
    for q in tr["q"]:
        s = vc.phase_of(q, [tp], [tm])
        b = bernstein(5, s, 0)[0] @ al
        assert np.abs(q[[3, 4]] - b).max() <= 1e-8


def test_hzd_cost_of_transport_is_exact_positive_work():
    """Minimizing the cost of transport on the zero dynamics (a small ∫‖u‖² dt keeps the
    torques determined where they do no positive work): at the optimum every slack is the
    positive part of its actuator's power, so the cost is the positive work per m g L."""
    zd, gait = design_problem(12)
    start = opt.solve(gait.problem)
    gait.problem.costs.clear()
    gait.minimize_cost_of_transport()
    gait.minimize_effort(power=2, weight=1e-6)
    gait.problem.set_guesses(start.values)  # the slacks are new blocks
    sol = opt.solve(gait.problem)
    assert sol.success and sol.violation <= 1e-8
    g = gait.gait(sol.values)
    slack = np.array([sol.values[f"[{j}].positive_power"] for j in range(13)])
    power = g["u"] * g["v"][:, 1:]  # the actuated coordinates' rates
    assert np.abs(slack - np.maximum(power, 0)).max() <= 1e-6 * np.abs(power).max()


def test_the_auto_hessian_tries_l_bfgs_first_then_the_exact_one(monkeypatch):
    """``hessian_approximation="auto"``: L-BFGS when it converges; when it stops (here at a
    one-iteration cap) the exact Hessian from the same start, whose optimum it returns with
    both runs' iterations and times."""
    from pinleg.optimize import nlp

    def problem():
        _, t, _ = biped_problem(nodes=4)
        opt.terms.effort(t)
        return t.problem

    exact = opt.solve(problem())
    assert exact.hessian == "exact" and exact.method == "exact Hessian"
    assert exact.stages == (("exact", exact.iterations, exact.wall_time, True),)
    quasi = opt.solve(problem(), options={"hessian_approximation": "auto"})
    assert quasi.hessian == "limited-memory" and quasi.method == "L-BFGS"
    assert len(quasi.stages) == 1
    assert quasi.objective == pytest.approx(exact.objective, rel=1e-6)
    monkeypatch.setattr(nlp, "QUASI_NEWTON_ITERATIONS", 1)
    p = problem()
    p.options["hessian_approximation"] = "auto"  # the problem's own choice counts too
    fell = opt.solve(p)
    (h1, it1, _, ok1), (h2, it2, _, ok2) = fell.stages
    assert (h1, it1, ok1, h2, ok2) == ("limited-memory", 1, False, "exact", True)
    assert fell.iterations == 1 + it2 and it2 == exact.iterations
    assert np.array_equal(fell.x, exact.x)  # the exact run from the same start
    assert fell.method == "exact Hessian after 1 L-BFGS iterations"
    # the caller's own cap holds over both runs' options, and a failure keeps both runs
    with pytest.raises(OptimizationFailed) as err:
        opt.solve(problem(), options={"hessian_approximation": "auto", "max_iter": 1})
    assert [s[1] for s in err.value.solution.stages] == [1, 1]
    with pytest.raises(InvalidInput, match="hessian_approximation"):
        opt.solve(problem(), options={"hessian_approximation": "bfgs"})


def test_a_solve_is_reproducible():
    """The same problem solved twice gives the same iterate, bit for bit (IPOPT and MUMPS
    are deterministic; pinleg's Hessian uses no random numbers)."""
    runs = []
    for _ in range(2):
        _, t, _ = biped_problem(nodes=4)
        opt.terms.effort(t)
        runs.append(opt.solve(t.problem))
    assert np.array_equal(runs[0].x, runs[1].x)
    assert runs[0].iterations == runs[1].iterations


# -- multiple shooting ----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "feet"),
    [("parallel_ankle", ()), ("ostrich_leg", ()), ("three_link_biped_floating", ("stance_foot",))],
)
def test_constrained_forward_dynamics_and_its_derivatives(name, feet, rng):
    """Accelerations under loops and a held foot are pinleg's forward dynamics (Pinocchio's
    constraintDynamics), and their derivatives by the implicit function theorem match central
    differences."""
    m = mech(name)
    t = opt.Transcription(m, [opt.Phase("a", feet, nodes=1)])
    pts, _ = t.points(feet)
    cd = d.ConstrainedDynamics(m, pts, t.selection)
    q = m.q0.copy()
    if feet:
        q = np.array([0.0, 0.0, 0.2, -0.4, 0.1])
        p = kin.foot_position(m, q, feet[0])
        q[0] -= p[0]
        q[1] -= p[2]
    basis = np.linalg.svd(pts.jacobian(q))[2][pts.size :].T
    v = basis @ rng.normal(size=basis.shape[1])
    tau = rng.normal(size=m.n_act)
    a, _, dq, dv, dt = cd(q, v, tau)
    assert np.abs(a - dyn.forward_dynamics(m, q, v, tau, contacts=list(feet)).a).max() <= 1e-10
    scale = max(1.0, np.abs(dq).max())
    for jac, f, x in (
        (dq, lambda z: np.concatenate(cd(z, v, tau)[:2]), q),
        (dv, lambda z: np.concatenate(cd(q, z, tau)[:2]), v),
        (dt, lambda z: np.concatenate(cd(q, v, z)[:2]), tau),
    ):
        assert np.abs(jac - fd(f, x)).max() <= 1e-8 * scale


class ConstantTorque:
    """The simplest law: ``τ = p``."""

    def __init__(self, mech):
        self.size, self.nv = mech.n_act, mech.nv

    def __call__(self, q, v, p):
        n = self.size
        return p.copy(), np.zeros((n, self.nv)), np.zeros((n, self.nv)), np.eye(n)


def test_a_shooting_segment_is_rk4_of_the_closed_loop_dynamics():
    """One segment of the parallel ankle under constant torques against DOP853 (loops
    projected): RK4's error falls 16x per halving of its step (fourth order)."""
    m = mech("parallel_ankle")
    law = ConstantTorque(m)
    tau = np.array([0.3, -0.2])
    ref = dyn.simulate(
        m,
        m.q0,
        np.zeros(m.nv),
        duration=0.3,
        dt=0.3,
        law=lambda t, q, v: tau,
        rtol=1e-11,
        atol=1e-12,
        joint_limits="ignore",
    )
    errors = []
    for steps in (16, 32):
        t = opt.MultipleShooting(m, [opt.Phase("fall", nodes=1, duration=0.3)], law, steps=steps)
        x1, *_ = t.flows["fall"](np.concatenate([m.q0, np.zeros(m.nv)]), tau, 0.3)
        errors.append(np.abs(x1[: m.nv] - ref.q[-1]).max())
    assert np.abs(ref.q[-1] - m.q0).max() > 0.3
    assert 14 <= errors[0] / errors[1] <= 18, errors


def shooting_walk(nodes, steps, theta=(0.2, -0.2), duration=0.6):
    """The floating biped's periodic step under PD tracking of Bezier virtual constraints
    (400 N·m/rad, 40 N·m·s/rad), by multiple shooting."""
    m = mech("three_link_biped_floating")
    spec = registry.bundled("three_link_biped").relabel
    relabel = dyn.relabel_matrix(m, spec["joints"], spec["matrix"])
    law = opt.OutputPD(
        m,
        "stance",
        ["swing_hip", "torso_hip"],
        theta_plus=theta[0],
        theta_minus=theta[1],
        degree=5,
        kp=400.0,
        kd=40.0,
    )
    phase = opt.Phase("step", ("stance_foot",), nodes, (0.1, 3.0), guess=duration)
    t = opt.MultipleShooting(
        m,
        [phase],
        law,
        cycle=opt.ImpactJoin(("swing_foot",), relabel=relabel),
        free=["base_x"],
        steps=steps,
    )
    return m, t, law


def test_shooting_derivatives_match_finite_differences(rng):
    """Flow continuity (exact RK4 sensitivities, through the stance foot and the impact),
    torque limits and friction at the nodes, the effort per distance: Jacobian and gradient."""
    m, t, law = shooting_walk(2, 6)
    opt.terms.displacement(t, "base_x", 0.3)
    t.friction_cone(0.7)
    t.minimize_effort(per_distance="base_x")
    p = t.problem
    s = np.arange(6) / 5  # the guessed motion's outputs, linear in s: Bezier α_k = h(k/M)
    p.set_guess(t.parameters, law.pack(np.column_stack([-0.4 + 0.8 * s, -0.1 + 0.4 * s])))
    pv = t.vars["step"]
    for k, s in enumerate(pv.fractions):
        phi = 0.2 - 0.4 * s
        q = np.array([0.0, 0.0, phi, -2 * phi, 0.1 - phi])
        f = kin.foot_position(m, q, "stance_foot")
        q[0] -= f[0]
        q[1] -= f[2]
        p.set_guess(pv.q[k], q)
        p.set_guess(pv.v[k], [0.8, 0.0, -0.8, 1.6, 0.8])
    x = p.guess + 0.01 * rng.normal(size=p.n)
    check = opt.check_derivatives(p, x)
    assert check.jacobian_error <= 1e-6 * max(1.0, check.scale), check
    assert check.gradient_error <= 1e-6 * max(1.0, np.abs(p.gradient(x)).max()), check
    with pytest.raises(InvalidInput, match="shooting"):
        opt.terms.effort(t)
    with pytest.raises(InvalidInput, match="actuator"):
        opt.OutputPD(m, "stance", ["swing_hip"], theta_plus=0.2, theta_minus=-0.2)


def pd_walk_guess(t, law, zd, g, steps=8):
    """Guess a shooting walk from the closed loop itself: the last step of a PD walk
    (simulate_hybrid) started on the zero-dynamics gait ``g``'s orbit."""
    import dataclasses

    from pinleg.control.zero_dynamics import walking_modes

    al, tp, tm = g["alpha"], g["theta_plus"], g["theta_minus"]
    p0 = law.pack(al)
    t.problem.set_guess(t.parameters, p0)
    single = walking_modes(zd, al, theta_plus=tp, theta_minus=tm, kp=law.kp, kd=law.kd)["single"]
    modes = {"single": dataclasses.replace(single, law=lambda _, q, v: law(q, v, p0)[0])}
    step = zd.step(al, tp, tm)
    q, d1, _ = zd.surface(al, tp, tm, 0.0)
    qf, vf = zd.floating_state(q, d1 * step.delta * -np.sqrt(2 * step.fixed_point))
    sim = dyn.simulate_hybrid(
        t.mech,
        modes,
        "single",
        qf,
        vf,
        duration=steps * 1.1 * g["t"][-1],
        dt=1e-3,
        max_events=2 * steps,
    )
    first, last = sim.events[-3], sim.events[-2]
    keep = (sim.t > first.t) & (sim.t < last.t)
    qs = np.vstack([first.q_plus, sim.q[keep], last.q_minus])
    vs = np.vstack([first.v_plus, sim.v[keep], last.v_minus])
    ts = np.concatenate([[first.t], sim.t[keep], [last.t]])
    qs[:, 0] -= kin.foot_position(t.mech, qs[0], "stance_foot")[0]
    t.set_guess("step", ts - ts[0], qs, vs)
    t.guess_impacts()
    return modes


def test_multiple_shooting_finds_the_closed_loop_orbit():
    """With the curves fixed, shooting solves for the PD walker's periodic step (a square
    system: no cost). simulate_hybrid (RK4 at 1 ms, the touchdown located as an event) from
    the solution's first node lands after the solution's duration in the state the solution
    starts from (relabelled), to the shooting's RK4 error."""
    zd, gait = design_problem(12)
    g = gait.gait(opt.solve(gait.problem).values)
    m, t, law = shooting_walk(4, 10, (g["theta_plus"], g["theta_minus"]), g["t"][-1])
    modes = pd_walk_guess(t, law, zd, g)
    p0 = law.pack(g["alpha"])
    t.problem.set_bounds(t.parameters, p0, p0)
    sol = opt.solve(t.problem, options={"hessian_approximation": "limited-memory"})
    assert sol.success and sol.violation <= 1e-8
    tr = t.trajectory(sol.values, "step")
    one = dyn.simulate_hybrid(
        m,
        modes,
        "single",
        tr["q"][0],
        tr["v"][0],
        duration=1.5 * tr["t"][-1],
        dt=1e-3,
        max_events=2,
    )
    event = one.events[0]
    assert abs(event.t - tr["t"][-1]) <= 1e-5  # [s]; measured 2e-7
    start = np.concatenate([tr["q"][0][1:], tr["v"][0]])  # base_x is free
    after = np.concatenate([event.q_plus[1:], event.v_plus])
    assert np.abs(after - start).max() <= 2e-4  # measured 4e-5 (10 RK4 steps of 15 ms)


def pd_curve_design(nodes=4, steps=10):
    """The PD walker's periodic step on the zero-dynamics optimum's curves (the square
    problem), then its curves re-optimized by shooting for ∫‖τ‖² dt at the same step length,
    μ = 0.7, swing foot above ground at the nodes. Returns both solutions and the pieces."""
    zd, gait = design_problem(12)
    g = gait.gait(opt.solve(gait.problem).values)
    theta = (g["theta_plus"], g["theta_minus"])
    m, t, law = shooting_walk(nodes, steps, theta, g["t"][-1])
    modes = pd_walk_guess(t, law, zd, g)
    p0 = law.pack(g["alpha"])
    t.problem.set_bounds(t.parameters, p0, p0)
    t.minimize_effort()
    fixed = opt.solve(t.problem, options={"hessian_approximation": "limited-memory"})
    q = t.trajectory(fixed.values, "step")["q"]
    length = float(q[-1][0] - q[0][0])
    m, design, law = shooting_walk(nodes, steps, theta, g["t"][-1])
    design.problem.set_guesses(fixed.values)
    opt.terms.displacement(design, "base_x", length)
    opt.terms.clearance(design, "step", "swing_foot", 0.0)
    design.friction_cone(0.7)
    design.minimize_effort()
    return fixed, opt.solve(design.problem), design, law, modes


@pytest.mark.slow
def test_shooting_redesigns_the_curves_for_the_pd_closed_loop():
    """The curves re-optimized for the PD closed loop (about a minute): a periodic orbit of
    the closed loop by simulate_hybrid, cheaper than the zero-dynamics curves under the same
    law at the same step length."""
    import dataclasses

    fixed, sol, t, law, modes = pd_curve_design()
    assert sol.success and sol.violation <= 1e-8
    assert sol.objective < fixed.objective
    p = sol.values["parameters"]
    single = dataclasses.replace(modes["single"], law=lambda _, q, v: law(q, v, p)[0])
    tr = t.trajectory(sol.values, "step")
    one = dyn.simulate_hybrid(
        t.mech,
        {"single": single},
        "single",
        tr["q"][0],
        tr["v"][0],
        duration=1.5 * tr["t"][-1],
        dt=1e-3,
        max_events=2,
    )
    event = one.events[0]
    assert abs(event.t - tr["t"][-1]) <= 1e-4
    start = np.concatenate([tr["q"][0][1:], tr["v"][0]])
    assert np.abs(np.concatenate([event.q_plus[1:], event.v_plus]) - start).max() <= 1e-3


def test_a_rolling_foot_in_collocation_is_the_dynamics_rolling_contact(rng):
    """seed 004's round foot (Eq. 2) in a transcription: at a rolled stance state the node's
    equations of motion, position, velocity and acceleration rows vanish at the accelerations
    and ground force of forward_dynamics with the same RollingContact."""
    import pinleg

    m = pinleg.load("sea_hopper")
    r = 0.05
    foot = dyn.RollingContact("foot", r)
    q = m.q0.copy()
    q[2:] = [0.1, -0.25, -0.05]  # pitch, hip, leg: the leg turned and compressed
    data = m.model.createData()
    fid = m.model.getFrameId("foot")

    def centre(q):
        pin.framesForwardKinematics(m.model, data, q)
        return data.oMf[fid]

    q[1] += r - centre(q).translation[2]  # the centre r above the ground
    rot = centre(q).rotation
    q[0] -= centre(q).translation[0] - r * np.arctan2(rot[0, 2], rot[2, 2])  # contact at x = 0
    rows, _ = dyn.constraint_rows(m, q, np.zeros(m.nv), contacts=[foot])
    basis = np.linalg.svd(rows)[2][np.linalg.matrix_rank(rows) :].T
    v = basis @ rng.normal(size=basis.shape[1])
    tau = rng.normal(size=m.n_act)
    fd = dyn.forward_dynamics(m, q, v, tau, contacts=[foot])
    t = opt.Transcription(m, [opt.Phase("stance", ("foot",), 1)], rolling={"foot": r})
    p, pv = t.problem, t.vars["stance"]
    _, axes = pv.foot_rows["foot"]
    for k in range(len(pv.q)):
        for var, value in (
            (pv.q[k], q),
            (pv.v[k], v),
            (pv.a[k], fd.a),
            (pv.tau[k], tau),
            (pv.forces[k], fd.contact_forces[0][axes]),
        ):
            p.set_bounds(var, -np.inf, np.inf)
            p.set_guess(var, value)
    x = p.guess
    checked = 0
    for c in p.constraints:
        if c.name.split(".")[-1] in ("dynamics", "position", "velocity", "acceleration"):
            val = np.ravel(c.fn(*[x[b.index].reshape(b.shape) for b in c.blocks])[0])
            assert np.abs(val).max() <= 1e-9, (c.name, val)
            checked += 1
    assert checked >= 8
    with pytest.raises(UnsupportedModel, match="x-z plane"):
        opt.Transcription(
            mech("hybrid_quadruped_leg"),
            [opt.Phase("s", (), 1)],
            rolling={mech("hybrid_quadruped_leg").feet[0]: 0.02},
        )
