"""Forward dynamics with loops and contacts, and a simulator that keeps the loops closed.

``forward_dynamics`` calls Pinocchio's ``constraintDynamics`` with the loop constraint models
and one 3D point contact per active foot (proximal settings with ``mu > 0``, which makes the
redundant rows of planar loops harmless), or ABA for an open chain without contacts.
``simulate`` integrates with RK4 and projects every step back onto the loops (positions by
assembly with the independent coordinates held, velocities by ``v = G v_ind``), reporting the
drift it removed.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from pinleg import kinematics as kin
from pinleg import loops as _loops
from pinleg.dynamics._common import (
    check_state,
    foot_ids,
    has_mimic,
    mass_matrix,
    min_norm_reactions,
)
from pinleg.mechanism import Mechanism

#: Proximal settings of constraintDynamics: absolute/relative accuracy, mu, max iterations.
#: With redundant rows (a planar loop closed by a 3D point) the multiplier's component along
#: the redundant direction never settles, so the stopping test never fires; the accelerations
#: are exact after two to five iterations (1e-13 relative to a KKT solve on every bundled
#: looped robot), so the iterations are capped at 10 instead of spending 200 on nothing.
PROX_ACCURACY = 1e-12
PROX_MU = 1e-8
PROX_MAX_ITER = 10


@dataclass(frozen=True)
class ForwardDynamics:
    """Result of :func:`forward_dynamics`.

    Attributes:
        a: Joint accelerations, shape ``(nv,)`` [m/s², rad/s²].
        loop_forces: Force [N] (and torque [N·m] for welds) that link2 exerts on link1 at each
            cut joint, world axes, stacked as the loop rows, shape ``(n_rows,)``.
        contact_forces: Force the ground exerts on each active foot, world axes [N], shape
            ``(n_contacts, 3)``.
    """

    a: np.ndarray
    loop_forces: np.ndarray
    contact_forces: np.ndarray


class _ConstraintCache:
    """Pinocchio constraint models and datas for one set of active contacts."""

    def __init__(self, mech: Mechanism, contacts: tuple[str, ...]):
        self.models = pin.StdVec_RigidConstraintModel()
        for cm in mech.loops:
            self.models.append(cm)
        self.contact_ids = foot_ids(mech, contacts)
        for fid in self.contact_ids:
            frame = mech.model.frames[fid]
            cm = pin.RigidConstraintModel(
                pin.ContactType.CONTACT_3D,
                mech.model,
                frame.parentJoint,
                frame.placement,
                0,
                pin.SE3.Identity(),
                pin.LOCAL,
            )
            self.models.append(cm)
        self.data = mech.model.createData()
        self.datas = pin.StdVec_RigidConstraintData()
        for cm in self.models:
            self.datas.append(cm.createData())
        pin.initConstraintDynamics(mech.model, self.data, self.models, self.datas)
        self.prox = pin.ProximalSettings(PROX_ACCURACY, PROX_ACCURACY, PROX_MU, PROX_MAX_ITER)


_CACHES: dict[tuple[int, tuple[str, ...]], tuple[Mechanism, _ConstraintCache]] = {}


def _cache(mech: Mechanism, contacts: tuple[str, ...]) -> _ConstraintCache:
    """Constraint data of a mechanism and contact set.

    The cache holds the mechanism: an id can be reused once an object is gone.
    """
    key = (id(mech), contacts)
    entry = _CACHES.get(key)
    if entry is None or entry[0] is not mech:
        entry = _CACHES[key] = (mech, _ConstraintCache(mech, contacts))
    return entry[1]


def forward_dynamics(
    mech: Mechanism,
    q: np.ndarray,
    v: np.ndarray,
    tau_act: np.ndarray,
    contacts: Sequence[str] = (),
    forces: bool = True,
) -> ForwardDynamics:
    """Accelerations and constraint forces under actuator forces, loops and foot contacts.

    The accelerations come from Pinocchio's ``constraintDynamics`` (ABA for an open chain,
    pinleg's KKT solve for models with mimic joints, which Pinocchio 4.1 refuses); the
    constraint forces are then recovered exactly from ``Jᵀλ = RNEA(q, v, a) − τ`` (minimum
    norm), which the proximal solver only approximates in redundant directions.

    Args:
        mech: The mechanism.
        q: Configuration with closed loops, shape ``(nq,)``.
        v: Loop-consistent velocity, shape ``(nv,)``.
        tau_act: Actuator forces/torques [N or N·m], shape ``(n_act,)``.
        contacts: Feet in contact with the ground (bilateral point contacts, no slip).
        forces: Also compute the constraint forces (skip for speed in a simulation).

    Returns:
        The :class:`ForwardDynamics` (empty force arrays when ``forces`` is False).
    """
    q, v = check_state(mech, q, v)
    tau = np.zeros(mech.nv)
    tau[mech.actuated_v] = kin.as_vector(tau_act, mech.n_act, "tau_act")
    contacts = tuple(contacts)
    if has_mimic(mech.model):
        a = _kkt_forward(mech, q, v, tau, contacts)
    elif not mech.closures and not contacts:
        a = pin.aba(mech.model, mech.data, q, v, tau).copy()
    else:
        c = _cache(mech, contacts)
        if contacts:
            pin.framesForwardKinematics(mech.model, c.data, q)
            for k, fid in enumerate(c.contact_ids):
                c.models[len(mech.loops) + k].joint2_placement = c.data.oMf[fid]
        a = pin.constraintDynamics(mech.model, c.data, q, v, tau, c.models, c.datas, c.prox).copy()
    if not forces or not (mech.closures or contacts):
        n = 0 if not forces else _loops.n_rows(mech.closures)
        return ForwardDynamics(a=a, loop_forces=np.zeros(n), contact_forces=np.zeros((0, 3)))
    loop_forces, contact_forces = _reactions(mech, q, v, a, tau, contacts)
    return ForwardDynamics(a=a, loop_forces=loop_forces, contact_forces=contact_forces)


def _constraint_rows(
    mech: Mechanism, q: np.ndarray, v: np.ndarray, contacts: tuple[str, ...]
) -> tuple[np.ndarray, np.ndarray]:
    """Stacked ``J`` (loops, then contacts; LOCAL_WORLD_ALIGNED) and drift ``γ = J̇ v``."""
    model, data = mech.model, mech.data
    jl = _loops.jacobian(model, data, mech.closures, q)
    gl = _loops.drift(model, data, mech.closures, q, v)
    fids = foot_ids(mech, contacts)
    if not fids:
        return jl, gl
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
    lwa = pin.LOCAL_WORLD_ALIGNED
    jc = [pin.getFrameJacobian(model, data, f, lwa)[:3] for f in fids]
    gc = [pin.getFrameClassicalAcceleration(model, data, f, lwa).linear for f in fids]
    return np.vstack([jl, *jc]), np.concatenate([gl, *gc])


def _kkt_forward(
    mech: Mechanism, q: np.ndarray, v: np.ndarray, tau: np.ndarray, contacts: tuple[str, ...]
) -> np.ndarray:
    """``[[M, −Jᵀ], [J, 0]] (a, λ) = (τ − h, −γ)`` by least squares (minimum-norm ``λ``).

    Used where Pinocchio's constraintDynamics refuses the model (mimic joints). The augmented
    system is solved directly: a Schur complement would square the conditioning of a
    near-singular loop.
    """
    model, data = mech.model, mech.data
    m = mass_matrix(mech, q)
    h = pin.rnea(model, data, q, v, np.zeros(model.nv)).copy()
    jac, gamma = _constraint_rows(mech, q, v, contacts)
    nc = len(jac)
    kkt = np.block([[m, -jac.T], [jac, np.zeros((nc, nc))]])
    sol = np.linalg.lstsq(kkt, np.concatenate([tau - h, -gamma]), rcond=1e-14)[0]
    return sol[: model.nv]


def _reactions(
    mech: Mechanism,
    q: np.ndarray,
    v: np.ndarray,
    a: np.ndarray,
    tau: np.ndarray,
    contacts: tuple[str, ...],
) -> tuple[np.ndarray, np.ndarray]:
    """Exact minimum-norm constraint forces from ``Jᵀλ = RNEA(q, v, a) − τ`` (world axes)."""
    jac, _ = _constraint_rows(mech, q, v, contacts)
    rhs = pin.rnea(mech.model, mech.data, q, v, a) - tau
    lam = min_norm_reactions(jac, rhs)
    nl = _loops.n_rows(mech.closures)
    return lam[:nl], lam[nl:].reshape(-1, 3)


@dataclass(frozen=True)
class Simulation:
    """A simulated trajectory.

    Attributes:
        t: Times [s], shape ``(N,)``.
        q: Configurations, shape ``(N, nq)``.
        v: Velocities, shape ``(N, nv)``.
        tau_act: Actuator forces applied on each step [N or N·m], shape ``(N, n_act)``.
        position_drift: Max loop residual removed by the projection after each step [m],
            shape ``(N,)``.
        velocity_drift: Max ``|J v|`` removed after each step [m/s], shape ``(N,)``.
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    tau_act: np.ndarray
    position_drift: np.ndarray
    velocity_drift: np.ndarray


TorqueFn = Callable[[float, np.ndarray, np.ndarray], np.ndarray]
AccelFn = Callable[[float, np.ndarray, np.ndarray], np.ndarray]


def rk4_step(
    model: pin.Model, accel: AccelFn, t: float, q: np.ndarray, v: np.ndarray, dt: float
) -> tuple[np.ndarray, np.ndarray]:
    """One classical Runge-Kutta step of ``q̇ = v, v̇ = accel(t, q, v)`` on the manifold.

    Args:
        model: The Pinocchio model (its ``integrate`` moves ``q``).
        accel: ``(t, q, v) -> a`` [m/s², rad/s²].
        t: Time [s].
        q: Configuration, shape ``(nq,)``.
        v: Velocity, shape ``(nv,)``.
        dt: Step [s].

    Returns:
        ``(q, v)`` at ``t + dt``.
    """
    a1 = accel(t, q, v)
    q2, v2 = pin.integrate(model, q, v * dt / 2), v + a1 * dt / 2
    a2 = accel(t + dt / 2, q2, v2)
    q3, v3 = pin.integrate(model, q, v2 * dt / 2), v + a2 * dt / 2
    a3 = accel(t + dt / 2, q3, v3)
    q4, v4 = pin.integrate(model, q, v3 * dt), v + a3 * dt
    a4 = accel(t + dt, q4, v4)
    q_next = pin.integrate(model, q, (v + 2 * v2 + 2 * v3 + v4) * dt / 6)
    return q_next, v + (a1 + 2 * a2 + 2 * a3 + a4) * dt / 6


def _project(mech: Mechanism, q: np.ndarray, v: np.ndarray) -> tuple:
    if not mech.closures:
        return q, v, 0.0, 0.0
    pos = float(np.max(np.abs(kin.loop_residual(mech, q))))
    qp = kin.assemble(mech, q_guess=q)
    jac = kin.loop_jacobian(mech, qp)
    vel = float(np.max(np.abs(jac @ v)))
    vp = kin.velocity_basis_from(jac, mech.independent_v, mech.dependent_v) @ v[mech.independent_v]
    return qp, vp, pos, vel


def simulate(
    mech: Mechanism,
    q0: np.ndarray,
    v0: np.ndarray,
    duration: float,
    dt: float,
    tau_act: TorqueFn | None = None,
    contacts: Sequence[str] = (),
) -> Simulation:
    """Integrate the closed-chain dynamics with RK4 and loop projection.

    Args:
        mech: The mechanism.
        q0: Initial configuration (closed loops), shape ``(nq,)``.
        v0: Initial loop-consistent velocity, shape ``(nv,)``.
        duration: Simulated time [s].
        dt: Step [s].
        tau_act: ``(t, q, v) -> τ_act`` [N or N·m] (default: zero, a passive mechanism).
        contacts: Feet held on the ground throughout.

    Returns:
        The :class:`Simulation`, ``N = round(duration / dt) + 1`` samples.
    """
    q, v = check_state(mech, q0, v0)
    n = int(round(duration / dt))
    zero = np.zeros(mech.n_act)

    def torque(t: float, qq: np.ndarray, vv: np.ndarray) -> np.ndarray:
        return zero if tau_act is None else np.asarray(tau_act(t, qq, vv), dtype=float)

    def accel(t: float, qq: np.ndarray, vv: np.ndarray) -> np.ndarray:
        return forward_dynamics(mech, qq, vv, torque(t, qq, vv), contacts, forces=False).a

    model = mech.model
    ts, qs, vs, taus, pd, vd = [0.0], [q], [v], [torque(0.0, q, v)], [0.0], [0.0]
    for k in range(n):
        t = k * dt
        q, v = rk4_step(model, accel, t, q, v, dt)
        q, v, dp, dv = _project(mech, q, v)
        ts.append(t + dt)
        qs.append(q)
        vs.append(v)
        taus.append(torque(t + dt, q, v))
        pd.append(dp)
        vd.append(dv)
    return Simulation(
        np.array(ts), np.array(qs), np.array(vs), np.array(taus), np.array(pd), np.array(vd)
    )
