"""Inverse dynamics along a sampled trajectory, batched.

The same mathematics as :func:`pinleg.dynamics.inverse_dynamics`, organised for many samples:

* the tree forces ``RNEA(q_k, v_k, a_k)`` for all samples in one call (``rneaInParallel`` on a
  ``ModelPool``, both cores);
* the loop and foot Jacobians of blocks of samples from :mod:`pinleg.kinematics.batch`
  (numpy over the samples, no Python loop per sample; Pinocchio per sample for models with
  joints the batch does not cover, such as Cassie's mimic gearboxes);
* one fixed partition of the loop rows: the independent rows ``R`` of the dependent block
  ``J_dep`` are picked once (pivoted QR at the first sample), so each sample needs only the
  square solve ``J_R,depᵀ μ = τ_dep`` instead of an SVD; the solves of a block are one batched
  ``numpy.linalg.solve``;
* the square system split into its independent blocks (:func:`loop_blocks`: loops that share
  no dependent joint, such as the legs of a quadruped, from the tree's structure), each
  gathered and solved on its own, so a robot of four legs costs four legs' solves, not one
  solve four times the size (a cube of it);
* ``τ_ind = τ_tree,ind − J_R,indᵀ μ``, of which the actuator entries are ``τ_act``;
* a sample whose solve amplifies its right-hand side by more than
  :data:`AMPLIFICATION_CHECK` (near a singular pose, or where the rows ``R`` of the first
  sample are a poor choice) is redone by the one-sample form, which returns its
  minimum-norm reactions or raises :class:`~pinleg.exceptions.SingularConfiguration`.

Where the first sample's dependent block is ill-conditioned (condition number above
:data:`PARTITION_COND_MAX`, as Cassie's knee-spring loop), a fixed partition would show its
choice of rows in the result: every sample is then solved as the one-sample form solves it,
from a (batched) SVD of all loop rows. The two forms agree to 1e-9 relative on every bundled
robot and Cassie (``tests/test_dynamics.py``).

With redundant constraints (four cables where two suffice) the loop reactions are statically
indeterminate: this form reports the reactions carried by the rows ``R`` (the single-sample
form, the minimum-norm ones). The actuator forces are the same either way.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from pinleg import kinematics as kin
from pinleg._cache import derived
from pinleg.dynamics._common import foot_ids
from pinleg.dynamics.inverse import inverse_dynamics
from pinleg.dynamics.motion import Motion
from pinleg.exceptions import InvalidInput, LoopNotClosed, SingularConfiguration
from pinleg.kinematics.batch import BatchKinematics
from pinleg.kinematics.loops import worst_loops
from pinleg.model import closures as _closures
from pinleg.model.mechanism import Mechanism
from pinleg.numerics.linalg import LOOP_COND_MAX, independent_rows


@dataclass(frozen=True)
class TrajectoryInverseDynamics:
    """Inverse dynamics of every sample of a motion.

    Attributes:
        tau_act: Actuator forces/torques [N or N·m], shape ``(N, n_act)``.
        loop_forces: Reactions at the cut joints, world axes, stacked as the loop rows
            (rows outside the selected independent set are 0), shape ``(N, n_rows)`` [N].
        unbalanced: Generalized force on the free passive coordinates, shape ``(N, n_free)``.
        tau_tree: ``RNEA − τ_p − Σ J_footᵀ F`` (``τ_p`` the passive joint elements), shape
            ``(N, nv)``.
    """

    tau_act: np.ndarray
    loop_forces: np.ndarray
    unbalanced: np.ndarray
    tau_tree: np.ndarray


def _pool(mech: Mechanism, threads: int) -> pin.ModelPool:
    """The mechanism's ModelPool for ``threads`` threads (kept with the mechanism)."""
    return derived(mech, ("rnea pool", threads), lambda: pin.ModelPool(mech.model, threads))


#: A sample whose loop reactions are this much larger than its dependent joints' forces
#: allow, ``‖μ‖ max|J_R,dep| / ‖τ_dep‖``, is near a singular pose (the amplification is at
#: most the block's condition number): the one-sample form redoes it.
AMPLIFICATION_CHECK = 1e6


#: Condition number of the first sample's dependent block above which the trajectory form
#: solves every sample as the one-sample form does (an SVD of all loop rows) instead of a
#: square solve on a fixed row partition: on an ill-conditioned block the partition's
#: choice of rows shows in the result (Cassie's knee-spring loop, cond 1e6-1e7, differed
#: from the one-sample form by 3e-7 relative).
PARTITION_COND_MAX = 1e4


def _svd_solve(jac_dep: np.ndarray, tau_dep: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``μ = U σ⁻¹ Vᵀ τ_dep`` per sample, from the SVD of ``J_dep (rows, n_dep, k)``.

    The one-sample form's rule (:func:`pinleg.numerics.linalg.velocity_basis_svd`), batched:
    ``J_depᵀ μ = τ_dep`` with ``μ`` in the range of ``J_dep``. Returns ``μ (k, rows)`` and
    which samples exceed :data:`LOOP_COND_MAX` (the one-sample form decides those).
    """
    jd = np.transpose(jac_dep, (2, 0, 1))  # (k, rows, n_dep)
    u, s, vt = np.linalg.svd(jd, full_matrices=False)
    bad = ~(s[:, -1] > s[:, 0] / LOOP_COND_MAX)
    safe = np.where(s > 0, s, 1.0)
    mu = np.einsum("kmr,kr->km", u, np.einsum("krn,kn->kr", vt, tau_dep) / safe)
    return mu, bad


def loop_blocks(mech: Mechanism, rows: np.ndarray) -> list[tuple[np.ndarray, np.ndarray,
                                                                   np.ndarray]]:
    """The independent blocks of the square system ``J_R,depᵀ μ = τ_dep``.

    :attr:`Mechanism.loop_blocks` restricted to the selected rows ``R``. Each block is
    ``(rows, dep, ind)``: positions into ``rows``, into ``mech.dependent_v`` and into
    ``mech.independent_v``. Returns one block with everything when a block would not be
    square.
    """
    where = {int(r): i for i, r in enumerate(rows)}
    blocks = []
    for b in mech.loop_blocks:
        mine = np.array(sorted(where[int(r)] for r in b.rows if int(r) in where), int)
        blocks.append((mine, b.dependent, b.independent))
    covered = sorted(i for blk in blocks for i in blk[0])
    if any(len(r) != len(d) for r, d, _ in blocks) or covered != list(range(len(rows))):
        return [(np.arange(len(rows)), np.arange(len(mech.dependent_v)),
                 np.arange(len(mech.independent_v)))]
    return blocks


def amplified(jdt: np.ndarray, mu: np.ndarray, tau_dep: np.ndarray) -> np.ndarray:
    """Which samples' solves ``J_R,depᵀ μ = τ_dep`` amplify beyond :data:`AMPLIFICATION_CHECK`.

    A cheap stand-in for a condition number per sample (which would cost more than the
    rest of the trajectory): ``‖μ‖ ≤ κ ‖τ_dep‖ / ‖J‖``, so a large ratio means a large ``κ``.
    ``jdt (k, n, n)``, ``mu`` and ``tau_dep`` ``(k, n)``.
    """
    scale = np.abs(jdt).max(axis=(1, 2))
    num = np.abs(mu).max(axis=1) * scale
    den = np.abs(tau_dep).max(axis=1)
    return ~(num <= AMPLIFICATION_CHECK * den) & (num > 0)


def inverse_dynamics_trajectory(
    mech: Mechanism,
    motion: Motion | tuple[ArrayLike, ArrayLike, ArrayLike],
    foot_forces_world: Mapping[str, np.ndarray] | None = None,
    threads: int = 1,
    check_loops: bool = True,
) -> TrajectoryInverseDynamics:
    """Actuator forces along a loop-consistent motion (see the module docstring).

    Args:
        mech: The mechanism.
        motion: The samples: a :class:`~pinleg.dynamics.motion.Motion`, or a tuple
            ``(q (N, nq), v (N, nv), a (N, nv))``.
        foot_forces_world: ``{foot: F (N, 3)}`` ground forces on the feet, world axes [N],
            or ``(N, 6)`` wrenches (force [N], torque [N·m] about the foot frame's origin).
        threads: Threads for the batched RNEA (Pinocchio's ``rneaInParallel``). One by
            default: on a loaded machine two threads were measured 6 to 28 times slower than
            one at 100 samples; ask for more on an idle machine with long trajectories (the
            results are the same).
        check_loops: Refuse samples whose loops are open or whose velocity breaks them (all
            samples are checked at once, as :func:`pinleg.kinematics.check_closed` checks
            one); False for a caller who knows.

    Returns:
        The :class:`TrajectoryInverseDynamics`.

    Raises:
        InvalidInput: ``motion`` is not a Motion-like ``(q, v, a)`` of consistent shapes.
        LoopNotClosed: A sample breaks the loops (the message names the sample).
    """
    parts: tuple[ArrayLike, ...]
    if isinstance(motion, Motion):
        parts = (motion.q, motion.v, motion.a)
    elif isinstance(motion, tuple | list) and len(motion) == 3:
        parts = tuple(motion)
    else:
        raise InvalidInput(
            "motion",
            "a Motion (dynamics.motion_from_actuators or motion_from_feet) or a tuple "
            f"(q (N, nq), v (N, nv), a (N, nv)), got {type(motion).__name__}",
        )
    if foot_forces_world is not None and not isinstance(foot_forces_world, Mapping):
        raise InvalidInput(
            "foot_forces_world", "a mapping {foot: forces (N, 3)}; pass the motion as one tuple"
        )
    q, v, a = (np.asarray(x, dtype=float) for x in parts)
    n = len(q)
    if q.shape != (n, mech.nq) or v.shape != (n, mech.nv) or a.shape != (n, mech.nv):
        raise InvalidInput("motion", f"shapes {q.shape}, {v.shape}, {a.shape}")
    if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v)) and np.all(np.isfinite(a))):
        raise InvalidInput("motion", "contains NaN or inf")
    # chunk by chunk, as the loops below: no transposed copy of the whole motion
    tau = np.empty((n, mech.nv))
    pool = _pool(mech, threads)
    for lo in range(0, n, _Chunks.SIZE):
        sl = slice(lo, min(n, lo + _Chunks.SIZE))
        tau[sl] = np.asarray(
            pin.rneaInParallel(threads, pool, q[sl].T, v[sl].T, a[sl].T)
        ).reshape(mech.nv, -1).T
        if mech.passive:
            tau[sl] -= mech.passive.force(q[sl], v[sl])
    forces = []
    for name, f in (foot_forces_world or {}).items():
        (fid,) = foot_ids(mech, [name])
        f = np.asarray(f, dtype=float)
        if f.shape not in ((n, 3), (n, 6)):
            raise InvalidInput(
                f"force on {name!r}",
                f"expected shape ({n}, 3) (forces) or ({n}, 6) (wrenches), got {f.shape}",
            )
        forces.append((fid, f))

    dep, ind = mech.dependent_v, mech.independent_v
    lam = np.zeros((n, _closures.n_rows(mech.closures)))
    t_ind = tau[:, ind].copy()
    doubtful: list[int] = []
    if mech.closures or forces:
        rows = None
        blocks = None
        by_svd = False  # the dependent block too ill-conditioned for a fixed row partition
        chunks = _Chunks.of(mech)
        step = _Chunks.SIZE if chunks.batch is not None else n
        for lo in range(0, n, step):
            sl = slice(lo, min(n, lo + step))
            block_forces = [(fid, f[sl]) for fid, f in forces]
            # (rows, nv, k); tau −= J_fᵀF; how open each loop is, (n_loops, k)
            jac, open_by = chunks.jacobians(q[sl], block_forces, tau[sl])
            if check_loops and mech.closures:
                _check_samples(mech, open_by, jac, v[sl], lo)
            if rows is None and mech.closures and len(dep):
                s = np.linalg.svd(jac[:, dep, 0], compute_uv=False)
                by_svd = not s[-1] > s[0] / PARTITION_COND_MAX
                rows = np.arange(len(jac)) if by_svd else independent_rows(jac[:, dep, 0])
            t_ind[sl] = tau[sl][:, ind]
            if by_svd:
                mu, bad = _svd_solve(jac[:, dep], tau[sl][:, dep])
                t_ind[sl] -= np.einsum("rcn,nr->nc", jac[:, ind], mu)
                lam[sl] = mu
                doubtful.extend(lo + np.flatnonzero(bad))
            elif mech.closures and len(dep):
                assert rows is not None  # chosen at the first block
                if blocks is None:
                    blocks = loop_blocks(mech, rows)
                bad = np.zeros(sl.stop - sl.start, bool)
                for rb, db, ib in blocks:
                    r_b, d_b, i_b = rows[rb], dep[db], ind[ib]
                    jdt = np.ascontiguousarray(np.transpose(jac[np.ix_(r_b, d_b)], (2, 1, 0)))
                    tau_dep = tau[sl][:, d_b]
                    try:
                        mu = np.linalg.solve(jdt, tau_dep[..., None])[..., 0]
                    except np.linalg.LinAlgError:
                        raise SingularConfiguration(
                            "the loop Jacobian block of the dependent joints",
                            float("inf"),
                            LOOP_COND_MAX,
                        ) from None
                    # samples last in both operands: einsum then runs 3x faster
                    t_ind[sl, ib] -= np.einsum("rcn,rn->cn", jac[np.ix_(r_b, i_b)],
                                               np.ascontiguousarray(mu.T)).T
                    lam[sl, r_b] = mu
                    bad |= amplified(jdt, mu, tau_dep)
                doubtful.extend(lo + np.flatnonzero(bad))
    act, free = mech.actuator_columns, mech.free_columns
    for k in doubtful:  # near a singular pose: the one-sample form decides (and raises)
        one = inverse_dynamics(
            mech, q[k], v[k], a[k], {mech.model.frames[fid].name: f[k] for fid, f in forces}
        )
        t_ind[k, act], t_ind[k, free], lam[k] = one.tau_act, one.unbalanced, one.loop_forces
    return TrajectoryInverseDynamics(
        tau_act=t_ind[:, act], loop_forces=lam, unbalanced=t_ind[:, free], tau_tree=tau
    )


def _check_samples(
    mech: Mechanism, residuals: np.ndarray, jac: np.ndarray, v: np.ndarray, first: int
) -> None:
    """:func:`pinleg.kinematics.check_closed` for a block of samples at once.

    ``residuals`` is ``(n_loops, k)`` (how open each loop is), ``jac`` the loop Jacobians
    ``(rows, nv, k)``, ``v`` the velocities ``(k, nv)``; ``first`` the index of the block's
    first sample (for the message).
    """
    worst = residuals.max(axis=0)
    bad = np.flatnonzero(worst > kin.STATE_LOOP_TOL)
    if len(bad):
        k = int(bad[0])
        names = [c.name for c, r in zip(mech.closures, residuals[:, k], strict=True)
                 if r > kin.STATE_LOOP_TOL][:5]
        raise LoopNotClosed(
            float(worst[k]), kin.STATE_LOOP_TOL, names,
            f"at sample {first + k}: assemble the configurations first (motion_from_actuators)",
        )
    jv = np.abs(np.einsum("rvn,vn->nr", jac, np.ascontiguousarray(v.T)))  # (k, rows)
    tol = kin.STATE_VELOCITY_TOL * np.maximum(1.0, np.abs(v).max(axis=1))
    bad = np.flatnonzero(jv.max(axis=1) > tol)
    if len(bad):
        k = int(bad[0])
        raise LoopNotClosed(
            float(jv[k].max()), float(tol[k]), worst_loops(mech, jv[k], float(tol[k])),
            f"at sample {first + k}: build velocities as v = G v_ind (motion_from_actuators)",
            quantity="velocity",
        )


class _Chunks:
    """Loop and foot Jacobians of blocks of samples (batched, or Pinocchio per sample)."""

    #: Samples per block of the batched path: arrays of a block stay in the CPU caches
    #: (blocks of 1000-2000 run about twice as fast per sample as one block of 10 000).
    SIZE = 1024

    def __init__(self, mech: Mechanism):
        self.mech = mech
        self.batch = BatchKinematics.of(mech.model)
        self.data = mech.model.createData()

    @classmethod
    def of(cls, mech: Mechanism) -> _Chunks:
        """The mechanism's instance (kept with the mechanism)."""
        return derived(mech, "trajectory jacobians", lambda: cls(mech))

    def jacobians(
        self, q: np.ndarray, forces: list, tau: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Loop Jacobians ``(n_rows, nv, k)`` of ``k`` closed samples; ``tau −= J_footᵀ F``.

        Also returns how far each loop is open at each sample, ``(n_loops, k)`` [m or rad]
        (the Jacobians are exact only where that is zero). The batched path is
        :meth:`pinleg.kinematics.batch.BatchKinematics.closed_loop_jacobian`.
        """
        mech, bk = self.mech, self.batch
        if bk is None:
            return self._per_sample(q, forces, tau)
        st = bk.forward(q)
        out = bk.closed_loop_jacobian(st, mech.closures)
        open_by = bk.closure_residuals(st, mech.closures)
        for fid, f in forces:
            frame = mech.model.frames[fid]
            cols = np.flatnonzero(bk.support_mask(frame.parentJoint))
            p = bk.points(st, frame.parentJoint, frame.placement.translation)
            jf = bk.point_jacobian(st, frame.parentJoint, p, cols)  # (cols, 3, k)
            tau[:, cols] -= np.einsum("cin,in->nc", jf, f[:, :3].T)
            if f.shape[1] == 6:  # a torque about the foot: the angular rows, w per dof
                tau[:, cols] -= np.einsum("cin,in->nc", st.w[cols], f[:, 3:].T)
        return out, open_by

    def _per_sample(
        self, q: np.ndarray, forces: list, tau: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Pinocchio, one sample at a time (models with joints the batch does not cover)."""
        model, data, mech = self.mech.model, self.data, self.mech
        out = np.zeros((_closures.n_rows(mech.closures), mech.nv, len(q)))
        open_by = np.zeros((len(mech.closures), len(q)))
        for i, qk in enumerate(q):
            out[:, :, i] = _closures.jacobian(model, data, mech.closures, qk)
            r = _closures.residual(model, data, mech.closures)  # the placements just computed
            row = 0
            for c, loop in enumerate(mech.closures):
                open_by[c, i] = np.max(np.abs(r[row : row + loop.rows]))
                row += loop.rows
            if forces:
                pin.updateFramePlacements(model, data)
                for fid, f in forces:
                    jf = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
                    tau[i] -= jf[: f.shape[1]].T @ f[i]
        return out, open_by
