"""The closed-chain dynamics derivatives against central differences and Pinocchio's own.

Central differences are taken in the tangent space (``q ⊕ ±h eᵢ`` by ``pin.integrate``) at
assembled random states of every bundled robot; the analytic derivatives must agree to
``RTOL`` relative to the largest entry of the block (at least 1, in its SI units).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import scipy.linalg
from conftest import mech

import pinleg
from pinleg import dynamics as dyn
from pinleg import kinematics as kin
from pinleg.dynamics import derivatives as ddyn
from pinleg.dynamics._common import mass_matrix
from pinleg.exceptions import InvalidInput, LoopNotClosed, UnsupportedModel
from pinleg.model.registry import bundled_robots
from pinleg.numerics.linalg import rank_tolerance

RTOL = 1e-6
H = 1e-6  # central-difference step [rad, m, m/s, ...]; truncation ~h², rounding ~1e-16/h
ROBOTS = sorted(bundled_robots())
LOOPED = [n for n in ROBOTS if mech(n).closures]


def _rel(mine: np.ndarray, ref: np.ndarray) -> float:
    return float(np.max(np.abs(mine - ref), initial=0.0) / max(1.0, np.max(np.abs(ref), initial=0)))


def _state(m: pinleg.Mechanism, rng: np.random.Generator, size: float = 0.03) -> tuple:
    """An assembled configuration near ``q0``, a loop-consistent velocity and acceleration."""
    for _ in range(20):
        step = 0.05 * rng.standard_normal(m.nv)
        step[np.concatenate([m.dependent_v, m.actuated_v])] = 0.0  # the base, the free joints
        lo, hi = m.actuator_limits
        q_act = np.clip(m.q0[m.actuated_q] + size * rng.standard_normal(m.n_act), lo, hi)
        try:
            q = kin.assemble(m, q_act, q_guess=pin.integrate(m.model, m.q0, step))
        except pinleg.PinlegError:
            continue
        g = kin.velocity_basis(m, q)
        v = g @ rng.standard_normal(g.shape[1])
        jac, drift = dyn.constraint_rows(m, q, v)
        a = g @ rng.standard_normal(g.shape[1])
        if len(jac):
            a -= np.linalg.pinv(jac) @ drift
        return q, v, a
    raise AssertionError(f"no assembled state of {m.name}")


def _central(f, n: int, h: float = H) -> np.ndarray:
    """``∂f/∂x`` at ``x = 0`` by central differences, ``(len(f), n)``."""
    cols = []
    for e in np.eye(n):
        cols.append((f(h * e) - f(-h * e)) / (2 * h))
    return np.array(cols).T


def _foot_forces(m: pinleg.Mechanism, rng: np.random.Generator) -> dict:
    """A force on every foot, a wrench (force and torque) on the parallel ankle's sole."""
    return {f: 50 * rng.standard_normal(6 if m.name == "parallel_ankle" else 3) for f in m.feet}


# -- inverse dynamics ---------------------------------------------------------------------------


OFF_LOOPS = ["hybrid_quadruped", "demirel_leg"]  # redundant rows whose range turns with q
INVERSE_CASES = [(n, False) for n in ROBOTS] + [(n, True) for n in OFF_LOOPS]


@pytest.mark.parametrize(("name", "off"), INVERSE_CASES)
def test_inverse_dynamics_derivatives_match_central_differences(name, off, rng):
    """``τ_act`` and ``unbalanced`` against :func:`inverse_dynamics`, on the loops and off.

    Off them (``off``: ``q`` moved 0.02 rad or m from the assembled state, as an optimizer's
    iterate) the minimum-norm loop reactions turn with the range of ``J_dep``.
    """
    m = mech(name)
    q, v, a = _state(m, rng)
    if off:
        q = pin.integrate(m.model, q, 0.02 * rng.standard_normal(m.nv))
    forces = _foot_forces(m, rng)
    d = dyn.inverse_dynamics_derivatives(m, q, v, a, foot_forces_world=forces, check_loops=not off)
    feet = list(forces)
    flat = np.concatenate([forces[f] for f in feet])
    sizes = np.cumsum([len(forces[f]) for f in feet])[:-1]

    def out(qq=q, vv=v, aa=a, ff=flat):
        r = dyn.inverse_dynamics(
            m,
            qq,
            vv,
            aa,
            foot_forces_world=dict(zip(feet, np.split(ff, sizes), strict=True)),
            check_loops=False,
        )
        return np.concatenate([r.tau_act, r.unbalanced])

    ref = dyn.inverse_dynamics(m, q, v, a, foot_forces_world=forces, check_loops=not off)
    assert _rel(d.tau_act, ref.tau_act) <= 1e-12
    assert _rel(d.unbalanced, ref.unbalanced) <= 1e-12
    blocks = {
        "q": (_central(lambda x: out(qq=pin.integrate(m.model, q, x)), m.nv), "dq"),
        "v": (_central(lambda x: out(vv=v + x), m.nv), "dv"),
        "a": (_central(lambda x: out(aa=a + x), m.nv), "da"),
        "F": (_central(lambda x: out(ff=flat + x), len(flat), h=1e-3), "dfeet"),  # linear
    }
    for what, (fd, suffix) in blocks.items():
        mine = np.vstack([getattr(d, f"dtau_{suffix}"), getattr(d, f"dunbalanced_{suffix}")])
        assert mine.shape == fd.shape
        assert _rel(mine, fd) <= RTOL, (name, what, _rel(mine, fd))


# -- forward dynamics ---------------------------------------------------------------------------


def _contacts(name: str) -> list:
    """Feet held where the base floats (all four of the quadruped's, one otherwise)."""
    m = mech(name)
    if not len(m.free_columns):
        return []
    return list(m.feet) if name == "hybrid_quadruped" else [m.feet[0]]


def _reduced_kkt(m, q, v, tau_act, contacts, forces, rank):
    """``(a, λ)`` of ``[[M, −Ĵᵀ], [Ĵ, 0]]`` with ``J``'s rows cut to ``rank`` (the reference)."""
    jac, drift = dyn.constraint_rows(m, q, v, contacts=contacts)
    u, s, vt = np.linalg.svd(jac, full_matrices=False)
    u, s, vt = u[:, :rank], s[:rank], vt[:rank]
    tau = np.zeros(m.nv)
    tau[m.actuated_v] = tau_act
    if forces:
        pin.computeJointJacobians(m.model, m.data, q)
        for foot, f in forces.items():
            fid = m.model.getFrameId(foot)
            tau += pin.getFrameJacobian(m.model, m.data, fid, pin.LOCAL_WORLD_ALIGNED)[:3].T @ f
    h = pin.rnea(m.model, m.data, q, v, np.zeros(m.nv))
    jh = s[:, None] * vt
    kkt = np.block([[mass_matrix(m, q), -jh.T], [jh, np.zeros((rank, rank))]])
    sol = np.linalg.solve(kkt, np.concatenate([tau - h, -(u.T @ drift)]))
    return np.concatenate([sol[: m.nv], u @ sol[m.nv :]])


def _public(m, q, v, tau_act, contacts):
    """:func:`forward_dynamics`' accelerations and forces in the constraint-row layout."""
    r = dyn.forward_dynamics(m, q, v, tau_act, contacts=contacts, check_loops=False)
    rows, k = [r.loop_forces], 0
    for c in contacts:  # feet: 3 rows; a sliding foot: its force along the normal
        f = r.contact_forces[k]
        rows.append(f if isinstance(c, str) else np.atleast_1d(f @ c.direction()))
        k += 1
    return np.concatenate([r.a, *rows, r.held_forces])


CASES = [(n, _contacts(n)) for n in ROBOTS] + [
    ("sea_hopper", [dyn.SlidingFoot("foot")]),
    ("hybrid_quadruped_leg", [dyn.HeldActuators((mech("hybrid_quadruped_leg").actuators[0],))]),
]


@pytest.mark.parametrize(("name", "contacts"), CASES, ids=[f"{n}-{len(c)}" for n, c in CASES])
def test_forward_dynamics_derivatives_match_central_differences(name, contacts, rng):
    """Every column against the reduced KKT system, the values against forward_dynamics."""
    m = mech(name)
    q, v, _ = _state(m, rng)
    tau = 5 * rng.standard_normal(m.n_act)
    forces = {m.feet[-1]: 20 * rng.standard_normal(3)} if m.feet else None
    d = dyn.forward_dynamics_derivatives(m, q, v, tau, contacts=contacts, foot_forces_world=forces)
    fwd = dyn.forward_dynamics(m, q, v, tau, contacts=contacts, foot_forces_world=forces)
    assert _rel(d.a, fwd.a) <= 1e-9
    if not forces:
        assert _rel(np.concatenate([d.a, d.forces]), _public(m, q, v, tau, contacts)) <= 1e-9
    jac, _ = dyn.constraint_rows(m, q, v, contacts=contacts)
    rank = int(np.sum(np.linalg.svd(jac, compute_uv=False) > rank_tolerance(jac)))
    flat = forces[m.feet[-1]] if forces else np.zeros(0)

    def out(qq=q, vv=v, tt=tau, ff=flat):
        return _reduced_kkt(m, qq, vv, tt, contacts, {m.feet[-1]: ff} if forces else None, rank)

    assert _rel(np.concatenate([d.a, d.forces]), out()) <= 1e-9
    blocks = {
        "q": (_central(lambda x: out(qq=pin.integrate(m.model, q, x)), m.nv), "dq"),
        "v": (_central(lambda x: out(vv=v + x), m.nv), "dv"),
        "tau": (_central(lambda x: out(tt=tau + x), m.n_act, h=1e-3), "dtau"),  # linear
        "F": (_central(lambda x: out(ff=flat + x), len(flat), h=1e-3), "dfeet"),
    }
    for what, (fd, suffix) in blocks.items():
        mine = np.vstack([getattr(d, f"da_{suffix}"), getattr(d, f"dforces_{suffix}")])
        assert mine.shape == fd.shape
        assert _rel(mine, fd) <= RTOL, (name, what, _rel(mine, fd))


#: Robots whose constraint rows keep their rank off the constraints (planar loops on a fixed
#: base, no loops): there forward_dynamics itself is smooth in every tangent direction.
CONSTANT_RANK = ["ostrich_leg", "parallel_ankle", "three_link_biped", "sea_hopper"]


@pytest.mark.parametrize("name", CONSTANT_RANK)
def test_forward_dynamics_derivatives_are_forward_dynamics_own(name, rng):
    """Every column against forward_dynamics itself where its rows keep their rank."""
    m = mech(name)
    q, v, _ = _state(m, rng)
    contacts = _contacts(name)
    tau = 5 * rng.standard_normal(m.n_act)
    d = dyn.forward_dynamics_derivatives(m, q, v, tau, contacts=contacts)
    fd_q = _central(lambda x: _public(m, pin.integrate(m.model, q, x), v, tau, contacts), m.nv)
    fd_v = _central(lambda x: _public(m, q, v + x, tau, contacts), m.nv)
    assert _rel(np.vstack([d.da_dq, d.dforces_dq]), fd_q) <= RTOL
    assert _rel(np.vstack([d.da_dv, d.dforces_dv]), fd_v) <= RTOL


def _state_tangent(m, q, v, contacts) -> np.ndarray:
    """A basis ``(2 nv, k)`` of the directions ``(δq, δv)`` that keep ``J v = 0`` and the rows.

    ``J δq = 0`` and ``J δv + ∂(J v)/∂q δq = 0`` (the last by central differences: test data).
    """
    jac = dyn.constraint_rows(m, q, v, contacts=contacts)[0]
    djv = _central(
        lambda x: dyn.constraint_rows(m, pin.integrate(m.model, q, x), v, contacts=contacts)[0] @ v,
        m.nv,
    )
    rows = np.block([[jac, np.zeros_like(jac)], [djv, jac]])
    return scipy.linalg.null_space(rows, rcond=1e-7)


@pytest.mark.parametrize("name", LOOPED)
def test_forward_dynamics_derivatives_hold_along_the_constraints(name, rng):
    """Along the constraints, where every extension agrees, against forward_dynamics itself.

    Off the loops of a planar loop closed by a 3D point on a base that turns its plane, the
    redundant row comes alive and forward_dynamics is not differentiable there; along the
    constraints it is.
    """
    m = mech(name)
    q, v, _ = _state(m, rng)
    contacts = _contacts(name)
    tau = 5 * rng.standard_normal(m.n_act)
    d = dyn.forward_dynamics_derivatives(m, q, v, tau, contacts=contacts)
    tangent = _state_tangent(m, q, v, contacts)
    assert tangent.shape[1] >= 2

    def along(x):
        return _public(m, pin.integrate(m.model, q, x[: m.nv]), v + x[m.nv :], tau, contacts)

    fd = np.array([(along(1e-5 * t) - along(-1e-5 * t)) / 2e-5 for t in tangent.T]).T
    mine = np.vstack([np.hstack([d.da_dq, d.da_dv]), np.hstack([d.dforces_dq, d.dforces_dv])])
    assert _rel(mine @ tangent, fd) <= RTOL


# -- Pinocchio's computeConstraintDynamicsDerivatives ----------------------------------------


def _pinocchio_derivatives(m, q, v, tau_act, contacts):
    """``(ddq_dq, ddq_dv, ddq_dtau)`` of Pinocchio 4.1, its loops and 3D point contacts."""
    model = m.model
    data = model.createData()
    models = pin.StdVec_RigidConstraintModel()
    for cm in m.constraint_models:
        models.append(cm)
    pin.framesForwardKinematics(model, data, q)
    for foot in contacts:
        fid = model.getFrameId(foot)
        frame = model.frames[fid]
        models.append(
            pin.RigidConstraintModel(
                pin.ContactType.CONTACT_3D,
                model,
                frame.parentJoint,
                frame.placement,
                0,
                data.oMf[fid],
                pin.LOCAL,
            )
        )
    datas = pin.StdVec_RigidConstraintData()
    for cm in models:
        datas.append(cm.createData())
    pin.initConstraintDynamics(model, data, models, datas)
    prox = pin.ProximalSettings(1e-12, 1e-12, 1e-8, 100)
    tau = np.zeros(m.nv)
    tau[m.actuated_v] = tau_act
    pin.constraintDynamics(model, data, q, v, tau, models, datas, prox)
    pin.computeConstraintDynamicsDerivatives(model, data, models, datas, prox)
    return data.ddq_dq.copy(), data.ddq_dv.copy(), data.ddq_dtau[:, m.actuated_v].copy()


def _meets_only_at_universe(m) -> bool:
    """Some loop whose two branches share no joint but the universe (a fixed-base loop)."""
    sup = m.model.supports
    return any(set(sup[c.joint1]) & set(sup[c.joint2]) == {0} for c in m.closures)


@pytest.mark.parametrize("name", [n for n in ROBOTS if mech(n).closures or _contacts(n)])
def test_pinocchio_constraint_dynamics_derivatives_where_right(name, rng):
    """Pinocchio 4.1's ``ddq_dq`` is wrong for a loop meeting only at the universe.

    Compared along the constraints (the directions every extension agrees on): equal to
    pinleg's there to 1e-8, except on the fixed-base robots with such a loop, where it is off
    by more than 1 % (``ddq_dv`` and ``ddq_dtau`` agree). Should Pinocchio fix it, the second
    branch fails: then pinleg could use it.
    """
    m = mech(name)
    q, v, _ = _state(m, rng)
    contacts = _contacts(name)
    tau = 5 * rng.standard_normal(m.n_act)
    d = dyn.forward_dynamics_derivatives(m, q, v, tau, contacts=contacts)
    p_q, p_v, p_tau = _pinocchio_derivatives(m, q, v, tau, contacts)
    tangent = _state_tangent(m, q, v, contacts)
    ours = np.hstack([d.da_dq, d.da_dv]) @ tangent
    theirs = np.hstack([p_q, p_v]) @ tangent
    assert _rel(p_tau, d.da_dtau) <= 1e-8
    if _meets_only_at_universe(m):
        assert _rel(theirs, ours) > 1e-2
        tangent_v = tangent[m.nv :, np.abs(tangent[: m.nv]).max(axis=0) < 1e-12]
        assert _rel(p_v @ tangent_v, d.da_dv @ tangent_v) <= 1e-6
    else:
        assert _rel(theirs, ours) <= 1e-8
        if not m.closures:  # no redundant row: every column agrees
            assert _rel(np.hstack([p_q, p_v]), np.hstack([d.da_dq, d.da_dv])) <= 1e-8


# -- refusals -------------------------------------------------------------------------------------


def test_refusals():
    """Options by keyword, open loops, rolling contacts."""
    m = mech("ostrich_leg")
    q, v = m.q0, np.zeros(m.nv)
    with pytest.raises(InvalidInput, match="foot_forces_world="):
        dyn.inverse_dynamics_derivatives(m, q, v, v, {m.feet[0]: np.zeros(3)})
    with pytest.raises(LoopNotClosed):
        dyn.inverse_dynamics_derivatives(m, q + 0.1, v, v)
    with pytest.raises(LoopNotClosed):
        dyn.forward_dynamics_derivatives(m, q + 0.1, v, np.zeros(m.n_act))
    with pytest.raises(UnsupportedModel, match="RollingContact"):
        dyn.forward_dynamics_derivatives(
            m, q, v, np.zeros(m.n_act), contacts=[dyn.RollingContact(m.feet[0], 0.05)]
        )


@pytest.mark.slow
def test_cassie_is_refused():
    """Mimic joints (Cassie's geared rotors): Pinocchio 4.1's RNEA derivatives refuse them."""
    pytest.importorskip("example_robot_data")
    from pinleg.model.registry import load_cassie

    cassie = load_cassie()
    with pytest.raises(UnsupportedModel, match="mimic"):
        ddyn.inverse_dynamics_derivatives(
            cassie, cassie.q0, np.zeros(cassie.nv), np.zeros(cassie.nv)
        )
