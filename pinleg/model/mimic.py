"""A model with mimic joints as the model without them, for the algorithms that refuse them.

Pinocchio 4.1 keeps a mimic joint (Cassie's geared rotors: a rotor turning ``s`` times its
output joint) without coordinates of its own, ``q_m = s q_f + o``; its RNEA and kinematics
*derivatives* refuse such a model. :class:`Expansion` rebuilds the model with every mimic
joint an ordinary joint (same tree, joint ids, placements, inertias and limits), and the
linear maps between the two:

    q_e = G_q q + o,    v_e = G v,    τ = Gᵀ τ_e,    ∂τ/∂q = Gᵀ (∂τ_e/∂q_e) G,

``G (nv_e, nv)`` the identity on the model's own coordinates with ``s`` in a mimic's row at
its followed joint's column. The expanded model's RNEA at ``(q_e, G v, G a)`` is the mimic
model's dynamics once reduced by ``Gᵀ`` (a gear is an ideal holonomic coupling), and every
tangent derivative of a function of ``q_e`` is a derivative in ``q`` after ``· G``. The mimic
joint's own motion (kind and axis) is measured from the model, as Pinocchio does not expose
it (``tests/test_optimize_manifold.py`` checks RNEA, the mass matrix and the derivatives
against the mimic model and central differences on Cassie).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from pinleg._cache import per_model
from pinleg.exceptions import UnsupportedModel


def has_mimic(model: pin.Model) -> bool:
    """Whether the model has mimic joints (Cassie's geared rotors); cached per live model."""
    return per_model(
        model, "has mimic", lambda: any("Mimic" in j.shortname() for j in model.joints)
    )


def expansion(model: pin.Model) -> Expansion:
    """:meth:`Expansion.of` the model, built once per live model (and thread)."""
    return per_model(model, "mimic expansion", lambda: Expansion.of(model))


def followed(model: pin.Model, j: int) -> tuple[int, float, float]:
    """``(followed joint id, scaling, offset)`` of mimic joint ``j``.

    The followed joint is the one sharing its velocity index (Pinocchio's mimic lists are
    each sorted, so they do not pair by position).
    """
    mimic = model.joints[j].extract()
    joint = next(
        k
        for k in range(1, model.njoints)
        if model.joints[k].nv and model.joints[k].idx_v == mimic.idx_v
    )
    return joint, float(mimic.scaling), float(mimic.offset)


def motion_axis(model: pin.Model, j: int) -> tuple[np.ndarray, np.ndarray]:
    """A mimic joint's own motion per unit of its coordinate, in its joint frame.

    ``(linear, angular)`` axes. Pinocchio does not expose the mimicking joint's own model:
    its motion is measured, the joint's displacement for a step of the joint it follows (the
    rotor turns < 0.1 rad).
    """
    joint, scaling, _ = followed(model, j)
    data = model.createData()

    def local(step: float) -> pin.SE3:
        q = pin.neutral(model)
        q[model.joints[joint].idx_q] += step
        pin.forwardKinematics(model, data, q)
        return (data.oMi[int(model.parents[j])] * model.jointPlacements[j]).inverse() * data.oMi[j]

    step = 0.1 / max(1.0, abs(scaling))
    twist = pin.log6(local(step) * local(0.0).inverse()).vector / (scaling * step)
    return twist[:3], twist[3:]


def _own_joint(model: pin.Model, j: int) -> pin.JointModel:
    """The mimic joint's own one-dof joint: revolute or prismatic about its measured axis."""
    linear, angular = motion_axis(model, j)
    if np.linalg.norm(angular) > 1e-9 and np.linalg.norm(linear) < 1e-9:
        return pin.JointModelRevoluteUnaligned(angular / np.linalg.norm(angular))
    if np.linalg.norm(linear) > 1e-9 and np.linalg.norm(angular) < 1e-9:
        return pin.JointModelPrismaticUnaligned(linear / np.linalg.norm(linear))
    raise UnsupportedModel(
        model.name,
        "the mimic expansion",
        f"mimic joint {model.names[j]!r} is not a revolute or prismatic joint about a fixed axis",
    )


@dataclass(frozen=True)
class Expansion:
    """The model without mimic joints and the maps to it (see the module).

    Attributes:
        model: The expanded model (ordinary joints where the mimic joints were; same ids).
        g_q: ``(nq_e, nq)``: ``q_e = g_q q + offset``.
        offset: ``(nq_e,)``.
        g: ``(nv_e, nv)``: ``v_e = g v``.
    """

    model: pin.Model
    g_q: np.ndarray
    offset: np.ndarray
    g: np.ndarray

    @classmethod
    def of(cls, model: pin.Model) -> Expansion:
        """The expansion of ``model`` (which has mimic joints)."""
        out = pin.Model()
        out.name = model.name
        out.gravity = model.gravity
        rows_q: list[tuple[int, float, float]] = []  # per expanded q: (source q, scale, offset)
        rows_v: list[tuple[int, float]] = []
        mimic_rows: list[bool] = []
        for j in range(1, model.njoints):
            jm = model.joints[j]
            if "Mimic" in jm.shortname():
                source, scaling, shift = followed(model, j)
                joint = _own_joint(model, j)
                fj = model.joints[source]
                rows_q.append((fj.idx_q, scaling, shift))
                rows_v.append((fj.idx_v, scaling))
                mimic_rows.append(True)
                lo, hi = np.array([-np.inf]), np.array([np.inf])
                eff, vel = np.array([np.inf]), np.array([np.inf])
            else:
                joint = jm
                rows_q.extend((jm.idx_q + k, 1.0, 0.0) for k in range(jm.nq))
                rows_v.extend((jm.idx_v + k, 1.0) for k in range(jm.nv))
                mimic_rows.extend(False for _ in range(jm.nv))
                sl = slice(jm.idx_q, jm.idx_q + jm.nq)
                lo, hi = model.lowerPositionLimit[sl], model.upperPositionLimit[sl]
                sv = slice(jm.idx_v, jm.idx_v + jm.nv)
                eff, vel = model.effortLimit[sv], model.velocityLimit[sv]
            jid = out.addJoint(
                int(model.parents[j]),
                joint,
                model.jointPlacements[j],
                model.names[j],
                eff,
                vel,
                lo,
                hi,
            )
            if jid != j:  # pragma: no cover - Pinocchio appends joints in order
                raise AssertionError(f"joint {model.names[j]!r}: id {jid} ≠ {j}")
            out.appendBodyToJoint(jid, model.inertias[j], pin.SE3.Identity())
        g_q = np.zeros((out.nq, model.nq))
        offset = np.zeros(out.nq)
        for row, (col, scale, off) in enumerate(rows_q):
            g_q[row, col] = scale
            offset[row] = off
        g = np.zeros((out.nv, model.nv))
        for row, (col, scale) in enumerate(rows_v):
            g[row, col] = scale
        arm = np.zeros(out.nv)  # the armature of the model's own coordinates (a rotor's: none)
        for row, (col, _) in enumerate(rows_v):
            if not mimic_rows[row]:
                arm[row] = model.armature[col]
        out.armature = arm
        return cls(out, g_q, offset, g)

    def q(self, q: np.ndarray) -> np.ndarray:
        """The expanded configuration."""
        return self.g_q @ q + self.offset
