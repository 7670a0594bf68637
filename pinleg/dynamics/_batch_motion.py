"""Loop-consistent motions of many samples at once (internal; :mod:`pinleg.dynamics.motion`).

The one-sample path assembles every sample from the previous one (damped Gauss-Newton with
continuation, about 200-400 µs a sample). Here:

1. every ``STRIDE``-th sample (and the last) is assembled one at a time from the previous
   one, which follows the branch and raises the usual errors;
2. the samples between are started from the straight line between those solutions and
   solved together by Newton's method on the unknown coordinates ``U``, with the loop (and
   foot) rows ``R`` picked once (:func:`~pinleg.dynamics._common.independent_rows`) and
   the kinematics of :mod:`pinleg.kinematics.batch`;
3. velocities and accelerations of all samples follow from ``J_R,U v_U = ṗ_R − J_R,K v_K``
   and ``J_R,U a_U = p̈_R − J_R,K a_K − γ_R`` (``γ = J̇ v``, the rows' bias accelerations).

A sample whose Newton iterations do not converge, that leaves the branch of its neighbours,
a joint limit or a stroke, or whose rows are not all satisfied, is done again one at a time
from its predecessor, so it gets exactly the one-sample result or error; so is a sample
whose square block ``J_R,U`` is ill-conditioned (the one-sample checks then decide, and
raise :class:`~pinleg.exceptions.SingularConfiguration` at a singular pose).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from pinleg.kinematics.batch import BatchKinematics
from pinleg.model import closures as _closures
from pinleg.model.mechanism import FOOT_TOL, Mechanism
from pinleg.numerics.linalg import FOOT_COND_MAX, LOOP_COND_MAX, independent_rows
from pinleg.numerics.lsq import bounded_v

#: Fewer samples than this are done one at a time.
BATCH_MIN = 48
#: Samples between two assembled one at a time.
STRIDE = 32
#: Samples solved together (arrays of a block stay in the CPU caches).
BLOCK = 1024
#: Newton iterations of the batched assembly.
MAX_ITER = 20

OneSample = Callable[[int, np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]
Place = Callable[[int, np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Targets:
    """Foot trajectories of a batched motion: frame ids and ``p, ṗ, p̈`` each ``(N, 3)``."""

    frames: Sequence[int]
    p: Sequence[np.ndarray]
    pd: Sequence[np.ndarray]
    pdd: Sequence[np.ndarray]


def scalar_q_index(mech: Mechanism, cols: np.ndarray) -> np.ndarray | None:
    """``idx_q`` of velocity columns that belong to one-dof joints with ``nq = nv = 1``."""
    v_idx, q_idx, _ = bounded_v(mech.model)
    q_of = dict(zip(v_idx.tolist(), q_idx.tolist(), strict=True))
    if any(int(c) not in q_of for c in cols):
        return None
    return np.array([q_of[int(c)] for c in cols], dtype=int)


def solve(
    mech: Mechanism,
    q: np.ndarray,
    v: np.ndarray,
    a: np.ndarray,
    unknown: np.ndarray,
    feet: Targets,
    place: Place,
    one: OneSample,
) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """Fill the ``unknown`` velocity columns of ``q, v, a`` (each ``(N, ·)``), in place.

    ``q`` holds the known coordinates (and anything in the unknown ones); ``v, a`` the known
    rates. ``place(k, q_prev)`` assembles sample ``k`` alone, ``one(k, q_prev)`` is its whole
    one-sample solution ``(q, v, a)``. Returns ``None`` when the batch does not cover the
    model (the caller then goes one sample at a time).
    """
    n = len(q)
    bk = BatchKinematics.of(mech.model)
    uq = scalar_q_index(mech, unknown)
    if n < BATCH_MIN or bk is None or uq is None or any(c.rows != 3 for c in mech.closures):
        return None
    rows = _Rows(mech, bk, feet)
    known = np.setdiff1d(np.arange(mech.nv), unknown)

    # 1. anchors, one at a time; 2. the rest started on the line between them
    anchors = list(range(0, n, STRIDE)) + ([n - 1] if (n - 1) % STRIDE else [])
    prev = q[0]
    for k in anchors:
        q[k] = prev = place(k, prev)
    guess = q.copy()
    for k0, k1 in zip(anchors[:-1], anchors[1:], strict=True):
        s = (np.arange(k0 + 1, k1) - k0) / (k1 - k0)
        guess[k0 + 1 : k1, uq] = (1 - s[:, None]) * q[k0, uq] + s[:, None] * q[k1, uq]
    span = max(float(np.max(np.abs(np.diff(q[anchors][:, uq], axis=0)), initial=0.0)), 1e-3)
    q[:] = guess
    st = bk.forward(q[:1])
    r_sel = independent_rows(rows.residual_jacobian(st, unknown, slice(0, 1))[1][:, :, 0])
    threshold = FOOT_COND_MAX if len(feet.frames) else LOOP_COND_MAX
    ok = np.zeros(n, dtype=bool)
    for lo in range(0, n, BLOCK):
        sl = slice(lo, min(n, lo + BLOCK))
        ok[sl], block = _block(mech, bk, rows, q, v, a, unknown, known, uq, r_sel, sl, guess, span)
        ok[sl] &= well_conditioned(block, threshold)
    prev = q[0]
    for k in range(n):
        if not ok[k]:
            q[k], v[k], a[k] = one(k, prev)
        prev = q[k]
    return q, v, a


def _block(
    mech, bk, rows, q, v, a, unknown, known, uq, r_sel, sl, guess, span
) -> tuple[np.ndarray, np.ndarray]:
    """Newton, checks and rates of the samples ``sl``: which are good, and their ``J_R,U``."""
    qb = q[sl]
    ok = np.zeros(len(qb), dtype=bool)
    for _ in range(MAX_ITER):
        st = bk.forward(qb)
        res, jac = rows.residual_jacobian(st, unknown, sl)  # (m, k), (m, |U|, k)
        ok = np.all(np.abs(res) <= rows.tol[:, None], axis=0)
        if ok.all():
            break
        js = np.ascontiguousarray(np.transpose(jac[r_sel], (2, 0, 1)))
        try:
            step = np.linalg.solve(js, -res[r_sel].T[:, :, None])[..., 0]
        except np.linalg.LinAlgError:
            break
        step[ok] = 0.0
        qb[:, uq] += step
    # leaving the branch, a joint limit or a stroke: redone one at a time by the caller
    lower, upper = mech.model.lowerPositionLimit, mech.model.upperPositionLimit
    ok &= np.all(np.abs(qb[:, uq] - guess[sl, uq]) <= span, axis=1)
    ok &= np.all((qb >= lower - 1e-12) & (qb <= upper + 1e-12), axis=1)
    st = bk.forward(qb)
    jac = rows.jacobian(st)  # (m, nv, k) at closed loops
    v[sl] = _rates(jac, r_sel, unknown, known, rows.rates(sl, 1), v[sl])
    gamma = rows.bias(bk, st, np.where(np.isfinite(v[sl]), v[sl], 0.0))
    a[sl] = _rates(jac, r_sel, unknown, known, rows.rates(sl, 2) - gamma, a[sl])
    ok &= rows.consistent(jac, v[sl], rows.rates(sl, 1))
    ok &= rows.consistent(jac, a[sl], rows.rates(sl, 2), gamma)
    return ok, jac[r_sel][:, unknown]


def _rates(jac, r_sel, unknown, known, rhs, x) -> np.ndarray:
    """``x`` with its unknown columns from ``J_R,U x_U = rhs_R − J_R,K x_K`` (all samples)."""
    jr = jac[r_sel]
    b = rhs[r_sel] - np.einsum("rcn,nc->rn", jr[:, known], x[:, known])
    js = np.ascontiguousarray(np.transpose(jr[:, unknown], (2, 0, 1)))
    out = x.copy()
    try:
        out[:, unknown] = np.linalg.solve(js, b.T[:, :, None])[..., 0]
    except np.linalg.LinAlgError:
        out[:, unknown] = np.nan
    return out


def well_conditioned(jac: np.ndarray, threshold: float) -> np.ndarray:
    """Which samples' square blocks ``J_R,U`` (``(n, n, k)``) have ``κ₂ ≤ threshold``.

    The 2-norm condition number is at most ``n`` times the cheap 1-norm one, so only samples
    with ``κ₁ > threshold / n`` need their singular values. A sample that fails is redone on
    its own, where the one-sample checks decide (and raise ``SingularConfiguration`` at a
    singular pose).
    """
    js = np.ascontiguousarray(np.transpose(jac, (2, 0, 1)))  # (k, n, n)
    size = js.shape[1]
    ok = np.zeros(len(js), dtype=bool)
    finite = np.all(np.isfinite(js), axis=(1, 2))
    if not finite.any():
        return ok
    try:
        inv = np.linalg.inv(js[finite])
        k1 = np.abs(js[finite]).sum(axis=1).max(axis=1) * np.abs(inv).sum(axis=1).max(axis=1)
    except np.linalg.LinAlgError:
        k1 = np.full(int(finite.sum()), np.inf)
    sure = k1 <= threshold / size
    idx = np.flatnonzero(finite)
    ok[idx[sure]] = True
    doubt = idx[~sure]
    if len(doubt):
        sv = np.linalg.svd(js[doubt], compute_uv=False)
        ok[doubt] = sv[:, 0] <= threshold * sv[:, -1]
    return ok


class _Rows:
    """The constraint rows of a batched motion: loop points, then feet."""

    def __init__(self, mech: Mechanism, bk: BatchKinematics, feet: Targets):
        self.mech, self.bk, self.feet = mech, bk, feet
        model = mech.model
        self.foot_joints = [model.frames[f].parentJoint for f in feet.frames]
        self.foot_local = [model.frames[f].placement.translation.copy() for f in feet.frames]
        nl = _closures.n_rows(mech.closures)
        self.tol = np.concatenate(
            [np.full(nl, mech.assembly_tol), np.full(3 * len(feet.frames), FOOT_TOL)]
        )

    def _loop_points(self, st):
        for c in self.mech.closures:
            p1 = self.bk.points(st, c.joint1, c.point1)
            p2 = self.bk.points(st, c.joint2, c.point2)
            yield c, p1, p2

    def _foot_points(self, st):
        for j, local in zip(self.foot_joints, self.foot_local, strict=True):
            yield j, self.bk.points(st, j, local)

    def residual(self, st) -> np.ndarray:
        """The loop rows' residuals ``p1 − p2`` ``(m, N)`` [m] (no feet: ``Targets`` empty)."""
        return np.concatenate([p1 - p2 for _, p1, p2 in self._loop_points(st)])

    def residual_jacobian(self, st, unknown, sl: slice) -> tuple[np.ndarray, np.ndarray]:
        """Residuals ``(m, k)`` of the samples ``sl`` and their Jacobian ``(m, |U|, k)``.

        The Jacobian is in the unknown columns only.
        """
        bk, res, jac = self.bk, [], []
        for c, p1, p2 in self._loop_points(st):
            res.append(p1 - p2)
            j1 = bk.point_jacobian(st, c.joint1, p1, unknown)
            j2 = bk.point_jacobian(st, c.joint2, p2, unknown)
            jac.append(np.transpose(j1 - j2, (1, 0, 2)))
        for (j, p), target in zip(self._foot_points(st), self.feet.p, strict=True):
            res.append(p - target[sl].T)
            jac.append(np.transpose(bk.point_jacobian(st, j, p, unknown), (1, 0, 2)))
        return np.concatenate(res), np.concatenate(jac)

    def jacobian(self, st) -> np.ndarray:
        """All rows' Jacobian ``(m, nv, N)`` (closed loops: both points are one)."""
        out = [self.bk.closed_loop_jacobian(st, self.mech.closures)]
        for j, p in self._foot_points(st):
            out.append(np.transpose(self.bk.point_jacobian(st, j, p), (1, 0, 2)))
        return np.concatenate(out)

    def rates(self, sl: slice, order: int) -> np.ndarray:
        """The rows' prescribed rates ``(m, k)``: 0 on the loops, the feet's ``ṗ`` or ``p̈``."""
        n = sl.stop - sl.start
        parts = [np.zeros((_closures.n_rows(self.mech.closures), n))]
        parts += [t[sl].T for t in (self.feet.pd if order == 1 else self.feet.pdd)]
        return np.concatenate(parts)

    def bias(self, bk: BatchKinematics, st, v: np.ndarray) -> np.ndarray:
        """``γ = J̇ v`` of every row ``(m, N)``: classical accelerations at zero ``a``."""
        mo = bk.motion(st, v)
        out = []
        for c, p1, _ in self._loop_points(st):
            out.append(
                bk.classical_acceleration(mo, c.joint1, p1)
                - bk.classical_acceleration(mo, c.joint2, p1)
            )
        for j, p in self._foot_points(st):
            out.append(bk.classical_acceleration(mo, j, p))
        return np.concatenate(out)

    def consistent(self, jac, x, rates, gamma=None) -> np.ndarray:
        """Whether every row (the redundant ones too) holds, per sample."""
        lhs = np.einsum("rcn,nc->rn", jac, x) + (0 if gamma is None else gamma)
        scale = 1.0 + np.abs(x).max(axis=1)
        return np.all(np.abs(lhs - rates) <= 1e-8 * scale[None, :], axis=0)
