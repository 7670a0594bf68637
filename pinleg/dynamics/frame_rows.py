"""Constraint rows as sums of frames' spatial quantities, batched over the frames.

The pieces the closed-chain derivatives (:mod:`pinleg.dynamics.derivatives`) and the
optimization layer's point derivatives (:mod:`pinleg.optimize.derivatives`) share: a row
set ``P · stack_i(X_i)`` over frames fixed in joints (:class:`FrameRows`), the frames'
``LOCAL_WORLD_ALIGNED`` Jacobians, the ``q``- and ``v``-derivatives of the rows' velocity
and classical acceleration from Pinocchio's ``LOCAL`` frame derivatives, and world-fixed
wrenches on the frames as Pinocchio's external forces with the term their fixed directions
add to ``∂(Jᵀ W)/∂q``. Every function works on all frames at once (a few numpy calls
whatever their number).
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import pinocchio as pin

LWA = pin.LOCAL_WORLD_ALIGNED


class Tree(Protocol):
    """What the frame-row helpers read of a mechanism: its (expanded) model and ``nv``."""

    @property
    def model(self) -> pin.Model:
        """The Pinocchio model (a mimic model's expansion)."""
        ...

    @property
    def nv(self) -> int:
        """Its ``nv``."""
        ...


def _cross(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """``x × y`` of 3-vectors (``np.cross`` costs microseconds of argument handling)."""
    return np.array(
        [x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]]
    )


def _cross_rows(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Row-wise ``x_k × y_k`` of ``(k, 3)`` arrays.

    ``np.cross``'s axis handling costs more than the products on a few rows.
    """
    out = np.empty_like(x)
    out[:, 0] = x[:, 1] * y[:, 2] - x[:, 2] * y[:, 1]
    out[:, 1] = x[:, 2] * y[:, 0] - x[:, 0] * y[:, 2]
    out[:, 2] = x[:, 0] * y[:, 1] - x[:, 1] * y[:, 0]
    return out


@dataclass(frozen=True)
class Frame:
    """A frame fixed in a joint (not the universe)."""

    joint: int
    placement: pin.SE3


@dataclass(frozen=True)
class FrameRows:
    """Constraint rows as sums of their frames' ``LOCAL_WORLD_ALIGNED`` spatial quantities.

    ``rows = P · stack_i(X_i)`` for the frames' velocities (Jacobians, accelerations, their
    derivatives) ``X_i`` of shape ``(6, ·)``, linear then angular: a loop's rows are frame 1's
    minus frame 2's, a foot's its frame's linear part, a sliding foot's its normal's
    projection; a held coordinate's row (constant ``e_j``) is a zero row of ``P``.

    Attributes:
        frames: The frames.
        combine: ``P``, shape ``(n_rows, 6 · len(frames))``.
    """

    frames: tuple[Frame, ...]
    combine: np.ndarray

    @functools.cached_property
    def linear(self) -> np.ndarray | None:
        """``P`` on the frames' linear parts alone, or ``None``.

        When no row reads an angular part (point loops and feet), the angular derivatives
        need not be computed.
        """
        k = len(self.frames)
        blocks = self.combine.reshape(len(self.combine), k, 6)
        if np.any(blocks[:, :, 3:]):
            return None
        return np.ascontiguousarray(blocks[:, :, :3].reshape(len(self.combine), 3 * k))

    @functools.cached_property
    def placements(self) -> tuple[np.ndarray, np.ndarray]:
        """The frames' placements in their joints: rotations ``(k, 3, 3)``, origins ``(k, 3)``."""
        rot = np.array([f.placement.rotation for f in self.frames]).reshape(-1, 3, 3)
        pos = np.array([f.placement.translation for f in self.frames]).reshape(-1, 3)
        return rot, pos


def frame_jacobians(mech: Tree, data: pin.Data, rows: FrameRows) -> np.ndarray:
    """The frames' ``LOCAL_WORLD_ALIGNED`` Jacobians, ``(n_frames, 6, nv)``.

    After ``computeJointJacobians``.
    """
    out = np.empty((len(rows.frames), 6, mech.nv))
    for i, f in enumerate(rows.frames):
        out[i] = pin.getFrameJacobian(mech.model, data, f.joint, f.placement, LWA)
    return out


def _cross_columns(w: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``w_i × x_i[:, j]`` for ``w (k, 3)`` and ``x (k, 3, n)``: ``[w]× x`` per frame."""
    w0, w1, w2 = w[:, 0, None], w[:, 1, None], w[:, 2, None]
    x0, x1, x2 = x[:, 0], x[:, 1], x[:, 2]
    out = np.empty_like(x)
    out[:, 0] = w1 * x2 - w2 * x1
    out[:, 1] = w2 * x0 - w0 * x2
    out[:, 2] = w0 * x1 - w1 * x0
    return out


class Rotations(dict):
    """The joints' world rotations at the configuration of one call, read once each.

    Reading ``data.oMi[j].rotation`` costs more than what is done with it; one derivative
    call reads a joint's several times (forces, velocities, accelerations).
    """

    def __init__(self, data: pin.Data):
        super().__init__()
        self.data = data

    def __missing__(self, joint: int) -> np.ndarray:
        rot = self[joint] = self.data.oMi[joint].rotation
        return rot


def local_motions(
    data: pin.Data, rows: FrameRows, *attrs: str, rots: Rotations | None = None
) -> tuple[np.ndarray, list[tuple[np.ndarray, np.ndarray]]]:
    """Per frame: rotation to world ``(k, 3, 3)``, and ``LOCAL`` motions at the frame.

    For each of ``data.v``/``data.a`` (``attrs``) its linear and angular parts ``(k, 3)``.
    """
    k = len(rows.frames)
    joint_rot = np.empty((k, 3, 3))
    motions = [np.empty((k, 6)) for _ in attrs]
    fields = [getattr(data, attr) for attr in attrs]
    rots = Rotations(data) if rots is None else rots
    for i, f in enumerate(rows.frames):
        joint_rot[i] = rots[f.joint]
        for motion, field in zip(motions, fields, strict=True):
            motion[i] = field[f.joint].vector
    p_rot, p_pos = rows.placements
    out = []
    for motion in motions:  # the motion at the frame, in its axes: Rₚᵀ (v + ω × p), Rₚᵀ ω
        lin = np.einsum("kba,kb->ka", p_rot, motion[:, :3] + _cross_rows(motion[:, 3:], p_pos))
        out.append((lin, np.einsum("kba,kb->ka", p_rot, motion[:, 3:])))
    return joint_rot @ p_rot, out


def _world_derivative(
    rot: np.ndarray, local: np.ndarray, d_local: np.ndarray, j_ang: np.ndarray
) -> np.ndarray:
    """``∂(R x_loc)/∂q = R ∂x_loc/∂q − [R x_loc]× J_ang`` per frame, ``(k, 3, nv)``.

    Pinocchio's ``LOCAL`` derivatives are true partial derivatives; its
    ``LOCAL_WORLD_ALIGNED`` ones are not (they lack the frame's rotation).
    """
    return rot @ d_local - _cross_columns(np.einsum("kab,kb->ka", rot, local), j_ang)


def velocity_dq(
    mech: Tree, data: pin.Data, rows: FrameRows, jacs: np.ndarray, rots: Rotations | None = None
) -> np.ndarray:
    """``∂(J x)/∂q`` of the rows, after ``computeForwardKinematicsDerivatives(q, x, 0)``."""
    k, nv = len(rows.frames), mech.nv
    if not k:
        return np.zeros((len(rows.combine), nv))
    dq = np.empty((k, 6, nv))
    for i, f in enumerate(rows.frames):
        dq[i] = pin.getFrameVelocityDerivatives(mech.model, data, f.joint, f.placement, pin.LOCAL)[
            0
        ]
    rot, ((lin, ang),) = local_motions(data, rows, "v", rots=rots)
    j_ang = jacs[:, 3:]
    d_lin = _world_derivative(rot, lin, dq[:, :3], j_ang)
    if rows.linear is not None:
        return rows.linear @ d_lin.reshape(-1, nv)
    out = np.concatenate([d_lin, _world_derivative(rot, ang, dq[:, 3:], j_ang)], axis=1)
    return rows.combine @ out.reshape(-1, nv)


def acceleration_derivatives(
    mech: Tree, data: pin.Data, rows: FrameRows, jacs: np.ndarray, rots: Rotations | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """``(∂/∂q, ∂/∂v)`` of the rows' classical acceleration ``J a + J̇ v``.

    After ``computeForwardKinematicsDerivatives(q, v, a)``. Per frame, the classical
    acceleration ``R c`` with ``c = a_loc + ω_loc × v_loc`` (linear) and ``R α_loc``
    (angular), differentiated from Pinocchio's ``LOCAL`` derivatives
    (``dc = da_loc + ω × dv_loc − v_loc × dω``).
    """
    k, nv = len(rows.frames), mech.nv
    if not k:
        return np.zeros((len(rows.combine), nv)), np.zeros((len(rows.combine), nv))
    vq, aq, av, aa = (np.empty((k, 6, nv)) for _ in range(4))
    for i, f in enumerate(rows.frames):
        vq[i], aq[i], av[i], aa[i] = pin.getFrameAccelerationDerivatives(
            mech.model, data, f.joint, f.placement, pin.LOCAL
        )
    rot, ((vlin, vang), (alin, aang)) = local_motions(data, rows, "v", "a", rots=rots)
    c = alin + _cross_rows(vang, vlin)
    cq = aq[:, :3] + _cross_columns(vang, vq[:, :3]) - _cross_columns(vlin, vq[:, 3:])
    cv = av[:, :3] + _cross_columns(vang, aa[:, :3]) - _cross_columns(vlin, aa[:, 3:])
    j_ang = jacs[:, 3:]
    lin_q, lin_v = _world_derivative(rot, c, cq, j_ang), rot @ cv
    if rows.linear is not None:
        return rows.linear @ lin_q.reshape(-1, nv), rows.linear @ lin_v.reshape(-1, nv)
    d_q = np.concatenate([lin_q, _world_derivative(rot, aang, aq[:, 3:], j_ang)], axis=1)
    d_v = np.concatenate([lin_v, rot @ av[:, 3:]], axis=1)
    return rows.combine @ d_q.reshape(-1, nv), rows.combine @ d_v.reshape(-1, nv)


def external_forces(
    data: pin.Data,
    frames: Sequence[Frame],
    wrenches: np.ndarray,
    njoints: int,
    rots: Rotations | None = None,
) -> pin.StdVec_Force:
    """Pinocchio's external forces (joint frames) of world wrenches ``(k, 6)`` on frames.

    The frames' forces in their joints' axes, ``Rᵀ f`` and ``p × Rᵀ f + Rᵀ t``, summed per
    joint in one pass (a ``pin.Force`` per joint, not per frame).
    """
    k = len(frames)
    joints = np.fromiter((f.joint for f in frames), dtype=int, count=k)
    rot = np.empty((k, 3, 3))
    pos = np.empty((k, 3))
    rots = Rotations(data) if rots is None else rots
    for i, f in enumerate(frames):
        rot[i] = rots[f.joint]
        pos[i] = f.placement.translation
    force = np.einsum("kba,kb->ka", rot, wrenches[:, :3])
    torque = _cross_rows(pos, force) + np.einsum("kba,kb->ka", rot, wrenches[:, 3:])
    total = np.zeros((njoints, 6))
    np.add.at(total, joints, np.hstack([force, torque]))
    fext = pin.StdVec_Force()
    zero = pin.Force.Zero()
    touched = set(joints.tolist())
    for j in range(njoints):
        fext.append(pin.Force(total[j]) if j in touched else zero)
    return fext


def rotation_term(jacs: np.ndarray, wrenches: np.ndarray) -> np.ndarray:
    """``Σ J_linᵀ [f]× J_ang + J_angᵀ [t]× J_ang`` over the frames, ``(nv, nv)``.

    ``Jᵀ W`` with ``W`` fixed in world axes differs in its ``q``-derivative from the same
    wrench fixed in the joint frame (which RNEA's derivatives hold) by this term
    (``LOCAL_WORLD_ALIGNED`` Jacobians at the frame): the world-fixed force turns against
    the frame as it rotates.
    """
    j_ang = jacs[:, 3:]
    f_x = _cross_columns(wrenches[:, :3], j_ang)
    out = np.einsum("kai,kaj->ij", jacs[:, :3], f_x)
    if np.any(wrenches[:, 3:]):  # point loops and feet carry forces only
        out += np.einsum("kai,kaj->ij", j_ang, _cross_columns(wrenches[:, 3:], j_ang))
    return out
