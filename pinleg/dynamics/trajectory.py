"""Inverse dynamics along a sampled trajectory, batched.

The same mathematics as :func:`pinleg.dynamics.inverse_dynamics`, organised for many samples:

* the tree forces ``RNEA(q_k, v_k, a_k)`` for all samples in one call (``rneaInParallel`` on a
  ``ModelPool``, both cores);
* one fixed partition of the loop rows: the independent rows ``R`` of the dependent block
  ``J_dep`` are picked once (pivoted QR at the first sample), so each sample needs only the
  square solve ``J_R,depᵀ μ = τ_dep`` instead of an SVD; all solves are one batched
  ``numpy.linalg.solve``;
* ``τ_ind = τ_tree,ind − J_R,indᵀ μ``, of which the actuator entries are ``τ_act``.

With redundant constraints (four cables where two suffice) the loop reactions are statically
indeterminate: this form reports the reactions carried by the rows ``R`` (the single-sample
form, the minimum-norm ones). The actuator forces are the same either way.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import scipy.linalg

from pinleg import loops as _loops
from pinleg.dynamics._common import foot_ids, independent_columns
from pinleg.dynamics.motion import Motion
from pinleg.exceptions import InvalidInput, SingularConfiguration
from pinleg.mechanism import Mechanism

_POOLS: dict[int, tuple[Mechanism, pin.ModelPool, int]] = {}


@dataclass(frozen=True)
class TrajectoryInverseDynamics:
    """Inverse dynamics of every sample of a motion.

    Attributes:
        tau_act: Actuator forces/torques [N or N·m], shape ``(N, n_act)``.
        loop_forces: Reactions at the cut joints, world axes, stacked as the loop rows
            (rows outside the selected independent set are 0), shape ``(N, n_rows)`` [N].
        unbalanced: Generalized force on the free passive coordinates, shape ``(N, n_free)``.
        tau_tree: ``RNEA − Σ J_footᵀ F``, shape ``(N, nv)``.
    """

    tau_act: np.ndarray
    loop_forces: np.ndarray
    unbalanced: np.ndarray
    tau_tree: np.ndarray


def _pool(mech: Mechanism, threads: int) -> pin.ModelPool:
    """The mechanism's ModelPool (the cache holds the mechanism: an id can be reused)."""
    entry = _POOLS.get(id(mech))
    if entry is None or entry[0] is not mech or entry[2] != threads:
        entry = _POOLS[id(mech)] = (mech, pin.ModelPool(mech.model, threads), threads)
    return entry[1]


def independent_rows(jac_dep: np.ndarray) -> np.ndarray:
    """Rows of ``J_dep`` that form a well-conditioned square block (pivoted QR of ``J_depᵀ``).

    Raises:
        SingularConfiguration: ``J_dep`` has fewer independent rows than columns.
    """
    n = jac_dep.shape[1]
    _, r, piv = scipy.linalg.qr(jac_dep.T, pivoting=True, mode="economic")
    diag = np.abs(np.diag(r))
    if len(diag) < n or diag[n - 1] <= 1e-9 * max(diag[0], 1e-300):
        raise SingularConfiguration(
            "the loop Jacobian block of the dependent joints", float("inf"), 1e9
        )
    return np.sort(piv[:n])


def _support_signs(mech: Mechanism) -> np.ndarray:
    """Per loop, +1 on the dofs supporting only link1, −1 only link2, 0 elsewhere (L, nv)."""
    model = mech.model

    def dofs(joint: int) -> np.ndarray:
        mask = np.zeros(model.nv)
        for j in model.supports[joint]:
            if j:
                jm = model.joints[j]
                mask[jm.idx_v : jm.idx_v + jm.nv] = 1.0
        return mask

    return np.array([dofs(c.joint1) - dofs(c.joint2) for c in mech.closures])


def _batched_loop_jacobian(
    mech: Mechanism, joint_jac: np.ndarray, points: np.ndarray
) -> np.ndarray:
    """Loop Jacobians of many samples at once, shape ``(N, n_rows, nv)``.

    At a closed loop both closure points are the same point ``p``, so with the joints' world
    Jacobian ``J = (J_v; J_ω)`` (``data.J``), ``J_loop = s ⊙ (J_v − [p]× J_ω)`` where ``s`` is
    +1 on the joints that support only link1, −1 on those supporting only link2 (common
    ancestors cancel). Only point closures are batched; welds take the per-sample path.
    """
    if any(c.rows != 3 for c in mech.closures):
        raise NotImplementedError("batched loop Jacobian of weld closures")
    signs = _support_signs(mech)  # (L, nv)
    jv, jw = joint_jac[:, None, :3, :], joint_jac[:, None, 3:, :]  # (N, 1, 3, nv)
    p = points[:, :, :, None]  # (N, L, 3, 1)
    cross = np.stack(  # ω × p for every column
        [
            jw[:, :, 1] * p[:, :, 2] - jw[:, :, 2] * p[:, :, 1],
            jw[:, :, 2] * p[:, :, 0] - jw[:, :, 0] * p[:, :, 2],
            jw[:, :, 0] * p[:, :, 1] - jw[:, :, 1] * p[:, :, 0],
        ],
        axis=2,
    )
    jac = (jv + cross) * signs[None, :, None, :]
    return jac.reshape(len(joint_jac), -1, mech.nv)


def inverse_dynamics_trajectory(
    mech: Mechanism,
    motion: Motion,
    foot_forces_world: Mapping[str, np.ndarray] | None = None,
    threads: int = 2,
) -> TrajectoryInverseDynamics:
    """Actuator forces along a loop-consistent motion (see the module docstring).

    Args:
        mech: The mechanism.
        motion: The samples (``q (N, nq)``, ``v (N, nv)``, ``a (N, nv)``).
        foot_forces_world: ``{foot: F (N, 3)}`` ground forces on the feet, world axes [N].
        threads: Threads for the batched RNEA.

    Returns:
        The :class:`TrajectoryInverseDynamics`.
    """
    q, v, a = (np.asarray(x, dtype=float) for x in (motion.q, motion.v, motion.a))
    n = len(q)
    if q.shape != (n, mech.nq) or v.shape != (n, mech.nv) or a.shape != (n, mech.nv):
        raise InvalidInput("motion", f"shapes {q.shape}, {v.shape}, {a.shape}")
    if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v)) and np.all(np.isfinite(a))):
        raise InvalidInput("motion", "contains NaN or inf")
    model = mech.model
    tau_batch = pin.rneaInParallel(threads, _pool(mech, threads), q.T, v.T, a.T)
    tau = np.array(tau_batch).reshape(mech.nv, n).T.copy()

    forces = []
    for name, f in (foot_forces_world or {}).items():
        (fid,) = foot_ids(mech, [name])
        f = np.asarray(f, dtype=float)
        if f.shape != (n, 3):
            raise InvalidInput(f"force on {name!r}", f"expected shape ({n}, 3), got {f.shape}")
        forces.append((fid, f))

    dep, ind = mech.dependent_v, mech.independent_v
    rows_total = _loops.n_rows(mech.closures)
    data = model.createData()
    n_loop = len(mech.closures)
    joint_jac = np.empty((n, 6, model.nv))
    points = np.empty((n, n_loop, 3))
    ends = [(c.joint1, c.placement1.translation.copy()) for c in mech.closures]
    for k in range(n if (forces or mech.closures) else 0):
        pin.computeJointJacobians(model, data, q[k])
        joint_jac[k] = data.J
        for i, (joint, local) in enumerate(ends):
            points[k, i] = data.oMi[joint].act(local)
        if forces:
            pin.updateFramePlacements(model, data)
            for fid, f in forces:
                jf = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
                tau[k] -= jf.T @ f[k]
    if mech.closures:
        jac = _batched_loop_jacobian(mech, joint_jac, points)  # (n, rows, nv)
        rows = independent_rows(jac[0][:, dep])
        sel = jac[:, rows]
        jd, ji = sel[:, :, dep], sel[:, :, ind]

    t_ind = tau[:, ind].copy()
    lam = np.zeros((n, rows_total))
    if mech.closures and len(dep):
        mu = np.linalg.solve(np.transpose(jd, (0, 2, 1)), tau[:, dep, None])[..., 0]
        t_ind -= np.einsum("kri,kr->ki", ji, mu)
        lam[:, rows] = mu
    act, free = independent_columns(mech)
    return TrajectoryInverseDynamics(
        tau_act=t_ind[:, act], loop_forces=lam, unbalanced=t_ind[:, free], tau_tree=tau
    )
