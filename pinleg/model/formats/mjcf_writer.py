"""A :class:`~pinleg.model.mechanism.Mechanism` written as MJCF, its loops as equalities.

The kinematic tree becomes nested ``<body>`` elements, one per Pinocchio joint (its pose the
joint's placement, its ``<inertial>`` the joint's body with the fixed links merged), with the
joint at the body's origin: ``hinge`` and ``slide`` with their axis, range, ``stiffness`` about
``springref``, ``damping``, ``frictionloss`` and ``armature``; ``ball``; ``freejoint`` for a
free-flyer base. Each loop closure becomes a pair of sites at its two closure frames and an
``<equality>``: ``connect`` for a point closure (revolute or spherical), ``weld`` for a rigid
one. The visual geometry (the URDF's, an SDF's or MJCF's) becomes geoms that neither collide
nor weigh. Feet are sites; actuators are ``<motor>`` entries with the joint's force limit as their
control range; gravity is the model's.

What MuJoCo needs and Pinocchio does not:

* a body with a joint must have mass and inertia: a body lighter than ``min_mass`` (pinleg's
  massless crosses and cable rods) gets ``min_mass`` and a rotational inertia of at least
  ``min_inertia`` on each principal axis, listed in :attr:`MjcfModel.added_mass`;
* principal moments that break the triangle inequality are balanced (the least added to
  the two smaller moments), listed in :attr:`MjcfModel.balanced_inertia`;
* the equalities are soft constraints. Their reference dynamics get a time constant of
  two steps (:data:`SOLREF_STEPS`, the stiffest MuJoCo integrates stably) and their impedance
  MuJoCo's cap (:data:`EQUALITY_SOLIMP`). What is left is set by the mechanism's
  constraint-space inertia ``A = J M⁻¹ Jᵀ``: MuJoCo regularizes the rows by
  ``R = (1 − d)/d · diag``, the diagonal from per-body approximations of ``A``, so a direction
  of ``A`` with eigenvalue ``λ`` lets ``R/(λ + R)`` of the unconstrained acceleration through.
  :meth:`MjcfModel.softness` measures it at a state with MuJoCo's own ``R``. It is large
  where a light rod carries a heavy body (the Demirel leg's 1 g cables on its 0.2 kg
  shank: the approximation takes the rod's fast swing where the load runs along the rod);
* ``rods="tendons"`` writes such a rod (a light link on a universal joint closed by a
  spherical joint: a two-force member of fixed length) as a spatial tendon of that length
  held by a ``<tendon>`` equality, one exact row, its mass moved to its two ends (the centre
  of mass kept): :attr:`MjcfModel.rods` lists them.

Coordinates: MuJoCo's ``qpos`` of a hinge or slide is pinleg's ``q`` (the body poses are
written at ``q = 0``); a ball's quaternion is written ``(w, x, y, z)`` where Pinocchio has
``(x, y, z, w)``, and a free joint's linear velocity is in world axes where Pinocchio's is in
the body's: :meth:`MjcfModel.qpos` and :meth:`MjcfModel.qvel` convert.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

try:  # MjcfModel.softness compiles the file with MuJoCo when it is installed
    import mujoco
except ImportError:  # pragma: no cover - the test extra installs it
    mujoco = None

from pinleg.exceptions import InvalidInput, UnsupportedModel
from pinleg.model import mimic as _mimic_of
from pinleg.model.formats.urdf import visual_geometry
from pinleg.model.formats.urdf_writer import _fmt, _joint_axis, _num
from pinleg.model.mechanism import Mechanism
from pinleg.model.passive import JointElements
from pinleg.types import MjcfRods, check_choice

#: MuJoCo's integration step written into the file by default [s].
TIMESTEP = 5e-4
#: Equality constraints: the time constant in steps (two: MuJoCo's stability floor, below
#: which its ``refsafe`` flag raises it) and the damping ratio (critical).
SOLREF_STEPS, SOLREF_DAMPING = 2, 1.0
#: Equality constraints: impedance ``d0 = dwidth`` at MuJoCo's cap (it clamps to 0.9999: the
#: stiffest constraint it allows), width.
EQUALITY_SOLIMP = (0.9999, 0.9999, 0.001)
#: A rod exported as a tendon weighs at most this fraction of the robot.
ROD_MASS_FRACTION = 0.02
#: A :meth:`MjcfModel.softness` leak above this is reported as soft loops.
SOFT_LOOPS = 0.01


def mujoco_available() -> bool:
    """Whether the mujoco package is installed (:meth:`MjcfModel.softness` needs it)."""
    return mujoco is not None


#: Mass [kg] and principal inertia [kg·m²] given to a moving body pinleg models as massless.
MIN_MASS = 1e-6
MIN_INERTIA = 1e-10
#: Joint limits at or beyond this size [rad or m] are written as no limit.
NO_LIMIT = 1e3


@dataclass(frozen=True)
class Rod:
    """A rod written as a MuJoCo tendon.

    Attributes:
        joints: Its joints (a universal pair), not in the MJCF.
        length: Its length between the joint centre and the closure point [m].
        mass: Its mass [kg], moved to its ends: ``(at the base, at the tip)``.
    """

    joints: tuple[str, ...]
    length: float
    mass: tuple[float, float]


@dataclass(frozen=True)
class Softness:
    """What MuJoCo's soft loops let through (:meth:`MjcfModel.softness`).

    Attributes:
        leak: The largest fraction of the unconstrained acceleration a loop direction passes.
        equalities: The equalities that carry that direction (over 10 % of its weight).
    """

    leak: float
    equalities: tuple[str, ...]


@dataclass(frozen=True)
class MjcfModel:
    """An exported MJCF document and what its coordinates mean.

    Attributes:
        xml: The MJCF text.
        joints: Joint names in MuJoCo's order (the order of ``qpos`` blocks).
        added_mass: ``{joint: (mass [kg], inertia [kg·m²])}`` added to the bodies that are
            lighter than MuJoCo allows: the mass added, and the inertia added on every axis.
        mech: The mechanism it was written from.
        balanced_inertia: ``{joint: δ [kg·m²]}`` added to the two smaller principal moments
            of a body whose moments break the triangle inequality, which MuJoCo refuses
            (``cassie.sdf``'s foot references): the least change that makes it a body.
    """

    xml: str
    joints: tuple[str, ...]
    added_mass: dict[str, tuple[float, float]]
    mech: Mechanism
    balanced_inertia: dict[str, float] = field(default_factory=dict)
    rods: dict[str, Rod] = field(default_factory=dict)

    def softness(self, q: np.ndarray | None = None, v: np.ndarray | None = None) -> Softness:
        """How much of the unconstrained acceleration MuJoCo's loops let through at a state.

        Compiles the file with MuJoCo at ``(q, v)`` (default: the reference posture at rest),
        forms the exact ``A = J M⁻¹ Jᵀ`` of the equality rows and MuJoCo's regularization
        ``R``, and returns the largest ``σ/(1 + σ)`` over the generalized eigenvalues ``σ``
        of ``(R, A)`` on the range of ``A`` (the redundant directions carry no motion).

        Raises:
            UnsupportedModel: mujoco is not installed.
        """
        if mujoco is None:
            raise UnsupportedModel(
                self.mech.name,
                "MjcfModel.softness",
                "it needs the mujoco package (pip install mujoco)",
            )
        q = self.mech.q0 if q is None else np.asarray(q, dtype=float)
        v = np.zeros(self.mech.nv) if v is None else np.asarray(v, dtype=float)
        model = mujoco.MjModel.from_xml_string(self.xml)
        model.opt.jacobian = mujoco.mjtJacobian.mjJAC_DENSE
        data = mujoco.MjData(model)
        data.qpos[:], data.qvel[:] = self.qpos(q), self.qvel(q, v)
        mujoco.mj_forward(model, data)
        rows = data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY
        if not rows.any():
            return Softness(0.0, ())
        jac = data.efc_J.reshape(data.nefc, model.nv)[rows]
        minv_jt = np.zeros_like(jac)  # row k: M⁻¹ J_kᵀ
        mujoco.mj_solveM(model, data, minv_jt, np.ascontiguousarray(jac))
        lam, basis = np.linalg.eigh(jac @ minv_jt.T)
        keep = lam > 1e-12 * lam.max()
        scaled = basis[:, keep] / np.sqrt(lam[keep])
        sigma, vectors = np.linalg.eigh(scaled.T @ np.diag(data.efc_R[rows]) @ scaled)
        worst = scaled @ vectors[:, -1]  # the constraint-force direction that leaks most
        share = worst**2 / (worst**2).sum()
        ids = data.efc_id[rows]
        carried = tuple(
            model.eq(int(e)).name for e in np.unique(ids) if share[ids == e].sum() > 0.1
        )
        return Softness(float(sigma[-1] / (1 + sigma[-1])), carried)

    def _spans(self):
        model = self.mech.model
        qa = va = 0
        for name in self.joints:
            jm = model.joints[model.getJointId(name)]
            kind = _kind(jm)
            nq, nv = {"free": (7, 6), "ball": (4, 3)}.get(kind, (1, 1))
            yield name, jm, kind, qa, va
            qa, va = qa + nq, va + nv

    @property
    def nq(self) -> int:
        """MuJoCo's ``nq`` (more than pinleg's with mimic joints: a rotor is a joint there)."""
        return sum({"free": 7, "ball": 4}.get(kind, 1) for _, _, kind, _, _ in self._spans())

    @property
    def nv(self) -> int:
        """MuJoCo's ``nv``."""
        return sum({"free": 6, "ball": 3}.get(kind, 1) for _, _, kind, _, _ in self._spans())

    def _mimic(self, jm: pin.JointModel) -> tuple[int, float, float]:
        """``(index of the followed coordinate in q, scaling, offset)`` of a mimic."""
        followed, scaling, offset = _mimic_of.followed(self.mech.model, jm.id)
        return self.mech.model.joints[followed].idx_q, scaling, offset

    def qpos(self, q: np.ndarray) -> np.ndarray:
        """MuJoCo's ``qpos`` of pinleg's ``q``."""
        out = np.zeros(self.nq)
        model = self.mech.model
        for _, jm, kind, qa, _ in self._spans():
            iq = jm.idx_q
            if kind == "free":
                pose = model.jointPlacements[jm.id] * pin.XYZQUATToSE3(q[iq : iq + 7])
                quat = pin.Quaternion(pose.rotation)
                out[qa : qa + 7] = [*pose.translation, quat.w, quat.x, quat.y, quat.z]
            elif kind == "ball":
                out[qa : qa + 4] = np.roll(q[iq : iq + 4], 1)
            elif kind == "mimic":
                followed, scaling, offset = self._mimic(jm)
                out[qa] = scaling * q[followed] + offset
            else:
                out[qa] = q[iq]
        return out

    def embedding(self, q: np.ndarray) -> np.ndarray:
        """``E`` with ``qvel = E v`` (MuJoCo's velocity of pinleg's), shape ``(nv_mj, nv)``.

        Square and invertible without mimic joints; a mimic joint's row follows its joint.
        """
        model = self.mech.model
        out = np.zeros((self.nv, self.mech.nv))
        for _, jm, kind, _, va in self._spans():
            iv = jm.idx_v
            if kind == "free":
                pose = model.jointPlacements[jm.id] * pin.XYZQUATToSE3(q[jm.idx_q : jm.idx_q + 7])
                out[va : va + 3, iv : iv + 3] = pose.rotation
                out[va + 3 : va + 6, iv + 3 : iv + 6] = np.eye(3)
            elif kind == "mimic":
                followed, scaling, _ = self._mimic(jm)
                out[va, model.joints[_joint_of_q(model, followed)].idx_v] = scaling
            else:
                n = 3 if kind == "ball" else 1
                out[va : va + n, iv : iv + n] = np.eye(n)
        return out

    def qvel(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """MuJoCo's ``qvel`` of pinleg's ``(q, v)``."""
        return self.embedding(q) @ np.asarray(v, dtype=float)

    def embedding_rate(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """``Ė v``: a free joint's linear velocity turns with its body, ``R (ω × v_lin)``."""
        out = np.zeros(self.nv)
        model = self.mech.model
        for _, jm, kind, _, va in self._spans():
            if kind == "free":
                iv = jm.idx_v
                pose = model.jointPlacements[jm.id] * pin.XYZQUATToSE3(q[jm.idx_q : jm.idx_q + 7])
                out[va : va + 3] = pose.rotation @ np.cross(v[iv + 3 : iv + 6], v[iv : iv + 3])
        return out

    def save(self, path: str | Path) -> Path:
        """Write the file; returns its path. An existing file is not overwritten.

        Raises:
            FileExistsError: ``path`` exists.
        """
        path = Path(path)
        with path.open("x") as f:
            f.write(self.xml)
        return path


def _geoms(mech: Mechanism, root: ET.Element, bodies: dict[int, ET.Element]) -> None:
    """The visual geometry as geoms that neither collide nor weigh (``group`` 1).

    Primitives as MuJoCo's (a cylinder or capsule by its radius and half length), meshes as
    ``<mesh>`` assets naming the mesh file.
    """
    visuals = visual_geometry(mech)
    if visuals is None:
        return
    assets = None
    for go in visuals.geometryObjects:
        shape = go.geometry
        kind = type(shape).__name__
        attrs = {"name": go.name, "group": "1", "contype": "0", "conaffinity": "0", "mass": "0"}
        if kind == "Box":
            attrs.update(type="box", size=_fmt(shape.halfSide))
        elif kind == "Sphere":
            attrs.update(type="sphere", size=_fmt([shape.radius]))
        elif kind in ("Cylinder", "Capsule"):
            attrs.update(type=kind.lower(), size=_fmt([shape.radius, shape.halfLength]))
        elif go.meshPath:
            if assets is None:
                assets = ET.Element("asset")
                root.insert(3, assets)
            mesh = f"{go.name}_mesh"
            ET.SubElement(
                assets, "mesh", name=mesh, file=str(go.meshPath), scale=_fmt(go.meshScale)
            )
            attrs.update(type="mesh", mesh=mesh)
        else:
            continue
        if go.meshColor is not None and len(go.meshColor) == 4:
            attrs["rgba"] = _fmt(go.meshColor)
        body = bodies.get(int(go.parentJoint))
        if body is None:  # on a rod written as a tendon
            continue
        geom = ET.SubElement(body, "geom", **attrs)
        _pose(geom, go.placement)


def _mimic_motion(model: pin.Model, j: int) -> tuple[str, np.ndarray, str, float, float]:
    """A mimic joint's kind, axis (joint frame), followed joint, scaling and offset.

    The axis measured by :func:`pinleg.model.mimic.motion_axis`.
    """
    source, scaling, offset = _mimic_of.followed(model, j)
    linear, angular = _mimic_of.motion_axis(model, j)
    kind, axis = ("hinge", angular) if np.linalg.norm(angular) > 1e-9 else ("slide", linear)
    if not np.linalg.norm(axis) > 1e-9:  # also NaN: never write an axis MuJoCo cannot use
        raise UnsupportedModel(
            model.name,
            "MJCF export",
            f"mimic joint {model.names[j]!r} does not move when {model.names[source]!r} does",
        )
    return kind, axis / np.linalg.norm(axis), model.names[source], scaling, offset


def _joint_of_q(model: pin.Model, iq: int) -> int:
    return next(
        j for j in range(1, model.njoints) if model.joints[j].idx_q == iq and model.joints[j].nq
    )


def _kind(jm: pin.JointModel) -> str:
    name = jm.shortname()
    if "Mimic" in name:
        return "mimic"
    if "FreeFlyer" in name:
        return "free"
    if "Spherical" in name and "ZYX" not in name:
        return "ball"
    if "Prismatic" in name or name in ("JointModelPX", "JointModelPY", "JointModelPZ"):
        return "slide"
    if "Revolute" in name or name in ("JointModelRX", "JointModelRY", "JointModelRZ"):
        if jm.nq != 1:
            return "unsupported"  # an unbounded revolute (cos, sin)
        return "hinge"
    return "unsupported"


def _link_name(model: pin.Model, joint: int) -> str:
    """The MJCF body of a joint: its first link's name, or the joint's name with ``_body``.

    Not the joint's own name: Pinocchio's MJCF reader then loses the joint.
    """
    for frame in model.frames:
        if frame.parentJoint == joint and frame.type == pin.FrameType.BODY:
            if frame.name not in model.names:
                return frame.name
    return f"{model.names[joint]}_body"


def _base_name(mech: Mechanism) -> str:
    """The fixed base's link name (the first body frame on the universe), or ``base``."""
    names = {f.name for f in mech.model.frames}
    for frame in mech.model.frames:
        if frame.parentJoint == 0 and frame.type == pin.FrameType.BODY:
            if frame.name not in mech.model.names:
                return frame.name
    return next(n for n in ("base", "base_link", "pinleg_base") if n not in names)


def _pose(el: ET.Element, placement: pin.SE3) -> None:
    if np.linalg.norm(placement.translation):
        el.set("pos", _fmt(placement.translation))
    if not np.allclose(placement.rotation, np.eye(3), atol=0, rtol=0):
        quat = pin.Quaternion(placement.rotation)
        el.set("quat", _fmt([quat.w, quat.x, quat.y, quat.z]))


def _rod(mech: Mechanism, loop, side: int) -> tuple[int, int, np.ndarray, Rod] | None:
    """Side ``side`` (1 or 2) of a spherical closure as a rod, if it is one.

    A rod is two hinges about one point with independent axes (a universal joint) carrying
    a link that nothing else hangs from, no actuator, no passive element, no foot and no
    other loop, at most :data:`ROD_MASS_FRACTION` of the robot's mass, closed by the
    spherical joint at a distance from the universal joint's centre. Returns ``(top joint,
    joint it hangs from, its centre in that joint's frame, Rod)``.
    """
    model = mech.model
    if loop.kind != "spherical":
        return None
    end = loop.joint1 if side == 1 else loop.joint2
    tip = (loop.placement1 if side == 1 else loop.placement2).translation
    chain, top = [end], end
    while np.linalg.norm(model.jointPlacements[top].translation) < 1e-12:
        top = int(model.parents[top])
        if top == 0:
            return None
        chain.append(top)
    if len(chain) != 2 or any(_kind(model.joints[j]) != "hinge" for j in chain):
        return None
    data = model.createData()
    pin.forwardKinematics(model, data, mech.q0)
    axes = [data.oMi[j].rotation @ _joint_axis(model.joints[j]) for j in chain]
    if np.linalg.norm(np.cross(*axes)) < 1e-6:
        return None
    names = {model.names[j] for j in chain}
    hanging = any(
        int(model.parents[j]) in chain and j not in chain for j in range(1, model.njoints)
    )
    feet = any(model.frames[model.getFrameId(f)].parentJoint in chain for f in mech.feet)
    others = any({c.joint1, c.joint2} & set(chain) for c in mech.closures if c is not loop)
    driven = names & set(mech.actuator_joints) or names & set(mech.passive.joints)
    mass = sum(float(model.inertias[j].mass) for j in chain)
    length = float(np.linalg.norm(tip))
    if (
        hanging
        or feet
        or others
        or driven
        or length < 1e-9
        or mass > ROD_MASS_FRACTION * pin.computeTotalMass(model)
    ):
        return None
    base = data.oMi[top].translation
    along = data.oMi[end].act(tip) - base
    com = (
        sum(
            (
                data.oMi[j].act(model.inertias[j].lever) * float(model.inertias[j].mass)
                for j in chain
            ),
            np.zeros(3),
        )
        / mass
        if mass
        else base
    )
    at_tip = float(np.clip((com - base) @ along / length**2, 0.0, 1.0)) * mass
    parent = int(model.parents[top])
    rod = Rod(tuple(model.names[j] for j in reversed(chain)), length, (mass - at_tip, at_tip))
    return top, parent, model.jointPlacements[top].translation.copy(), rod


def to_mjcf(
    mech: Mechanism,
    min_mass: float = MIN_MASS,
    min_inertia: float = MIN_INERTIA,
    timestep: float = TIMESTEP,
    rods: MjcfRods = "bodies",
) -> MjcfModel:
    """The mechanism as MJCF (see the module docstring).

    A mimic joint (Cassie's geared rotors) becomes a joint of its own held to the joint it
    follows by a ``<joint>`` equality (``q = offset + scaling q_followed``); MuJoCo then has
    more coordinates than pinleg, which :meth:`MjcfModel.embedding` maps.

    Args:
        mech: The mechanism.
        min_mass: The least mass [kg] of a body with a joint.
        min_inertia: The least principal inertia [kg·m²] of such a body.
        timestep: MuJoCo's step [s]; the equalities' time constant is two of them.
        rods: ``"bodies"`` writes every link as a body; ``"tendons"`` writes each light rod
            that closes a loop (see the module docstring) as a tendon of fixed length, which MuJoCo
            holds stiffly where a body would be soft. The rod's joints are then not in the
            file (its coordinates follow from the others').

    Raises:
        UnsupportedModel: A joint MuJoCo has no kind for (unbounded revolute, planar or
            translation joints).
        InvalidInput: A timestep that is not positive, or another ``rods``.
    """
    if not timestep > 0:
        raise InvalidInput("timestep", f"{timestep!r}: a positive step [s]")
    check_choice("rods", rods, MjcfRods)
    model = mech.model
    _check_joint_kinds(mech)
    root = _header(mech.name, model, timestep)
    # rods written as tendons: their joints are left out, their mass goes to their ends
    as_tendons, extra = _tendon_rods(mech, rods == "tendons")
    world = ET.SubElement(root, "worldbody")
    children: dict[int, list[int]] = {j: [] for j in range(model.njoints)}
    for j in range(1, model.njoints):
        children[int(model.parents[j])].append(j)
    base = _base_body(mech, world, children, min_mass, min_inertia)
    writer = _BodyWriter(
        model,
        children,
        {found[0] for found in as_tendons.values()},
        extra,
        dict(mech.passive.joints),
        min_mass,
        min_inertia,
        {0: base},
    )
    for c in children[0]:
        writer.add(c)
    bodies = writer.bodies
    for foot in mech.feet:
        frame = model.frames[model.getFrameId(foot)]
        _site(bodies, int(frame.parentJoint), foot, frame.placement)
    _geoms(mech, root, bodies)
    tendons = ET.SubElement(root, "tendon")
    equality = ET.SubElement(root, "equality")
    _loop_equalities(mech, bodies, as_tendons, tendons, equality)
    for name, followed, scaling, offset in writer.mimics:  # q_mimic = offset + scaling q_followed
        ET.SubElement(
            equality,
            "joint",
            name=f"{name}_mimic",
            joint1=name,
            joint2=followed,
            polycoef=_fmt([offset, scaling, 0, 0, 0]),
        )
    _actuators(mech, root)
    if not len(tendons):
        root.remove(tendons)
    ET.indent(root)
    return MjcfModel(
        ET.tostring(root, encoding="unicode") + "\n",
        tuple(writer.order),
        writer.added,
        mech,
        writer.balanced,
        {name: found[3] for name, found in as_tendons.items()},
    )


#: A rod written as a tendon: its top joint, the joint it hangs from, its centre in that
#: joint's frame, the Rod, the joint on the far side of its closure and the closure there.
_TendonRod = tuple[int, int, np.ndarray, Rod, int, pin.SE3]


def _check_joint_kinds(mech: Mechanism) -> None:
    """Every joint has a MuJoCo joint kind.

    Raises:
        UnsupportedModel: A joint MuJoCo has no kind for.
    """
    model = mech.model
    for j in range(1, model.njoints):
        if _kind(model.joints[j]) == "unsupported":
            raise UnsupportedModel(
                mech.name,
                "MJCF export",
                f"joint {model.names[j]!r} is a {model.joints[j].shortname()}"
                ", which has no MuJoCo joint kind (yet)",
            )


def _header(name: str, model: pin.Model, timestep: float) -> ET.Element:
    """The ``<mujoco>`` root with its compiler, option (step, gravity) and equality defaults."""
    root = ET.Element("mujoco", model=name)
    ET.SubElement(root, "compiler", angle="radian", autolimits="true", inertiafromgeom="false")
    ET.SubElement(root, "option", timestep=f"{timestep:g}", gravity=_fmt(model.gravity.linear))
    default = ET.SubElement(root, "default")
    ET.SubElement(
        default,
        "equality",
        solref=_fmt([SOLREF_STEPS * timestep, SOLREF_DAMPING]),
        solimp=_fmt(EQUALITY_SOLIMP),
    )
    return root


def _tendon_rods(
    mech: Mechanism, tendons: bool
) -> tuple[dict[str, _TendonRod], dict[int, pin.Inertia]]:
    """The rods to write as tendons by loop name, and the mass moved to each joint's body."""
    model = mech.model
    as_tendons: dict[str, _TendonRod] = {}
    extra = {j: pin.Inertia.Zero() for j in range(model.njoints)}
    for loop in mech.closures if tendons else ():
        found = _rod(mech, loop, 1) or _rod(mech, loop, 2)
        if found is None:
            continue
        top, parent, centre, rod = found
        far = loop.joint2 if top in _ancestry(model, loop.joint1) else loop.joint1
        at_far = loop.placement2 if far == loop.joint2 else loop.placement1
        extra[parent] += pin.Inertia(rod.mass[0], centre, np.zeros((3, 3)))
        extra[far] += pin.Inertia(rod.mass[1], at_far.translation, np.zeros((3, 3)))
        as_tendons[loop.name] = (top, parent, centre, rod, far, at_far)
    return as_tendons, extra


def _base_body(
    mech: Mechanism,
    world: ET.Element,
    children: dict[int, list[int]],
    min_mass: float,
    min_inertia: float,
) -> ET.Element:
    """The one root body under the world, or the world for a robot on a single free joint.

    Pinocchio's MJCF reader reads only the first body under the world.
    """
    model = mech.model
    single_free = len(children[0]) == 1 and _kind(model.joints[children[0][0]]) == "free"
    base = world if single_free else ET.SubElement(world, "body", name=_base_name(mech))
    if base is not world:  # Pinocchio's reader wants an inertial on every body; this one is
        # fixed, so its mass changes nothing
        ET.SubElement(
            base, "inertial", pos="0 0 0", mass=_num(min_mass), diaginertia=_fmt([min_inertia] * 3)
        )
    return base


@dataclass
class _BodyWriter:
    """Writes the nested ``<body>`` elements, recording what MuJoCo needed changed.

    Attributes:
        bodies: The ``<body>`` of each joint written (0: the base).
        order: The joints written, in MuJoCo's order.
        mimics: ``(mimic joint, joint it follows, scaling, offset)`` of the mimic joints.
        added: See :attr:`MjcfModel.added_mass`.
        balanced: See :attr:`MjcfModel.balanced_inertia`.
    """

    model: pin.Model
    children: dict[int, list[int]]
    left_out: set[int]
    extra: dict[int, pin.Inertia]
    passive: dict[str, JointElements]
    min_mass: float
    min_inertia: float
    bodies: dict[int, ET.Element]
    order: list[str] = field(default_factory=list)
    mimics: list[tuple[str, str, float, float]] = field(default_factory=list)
    added: dict[str, tuple[float, float]] = field(default_factory=dict)
    balanced: dict[str, float] = field(default_factory=dict)

    def add(self, j: int) -> None:
        """Write joint ``j``'s body (unless left out), then its children's."""
        if j in self.left_out:
            return
        model = self.model
        name = model.names[j]
        body = ET.SubElement(self.bodies[int(model.parents[j])], "body", name=_link_name(model, j))
        _pose(body, model.jointPlacements[j])
        self.bodies[j] = body
        self._inertial(body, name, model.inertias[j] + self.extra[j])
        self.order.append(name)
        self._joint(body, j, name)
        for c in self.children[j]:
            self.add(c)

    def _inertial(self, body: ET.Element, name: str, inertia: pin.Inertia) -> None:
        """The body's ``<inertial>``, raised to MuJoCo's least and made a rigid body's."""
        mass = float(inertia.mass)
        rot = np.asarray(inertia.inertia, dtype=float)
        if mass < self.min_mass or np.linalg.eigvalsh(rot)[0] < self.min_inertia:
            self.added[name] = (max(0.0, self.min_mass - mass), self.min_inertia)
            mass = max(mass, self.min_mass)
            rot = rot + self.min_inertia * np.eye(3)
        moments, axes = np.linalg.eigh(rot)
        deficit = moments[2] - moments[0] - moments[1]
        if deficit > -1e-9 * moments[2]:  # no rigid body has it (Cassie's foot references):
            # the least change, with a margin MuJoCo's own check (after its rounding) passes
            delta = 0.5 * (deficit + 1e-9 * moments[2])
            if deficit > 0:
                self.balanced[name] = delta
            rot = rot + delta * (
                np.outer(axes[:, 0], axes[:, 0]) + np.outer(axes[:, 1], axes[:, 1])
            )
        ET.SubElement(
            body,
            "inertial",
            pos=_fmt(inertia.lever),
            mass=_num(mass),
            fullinertia=_fmt([rot[0, 0], rot[1, 1], rot[2, 2], rot[0, 1], rot[0, 2], rot[1, 2]]),
        )

    def _joint(self, body: ET.Element, j: int, name: str) -> None:
        """The body's joint: a free joint, a mimic joint, or a hinge, slide or ball."""
        model = self.model
        jm = model.joints[j]
        kind = _kind(jm)
        if kind == "free":
            ET.SubElement(body, "freejoint", name=name)
            return
        if kind == "mimic":  # a joint of its own, held to the one it follows
            motion, axis, followed, scaling, offset = _mimic_motion(model, j)
            ET.SubElement(body, "joint", name=name, type=motion, axis=_fmt(axis))
            self.mimics.append((name, followed, scaling, offset))
            return
        joint = ET.SubElement(body, "joint", name=name, type=kind)
        if kind != "ball":
            joint.set("axis", _fmt(_joint_axis(jm)))
            lo, hi = model.lowerPositionLimit[jm.idx_q], model.upperPositionLimit[jm.idx_q]
            if np.isfinite(lo) and np.isfinite(hi) and max(abs(lo), abs(hi)) < NO_LIMIT:
                joint.set("range", _fmt([lo, hi]))
        el = self.passive.get(name)
        if el is not None:
            for attr, value in (
                ("stiffness", el.stiffness),
                ("springref", el.reference),
                ("damping", el.damping),
                ("frictionloss", el.friction),
                ("armature", el.armature),
            ):
                if value:
                    joint.set(attr, _num(value))


def _site(bodies: dict[int, ET.Element], joint: int, name: str, placement: pin.SE3) -> None:
    """A ``<site>`` on joint ``joint``'s body at ``placement``."""
    el = ET.SubElement(bodies[joint], "site", name=name)
    _pose(el, placement)


def _loop_equalities(
    mech: Mechanism,
    bodies: dict[int, ET.Element],
    as_tendons: dict[str, _TendonRod],
    tendons: ET.Element,
    equality: ET.Element,
) -> None:
    """Each loop's sites and equality: ``connect`` or ``weld``, or a rod's tendon."""
    model = mech.model
    neutral = model.createData()
    pin.forwardKinematics(model, neutral, pin.neutral(model))
    for loop in mech.closures:
        s1, s2 = f"{loop.name}_1", f"{loop.name}_2"
        if loop.name in as_tendons:  # the rod's centre to the closure point on the far side
            _, parent, centre, rod, far, at_far = as_tendons[loop.name]
            _site(bodies, parent, s1, pin.SE3(np.eye(3), centre))
            _site(bodies, far, s2, at_far)
            spatial = ET.SubElement(tendons, "spatial", name=loop.name)
            ET.SubElement(spatial, "site", site=s1)
            ET.SubElement(spatial, "site", site=s2)
            # MuJoCo holds length − (its length at qpos0) at polycoef[0]
            at_qpos0 = np.linalg.norm(
                neutral.oMi[far].act(at_far.translation) - neutral.oMi[parent].act(centre)
            )
            ET.SubElement(
                equality,
                "tendon",
                name=loop.name,
                tendon1=loop.name,
                polycoef=_fmt([rod.length - at_qpos0, 0, 0, 0, 0]),
            )
            continue
        _site(bodies, loop.joint1, s1, loop.placement1)
        _site(bodies, loop.joint2, s2, loop.placement2)
        tag = "weld" if loop.kind == "fixed" else "connect"
        ET.SubElement(equality, tag, name=loop.name, site1=s1, site2=s2)


def _actuators(mech: Mechanism, root: ET.Element) -> None:
    """The ``<actuator>`` motors, with the joint's force limit as their control range."""
    model = mech.model
    actuator = ET.SubElement(root, "actuator")
    for name, joint in zip(mech.actuators, mech.actuator_joints, strict=True):
        motor = ET.SubElement(actuator, "motor", name=name, joint=joint, gear="1")
        effort = float(model.effortLimit[model.joints[model.getJointId(joint)].idx_v])
        if np.isfinite(effort) and 0 < effort < 1e9:
            motor.set("ctrlrange", _fmt([-effort, effort]))


def _ancestry(model: pin.Model, j: int) -> set[int]:
    """Joint ``j`` and the joints it hangs from."""
    out = {j}
    while j:
        j = int(model.parents[j])
        out.add(j)
    return out
