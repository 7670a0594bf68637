"""The optimization layer on a configuration Lie group: quaternions and circle joints.

The chart's tangent map against central differences of ``f(normalize(q))`` in the raw
coordinates, on every kind of joint whose ``nq ≠ nv`` and on the bundled floating robots; a
floating, loop-closed transcription's derivatives along random directions; and a collocated
free flight of the ostrich (free-flyer, two five-bar loops) against pinleg's error-controlled
simulation, converging at the rule's order.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest
from conftest import mech
from helpers import assert_directional_derivatives

from pinleg import dynamics as dyn
from pinleg import kinematics as kin
from pinleg import optimize as opt
from pinleg.exceptions import InvalidInput, UnsupportedModel
from pinleg.model.closures import jacobian, residual
from pinleg.optimize import derivatives as d
from pinleg.optimize.manifold import Chart
from pinleg.optimize.outputs import BezierOutputs


def raw_fd(f, q, h=1e-6):
    """Central differences in the raw coordinates, ``(len(f), nq)``."""
    return np.array([(f(q + h * e) - f(q - h * e)) / (2 * h) for e in np.eye(len(q))]).T


def every_kind() -> pin.Model:
    """A chain of a planar, a spherical and an unbounded revolute joint (nq 10, nv 7)."""
    rng = np.random.default_rng(7)
    model = pin.Model()
    parent = 0
    for name, joint in (
        ("planar", pin.JointModelPlanar()),
        ("ball", pin.JointModelSpherical()),
        ("wheel", pin.JointModelRUBX()),
    ):
        placement = pin.SE3(pin.rpy.rpyToMatrix(*rng.normal(size=3)), rng.normal(size=3))
        parent = model.addJoint(parent, joint, placement, name)
        model.appendBodyToJoint(parent, pin.Inertia.Random(), pin.SE3.Identity())
    return model


MODELS = {
    "every kind": every_kind,
    "humanoid (free-flyer)": pin.buildSampleModelHumanoidRandom,
    "hybrid_quadruped": lambda: mech("hybrid_quadruped").model,
    "ostrich": lambda: mech("ostrich").model,
}


@pytest.mark.parametrize("name", list(MODELS))
def test_the_chart_is_the_raw_derivative_of_the_normalized_functions(name, rng):
    """RNEA's tangent ``q``-derivative chained by the chart, and the differences' Jacobians,
    against central differences in the raw coordinates off the group (|quat| ≠ 1)."""
    model = MODELS[name]()
    chart = Chart(model)
    assert not chart.flat and len(chart.units) >= 1
    data = model.createData()
    q = pin.neutral(model) + 0.05 * rng.normal(size=model.nq)
    q1 = q + 0.1 * rng.normal(size=model.nq)
    v, a = rng.normal(size=model.nv), rng.normal(size=model.nv)
    tau_q = pin.computeRNEADerivatives(model, data, chart.normalize(q), v, a)[0].copy()
    ref = raw_fd(lambda x: pin.rnea(model, data, chart.normalize(x), v, a).copy(), q)
    assert np.abs(chart.chain(q, tau_q) - ref).max() <= 1e-7 * max(1.0, np.abs(ref).max())
    for fn in (chart.difference, chart.world_difference):
        _, d0, d1 = fn(q, q1)
        assert np.abs(d0 - raw_fd(lambda x, fn=fn: fn(x, q1)[0], q)).max() <= 1e-7
        assert np.abs(d1 - raw_fd(lambda x, fn=fn: fn(q, x)[0], q1)).max() <= 1e-7
    val, jac = chart.unit(q)
    assert np.abs(jac - raw_fd(lambda x: chart.unit(x)[0], q)).max() <= 1e-8
    assert np.all(np.abs(chart.unit(chart.normalize(q))[0]) <= 1e-12) and np.all(val != 0)


def ostrich_mirror(m):
    """The ostrich's left-right relabelling: every left joint onto its right twin."""
    left = [n for n in list(m.model.names)[2:] if n.startswith("left")]
    k = len(left)
    swap = np.block([[np.zeros((k, k)), np.eye(k)], [np.eye(k), np.zeros((k, k))]])
    return dyn.mirror_relabel(m, left + ["right" + n[4:] for n in left], swap)


def test_the_mirror_relabelling_mirrors_the_robot(rng):
    """``mirror_relabel``: the relabelled state's left foot is the mirror image of the right
    foot, in position and velocity, at a random base orientation; twice is the identity."""
    m = mech("ostrich")
    rq, rv = ostrich_mirror(m)
    q = pin.randomConfiguration(m.model, -np.ones(m.nq), np.ones(m.nq))
    q[7:] = m.q0[7:] + 0.1 * rng.normal(size=m.nq - 7)
    v = rng.normal(size=m.nv)
    flip = np.diag([1.0, -1.0, 1.0])
    for a, b in (m.feet, m.feet[::-1]):
        assert np.allclose(kin.foot_position(m, rq @ q, a), flip @ kin.foot_position(m, q, b))
        assert np.allclose(
            kin.foot_velocity(m, rq @ q, rv @ v, foot=a),
            flip @ kin.foot_velocity(m, q, v, foot=b),
        )
    assert np.array_equal(rq @ rq, np.eye(m.nq)) and np.array_equal(rv @ rv, np.eye(m.nv))
    with pytest.raises(InvalidInput, match="free-flyer"):
        dyn.mirror_relabel(mech("ostrich_leg"), [], np.zeros((0, 0)))


def test_mirror_twins_finds_the_relabelling_from_the_names(rng):
    """``mirror_twins``: the ostrich's swap is the hand-built one; the quadruped's twins
    mirror every foot in position and velocity (its ab/ad and knee-side joints flip sign);
    twins that are not mirror images, a missing twin or no match are refused by name."""
    m = mech("ostrich")
    for got, ref in zip(dyn.mirror_twins(m, {"left": "right"}), ostrich_mirror(m), strict=True):
        assert np.array_equal(got, ref)
    q4 = mech("hybrid_quadruped")
    rq, rv = dyn.mirror_twins(q4, {"FL_": "FR_", "HL_": "HR_"})
    q = pin.randomConfiguration(q4.model, -np.ones(q4.nq), np.ones(q4.nq))
    q[7:] = q4.q0[7:] + 0.1 * rng.normal(size=q4.nq - 7)
    v = rng.normal(size=q4.nv)
    flip = np.diag([1.0, -1.0, 1.0])
    for a, b in (("FL_foot", "FR_foot"), ("HR_foot", "HL_foot")):
        assert np.allclose(kin.foot_position(q4, rq @ q, a), flip @ kin.foot_position(q4, q, b))
        assert np.allclose(
            kin.foot_velocity(q4, rq @ q, rv @ v, foot=a),
            flip @ kin.foot_velocity(q4, q, v, foot=b),
        )
    abad = q4.model.joints[q4.model.getJointId("FL_abad")].idx_v
    twin = q4.model.joints[q4.model.getJointId("FR_abad")].idx_v
    assert rv[twin, abad] == -1.0
    with pytest.raises(InvalidInput, match="'HL_abad' is not the mirror image of 'FL_abad'"):
        dyn.mirror_twins(q4, {"FL_": "HL_"})
    with pytest.raises(InvalidInput, match="no twin 'XX_abad'"):
        dyn.mirror_twins(q4, {"FL_": "XX_"})
    with pytest.raises(InvalidInput, match="no one-dof or ball joint"):
        dyn.mirror_twins(q4, {"left": "right"})


def ostrich_gait(method: str = "trapezoidal", mirror: bool = False) -> opt.Transcription:
    """The ostrich (free-flyer, two loops): a stance on one wheel, then a flight, cycled
    with the base's world x free (continuously, or through the other wheel's impact and the
    mirror relabelling), every term that takes a configuration."""
    m = mech("ostrich")
    cycle = opt.ImpactJoin((m.feet[1],), ostrich_mirror(m)) if mirror else "continuous"
    t = opt.Transcription(
        m,
        [opt.Phase("stance", (m.feet[0],), 1, (0.2, 0.5)), opt.Phase("flight", (), 1, (0.1, 0.3))],
        joins=[None],
        cycle=cycle,
        free=["root_joint:x"],
        method=method,
    )
    opt.terms.effort(t)
    opt.terms.clearance(t, "flight", m.feet[1], 0.02, ends=True)
    opt.terms.displacement(t, "root_joint:x", 0.3)
    opt.terms.average_speed(t, "root_joint:x", 0.5)
    opt.terms.friction_cone(t, 0.7)
    return t


@pytest.mark.parametrize(
    ("method", "mirror"),
    [("trapezoidal", False), ("hermite-simpson", False), ("trapezoidal", True)],
)
def test_a_floating_transcription_has_exact_derivatives(method, mirror, rng):
    """Jacobian, gradient and Lagrangian Hessian along random directions (central
    differences), off the group and off feasibility; with an impact and the mirror too."""
    t = ostrich_gait(method, mirror)
    p = t.problem
    assert_directional_derivatives(p, p.guess + 0.05 * rng.normal(size=p.n), rng)


def tumble(nodes: int) -> tuple[float, float]:
    """A free flight of the ostrich, 0.2 s, motors off, from a rotating start: the
    collocated motion's largest configuration and velocity error against the simulation."""
    m = mech("ostrich")
    q0 = m.q0.copy()
    basis = kin.velocity_basis(m, q0)
    v0 = basis @ (0.05 * np.random.default_rng(0).normal(size=basis.shape[1]))
    v0[:6] = [0.3, 0.0, 1.0, 0.2, 0.4, 0.1]  # the base's local linear and angular velocity
    v0 = basis @ np.linalg.lstsq(basis, v0, rcond=None)[0]
    duration = 0.2
    t = opt.Transcription(m, [opt.Phase("flight", (), nodes, duration)])
    p, pv = t.problem, t.vars["flight"]
    p.set_bounds(pv.q[0], q0, q0)
    p.set_bounds(pv.v[0], v0, v0)
    for tau in pv.tau:
        p.set_bounds(tau, 0.0, 0.0)
    p.minimize("feasibility", [], lambda: (0.0, []))
    for x, v, s in zip(pv.q, pv.v, pv.fractions, strict=True):
        p.set_guess(x, pin.integrate(m.model, q0, s * duration * v0))
        p.set_guess(v, v0)
    sol = opt.solve(p)
    tr = t.trajectory(sol.values, "flight")
    assert np.abs(np.linalg.norm(tr["q"][:, 3:7], axis=1) - 1.0).max() <= 1e-8
    sim = dyn.simulate(m, q0, v0, duration=duration, dt=duration / nodes, rtol=1e-10, atol=1e-10)
    err_q = max(
        np.abs(pin.difference(m.model, a, b)).max() for a, b in zip(sim.q, tr["q"], strict=True)
    )
    return float(err_q), float(np.abs(np.asarray(sim.v) - tr["v"]).max())


def test_a_collocated_tumble_is_the_simulated_one_at_second_order():
    """Trapezoidal on the group: the flight's error against DOP853 falls 4× per halved
    interval (measured 4.7e-4 → 1.2e-4 rad or m) and the quaternions stay unit."""
    coarse, fine = tumble(4), tumble(8)
    assert fine[0] <= 2e-4 and fine[1] <= 1e-4
    assert 3.5 <= coarse[0] / fine[0] <= 4.5


def test_what_the_group_does_not_support_yet_is_refused_by_name():
    m = mech("ostrich")
    with pytest.raises(InvalidInput, match="the pair"):
        opt.Transcription(
            m, [opt.Phase("s", (m.feet[0],))], cycle=opt.ImpactJoin((m.feet[1],), np.eye(m.nv))
        )
    with pytest.raises(InvalidInput, match=r"\(17, 17\)"):
        opt.Transcription(
            m, [opt.Phase("s", (m.feet[0],))], cycle=opt.ImpactJoin((m.feet[1],), (1, np.eye(2)))
        )
    with pytest.raises(UnsupportedModel, match="nq = 17"):
        opt.MultipleShooting(m, [opt.Phase("s", (m.feet[0],))], law=None)
    with pytest.raises(UnsupportedModel, match="nq = 17"):
        BezierOutputs(m, "left_crank_D", ["right_crank_D"])
    t = opt.Transcription(m, [opt.Phase("s", (m.feet[0],), 1)])
    assert t.coordinate("root_joint:z") == 2 and t.coordinate("left_crank_D") == 7
    for bad in ("root_joint", "root_joint:w", "left_crank_D:x"):
        with pytest.raises(InvalidInput, match="coordinate"):
            t.coordinate(bad)
    with pytest.raises(UnsupportedModel, match="mimic"):  # hzd, shooting: flat, no mimic
        d.check_model(_mimic())


@pytest.fixture(scope="module")
def cassie():
    pytest.importorskip("example_robot_data")
    from pinleg.model.registry import load_cassie

    with pytest.warns(UserWarning):  # the SDF's dropped limits and odd inertias, named
        return load_cassie()


def test_mirror_twins_pairs_cassies_ball_joints(cassie, rng):
    """Cassie's pitch rods end in ball joints: ``mirror_twins`` swaps them by a measured
    diagonal (``diag(−1, −1, 1)`` here), and the relabelled closed posture has the feet
    mirrored and the loops closed to the SDF's rounding (its legs are mirror images to about
    1e-4: the default 1e-9 refuses it by name). A ball swapped without its signs opens the
    loops by centimetres."""
    with pytest.raises(InvalidInput, match="'right-knee-shin-joint' is not the mirror image"):
        dyn.mirror_twins(cassie, {"left-": "right-"})
    rq, rv = dyn.mirror_twins(cassie, {"left-": "right-"}, tol=1e-3)
    assert np.array_equal(rq @ rq, np.eye(cassie.nq))
    assert np.array_equal(rv @ rv, np.eye(cassie.nv))
    left, right = (
        cassie.model.joints[cassie.model.getJointId(f"{s}-pitch-rod-joint")]
        for s in ("left", "right")
    )
    assert np.array_equal(
        rv[right.idx_v : right.idx_v + 3, left.idx_v : left.idx_v + 3], np.diag([-1.0, -1.0, 1.0])
    )
    unsigned = rq.copy()
    for a, b in ((left, right), (right, left)):
        unsigned[a.idx_q : a.idx_q + 4, b.idx_q : b.idx_q + 4] = np.eye(4)
    flip, data = np.diag([1.0, -1.0, 1.0]), cassie.model.createData()
    lo, hi = cassie.actuator_limits
    q_act = np.clip(cassie.q0[cassie.actuated_q] + 0.1 * rng.normal(size=cassie.n_act), lo, hi)
    q = cassie.q0.copy()
    q[:3], q[3:7] = rng.normal(size=3), rng.normal(size=4)
    q = pin.normalize(cassie.model, q)
    q = kin.assemble(cassie, q_act, q_guess=q)
    mirrored = rq @ q
    assert np.allclose(
        kin.foot_position(cassie, mirrored, "left-foot"),
        flip @ kin.foot_position(cassie, q, "right-foot"),
        atol=1e-3,
    )
    opened = np.abs(residual(cassie.model, data, cassie.closures, mirrored)).max()
    assert opened <= 1e-3  # measured 0.5 mm: the file's rounding
    assert np.abs(residual(cassie.model, data, cassie.closures, unsigned @ q)).max() > 10 * opened
    # velocities: the mirrored loop-closing motion keeps the loops closed to the same rounding
    v = kin.velocity_basis(cassie, q) @ rng.normal(size=len(cassie.independent_v))
    unsigned_v = rv.copy()
    for a, b in ((left, right), (right, left)):
        unsigned_v[a.idx_v : a.idx_v + 3, b.idx_v : b.idx_v + 3] = np.eye(3)
    loops = jacobian(cassie.model, data, cassie.closures, mirrored)
    drift = np.abs(loops @ rv @ v).max()
    assert drift <= 5e-3 * np.abs(v).max()
    assert np.abs(loops @ unsigned_v @ v).max() > 10 * drift


def tangent_fd(model, f, q, h=1e-6):
    """Central differences along ``q ⊕ ±h eᵢ``, ``(len(f), nv)``."""
    cols = [
        (f(pin.integrate(model, q, h * e)) - f(pin.integrate(model, q, -h * e))) / (2 * h)
        for e in np.eye(model.nv)
    ]
    return np.array(cols).T


def test_cassie_through_its_mimic_expansion(cassie, rng):
    """Cassie's geared rotors (ten mimic joints, which Pinocchio 4.1's derivatives refuse):
    the expanded model reduced by G is Cassie's RNEA and mass matrix, and the optimization
    layer's RNEA, loop and foot derivatives on it match central differences."""
    from pinleg.model.mimic import Expansion

    m = cassie.model
    exp = Expansion.of(m)
    assert exp.model.nv == m.nv + 10
    q = pin.normalize(m, cassie.q0 + 0.1 * rng.normal(size=m.nq))
    v, a = rng.normal(size=m.nv), rng.normal(size=m.nv)
    data, data_e = m.createData(), exp.model.createData()
    tau_e = exp.g.T @ pin.rnea(exp.model, data_e, exp.q(q), exp.g @ v, exp.g @ a)
    assert np.abs(tau_e - pin.rnea(m, data, q, v, a)).max() <= 1e-10
    m_e = pin.crba(exp.model, data_e, exp.q(q))
    m_e = np.triu(m_e) + np.triu(m_e, 1).T
    m_0 = pin.crba(m, data, q)
    assert np.abs(exp.g.T @ m_e @ exp.g - (np.triu(m_0) + np.triu(m_0, 1).T)).max() <= 1e-12
    rnea = d.RneaDerivatives(cassie)
    _, tq, tv, _ = rnea(q, v, a)
    scale = np.abs(tq).max()
    assert np.abs(tq - tangent_fd(m, lambda x: rnea(x, v, a)[0], q)).max() <= 1e-7 * scale
    vfd = np.array(
        [(rnea(q, v + 1e-6 * e, a)[0] - rnea(q, v - 1e-6 * e, a)[0]) / 2e-6 for e in np.eye(m.nv)]
    ).T
    assert np.abs(tv - vfd).max() <= 1e-6 * max(1.0, np.abs(vfd).max())
    foot = d.foot_point(cassie, cassie.feet[0])
    pts = d.Points(cassie, d.loop_points(cassie) + [(foot, d.Point(0, pin.SE3.Identity()))])
    f = rng.normal(size=pts.size)
    assert np.abs(pts.jacobian(q) - tangent_fd(m, pts.position, q)).max() <= 1e-8
    ref = tangent_fd(m, lambda x: pts.jacobian(x).T @ f, q)
    assert np.abs(pts.d_jac_transpose_times(q, f) - ref).max() <= 1e-7
    ref = tangent_fd(m, lambda x: pts.acceleration(x, v, a)[0], q)
    assert np.abs(pts.acceleration(q, v, a)[1] - ref).max() <= 1e-6 * max(1.0, np.abs(ref).max())


def test_a_quadruped_transcription_has_exact_jacobians(rng):
    """hybrid_quadruped (free-flyer, 24 loops): a stance on all four feet, then a trot's
    half cycle on a diagonal pair through the other pair's impact, its constraints' Jacobian
    along random directions (its Hessian by differences costs ~20 s: not here)."""
    m = mech("hybrid_quadruped")
    fl, fr, hl, hr = m.feet
    t = opt.Transcription(
        m,
        [opt.Phase("stand", m.feet, 1, 0.2), opt.Phase("trot", (fl, hr), 1, 0.2)],
        joins=[None],
        cycle=opt.ImpactJoin(m.feet),
        free=["root_joint:x"],
    )
    opt.terms.effort(t)
    p = t.problem
    # the impact's guess solves its momentum rows, the loops' impulses included
    for x in t.vars["trot"].v:
        p.set_guess(x, 0.1 * rng.normal(size=m.nv))
    t.guess_impacts()
    (con,) = [c for c in p.constraints if c.name == "cycle.momentum"]
    residual = con.fn(*p._args(p.guess, con.blocks))[0]
    impulse = p.value(p.guess, "cycle.impulse")
    feet = sum(len(keep) for keep, _ in t.impacts["cycle"][2].values())
    assert np.abs(impulse[: len(impulse) - feet]).max() > 1e-6  # the loops' rows are guessed
    assert np.abs(residual).max() <= 1e-8 * max(1.0, np.abs(impulse).max())
    x = p.guess + 0.02 * rng.normal(size=p.n)
    jac = p.jacobian(x)
    for _ in range(2):
        e = rng.normal(size=p.n)
        ref = (p.constraint_values(x + 1e-6 * e) - p.constraint_values(x - 1e-6 * e)) / 2e-6
        assert np.abs(jac @ e - ref).max() <= 1e-6 * max(1.0, np.abs(ref).max())


def test_a_cassie_transcription_has_exact_derivatives(cassie, rng):
    """Cassie (free-flyer, two ball joints, four loops, leaf springs, mimic rotors): a stance
    on one foot and a flight, every derivative along random directions."""
    t = opt.Transcription(
        cassie,
        [opt.Phase("stance", (cassie.feet[0],), 1, (0.2, 0.5)), opt.Phase("flight", (), 1, 0.2)],
        joins=[None],
    )
    opt.terms.effort(t)
    opt.terms.friction_cone(t, 0.7)
    p = t.problem
    assert len(t.chart.units) == 3  # the base's quaternion and the two pitch rods' balls
    assert_directional_derivatives(p, p.guess + 0.02 * rng.normal(size=p.n), rng)


def test_the_loop_and_foot_rows_exact_hessians_on_cassie(cassie, rng):
    """The velocity and acceleration rows' Hessians on a 3-D robot (exact ``v`` blocks, ``q``
    columns by differences) against central differences of their exact gradients, block by
    block, each to its own scale (Cassie: quaternion base and balls, mimic rotors)."""
    t = opt.Transcription(cassie, [opt.Phase("stance", (cassie.feet[0],), 1, 0.3)])
    p = t.problem
    x = p.guess + 0.02 * rng.normal(size=p.n)
    checked = 0
    for c in p.constraints:
        if not c.name.endswith((".velocity", ".acceleration")) or c.hessian is None:
            continue
        args = [a.copy() for a in p._args(x, c.blocks)]
        w = rng.normal(size=c.size)

        def gradient(args, c=c, w=w):
            return np.concatenate([w @ np.atleast_2d(j) for j in c.fn(*args)[1]])

        sizes = [a.size for a in args]
        starts = np.concatenate([[0], np.cumsum(sizes)])
        ref = np.zeros((starts[-1], starts[-1]))
        for b, a in enumerate(args):
            for j in range(a.size):
                up, down = [x.copy() for x in args], [x.copy() for x in args]
                up[b][j] += 1e-6
                down[b][j] -= 1e-6
                ref[:, starts[b] + j] = (gradient(up) - gradient(down)) / 2e-6
        got = c.hessian(w, *args)
        for bi in range(len(args)):
            for bj in range(len(args)):
                rows = slice(starts[bi], starts[bi + 1])
                cols = slice(starts[bj], starts[bj + 1])
                scale = max(1.0, np.abs(ref[rows, cols]).max())
                assert np.abs(got[rows, cols] - ref[rows, cols]).max() <= 1e-5 * scale, (
                    c.name,
                    bi,
                    bj,
                )
        checked += 1
    assert checked == 4  # two nodes, each with velocity and acceleration rows


def _mimic():
    """The ostrich leg with a crank turned into a mimic of the other (Cassie's rotors)."""
    m = mech("ostrich_leg")

    class Fake:
        name = "mimic"
        model = pin.transformJointIntoMimic(m.model, 1, 3, 1.0, 0.0)

    return Fake()


@pytest.mark.slow
def test_the_quadruped_raises_its_base_on_four_feet():
    """A solved 3-D closed-chain optimization: hybrid_quadruped (free-flyer, 24 loops, 12
    cylinders) on its four feet raises its base 1 cm in 0.5 s, rest to rest, for ∫‖τ‖² dt;
    IPOPT with the term-wise Hessian converges (measured: 32 iterations, 52 s), and at every
    node the optimized accelerations are pinleg's forward dynamics under the feet and loops."""
    m = mech("hybrid_quadruped")
    q0 = m.q0.copy()
    q0[2] -= min(kin.foot_position(m, q0, f)[2] for f in m.feet)  # the feet on the ground
    q0[:2] -= kin.foot_position(m, q0, m.feet[0])[:2]  # the first foot's anchor at x = y = 0
    t = opt.Transcription(m, [opt.Phase("raise", m.feet, 3, 0.5)])
    opt.terms.effort(t)
    p, pv = t.problem, t.vars["raise"]
    for x in pv.q:
        p.set_guess(x, q0)
    lo, hi = p.bounds
    for x, base in ((pv.q[0], q0[:7]), (pv.q[-1], q0[:7] + np.array([0, 0, 0.01, 0, 0, 0, 0]))):
        lower, upper = lo[x.index].copy(), hi[x.index].copy()
        lower[:7] = upper[:7] = base
        p.set_bounds(x, lower, upper)
    for x in (pv.v[0], pv.v[-1]):
        p.set_bounds(x, 0.0, 0.0)
    sol = opt.solve(p, options={"max_iter": 200})
    tr = t.trajectory(sol.values, "raise")
    for q, v, tau, a in zip(tr["q"], tr["v"], tr["tau"], tr["a"], strict=True):
        fd = dyn.forward_dynamics(m, q, v, tau, contacts=list(m.feet), check_loops=False)
        assert np.abs(fd.a - a).max() <= 1e-8 * max(1.0, np.abs(a).max())
        assert abs(np.linalg.norm(q[3:7]) - 1.0) <= 1e-9
    assert abs(tr["q"][-1][2] - tr["q"][0][2] - 0.01) <= 1e-12


def cassie_standing(m, knee: float = -0.8) -> np.ndarray:
    """Cassie standing on both soles, flat, their middles' mean under its centre of mass (hip
    roll and yaw zero, knees at ``knee``), the left sole's middle at the world x origin."""
    import scipy.optimize

    lo, hi = m.actuator_limits
    act = np.clip(m.q0[m.actuated_q], lo, hi)
    sides = ("left", "right")
    pitch, feet = ([m.actuator_index(f"{s}-{j}") for s in sides] for j in ("pitch-op", "foot-op"))
    act[[m.actuator_index(f"{s}-knee-op") for s in sides]] = knee
    guess = [m.q0]

    def pose(x):
        u = act.copy()
        u[pitch], u[feet] = x[0:2], x[2:4]
        q = kin.assemble(m, u, q_guess=guess[0])
        guess[0] = q
        q = q.copy()
        q[2] = x[4]
        return q

    def soles(q):
        return [kin.foot_position(m, q, f"{s}-{e}") for s in sides for e in ("toe", "heel")]

    def residual(x):
        q = pose(x)
        points = soles(q)
        com = pin.centerOfMass(m.model, m.model.createData(), q)
        return np.r_[[p[2] for p in points], np.mean([p[0] for p in points]) - com[0]]

    x = scipy.optimize.least_squares(residual, [0.0, 0.0, -1.1, -1.1, 0.0], xtol=1e-14).x
    q = pose(x)
    q[0] -= 0.5 * (soles(q)[0][0] + soles(q)[1][0])
    return q


def test_cassies_soles_hold_a_line_contact(cassie_soles):
    """``load_cassie(sole=True)``: standing flat, each sole's toe is 0.18 m ahead of its heel;
    a phase holding both ends of a sole keeps five of their six rows (a line contact: the
    roll about the sole stays free), the dropped one along the sole."""
    m, stand = cassie_soles
    for side in ("left", "right"):
        toe, heel = (kin.foot_position(m, stand, f"{side}-{e}") for e in ("toe", "heel"))
        assert abs(toe[2]) < 1e-9 and abs(heel[2]) < 1e-9  # flat
        assert toe[0] - heel[0] == pytest.approx(0.18, abs=1e-6)  # the toe ahead
        assert toe[1] == pytest.approx(heel[1], abs=1e-6)
    m = dataclasses.replace(m, q0=stand)  # the redundant row chosen where the soles are flat
    t = opt.Transcription(m, [opt.Phase("stance", ("left-toe", "left-heel"), 1, 0.3)])
    rows = t.vars["stance"].foot_rows
    kept = {f: set(axes.tolist()) for f, (_, axes) in rows.items()}
    assert sum(len(a) for a in kept.values()) == 5
    assert {0} in [{0, 1, 2} - a for a in kept.values()]  # an x (along-the-sole) row dropped


@pytest.fixture(scope="module")
def cassie_soles():
    pytest.importorskip("example_robot_data")
    from pinleg.model.registry import load_cassie

    with pytest.warns(UserWarning):
        m = load_cassie(torque_limits=True, sole=True)
    return m, cassie_standing(m)


@pytest.mark.slow
def test_cassie_finds_a_two_step_walking_cycle(cassie_soles):
    """Issue 35's flagship, first part: a periodic walking cycle of Cassie (free-flyer, four
    loops, leaf springs, mimic rotors, its motors' real limits) found by collocation from
    standing still: two steps of 0.2 m on line feet (each sole's toe and heel), each ended
    by the swing sole's inelastic impact, effort minimised (both steps transcribed: the
    SDF's legs mirror only to its rounding). The achilles rods' ball damping (the SDF's
    0.01 N·m·s/rad) is dropped: on the rods' spin about their own axes (3.75e-6 kg·m²) it
    is a 0.4 ms time constant the trapezoidal rule rings on. Measured: 364 iterations,
    about 4.5 min on the 2-core machine. Not yet re-simulated (issue 35 item 3)."""
    from pinleg.model.passive import JointElements

    m, stand = cassie_soles
    m = m.with_passive({f"{s}-pitch-rod-joint": JointElements() for s in ("left", "right")})
    m = dataclasses.replace(m, q0=stand)
    left, right = ("left-toe", "left-heel"), ("right-toe", "right-heel")
    step = 0.2
    t = opt.Transcription(
        m,
        [opt.Phase("left", left, 3, (0.25, 0.5)), opt.Phase("right", right, 3, (0.25, 0.5))],
        joins=[opt.ImpactJoin(right)],
        cycle=opt.ImpactJoin(left),
        free=["root_joint:x"],
    )
    opt.terms.effort(t)
    opt.terms.displacement(t, "root_joint:x", 2 * step)
    opt.terms.friction_cone(t, 0.7)
    for phase, swing in (("left", right), ("right", left)):
        for f in swing:
            opt.terms.clearance(t, phase, f, 0.05)
    p = t.problem
    for phase in ("left", "right"):  # standing still: the guess IPOPT starts from
        for x in t.vars[phase].q:
            p.set_guess(x, stand)
    t.guess_inputs()
    t.guess_impacts()
    sol = opt.solve(p, options={"max_iter": 800})
    assert sol.status == 0 and sol.violation <= 1e-8
    paths = [t.trajectory(sol.values, ph) for ph in ("left", "right")]
    tau = np.concatenate([tr["tau"] for tr in paths])
    assert np.all(np.abs(tau) <= m.actuator_effort_limits + 1e-6)
    base = [tr["q"][:, 0] for tr in paths]
    assert base[1][-1] - base[0][0] == pytest.approx(2 * step, abs=1e-8)
