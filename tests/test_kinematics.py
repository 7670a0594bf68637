"""Closed-chain kinematics on every bundled robot: assembly, G, J_v, FK/IK, errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from conftest import mech
from helpers import sample_actuators

import pinleg
from pinleg import kinematics as kin
from pinleg.exceptions import (
    InvalidInput,
    LoopNotClosed,
    SingularConfiguration,
    StrokeExceeded,
    TargetOutOfWorkspace,
    UnknownName,
)
from pinleg.model.registry import BUNDLED

ROBOTS = list(BUNDLED)
LOOPED = [n for n in ROBOTS if mech(n).closures]


@pytest.mark.parametrize("name", ROBOTS)
def test_reference_posture_is_closed(name):
    m = mech(name)
    assert np.max(np.abs(kin.loop_residual(m, m.q0)), initial=0.0) <= 1e-10


@pytest.mark.parametrize("name", LOOPED)
def test_assembly_residual_over_workspace(name, rng):
    """≥ 200 seeded samples of the actuator workspace close to ≤ 1e-10 m."""
    m = mech(name)
    samples = sample_actuators(m, rng, 200, spread=0.5)
    worst = max(np.max(np.abs(kin.loop_residual(m, q))) for q in samples)
    assert worst <= 1e-10
    # actuators are held exactly where they were asked to be
    q = samples[-1]
    assert np.allclose(kin.assemble(m, q_act=q[m.actuated_q])[m.actuated_q], q[m.actuated_q])


@pytest.mark.parametrize("name", ROBOTS)
def test_dof_equals_independent_coordinates(name):
    m = mech(name)
    assert m.nv - kin.loop_rank(m, m.q0) == len(m.independent_v)
    assert set(m.actuated_v.tolist()) <= set(m.independent_v.tolist())


@pytest.mark.parametrize("name", ROBOTS)
def test_velocity_basis_satisfies_loops_and_matches_fd(name, rng):
    """J G = 0, G[ind] = I, and G agrees with finite differences of assembly (1e-6 rel)."""
    m = mech(name)
    for q in sample_actuators(m, rng, 5, spread=0.5):
        g = kin.velocity_basis(m, q)
        assert g.shape == (m.nv, len(m.independent_v))
        assert np.allclose(g[m.independent_v], np.eye(len(m.independent_v)), atol=0)
        if m.closures:
            assert np.abs(kin.loop_jacobian(m, q) @ g).max() <= 1e-10 * max(1, np.abs(g).max())
        # finite differences: move one independent coordinate, re-assemble, difference q
        h = 1e-5
        for k, iv in enumerate(m.independent_v):
            dv = np.zeros(m.nv)
            dv[iv] = h
            qp = kin.assemble(m, q_guess=pin.integrate(m.model, q, dv), tol=1e-14)
            qm = kin.assemble(m, q_guess=pin.integrate(m.model, q, -dv), tol=1e-14)
            fd = pin.difference(m.model, qm, qp) / (2 * h)
            scale = max(1.0, np.abs(g[:, k]).max())
            assert np.abs(fd - g[:, k]).max() <= 1e-6 * scale, (name, k)


@pytest.mark.parametrize("name", [n for n in ROBOTS if mech(n).feet])
def test_actuator_jacobian_matches_fd(name, rng):
    """J_v inverts the foot Jacobian; J_p agrees with finite differences (1e-6 rel)."""
    m = mech(name)
    for q in sample_actuators(m, rng, 4, spread=0.5):
        for foot in m.feet:
            acts = m.foot_actuators[foot]
            if not acts:
                continue
            jp = kin.foot_jacobian(m, q, foot)
            h = 1e-5
            for k, iv in enumerate(m.independent_v):
                qa_p = q.copy()
                dv = np.zeros(m.nv)
                dv[iv] = h
                qp = kin.assemble(m, q_guess=pin.integrate(m.model, qa_p, dv), tol=1e-14)
                qm = kin.assemble(m, q_guess=pin.integrate(m.model, qa_p, -dv), tol=1e-14)
                fd = (kin.foot_position(m, qp, foot) - kin.foot_position(m, qm, foot)) / (2 * h)
                assert np.abs(fd - jp[:, k]).max() <= 1e-6 * max(1.0, np.abs(jp).max())
            jv = kin.actuator_jacobian(m, q, foot=foot)
            cols = [list(m.independent_v).index(int(m.actuated_v[a])) for a in acts]
            assert np.allclose(jv @ jp[:, cols], np.eye(len(acts)), atol=1e-9)


@pytest.mark.parametrize("name", [n for n in LOOPED if mech(n).feet])
def test_fk_ik_round_trip(name, rng):
    """IK of the FK of a random posture returns the same feet to ≤ 1e-9 m."""
    m = mech(name)
    for q in sample_actuators(m, rng, 20, spread=0.6):
        targets = {f: p for f, p in kin.foot_positions(m, q).items() if m.foot_actuators[f]}
        sol = kin.inverse_kinematics(m, targets=targets, q_guess=m.q0)
        reached = kin.foot_positions(m, sol.q)
        assert max(np.linalg.norm(reached[f] - p) for f, p in targets.items()) <= 1e-9
        assert np.max(np.abs(kin.loop_residual(m, sol.q)), initial=0) <= 1e-10
        assert np.allclose(sol.q_act, sol.q[m.actuated_q])


def test_loading_twice_gives_equal_mechanisms():
    assert pinleg.load("ostrich_leg") == pinleg.load("ostrich_leg")
    assert pinleg.load("ostrich_leg") != pinleg.load("ostrich")


def test_unreachable_target_names_target_and_distance():
    m = mech("ostrich_leg")
    target = np.array([0.0, 0.0, -1.0])
    with pytest.raises(TargetOutOfWorkspace) as info:
        kin.inverse_kinematics(m, targets=target)
    err = info.value
    assert err.foot == "foot_E" and np.allclose(err.target, target)
    # the reported distance is the real distance from the reported reachable point
    assert err.distance == pytest.approx(np.linalg.norm(err.reached - target))
    assert 0.5 < err.distance < 0.7
    assert "mm away" in str(err)


def test_out_of_plane_target_is_out_of_workspace():
    m = mech("ostrich_leg")
    p = kin.foot_position(m, m.q0) + [0.0, 0.01, 0.0]
    with pytest.raises(TargetOutOfWorkspace) as info:
        kin.inverse_kinematics(m, targets=p)
    assert info.value.distance == pytest.approx(0.01, abs=1e-9)


def test_nan_and_shape_errors():
    m = mech("ostrich_leg")
    with pytest.raises(InvalidInput, match="NaN"):
        kin.assemble(m, q_act=[np.nan, 0, 0])
    with pytest.raises(InvalidInput, match="shape"):
        kin.assemble(m, q_act=[0.0, 0.0])
    with pytest.raises(InvalidInput, match="NaN"):
        kin.foot_position(m, np.full(m.nq, np.inf))
    with pytest.raises(UnknownName, match="foot_E"):
        kin.foot_position(m, m.q0, "toe")


def test_stroke_exceeded():
    m = mech("ostrich_leg")
    lo, hi = m.actuator_limits
    qa = m.q0[m.actuated_q].copy()
    qa[0] = hi[0] + 0.1
    with pytest.raises(StrokeExceeded) as info:
        kin.assemble(m, q_act=qa)
    assert info.value.actuator == "crank_O" and info.value.upper == pytest.approx(hi[0])


FOURBAR = Path(__file__).parent / "data" / "fourbar.urdf.xacro"


def test_user_xacro_loads_and_assembles():
    m = pinleg.load(FOURBAR)
    assert m.actuators == ("crank",) and len(m.closures) == 1
    assert kin.loop_rank(m, m.q0) == 2 and m.nv - 2 == 1
    q = kin.assemble(m, q_act=[0.1])
    assert np.abs(kin.loop_residual(m, q)).max() <= 1e-10


def test_loop_that_cannot_close():
    """A non-Grashof crank turned half a turn: |AQ| > AB + QB, the loop cannot close."""
    m = pinleg.load(FOURBAR)
    with pytest.raises(LoopNotClosed, match="joint_B") as info:
        kin.assemble(m, q_act=[np.pi])
    assert info.value.residual > 1e-3


def singular_five_bar():
    """The ostrich five-bar at its A = C pose (L1 = L2, L3 = L4), closed: ``(mech, q)``."""
    from pinleg.model.registry import parameters

    p = parameters("ostrich_leg")
    m = mech("ostrich_leg")
    l1, l3, l5 = p["ost_L1"], p["ost_L3"], p["ost_L5"]
    assert p["ost_L2"] == l1 and p["ost_L4"] == l3
    a = np.array([l5 / 2, -np.sqrt(l1**2 - (l5 / 2) ** 2)])  # A = C, below the hip
    b = a + [0.0, -l3]  # B straight below
    idx = {
        n: m.model.joints[m.model.getJointId(n)].idx_q
        for n in ("crank_O", "crank_D", "knee_A", "knee_C")
    }
    pin.framesForwardKinematics(m.model, m.data, m.q0)
    loop = m.closures[0]
    b0 = (m.data.oMi[loop.joint1] * loop.placement1).translation[[0, 2]]
    a0 = np.array([l1 * np.cos(p["ost_alpha0"]), l1 * np.sin(p["ost_alpha0"])])
    c0 = np.array([l5 + l1 * np.cos(p["ost_beta0"]), l1 * np.sin(p["ost_beta0"])])

    def ang(v: np.ndarray) -> float:
        return float(np.arctan2(v[1], v[0]))

    q = m.q0.copy()
    q[idx["crank_O"]] = ang(a) - p["ost_alpha0"]
    q[idx["crank_D"]] = ang(a - [l5, 0.0]) - p["ost_beta0"]
    q[idx["knee_A"]] = ang(b - a) - ang(b0 - a0) - q[idx["crank_O"]]
    q[idx["knee_C"]] = ang(b - a) - ang(b0 - c0) - q[idx["crank_D"]]
    assert np.abs(kin.loop_residual(m, q)).max() < 1e-12  # a closed pose with A = C
    return m, q


def test_singular_pose_is_reported():
    """Five-bar with A = C: AB and CB are parallel, G is undefined."""
    m, q = singular_five_bar()
    with pytest.raises(SingularConfiguration) as info:
        kin.velocity_basis(m, q)
    assert info.value.condition_number > 1e9


def test_near_singular_results_carry_their_condition_and_warn():
    """1e-6 rad from the five-bar's singular pose the loop block's condition number is 4e6:
    the inverse dynamics reports it and warns NearSingular, which a strict user turns
    into an error; 1e-3 rad away (4e3) it is silent (issue 11, item 4)."""
    import warnings

    from pinleg import dynamics as dyn
    from pinleg.exceptions import NearSingular

    m, q_sing = singular_five_bar()
    knee_c = m.model.joints[m.model.getJointId("knee_C")].idx_q
    guess = q_sing.copy()
    guess[knee_c] += 0.01  # the branch through the singular pose
    z = np.zeros(m.nv)
    for delta, warns in ((1e-3, False), (1e-6, True)):
        qa = q_sing[m.actuated_q] + [0.0, delta, 0.0]
        q = kin.assemble(m, q_act=qa, q_guess=guess)
        with warnings.catch_warnings(record=True) as seen:
            warnings.simplefilter("always")
            ident = dyn.inverse_dynamics(m, q, z, z, foot_forces_world={"foot_E": [0.0, 0.0, 30.0]})
        assert (ident.condition_number > 1e6) == warns
        assert any(issubclass(w.category, NearSingular) for w in seen) == warns
    with warnings.catch_warnings():
        warnings.simplefilter("error", NearSingular)
        with pytest.raises(NearSingular, match="condition number 4"):
            dyn.inverse_dynamics(m, q, z, z)


def test_ik_honours_strokes_with_the_limit_qp():
    """A target that needs cylinder 2 past its stroke: the closest reachable point has the
    cylinder at its limit (the proxsuite box step), and the error says how far it is."""
    m = mech("hybrid_quadruped_leg")
    lo, hi = m.actuator_limits
    k = m.actuator_index("cyl2")
    qa = m.q0[m.actuated_q].copy()
    qa[k] = hi[k]
    at_limit = kin.foot_position(m, kin.assemble(m, q_act=qa))
    beyond = at_limit + 3.0 * (at_limit - kin.foot_position(m, m.q0))  # further the same way
    with pytest.raises(TargetOutOfWorkspace) as info:
        kin.inverse_kinematics(m, targets=beyond)
    reached = info.value.reached
    q_best = kin.inverse_kinematics(m, targets=reached).q  # the reported point is reachable
    qa_best = q_best[m.actuated_q]
    assert np.all(qa_best >= lo - 1e-9) and np.all(qa_best <= hi + 1e-9)
    assert np.isclose(qa_best, lo, atol=1e-6).any() or np.isclose(qa_best, hi, atol=1e-6).any()
    assert info.value.distance == pytest.approx(np.linalg.norm(beyond - reached))


def test_a_passive_joint_at_its_limit_is_named():
    """Assembly that a passive joint's limit blocks says which joint and bound (issue 11, 9)."""
    import dataclasses

    m = mech("ostrich_leg")
    model = m.model.copy()
    dependent = set(m.dependent_v.tolist())
    joint = next(j for j in model.joints[1:] if j.nq == 1 and j.idx_v in dependent)
    name = model.names[joint.id]
    q0 = m.q0[joint.idx_q]
    model.lowerPositionLimit[joint.idx_q] = q0 - 0.01
    model.upperPositionLimit[joint.idx_q] = q0 + 0.01
    tight = dataclasses.replace(m, model=model)
    qa = m.q0[m.actuated_q] + [0.3, 0.0, 0.0]
    with pytest.raises(LoopNotClosed, match=f"passive joint '{name}' at its (lower|upper) limit"):
        kin.assemble(tight, q_act=qa)


@pytest.mark.parametrize("name", ["hybrid_quadruped_leg", "demirel_leg", "cassie"])
def test_foot_orientation_and_angular_jacobian_match_finite_differences(name, rng):
    """(ṗ, ω) = J v_ind with the angular rows; ω from the rotation's finite difference
    (issue 11, item 15)."""
    m = mech(name)
    q = sample_actuators(m, rng, 1, 0.3)[0]
    foot = m.feet[0]
    jac = kin.foot_jacobian(m, q, foot, angular=True)
    assert jac.shape == (6, len(m.independent_v))
    assert np.allclose(jac[:3], kin.foot_jacobian(m, q, foot))
    v_ind = rng.normal(size=len(m.independent_v))
    v = kin.velocity_basis(m, q) @ v_ind
    eps = 1e-6
    qp, qm = pin.integrate(m.model, q, eps * v), pin.integrate(m.model, q, -eps * v)
    rp, rm = kin.foot_rotation(m, qp, foot), kin.foot_rotation(m, qm, foot)
    omega = pin.log3(rp @ rm.T) / (2 * eps)  # world angular velocity
    dp = (kin.foot_position(m, qp, foot) - kin.foot_position(m, qm, foot)) / (2 * eps)
    assert np.allclose(jac @ v_ind, np.concatenate([dp, omega]), atol=1e-6)


def test_inverse_kinematics_meets_an_orientation_target(rng):
    """An orientation the foot takes at another posture is found again; one no posture
    gives is refused, with the angle (issue 11, item 15)."""
    from pinleg.exceptions import OrientationOutOfReach

    m = mech("hybrid_quadruped_leg")
    q_ref = sample_actuators(m, rng, 1, 0.4)[0]
    target = kin.foot_rotation(m, q_ref)
    sol = kin.inverse_kinematics(m, orientation={"foot": target})
    assert np.linalg.norm(pin.log3(target.T @ kin.foot_rotation(m, sol.q))) < 1e-9
    both = kin.inverse_kinematics(
        m, targets={"foot": kin.foot_position(m, q_ref)}, orientation={"foot": target}
    )
    assert np.allclose(both.q_act, q_ref[m.actuated_q], atol=1e-7)
    yaw = pin.rpy.rpyToMatrix(0.0, 0.0, 1.2) @ target
    with pytest.raises(OrientationOutOfReach, match="degrees away"):
        kin.inverse_kinematics(m, orientation={"foot": yaw})
    with pytest.raises(pinleg.exceptions.InvalidInput, match="rotation matrix"):
        kin.inverse_kinematics(m, orientation={"foot": 2 * np.eye(3)})


def test_a_dead_point_warns_by_its_force_amplification():
    """1e-5 rad from the five-bar's dead point the loop block's condition number is 4e5, under
    its 1e6 threshold, while a crank pushes 5e5 N·m for 100 N on the foot: the warning follows
    the force amplification (issue 31, item 2); 1e-2 rad away (57x) it is silent."""
    import warnings

    from pinleg import dynamics as dyn
    from pinleg.exceptions import NearSingular

    m, q_sing = singular_five_bar()
    knee_c = m.model.joints[m.model.getJointId("knee_C")].idx_q
    guess = q_sing.copy()
    guess[knee_c] += 0.01
    z = np.zeros(m.nv)
    load = {"foot_E": [0.0, 0.0, 100.0]}
    for delta, warns in ((1e-2, False), (1e-5, True)):
        q = kin.assemble(m, q_act=q_sing[m.actuated_q] + [0.0, delta, 0.0], q_guess=guess)
        for solve in (dyn.inverse_dynamics, dyn.actuator_forces):
            with warnings.catch_warnings(record=True) as seen:
                warnings.simplefilter("always")
                solve(m, q, z, z, foot_forces_world=load)
            near = [w for w in seen if issubclass(w.category, NearSingular)]
            assert bool(near) == warns, (delta, solve.__name__)
            if warns:
                assert "force amplification" in str(near[0].message)
        assert dyn.inverse_dynamics(m, q, z, z, foot_forces_world=load).condition_number < 1e6


def test_with_feet_adds_contact_points_to_a_copy(rng):
    """``Mechanism.with_feet``: a point held by a frame's joint, where the frame places it,
    moved by the same actuators; the original keeps its feet; bad names and points refused."""
    m = mech("hybrid_quadruped_leg")
    (foot,) = m.feet
    toe = np.array([0.03, 0.0, -0.01])
    two = m.with_feet({"toe": (foot, toe), "heel": (foot, -toe)})
    assert two.feet == (foot, "toe", "heel") and m.feet == (foot,)
    assert not m.model.existFrame("toe")
    assert two.foot_actuators["toe"] == m.foot_actuators[foot]
    (q,) = sample_actuators(m, rng, 1, 0.3)
    data = two.model.createData()
    pin.framesForwardKinematics(two.model, data, q)
    placed = data.oMf[two.model.getFrameId(foot)].act(toe)
    assert np.allclose(kin.foot_position(two, q, "toe"), placed, atol=1e-12)
    assert m.with_feet({"toe": (foot, toe)}, replace=True).feet == ("toe",)
    with pytest.raises(UnknownName, match="nowhere"):
        m.with_feet({"toe": ("nowhere", toe)})
    with pytest.raises(InvalidInput, match=f"already has a frame '{foot}'"):
        m.with_feet({foot: (foot, toe)})
    with pytest.raises(InvalidInput, match="toe"):
        m.with_feet({"toe": (foot, [0.0, np.nan, 0.0])})
    with pytest.raises(InvalidInput, match="give \\(frame name"):
        m.with_feet({"toe": foot})
    with pytest.raises(InvalidInput, match="positional"):
        m.with_feet({"toe": (foot, toe)}, True)
