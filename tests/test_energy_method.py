"""The quadruped paper's energy method (pinleg.references.energy) against pinleg's dynamics."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from conftest import mech
from helpers import sample_actuators

from pinleg import dynamics as dyn
from pinleg import kinematics as kin
from pinleg.exceptions import InvalidInput
from pinleg.references import energy

#: The reference's one approximation, ∂M/∂p by central differences, is good to about 1e-8.
TOL = 1e-6
LEG = "hybrid_quadruped_leg"


def rel(mine: np.ndarray, theirs: np.ndarray) -> float:
    """The largest difference relative to the largest entry of ``theirs``."""
    return float(np.abs(mine - theirs).max() / np.abs(theirs).max())


@pytest.fixture(scope="module")
def leg_states():
    """Random reachable postures of the leg and random foot velocities [m/s]."""
    rng = np.random.default_rng(20261213)
    m = mech(LEG)
    return [(q, 0.5 * rng.normal(size=3)) for q in sample_actuators(m, rng, 4, spread=0.4)]


def test_energy_route_is_foot_space_dynamics(leg_states):
    """M symmetric positive definite; M, C v, G and J_v those of foot_space_dynamics."""
    m = mech(LEG)
    coords = energy.foot_coordinates(m)
    for q, pd in leg_states:
        ref = energy.energy_dynamics(m.model, coords, q, pd)
        fs = dyn.foot_space_dynamics(m, q, pd)
        assert np.allclose(ref.M, ref.M.T, rtol=0, atol=1e-14 * np.abs(ref.M).max())
        assert np.all(np.linalg.eigvalsh(ref.M) > 0)
        assert rel(ref.M, fs.M) <= TOL
        assert rel(ref.Cv, fs.Cv) <= TOL
        assert rel(ref.gravity, fs.gravity) <= TOL
        assert rel(ref.velocity_map[m.actuated_v], fs.J_v) <= 1e-9


def test_the_velocity_map_keeps_the_loops_and_moves_the_foot(leg_states):
    m = mech(LEG)
    coords = energy.foot_coordinates(m)
    for q, _ in leg_states:
        g = energy.velocity_map(coords, q)
        assert np.abs(kin.loop_jacobian(m, q) @ g).max() <= 1e-12
        assert np.allclose(kin.foot_jacobian(m, q) @ g[m.independent_v], np.eye(3), atol=1e-12)


def test_gravity_is_the_gradient_of_the_potential(leg_states):
    """G(p) from the CoM Jacobians equals central differences of U(q(p))."""
    m = mech(LEG)
    coords = energy.foot_coordinates(m)
    h = 1e-5
    for q, _ in leg_states[:2]:
        p = coords.position(q)

        def u(x: np.ndarray, q: np.ndarray = q) -> float:
            return energy.potential_energy(m.model, coords.configuration(x, q))

        fd = np.array([(u(p + h * e) - u(p - h * e)) / (2 * h) for e in np.eye(3)])
        assert rel(energy.gravity(m.model, q, energy.velocity_map(coords, q)), fd) <= 1e-8


def test_actuator_forces_are_the_closed_chain_inverse_dynamics(leg_states):
    """τ = J_v⁻ᵀ (M p̈ + C ṗ + G − F) equals pinleg's inverse dynamics with the foot force F."""
    rng = np.random.default_rng(5)
    m = mech(LEG)
    coords = energy.foot_coordinates(m)
    for q, pd in leg_states:
        pdd, force = rng.normal(size=3), rng.normal(size=3) * 500.0
        q1, v1, a1 = dyn.state_from_feet(m, {"foot": (kin.foot_position(m, q), pd, pdd)}, q_guess=q)
        tau = dyn.inverse_dynamics(m, q1, v1, a1, foot_forces_world={"foot": force}).tau_act
        ref = energy.energy_dynamics(m.model, coords, q, pd)
        assert rel(energy.actuator_forces(ref, m.actuated_v, pdd, force), tau) <= TOL


def _heavier(model: pin.Model) -> pin.Model:
    """A copy whose cylinder-rod body (cyl2) is 1 % heavier."""
    out = pin.Model(model)
    k = out.getJointId("cyl2")
    body = out.inertias[k]
    body.mass *= 1.01
    out.inertias[k] = body
    return out


def _reversed_gravity(model: pin.Model) -> pin.Model:
    out = pin.Model(model)
    g = out.gravity
    g.linear = -g.linear
    out.gravity = g
    return out


@pytest.mark.parametrize(
    ("wrong", "term"), [(_heavier, "M"), (_heavier, "gravity"), (_reversed_gravity, "gravity")]
)
def test_a_wrong_reference_model_disagrees(leg_states, wrong, term):
    """A 1 % heavier body or a reversed gravity in the reference's model copy shows above the
    tolerance (pinleg's own model is untouched)."""
    m = mech(LEG)
    q, pd = leg_states[0]
    coords = energy.foot_coordinates(m)
    ref = energy.energy_dynamics(wrong(m.model), coords, q, pd)
    fs = dyn.foot_space_dynamics(m, q, pd)
    theirs = {"M": fs.M, "gravity": fs.gravity}[term]
    assert rel(getattr(ref, term), theirs) > 100 * TOL
    assert rel(getattr(energy.energy_dynamics(m.model, coords, q, pd), term), theirs) <= TOL


def test_the_christoffel_terms_are_needed(leg_states):
    """Without the −½ ∂M_jk/∂p_i term, C v is off: the comparison sees the Coriolis force."""
    m = mech(LEG)
    q, pd = leg_states[1]
    coords = energy.foot_coordinates(m)
    ref = energy.energy_dynamics(m.model, coords, q, pd)
    fs = dyn.foot_space_dynamics(m, q, pd)
    # the ½ ṗᵀ ∂M/∂p ṗ part alone, by differences of the kinetic energy at fixed ṗ
    h = 1e-5
    p = coords.position(q)

    def t(x: np.ndarray) -> float:
        qx = coords.configuration(x, q)
        return 0.5 * pd @ energy.inertia(m.model, qx, energy.velocity_map(coords, qx)) @ pd

    dt_dp = np.array([(t(p + h * e) - t(p - h * e)) / (2 * h) for e in np.eye(3)])
    assert rel(ref.Cv, fs.Cv) <= TOL
    assert rel(ref.Cv + dt_dp, fs.Cv) > 1e3 * TOL


def test_the_energy_route_is_general_ostrich_leg():
    """On the ostrich leg's closed chain, in its independent joint coordinates, the energy
    route is reduced_dynamics: M, and h = C v + G."""
    rng = np.random.default_rng(3)
    m = mech("ostrich_leg")
    coords = energy.joint_coordinates(m)
    for q in sample_actuators(m, rng, 3, spread=0.4):
        v_ind = rng.normal(size=len(m.independent_v))
        ref = energy.energy_dynamics(m.model, coords, q, v_ind)
        rd = dyn.reduced_dynamics(m, q, v_ind)
        still = dyn.reduced_dynamics(m, q, np.zeros_like(v_ind))
        assert np.all(np.linalg.eigvalsh(ref.M) > 0)
        assert rel(ref.M, rd.M) <= TOL
        assert rel(ref.gravity, still.h) <= TOL
        assert rel(ref.Cv, rd.h - still.h) <= TOL
        assert rel(ref.velocity_map, rd.G) <= 1e-9


def test_bad_inputs_are_refused(leg_states):
    m = mech(LEG)
    q, pd = leg_states[0]
    ref = energy.energy_dynamics(m.model, energy.foot_coordinates(m), q, pd)
    with pytest.raises(InvalidInput, match="actuated"):
        energy.actuator_forces(ref, m.actuated_v[:2], np.zeros(3))
    with pytest.raises(InvalidInput, match="one-dof"):
        energy.joint_coordinates(mech("ostrich"))  # a free-flyer base
