"""Hybrid simulation: guards located exactly, resets applied, contact phases held."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from conftest import mech
from helpers import swap_legs

from pinleg import dynamics as dyn
from pinleg import exceptions
from pinleg import kinematics as kin
from pinleg.dynamics import hybrid as hy
from pinleg.exceptions import InvalidInput, NonFiniteResult, UnknownName
from pinleg.model.registry import parameters
from pinleg.references import three_link as tl

# pinleg's (stance, swing_hip, torso_hip) = T φ with φ the seed's absolute angles
T = np.array([[1.0, 0, 0], [-1, 1, 0], [-1, 0, 1]])


def hopper_modes(m, tau):
    return {
        "flight": hy.Mode(
            (),
            (
                hy.Transition(
                    "touchdown", hy.foot_height(m, "foot"), "stance", hy.impact_reset(m, ["foot"])
                ),
            ),
        ),
        "stance": hy.Mode(
            ("foot",),
            (
                hy.Transition(
                    "liftoff", hy.normal_force(m, "foot", contacts=["foot"], law=tau), "flight"
                ),
            ),
        ),
    }


def hopper_tau(t, q, v):
    """A virtual leg spring and a hip held at zero (normalized units)."""
    return np.array([-5.0 * q[3] - 1.0 * v[3], -30.0 * q[4] - 0.5 * v[4]])


def drop(m, height=0.2, forward=0.0):
    q = m.q0.copy()
    q[1] = height
    v = np.zeros(m.nv)
    v[0] = forward
    return q, v


def test_hopper_hops():
    """Drop, touchdown, stance, lift-off, flight, and again, with every event exact."""
    m = mech("sea_hopper")
    q, v = drop(m)
    foot0 = kin.foot_position(m, q, "foot")[2]
    sim = hy.simulate_hybrid(
        m, hopper_modes(m, hopper_tau), "flight", q, v, duration=6.0, dt=2e-3, law=hopper_tau
    )
    names = [e.name for e in sim.events]
    assert len(names) >= 6 and names == ["touchdown", "liftoff"] * (len(names) // 2) + (
        ["touchdown"] if len(names) % 2 else []
    )
    g = -m.model.gravity.linear[2]
    # the first flight is a free fall of the whole robot: touchdown at sqrt(2 h / g)
    assert abs(sim.events[0].t - np.sqrt(2 * foot0 / g)) <= 1e-9
    for e in sim.events:
        assert abs(e.guard) <= 1e-9
        if e.name == "touchdown":
            assert abs(kin.foot_position(m, e.q_minus, "foot")[2]) <= 1e-9
            assert np.abs(kin.foot_velocity(m, e.q_plus, e.v_plus, foot="foot")).max() <= 1e-10
            assert dyn.kinetic_energy(m, e.q_plus, e.v_plus) <= dyn.kinetic_energy(
                m, e.q_minus, e.v_minus
            )
    # the foot is never below the ground in flight, and leaves it after each lift-off
    for mode, t0, t1 in sim.phases():
        if mode == "flight":
            ks = np.flatnonzero((sim.t >= t0) & (sim.t <= t1))
            z = np.array([kin.foot_position(m, sim.q[k], "foot")[2] for k in ks])
            assert z.min() >= -1e-9 and (t1 - t0 < 0.1 or z.max() > 1e-3)
    assert sim.contact_drift.max() <= 1e-8


def test_flight_is_ballistic():
    """In flight no horizontal force acts: the centre of mass keeps its horizontal velocity,
    and its height follows the parabola."""
    m = mech("sea_hopper")
    q, v = drop(m, forward=0.3)
    sim = hy.simulate_hybrid(
        m, hopper_modes(m, hopper_tau), "flight", q, v, duration=0.6, dt=1e-2, law=hopper_tau
    )
    assert not sim.events
    data = m.model.createData()
    g = -m.model.gravity.linear[2]
    c0 = pin.centerOfMass(m.model, data, sim.q[0], sim.v[0]).copy()
    vc0 = data.vcom[0].copy()
    for k in range(len(sim.t)):
        c = pin.centerOfMass(m.model, data, sim.q[k], sim.v[k])
        t = sim.t[k]
        assert abs(data.vcom[0][0] - vc0[0]) <= 1e-9
        assert abs(c[2] - (c0[2] + vc0[2] * t - 0.5 * g * t * t)) <= 1e-9


def test_a_slipping_foot_ends_the_simulation():
    """Hopping forward, the no-slip stance foot needs more and more friction as its normal
    force falls before lift-off: with μ = 1 the friction-margin guard stops the run there,
    with the margin at zero."""
    m = mech("sea_hopper")
    q, v = drop(m, forward=0.3)
    modes = hopper_modes(m, hopper_tau)
    slip = hy.Transition(
        "slip", hy.friction_margin(m, "foot", contacts=["foot"], mu=1.0, law=hopper_tau), None
    )
    modes["stance"] = hy.Mode(("foot",), (*modes["stance"].transitions, slip))
    sim = hy.simulate_hybrid(m, modes, "flight", q, v, duration=6.0, dt=2e-3, law=hopper_tau)
    last = sim.events[-1]
    assert last.name == "slip" and last.target is None and abs(last.guard) <= 1e-9
    assert sim.t[-1] == last.t < 6.0
    f = dyn.forward_dynamics(
        m, last.q_minus, last.v_minus, hopper_tau(0, last.q_minus, last.v_minus), contacts=["foot"]
    )
    fz, ft = f.contact_forces[0][2], np.hypot(*f.contact_forces[0][:2])
    assert fz > 0 and abs(ft - 1.0 * fz) <= 1e-8
    assert [e.name for e in sim.events] == ["touchdown", "slip"]


def test_a_state_past_a_guard_leaves_its_mode_at_once():
    """Standing on the ground while the leg actuator pulls the foot up: the stance lasts no
    time, and the foot rises in flight."""
    m = mech("sea_hopper")
    q = m.q0.copy()
    q[1] = -kin.foot_position(m, q, "foot")[2]  # foot on the ground, at rest

    def pull(t, q, v):
        return np.array([0.0, -2.0])

    sim = hy.simulate_hybrid(
        m, hopper_modes(m, pull), "stance", q, np.zeros(m.nv), duration=0.2, dt=2e-3, law=pull
    )
    first = sim.events[0]
    assert (first.name, first.t) == ("liftoff", 0.0) and first.guard < 0
    assert kin.foot_position(m, sim.q[-1], "foot")[2] > 1e-3


def test_biped_step_matches_the_seed_impact_map():
    """Seed 003's step: single support until the swing foot lands, then its impact map and
    the relabelling, against the independent reference."""
    m = mech("three_link_biped_floating")
    b = tl.from_params(parameters("three_link_biped"))
    q = np.array([0.0, 0.0, -0.05, 0.3, 0.05])
    q[1] -= kin.foot_position(m, q, "stance_foot")[2]
    jf = kin.foot_jacobian(m, q, "stance_foot")[[0, 2]]
    v = np.zeros(5)
    v[2:] = [-0.8, 0.8, 0.8]
    v[:2] = -np.linalg.solve(jf[:, :2], jf[:, 2:] @ v[2:])  # the stance foot at rest

    def pd(t, q, v):  # swing leg held 0.25 rad ahead, torso upright
        err = np.array([0.25 - q[2] - q[3], -q[2] - q[4]])
        return 400 * err - 40 * np.array([v[2] + v[3], v[2] + v[4]])

    height = hy.foot_height(m, "swing_foot")

    def touchdown(t, q, v):  # continuous: only a swing foot ahead of the stance foot lands
        p = kin.foot_positions(m, q)
        return max(height(t, q, v), p["stance_foot"][0] - p["swing_foot"][0])

    reset = hy.impact_reset(m, ["swing_foot"], relabel=swap_legs(m))
    modes = {
        "single": hy.Mode(
            ("stance_foot",), (hy.Transition("touchdown", touchdown, "single", reset),)
        )
    }
    sim = hy.simulate_hybrid(m, modes, "single", q, v, duration=0.5, dt=1e-3, law=pd)
    assert len(sim.events) == 1
    (e,) = sim.events
    assert abs(kin.foot_position(m, e.q_minus, "swing_foot")[2]) <= 1e-12
    phi = np.linalg.solve(T, e.q_minus[2:])
    dqe = np.concatenate([np.linalg.solve(T, e.v_minus[2:]), e.v_minus[:2]])
    ref_v, _ = tl.impact(b, phi, dqe)
    assert np.allclose(np.linalg.solve(T, e.q_plus[2:]), tl.relabel(phi), atol=1e-12)
    # after the relabelling the old swing leg is the stance leg: its absolute rate is φ̇2
    qn, vn = swap_legs(m)(e.q_minus, np.concatenate([ref_v[3:], T @ ref_v[:3]]))
    assert np.allclose(e.v_plus, vn, atol=1e-9)
    assert np.abs(kin.foot_velocity(m, e.q_plus, e.v_plus, foot="stance_foot")).max() <= 1e-10
    assert sim.contact_drift.max() <= 1e-8
    assert [p[0] for p in sim.phases()] == ["single", "single"]


def test_hybrid_input_errors():
    m = mech("sea_hopper")
    modes = hopper_modes(m, hopper_tau)
    q, v = m.q0, np.zeros(m.nv)
    with pytest.raises(UnknownName, match="walking"):
        hy.simulate_hybrid(m, modes, "walking", q, v, duration=1.0, dt=1e-3)
    bad = {"flight": hy.Mode((), (hy.Transition("x", lambda t, q, v: 1.0, "nowhere"),))}
    with pytest.raises(UnknownName, match="nowhere"):
        hy.simulate_hybrid(m, bad, "flight", q, v, duration=1.0, dt=1e-3)
    with pytest.raises(UnknownName, match="hand"):
        hy.simulate_hybrid(m, {"a": hy.Mode(("hand",))}, "a", q, v, duration=1.0, dt=1e-3)
    with pytest.raises(InvalidInput, match="not among the contacts"):
        hy.normal_force(m, "foot", contacts=[])
    with pytest.raises(InvalidInput, match="dt"):
        hy.simulate_hybrid(m, modes, "flight", q, v, duration=1.0, dt=0.0)
    nan = {"a": hy.Mode((), (hy.Transition("x", lambda t, q, v: np.nan, "a"),))}
    with pytest.raises(NonFiniteResult, match="guard 'x'"):
        hy.simulate_hybrid(m, nan, "a", q, v, duration=1.0, dt=1e-3)


def test_chattering_guard_is_stopped():
    m = mech("sea_hopper")
    q = m.q0.copy()
    q[1] = 1.0
    tick = {"a": hy.Mode((), (hy.Transition("tick", lambda t, q, v: np.cos(300 * t), "a"),))}
    with pytest.raises(exceptions.TooManyEvents, match="tick"):
        hy.simulate_hybrid(m, tick, "a", q, np.zeros(m.nv), duration=1.0, dt=1e-3, max_events=3)


def test_samples_at_uniform_times():
    m = mech("sea_hopper")
    q, v = drop(m)
    sim = hy.simulate_hybrid(m, hopper_modes(m, hopper_tau), "flight", q, v, duration=1.0, dt=1e-2)
    times = np.array([0.0, 0.005, 0.5, sim.events[0].t, 2.0])
    idx = sim.at(times)
    assert np.all(sim.t[idx] <= times) and idx[-1] == len(sim.t) - 1
    assert sim.mode[sim.at([sim.events[0].t])[0]] == "stance"  # after the reset at the event


def dropped(m, height, pitch=0.0):
    """The robot at its reference posture, lowest foot ``height`` above the ground."""
    import pinocchio as pin

    q = m.q0.copy()
    if pitch:
        q[3:7] = pin.Quaternion(pin.utils.rotate("y", pitch)).coeffs()
    q[2] += height - min(kin.foot_position(m, q, f)[2] for f in m.feet)
    return q


def test_contact_modes_cover_every_set_of_feet():
    m = mech("hybrid_quadruped")
    modes = hy.contact_modes(m, mu=0.8)
    assert len(modes) == 16 and "flight" in modes
    assert hy.mode_name(["HR_foot", "FL_foot"]) in modes
    for name, mode in modes.items():
        held = set(mode.contacts)
        assert name == hy.mode_name(mode.contacts)
        kinds = sorted(tr.name.split()[0] for tr in mode.transitions)
        assert kinds.count("touchdown") == 4 - len(held)
        assert kinds.count("liftoff") == kinds.count("slip") == len(held)


def test_a_level_drop_lands_on_all_four_feet_at_once():
    m = mech("hybrid_quadruped")
    h = 0.05
    sim = hy.simulate_hybrid(
        m, hy.contact_modes(m), "flight", dropped(m, h), np.zeros(m.nv), duration=0.2, dt=2e-3
    )
    (e,) = sim.events
    g = -m.model.gravity.linear[2]
    assert abs(e.t - np.sqrt(2 * h / g)) <= 1e-9  # a rigid free fall
    assert e.target == hy.mode_name(m.feet)
    for f in m.feet:
        assert np.abs(kin.foot_velocity(m, e.q_plus, e.v_plus, foot=f)).max() <= 1e-9
    feet, hit = dyn.unilateral_impact(m, e.q_minus, e.v_minus, candidates=m.feet)
    assert set(feet) == set(m.feet) and np.all(hit.contact_impulses[:, 2] > 0)


def test_a_pitched_drop_lands_front_feet_first():
    m = mech("hybrid_quadruped")
    sim = hy.simulate_hybrid(
        m,
        hy.contact_modes(m),
        "flight",
        dropped(m, 0.03, pitch=0.05),
        np.zeros(m.nv),
        duration=0.15,
        dt=2e-3,
    )
    assert [e.target for e in sim.events] == [
        hy.mode_name(["FL_foot", "FR_foot"]),
        hy.mode_name(m.feet),
    ]
    lowest = min(min(kin.foot_position(m, q, f)[2] for f in m.feet) for q in sim.q)
    assert lowest >= -1e-9 and sim.contact_drift.max() <= 1e-8


def test_unilateral_impact_lets_rising_feet_go():
    """Falling while rolling: the right feet strike, the left ones rise and take no impulse,
    where an impact holding all four feet would have to pull on the left ones."""
    m = mech("hybrid_quadruped")
    q = dropped(m, 0.0)
    v = np.zeros(m.nv)
    v[2], v[3] = -0.2, 2.0  # down, and rolling (local x)
    assert [kin.foot_velocity(m, q, v, foot=f)[2] > 0 for f in m.feet] == [True, False, True, False]
    feet, hit = dyn.unilateral_impact(m, q, v, candidates=m.feet)
    assert feet == ("FR_foot", "HR_foot")
    assert np.all(hit.contact_impulses[:, 2] > 0)
    for f in ("FL_foot", "HL_foot"):
        assert kin.foot_velocity(m, q, hit.v_plus, foot=f)[2] > 0
    held_all = dyn.impact(m, q, v, contacts=list(m.feet), actuators="free")
    assert held_all.contact_impulses[:, 2].min() < 0


def test_the_biped_lands_in_double_support():
    m = mech("three_link_biped_floating")
    sim = hy.simulate_hybrid(
        m,
        hy.contact_modes(m),
        "flight",
        dropped_planar(m, 0.02),
        np.zeros(m.nv),
        duration=0.2,
        dt=1e-3,
    )
    assert [e.target for e in sim.events] == [hy.mode_name(["stance_foot", "swing_foot"])]


def dropped_planar(m, height):
    q = m.q0.copy()
    q[1] += height - min(kin.foot_position(m, q, f)[2] for f in m.feet)
    return q


def test_a_round_foot_lands_rolls_and_lifts_off():
    """Seed 004's 2-D hopper running into a rolling stance: modes may hold RollingContacts.
    The touchdown stops the contact point (J v⁺ = 0), the foot's centre stays r above the
    ground while it rolls on (it moves; no anchor holds it), and the spring throws the robot
    off again."""
    import pinleg

    m = pinleg.load("sea_hopper")
    r = 0.05
    foot = dyn.RollingContact("foot", r)
    law = dyn.series_elastic_law(m, {a: dyn.FourierMotion.rest(1.0) for a in m.actuators})
    modes = {
        "flight": dyn.Mode(
            (),
            (
                dyn.Transition(
                    "touchdown",
                    dyn.foot_height(m, "foot", ground=r),
                    "stance",
                    dyn.impact_reset(m, [foot]),
                ),
            ),
        ),
        "stance": dyn.Mode(
            (foot,),
            (
                dyn.Transition(
                    "liftoff", dyn.normal_force(m, "foot", contacts=[foot], law=law), "flight"
                ),
            ),
        ),
    }
    q0 = m.q0.copy()
    q0[1] = 0.1  # 0.1 above touchdown
    v0 = np.zeros(m.nv)
    v0[0] = 1.0  # running forward
    sim = dyn.simulate_hybrid(
        m, modes, "flight", q0, v0, duration=1.5, dt=1e-3, law=law, max_events=2
    )
    assert [e.name for e in sim.events][:2] == ["touchdown", "liftoff"]
    td = sim.events[0]
    rows, _ = dyn.constraint_rows(m, td.q_plus, np.zeros(m.nv), contacts=[foot])
    assert np.abs(rows @ td.v_plus).max() <= 1e-10
    stance = sim.mode == "stance"
    centre = np.array([kin.foot_position(m, q, "foot") for q in sim.q[stance]])
    assert np.abs(centre[:, 2] - r).max() <= 1e-6
    assert np.ptp(centre[:, 0]) > 0.01  # it rolled forward


# -- method="dop853": simulate's error-controlled integrator, the guards its events ---------


def hop(m, duration, **kw):
    """The drop of test_hopper_hops: touchdown, lift-off, touchdown in 3 s."""
    q, v = drop(m)
    return hy.simulate_hybrid(
        m, hopper_modes(m, hopper_tau), "flight", q, v, duration=duration, law=hopper_tau, **kw
    )


def errors(sim, ref):
    """Largest event-time difference [s] and final-state difference (normalized units)."""
    assert [e.name for e in sim.events] == [e.name for e in ref.events]
    dt_events = max(abs(a.t - b.t) for a, b in zip(sim.events, ref.events, strict=True))
    dx = np.abs(np.concatenate([sim.q[-1] - ref.q[-1], sim.v[-1] - ref.v[-1]])).max()
    return dt_events, float(dx)


def test_dop853_hop_agrees_with_a_fine_rk4_reference():
    """The sea hopper's hop (3 s: touchdown, lift-off, touchdown) by DOP853 at three
    tolerances against RK4 at 0.25 ms (its own error about 1e-14: RK4 at 0.5 ms is within
    1e-12 of it): events at the same times and the final state within 100 rtol, the error
    falling at least tenfold for each hundredfold tighter rtol (the state after an event
    found on the dense output alone: 2e-10 at rtol 1e-11, worse than at 1e-9), and large
    enough at the loosest rtol for the comparison to see it."""
    m = mech("sea_hopper")
    ref = hop(m, 3.0, dt=2.5e-4, method="rk4")
    assert [e.name for e in ref.events] == ["touchdown", "liftoff", "touchdown"]
    errs = []
    for rtol in (1e-7, 1e-9, 1e-11):
        sim = hop(m, 3.0, dt=2e-3, method="dop853", rtol=rtol, atol=rtol / 10)
        de, dx = errors(sim, ref)
        assert de <= 100 * rtol and dx <= 100 * rtol, (rtol, de, dx)
        assert sim.evaluations > 0 and max(abs(e.guard) for e in sim.events) <= 1e-12
        td = sim.events[0]
        assert abs(kin.foot_position(m, td.q_minus, "foot")[2]) <= 1e-12
        # the samples: every dt from the phase's start, two at each event
        first = sim.t[: np.flatnonzero(sim.t == td.t)[0]]
        assert np.allclose(np.diff(first[:-1]), 2e-3, rtol=0, atol=1e-12)
        assert [p[0] for p in sim.phases()] == ["flight", "stance", "flight", "stance"]
        errs.append(max(de, dx))
    assert errs[0] > 1e-10  # the reference tells the loosest run apart
    assert errs[1] <= errs[0] / 10 and errs[2] <= errs[1] / 10, errs


def biped_step():
    """Seed 003's step of test_biped_step_matches_the_seed_impact_map: mech, modes, q, v, law."""
    m = mech("three_link_biped_floating")
    q = np.array([0.0, 0.0, -0.05, 0.3, 0.05])
    q[1] -= kin.foot_position(m, q, "stance_foot")[2]
    jf = kin.foot_jacobian(m, q, "stance_foot")[[0, 2]]
    v = np.zeros(5)
    v[2:] = [-0.8, 0.8, 0.8]
    v[:2] = -np.linalg.solve(jf[:, :2], jf[:, 2:] @ v[2:])

    def pd(t, q, v):
        err = np.array([0.25 - q[2] - q[3], -q[2] - q[4]])
        return 400 * err - 40 * np.array([v[2] + v[3], v[2] + v[4]])

    height = hy.foot_height(m, "swing_foot")

    def touchdown(t, q, v):
        p = kin.foot_positions(m, q)
        return max(height(t, q, v), p["stance_foot"][0] - p["swing_foot"][0])

    reset = hy.impact_reset(m, ["swing_foot"], relabel=swap_legs(m))
    modes = {
        "single": hy.Mode(
            ("stance_foot",), (hy.Transition("touchdown", touchdown, "single", reset),)
        )
    }
    return m, modes, q, v, pd


def test_dop853_biped_step_agrees_with_a_fine_rk4_reference():
    """The biped's step at the default tolerances (rtol 1e-9) against RK4 at 0.2 ms (RK4 at
    0.5 ms within 1e-10 of RK4 at 0.1 ms): touchdown within 1e-10 s, the state after it
    and at the end within 1e-8, the stance foot held to 1e-9."""
    m, modes, q, v, pd = biped_step()
    ref = hy.simulate_hybrid(m, modes, "single", q, v, duration=0.5, dt=2e-4, law=pd, method="rk4")
    sim = hy.simulate_hybrid(
        m, modes, "single", q, v, duration=0.5, dt=1e-3, law=pd, method="dop853"
    )
    de, dx = errors(sim, ref)
    assert de <= 1e-10 and dx <= 1e-8, (de, dx)
    assert np.abs(sim.events[0].v_plus - ref.events[0].v_plus).max() <= 1e-8
    assert abs(kin.foot_position(m, sim.events[0].q_minus, "swing_foot")[2]) <= 1e-12
    assert sim.contact_drift.max() <= 1e-9
    assert [p[0] for p in sim.phases()] == ["single", "single"]


def test_dop853_keeps_the_entry_rule():
    """Guards that start on zero (within ENTRY_TOL): one that falls below -ENTRY_TOL in the
    first sample interval fires at the entry, one that rises first fires where it comes
    down, one that falls slowly (within ENTRY_TOL after the first interval) never fires;
    RK4 and DOP853 agree on all three (solve_ivp's own events would miss the first and fire
    the third at once)."""
    m = mech("sea_hopper")
    q = m.q0.copy()
    q[1] = 1.0
    cases = {
        "falls": (lambda t, q, v: -5e-10 - t, 0.0),
        "rises": (lambda t, q, v: t * (0.1 - t), 0.1),
        "stays": (lambda t, q, v: -1e-9 * t, None),
    }
    for name, (guard, when) in cases.items():
        modes = {"a": hy.Mode((), (hy.Transition(name, guard, None),))}
        for method in ("rk4", "dop853"):
            sim = hy.simulate_hybrid(
                m, modes, "a", q, np.zeros(m.nv), duration=0.2, dt=1e-2, method=method
            )
            if when is None:
                assert not sim.events and sim.t[-1] == 0.2, (name, method)
            else:
                (e,) = sim.events
                assert abs(e.t - when) <= 1e-12, (name, method, e.t)
                assert sim.t[-1] == e.t
    # a state past the guard at the entry: the stance lasts no time
    q = m.q0.copy()
    q[1] = -kin.foot_position(m, q, "foot")[2]

    def pull(t, q, v):
        return np.array([0.0, -2.0])

    sim = hy.simulate_hybrid(
        m,
        hopper_modes(m, pull),
        "stance",
        q,
        np.zeros(m.nv),
        duration=0.2,
        dt=2e-3,
        law=pull,
        method="dop853",
    )
    assert (sim.events[0].name, sim.events[0].t) == ("liftoff", 0.0)
    assert kin.foot_position(m, sim.q[-1], "foot")[2] > 1e-3


def test_dop853_with_loops_lands_as_rk4():
    """The looped quadruped's pitched drop (loops projected when they drift, the floating
    base's chart renewed): the same two touchdowns as RK4, within 1e-8 s, feet held."""
    m = mech("hybrid_quadruped")
    args = (m, hy.contact_modes(m), "flight", dropped(m, 0.03, pitch=0.05), np.zeros(m.nv))
    rk4 = hy.simulate_hybrid(*args, duration=0.15, dt=2e-3, method="rk4")
    sim = hy.simulate_hybrid(*args, duration=0.15, dt=2e-3, method="dop853")
    assert [e.target for e in sim.events] == [e.target for e in rk4.events]
    assert max(abs(a.t - b.t) for a, b in zip(sim.events, rk4.events, strict=True)) <= 1e-8
    assert sim.contact_drift.max() <= 1e-8
    assert np.abs(kin.loop_residual(m, sim.q[-1])).max() <= m.assembly_tol


def weak_leg(t, q, v):
    """hopper_tau with a leg spring ten times softer: the stance compresses the leg past its
    lower limit (-0.5)."""
    return np.array([-5.0 * q[3] - 1.0 * v[3], -3.0 * q[4] - 0.5 * v[4]])


def test_dop853_hard_stops():
    """With joint_limits="stop" the soft leg meets its stop in stance (an inelastic hit,
    energy lost) and stays within 1e-9 of the limit; ignored, it passes it by 5 cm."""
    m = mech("sea_hopper")
    q, v = drop(m)
    runs = {
        jl: hy.simulate_hybrid(
            m,
            hopper_modes(m, weak_leg),
            "flight",
            q,
            v,
            duration=1.5,
            dt=2e-3,
            law=weak_leg,
            method="dop853",
            joint_limits=jl,
        )
        for jl in ("ignore", "stop")
    }
    assert runs["ignore"].q[:, 4].min() < -0.5 - 0.04 and not runs["ignore"].stops
    stopped = runs["stop"]
    hit = stopped.stops[0]
    assert (hit.kind, hit.joint, hit.bound) == ("hit", "leg", -0.5) and hit.loss > 0
    assert stopped.mode[np.searchsorted(stopped.t, hit.t)] == "stance"
    assert stopped.q[:, 4].min() >= -0.5 - 1e-9


def test_dop853_input_errors():
    m = mech("sea_hopper")
    modes = hopper_modes(m, hopper_tau)
    q, v = drop(m)
    bad = [
        (dict(method="euler"), "method"),
        (dict(method="dop853", rtol=0.0), "rtol"),
        (dict(method="dop853", rtol=1.5), "rtol"),
        (dict(method="dop853", rtol=float("nan")), "rtol"),
        (dict(method="dop853", atol=-1e-9), "atol"),
        (dict(method="dop853", atol=float("inf")), "atol"),
        (dict(method="dop853", joint_limits="bounce"), "joint_limits"),
        (dict(method="rk4", joint_limits="stop"), "needs method='dop853'"),  # no stops
    ]
    for kw, match in bad:
        with pytest.raises(InvalidInput, match=match):
            hy.simulate_hybrid(m, modes, "flight", q, v, duration=0.1, dt=1e-3, **kw)
    # accepted: the same tolerances as simulate's
    hy.simulate_hybrid(m, modes, "flight", q, v, duration=0.01, dt=1e-3, method="dop853", rtol=1e-3)
