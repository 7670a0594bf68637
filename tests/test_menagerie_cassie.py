"""MuJoCo Menagerie's Cassie (tests/data/menagerie_cassie, mesh-free) loads as MuJoCo means it
and agrees with MuJoCo's own compiled model of the same file."""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import pinleg
from pinleg import dynamics as dyn
from pinleg import kinematics as kin
from pinleg.dynamics._common import mass_matrix

mujoco = pytest.importorskip("mujoco")

FILE = Path(__file__).resolve().parent / "data" / "menagerie_cassie" / "cassie.xml"


@functools.cache
def cassie():
    return pinleg.load(FILE)


@functools.cache
def compiled():
    return mujoco.MjModel.from_xml_path(str(FILE))


def test_it_loads_with_its_loops_motors_springs_and_spinning_rods():
    """Refused before: 'the loops leave 22 degrees of freedom but 16 coordinates are
    independent … the rod … spins freely about its own axis'."""
    m = cassie()
    assert len(m.closures) == 4 and m.n_act == 10 and m.nv == 32
    assert len(m.independent_v) == 22  # 6 base + 10 motors + 4 springs + 2 rod spins
    assert set(m.feet) == {"left-foot", "right-foot"}  # bodies that share a joint's name
    free = {
        m.model.names[j]
        for j in range(1, m.model.njoints)
        for d in range(m.model.joints[j].idx_v, m.model.joints[j].idx_v + m.model.joints[j].nv)
        if d in set(m.independent_v) - set(m.actuated_v)
    }
    assert {"left-achilles-rod", "right-achilles-rod"} <= free  # the spin: a passive coordinate
    k = m.passive.joints
    assert k["left-shin"].stiffness == 1500 and k["left-heel-spring"].stiffness == 1250
    assert k["left-achilles-rod"].damping == 0.01 and k["left-foot"].armature == 0.01225
    assert list(m.keyframes) == ["home"]
    q, moved = kin.keyframe(m, "home")  # MuJoCo's soft loops: the file's posture is off them
    assert np.abs(kin.loop_residual(m, q)).max() < 1e-9 and 1e-4 < moved < 0.1
    # the motors' gears (τ = gear · ctrl) and their limits gear · max|ctrlrange|
    assert m.gears["left-hip-pitch"] == 16 and m.gears["left-foot"] == 50
    limits = dict(zip(m.actuators, m.actuator_effort_limits, strict=True))
    assert limits["left-hip-roll"] == pytest.approx(25 * 4.5)
    assert limits["right-foot"] == pytest.approx(50 * 0.9)


def _velocity_map(m, q):
    """``T`` with ``qvel = T v``: MuJoCo's free joint has a world-frame linear velocity."""
    t = np.eye(m.nv)
    rot = pin.Quaternion(q[3:7]).toRotationMatrix()
    t[:3, :3] = rot
    return t


def _mujoco_at(q, v):
    mm = compiled()
    d = mujoco.MjData(mm)
    qpos = q.copy()
    qpos[3:7] = np.roll(q[3:7], 1)  # x y z w -> w x y z
    for j in range(mm.njnt):
        if mm.jnt_type[j] == mujoco.mjtJoint.mjJNT_BALL:
            a = mm.jnt_qposadr[j]
            qpos[a : a + 4] = np.roll(q[a : a + 4], 1)
    d.qpos[:] = qpos
    d.qvel[:] = _velocity_map(cassie(), q) @ v
    mujoco.mj_forward(mm, d)
    full = np.zeros((mm.nv, mm.nv))
    mujoco.mj_fullM(mm, d, full)
    return d, full


def _states(count: int, seed: int = 0):
    m = cassie()
    rng = np.random.default_rng(seed)
    home = m.keyframes["home"]
    yield home, np.zeros(m.nv)
    for _ in range(count):
        q = pin.integrate(m.model, home, 0.1 * rng.standard_normal(m.nv))
        yield q, rng.standard_normal(m.nv)


def test_mass_bias_and_passive_forces_agree_with_mujoco():
    """M with armature, the bias forces and the passive forces, in pinleg's coordinates
    (``qvel = T v``: M = Tᵀ M_mj T, c = Tᵀ (c_mj + M_mj Ṫ v), f = Tᵀ f_mj)."""
    m = cassie()
    for q, v in _states(5):
        d, full = _mujoco_at(q, v)
        t = _velocity_map(m, q)
        mass = mass_matrix(m, q)
        np.testing.assert_allclose(mass, t.T @ full @ t, rtol=0, atol=1e-6 * np.abs(full).max())
        tdot_v = np.zeros(m.nv)
        tdot_v[:3] = t[:3, :3] @ np.cross(v[3:6], v[:3])
        bias = pin.rnea(m.model, m.model.createData(), q, v, np.zeros(m.nv))
        want = t.T @ (d.qfrc_bias + full @ tdot_v)
        np.testing.assert_allclose(bias, want, rtol=0, atol=1e-6 * np.abs(want).max())
        passive = m.passive.force(q, v)
        np.testing.assert_allclose(
            passive,
            t.T @ d.qfrc_passive,
            rtol=0,
            atol=1e-9 * max(1.0, np.abs(d.qfrc_passive).max()),
        )


def test_accelerations_under_the_loops_agree_with_mujocos_rigid_kkt_system():
    """At rest on the loops (the keyframe and random closed postures), with torques on the
    motors (τ = gear · ctrl), pinleg's accelerations solve MuJoCo's equations with its
    equality rows rigid: [M Jᵀ; J 0] [a; -λ] = [f - c; 0]."""
    m, mm = cassie(), compiled()
    rng = np.random.default_rng(1)
    gear = mm.actuator_gear[:, 0]
    for k, (q_open, _) in enumerate(_states(3, seed=2)):
        q = kin.assemble(m, q_guess=q_open) if k else kin.assemble(m, q_guess=q_open)
        ctrl = rng.uniform(-1, 1, mm.nu) * mm.actuator_ctrlrange[:, 1]
        v = np.zeros(m.nv)
        d, full = _mujoco_at(q, v)
        d.ctrl[:] = ctrl
        mujoco.mj_forward(mm, d)
        rows = np.flatnonzero(d.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY)
        jac = d.efc_J.reshape(d.nefc, mm.nv)[rows]
        force = d.qfrc_passive + d.qfrc_actuator - d.qfrc_bias
        u, sv, vt = np.linalg.svd(jac)
        jac = vt[: int((sv > 1e-9 * sv[0]).sum())]  # the planar loops' zero rows out
        kkt = np.block([[full, jac.T], [jac, np.zeros((len(jac), len(jac)))]])
        a_mj = np.linalg.lstsq(kkt, np.concatenate([force, np.zeros(len(jac))]), rcond=None)[0][
            : mm.nv
        ]
        tau = np.array([gear[i] * ctrl[i] for i in range(mm.nu)])
        order = [m.actuators.index(mm.actuator(i).name) for i in range(mm.nu)]
        tau_act = np.zeros(m.n_act)
        tau_act[order] = tau
        a = dyn.forward_dynamics(m, q, v, tau_act).a
        t = _velocity_map(m, q)
        np.testing.assert_allclose(t @ a, a_mj, rtol=0, atol=1e-6 * np.abs(a_mj).max())


def test_a_passive_drop_keeps_its_loops_and_its_energy_balance():
    """1 s of the floating robot falling from its keyframe (no ground): the springs, the
    dampers (the rods' spin included) and gravity; loops closed to 1e-9 m, and kinetic +
    gravity + spring energy less what the dampers dissipated constant to the integrator's
    tolerance."""
    m = cassie()
    q0 = kin.assemble(m, q_guess=m.keyframes["home"])
    sim = dyn.simulate(m, q0, np.zeros(m.nv), duration=1.0, dt=1e-2, joint_limits="ignore")
    assert max(np.abs(kin.loop_residual(m, q)).max() for q in sim.q) <= 1e-9
    assert sim.dissipated[-1] > 0  # the dampers worked
    assert sim.energy_drift <= 1e-8 * abs(sim.energy[0])
    assert sim.q[-1, 2] < sim.q[0, 2] - 4.0  # it fell ~g/2 · 1 s²


def test_the_demo_lists_its_springs_dampers_and_gears():
    from pinleg.app.demo import run

    text = run([str(FILE)])
    assert "left-shin                    spring 1500 N·m/rad" in text
    assert "left-achilles-rod            damping 0.01 N·m·s/rad" in text
    assert "motor gears (τ = gear · ctrl)  left-hip-roll 25" in text and "right-foot 50" in text


def test_without_its_actuators_it_loads_as_a_passive_robot(tmp_path):
    """As in Pinocchio's own unit tests: no <actuator> block. Before: a raw "Several frames
    match the filter" ValueError (a body and a joint share the name 'left-foot')."""
    text = FILE.read_text()
    start, end = text.index("<actuator>"), text.index("</actuator>") + len("</actuator>")
    path = tmp_path / "cassie_passive.xml"
    path.write_text(text[:start] + text[end:])
    m = pinleg.load(path)
    assert m.n_act == 0 and len(m.independent_v) == 22 and len(m.closures) == 4


def test_a_posture_where_the_motors_are_not_independent_is_named(tmp_path):
    """Without its keyframe the loops close from the neutral posture, where the motors'
    coordinates are not independent of the loops (choose_free counted 24 free coordinates
    for 22 degrees of freedom): the message says so and what to give."""
    from pinleg.exceptions import DescriptionError

    text = FILE.read_text()
    start, end = text.index("<keyframe>"), text.index("</keyframe>") + len("</keyframe>")
    path = tmp_path / "cassie_no_key.xml"
    path.write_text(text[:start] + text[end:])
    with (
        pytest.warns(UserWarning, match="away from the assembly guess"),
        pytest.raises(
            DescriptionError,
            match=r"are not independent at the reference "
            r"posture.*keyframe name='home'",
        ),
    ):
        pinleg.load(path)


def test_the_bundled_cassies_motor_limits_are_menageries():
    """``load_cassie(torque_limits=True)`` bounds the SDF's motors (10000 N·m placeholders) by
    the real machine's limits, as MuJoCo Menagerie's motors give them (gear × control range)."""
    pytest.importorskip("example_robot_data")
    from pinleg.model.registry import CASSIE_TORQUE_LIMITS, load_cassie

    mj = compiled()
    menagerie = {"hip-roll": "roll-op", "hip-yaw": "yaw-op", "hip-pitch": "pitch-op"}
    menagerie |= {"knee": "knee-op", "foot": "foot-op"}
    with pytest.warns(UserWarning):
        sdf = load_cassie(torque_limits=True)
    for k in range(mj.nu):
        side, joint = mj.actuator(k).name.split("-", 1)
        limit = mj.actuator_gear[k, 0] * mj.actuator_ctrlrange[k, 1]
        ours = CASSIE_TORQUE_LIMITS[menagerie[joint]]
        assert ours == pytest.approx(limit, abs=0.05)  # 50 × 0.9 = 45 printed as 45.0
        i = sdf.actuator_index(f"{side}-{menagerie[joint]}")
        assert sdf.actuator_effort_limits[i] == ours
