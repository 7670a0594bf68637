"""Exact first derivatives of the pieces a transcription needs, from Pinocchio's algorithms.

Every ``q``-derivative here is in the tangent space (``nv`` columns, Pinocchio's), taken at
the configuration given: for flat coordinates (``nq == nv``) that is the ordinary partial
derivative; a transcription of a model with quaternions or circle joints evaluates these at
normalized configurations and chains them with :class:`pinleg.optimize.manifold.Chart`.
Mimic joints (which Pinocchio 4.1's RNEA and kinematics derivatives refuse) are evaluated on
the model's :class:`~pinleg.model.mimic.Expansion` and reduced by its ``G``.

* :class:`Points`: pairs of points (a loop closure's two closure points, or a foot and a
  fixed world point) with the world position difference ``φ(q) = p₁ − p₂``, its Jacobian
  ``J = ∂φ/∂q`` (``LOCAL_WORLD_ALIGNED`` linear rows), ``∂(J x)/∂q``, ``∂(Jᵀ f)/∂q`` and the
  classical acceleration ``J a + J̇ v`` with its derivatives. Built on
  ``computeForwardKinematicsDerivatives`` and ``getFrame{Velocity,Acceleration}Derivatives``.
* :class:`RneaDerivatives`: ``rnea(q, v, a)`` with ``computeRNEADerivatives``, and the mass
  matrix product ``M(q) x`` with its ``q``-derivative.

``∂(Jᵀ f)/∂q`` uses that ``J`` is a derivative: ``∂J_{ki}/∂q_j = ∂(J e_i)_k/∂q_j``, so it
takes one velocity-derivative pass per coordinate. Every function is checked against central
differences in the tests (Pinocchio 4.1's constraint-dynamics derivatives are not used: their
``ddq_dq`` is wrong for fixed-base loops).
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from pinleg.dynamics import frame_rows as fr
from pinleg.exceptions import UnsupportedModel
from pinleg.model.mechanism import Mechanism
from pinleg.model.mimic import expansion, has_mimic

LWA = pin.LOCAL_WORLD_ALIGNED
#: From this many points on, the kinematics derivatives are computed in one batch (the
#: dynamics module's frame rows); below, point by point, which makes fewer numpy calls:
#: measured, point by point is 4× faster on one foot and 3× slower on hybrid_quadruped's
#: 52 points.
BATCHED = 8


def check_model(
    mech: Mechanism, feature: str = "the optimization layer", *, flat: bool = True
) -> None:
    """Raise :class:`UnsupportedModel` for ``nq ≠ nv`` or mimic joints (``flat``).

    ``flat=False`` (the collocation): both are transcribed (the Lie group's chart, the
    mimic expansion); nothing is refused here.
    """
    model = mech.model
    if not flat:
        return
    if model.nq != model.nv:
        raise UnsupportedModel(
            mech.name,
            feature,
            f"nq = {model.nq} ≠ nv = {model.nv} (a free-flyer, spherical "
            "or continuous joint); describe the base with prismatic and revolute joints",
        )
    if has_mimic(model):
        raise UnsupportedModel(mech.name, feature, "it has mimic joints")


def _skew(w: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


@dataclass(frozen=True)
class _Model:
    """The (expanded) model the frame-row helpers work on, and its ``nv``."""

    model: pin.Model
    nv: int


@dataclass(frozen=True)
class Point:
    """A point fixed in a joint frame (``joint == 0``: a point fixed in the world).

    ``roll``: the radius ``r`` of a round foot centred at the point that rolls without
    slipping on level ground about the world ``y`` axis (a planar model in x-z): its x row is
    then the contact point's, ``x − r φ_y`` with ``φ_y`` the frame's rotation about ``y``
    (velocity ``ẋ − r ω_y``, Remy et al.'s Eq. 2); the other rows stay the centre's.
    """

    joint: int
    placement: pin.SE3
    roll: float = 0.0


class Points:
    """World position differences of point pairs, ``φ = p₁ − p₂`` (3 rows each), and derivatives.

    Args:
        mech: The mechanism (flat coordinates, see :func:`check_model`).
        pairs: ``(point 1, point 2)`` per pair.
        rows: Rows of the stacked ``3 · len(pairs)`` to keep (drop the redundant rows of a
            planar loop); all by default.
    """

    def __init__(
        self,
        mech: Mechanism,
        pairs: Sequence[tuple[Point, Point]],
        rows: np.ndarray | None = None,
    ):
        self._exp = expansion(mech.model) if has_mimic(mech.model) else None
        self.model = mech.model if self._exp is None else self._exp.model
        self.data = self.model.createData()
        self.pairs = list(pairs)
        self.rows = np.arange(3 * len(self.pairs)) if rows is None else np.asarray(rows, int)
        self.nv = mech.model.nv
        self._nv = self.model.nv  # the expanded model's (mimic joints as joints)

    @property
    def size(self) -> int:
        """Number of rows kept."""
        return len(self.rows)

    def _points(self) -> list[Point]:
        return [p for pair in self.pairs for p in pair]

    # -- public: the mechanism's coordinates (reduced by G when it has mimic joints) -------
    def position(self, q: np.ndarray) -> np.ndarray:
        """``φ(q)``, shape ``(size,)`` [m]."""
        return self._position(self._q(q))

    def jacobian(self, q: np.ndarray) -> np.ndarray:
        """``J = ∂φ/∂q``, shape ``(size, nv)``."""
        return self._reduce(self._jacobian(self._q(q)))

    def d_jac_times(self, q: np.ndarray, x: np.ndarray) -> np.ndarray:
        """``∂(J(q) x)/∂q``, shape ``(size, nv)``."""
        return self._reduce(self._d_jac_times(self._q(q), self._v(x)))

    def d_jac_transpose_times(self, q: np.ndarray, f: np.ndarray) -> np.ndarray:
        """``∂(J(q)ᵀ f)/∂q`` for row weights ``f (size,)``, shape ``(nv, nv)``.

        ``Jᵀ f`` is the generalized force of world-fixed forces ``±f`` at the pairs' points
        (a rolling point's x row adds the torque ``−r f_x`` about world y): with
        ``rnea(q, 0, 0, fext) = g(q) − Σ J_locᵀ W_loc`` it is the gravity derivatives minus
        RNEA's with the forces as external forces (held in the joint frames), plus the
        world-fixed directions' term; two RNEA derivative passes whatever ``nv``, not one
        kinematics pass per coordinate.
        """
        out = self._d_jac_transpose_times(self._q(q), f)
        return out if self._exp is None else self._exp.g.T @ out @ self._exp.g

    def acceleration(
        self, q: np.ndarray, v: np.ndarray, a: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``φ̈ = J a + J̇ v`` and its derivatives ``(value, ∂/∂q, ∂/∂v, ∂/∂a = J)``.

        Per point, the classical acceleration ``R c`` with ``c = a_loc + ω_loc × v_loc`` in
        the point's local frame, differentiated from Pinocchio's ``LOCAL`` derivatives.
        """
        val, dq, dv, da = self._acceleration(self._q(q), self._v(v), self._v(a))
        return val, self._reduce(dq), self._reduce(dv), self._reduce(da)

    def _q(self, q: np.ndarray) -> np.ndarray:
        return q if self._exp is None else self._exp.q(q)

    def _v(self, v: np.ndarray) -> np.ndarray:
        return v if self._exp is None else self._exp.g @ v

    def _reduce(self, jac: np.ndarray) -> np.ndarray:
        return jac if self._exp is None else jac @ self._exp.g

    # -- on the (expanded) model ----------------------------------------------------------
    def _position(self, q: np.ndarray) -> np.ndarray:
        pin.forwardKinematics(self.model, self.data, q)
        out = np.empty(3 * len(self.pairs))
        for k, (a, b) in enumerate(self.pairs):
            out[3 * k : 3 * k + 3] = self._world(a) - self._world(b)
            for sign, p in ((1.0, a), (-1.0, b)):
                if p.roll:
                    rot = (self.data.oMi[p.joint] * p.placement).rotation
                    out[3 * k] -= sign * p.roll * np.arctan2(rot[0, 2], rot[2, 2])
        return out[self.rows]

    def _world(self, p: Point) -> np.ndarray:
        if p.joint == 0:
            return p.placement.translation.copy()
        return self.data.oMi[p.joint].act(p.placement.translation)

    def _jac(self, p: Point) -> np.ndarray:
        if p.joint == 0:
            return np.zeros((3, self._nv))
        jac = pin.getFrameJacobian(self.model, self.data, p.joint, p.placement, LWA)
        out = jac[:3].copy()
        if p.roll:
            out[0] -= p.roll * jac[4]  # the contact point: ẋ − r ω_y
        return out

    def _jacobian(self, q: np.ndarray) -> np.ndarray:
        if not self.pairs:  # a flight phase of a robot without loops
            return np.zeros((0, self._nv))
        pin.computeJointJacobians(self.model, self.data, q)
        out = np.vstack([self._jac(a) - self._jac(b) for a, b in self.pairs])
        return out[self.rows]

    @functools.cached_property
    def _frames(self) -> tuple[fr.FrameRows, _Model]:
        """The pairs' points as :mod:`pinleg.dynamics.derivatives`' frame rows (batched).

        Rows ``P · stack(X_frame)``: a pair's three rows are point 1's linear part minus
        point 2's; a rolling point's x row adds ``−r`` times its angular y part; a world
        point has no frame (its motion is zero). ``self.rows`` keeps the selected rows.
        """
        frames: list[fr.Frame] = []
        entries: list[tuple[int, int, float]] = []  # (row, column in the 6-stack, value)
        for k, pair in enumerate(self.pairs):
            for sign, p in zip((1.0, -1.0), pair, strict=True):
                if p.joint == 0:
                    continue
                i = len(frames)
                frames.append(fr.Frame(p.joint, p.placement))
                entries += [(3 * k + ax, 6 * i + ax, sign) for ax in range(3)]
                if p.roll:
                    entries.append((3 * k, 6 * i + 4, -sign * p.roll))
        combine = np.zeros((3 * len(self.pairs), 6 * len(frames)))
        for row, col, val in entries:
            combine[row, col] += val
        rows = fr.FrameRows(tuple(frames), combine[self.rows])
        return rows, _Model(self.model, self._nv)

    def _d_jac_times(self, q: np.ndarray, x: np.ndarray) -> np.ndarray:
        rows, model = self._frames
        if len(rows.frames) < BATCHED:
            return self._d_jac_times_each(q, x)
        if not rows.frames:
            return np.zeros((self.size, self._nv))
        pin.computeForwardKinematicsDerivatives(self.model, self.data, q, x, np.zeros(self._nv))
        pin.computeJointJacobians(self.model, self.data, q)
        jacs = fr.frame_jacobians(model, self.data, rows)
        return fr.velocity_dq(model, self.data, rows, jacs)

    def _d_jac_transpose_times(self, q: np.ndarray, f: np.ndarray) -> np.ndarray:
        rows, model = self._frames
        if not rows.frames:
            return np.zeros((self._nv, self._nv))
        pin.computeJointJacobians(self.model, self.data, q)  # places the joints at q
        jacs = fr.frame_jacobians(model, self.data, rows)
        wrenches = (rows.combine.T @ f).reshape(-1, 6)
        rots = fr.Rotations(self.data)
        fext = fr.external_forces(self.data, rows.frames, wrenches, self.model.njoints, rots)
        grav = pin.computeGeneralizedGravityDerivatives(self.model, self.data, q).copy()
        z = np.zeros(self._nv)
        dq = pin.computeRNEADerivatives(self.model, self.data, q, z, z, fext)[0]
        return grav - dq + fr.rotation_term(jacs, wrenches)

    def _acceleration(
        self, q: np.ndarray, v: np.ndarray, a: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        rows, model = self._frames
        if len(rows.frames) < BATCHED:
            return self._acceleration_each(q, v, a)
        pin.computeForwardKinematicsDerivatives(self.model, self.data, q, v, a)
        pin.computeJointJacobians(self.model, self.data, q)
        jacs = fr.frame_jacobians(model, self.data, rows)
        rots = fr.Rotations(self.data)
        rot, ((vlin, vang), (alin, aang)) = fr.local_motions(self.data, rows, "v", "a", rots=rots)
        classical = np.concatenate(  # per frame: R (a + ω × v) and R α, world axes
            [
                np.einsum("kab,kb->ka", rot, alin + np.cross(vang, vlin)),
                np.einsum("kab,kb->ka", rot, aang),
            ],
            axis=1,
        )
        dq, dv = fr.acceleration_derivatives(model, self.data, rows, jacs, rots)
        da = rows.combine @ jacs.reshape(-1, self._nv)
        return rows.combine @ classical.ravel(), dq, dv, da

    # -- one point at a time: fewer numpy calls on a few points --------------------------
    def _dvel_dq(self, p: Point) -> np.ndarray:
        """``∂(J_p x)/∂q`` after ``computeForwardKinematicsDerivatives(q, x, ·)``.

        Pinocchio's ``LOCAL`` velocity derivatives are true partial derivatives; its
        ``LOCAL_WORLD_ALIGNED`` ones are not (they differ by a rotation term). So
        ``v_lwa = R v_loc`` is differentiated here: ``R ∂v_loc/∂q − [v_lwa]× J_ω``.
        """
        if p.joint == 0:
            return np.zeros((3, self._nv))
        model, data = self.model, self.data
        dq, _ = pin.getFrameVelocityDerivatives(model, data, p.joint, p.placement, pin.LOCAL)
        rot = (data.oMi[p.joint] * p.placement).rotation
        vel = p.placement.actInv(data.v[p.joint])
        j_ang = pin.getFrameJacobian(model, data, p.joint, p.placement, LWA)[3:]
        out = rot @ dq[:3] - _skew(rot @ vel.linear) @ j_ang
        if p.roll:  # ∂(ω_y)/∂q of the LOCAL_WORLD_ALIGNED angular velocity, likewise
            out[0] -= p.roll * (rot @ dq[3:] - _skew(rot @ vel.angular) @ j_ang)[1]
        return out

    def _d_jac_times_each(self, q: np.ndarray, x: np.ndarray) -> np.ndarray:
        z = np.zeros(self._nv)
        pin.computeForwardKinematicsDerivatives(self.model, self.data, q, x, z)
        pin.computeJointJacobians(self.model, self.data, q)
        out = np.vstack([self._dvel_dq(a) - self._dvel_dq(b) for a, b in self.pairs])
        return out[self.rows]

    def _acceleration_each(
        self, q: np.ndarray, v: np.ndarray, a: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        model, data = self.model, self.data
        pin.computeForwardKinematicsDerivatives(model, data, q, v, a)
        pin.computeJointJacobians(model, data, q)
        val = np.zeros((len(self.pairs), 3))
        dq = np.zeros((len(self.pairs), 3, self._nv))
        dv = np.zeros_like(dq)
        da = np.zeros_like(dq)
        loc = pin.LOCAL
        for k, pair in enumerate(self.pairs):
            for sign, p in zip((1.0, -1.0), pair, strict=True):
                if p.joint == 0:
                    continue
                vq, aq, av, aa = pin.getFrameAccelerationDerivatives(
                    model, data, p.joint, p.placement, loc
                )
                rot = (data.oMi[p.joint] * p.placement).rotation
                vel = p.placement.actInv(data.v[p.joint])
                acc = p.placement.actInv(data.a[p.joint])
                lin, ang = vel.linear, vel.angular
                c = acc.linear + np.cross(ang, lin)
                # c = a_lin + ω × v_lin: dc = da_lin + ω × dv_lin − v_lin × dω
                dc_q = aq[:3] + _skew(ang) @ vq[:3] - _skew(lin) @ vq[3:]
                dc_v = av[:3] + _skew(ang) @ aa[:3] - _skew(lin) @ aa[3:]  # ∂v_loc/∂v = J_loc
                j_ang = pin.getFrameJacobian(model, data, p.joint, p.placement, LWA)[3:]
                val[k] += sign * (rot @ c)
                dq[k] += sign * (rot @ dc_q - _skew(rot @ c) @ j_ang)
                dv[k] += sign * (rot @ dc_v)
                da[k] += sign * (rot @ aa[:3])
                if p.roll:  # − r ω̇_y, the world angular acceleration R α_loc
                    alpha = rot @ acc.angular
                    radius = sign * p.roll
                    val[k, 0] -= radius * alpha[1]
                    dq[k, 0] -= radius * (rot @ aq[3:] - _skew(alpha) @ j_ang)[1]
                    dv[k, 0] -= radius * (rot @ av[3:])[1]
                    da[k, 0] -= radius * (rot @ aa[3:])[1]
        r = self.rows
        return (
            val.ravel()[r],
            dq.reshape(-1, self._nv)[r],
            dv.reshape(-1, self._nv)[r],
            da.reshape(-1, self._nv)[r],
        )


def loop_points(mech: Mechanism) -> list[tuple[Point, Point]]:
    """The point pairs of the mechanism's loop closures.

    Raises:
        UnsupportedModel: A weld (``fixed``) closure: its rotation rows are not transcribed yet.
    """
    pairs = []
    for loop in mech.closures:
        if loop.rows != 3:
            raise UnsupportedModel(
                mech.name, "the optimization layer", f"loop {loop.name!r} is a weld (6 rows)"
            )
        pairs.append(
            (
                Point(loop.joint1, pin.SE3(np.eye(3), loop.point1)),
                Point(loop.joint2, pin.SE3(np.eye(3), loop.point2)),
            )
        )
    return pairs


def foot_point(mech: Mechanism, foot: str) -> Point:
    """The foot frame's origin as a :class:`Point` of its parent joint."""
    frame = mech.model.frames[mech.model.getFrameId(foot)]
    return Point(int(frame.parentJoint), pin.SE3(frame.placement))


class RneaDerivatives:
    """``rnea(q, v, a) − τ_p(q, v)`` and ``M(q) x`` with exact derivatives (tangent space).

    ``τ_p`` is the joints' springs, dampers and friction (:mod:`pinleg.model.passive`); the
    armature is in ``M``. A model with mimic joints (Cassie's rotors) is evaluated on its
    :class:`~pinleg.model.mimic.Expansion` and reduced: ``τ = Gᵀ τ_e(q_e, G v, G a)``,
    ``∂τ/∂q = Gᵀ ∂τ_e/∂q_e G``.
    """

    def __init__(self, mech: Mechanism):
        self._exp = expansion(mech.model) if has_mimic(mech.model) else None
        self.model = mech.model if self._exp is None else self._exp.model
        self.data = self.model.createData()
        self.nv = mech.model.nv
        self._zero = np.zeros(self.model.nv)
        self.passive = mech.passive if mech.passive else None
        self._lower = np.tril_indices(self.model.nv, -1)

    def _symmetric(self, m: np.ndarray) -> np.ndarray:
        """The symmetric matrix of Pinocchio's upper triangle (a copy).

        The same numbers as ``triu(m) + triu(m, 1).T`` in a fifth of the time: this runs
        once per node and Hessian column.
        """
        out = m.copy()
        out[self._lower] = m.T[self._lower]
        return out

    def _state(self, q: np.ndarray, *vs: np.ndarray) -> list[np.ndarray]:
        """The expanded model's ``q`` and velocities (the mechanism's without mimics)."""
        if self._exp is None:
            return [q, *vs]
        return [self._exp.q(q), *(self._exp.g @ x for x in vs)]

    def _force(self, tau: np.ndarray) -> np.ndarray:
        return tau if self._exp is None else self._exp.g.T @ tau

    def _square(self, m: np.ndarray) -> np.ndarray:
        return m if self._exp is None else self._exp.g.T @ m @ self._exp.g

    def __call__(
        self, q: np.ndarray, v: np.ndarray, a: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(τ, ∂τ/∂q, ∂τ/∂v, ∂τ/∂a = M)`` of ``τ = M(q) a + b(q, v) − τ_p(q, v)``."""
        qe, ve, ae = self._state(q, v, a)
        tau = self._force(pin.rnea(self.model, self.data, qe, ve, ae).copy())
        dq, dv, da = pin.computeRNEADerivatives(self.model, self.data, qe, ve, ae)
        da = self._square(self._symmetric(da))
        dq, dv = self._square(dq.copy()), self._square(dv.copy())
        if self.passive is not None:
            tau -= self.passive.force(q, v)
            pq, pv = self.passive.force_derivatives(q, v)
            dq -= pq
            dv -= pv
        return tau, dq, dv, da

    def bias(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """``b(q, v) − τ_p(q, v)``: the forces at ``a = 0`` [N or N·m], shape ``(nv,)``."""
        qe, ve = self._state(q, v)
        out = self._force(pin.rnea(self.model, self.data, qe, ve, self._zero).copy())
        if self.passive is not None:
            out -= self.passive.force(q, v)
        return out

    def mass(self, q: np.ndarray) -> np.ndarray:
        """``M(q)`` (CRBA, symmetrised), shape ``(nv, nv)`` [kg, kg·m, kg·m²]."""
        (qe,) = self._state(q)
        return self._square(self._symmetric(pin.crba(self.model, self.data, qe)))

    def mass_times(self, q: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(M(q) x, ∂(M(q) x)/∂q)``."""
        qe, xe = self._state(q, x)
        z = self._zero
        dq, _, m = pin.computeRNEADerivatives(self.model, self.data, qe, z, xe)
        m = self._symmetric(m)
        dg = pin.computeGeneralizedGravityDerivatives(self.model, self.data, qe)
        return self._force(m @ xe), self._square(dq - dg)


class ConstrainedDynamics:
    """Forward dynamics under loop closures and held feet, with exact first derivatives.

    ``a`` and the constraint forces ``μ`` (the rows of ``pts``, world axes) solve

        M a − J_cᵀ μ = Sᵀ τ − b(q, v),    J_c a = −J̇_c v,

    and their derivatives follow from the implicit function theorem on the residual
    ``F = (rnea(q, v, a) − Sᵀτ − J_cᵀμ, J_c a + J̇_c v)``: ``d(a, μ) = −K⁻¹ ∂F``, ``K`` the
    KKT matrix ``[[M, −J_cᵀ], [J_c, 0]]``. Only the inverse dynamics' and the kinematics'
    derivatives enter (no ``computeConstraintDynamicsDerivatives``).

    Args:
        mech: The mechanism (flat coordinates).
        pts: The held pairs (independent rows: ``K`` must be invertible).
        selection: ``Sᵀ``, shape ``(nv, n_act)``.
    """

    def __init__(self, mech: Mechanism, pts: Points, selection: np.ndarray):
        self.rnea = RneaDerivatives(mech)
        self.pts, self.sel = pts, selection
        self.nv, self.n_c = mech.nv, pts.size

    def __call__(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> tuple[np.ndarray, ...]:
        """``(a, μ, ∂(a, μ)/∂q, ∂(a, μ)/∂v, ∂(a, μ)/∂τ)``; derivatives stacked ``(nv + n_c, ·)``."""
        nv, n_c, pts = self.nv, self.n_c, self.pts
        m = self.rnea.mass(q)
        bias = self.rnea.bias(q, v)
        kkt = np.zeros((nv + n_c, nv + n_c))
        kkt[:nv, :nv] = m
        rhs = np.empty(nv + n_c)
        rhs[:nv] = self.sel @ tau - bias
        jac = np.zeros((0, nv))
        if n_c:
            jac = pts.jacobian(q)
            kkt[:nv, nv:] = -jac.T
            kkt[nv:, :nv] = jac
            rhs[nv:] = -pts.acceleration(q, v, np.zeros(nv))[0]
        # numpy's solve: scipy's lu_solve costs milliseconds on this small system; a NaN state
        # (an optimizer's trial step) gives NaN, which IPOPT answers by cutting its step
        sol = np.linalg.solve(kkt, rhs)
        a, mu = sol[:nv], sol[nv:]
        _, tq, tv, _ = self.rnea(q, v, a)
        f_q, f_v = np.zeros((nv + n_c, nv)), np.zeros((nv + n_c, nv))
        f_q[:nv], f_v[:nv] = tq, tv
        if n_c:
            _, cq, cv, _ = pts.acceleration(q, v, a)
            f_q[:nv] -= pts.d_jac_transpose_times(q, mu)
            f_q[nv:], f_v[nv:] = cq, cv
        f_tau = np.zeros((nv + n_c, self.sel.shape[1]))
        f_tau[:nv] = -self.sel
        d = -np.linalg.solve(kkt, np.hstack([f_q, f_v, f_tau]))
        return a, mu, d[:, :nv], d[:, nv : 2 * nv], d[:, 2 * nv :]
