"""Forward dynamics with loops and contacts.

Contact kinds a :class:`ForwardSolver` takes: a foot name (a bilateral point contact, no
slip: 3 rows), a :class:`SlidingFoot` (a foot on a frictionless floor: 1 row), a
:class:`RollingContact` (a wheel rolling without slipping on level ground: 3 rows) and
:class:`HeldActuators` (actuators held still by their servos: 1 row each).

``forward_dynamics`` calls Pinocchio's ``constraintDynamics`` with the loop constraint models
and one 3D point contact per active foot (proximal settings with ``mu > 0``, which makes the
redundant rows of planar loops harmless), or ABA for an open chain without contacts.
:func:`pinleg.dynamics.simulate` (``dynamics.simulation``) integrates it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import NamedTuple, TypeGuard

import numpy as np
import pinocchio as pin
import scipy.linalg
from numpy.typing import ArrayLike

from pinleg import kinematics as kin
from pinleg._api import keyword_only
from pinleg._cache import derived
from pinleg.dynamics._common import (
    check_state,
    foot_forces,
    foot_ids,
    generalized_foot_forces,
    mass_matrix,
)
from pinleg.exceptions import InvalidInput, NonFiniteResult, UnknownName
from pinleg.model import closures as _closures
from pinleg.model.mechanism import Mechanism
from pinleg.model.mimic import has_mimic
from pinleg.numerics.checks import as_vector
from pinleg.numerics.linalg import min_norm_reactions, solve_small

#: Proximal settings of constraintDynamics: absolute/relative accuracy, mu, max iterations.
#: With redundant rows (a planar loop closed by a 3D point) the multiplier's component along
#: the redundant direction never settles, so the stopping test never fires; the accelerations
#: are exact after two to five iterations (1e-13 relative to a KKT solve on every bundled
#: looped robot), so the iterations are capped at 10 instead of spending 200 on nothing.
PROX_ACCURACY = 1e-12
PROX_MU = 1e-8
PROX_MAX_ITER = 10


#: Natural frequency [1/s] of the Baumgarte term that holds a rolling wheel on the ground.
ROLLING_BAUMGARTE = 20.0

_SKEW_Z = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])  # [ẑ]×


@dataclass(frozen=True)
class RollingContact:
    """A wheel that rolls without slipping on the level ground ``z = ground``.

    The wheel's material point at the contact has zero velocity,
    ``v_centre + r ẑ × ω = 0`` (3 rows, world axes), for a wheel whose plane stays vertical
    (the contact point is ``r`` straight below the axle). Rolling is nonholonomic; its one
    holonomic row, the axle height ``z = ground + r``, is held by a Baumgarte term of
    natural frequency ``baumgarte`` so that integration does not let the wheel drift.

    A round foot that rolls (Remy et al.'s hopper, Eq. 2) is the same contact: name its centre's
    frame (a foot) instead of a joint.

    Attributes:
        wheel: Name of the wheel's joint (its origin is the axle centre), or of a frame at the
            centre of a round foot.
        radius: Wheel (foot) radius [m].
        ground: Height of the ground [m].
        baumgarte: Natural frequency of the height stabilization [1/s] (0: none).
    """

    wheel: str
    radius: float
    ground: float = 0.0
    baumgarte: float = ROLLING_BAUMGARTE


@dataclass(frozen=True)
class HeldActuators:
    """Actuators held still by their servos: ``q̇_act = 0`` for each (1 row each).

    Their reaction is the torque or force the servo supplies, reported with the
    constraint forces; their own entries of ``tau_act`` add to it.

    Attributes:
        actuators: Actuator names.
    """

    actuators: tuple[str, ...]

    def v_indices(self, mech: Mechanism) -> list[int]:
        """Their indices into ``v``."""
        return [int(mech.actuated_v[mech.actuator_index(a)]) for a in self.actuators]


@dataclass(frozen=True)
class HeldJoints:
    """One-dof joints held still: ``q̇_j = 0`` for each (1 row each), as at a hard stop.

    Attributes:
        joints: Joint names (revolute or prismatic, actuated or passive).
    """

    joints: tuple[str, ...]

    def v_indices(self, mech: Mechanism) -> list[int]:
        """Their indices into ``v``.

        Raises:
            UnknownName: A joint the model does not have.
            InvalidInput: A joint that is not one-dof.
        """
        names = list(mech.model.names)
        out = []
        for jn in self.joints:
            if jn not in names:
                raise UnknownName("joint", jn, names[1:], mech.name)
            joint = mech.model.joints[names.index(jn)]
            if joint.nv != 1:
                raise InvalidInput("HeldJoints", f"{jn!r} is not a one-dof joint")
            out.append(int(joint.idx_v))
        return out


@dataclass(frozen=True)
class SlidingFoot:
    """A foot on a frictionless floor: held along the floor's normal only (1 row).

    The floor pushes (or, the contact being bilateral, pulls) along ``normal`` and the foot
    slides freely in the floor's plane; its reaction is reported as a 3-vector along the
    normal, like a point contact's.

    Attributes:
        foot: Foot name.
        normal: The floor's unit normal, world axes (default up).
    """

    foot: str
    normal: tuple[float, float, float] = (0.0, 0.0, 1.0)

    def direction(self) -> np.ndarray:
        """The unit normal as an array.

        Raises:
            InvalidInput: A normal that is not a finite nonzero 3-vector.
        """
        n = as_vector(self.normal, 3, f"normal of the sliding foot {self.foot!r}")
        size = float(np.linalg.norm(n))
        if size == 0:
            raise InvalidInput(f"normal of the sliding foot {self.foot!r}", "is zero")
        return n / size


Contact = str | RollingContact | SlidingFoot | HeldActuators | HeldJoints
_HELD = (HeldActuators, HeldJoints)


@dataclass(frozen=True)
class ForwardDynamics:
    """Result of :func:`forward_dynamics`.

    Attributes:
        a: Joint accelerations, shape ``(nv,)`` [m/s², rad/s²].
        loop_forces: Force [N] (and torque [N·m] for welds) that link2 exerts on link1 at each
            cut joint, world axes, stacked as the loop rows, shape ``(n_rows,)``.
        contact_forces: Force the ground exerts on each foot and rolling wheel of the
            contacts, world axes [N], shape ``(n_contacts, 3)``, in the contacts' order.
        held_forces: Force or torque each held actuator's servo supplies [N or N·m], in the
            order of the :class:`HeldActuators` and :class:`HeldJoints` contacts (the
            generalized force on each held coordinate).
    """

    a: np.ndarray
    loop_forces: np.ndarray
    contact_forces: np.ndarray
    held_forces: np.ndarray = field(default_factory=lambda: np.zeros(0))


class ForwardSolve(NamedTuple):
    """One :meth:`ForwardSolver.solve`.

    Attributes:
        a: Joint accelerations, shape ``(nv,)``.
        held_forces: The generalized force on each held coordinate (``ForwardSolver.held_v``
            order) [N or N·m].
        multipliers: On the KKT path (rolling or sliding contacts, mimic joints, held rows
            the loops fix), its multipliers, one per constraint row (loops, then contacts);
            None on Pinocchio's path.
    """

    a: np.ndarray
    held_forces: np.ndarray
    multipliers: np.ndarray | None


class ForwardSolver:
    """Forward dynamics of one mechanism with one set of feet on the ground, prepared once.

    Holds Pinocchio's constraint models and datas (loops, then one 3D point contact per foot
    in ``contacts``) and the proximal settings, so a step costs one ``constraintDynamics``
    call and a few checks. Held actuators and joints (rows ``e_j``, which Pinocchio's
    constraint models do not express) add one call per held coordinate and a Schur
    complement on their rows: the accelerations are affine in ``τ``. Rolling and sliding
    contacts, and mimic joints, which ``constraintDynamics`` refuses, are solved with
    pinleg's KKT system instead (:func:`constraint_rows`).
    :func:`forward_solver` returns the cached solver of a mechanism and contact set;
    :func:`forward_dynamics` and :func:`pinleg.dynamics.simulate` use it.
    """

    @keyword_only
    def __init__(self, mech: Mechanism, *, contacts: Sequence[Contact] = ()):
        self.mech = mech
        self.contacts = tuple(contacts)
        _check_contacts(mech, self.contacts)
        feet = [c for c in self.contacts if isinstance(c, str)]
        self.contact_ids = foot_ids(mech, feet)
        self.mimic = has_mimic(mech.model)
        held = [c for c in self.contacts if isinstance(c, _HELD)]
        #: The held coordinates' indices into ``v`` (held actuators and joints, in order).
        self.held_v = [iv for c in held for iv in c.v_indices(mech)]
        # held coordinates go on Pinocchio's path too (a Schur complement on their rows);
        # rolling and sliding contacts, and mimic joints, on pinleg's KKT system
        self.kkt = self.mimic or len(feet) + len(held) < len(self.contacts)
        self.constrained = bool(mech.closures or self.contacts)
        self._rows = bool(mech.closures or feet)  # Pinocchio's constraint models
        self.models = pin.StdVec_RigidConstraintModel()
        for cm in mech.constraint_models:
            self.models.append(cm)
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
        if self._rows and not self.kkt:  # Pinocchio 4.1 refuses mimic joints here
            pin.initConstraintDynamics(mech.model, self.data, self.models, self.datas)
        self.prox = pin.ProximalSettings(PROX_ACCURACY, PROX_ACCURACY, PROX_MU, PROX_MAX_ITER)
        self._tau = np.zeros(mech.nv)
        self._no_held = np.zeros(0)
        #: The held coordinates' rows among the KKT system's (its multipliers are their forces).
        self._held_rows = _held_rows(mech, self.contacts)

    def accelerations(
        self,
        q: ArrayLike,
        v: ArrayLike,
        tau_act: ArrayLike,
        foot_forces_world: Mapping[str, ArrayLike] | None = None,
    ) -> np.ndarray:
        """Joint accelerations ``(nv,)`` under actuator forces ``tau_act (n_act,)``.

        ``solve(q, v, tau_act, foot_forces_world).a``: see :meth:`solve`.
        """
        return self.solve(q, v, tau_act, foot_forces_world).a

    def solve(
        self,
        q: ArrayLike,
        v: ArrayLike,
        tau_act: ArrayLike,
        foot_forces_world: Mapping[str, ArrayLike] | None = None,
    ) -> ForwardSolve:
        """Joint accelerations under actuator forces ``tau_act (n_act,)``, and what holds.

        The joints' passive elements (:attr:`Mechanism.passive
        <pinleg.model.mechanism.Mechanism.passive>`: springs, dampers, friction) add their
        force ``τ_p(q, v)``; the armature is in the mass matrix.

        Float64 vectors of the right lengths go straight to Pinocchio; their finiteness is
        checked on the result, which any NaN or inf in ``q``, ``v`` or ``tau_act`` reaches.
        Anything else is converted and checked first. ``foot_forces_world`` are external
        forces on feet ``{foot: F (3,)}`` [N], world axes, as
        :func:`~pinleg.dynamics.inverse_dynamics` takes them (the ground's force on the
        foot), so that forward dynamics inverts inverse dynamics with the same forces.

        Returns:
            The accelerations, the held coordinates' forces and (on the KKT path) the
            multipliers: a :class:`ForwardSolve` (nothing is left on the solver).

        Raises:
            InvalidInput: A wrong shape, NaN or inf in the inputs.
            NonFiniteResult: Finite inputs gave non-finite accelerations.
        """
        m = self.mech
        if _plain(q, m.nq) and _plain(v, m.nv) and _plain(tau_act, m.n_act):
            qq, vv, tt = q, v, tau_act
        else:
            qq, vv = check_state(m, q, v)
            tt = as_vector(tau_act, m.n_act, "tau_act")
        self._tau[m.actuated_v] = tt
        tau = self._tau
        if m.passive:
            tau = tau + m.passive.force(qq, vv)
        if foot_forces_world:
            external = foot_forces(m, foot_forces_world)
            tau = tau + generalized_foot_forces(m, self.data, qq, external)
        out = self._solve(qq, vv, tau)
        a = out.a
        if not math.isfinite(a.dot(a)):
            check_state(m, q, v)
            as_vector(tau_act, m.n_act, "tau_act")
            raise NonFiniteResult(
                f"the forward dynamics of {m.name}",
                f"accelerations {a}; the loop and contact Jacobians may have lost rank",
            )
        return out

    def _solve(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> ForwardSolve:
        if self.kkt:
            a, multipliers = _kkt_forward(self.mech, q, v, tau, self.contacts)
            return ForwardSolve(a, multipliers[self._held_rows], multipliers)
        a = self._free(q, v, tau)
        if not self.held_v:
            return ForwardSolve(a, self._no_held, None)
        # held rows e_j: the accelerations are affine in τ, a(τ + Σ e_j μ_j) = a(τ) + K μ with
        # K's columns a(τ + e_j) − a(τ); μ (the held coordinates' generalized forces) makes
        # their accelerations zero
        cols = np.empty((len(a), len(self.held_v)))
        for k, iv in enumerate(self.held_v):
            pushed = tau.copy()
            pushed[iv] += 1.0
            cols[:, k] = self._free(q, v, pushed) - a
        mu, cond = solve_small(cols[self.held_v], -a[self.held_v])
        if not cond <= HELD_COND_MAX:  # held rows the loops already fix (or nearly): the
            # KKT system's minimum-norm solution
            a, lam = _kkt_forward(self.mech, q, v, tau, self.contacts)
            return ForwardSolve(a, lam[self._held_rows], lam)
        return ForwardSolve(a + cols @ mu, mu, None)

    def _free(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Accelerations with the loops and feet (Pinocchio), not the held coordinates."""
        model = self.mech.model
        if not self._rows:
            return pin.aba(model, self.data, q, v, tau).copy()
        if self.contact_ids:
            pin.framesForwardKinematics(model, self.data, q)
            first = len(self.mech.constraint_models)
            for k, fid in enumerate(self.contact_ids):
                self.models[first + k].joint2_placement = self.data.oMf[fid]
        return pin.constraintDynamics(
            model, self.data, q, v, tau, self.models, self.datas, self.prox
        ).copy()


#: Condition number of the held coordinates' Schur block above which their rows are taken
#: as redundant with the loops, and pinleg's KKT system gives the minimum-norm held forces.
HELD_COND_MAX = 1e10


def _held_rows(mech: Mechanism, contacts: Sequence[Contact]) -> np.ndarray:
    """Indices of the held coordinates' rows among :func:`constraint_rows`' rows."""
    row, out = _closures.n_rows(mech.closures), list[int]()
    for c in contacts:
        if isinstance(c, _HELD):
            k = len(c.v_indices(mech))
            out.extend(range(row, row + k))
        else:
            k = 1 if isinstance(c, SlidingFoot) else 3
        row += k
    return np.array(out, int)


@keyword_only
def forward_solver(mech: Mechanism, *, contacts: Sequence[Contact] = ()) -> ForwardSolver:
    """The :class:`ForwardSolver` of a mechanism and contact set (kept with the mechanism).

    Raises:
        UnknownName: A contact is not one of the mechanism's feet.
    """
    key = as_contacts(contacts)
    return derived(mech, ("forward solver", key), lambda: ForwardSolver(mech, contacts=key))


_CONTACT_TYPES = (str, RollingContact, SlidingFoot, HeldActuators, HeldJoints)


def as_contacts(contacts: object) -> tuple[Contact, ...]:
    """``contacts`` as a tuple of contacts, refusing what is not a sequence of contacts.

    A dict of foot forces (what inverse dynamics takes after the state) would otherwise be
    read as the feet it names held on the ground, and a foot name as its letters.

    Raises:
        InvalidInput: A mapping, an array, a string, or an element that is not a contact.
    """
    if contacts is None:
        return ()
    if isinstance(contacts, Mapping | np.ndarray | str | bytes) or not isinstance(
        contacts, Sequence | tuple | list | set | frozenset
    ):
        got = (
            f"a dict with keys {list(contacts)}"
            if isinstance(contacts, Mapping)
            else f"{type(contacts).__name__} {contacts!r}"[:120]
        )
        hint = (
            " (foot forces go in foot_forces_world=, by keyword)"
            if isinstance(contacts, Mapping)
            else ""
        )
        raise InvalidInput(
            "contacts",
            "a sequence of contacts: foot names, RollingContact, "
            f"SlidingFoot, HeldActuators, HeldJoints; got {got}{hint}",
        )
    out = tuple(contacts)
    for c in out:
        if not isinstance(c, _CONTACT_TYPES):
            raise InvalidInput(
                "contacts",
                f"{c!r} is not a contact (a foot name, "
                "RollingContact, SlidingFoot, HeldActuators or "
                "HeldJoints)",
            )
    return out


@keyword_only
def forward_dynamics(
    mech: Mechanism,
    q: ArrayLike,
    v: ArrayLike,
    tau_act: ArrayLike,
    *,
    contacts: Sequence[Contact] = (),
    forces: bool = True,
    check_loops: bool = True,
    foot_forces_world: Mapping[str, ArrayLike] | None = None,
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
        contacts: Feet in contact with the ground (bilateral point contacts, no slip),
            rolling wheels (:class:`RollingContact`), held actuators (:class:`HeldActuators`).
        forces: Also compute the constraint forces (skip for speed in a simulation).
        check_loops: Refuse a state whose loops are open or whose velocity breaks them
            (:func:`pinleg.kinematics.check_closed`). A simulation step
            (:meth:`ForwardSolver.accelerations`) does not check: its projection keeps the
            loops closed.
        foot_forces_world: External forces on feet ``{foot: F (3,)}`` [N] or wrenches
            ``(6,)`` (force [N], torque [N·m]), world axes (the
            ground's force on a foot, as :func:`~pinleg.dynamics.inverse_dynamics` takes it):
            ``forward_dynamics(q, v, inverse_dynamics(q, v, a, F).tau_act,
            foot_forces_world=F).a == a``.

    Returns:
        The :class:`ForwardDynamics` (empty force arrays when ``forces`` is False).

    Raises:
        LoopNotClosed: ``q`` or ``v`` breaks the loops (see ``check_loops``).
    """
    solver = forward_solver(mech, contacts=contacts)
    if check_loops and mech.closures:
        qc, vc = check_state(mech, q, v)
        kin.check_closed(mech, qc, vc)
    a = solver.accelerations(q, v, tau_act, foot_forces_world)
    if not forces or not solver.constrained:
        return ForwardDynamics(
            a=a, loop_forces=_NO_ROWS, contact_forces=_NO_CONTACTS, held_forces=_NO_ROWS
        )
    q, v = check_state(mech, q, v)
    tau = np.zeros(mech.nv)
    tau[mech.actuated_v] = as_vector(tau_act, mech.n_act, "tau_act")
    if mech.passive:
        tau += mech.passive.force(q, v)
    if foot_forces_world:
        tau += generalized_foot_forces(mech, mech.data, q, foot_forces(mech, foot_forces_world))
    loop_forces, contact_forces, held = _reactions(mech, q, v, a, tau, solver.contacts)
    return ForwardDynamics(
        a=a, loop_forces=loop_forces, contact_forces=contact_forces, held_forces=held
    )


def _plain(x: ArrayLike, n: int) -> TypeGuard[np.ndarray]:
    """Whether ``x`` is already a float64 vector of length ``n`` (nothing to convert)."""
    return type(x) is np.ndarray and x.dtype.char == "d" and x.shape == (n,)


#: Shared read-only empty force arrays of results without constraint forces.
_NO_ROWS = np.zeros(0)
_NO_CONTACTS = np.zeros((0, 3))
_NO_ROWS.flags.writeable = False
_NO_CONTACTS.flags.writeable = False


def _check_contacts(mech: Mechanism, contacts: tuple[Contact, ...]) -> None:
    """Names in contacts must exist (raises ``UnknownName`` listing the valid ones)."""
    names = list(mech.model.names)
    for c in contacts:
        if (
            isinstance(c, RollingContact)
            and c.wheel not in names
            and not (mech.model.existFrame(c.wheel))
        ):
            frames = [f.name for f in mech.model.frames]
            raise UnknownName("wheel joint or frame", c.wheel, names[1:] + frames, mech.name)
        if isinstance(c, _HELD):
            c.v_indices(mech)
        if isinstance(c, SlidingFoot):
            foot_ids(mech, [c.foot])
            c.direction()


@keyword_only
def constraint_rows(
    mech: Mechanism, q: np.ndarray, v: np.ndarray, *, contacts: Sequence[Contact] = ()
) -> tuple[np.ndarray, np.ndarray]:
    """Stacked constraint Jacobian ``J`` and drift ``γ`` (``J a + γ = 0``): loops, then contacts.

    Rows: the loops (as :func:`pinleg.model.closures.jacobian`), then per contact in order
    3 rows for a foot or a rolling wheel, 1 for a sliding foot, 1 per held actuator; frame
    LOCAL_WORLD_ALIGNED.
    A rolling wheel's drift includes its Baumgarte height term.

    Returns:
        ``(J, γ)`` of shapes ``(rows, nv)`` and ``(rows,)``.
    """
    model, data = mech.model, mech.data
    jl = _closures.jacobian(model, data, mech.closures, q)
    gl = _closures.drift(model, data, mech.closures, q, v)
    if not contacts:
        return jl, gl
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
    lwa = pin.LOCAL_WORLD_ALIGNED
    rows, drift = [jl], [gl]  # rows: (k, nv) blocks; a sliding foot's is one row
    for c in contacts:
        if isinstance(c, str):
            (fid,) = foot_ids(mech, [c])
            rows.append(pin.getFrameJacobian(model, data, fid, lwa)[:3])
            drift.append(pin.getFrameClassicalAcceleration(model, data, fid, lwa).linear)
        elif isinstance(c, SlidingFoot):
            (fid,) = foot_ids(mech, [c.foot])
            n = c.direction()
            rows.append(n @ pin.getFrameJacobian(model, data, fid, lwa)[:3])
            drift.append(
                np.atleast_1d(n @ pin.getFrameClassicalAcceleration(model, data, fid, lwa).linear)
            )
        elif isinstance(c, RollingContact):
            jac, acc, centre = rolling_centre(model, data, c.wheel)
            rows.append(_no_slip(jac, c.radius))
            gamma = acc.linear + c.radius * _SKEW_Z @ acc.angular
            # z'' = -2 w z' - w^2 (z - z_ref) on the axle height, the one holonomic row
            height_error = centre[2] - c.ground - c.radius
            gamma[2] += 2 * c.baumgarte * (jac[2] @ v) + c.baumgarte**2 * height_error
            drift.append(gamma)
        else:
            idx = c.v_indices(mech)
            rows.append(np.eye(model.nv)[idx])
            drift.append(np.zeros(len(idx)))
    return np.vstack([np.atleast_2d(r) for r in rows]), np.concatenate(drift)


def _centre_jacobian(model: pin.Model, data: pin.Data, name: str) -> np.ndarray:
    """World-aligned Jacobian ``(6, nv)`` of a joint's or a frame's origin."""
    lwa = pin.LOCAL_WORLD_ALIGNED
    if model.existJointName(name):
        return pin.getJointJacobian(model, data, model.getJointId(name), lwa)
    return pin.getFrameJacobian(model, data, model.getFrameId(name), lwa)


def rolling_centre(
    model: pin.Model, data: pin.Data, name: str
) -> tuple[np.ndarray, pin.Motion, np.ndarray]:
    """A rolling wheel's (foot's) centre: Jacobian, classical acceleration, position.

    World-aligned, after ``computeJointJacobians``, ``updateFramePlacements`` and
    ``forwardKinematics(q, v, 0)``; ``name`` is a joint or a frame.
    """
    lwa = pin.LOCAL_WORLD_ALIGNED
    jac = _centre_jacobian(model, data, name)
    if model.existJointName(name):
        j = model.getJointId(name)
        return jac, pin.getClassicalAcceleration(model, data, j, lwa), data.oMi[j].translation
    fid = model.getFrameId(name)
    return jac, pin.getFrameClassicalAcceleration(model, data, fid, lwa), data.oMf[fid].translation


def rolling_rows(model: pin.Model, data: pin.Data, c: RollingContact) -> np.ndarray:
    """The no-slip rows ``J_c + r ẑ × J_ω`` of a rolling contact, ``(3, nv)``.

    After ``computeJointJacobians`` and ``updateFramePlacements``.
    """
    return _no_slip(_centre_jacobian(model, data, c.wheel), c.radius)


def _no_slip(jac: np.ndarray, radius: float) -> np.ndarray:
    """The contact point's velocity rows ``J_c + r ẑ × J_ω`` from the centre's ``(6, nv)``."""
    return jac[:3] + radius * _SKEW_Z @ jac[3:]


def _kkt_forward(
    mech: Mechanism, q: np.ndarray, v: np.ndarray, tau: np.ndarray, contacts: tuple[Contact, ...]
) -> tuple[np.ndarray, np.ndarray]:
    """``[[M, −Jᵀ], [J, 0]] (a, λ) = (τ − h, −γ)`` by least squares (minimum-norm ``λ``).

    Used where Pinocchio's constraintDynamics refuses the model (mimic joints) or the
    contacts (rolling wheels, held actuators or joints). The augmented system is solved
    directly (a Schur complement would square the conditioning of a near-singular loop), by
    LAPACK's complete orthogonal factorisation (``gelsy``: the minimum-norm solution, three
    times faster than the SVD-based ``gelsd`` here).

    Returns:
        ``(a, λ)``: accelerations ``(nv,)`` and the multipliers, one per constraint row
        (``Jᵀλ`` is the constraints' generalized force, as in :class:`ForwardDynamics`).
    """
    model, data = mech.model, mech.data
    m = mass_matrix(mech, q)
    h = pin.rnea(model, data, q, v, np.zeros(model.nv)).copy()
    jac, gamma = constraint_rows(mech, q, v, contacts=contacts)
    nc = len(jac)
    kkt = np.block([[m, -jac.T], [jac, np.zeros((nc, nc))]])
    rhs = np.concatenate([tau - h, -gamma])
    sol = scipy.linalg.lstsq(kkt, rhs, cond=1e-14, lapack_driver="gelsy", check_finite=False)[0]
    return sol[: model.nv], sol[model.nv :]


def _reactions(
    mech: Mechanism,
    q: np.ndarray,
    v: np.ndarray,
    a: np.ndarray,
    tau: np.ndarray,
    contacts: tuple[Contact, ...],
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact minimum-norm constraint forces from ``Jᵀλ = RNEA(q, v, a) − τ`` (world axes).

    Returns:
        ``(loop forces, contact forces (n, 3), held-actuator forces)``.
    """
    jac, _ = constraint_rows(mech, q, v, contacts=contacts)
    rhs = pin.rnea(mech.model, mech.data, q, v, a) - tau
    lam = min_norm_reactions(jac, rhs)
    row = _closures.n_rows(mech.closures)
    loops = lam[:row]
    points: list[np.ndarray] = []
    held: list[np.ndarray] = []
    for c in contacts:
        if isinstance(c, SlidingFoot):
            points.append(lam[row] * c.direction())
            row += 1
            continue
        n = len(c.v_indices(mech)) if isinstance(c, _HELD) else 3
        (held if isinstance(c, _HELD) else points).append(lam[row : row + n])
        row += n
    contact = np.reshape(np.concatenate(points), (-1, 3)) if points else _NO_CONTACTS
    return loops, contact, np.concatenate(held) if held else _NO_ROWS
