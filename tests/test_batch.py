"""Batched tree kinematics against Pinocchio, and the trajectory form built on it."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest
from conftest import mech

from pinleg import dynamics as dyn
from pinleg import loops
from pinleg.batch import BatchKinematics
from pinleg.dynamics import trajectory
from pinleg.robots import BUNDLED

TOL = 1e-12


def every_joint_type() -> pin.Model:
    """A chain with one of each joint type the batch covers, at random placements."""
    rng = np.random.default_rng(3)
    axis = rng.normal(size=3)
    joints = [
        pin.JointModelFreeFlyer(),
        pin.JointModelRX(),
        pin.JointModelRY(),
        pin.JointModelRZ(),
        pin.JointModelRUBX(),
        pin.JointModelRUBY(),
        pin.JointModelRUBZ(),
        pin.JointModelRevoluteUnaligned(axis / np.linalg.norm(axis)),
        pin.JointModelPX(),
        pin.JointModelPY(),
        pin.JointModelPZ(),
        pin.JointModelPrismaticUnaligned(axis / np.linalg.norm(axis)),
        pin.JointModelSpherical(),
        pin.JointModelTranslation(),
    ]
    model = pin.Model()
    parent = 0
    for i, jm in enumerate(joints):
        placement = pin.SE3(pin.exp3(rng.normal(size=3)), rng.normal(size=3))
        # a branch: every third joint hangs from the universe's first child
        parent = model.addJoint(1 if i and i % 3 == 0 else parent, jm, placement, f"j{i}")
    return model


def check_against_pinocchio(model: pin.Model, qs: np.ndarray) -> None:
    bk = BatchKinematics.of(model)
    state = bk.forward(qs)
    jj = state.joint_jacobians()
    data = model.createData()
    rng = np.random.default_rng(0)
    for k, q in enumerate(qs):
        pin.computeJointJacobians(model, data, q)
        assert np.abs(jj[k] - data.J).max() <= TOL
        for j in range(model.njoints):
            assert np.abs(state.rotation(j)[k] - data.oMi[j].rotation).max() <= TOL
            assert np.abs(state.translation(j)[k] - data.oMi[j].translation).max() <= TOL
    for j in range(1, model.njoints):
        local = rng.normal(size=3)
        points = bk.points(state, j, local)
        jac = bk.point_jacobian(state, j, points)
        for k, q in enumerate(qs):
            pin.computeJointJacobians(model, data, q)
            ref = pin.getFrameJacobian(
                model, data, j, pin.SE3(np.eye(3), local), pin.LOCAL_WORLD_ALIGNED
            )[:3]
            assert np.abs(points[:, k] - data.oMi[j].act(local)).max() <= TOL
            assert np.abs(jac[:, :, k].T - ref).max() <= TOL


@pytest.mark.parametrize("name", [n for n in BUNDLED])
def test_bundled_robots_match_pinocchio(name, rng):
    m = mech(name)
    qs = np.array([pin.integrate(m.model, m.q0, rng.normal(size=m.nv)) for _ in range(8)])
    check_against_pinocchio(m.model, qs)


def test_every_covered_joint_type_matches_pinocchio():
    model = every_joint_type()
    steps = np.random.default_rng(1).normal(size=(8, model.nv))
    qs = np.array([pin.integrate(model, pin.neutral(model), v) for v in steps])
    check_against_pinocchio(model, qs)


def test_uncovered_joints_give_none():
    model = pin.Model()
    model.addJoint(0, pin.JointModelPlanar(), pin.SE3.Identity(), "planar")
    assert BatchKinematics.of(model) is None
    assert BatchKinematics.of(mech("cassie").model) is None  # mimic gearbox joints


def states(m, rng, n):
    from test_dynamics import random_state

    return dyn.Motion(
        *(np.array(x) for x in zip(*[random_state(m, rng) for _ in range(n)], strict=True))
    )


@pytest.mark.parametrize("name", ["hybrid_quadruped_leg", "ostrich", "demirel_leg"])
def test_blocks_and_per_sample_path_agree(name, rng, monkeypatch):
    """Several blocks of samples, with foot forces: the batched path equals Pinocchio's."""
    m = mech(name)
    motion = states(m, rng, 23)
    forces = {f: rng.normal(size=(23, 3)) * 100 for f in m.feet}
    monkeypatch.setattr(trajectory._Chunks, "SIZE", 5)
    monkeypatch.setattr(trajectory._Chunks, "_CACHE", {})
    batched = dyn.inverse_dynamics_trajectory(m, motion, forces)
    monkeypatch.setattr(trajectory._Chunks, "_CACHE", {})
    monkeypatch.setattr(trajectory.BatchKinematics, "of", classmethod(lambda cls, model: None))
    per_sample = dyn.inverse_dynamics_trajectory(m, motion, forces)
    fields = ["tau_act", "unbalanced", "tau_tree"]
    if name != "demirel_leg":  # four cables where two suffice: which rows carry λ is a tie
        fields.append("loop_forces")
    for field in fields:
        ref = getattr(per_sample, field)
        got = getattr(batched, field)
        assert np.allclose(got, ref, rtol=1e-9, atol=1e-9), field


def test_weld_closure_rows(rng):
    """A weld's rotation rows ω1 − ω2 come out of the batch like Pinocchio's frame Jacobians."""
    m = mech("hybrid_quadruped_leg")
    welded = tuple(dataclasses.replace(c, kind="fixed") for c in m.closures[:2]) + m.closures[2:]
    mw = dataclasses.replace(m, closures=welded)
    motion = states(m, rng, 4)
    tau = np.zeros((4, m.nv))
    jac = trajectory._Chunks(mw).jacobians(motion.q, [], tau)
    for k, q in enumerate(motion.q):
        ref = loops.jacobian(m.model, m.model.createData(), welded, q)
        assert np.abs(jac[:, :, k] - ref).max() <= 1e-12
