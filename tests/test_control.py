"""Virtual constraints and the input-output linearizing controller."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from conftest import mech
from helpers import swap_legs

from pinleg import control, exceptions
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
    ctl = control.OutputController(m, out, kp=KP, kd=KD)
    sim = dyn.simulate(m, [0.15, -0.3, 0.2], [-1.0, 0.5, 0.3], duration=0.4, dt=1e-3, law=ctl)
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
    ctl = control.OutputController(m, out, kp=KP, kd=KD, contacts=["stance_foot"])
    sim = dyn.simulate(m, q, v, duration=0.4, dt=1e-3, law=ctl, contacts=["stance_foot"])
    y, yd = outputs_along(sim, out)
    assert np.abs(y - critically_damped(sim.t, y[0], yd[0])).max() <= 1e-8
    feet = np.array([kin.foot_position(m, qk, "stance_foot") for qk in sim.q])
    assert np.abs(feet - feet[0]).max() <= 1e-8


def test_a_motion_on_the_constraint_surface_stays_there():
    m = mech("three_link_biped")
    ph = control.phase(m, {"stance": 1.0}, 0.2, -0.2)
    out = control.virtual_constraints(m, ph, CURVES)
    from pinleg.numerics.bezier import Bezier

    theta, dtheta = 0.1, -1.2
    s = ph.s(np.array([theta, 0, 0]))
    hd, dhd, _ = Bezier(CURVES)(s)
    q = np.concatenate([[theta], hd])
    v = np.concatenate([[dtheta], dhd * dtheta / (ph.end - ph.start)])
    sim = dyn.simulate(
        m, q, v, duration=0.3, dt=1e-3, law=control.OutputController(m, out, kp=KP, kd=KD)
    )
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
        control.OutputController(m, control.virtual_constraints(m, ph, CURVES), kp=np.nan, kd=1.0)
    blind = control.Outputs(  # outputs no actuator can move
        value=lambda q: np.zeros(2),
        jacobian=lambda q: np.zeros((2, 3)),
        drift=lambda q, v: np.zeros(2),
    )
    with pytest.raises(SingularConfiguration, match="decoupling"):
        control.OutputController(m, blind, kp=KP, kd=KD)(0.0, m.q0, np.zeros(3))


class Walker:
    """Seed 003's biped in single support on virtual constraints, with touchdown, impact and
    relabelling; ``lean`` is the torso's absolute angle on the curves (negative: forward)."""

    def __init__(self, lean: float, gains=(2500.0, 100.0)):
        from pinleg.numerics.bezier import Bezier

        m = self.m = mech("three_link_biped_floating")
        self.phase = control.phase(m, {"stance": 1.0}, 0.2, -0.2)
        # swing leg: the mirror of the stance leg plus a bump ahead; torso at ``lean``
        self.curves = np.array(
            [
                [-0.4, lean - 0.2],
                [-0.15, lean - 0.1],
                [0.1, lean],
                [0.25, lean + 0.1],
                [0.4, lean + 0.2],
            ]
        )
        self.bezier = Bezier(self.curves)
        self.outputs = control.virtual_constraints(m, self.phase, self.curves)
        ctl = control.OutputController(
            m, self.outputs, kp=gains[0], kd=gains[1], contacts=["stance_foot"]
        )
        height = dyn.foot_height(m, "swing_foot")

        def touchdown(t, q, v):  # continuous: only a swing foot ahead of the stance foot lands
            p = kin.foot_positions(m, q)
            return max(height(t, q, v), p["stance_foot"][0] - p["swing_foot"][0])

        reset = dyn.impact_reset(m, ["swing_foot"], relabel=swap_legs(m))
        step = dyn.Transition("touchdown", touchdown, "single", reset)
        self.modes = {"single": dyn.Mode(("stance_foot",), [step], law=ctl)}

    def state(self, angles, rates):
        """Stance foot on the ground at rest: the base follows from the joint state."""
        m = self.m
        q = np.concatenate([[0.0, 0.0], angles])
        q[1] -= kin.foot_position(m, q, "stance_foot")[2]
        v = np.concatenate([[0.0, 0.0], rates])
        jf = kin.foot_jacobian(m, q, "stance_foot")[[0, 2]]
        v[:2] = -np.linalg.solve(jf[:, :2], jf[:, 2:] @ v[2:])
        return q, v

    def on_surface(self, theta, dtheta):
        hd, dhd, _ = self.bezier(self.phase.s(np.array([0, 0, theta, 0, 0])))
        return self.state(
            np.concatenate([[theta], hd]),
            np.concatenate([[dtheta], dhd * dtheta / (self.phase.end - self.phase.start)]),
        )

    def walk(self, q, v, duration, dt=2e-3):
        return dyn.simulate_hybrid(self.m, self.modes, "single", q, v, duration=duration, dt=dt)


def test_the_biped_walks_on_its_virtual_constraints():
    """Seed 003's loop: single support under the virtual-constraint controller, touchdown,
    impact and relabelling, again. Every impact leaves the position outputs on the surface
    (the curves are impact-consistent) and the controller brings the velocities back."""
    w = Walker(lean=0.05)
    m, out = w.m, w.outputs
    sim = w.walk(*w.on_surface(0.0, -1.3), 2.0)
    assert len(sim.events) >= 4
    for e in sim.events:
        assert abs(kin.foot_position(m, e.q_minus, "swing_foot")[2]) <= 1e-9
        assert np.abs(out.value(e.q_minus)).max() <= 1e-3  # back on the surface
        assert np.abs(out.value(e.q_plus)).max() <= 1e-3  # the reset keeps positions on it
        assert e.q_plus[2] > 0.19  # the new stance leg starts ahead of the hip
    assert np.all(np.diff([e.q_minus[0] for e in sim.events]) > 0.2)  # it walks forward
    assert sim.contact_drift.max() <= 1e-8


def test_a_forward_leaning_walker_has_a_stable_periodic_gait():
    """Leaning forward, the walker settles into a periodic gait: the return map on the
    post-impact rates (joints on the surface at the start of a step) has a fixed point; a
    walk started there repeats itself, and a perturbation shrinks by the largest |λ| of
    the map's Jacobian at every step."""
    w = Walker(lean=-0.2)
    angles = np.concatenate([[0.2], w.bezier(0.0)[0]])
    dt = 5e-3

    def build(z):
        return w.state(angles, z)

    step = dyn.return_map(
        w.m,
        w.modes,
        "single",
        event="touchdown",
        build=build,
        measure=lambda q, v: v[2:],
        dt=dt,
        max_time=2.0,
    )
    orbit = dyn.periodic_orbit(step, np.array([-1.2, 0.3, 0.75]))
    assert orbit.residual <= 1e-9 and orbit.stable
    lam = np.max(np.abs(orbit.eigenvalues))
    assert 0.5 < lam < 1.0 and 0.25 < orbit.period < 0.5
    # independently of return_map: walk two steps from the fixed point, and from a perturbation
    sim = dyn.simulate_hybrid(  # return_map's own integration: RK4 at dt
        w.m, w.modes, "single", *build(orbit.z), duration=2.5 * orbit.period, dt=dt, method="rk4"
    )
    assert len(sim.events) == 2
    first, second = (np.abs(e.v_plus[2:] - orbit.z).max() for e in sim.events)
    assert first <= 1e-9
    # the map starts each step exactly on the surface; a real impact leaves the joints off
    # it by the outputs' error just before, about 1e-7 here
    assert second <= 1e-5
    delta = np.array([0.02, 0.0, 0.0])
    sim = dyn.simulate_hybrid(
        w.m, w.modes, "single", *build(orbit.z + delta), duration=4.5 * orbit.period, dt=dt
    )
    d = [np.abs(e.v_plus[2:] - orbit.z).max() for e in sim.events]
    assert len(d) >= 4 and all(abs(b / a - lam) <= 0.02 for a, b in zip(d[1:], d[2:], strict=False))


def test_return_map_errors():
    w = Walker(lean=-0.2)
    build = lambda z: w.on_surface(0.2, z[0])  # noqa: E731
    with pytest.raises(UnknownName, match="landing"):
        dyn.return_map(
            w.m,
            w.modes,
            "single",
            event="landing",
            build=build,
            measure=lambda q, v: v[2:3],
            dt=5e-3,
            max_time=2.0,
        )
    short = dyn.return_map(
        w.m,
        w.modes,
        "single",
        event="touchdown",
        build=build,
        measure=lambda q, v: v[2:3],
        dt=5e-3,
        max_time=0.05,
    )
    with pytest.raises(exceptions.NoEvent, match="touchdown"):
        short(np.array([-1.2]))
    with pytest.raises(exceptions.NoPeriodicOrbit):
        dyn.periodic_orbit(lambda z: (z + 1.0, None), np.zeros(2))


def test_a_start_on_the_orbit_is_kept_and_only_the_jacobian_is_computed():
    """A linear map with a known fixed point: started there, one step checks it and the
    central differences (two steps per coordinate) give the exact eigenvalues; started
    off it, the root search finds it."""
    a = np.array([[0.5, 0.2], [-0.1, 0.3]])
    fixed = np.array([1.0, -2.0])
    calls = []

    def step(z):
        calls.append(z.copy())
        return fixed + a @ (z - fixed), SimpleNamespace(t=np.array([0.0, 1.0]))

    orbit = dyn.periodic_orbit(step, fixed.copy(), tol=1e-12)
    assert len(calls) == 1 + 2 * 2 and np.array_equal(orbit.z, fixed)
    assert np.allclose(np.sort(orbit.eigenvalues), np.sort(np.linalg.eigvals(a)), atol=1e-9)
    calls.clear()
    orbit = dyn.periodic_orbit(step, fixed + 0.3, tol=1e-12)
    assert len(calls) > 1 + 2 * 2 and np.allclose(orbit.z, fixed, atol=1e-12)


@pytest.mark.slow
def test_full_state_return_map_matches_the_walk():
    """The return map on all six post-impact joint coordinates: its largest eigenvalue is the
    rate at which a long walk approaches the orbit."""
    w = Walker(lean=-0.2)
    sim = w.walk(*w.on_surface(0.0, -1.3), 4.0)
    zs = [np.concatenate([e.q_plus[2:], e.v_plus[2:]]) for e in sim.events]
    step = dyn.return_map(
        w.m,
        w.modes,
        "single",
        event="touchdown",
        build=lambda z: w.state(z[:3], z[3:]),
        measure=lambda q, v: np.concatenate([q[2:], v[2:]]),
        dt=2e-3,
        max_time=2.0,
    )
    orbit = dyn.periodic_orbit(step, zs[-1])
    assert orbit.residual <= 1e-9 and orbit.stable
    d = np.array([np.abs(z - orbit.z).max() for z in zs])
    assert abs(d[-1] / d[-2] - np.max(np.abs(orbit.eigenvalues))) <= 5e-3
