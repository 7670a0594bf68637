"""Seed 004's 1-D hop on series elastic actuation: collocation against the hybrid simulator."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import pinleg
from pinleg import dynamics as dyn
from pinleg import optimize as opt
from pinleg.exceptions import DriveLimitExceeded, InvalidInput, UnknownName
from pinleg.model.drives import MotorScaling
from pinleg.studies import seed004


def hop(method, nodes, terms=3):
    """Seed 004's in-place hop of ``sea_hopper_1d`` under c_F2 = ∫ F_l² dt (Eq. 14): fall
    from the apex, touchdown (inelastic), stance until the normal force vanishes, rise back
    to the apex; the leg's motor moves as a Fourier series (Eq. 11) behind its spring."""
    settings = seed004.Settings(nodes=nodes, terms=terms, method=method)
    h = seed004.hop(settings, "F2")
    return h.mech, h.transcription


def test_series_elastic_drive_derivatives_match_finite_differences(rng):
    """The spring's force from the Fourier motion (through every phase duration, as the
    gait's period and each sample's time): Jacobian and gradient."""
    _, t = hop("hermite-simpson", 3)
    p = t.problem
    p.set_guess("leg.fourier", rng.normal(size=(3, 2)) * 0.1)
    check = opt.check_derivatives(p, p.guess + 0.01 * rng.normal(size=p.n))
    assert check.jacobian_error <= 1e-6 * max(1.0, check.scale), check
    assert check.gradient_error <= 1e-6, check


def test_an_optimized_hop_is_a_periodic_orbit_of_the_hybrid_dynamics():
    """The c_F2-optimal hop (Hermite–Simpson, 10 intervals per phase), re-simulated by
    simulate_hybrid from its apex with its own Fourier motion behind the spring (touchdown and
    lift-off located as events): the events fall at the optimizer's phase ends, one period
    returns to the apex, and ∫ F_l² dt over the simulation is the optimizer's cost to 1e-4."""
    settings = seed004.Settings(nodes=10, terms=3)
    g = seed004.optimize(settings, "F2")
    assert g.status == 0 and g.violation <= 1e-8
    assert [e.name for e in g.sim.events] == ["touchdown", "liftoff"]
    assert g.event_error <= 1e-3  # [√(l0/g)]
    assert g.periodicity <= 2e-3
    assert abs(g.costs["F2"] / g.objective - 1) <= 1e-4
    # the copper losses of a motor on this motion: the optimizer's quadrature against the
    # simulation's (the rotor's force from the motion's own acceleration)
    h = seed004.hop(settings, "F2")
    t = h.transcription
    motor = MotorScaling().normalized(5.0, 0.4, 0.6).motor(1.0, 2.0)
    t.problem.costs.clear()
    opt.terms.motor_cost(t, "leg", "loss", motor)
    t.problem.set_guesses(g.values)
    assert abs(g.duty().copper_loss(motor) / t.problem.objective(t.problem.guess) - 1) <= 1e-4
    forces = t.trajectory(g.values, "stance")["forces"]
    assert forces.min() >= -1e-9  # the ground pushes


def test_motor_cost_derivatives_match_finite_differences(rng):
    """Copper losses with the transmission free, positive mechanical and electrical work
    through slacks, the rotor's inertia included (seed 004's normalized motor at ρ = 1):
    Jacobian and gradient."""
    motor = MotorScaling().normalized(5.0, 0.4, 0.6).motor(1.0, 2.0)
    _, t = hop("hermite-simpson", 2)
    t.problem.costs.clear()
    vmax = t.problem.variable("leg.max_speed", 1, 0.5, 10.0, 2.0)
    opt.terms.motor_cost(t, "leg", "loss", motor, max_speed=vmax)
    opt.terms.motor_cost(t, "leg", "mech", motor)
    opt.terms.motor_cost(t, "leg", "el", motor, weight=0.5)
    p = t.problem
    p.set_guess("leg.fourier", rng.normal(size=(3, 2)) * 0.1)
    x = p.guess + 0.01 * rng.normal(size=p.n)
    check = opt.check_derivatives(p, x, hessian=True)
    assert check.jacobian_error <= 1e-6 * max(1.0, check.scale), check
    assert check.gradient_error <= 1e-6 * max(1.0, np.abs(p.gradient(x)).max()), check
    # the Lagrangian's Hessian: the series elastic rows and the motor costs give theirs
    # exactly (jets through the Fourier motion), checked against central differences of the
    # exact gradient to rounding (their forward differences were ~1e-4 off here); a wrong
    # linearity declaration or jet rule is O(1) off
    motor_terms = [c for c in [*p.constraints, *p.costs] if "[leg]" in c.name]
    assert motor_terms and all(c.hessian is not None for c in motor_terms)
    assert check.hessian_error <= 1e-8, check
    with pytest.raises(InvalidInput, match="kind"):
        opt.terms.motor_cost(t, "leg", "heat", motor)
    with pytest.raises(InvalidInput, match="motor model"):
        opt.terms.motor_cost(t, "leg", "el")


def peak_design(nodes, terms=3):
    """c_peak (Eq. 21): the smallest motor ρ_mot, and its transmission, that hops in place."""
    m, t = hop("hermite-simpson", nodes, terms)
    scaling = MotorScaling().normalized(5.0, 0.4, 0.6)
    p = t.problem
    rho = p.variable("leg.rho", 1, 1e-3, 10.0, 1.0)
    vmax = p.variable("leg.max_speed", 1, 1e-2, 20.0, 2.0)
    opt.terms.motor_limits(t, "leg", scaling, rho, vmax)
    return m, t, scaling, rho, vmax


def test_motor_limit_derivatives_match_finite_differences(rng):
    _, t, _, _, _ = peak_design(2)
    p = t.problem
    p.set_guess("leg.fourier", rng.normal(size=(3, 2)) * 0.1)
    x = p.guess + 0.01 * rng.normal(size=p.n)
    check = opt.check_derivatives(p, x, hessian=True)
    assert check.jacobian_error <= 1e-6 * max(1.0, check.scale), check
    assert check.hessian_error <= 1e-6, check  # exact, not differences (those: ~1e-4)
    assert all(c.hessian is not None for c in p.constraints if "motor_limits" in c.name)


def test_a_guess_from_the_springs_satisfies_their_rows(rng):
    """guess_motion recovers a motor motion the joint follows, guess_torques puts the
    spring's force in the torques, guess_slacks the power in its slacks: their rows hold
    at the guess."""
    _, t = hop("hermite-simpson", 3)
    p = t.problem
    spring = t.mech.drives["leg"].spring
    c_true = rng.normal(size=(3, 2)) * 0.05
    p.set_guess("leg.fourier", c_true)
    # the leg's joint at the spring's rest plus the motor motion, no torque: u follows q
    for pv in t.vars.values():
        for k in range(len(pv.q)):
            p.set_guess(pv.tau[k], np.zeros(t.n_act))
    opt.terms.guess_torques(t, "leg")  # τ = k (q0 + u − q) + b (u̇ − q̇)
    rows = [c for c in p.constraints if "series_elastic" in c.name]
    largest = max(np.abs(c.fn(*p._args(p.guess, c.blocks))[0]).max() for c in rows)
    assert largest <= 1e-12
    # guess_motion inverts the fit (which leaves the damper out): with the torques an
    # undamped spring carries, it recovers the motion
    drive = t.mech.drives["leg"]
    t.mech.drives["leg"] = dataclasses.replace(
        drive, spring=dataclasses.replace(spring, damping=0.0)
    )
    opt.terms.guess_torques(t, "leg")
    p.set_guess("leg.fourier", np.zeros((3, 2)))
    assert np.allclose(opt.terms.guess_motion(t, "leg"), c_true, atol=1e-10)
    t.mech.drives["leg"] = drive
    opt.terms.guess_torques(t, "leg")
    with pytest.raises(InvalidInput, match="series_elastic first"):
        opt.terms.guess_motion(t, "hip")
    motor = MotorScaling().normalized(5.0, 0.4, 0.6).motor(1.0, 2.0)
    opt.terms.motor_cost(t, "leg", "el", motor)
    slack_rows = [con for _, con in t.slacks]
    before = min(con.fn(*p._args(p.guess, con.blocks))[0].min() for con in slack_rows)
    opt.terms.guess_slacks(t)
    after = [float(con.fn(*p._args(p.guess, con.blocks))[0][0]) for con in slack_rows]
    assert before < -1e-6  # zero slacks violate p ≥ P where the power is positive
    assert min(after) >= -1e-12
    assert min(p.value(p.guess, s)[0] for s, _ in t.slacks) >= 0.0


def test_the_smallest_motor_that_hops_is_at_its_limits():
    """Minimizing ρ_mot over the hop, the motor and the transmission: evaluated by pinleg's
    DCMotor at the samples (independently of the transcription's constraint), the optimal
    motor is used exactly up to its Eq. 8 limits, and a motor 2 % smaller on the same
    transmission is refused."""
    m, t, scaling, rho, vmax = peak_design(10)
    t.problem.costs.clear()
    t.problem.minimize("c_peak", [rho], lambda r: (float(r[0]), [np.ones(1)]))
    sol = opt.solve(t.problem)
    assert sol.success and sol.violation <= 1e-8
    r, v = float(sol.values["leg.rho"][0]), float(sol.values["leg.max_speed"][0])
    durations = [float(sol.values[f"{n}.T"][0]) for n in t.vars]
    c = sol.values["leg.fourier"]
    motion = dyn.FourierMotion(1.0 / sum(durations), tuple(c[:, 0]), tuple(c[:, 1]))
    times = np.concatenate(
        [
            np.cumsum([0.0, *durations])[i] + t.vars[n].fractions * durations[i]
            for i, n in enumerate(t.vars)
        ]
    )
    tau = np.concatenate([t.trajectory(sol.values, n)["tau"][:, 0] for n in t.vars])
    _, ud, udd = motion(times)
    motor = scaling.motor(r, v)
    force = motor.motor_force(tau, udd)
    use = max(np.abs(force).max() / motor.force_limit, np.abs(ud).max() / motor.speed_limit)
    assert abs(use - 1) <= 1e-6  # the optimal motor is used up to its limit, not beyond
    smaller = scaling.motor(0.98 * r, v)
    with pytest.raises(DriveLimitExceeded):
        smaller.check(smaller.motor_force(tau, udd), ud, "leg")


def test_series_elastic_drive_input_errors():
    m, t = hop("trapezoidal", 2)
    with pytest.raises(UnknownName):
        opt.terms.series_elastic(t, "hip")
    biped = opt.Transcription(
        pinleg.load("three_link_biped_floating"), [opt.Phase("a", ("stance_foot",), 2)]
    )
    with pytest.raises(InvalidInput, match="series_elastic"):
        opt.terms.series_elastic(biped, biped.mech.actuators[0])
