"""First derivatives of closed-chain inverse and forward dynamics, in the tangent space.

Every ``q``-derivative is taken in the tangent space, as Pinocchio's: column ``i`` of
``d·/dq`` is the rate of change along ``q ⊕ t eᵢ = pin.integrate(model, q, t eᵢ)`` (a
configuration change ``dq = pin.difference(model, q, q')``, shape ``(nv,)``), so a floating
base's columns are its local linear and angular velocities. Forces on feet and constraint
forces are in world axes (``LOCAL_WORLD_ALIGNED``), as :func:`inverse_dynamics` and
:func:`forward_dynamics` take and return them.

The derivatives are exact (no finite differences), built from Pinocchio's analytic
derivatives: ``computeRNEADerivatives`` with the constraint and foot forces as external
forces, plus the term of their world-fixed directions (``J_linᵀ [f]× J_ang`` per force),
and ``computeForwardKinematicsDerivatives`` with ``getFrame{Velocity,Acceleration}
Derivatives`` for the constraint rows. Where the closed-chain solution is implicit (the loop
reactions, the accelerations under constraints), the implicit function theorem on its
defining equations gives it; the minimum-norm choice among redundant rows (a planar loop
closed by a 3D point) is differentiated too (the pseudo-inverse's derivative at constant
rank).

Pinocchio 4.1's ``computeConstraintDynamicsDerivatives`` is not used: its ``ddq_dq`` is wrong
for a fixed-base loop whose two branches meet only at the universe (``tests/
test_dynamics_derivatives.py`` records where it is and is not).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from pinleg import kinematics as kin
from pinleg._api import keyword_only
from pinleg._cache import derived
from pinleg.dynamics._common import check_state, foot_forces, foot_ids, mass_matrix
from pinleg.dynamics.forward import (
    Contact,
    HeldActuators,
    HeldJoints,
    RollingContact,
    SlidingFoot,
    as_contacts,
    constraint_rows,
)
from pinleg.dynamics.frame_rows import (
    Frame,
    FrameRows,
    Rotations,
    acceleration_derivatives,
    external_forces,
    frame_jacobians,
    rotation_term,
    velocity_dq,
)
from pinleg.exceptions import UnsupportedModel
from pinleg.model.mechanism import Mechanism
from pinleg.model.mimic import has_mimic
from pinleg.numerics.checks import as_vector
from pinleg.numerics.linalg import dependent_svd, rank_tolerance, symmetric_from_upper

LWA = pin.LOCAL_WORLD_ALIGNED


@dataclass(frozen=True)
class InverseDynamicsDerivatives:
    """:func:`inverse_dynamics_derivatives`: the actuator forces and their first derivatives.

    ``n_f`` is the length of the stacked foot forces: 3 per foot force, 6 per wrench, in the
    order of ``foot_forces_world``. ``q``-derivatives are in the tangent space (``nv``
    columns).

    Attributes:
        tau_act: ``τ_act`` [N or N·m], shape ``(n_act,)``, ordered as ``mech.actuators``
            (:func:`~pinleg.dynamics.inverse_dynamics`' ``tau_act``).
        dtau_dq: ``∂τ_act/∂q``, shape ``(n_act, nv)``.
        dtau_dv: ``∂τ_act/∂v``, shape ``(n_act, nv)``.
        dtau_da: ``∂τ_act/∂a``, shape ``(n_act, nv)``.
        dtau_dfeet: ``∂τ_act/∂F`` of the foot forces (world axes), shape ``(n_act, n_f)``.
        unbalanced: The free passive coordinates' unbalanced force, shape ``(n_free,)``
            (:func:`~pinleg.dynamics.inverse_dynamics`' ``unbalanced``; zero for a consistent
            motion, a floating base carried by its foot forces).
        dunbalanced_dq: ``∂unbalanced/∂q``, shape ``(n_free, nv)``.
        dunbalanced_dv: ``∂unbalanced/∂v``, shape ``(n_free, nv)``.
        dunbalanced_da: ``∂unbalanced/∂a``, shape ``(n_free, nv)``.
        dunbalanced_dfeet: ``∂unbalanced/∂F``, shape ``(n_free, n_f)``.
    """

    tau_act: np.ndarray
    dtau_dq: np.ndarray
    dtau_dv: np.ndarray
    dtau_da: np.ndarray
    dtau_dfeet: np.ndarray
    unbalanced: np.ndarray
    dunbalanced_dq: np.ndarray
    dunbalanced_dv: np.ndarray
    dunbalanced_da: np.ndarray
    dunbalanced_dfeet: np.ndarray


@dataclass(frozen=True)
class ForwardDynamicsDerivatives:
    """:func:`forward_dynamics_derivatives`: accelerations, constraint forces, derivatives.

    ``n_rows`` is the number of constraint rows of
    :func:`~pinleg.dynamics.constraint_rows`: the loops' rows, then per contact 3 for a foot,
    1 for a :class:`~pinleg.dynamics.SlidingFoot` (its force along the normal) and 1 per held
    coordinate. ``n_f`` as in :class:`InverseDynamicsDerivatives`. ``q``-derivatives are in
    the tangent space.

    Attributes:
        a: Accelerations, shape ``(nv,)`` [m/s², rad/s²].
        forces: Constraint forces, one per row, world axes [N, N·m]: what link2 exerts on
            link1 at a cut joint, the ground on a foot, a servo on its held coordinate
            (``Jᵀ forces`` is their generalized force; minimum norm over redundant rows, as
            :func:`~pinleg.dynamics.forward_dynamics` reports them), shape ``(n_rows,)``.
        da_dq: ``∂a/∂q``, shape ``(nv, nv)``.
        da_dv: ``∂a/∂v``, shape ``(nv, nv)``.
        da_dtau: ``∂a/∂τ_act``, shape ``(nv, n_act)``.
        da_dfeet: ``∂a/∂F`` of the external foot forces (world axes), shape ``(nv, n_f)``.
        dforces_dq: ``∂forces/∂q``, shape ``(n_rows, nv)``.
        dforces_dv: ``∂forces/∂v``, shape ``(n_rows, nv)``.
        dforces_dtau: ``∂forces/∂τ_act``, shape ``(n_rows, n_act)``.
        dforces_dfeet: ``∂forces/∂F``, shape ``(n_rows, n_f)``.
    """

    a: np.ndarray
    forces: np.ndarray
    da_dq: np.ndarray
    da_dv: np.ndarray
    da_dtau: np.ndarray
    da_dfeet: np.ndarray
    dforces_dq: np.ndarray
    dforces_dv: np.ndarray
    dforces_dtau: np.ndarray
    dforces_dfeet: np.ndarray


# -- kinematic pieces -------------------------------------------------------------------------


def _constraint_frames(mech: Mechanism, contacts: Sequence[Contact] = ()) -> FrameRows:
    """The loops' rows, then the contacts', in :func:`constraint_rows`' order.

    Raises:
        UnsupportedModel: A :class:`RollingContact` (not differentiated).
    """
    frames: list[Frame] = []
    blocks: list[tuple[list[tuple[int, float]], np.ndarray]] = []  # (frame, sign), select
    for loop in mech.closures:
        frames += [Frame(loop.joint1, loop.placement1), Frame(loop.joint2, loop.placement2)]
        k = len(frames)
        blocks.append(([(k - 2, 1.0), (k - 1, -1.0)], np.eye(6)[: loop.rows]))
    for c in contacts:
        if isinstance(c, RollingContact):
            raise UnsupportedModel(
                mech.name, "forward_dynamics_derivatives", "a RollingContact is not differentiated"
            )
        if isinstance(c, HeldActuators | HeldJoints):
            blocks.extend(([], np.zeros((1, 6))) for _ in c.v_indices(mech))
            continue
        (fid,) = foot_ids(mech, [c.foot if isinstance(c, SlidingFoot) else c])
        frame = mech.model.frames[fid]
        frames.append(Frame(int(frame.parentJoint), pin.SE3(frame.placement)))
        pick = np.eye(6)[:3]
        if isinstance(c, SlidingFoot):
            pick = np.atleast_2d(c.direction() @ pick)
        blocks.append(([(len(frames) - 1, 1.0)], pick))
    combine = np.zeros((sum(len(b) for _, b in blocks), 6 * len(frames)))
    row = 0
    for members, select in blocks:
        for i, sign in members:
            combine[row : row + len(select), 6 * i : 6 * i + 6] = sign * select
        row += len(select)
    return FrameRows(tuple(frames), combine)


def _rows_of(mech: Mechanism, contacts: Sequence[Contact]) -> FrameRows:
    """:func:`_constraint_frames`, kept per mechanism and thread for hashable contacts."""
    key = ("derivative rows", tuple(contacts))
    try:
        hash(key)
    except TypeError:  # a contact holding an array: built each time
        return _constraint_frames(mech, contacts)
    return derived(mech, key, lambda: _constraint_frames(mech, contacts))


# -- forces in world axes -----------------------------------------------------------------------


def _tree_derivatives(
    mech: Mechanism,
    data: pin.Data,
    state: tuple[np.ndarray, np.ndarray, np.ndarray],
    frames: Sequence[Frame],
    jacs: np.ndarray,
    wrenches: np.ndarray,
    rots: Rotations | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``∂/∂(q, v, a)`` of ``RNEA(q, v, a) − τ_p(q, v) − Σ Jᵀ W`` for world wrenches ``W``.

    ``wrenches (k, 6)`` (force [N], torque [N·m], world axes) on the ``frames``, whose
    Jacobians are ``jacs``; after ``computeJointJacobians``.
    """
    q, v, a = state
    fext = external_forces(data, frames, wrenches, mech.model.njoints, rots)
    dq, dv, da = pin.computeRNEADerivatives(mech.model, data, q, v, a, fext)
    dq = dq - rotation_term(jacs, wrenches)
    dv = dv.copy()
    if mech.passive:
        pq, pv = mech.passive.force_derivatives(q, v)
        dq -= pq
        dv -= pv
    return dq, dv, symmetric_from_upper(da.copy())


@dataclass(frozen=True)
class _Feet:
    """External foot forces: frames, Jacobians, wrenches ``(k, 6)`` and ``J_footᵀ`` columns."""

    frames: tuple[Frame, ...]
    jacs: np.ndarray
    wrenches: np.ndarray
    columns: np.ndarray
    flat: np.ndarray

    @classmethod
    def of(cls, mech: Mechanism, data: pin.Data, forces: list[tuple[int, np.ndarray]]) -> _Feet:
        """After ``computeJointJacobians``."""
        frames, jacs, wrenches, cols = [], [], [], []
        for fid, f in forces:
            frame = mech.model.frames[fid]
            frames.append(Frame(int(frame.parentJoint), pin.SE3(frame.placement)))
            jacs.append(pin.getFrameJacobian(mech.model, data, fid, LWA))
            wrenches.append(np.concatenate([f[:3], f[3:] if len(f) == 6 else np.zeros(3)]))
            cols.append(jacs[-1][: len(f)].T)
        nv = mech.nv
        return cls(
            tuple(frames),
            np.array(jacs).reshape(-1, 6, nv),
            np.array(wrenches).reshape(-1, 6),
            np.hstack(cols) if cols else np.zeros((nv, 0)),
            np.concatenate([f for _, f in forces]) if forces else np.zeros(0),
        )


def _all_wrenches(
    feet: _Feet, rows: FrameRows, jacs: np.ndarray, lam: np.ndarray
) -> tuple[tuple[Frame, ...], np.ndarray, np.ndarray]:
    """The foot forces and the row forces ``λ`` (``Jᵀλ`` as wrenches on the rows' frames)."""
    on_rows = (rows.combine.T @ lam).reshape(-1, 6)
    return (
        feet.frames + rows.frames,
        np.concatenate([feet.jacs, jacs]),
        np.concatenate([feet.wrenches, on_rows]),
    )


# -- inverse dynamics ---------------------------------------------------------------------------


@keyword_only
def inverse_dynamics_derivatives(
    mech: Mechanism,
    q: ArrayLike,
    v: ArrayLike,
    a: ArrayLike,
    *,
    foot_forces_world: Mapping[str, ArrayLike] | ArrayLike | None = None,
    check_loops: bool = True,
) -> InverseDynamicsDerivatives:
    """The actuator forces of :func:`~pinleg.dynamics.inverse_dynamics` and their derivatives.

    ``τ_act = r[actuated]`` and ``unbalanced = r[free]`` with ``r = τ_tree − J_loopᵀ μ``, where
    ``μ`` is the minimum-norm solution of ``J_depᵀ μ = τ_tree[dep]`` (what the velocity basis
    ``G = (I; −J_dep⁺ J_ind)`` computes: ``Gᵀ τ_tree``). Differentiating,
    ``dμ = J_depᵀ⁺ ∂r_dep|_μ + N ∂(J_dep w)`` with ``N = I − J_dep J_dep⁺`` (zero without
    redundant rows) and ``w = (J_depᵀ J_dep)⁻¹ τ_tree[dep]``. The function is the one
    :func:`~pinleg.dynamics.inverse_dynamics` evaluates at any ``(q, v, a)``, on or off the
    loops (``check_loops=False``), so the ``q``-columns hold in every tangent direction.

    Args:
        mech: The mechanism.
        q: Configuration, shape ``(nq,)``.
        v: Velocity, shape ``(nv,)`` [m/s, rad/s].
        a: Acceleration, shape ``(nv,)``.
        foot_forces_world: The ground's forces on the feet, as
            :func:`~pinleg.dynamics.inverse_dynamics` takes them (``{foot: F (3,) or (6,)}``,
            world axes).
        check_loops: Refuse a state whose loops are open or whose velocity breaks them.

    Returns:
        The :class:`InverseDynamicsDerivatives`.

    Raises:
        InvalidInput: Bad shapes, NaN or inf.
        UnsupportedModel: A model with mimic joints (Cassie's geared rotors).
        SingularConfiguration: At a singular pose of the loops.
        LoopNotClosed: ``q`` or ``v`` breaks the loops (see ``check_loops``).
    """
    _check_model(mech, "inverse_dynamics_derivatives")
    q, v, a = check_state(mech, q, v, a)
    forces = foot_forces(mech, foot_forces_world)
    if check_loops and mech.closures:
        kin.check_closed(mech, q, v)
    model, data, nv = mech.model, mech.data, mech.nv
    pin.computeJointJacobians(model, data, q)
    rows = _rows_of(mech, ())
    jacs = frame_jacobians(mech, data, rows)
    feet = _Feet.of(mech, data, forces)
    tau_tree = pin.rnea(model, data, q, v, a) - feet.columns @ feet.flat
    if mech.passive:
        tau_tree -= mech.passive.force(q, v)
    dep, ind = mech.dependent_v, mech.independent_v
    jac = rows.combine @ jacs.reshape(-1, nv)  # closures.jacobian's rows
    svd = dependent_svd(jac, dep, mech.dependent_blocks) if len(dep) and len(jac) else None
    mu = np.zeros(len(jac)) if svd is None else (svd[0] / svd[1]) @ (svd[2] @ tau_tree[dep])
    frames, all_jacs, wrenches = _all_wrenches(feet, rows, jacs, mu)
    rq, rv, ra = _tree_derivatives(mech, data, (q, v, a), frames, all_jacs, wrenches)
    x = np.hstack([rq, rv, ra, -feet.columns])  # ∂r/∂(q, v, a, F) at fixed μ
    if svd is not None:
        x = x - jac.T @ _reaction_derivative(mech, q, svd, tau_tree[dep], x[dep], rows, jacs)
    r = tau_tree - jac.T @ mu
    act, free = ind[mech.actuator_columns], ind[mech.free_columns]
    cols = [slice(0, nv), slice(nv, 2 * nv), slice(2 * nv, 3 * nv), slice(3 * nv, None)]
    t_q, t_v, t_a, t_f = (x[act, c] for c in cols)
    u_q, u_v, u_a, u_f = (x[free, c] for c in cols)
    return InverseDynamicsDerivatives(
        tau_act=r[act],
        dtau_dq=t_q,
        dtau_dv=t_v,
        dtau_da=t_a,
        dtau_dfeet=t_f,
        unbalanced=r[free],
        dunbalanced_dq=u_q,
        dunbalanced_dv=u_v,
        dunbalanced_da=u_a,
        dunbalanced_dfeet=u_f,
    )


def _reaction_derivative(
    mech: Mechanism,
    q: np.ndarray,
    svd: tuple[np.ndarray, np.ndarray, np.ndarray],
    tau_dep: np.ndarray,
    x_dep: np.ndarray,
    rows: FrameRows,
    jacs: np.ndarray,
) -> np.ndarray:
    """``dμ`` of the minimum-norm ``μ`` with ``J_depᵀ μ = τ_dep``, from ``x_dep = ∂r_dep|_μ``.

    ``dμ = J_depᵀ⁺ x_dep + N ∂(J E_dep w)/∂q``: the pseudo-inverse's derivative at constant
    rank (``J_depᵀ`` has full row rank), whose second part turns ``μ`` with the range of
    ``J_dep`` when rows are redundant.
    """
    u, s, vt = svd
    dmu = (u / s) @ (vt @ x_dep)
    if len(u) > len(s):
        nv = mech.nv
        w = np.zeros(nv)
        w[mech.dependent_v] = vt.T @ ((vt @ tau_dep) / s**2)
        pin.computeForwardKinematicsDerivatives(mech.model, mech.data, q, w, np.zeros(nv))
        turn = velocity_dq(mech, mech.data, rows, jacs)
        dmu[:, :nv] += turn - u @ (u.T @ turn)
    return dmu


# -- forward dynamics ---------------------------------------------------------------------------


@keyword_only
def forward_dynamics_derivatives(
    mech: Mechanism,
    q: ArrayLike,
    v: ArrayLike,
    tau_act: ArrayLike,
    *,
    contacts: Sequence[Contact] = (),
    foot_forces_world: Mapping[str, ArrayLike] | ArrayLike | None = None,
    check_loops: bool = True,
) -> ForwardDynamicsDerivatives:
    """Accelerations and constraint forces under loops and contacts, with their derivatives.

    ``a`` and the forces ``λ`` solve ``M a + h − τ = Jᵀ λ``, ``J a + γ = 0`` (``τ = Sᵀ τ_act +
    τ_p + J_footᵀ F``; ``J, γ`` of :func:`~pinleg.dynamics.constraint_rows`), ``λ`` of minimum
    norm: the rows are reduced to the range of ``J`` (``Ĵ = Uᵀ J`` from its SVD) and the
    implicit function theorem on the reduced KKT system ``[[M, −Ĵᵀ], [Ĵ, 0]]`` gives the
    derivatives; the redundant part of ``dλ`` is ``N ∂(J J⁺λ)`` with ``N = I − U Uᵀ``. At a
    state on the constraints (assembled loops; the contacts where they are), the values are
    :func:`~pinleg.dynamics.forward_dynamics`'. The ``q``-columns are those of this reduced
    system: where the rank of ``J`` is the same around ``q`` (no redundant row, or a planar
    mechanism on a fixed base) they are :func:`~pinleg.dynamics.forward_dynamics`' own in
    every tangent direction; where it is not (a planar loop closed by a 3D point on a base
    that turns its plane: off the loop, the redundant row comes alive), they agree with it
    along the constraints (``tests/test_dynamics_derivatives.py`` checks both).

    Args:
        mech: The mechanism.
        q: Configuration with closed loops, shape ``(nq,)``.
        v: Loop-consistent velocity, shape ``(nv,)``.
        tau_act: Actuator forces/torques [N or N·m], shape ``(n_act,)``.
        contacts: Feet held (names), :class:`~pinleg.dynamics.SlidingFoot`,
            :class:`~pinleg.dynamics.HeldActuators`, :class:`~pinleg.dynamics.HeldJoints`
            (not :class:`~pinleg.dynamics.RollingContact`).
        foot_forces_world: External forces on feet, as
            :func:`~pinleg.dynamics.forward_dynamics` takes them.
        check_loops: Refuse a state whose loops are open or whose velocity breaks them.

    Returns:
        The :class:`ForwardDynamicsDerivatives`.

    Raises:
        InvalidInput: Bad shapes, NaN or inf, or contacts that are not contacts.
        UnsupportedModel: A :class:`~pinleg.dynamics.RollingContact`, or a model with mimic
            joints.
        LoopNotClosed: ``q`` or ``v`` breaks the loops (see ``check_loops``).
    """
    _check_model(mech, "forward_dynamics_derivatives")
    q, v = check_state(mech, q, v)
    tau_act = as_vector(tau_act, mech.n_act, "tau_act")
    contacts = as_contacts(contacts)
    rows = _rows_of(mech, contacts)
    forces = foot_forces(mech, foot_forces_world)
    if check_loops and mech.closures:
        kin.check_closed(mech, q, v)
    model, data, nv, n_act = mech.model, mech.data, mech.nv, mech.n_act
    jac, gamma = constraint_rows(mech, q, v, contacts=contacts)  # joint Jacobians at q
    jacs = frame_jacobians(mech, data, rows)
    feet = _Feet.of(mech, data, forces)
    sel = np.zeros((nv, n_act))
    sel[mech.actuated_v, np.arange(n_act)] = 1.0
    tau = sel @ tau_act + feet.columns @ feet.flat
    if mech.passive:
        tau += mech.passive.force(q, v)
    u, s, vt = _range(jac)
    kkt = np.zeros((nv + len(s), nv + len(s)))
    kkt[:nv, :nv] = mass_matrix(mech, q)
    kkt[nv:, :nv] = s[:, None] * vt
    kkt[:nv, nv:] = -kkt[nv:, :nv].T
    h = pin.rnea(model, data, q, v, np.zeros(nv))
    sol = np.linalg.solve(kkt, np.concatenate([tau - h, -(u.T @ gamma)]))
    a, lam = sol[:nv], u @ sol[nv:]
    # ∂/∂(q, v) of F1 = RNEA(q, v, a) − τ_p − Sᵀτ_act − J_footᵀ F − Jᵀλ at fixed (a, λ)
    frames, all_jacs, wrenches = _all_wrenches(feet, rows, jacs, lam)
    rots = Rotations(data)  # at q: constraint_rows placed the joints
    f1q, f1v, _ = _tree_derivatives(mech, data, (q, v, a), frames, all_jacs, wrenches, rots)
    pin.computeForwardKinematicsDerivatives(model, data, q, v, a)
    cq, cv = acceleration_derivatives(mech, data, rows, jacs, rots)
    rhs = np.zeros((nv + len(s), 2 * nv + n_act + len(feet.flat)))
    rhs[:nv] = np.hstack([f1q, f1v, -sel, -feet.columns])
    rhs[nv:, : 2 * nv] = u.T @ np.hstack([cq, cv])
    d = -np.linalg.solve(kkt, rhs)
    da, dlam = d[:nv], u @ d[nv:]
    if len(s) < len(jac):  # redundant rows: the minimum-norm forces turn with the range of J
        pin.computeForwardKinematicsDerivatives(model, data, q, vt.T @ (sol[nv:] / s), 0 * v)
        turn = velocity_dq(mech, data, rows, jacs, rots)
        dlam[:, :nv] += turn - u @ (u.T @ turn)
    cols = [slice(0, nv), slice(nv, 2 * nv), slice(2 * nv, 2 * nv + n_act)]
    cols.append(slice(2 * nv + n_act, None))
    a_q, a_v, a_t, a_f = (da[:, c] for c in cols)
    l_q, l_v, l_t, l_f = (dlam[:, c] for c in cols)
    return ForwardDynamicsDerivatives(
        a=a,
        forces=lam,
        da_dq=a_q,
        da_dv=a_v,
        da_dtau=a_t,
        da_dfeet=a_f,
        dforces_dq=l_q,
        dforces_dv=l_v,
        dforces_dtau=l_t,
        dforces_dfeet=l_f,
    )


def _range(jac: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The thin SVD of ``J`` cut to its numerical rank (``rank_tolerance``)."""
    if not len(jac):
        return np.zeros((0, 0)), np.zeros(0), np.zeros((0, jac.shape[1]))
    u, s, vt = np.linalg.svd(jac, full_matrices=False)
    r = int(np.sum(s > rank_tolerance(jac)))
    return u[:, :r], s[:r], vt[:r]


def _check_model(mech: Mechanism, what: str) -> None:
    """Refuse mimic joints (Pinocchio 4.1's RNEA derivatives do): ``UnsupportedModel``."""
    if has_mimic(mech.model):
        raise UnsupportedModel(
            mech.name, what, "it has mimic joints, which Pinocchio 4.1's RNEA derivatives refuse"
        )
