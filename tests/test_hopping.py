"""Seed 004's 1-D hop on series elastic actuation: collocation against the hybrid simulator."""

from __future__ import annotations

import numpy as np
import pytest

import pinleg
from pinleg import dynamics as dyn
from pinleg import optimize as opt
from pinleg.exceptions import InvalidInput, UnknownName

APEX = 0.15  # base height at the apex: the foot centre 0.15 above the ground [l0]


def hop(method, nodes, terms=3):
    """In-place hopping of ``sea_hopper_1d``: fall from the apex, touchdown (inelastic), stance
    until the normal force vanishes, rise back to the apex; the leg's motor moves as a Fourier
    series (Eq. 11) behind its spring; c_F2 = ∫ F_l² dt (Eq. 14)."""
    m = pinleg.load("sea_hopper_1d")
    phases = [opt.Phase("fall", (), nodes, (0.1, 3.0)), opt.Phase("stance", ("foot",), nodes,
                                                                   (0.1, 3.0)),
              opt.Phase("rise", (), nodes, (0.1, 3.0))]
    t = opt.Transcription(m, phases, [opt.Impact(("foot",)), None], cycle="continuous",
                          method=method)
    opt.terms.series_elastic(t, "leg", terms)
    p = t.problem
    fly = np.sqrt(2 * (APEX + 0.05))  # ballistic fall to the foot's touchdown (g = 1)
    for name, pv in t.vars.items():
        for k, s in enumerate(pv.fractions):
            q, v = np.zeros(2), np.zeros(2)
            if name == "fall":
                q[0], v[0] = APEX - 0.5 * (s * fly) ** 2, -s * fly
            elif name == "rise":
                q[0], v[0] = APEX - 0.5 * ((1 - s) * fly) ** 2, (1 - s) * fly
            else:
                q[0] = -0.05 - 0.1 * np.sin(np.pi * s)
                q[1] = q[0] + 0.05
            p.set_guess(pv.q[k], q)
            p.set_guess(pv.v[k], v)
        p.set_guess(pv.duration, fly if name != "stance" else 0.8)
    fall, stance = t.vars["fall"], t.vars["stance"]
    p.set_bounds(fall.q[0], [APEX, -np.inf], [APEX, np.inf])
    p.set_bounds(fall.v[0], 0.0, 0.0)
    p.set_bounds(stance.forces[-1], 0.0, 0.0)  # lift-off: the normal force reaches zero
    opt.terms.friction_cone(t, 1.0)  # unilateral
    opt.terms.effort(t)
    return m, t


def test_series_elastic_drive_derivatives_match_finite_differences(rng):
    """The spring's force from the Fourier motion (through every phase duration, as the
    gait's period and each sample's time): Jacobian and gradient."""
    _, t = hop("hermite-simpson", 3)
    p = t.problem
    p.set_guess("leg.fourier", rng.normal(size=(3, 2)) * 0.1)
    check = opt.check_derivatives(p, p.guess + 0.01 * rng.normal(size=p.n))
    assert check.jacobian_error <= 1e-6 * max(1.0, check.scale), check
    assert check.gradient_error <= 1e-6, check


def test_an_optimised_hop_is_a_periodic_orbit_of_the_hybrid_dynamics():
    """The c_F2-optimal hop (Hermite–Simpson, 10 intervals per phase), re-simulated by
    simulate_hybrid from its apex with its own Fourier motion behind the spring (touchdown and
    lift-off located as events): the events fall at the optimiser's phase ends, one period
    returns to the apex, and ∫ F_l² dt over the simulation is the optimiser's cost to 1e-4."""
    m, t = hop("hermite-simpson", 10)
    sol = opt.solve(t.problem)
    assert sol.success and sol.violation <= 1e-8
    durations = [float(sol.values[f"{n}.T"][0]) for n in t.vars]
    c = sol.values["leg.fourier"]
    motion = dyn.FourierMotion(1.0 / sum(durations), tuple(c[:, 0]), tuple(c[:, 1]))
    law = dyn.series_elastic_law(m, {"leg": motion})
    modes = {
        "flight": dyn.Mode((), [dyn.Transition("touchdown", dyn.foot_height(m, "foot"), "stance",
                                               dyn.impact_reset(m, ["foot"]))]),
        "stance": dyn.Mode(("foot",), [dyn.Transition(
            "liftoff", dyn.normal_force(m, "foot", ["foot"], law), "flight")]),
    }
    q0, v0 = sol.values["fall[0].q"], sol.values["fall[0].v"]
    sim = dyn.simulate_hybrid(m, modes, "flight", q0, v0, sum(durations), 1e-3, law)
    assert [e.name for e in sim.events] == ["touchdown", "liftoff"]
    ends = np.cumsum(durations)[:2]
    assert np.abs(np.array([e.t for e in sim.events]) - ends).max() <= 1e-4  # [s]; 1e-5 seen
    assert np.abs(np.concatenate([sim.q[-1] - q0, sim.v[-1] - v0])).max() <= 5e-4  # 8e-5 seen
    tau = sim.tau_act[:, 0]
    cost = float(np.sum(0.5 * (tau[1:] ** 2 + tau[:-1] ** 2) * np.diff(sim.t)))
    assert abs(cost / sol.objective - 1) <= 1e-4  # 1.4e-5 seen
    # the copper losses of a motor on this motion, the optimiser's quadrature against the
    # simulation's (the rotor's force from the motion's own acceleration)
    from pinleg.model.drives import MotorScaling

    motor = MotorScaling().normalised(5.0, 0.4, 0.6).motor(1.0, 2.0)
    t.problem.costs.clear()
    opt.terms.motor_cost(t, "leg", "loss", motor)
    force = motor.motor_force(tau, motion(sim.t)[2])
    loss = motor.thermal_loss(force)
    simulated = float(np.sum(0.5 * (loss[1:] + loss[:-1]) * np.diff(sim.t)))
    assert abs(simulated / t.problem.objective(sol.x) - 1) <= 1e-4
    assert t.trajectory(sol.values, "stance")["forces"].min() >= -1e-9  # the ground pushes


def test_motor_cost_derivatives_match_finite_differences(rng):
    """Copper losses with the transmission free, positive mechanical and electrical work
    through slacks, the rotor's inertia included (seed 004's normalised motor at ρ = 1):
    Jacobian and gradient."""
    from pinleg.model.drives import MotorScaling

    motor = MotorScaling().normalised(5.0, 0.4, 0.6).motor(1.0, 2.0)
    _, t = hop("hermite-simpson", 2)
    t.problem.costs.clear()
    vmax = t.problem.variable("leg.max_speed", 1, 0.5, 10.0, 2.0)
    opt.terms.motor_cost(t, "leg", "loss", motor, max_speed=vmax)
    opt.terms.motor_cost(t, "leg", "mech", motor)
    opt.terms.motor_cost(t, "leg", "el", motor, weight=0.5)
    p = t.problem
    p.set_guess("leg.fourier", rng.normal(size=(3, 2)) * 0.1)
    x = p.guess + 0.01 * rng.normal(size=p.n)
    check = opt.check_derivatives(p, x)
    assert check.jacobian_error <= 1e-6 * max(1.0, check.scale), check
    assert check.gradient_error <= 1e-6 * max(1.0, np.abs(p.gradient(x)).max()), check
    with pytest.raises(InvalidInput, match="kind"):
        opt.terms.motor_cost(t, "leg", "heat", motor)
    with pytest.raises(InvalidInput, match="motor model"):
        opt.terms.motor_cost(t, "leg", "el")


def peak_design(nodes, terms=3):
    """c_peak (Eq. 21): the smallest motor ρ_mot, and its transmission, that hops in place."""
    from pinleg.model.drives import MotorScaling

    m, t = hop("hermite-simpson", nodes, terms)
    scaling = MotorScaling().normalised(5.0, 0.4, 0.6)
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
    check = opt.check_derivatives(p, x)
    assert check.jacobian_error <= 1e-6 * max(1.0, check.scale), check


def test_the_smallest_motor_that_hops_is_at_its_limits():
    """Minimising ρ_mot over the hop, the motor and the transmission: evaluated by pinleg's
    DCMotor at the samples (independently of the transcription's constraint), the optimal
    motor is used exactly up to its Eq. 8 limits, and a motor 2 % smaller on the same
    transmission is refused."""
    from pinleg.exceptions import DriveLimitExceeded

    m, t, scaling, rho, vmax = peak_design(10)
    t.problem.costs.clear()
    t.problem.minimize("c_peak", [rho], lambda r: (float(r[0]), [np.ones(1)]))
    sol = opt.solve(t.problem)
    assert sol.success and sol.violation <= 1e-8
    r, v = float(sol.values["leg.rho"][0]), float(sol.values["leg.max_speed"][0])
    durations = [float(sol.values[f"{n}.T"][0]) for n in t.vars]
    c = sol.values["leg.fourier"]
    motion = dyn.FourierMotion(1.0 / sum(durations), tuple(c[:, 0]), tuple(c[:, 1]))
    times = np.concatenate([np.cumsum([0.0, *durations])[i] + t.vars[n].fractions * durations[i]
                            for i, n in enumerate(t.vars)])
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
    biped = opt.Transcription(pinleg.load("three_link_biped_floating"),
                              [opt.Phase("a", ("stance_foot",), 2)])
    with pytest.raises(InvalidInput, match="series_elastic"):
        opt.terms.series_elastic(biped, biped.mech.actuators[0])
