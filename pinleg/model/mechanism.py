"""The :class:`Mechanism`: a Pinocchio model plus its loops, actuators, feet and posture.

Every description format (xacro/URDF with ``<loop_joint>``, SDF, MJCF, example-robot-data)
produces the same :class:`Mechanism` through :func:`build_mechanism`, which also derives the
independent velocities and assembles the reference posture.

Layouts:
    * ``q`` and ``v`` are Pinocchio's (joint order of ``model.names``).
    * Actuator vectors (``q_act``, ``tau_act``) are ordered as ``mech.actuators``.
    * ``v_ind`` (the columns of the velocity basis ``G``) is ordered as ``mech.independent_v``.
"""

from __future__ import annotations

import dataclasses
import threading
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import NamedTuple

import numpy as np
import pinocchio as pin
import scipy.linalg
from numpy.typing import ArrayLike

from pinleg._api import keyword_only
from pinleg.exceptions import (
    DescriptionError,
    InvalidInput,
    ShortStroke,
    UnknownName,
    UnsupportedLoop,
)
from pinleg.model import closures as _closures
from pinleg.model.drives import Drive
from pinleg.model.passive import JointElements, PassiveElements
from pinleg.numerics.checks import as_vector
from pinleg.numerics.linalg import (
    LOOP_COND_WARN,
    RANK_RTOL,
    independent_rows,
    numerical_rank,
    velocity_basis_from,
)
from pinleg.types import ImplausibleInertia, check_choice

#: Tolerance [m] on the loop residual of an assembled configuration.
ASSEMBLY_TOL = 1e-12
#: Tolerance [m] on the distance of a foot to its target in foot-target assembly.
FOOT_TOL = 1e-10
#: Relative tolerance of the planarity check of a revolute closure: the closure frames' relative
#: angular velocity may leave the closure axis by this fraction of its size.
PLANAR_TOL = 1e-8


class LimitedJoint(NamedTuple):
    """A one-dof joint with finite position limits.

    Attributes:
        name: Joint name.
        iq: Its index in ``q``.
        iv: Its index in ``v``.
        lower: Lower limit [rad or m].
        upper: Upper limit [rad or m].
    """

    name: str
    iq: int
    iv: int
    lower: float
    upper: float


@dataclass(frozen=True, eq=False)
class Mechanism:
    """A legged robot or leg whose kinematic loops are closed by constraints.

    Attributes:
        name: Robot name.
        source: File or registry entry the robot came from.
        model: Pinocchio model of the spanning tree.
        closures: The loop closures (cut joints), as :class:`~pinleg.model.closures.LoopClosure`.
        constraint_models: The same closures as Pinocchio constraint models (``LOCAL``),
            ready for ``initConstraintDynamics``/``constraintDynamics``.
        actuators: Actuator names; actuator vectors are ordered like this.
        actuator_joints: Joint name of each actuator (one-dof revolute or prismatic joints).
        actuated_q: Index of each actuator coordinate in ``q``, shape ``(n_act,)``.
        actuated_v: Index of each actuator coordinate in ``v``, shape ``(n_act,)``.
        independent_v: Indices into ``v`` of the independent velocities ``v_ind`` (actuators
            plus passive coordinates no loop determines: a floating base, an unactuated stance
            angle), sorted.
        feet: Names of the foot (contact) frames.
        foot_actuators: For each foot, the indices (into ``actuators``) of the actuators that
            move it.
        q0: Reference posture, assembled, shape ``(nq,)``.
        assembly_tol: Loop-residual tolerance [m] of this mechanism's assembly (default
            :data:`ASSEMBLY_TOL`; looser only for a description with a near-singular loop).
        cond_warn: Condition number of the loop Jacobian's dependent block above which
            results warn :class:`~pinleg.exceptions.NearSingular` (default
            :data:`~pinleg.numerics.linalg.LOOP_COND_WARN`; higher only for a description
            whose loop is near-degenerate everywhere by design, as Cassie's).
        visual_model: Visual geometry for the viewer when the format carries it outside a
            URDF (SDF meshes, example-robot-data); None for URDF robots, whose visuals the
            viewer reads from the file.
        drives: The actuators' drive models by actuator name (series elastic springs, DC
            motors; :class:`~pinleg.model.drives.Drive`), for those the description gives.
        passive: The joints' springs, dampers, friction and armature
            (:class:`~pinleg.model.passive.PassiveElements`; empty when the description
            gives none). Every dynamics function honours them.
        keyframes: Named postures the description gives (MJCF ``<keyframe>``), as written
            (not projected onto the loops: :func:`pinleg.kinematics.assemble` does that).
        gears: Transmission ratio of each actuator whose description states one (MJCF
            ``<motor gear>``): its joint force is ``gear · u`` with ``u`` in the file's
            control units. pinleg's actuator forces are always the joint's.
    """

    name: str
    source: str
    model: pin.Model
    closures: tuple[_closures.LoopClosure, ...]
    constraint_models: pin.StdVec_RigidConstraintModel
    actuators: tuple[str, ...]
    actuator_joints: tuple[str, ...]
    actuated_q: np.ndarray
    actuated_v: np.ndarray
    independent_v: np.ndarray
    feet: tuple[str, ...]
    foot_actuators: dict[str, tuple[int, ...]]
    q0: np.ndarray
    assembly_tol: float = ASSEMBLY_TOL
    cond_warn: float = LOOP_COND_WARN
    visual_model: pin.GeometryModel | None = field(default=None, repr=False)
    drives: dict[str, Drive] = field(default_factory=dict)
    passive: PassiveElements = field(default=None)  # type: ignore[assignment]
    keyframes: dict[str, np.ndarray] = field(default_factory=dict, repr=False)
    gears: dict[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.passive is None:
            object.__setattr__(self, "passive", PassiveElements.of(self.model, {}, self.source))
        object.__setattr__(self, "_threads", threading.local())

    @property
    def data(self) -> pin.Data:
        """The calling thread's Pinocchio data of :attr:`model`: the work space calls write.

        Each thread gets its own (created on its first use), as it gets its own solvers
        (:func:`pinleg._cache.derived`): one mechanism can be used from several threads at
        once, and a call's results never depend on what another thread computes.
        """
        local = self._threads  # type: ignore[attr-defined]
        data = getattr(local, "data", None)
        if data is None:
            data = local.data = self.model.createData()
        return data

    @cached_property
    def nq(self) -> int:
        """Dimension of ``q``."""
        return int(self.model.nq)

    @cached_property
    def nv(self) -> int:
        """Dimension of ``v``."""
        return int(self.model.nv)

    @cached_property
    def n_act(self) -> int:
        """Number of actuators."""
        return len(self.actuators)

    @cached_property
    def dependent_v(self) -> np.ndarray:
        """Indices into ``v`` of the velocities that the loops determine (computed once)."""
        return np.setdiff1d(np.arange(self.nv), self.independent_v)

    @cached_property
    def dependent_blocks(self) -> tuple[tuple[np.ndarray, np.ndarray], ...] | None:
        """``(rows, dependent)`` of each loop block; None with a single block.

        For the block-wise SVD of ``J_dep`` (:func:`pinleg.numerics.linalg.dependent_svd`).
        """
        blocks = self.loop_blocks
        return tuple((b.rows, b.dependent) for b in blocks) if len(blocks) > 1 else None

    @cached_property
    def independent_loop_rows(self) -> np.ndarray:
        """Loop rows that determine the dependent velocities at ``q0`` (computed once).

        Pivoted QR of ``J_dep`` at the reference configuration
        (:func:`pinleg.numerics.linalg.independent_rows`): the square block ``J_R,dep`` that
        the fixed-row solves (the batched rollouts, a simulation sample's velocity) use.
        """
        if not (self.closures and len(self.dependent_v)):
            return np.zeros(0, int)
        jac = _closures.jacobian(self.model, self.model.createData(), self.closures, self.q0)
        return independent_rows(jac[:, self.dependent_v])

    @cached_property
    def loop_pattern(self) -> np.ndarray:
        """Which velocities each loop row can involve, boolean ``(n_rows, nv)`` (computed once).

        A closure's rows ``J₁ − J₂`` involve the joints that support exactly one of its two
        frames: a common ancestor moves both ends alike and cancels. The structure the
        block triangular solves (:class:`pinleg.numerics.blocks.TriangularBlocks`) exploit.
        """
        model = self.model
        out = np.zeros((_closures.n_rows(self.closures), self.nv), bool)
        row = 0
        for c in self.closures:
            for k in set(model.supports[c.joint1]) ^ set(model.supports[c.joint2]):
                jm = model.joints[k]
                out[row : row + c.rows, jm.idx_v : jm.idx_v + jm.nv] = True
            row += c.rows
        return out

    @cached_property
    def loop_blocks(self) -> tuple[LoopBlock, ...]:
        """The loop rows split into blocks that share no dependent velocity (computed once).

        A loop row can only involve the joints that support either of its closure frames
        (``model.supports``), whatever the configuration: dependent velocities linked through
        a common row form one block (connected components). The legs of a quadruped are four
        blocks; a single leg's loops are usually one. Solves with the dependent block
        ``J_dep`` (velocity basis, loop reactions) can run block by block.
        """
        return _loop_blocks(self.model, self.closures, self.dependent_v, self.independent_v)

    @cached_property
    def actuator_columns(self) -> np.ndarray:
        """Column of ``G`` (position in ``independent_v``) of each actuator, shape ``(n_act,)``.

        Read-only, computed once.
        """
        return _columns(self.independent_v, self.actuated_v)

    @cached_property
    def free_columns(self) -> np.ndarray:
        """Columns of ``G`` of the free passive coordinates (a floating base, a stance angle).

        These are the independent velocities that no actuator drives, in ``independent_v``
        order; read-only, computed once.
        """
        act = set(self.actuated_v.tolist())
        cols = np.array([k for k, v in enumerate(self.independent_v) if v not in act], int)
        cols.flags.writeable = False
        return cols

    @cached_property
    def limited_joints(self) -> tuple[LimitedJoint, ...]:
        """The one-dof joints with finite position limits, in joint order (computed once)."""
        model = self.model
        out = []
        for j in range(1, model.njoints):
            jm = model.joints[j]
            if jm.nq == 1 and jm.nv == 1:
                lo, hi = model.lowerPositionLimit[jm.idx_q], model.upperPositionLimit[jm.idx_q]
                if np.isfinite(lo) and np.isfinite(hi) and hi - lo < 1e9:
                    joint = LimitedJoint(model.names[j], jm.idx_q, jm.idx_v, float(lo), float(hi))
                    out.append(joint)
        return tuple(out)

    @property
    def actuator_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper limits of the actuator coordinates [m or rad]."""
        lo = np.asarray(self.model.lowerPositionLimit)[self.actuated_q]
        hi = np.asarray(self.model.upperPositionLimit)[self.actuated_q]
        return lo, hi

    @property
    def actuator_effort_limits(self) -> np.ndarray:
        """Force or torque limit of each actuator [N or N·m] (from the URDF ``<limit>``)."""
        return np.asarray(self.model.effortLimit)[self.actuated_v]

    def frame_id(self, name: str) -> int:
        """Frame id of a frame name.

        Raises:
            UnknownName: The model has no such frame (the message lists the frames).
        """
        if not self.model.existFrame(name):
            raise UnknownName("frame", name, [f.name for f in self.model.frames], self.name)
        return int(self.model.getFrameId(name))

    def with_passive(
        self,
        elements: Mapping[str, JointElements],
        replace: bool = False,
        friction_velocity: float | None = None,
    ) -> Mechanism:
        """The same mechanism with other passive joint elements (a design variant).

        Args:
            elements: :class:`~pinleg.model.passive.JointElements` by joint name; each
                replaces that joint's own (an empty ``JointElements()`` removes them).
            replace: Drop every element the description gave first.
            friction_velocity: ``v_s`` of the regularized friction [rad/s or m/s] (default:
                this mechanism's).

        Returns:
            A new mechanism on a copy of the model (its ``model.armature`` rewritten); this
            one is left as it is.

        Raises:
            UnknownName: A joint the model does not have.
            DescriptionError: An element a joint cannot carry.
        """
        joints = {} if replace else dict(self.passive.joints)
        joints.update(elements)
        model = self.model.copy()
        vs = self.passive.friction_velocity if friction_velocity is None else friction_velocity
        passive = PassiveElements.of(model, joints, self.source, vs)
        model.armature = passive.armature.copy()
        return dataclasses.replace(self, model=model, passive=passive)

    def with_gravity(self, gravity: ArrayLike) -> Mechanism:
        """The same mechanism under another gravity vector ``gravity`` [m/s²], world axes.

        For the statics of an external force alone (zero gravity), or for a leg whose hip
        frame accelerates by ``a`` (gravity ``g − a``). Returns a new mechanism on a copy of
        the model; this one is left as it is.

        Raises:
            InvalidInput: Not a finite 3-vector.
        """
        model = self.model.copy()
        model.gravity.linear = as_vector(gravity, 3, "gravity")
        return dataclasses.replace(self, model=model)

    @keyword_only
    def with_feet(
        self, points: Mapping[str, tuple[str, ArrayLike]], *, replace: bool = False
    ) -> Mechanism:
        """The same mechanism with contact points as feet (a line foot's toe and heel).

        Args:
            points: ``{name: (frame, xyz)}``: a new frame ``name`` at ``xyz`` [m] in the
                frame ``frame``'s axes (one of this mechanism's frames), held by its joint.
                A phase that holds two points of one foot holds a line contact (the
                rotation about the line stays free: the transcription drops the redundant
                row at :attr:`q0`, so give a ``q0`` with the line where the gait has it).
            replace: The new points are the only feet (default: added to :attr:`feet`).

        Returns:
            A new mechanism on a copy of the model; this one is left as it is. Which
            actuators move each foot (:attr:`foot_actuators`) is computed at :attr:`q0`.

        Raises:
            UnknownName: A ``frame`` the model does not have.
            InvalidInput: A ``name`` the model already has, an entry that is not
                ``(frame, xyz)``, or ``xyz`` not a finite 3-vector.
        """
        model = self.model.copy()
        for name, point in points.items():
            if not (isinstance(name, str) and isinstance(point, tuple | list) and len(point) == 2):
                raise InvalidInput(
                    "points", f"{name!r}: give (frame name, (x, y, z)), got {point!r}"
                )
            frame, xyz = point
            if model.existFrame(name):
                raise InvalidInput("points", f"{self.name} already has a frame {name!r}")
            parent = self.frame_id(frame)
            f = model.frames[parent]
            at = pin.SE3(np.eye(3), as_vector(xyz, 3, f"points[{name!r}]"))
            model.addFrame(
                pin.Frame(name, f.parentJoint, parent, f.placement * at, pin.FrameType.OP_FRAME),
                False,
            )
        feet = tuple(points) if replace else self.feet + tuple(points)
        data = model.createData()
        if self.closures:
            jac = _closures.jacobian(model, data, self.closures, self.q0)
            g = velocity_basis_from(jac, self.independent_v)
        else:
            g = np.eye(model.nv)[:, self.independent_v]
        foot_act = _foot_actuators(
            model, data, feet, self.q0, g, self.independent_v, self.actuated_v
        )
        return dataclasses.replace(self, model=model, feet=feet, foot_actuators=foot_act)

    def actuator_index(self, name: str) -> int:
        """Position of an actuator in ``actuators``.

        Raises:
            UnknownName: No actuator of that name.
        """
        if name not in self.actuators:
            raise UnknownName("actuator", name, self.actuators, self.name)
        return self.actuators.index(name)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Mechanism):
            return NotImplemented
        return (
            self.name == other.name
            and self.model == other.model
            and self.closures == other.closures
            and self.actuators == other.actuators
            and self.actuator_joints == other.actuator_joints
            and self.feet == other.feet
            and np.array_equal(self.independent_v, other.independent_v)
            and np.allclose(self.q0, other.q0, atol=1e-12)
            and dict(self.passive.joints) == dict(other.passive.joints)
        )

    __hash__ = None  # type: ignore[assignment]


def _columns(independent_v: np.ndarray, v_indices: Sequence[int] | np.ndarray) -> np.ndarray:
    """Positions in ``independent_v`` of the velocity indices ``v_indices`` (read-only)."""
    col_of = {int(v): k for k, v in enumerate(independent_v)}
    cols = np.array([col_of[int(v)] for v in v_indices], dtype=int)
    cols.flags.writeable = False
    return cols


def _actuator_indices(model: pin.Model, joints: Sequence[str], source: str) -> tuple[list, list]:
    names = list(model.names)
    aq, av = [], []
    for jn in joints:
        if jn not in names:
            raise UnknownName("joint", jn, names[1:], f"actuators of {source}")
        j = model.joints[model.getJointId(jn)]
        if j.nq != 1 or j.nv != 1:
            raise DescriptionError(
                source, f"actuated joint {jn!r} must be revolute or prismatic (nq = nv = 1)"
            )
        aq.append(j.idx_q)
        av.append(j.idx_v)
    return aq, av


#: Largest joint motion [rad or m] from the assembly guess to the assembled reference posture
#: that passes silently; beyond it the loader warns that it may have found another branch.
BRANCH_WARN = 0.1


def _warn_if_far(model: pin.Model, guess: np.ndarray, q: np.ndarray, source: str) -> None:
    """Warn, naming the joints that moved most, when assembly went far from the guess."""
    moved = np.abs(pin.difference(model, guess, q))
    if moved.max(initial=0.0) <= BRANCH_WARN:
        return
    by_joint = []
    for j in range(1, model.njoints):
        jm = model.joints[j]
        size = float(moved[jm.idx_v : jm.idx_v + jm.nv].max(initial=0.0))
        if size > BRANCH_WARN:
            by_joint.append((size, model.names[j]))
    worst = ", ".join(f"{n} by {s:.3g}" for s, n in sorted(by_joint, reverse=True)[:3])
    warnings.warn(
        f"{source}: the loops closed {moved.max():.3g} rad or m away from the assembly guess "
        f"({worst}): the reference posture may be on another branch than the file means. "
        "Give the intended posture with <pinleg:reference joint value> in the file or "
        "pinleg.load(path, reference={joint: value})",
        stacklevel=3,
    )


#: Steps from the reference posture to each declared end of an actuator's stroke, and
#: bisections of a failed step, by which loading checks that the loops close over the stroke.
LOAD_STROKE_STEPS, LOAD_STROKE_BISECTIONS = 8, 10


def _warn_if_stroke_short(
    model: pin.Model,
    data: pin.Data,
    closures: Sequence[_closures.LoopClosure],
    q: np.ndarray,
    aq: Sequence[int],
    av: Sequence[int],
    actuators: Sequence[str],
    on_loops: set[int],
    dependent: np.ndarray,
    source: str,
) -> None:
    """Warn for each actuator whose declared (finite) stroke the loops cannot follow.

    The stroke is followed from the reference posture; the warning names the reachable
    interval and, when one stops it, the passive joint's limit.
    """
    for name, iq, iv in zip(actuators, aq, av, strict=True):
        lo, hi = float(model.lowerPositionLimit[iq]), float(model.upperPositionLimit[iq])
        if iv not in on_loops or not (np.isfinite(lo) and np.isfinite(hi)) or hi <= lo:
            continue
        (a, b), ends = _closures.stroke_ends(
            model,
            data,
            closures,
            q,
            iq,
            dependent,
            ASSEMBLY_TOL,
            (lo, hi),
            LOAD_STROKE_STEPS,
            LOAD_STROKE_BISECTIONS,
        )
        slack = 1e-6 * (hi - lo)
        if a <= lo + slack and b >= hi - slack:
            continue
        stops: set[str] = set()
        for end, bound, qe in ((a, lo, ends[0]), (b, hi, ends[1])):
            if abs(end - bound) > slack:  # past the end without the passive limits?
                trial = qe.copy()
                trial[iq] = end + 0.5 * (bound - end)
                res = _closures.close(
                    model, data, closures, trial, dependent, ASSEMBLY_TOL, limits=False
                )
                if res.converged:
                    stops |= set(_passive_beyond_limits(model, res.q, dependent))
        cause = (
            f"a passive joint's limit stops it (beyond, {', '.join(sorted(stops))})"
            if stops
            else "beyond it the linkage cannot follow (check the limits or the link lengths)"
        )
        warnings.warn(
            f"{source}: actuator {name!r} is declared over [{lo:.6g}, {hi:.6g}] (m or rad) "
            f"but the loops close, from the reference posture, only over about "
            f"[{a:.6g}, {b:.6g}]: {cause}; pinleg.kinematics.reachable_stroke gives the "
            "interval exactly",
            ShortStroke,
            stacklevel=4,
        )


def _passive_beyond_limits(model: pin.Model, q: np.ndarray, dependent: np.ndarray) -> list[str]:
    """The one-dof dependent joints outside their finite position limits at ``q``, named."""
    out = []
    dep = set(np.asarray(dependent).tolist())
    for j in range(1, model.njoints):
        jm = model.joints[j]
        if jm.nq != 1 or jm.nv != 1 or jm.idx_v not in dep:
            continue
        lo, hi = model.lowerPositionLimit[jm.idx_q], model.upperPositionLimit[jm.idx_q]
        if q[jm.idx_q] < lo:
            out.append(f"{model.names[j]} would pass its lower limit {lo:.6g}")
        elif q[jm.idx_q] > hi:
            out.append(f"{model.names[j]} would pass its upper limit {hi:.6g}")
    return out


#: Relative tolerance of the inertia checks (PSD, triangle inequality) [1].
INERTIA_RTOL = 1e-9


def _links_of(model: pin.Model, joint: int) -> list[str]:
    return [f.name for f in model.frames if f.type == pin.FrameType.BODY and f.parentJoint == joint]


def _check_depth_first(model: pin.Model, source: str) -> None:
    """Refuse a tree whose joints are not in depth-first order.

    Pinocchio's CRBA and the factorisations of ``constraintDynamics`` take the dofs of a
    joint's subtree to be the ones that follow its own; in another order (breadth first,
    say) they return a wrong mass matrix without an error (pinleg's SDF reader once gave
    Cassie one 2.5 kg·m² off). Mimic joints, which have no dof of their own, are skipped.
    """
    for j in range(1, model.njoints):
        jm = model.joints[j]
        if not jm.nv:
            continue
        dofs = sorted(
            model.joints[k].idx_v + i for k in model.subtrees[j] for i in range(model.joints[k].nv)
        )
        if dofs != list(range(jm.idx_v, jm.idx_v + len(dofs))):
            raise DescriptionError(
                source,
                f"the joints are not in depth-first order: the subtree of "
                f"{model.names[j]!r} does not hold the dofs that follow it (Pinocchio's CRBA "
                "would return a wrong mass matrix); add each joint's children right after it",
            )


def _check_inertias(
    model: pin.Model, source: str, implausible: ImplausibleInertia = "raise"
) -> None:
    """Refuse physically impossible bodies, which would give finite but meaningless numbers.

    Each moving body (the inertia a joint carries, its fixed links merged) must have mass
    ``≥ 0`` and a rotational inertia about its centre of mass that is symmetric positive
    semi-definite with principal moments that satisfy the triangle inequality
    (``I1 + I2 ≥ I3``). A massless body is allowed (crosses, cables); whether the whole tree
    then has a positive definite mass matrix is checked where the dynamics need it.

    Raises:
        DescriptionError: Names the joint, its links and what is wrong.
    """
    for j in range(model.njoints):  # 0: the links fixed to the world (a fixed base's root)
        body = model.inertias[j]
        mass = float(body.mass)
        links = ", ".join(_links_of(model, j)) or "none"
        where = (
            f"the body moved by joint {model.names[j]!r} (links: {links})"
            if j
            else f"the links fixed to the world ({links})"
        )
        if not np.isfinite(mass) or mass < 0:
            raise DescriptionError(source, f"{where} has mass {mass} kg; a mass must be >= 0")
        inertia = np.asarray(body.inertia, dtype=float)
        scale = max(float(np.abs(inertia).max(initial=0.0)), 1e-300)
        asymmetric = np.abs(inertia - inertia.T).max() > INERTIA_RTOL * scale
        if not np.all(np.isfinite(inertia)) or asymmetric:
            raise DescriptionError(source, f"{where} has an invalid inertia {inertia.tolist()}")
        moments = np.linalg.eigvalsh(inertia)
        if moments[0] < -INERTIA_RTOL * scale:
            raise DescriptionError(
                source,
                f"{where} has an inertia that is not positive semi-definite (principal moments "
                f"{moments.round(12).tolist()} kg·m²)",
            )
        if moments[0] + moments[1] < moments[2] - INERTIA_RTOL * scale:
            message = (
                f"{where} has principal moments {moments.round(12).tolist()} kg·m² that break "
                "the triangle inequality I1 + I2 >= I3 (no rigid body has them)"
            )
            if implausible != "warn":
                raise DescriptionError(source, message)
            warnings.warn(f"{source}: {message}; kept as the file gives it", stacklevel=3)


#: Which frame keeps a name that several frames share (a body and its joint in a MuJoCo
#: file, say): bodies first, then sites and other operational frames, fixed joints, joints.
_NAME_PRIORITY = (
    pin.FrameType.BODY,
    pin.FrameType.OP_FRAME,
    pin.FrameType.SENSOR,
    pin.FrameType.FIXED_JOINT,
    pin.FrameType.JOINT,
)
#: The suffix the other frames of a shared name get, by frame type.
_NAME_SUFFIX = {
    pin.FrameType.OP_FRAME: "site",
    pin.FrameType.SENSOR: "sensor",
    pin.FrameType.FIXED_JOINT: "fixed_joint",
    pin.FrameType.JOINT: "joint",
}


def resolve_frame_names(model: pin.Model) -> dict[str, str]:
    """Give every frame its own name, in place; the renamed frames ``{new: old}``.

    MuJoCo names bodies, joints and sites separately, so ``<body name="left-foot">`` with
    ``<joint name="left-foot">`` is a valid file, and Pinocchio then has two frames called
    ``left-foot`` (``getFrameId`` and ``buildReducedModel`` refuse the name). The rule: of the
    frames sharing a name, a body keeps it (else a site, a fixed joint, a joint, in that
    order); each other one is renamed ``NAME__joint`` (``__site``, ``__fixed_joint``,
    ``__sensor``). Joint names (``model.names``) are not frames and are unchanged, so
    ``actuators=["left-foot"]`` still names the joint.
    """
    by_name: dict[str, list[int]] = {}
    for k, f in enumerate(model.frames):
        by_name.setdefault(f.name, []).append(k)
    taken = set(by_name)
    renamed = {}
    for name, ids in by_name.items():
        if len(ids) < 2:
            continue
        ranked = sorted(
            ids,
            key=lambda k: (
                _NAME_PRIORITY.index(model.frames[k].type)
                if model.frames[k].type in _NAME_PRIORITY
                else len(_NAME_PRIORITY)
            ),
        )
        for k in ranked[1:]:
            frame = model.frames[k]
            new = f"{name}__{_NAME_SUFFIX.get(frame.type, 'frame')}"
            n = 2
            while new in taken:
                new, n = f"{name}__{_NAME_SUFFIX.get(frame.type, 'frame')}{n}", n + 1
            frame.name = new
            taken.add(new)
            renamed[new] = name
    return renamed


def _spinning_rods(model: pin.Model, closures: Sequence[_closures.LoopClosure]) -> str:
    """A hint naming the rods with a ball joint at each end, whose idle spin is a dof."""
    rods = []
    for loop in closures:
        if loop.kind != "spherical":
            continue
        for joint in (loop.joint1, loop.joint2):
            if joint and "Spherical" in model.joints[joint].shortname():
                rods.append(f"{model.names[joint]!r} (closed by {loop.name!r})")
    if not rods:
        return ""
    return (
        f"the rod moved by {', '.join(rods)} has a ball joint at each end and spins freely "
        "about its own axis, a degree of freedom no actuator drives; make one end a "
        "universal joint (two revolutes) or the other end's closure a revolute one; "
    )


def _locked_loops(
    model: pin.Model, closures: Sequence[_closures.LoopClosure], jac: np.ndarray
) -> str:
    """A hint for loops that leave fewer degrees of freedom than the coordinates named.

    A point closure of a loop whose revolute axes are not all parallel is spatial: its three
    rows are independent, and a four-bar that moves in the plane locks (mobility
    6·3 − 5·4 < 0 in space). Names the spatial point closures.
    """
    spatial = []
    row = 0
    for loop in closures:
        rows = jac[row : row + loop.rows]
        row += loop.rows
        if loop.kind == "spherical" and numerical_rank(rows) == 3:
            spatial.append(loop.name)
    if not spatial:
        return "the loops fix more than the named coordinates allow; "
    return (
        f"the loops lock: {', '.join(repr(n) for n in spatial)} "
        f"{'is a spatial point closure' if len(spatial) == 1 else 'are spatial point closures'}"
        " (three independent rows: the revolute axes on the loop are not all parallel); "
        "a loop of revolute joints moves in space only with parallel axes, so make them "
        "parallel, or give the loop the ball or universal joints a spatial linkage needs; "
    )


def _check_revolute_closures(
    model: pin.Model, data: pin.Data, closures: Sequence[_closures.LoopClosure], g: np.ndarray
) -> None:
    """A revolute closure done by a 3D point constraint is exact only if the loop is planar."""
    for loop in closures:
        if loop.kind != "revolute":
            continue
        j1 = pin.getFrameJacobian(model, data, loop.joint1, loop.placement1, pin.WORLD)
        j2 = pin.getFrameJacobian(model, data, loop.joint2, loop.placement2, pin.WORLD)
        w = (j1[3:] - j2[3:]) @ g
        axis = (data.oMi[loop.joint1] * loop.placement1).rotation @ loop.axis
        off_axis = w - np.outer(axis, axis @ w)
        scale = max(1.0, np.max(np.abs(w), initial=0))
        if np.max(np.abs(off_axis), initial=0.0) > PLANAR_TOL * scale:
            raise UnsupportedLoop(
                loop.name,
                "revolute closure of a non-planar loop: the two closure frames also rotate "
                "about axes other than the closure axis; use a 'fixed' closure with an extra "
                "revolute body, or 'spherical' if that is what the joint is",
            )


def choose_free_coordinates(jac: np.ndarray, candidates: np.ndarray) -> np.ndarray:
    """The coordinates among ``candidates`` to make independent, the loops' dependent ones aside.

    The rule: a column-pivoted QR of the loop Jacobian's candidate columns ``J[:, candidates]``
    takes, one at a time, the column least dependent on those already taken; the first
    ``rank`` columns it takes are the dependent coordinates (the best-conditioned square
    system the loops can solve), and the candidates it leaves are returned. Coordinates
    outside ``candidates`` (actuators, joints on no loop, a caller's hint) are independent
    already.

    Args:
        jac: Loop Jacobian at a closed configuration, shape ``(rows, nv)``.
        candidates: Velocity indices that may be dependent or independent.

    Returns:
        The velocity indices to make independent, sorted.
    """
    cand = np.asarray(candidates, dtype=int)
    if not len(cand):
        return cand
    block = jac[:, cand]
    rank = numerical_rank(block)
    _, _, piv = scipy.linalg.qr(block, pivoting=True, mode="economic")
    return np.sort(cand[np.setdiff1d(np.arange(len(cand)), piv[:rank])])


def _foot_actuators(
    model: pin.Model,
    data: pin.Data,
    feet: Sequence[str],
    q: np.ndarray,
    g: np.ndarray,
    independent: Sequence[int] | np.ndarray,
    av: Sequence[int] | np.ndarray,
) -> dict[str, tuple[int, ...]]:
    """Which actuators move which foot: nonzero columns of ``J_foot G`` in the actuated ones."""
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    out: dict[str, tuple[int, ...]] = {}
    act_cols = _columns(np.array(independent), av)
    for foot in feet:
        jf = pin.getFrameJacobian(model, data, model.getFrameId(foot), pin.LOCAL_WORLD_ALIGNED)
        jg = jf[:3] @ g
        scale = max(1e-12, float(np.abs(jg).max(initial=0.0)))
        out[foot] = tuple(
            k for k in range(len(av)) if np.abs(jg[:, act_cols[k]]).max() > RANK_RTOL * scale
        )
    return out


@keyword_only
def build_mechanism(
    *,
    name: str,
    source: str,
    model: pin.Model,
    closures: Sequence[_closures.LoopClosure],
    actuators: Sequence[str],
    actuator_joints: Sequence[str],
    feet: Sequence[str],
    q_guess: np.ndarray | None = None,
    implausible_inertia: ImplausibleInertia = "raise",
    drives: Mapping[str, Drive] | None = None,
    passive: Mapping[str, JointElements] | None = None,
    free: Sequence[str] = (),
    choose_free: bool | None = None,
) -> Mechanism:
    """Validate a description and assemble its reference posture.

    Args:
        name: Robot name.
        source: Where it came from (for messages).
        model: Pinocchio model of the spanning tree.
        closures: Loop closures.
        actuators: Actuator names.
        actuator_joints: The joint each actuator drives.
        feet: Foot frame names.
        q_guess: Start of the reference-posture assembly (default ``pin.neutral``).
        implausible_inertia: ``"raise"`` (default) or ``"warn"``: what to do with principal
            moments that break the triangle inequality (a data error some published files
            have; a negative mass or a non-PSD inertia always raises).
        drives: Drive models by actuator name.
        passive: Passive joint elements by joint name; their armature is written into
            ``model.armature`` (the whole vector: a joint without an element gets 0).
        free: Joints whose coordinates are to be free passive ones (independent but not
            actuated), where the loops leave the choice: a hint for a passive mechanism.
        choose_free: Whether the degrees of freedom the actuators, the joints on no loop and
            ``free`` leave over are given free passive coordinates chosen from the loop
            Jacobian (:func:`choose_free_coordinates`); default: only for a description
            without actuators (a passive mechanism). Otherwise they are an error.

    Returns:
        The mechanism, with ``q0`` closed to :data:`ASSEMBLY_TOL`.

    Raises:
        DescriptionError: Inconsistent description (actuation that does not match the loops,
            a loop that does not close near the reference posture, ...).
        UnknownName: Unknown joint or frame names.
        UnsupportedLoop: A closure pinleg cannot model exactly.
    """
    closures = tuple(closures)
    drives = dict(drives or {})
    for act in drives:
        if act not in actuators:
            raise UnknownName("actuator", act, list(actuators), f"drives of {source}")
    _check_depth_first(model, source)
    resolve_frame_names(model)
    check_choice("implausible_inertia", implausible_inertia, ImplausibleInertia)
    _check_inertias(model, source, implausible_inertia)
    elements = PassiveElements.of(model, dict(passive or {}), source)
    model.armature = elements.armature.copy()
    data = model.createData()
    aq, av = _actuator_indices(model, actuator_joints, source)
    for foot in feet:
        if not model.existFrame(foot):
            raise UnknownName("frame", foot, [f.name for f in model.frames], f"feet of {source}")
    on_loops = set(_closures.loop_path_dofs(model, closures).tolist())
    hinted: set[int] = set()
    for jn in free:
        if not model.existJointName(jn):
            raise UnknownName("joint", jn, list(model.names)[1:], f"free coordinates of {source}")
        jm = model.joints[model.getJointId(jn)]
        hinted |= set(range(jm.idx_v, jm.idx_v + jm.nv))
    if hinted & set(av):
        raise DescriptionError(source, "a joint named free is also actuated")
    independent = sorted(set(av) | hinted | {d for d in range(model.nv) if d not in on_loops})
    if choose_free is None:
        choose_free = not actuators

    q = pin.neutral(model) if q_guess is None else np.array(q_guess, dtype=float)
    if closures:
        unknown = np.setdiff1d(np.arange(model.nv), independent)
        res = _closures.close(model, data, closures, q, unknown, ASSEMBLY_TOL, limits=False)
        if not res.converged:
            raise DescriptionError(
                source,
                f"the loops do not close near the reference posture (residual {res.norm:.3e} m)",
            )
        _warn_if_far(model, q, res.q, source)
        q = res.q
        jac = _closures.jacobian(model, data, closures, q)
        rank = numerical_rank(jac)
        dof = model.nv - rank
        if dof > len(independent) and choose_free:
            cand = np.setdiff1d(np.arange(model.nv), independent)
            short = rank - numerical_rank(jac[:, cand])
            if short > 0:  # choose_free would count the held coordinates' rows as free
                held = [
                    model.names[j]
                    for j in range(1, model.njoints)
                    if set(range(model.joints[j].idx_v, model.joints[j].idx_v + model.joints[j].nv))
                    & set(av)
                ]
                raise DescriptionError(
                    source,
                    f"with the actuated (and free=) coordinates held, the other coordinates "
                    f"close only {rank - short} of the loops' {rank} independent rows: the "
                    f"actuators ({', '.join(held)}) are not independent at the reference "
                    "posture (a singular posture of the loops, or more actuators than the "
                    "loops leave free); give the intended posture (reference={joint: value}, "
                    "or an MJCF <keyframe name='home'>) or name fewer actuators",
                )
            extra = choose_free_coordinates(jac, cand)
            independent = sorted(set(independent) | set(extra.tolist()))
        if dof != len(independent):
            raise DescriptionError(
                source,
                f"the loops leave {dof} degrees of freedom but {len(independent)} coordinates are "
                f"independent ({len(av)} actuated, {len(independent) - len(av)} free passive): "
                + (
                    _spinning_rods(model, closures)
                    if dof > len(independent)
                    else _locked_loops(model, closures, jac)
                )
                + "check the transmissions and loop joints"
                + (
                    ", or name the actuated joints (pinleg.load(path, actuators=[...])) or "
                    "free passive ones (free=[...]), or let pinleg choose them "
                    "(choose_free=True)"
                    if dof > len(independent)
                    else ""
                ),
            )
        g = velocity_basis_from(jac, np.array(independent, int))
        _check_revolute_closures(model, data, closures, g)
        _warn_if_stroke_short(
            model,
            data,
            closures,
            q,
            aq,
            av,
            actuators,
            on_loops,
            np.setdiff1d(np.arange(model.nv), independent),
            source,
        )
    else:
        g = np.eye(model.nv)[:, independent]

    foot_act = _foot_actuators(model, data, feet, q, g, independent, av)

    return Mechanism(
        name=name,
        source=source,
        model=model,
        closures=closures,
        constraint_models=_closures.constraint_models(model, closures),
        actuators=tuple(actuators),
        actuator_joints=tuple(actuator_joints),
        actuated_q=np.array(aq, dtype=int),
        actuated_v=np.array(av, dtype=int),
        independent_v=np.array(independent, dtype=int),
        feet=tuple(feet),
        foot_actuators=foot_act,
        q0=q,
        drives=drives,
        passive=elements,
    )


class LoopBlock(NamedTuple):
    """One block of :attr:`Mechanism.loop_blocks`.

    Attributes:
        rows: Its loop rows (indices into the stacked closure rows).
        dependent: Its dependent velocities (positions in ``dependent_v``).
        independent: The independent velocities its rows can involve (positions in
            ``independent_v``).
    """

    rows: np.ndarray
    dependent: np.ndarray
    independent: np.ndarray


def _loop_blocks(
    model: pin.Model, closures: Sequence[_closures.LoopClosure], dep: np.ndarray, ind: np.ndarray
) -> tuple[LoopBlock, ...]:
    """Connected components of the structural row/dependent-velocity pattern."""
    pos_dep = {int(c): i for i, c in enumerate(dep)}
    pos_ind = {int(c): i for i, c in enumerate(ind)}
    parent = list(range(len(dep)))

    def find(x: int) -> int:
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    columns = []  # per closure: the velocities its rows can involve
    for c in closures:
        cols: set[int] = set()
        for j in (c.joint1, c.joint2):
            for k in model.supports[j]:
                cols.update(
                    range(model.joints[k].idx_v, model.joints[k].idx_v + model.joints[k].nv)
                )
        columns.append(cols)
        d = [pos_dep[x] for x in cols if x in pos_dep]
        for x in d[1:]:
            parent[find(x)] = find(d[0])
    groups: dict[int, list[int]] = {}
    for i in range(len(dep)):
        groups.setdefault(find(i), []).append(i)
    starts = np.cumsum([0] + [c.rows for c in closures])
    blocks = []
    for members in groups.values():
        mset = set(members)
        mine = [k for k, cols in enumerate(columns) if any(pos_dep.get(x) in mset for x in cols)]
        rows = (
            np.concatenate([np.arange(starts[k], starts[k + 1]) for k in mine])
            if mine
            else np.zeros(0, int)
        )
        cols_ind = set().union(*(columns[k] for k in mine)) if mine else set()
        blocks.append(
            LoopBlock(
                rows.astype(int),
                np.array(sorted(members), int),
                np.array(sorted(pos_ind[x] for x in cols_ind if x in pos_ind), int),
            )
        )
    return tuple(blocks)
