"""Closed-chain kinematics: assembly, foot kinematics, velocity basis, actuator Jacobians.

Conventions: positions in the model's world frame [m]; Jacobians in ``LOCAL_WORLD_ALIGNED``
(the velocity of a point, in world axes). ``q`` has shape ``(nq,)``, ``v`` shape ``(nv,)``,
actuator coordinates ``q_act`` are ordered as ``mech.actuators``. The mathematics is in
``docs/derivations.md``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from pinleg import _solve
from pinleg import loops as _loops
from pinleg.exceptions import (
    InvalidInput,
    LoopNotClosed,
    SingularConfiguration,
    StrokeExceeded,
    TargetOutOfWorkspace,
    UnknownName,
)
from pinleg.mechanism import FOOT_TOL, Mechanism

#: Condition number of the dependent block of the loop Jacobian above which a pose is singular.
LOOP_COND_MAX = 1e9
#: Condition number of a foot Jacobian (in actuator space) above which a pose is singular.
FOOT_COND_MAX = 1e8

__all__ = [
    "IKSolution",
    "Singularity",
    "actuator_jacobian",
    "assemble",
    "foot_jacobian",
    "foot_position",
    "foot_positions",
    "foot_velocity",
    "inverse_kinematics",
    "loop_jacobian",
    "loop_rank",
    "loop_residual",
    "singularity",
    "velocity_basis",
    "velocity_basis_from",
]


def as_vector(x: object, n: int, what: str) -> np.ndarray:
    """Return ``x`` as a finite float vector of length ``n``.

    Raises:
        InvalidInput: Wrong shape, NaN or inf.
    """
    if type(x) is np.ndarray and x.dtype == np.float64 and x.shape == (n,):
        # the common case, cheaply (forward dynamics calls this per step): a NaN or inf
        # entry makes x·x non-finite; an overflowing x·x falls through to the full check
        if math.isfinite(x @ x):
            return x
    try:
        arr = np.asarray(x, dtype=float).reshape(-1)
    except (TypeError, ValueError) as err:
        raise InvalidInput(what, f"not a numeric vector: {x!r}") from err
    if arr.shape != (n,):
        raise InvalidInput(what, f"expected shape ({n},), got {np.shape(x)}")
    if not np.all(np.isfinite(arr)):
        raise InvalidInput(what, f"contains NaN or inf: {arr}")
    return arr


def _q(mech: Mechanism, q: object) -> np.ndarray:
    return as_vector(q, mech.nq, "q")


def loop_residual(mech: Mechanism, q: np.ndarray) -> np.ndarray:
    """Stacked loop residual ``φ(q)`` [m, rad], shape ``(n_rows,)``; zero when all loops close."""
    return _loops.residual(mech.model, mech.data, mech.closures, _q(mech, q))


def loop_jacobian(mech: Mechanism, q: np.ndarray) -> np.ndarray:
    """Loop Jacobian ``∂φ/∂q``, frame ``LOCAL_WORLD_ALIGNED``, shape ``(n_rows, nv)``."""
    return _loops.jacobian(mech.model, mech.data, mech.closures, _q(mech, q))


def loop_rank(mech: Mechanism, q: np.ndarray) -> int:
    """Numerical rank of the loop Jacobian at ``q`` (redundant rows do not count)."""
    jac = loop_jacobian(mech, q)
    if jac.size == 0:
        return 0
    return int(np.linalg.matrix_rank(jac, tol=1e-9 * max(1.0, float(np.abs(jac).max()))))


def velocity_basis_from(
    jac: np.ndarray, independent_v: np.ndarray, dependent_v: np.ndarray | None = None
) -> np.ndarray:
    """Velocity basis ``G`` from a loop Jacobian: ``v = G v_ind``, ``J G = 0``, ``G[ind] = I``.

    Redundant rows (a planar loop closed by a 3D point constraint) are handled by an SVD of the
    dependent block; its rank must equal the number of dependent velocities.

    Args:
        jac: Loop Jacobian, shape ``(m, nv)``.
        independent_v: Indices of the independent velocities, shape ``(k,)``.
        dependent_v: The other indices, if already known (saves a set difference).

    Returns:
        ``G``, shape ``(nv, k)``.

    Raises:
        SingularConfiguration: The loops do not determine the dependent velocities.
    """
    nv = jac.shape[1]
    ind = np.asarray(independent_v, dtype=int)
    dep = np.setdiff1d(np.arange(nv), ind) if dependent_v is None else dependent_v
    g = np.zeros((nv, len(ind)))
    g[ind, np.arange(len(ind))] = 1.0
    if len(dep) == 0:
        return g
    u, s, vt = dependent_svd(jac, dep)
    g[dep] = -(vt.T / s) @ (u.T @ jac[:, ind])
    return g


def dependent_svd(jac: np.ndarray, dep: np.ndarray) -> tuple[np.ndarray, ...]:
    """Thin SVD ``(U, σ, Vᵀ)`` of the dependent block ``J[:, dep]``, checked for rank.

    Raises:
        SingularConfiguration: Its condition number exceeds :data:`LOOP_COND_MAX`.
    """
    u, s, vt = np.linalg.svd(jac[:, dep], full_matrices=False)
    if len(s) < len(dep) or s[-1] <= s[0] / LOOP_COND_MAX:
        cond = np.inf if len(s) < len(dep) or s[-1] == 0 else s[0] / s[-1]
        raise SingularConfiguration(
            "the loop Jacobian block of the dependent joints", cond, LOOP_COND_MAX
        )
    return u, s, vt


def velocity_basis(mech: Mechanism, q: np.ndarray) -> np.ndarray:
    """Velocity basis ``G(q)``: ``v = G v_ind`` satisfies every loop, ``G[independent_v] = I``.

    Args:
        mech: The mechanism.
        q: Configuration with closed loops, shape ``(nq,)``.

    Returns:
        ``G``, shape ``(nv, len(mech.independent_v))``; columns ordered as
        ``mech.independent_v``.

    Raises:
        SingularConfiguration: At a singular pose of the loops.
    """
    if not mech.closures:
        return np.eye(mech.nv)[:, mech.independent_v]
    return velocity_basis_from(loop_jacobian(mech, q), mech.independent_v, mech.dependent_v)


def _foot_id(mech: Mechanism, foot: str | None) -> tuple[str, int]:
    if foot is None:
        if len(mech.feet) != 1:
            raise InvalidInput("foot", f"{mech.name} has feet {mech.feet}: name one")
        foot = mech.feet[0]
    if foot not in mech.feet:
        raise UnknownName("foot", foot, mech.feet, mech.name)
    return foot, int(mech.model.getFrameId(foot))


def foot_position(mech: Mechanism, q: np.ndarray, foot: str | None = None) -> np.ndarray:
    """Position of a foot frame in the world (base) frame [m], shape ``(3,)``."""
    foot, fid = _foot_id(mech, foot)
    pin.framesForwardKinematics(mech.model, mech.data, _q(mech, q))
    return mech.data.oMf[fid].translation.copy()


def foot_positions(mech: Mechanism, q: np.ndarray) -> dict[str, np.ndarray]:
    """Positions of every foot in the world (base) frame [m], each of shape ``(3,)``."""
    pin.framesForwardKinematics(mech.model, mech.data, _q(mech, q))
    return {f: mech.data.oMf[mech.model.getFrameId(f)].translation.copy() for f in mech.feet}


def _close(
    mech: Mechanism, q: np.ndarray, free: np.ndarray, tol: float, hint: str = ""
) -> np.ndarray:
    model, data, closures = mech.model, mech.data, mech.closures

    def fn(qq: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return _loops.residual(model, data, closures, qq), _loops.jacobian(
            model, data, closures, qq
        )

    res = _solve.least_squares(model, fn, q, free, tol=tol)
    if not res.converged:
        worst = _worst_loops(mech, res.residual)
        raise LoopNotClosed(res.norm, tol, worst, hint)
    return res.q


def _worst_loops(mech: Mechanism, r: np.ndarray) -> list[str]:
    row, out = 0, []
    for loop in mech.closures:
        if np.max(np.abs(r[row : row + loop.rows])) > mech.assembly_tol:
            out.append(loop.name)
        row += loop.rows
    return out[:5]


def _check_strokes(mech: Mechanism, q_act: np.ndarray) -> None:
    lo, hi = mech.actuator_limits
    for k, name in enumerate(mech.actuators):
        if q_act[k] < lo[k] - 1e-12 or q_act[k] > hi[k] + 1e-12:
            raise StrokeExceeded(name, q_act[k], lo[k], hi[k])


def assemble(
    mech: Mechanism,
    q_act: np.ndarray | None = None,
    foot: Mapping[str, np.ndarray] | np.ndarray | None = None,
    q_guess: np.ndarray | None = None,
    tol: float | None = None,
    foot_tol: float = FOOT_TOL,
) -> np.ndarray:
    """Close every loop, given the actuator coordinates or foot targets.

    With ``q_act``, the actuators are held and the passive loop joints solved; with ``foot``,
    the actuators of the targeted feet are solved too; with neither, the loops are closed
    keeping the independent coordinates of ``q_guess``. Damped Gauss-Newton on the manifold;
    joint limits and actuator strokes are honoured with a proxsuite box QP when active. The
    solution is the branch reached from ``q_guess`` (default ``mech.q0``).

    Args:
        mech: The mechanism.
        q_act: Actuator coordinates [m or rad], shape ``(n_act,)``, ordered as ``actuators``.
        foot: Foot targets in the world frame [m]: ``{foot_name: (3,)}``, or a ``(3,)`` array
            for a one-foot mechanism.
        q_guess: Start configuration, shape ``(nq,)``.
        tol: Tolerance on the loop residual [m] (default ``mech.assembly_tol``).
        foot_tol: Tolerance on the distance of each foot to its target [m].

    Returns:
        ``q`` with closed loops, shape ``(nq,)``.

    Raises:
        InvalidInput: Bad shapes, NaN or inf, or both ``q_act`` and ``foot``.
        StrokeExceeded: ``q_act`` outside the actuator limits.
        LoopNotClosed: The loops cannot be closed from ``q_guess`` with these actuators.
        TargetOutOfWorkspace: A foot target is not reachable (message gives the distance).
    """
    if q_act is not None and foot is not None:
        raise InvalidInput("assemble", "give q_act or foot targets, not both")
    tol = mech.assembly_tol if tol is None else tol
    q = mech.q0.copy() if q_guess is None else _q(mech, q_guess).copy()
    if foot is not None:
        return _assemble_feet(mech, foot, q, tol, foot_tol)
    if q_act is None:
        return _close(mech, q, mech.dependent_v, tol) if mech.closures else q
    qa = as_vector(q_act, mech.n_act, "q_act")
    _check_strokes(mech, qa)
    if not mech.closures:
        q[mech.actuated_q] = qa
        return q
    return _assemble_actuators(mech, qa, q, tol)


def _assemble_actuators(mech: Mechanism, qa: np.ndarray, q: np.ndarray, tol: float) -> np.ndarray:
    """Close the loops at ``qa``; if a direct solve fails, follow the actuator path from ``q``.

    Continuation keeps the solution on the branch of ``q`` (it cannot cross a singularity).
    """
    hint = "is the actuator input reachable from q_guess?"
    qa_start = q[mech.actuated_q].copy()
    target = q.copy()
    target[mech.actuated_q] = qa
    try:
        return _close(mech, target, mech.dependent_v, tol, hint)
    except LoopNotClosed as err:
        failure = err
    for steps in (8, 64):
        qk = q.copy()
        try:
            for s in np.linspace(0.0, 1.0, steps + 1)[1:]:
                qk[mech.actuated_q] = qa_start + s * (qa - qa_start)
                qk = _close(mech, qk, mech.dependent_v, tol, hint)
            return qk
        except LoopNotClosed as err:
            failure = err
    raise failure


def _targets(mech: Mechanism, foot: Mapping[str, np.ndarray] | np.ndarray) -> dict:
    if isinstance(foot, Mapping):
        out = {}
        for name, p in foot.items():
            _foot_id(mech, name)
            out[name] = as_vector(p, 3, f"foot target {name!r}")
        return out
    name, _ = _foot_id(mech, None)
    return {name: as_vector(foot, 3, f"foot target {name!r}")}


def _assemble_feet(
    mech: Mechanism,
    foot: Mapping[str, np.ndarray] | np.ndarray,
    q: np.ndarray,
    tol: float,
    foot_tol: float,
) -> np.ndarray:
    """Newton in the space of the moved actuators, loops closed exactly after every step.

    The trial configurations are closed 100 times tighter than ``tol`` (when the solver can),
    so that the loop residual does not limit how close the foot gets to its target.
    """
    targets = _targets(mech, foot)
    model, data = mech.model, mech.data
    moved = sorted({a for f in targets for a in mech.foot_actuators[f]})
    free = mech.actuated_v[moved].astype(int)
    cols = [list(mech.independent_v).index(int(v)) for v in free]
    fids = [(model.getFrameId(name), p) for name, p in targets.items()]
    lwa = pin.LOCAL_WORLD_ALIGNED

    def close(qq: np.ndarray) -> np.ndarray | None:
        if not mech.closures:
            return qq
        for t in (1e-2 * tol, tol):
            try:
                return _close(mech, qq, mech.dependent_v, t)
            except LoopNotClosed:
                continue
        return None

    def fn(qq: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        g = velocity_basis(mech, qq)
        pin.computeJointJacobians(model, data, qq)
        pin.updateFramePlacements(model, data)
        r = np.empty(3 * len(fids))
        jac = np.zeros((len(r), model.nv))
        for k, (fid, p) in enumerate(fids):
            r[3 * k : 3 * k + 3] = data.oMf[fid].translation - p
            jp = pin.getFrameJacobian(model, data, fid, lwa)[:3] @ g
            jac[3 * k : 3 * k + 3, free] = jp[:, cols]
        return r, jac

    q = _close(mech, q, mech.dependent_v, tol) if mech.closures else q
    res = _solve.least_squares(model, fn, q, free, tol=foot_tol, max_iter=100, project=close)
    if res.converged:
        return res.q
    pos = foot_positions(mech, res.q)
    dist, name, p = max(
        ((float(np.linalg.norm(pos[name] - p)), name, p) for name, p in targets.items()),
        key=lambda e: e[0],
    )
    raise TargetOutOfWorkspace(name, p, dist, pos[name])


@dataclass(frozen=True)
class IKSolution:
    """Result of :func:`inverse_kinematics`.

    Attributes:
        q: Assembled configuration, shape ``(nq,)``.
        q_act: Actuator coordinates [m or rad], shape ``(n_act,)``, ordered as ``actuators``.
    """

    q: np.ndarray
    q_act: np.ndarray


def inverse_kinematics(
    mech: Mechanism,
    foot: Mapping[str, np.ndarray] | np.ndarray,
    q_guess: np.ndarray | None = None,
    tol: float | None = None,
    foot_tol: float = FOOT_TOL,
) -> IKSolution:
    """Actuator coordinates that put the feet on their targets (all legs at once).

    Args:
        mech: The mechanism.
        foot: Foot targets in the world frame [m] (see :func:`assemble`).
        q_guess: Start configuration; picks the assembly branch (default ``mech.q0``).
        tol: Tolerance on the loop residual [m].
        foot_tol: Tolerance on the distance of each foot to its target [m].

    Returns:
        The :class:`IKSolution`.

    Raises:
        TargetOutOfWorkspace: A target is not reachable within the joint and stroke limits.
    """
    q = assemble(mech, foot=foot, q_guess=q_guess, tol=tol, foot_tol=foot_tol)
    return IKSolution(q=q, q_act=q[mech.actuated_q].copy())


def foot_jacobian(mech: Mechanism, q: np.ndarray, foot: str | None = None) -> np.ndarray:
    """Foot Jacobian in independent coordinates: ``ṗ = J_p v_ind``, frame LOCAL_WORLD_ALIGNED.

    Args:
        mech: The mechanism.
        q: Configuration with closed loops, shape ``(nq,)``.
        foot: Foot frame name (may be omitted for a one-foot mechanism).

    Returns:
        ``J_p``, shape ``(3, len(mech.independent_v))``.
    """
    _, fid = _foot_id(mech, foot)
    q = _q(mech, q)
    g = velocity_basis(mech, q)
    pin.computeJointJacobians(mech.model, mech.data, q)
    pin.updateFramePlacements(mech.model, mech.data)
    jf = pin.getFrameJacobian(mech.model, mech.data, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
    return jf @ g


def foot_velocity(
    mech: Mechanism, q: np.ndarray, v: np.ndarray, foot: str | None = None
) -> np.ndarray:
    """Velocity of a foot in world axes [m/s], ``J_foot(q) v`` for a full velocity ``v``."""
    _, fid = _foot_id(mech, foot)
    q = _q(mech, q)
    v = as_vector(v, mech.nv, "v")
    pin.computeJointJacobians(mech.model, mech.data, q)
    pin.updateFramePlacements(mech.model, mech.data)
    return pin.getFrameJacobian(mech.model, mech.data, fid, pin.LOCAL_WORLD_ALIGNED)[:3] @ v


@dataclass(frozen=True)
class Singularity:
    """Singularity measures of a foot Jacobian in actuator space.

    Attributes:
        singular_values: Nonzero singular values of ``J_p`` restricted to the leg's actuators
            [m/s per actuator unit/s], descending.
        condition_number: ``σ_max / σ_min`` (inf at a singular pose).
        manipulability: Yoshikawa's ``Π σ_i``.
    """

    singular_values: np.ndarray
    condition_number: float
    manipulability: float


def _leg_jp(mech: Mechanism, q: np.ndarray, foot: str | None) -> tuple[str, np.ndarray, tuple]:
    foot, _ = _foot_id(mech, foot)
    jp = foot_jacobian(mech, q, foot)
    acts = mech.foot_actuators[foot]
    cols = [list(mech.independent_v).index(int(mech.actuated_v[a])) for a in acts]
    return foot, jp[:, cols], acts


def singularity(mech: Mechanism, q: np.ndarray, foot: str | None = None) -> Singularity:
    """Condition number and manipulability of a foot's Jacobian in its actuators' space."""
    _, jp, acts = _leg_jp(mech, q, foot)
    s = np.linalg.svd(jp, compute_uv=False)[: len(acts)]
    cond = float(s[0] / s[-1]) if len(s) and s[-1] > 0 else float("inf")
    return Singularity(singular_values=s, condition_number=cond, manipulability=float(np.prod(s)))


def actuator_jacobian(mech: Mechanism, q: np.ndarray, foot: str | None = None) -> np.ndarray:
    """The seed's ``J_v``: actuator rates from foot velocity, ``q̇_act,leg = J_v ṗ``.

    ``J_v`` is the (pseudo-)inverse of the foot Jacobian restricted to the actuators that move
    this foot (``mech.foot_actuators[foot]``, in that order), with the other independent
    velocities held at zero. For a planar leg ``J_p`` is ``(3, 2)`` of rank 2 and ``J_v`` maps
    in-plane foot velocities.

    Args:
        mech: The mechanism.
        q: Configuration with closed loops, shape ``(nq,)``.
        foot: Foot frame name (may be omitted for a one-foot mechanism).

    Returns:
        ``J_v``, shape ``(n_leg_act, 3)`` [actuator unit per m].

    Raises:
        SingularConfiguration: ``cond(J_p)`` above :data:`FOOT_COND_MAX`.
    """
    foot, jp, acts = _leg_jp(mech, q, foot)
    u, s, vt = np.linalg.svd(jp, full_matrices=False)
    k = len(acts)
    cond = float(s[0] / s[k - 1]) if s[k - 1] > 0 else float("inf")
    if cond > FOOT_COND_MAX:
        raise SingularConfiguration(f"the foot Jacobian of {foot!r}", cond, FOOT_COND_MAX)
    return (vt[:k].T / s[:k]) @ u[:, :k].T
