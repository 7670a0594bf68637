"""Shared pieces of the dynamics modules (internal)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from pinleg.exceptions import InvalidInput, UnknownName
from pinleg.model.mechanism import Mechanism
from pinleg.numerics.checks import as_vector
from pinleg.numerics.linalg import symmetric_from_upper


def check_state(
    mech: Mechanism, q: ArrayLike, v: ArrayLike, a: ArrayLike | None = None
) -> tuple[np.ndarray, ...]:
    """Validate ``q (nq,)``, ``v (nv,)`` and optionally ``a (nv,)``; float arrays out.

    Raises:
        InvalidInput: Wrong shape, NaN or inf.
    """
    out = [as_vector(q, mech.nq, "q"), as_vector(v, mech.nv, "v")]
    if a is not None:
        out.append(as_vector(a, mech.nv, "a"))
    return tuple(out)


def foot_ids(mech: Mechanism, feet: Sequence[str]) -> list[int]:
    """Frame ids of foot names (raises ``UnknownName`` listing the feet)."""
    out = []
    for f in feet:
        if f not in mech.feet:
            raise UnknownName("foot", f, mech.feet, mech.name)
        out.append(int(mech.model.getFrameId(f)))
    return out


def foot_forces(
    mech: Mechanism, forces: Mapping[str, ArrayLike] | ArrayLike | None
) -> list[tuple[int, np.ndarray]]:
    """``[(frame_id, F (3,) or (6,))]`` from ``{foot: force in the world frame}``.

    A foot force is a 3-vector [N] at the foot frame's origin, or a 6-vector wrench: force
    [N] then torque [N·m], world axes, about the foot frame's origin (a flat foot, a
    parallel ankle's sole). A one-foot mechanism also takes it alone.

    Raises:
        InvalidInput: Not a mapping (or, with one foot, not a 3-vector).
        UnknownName: A foot the mechanism does not have.
    """
    if forces is None:
        return []
    if not isinstance(forces, Mapping):
        if len(mech.feet) != 1:
            raise InvalidInput(
                "foot forces", f"a mapping {{foot: F (3,)}} over the feet {list(mech.feet)}"
            )
        forces = {mech.feet[0]: forces}
    out = []
    for name, f in forces.items():
        (fid,) = foot_ids(mech, [name])
        size = np.size(f)
        what = f"force on foot {name!r} (3: force [N]; 6: force [N], torque [N·m])"
        out.append((fid, as_vector(f, 6 if size == 6 else 3, what)))
    return out


def generalized_foot_forces(
    mech: Mechanism, data: pin.Data, q: np.ndarray, forces: list[tuple[int, np.ndarray]]
) -> np.ndarray:
    """``Σ J_footᵀ F``: the generalized force [N or N·m] of forces on feet, shape ``(nv,)``.

    ``forces`` as :func:`foot_forces` returns them (world axes, at the foot frame origins);
    ``J_foot`` is the foot frame's Jacobian in ``LOCAL_WORLD_ALIGNED``, its linear rows for a
    force and all six for a wrench.
    """
    out = np.zeros(mech.nv)
    if not forces:
        return out
    pin.computeJointJacobians(mech.model, data, q)
    pin.updateFramePlacements(mech.model, data)
    for fid, f in forces:
        jac = pin.getFrameJacobian(mech.model, data, fid, pin.LOCAL_WORLD_ALIGNED)
        out += jac[: len(f)].T @ f
    return out


def wrench_in_joint(
    data: pin.Data,
    joint: int,
    point: np.ndarray,
    force: np.ndarray,
    torque: np.ndarray | None = None,
) -> pin.Force:
    """A world force [N] (and torque [N·m]) at a world point, as a Force in the joint frame."""
    tau = np.cross(point, force) + (np.zeros(3) if torque is None else torque)
    return data.oMi[joint].actInv(pin.Force(force, tau))


def mass_matrix(mech: Mechanism, q: np.ndarray) -> np.ndarray:
    """Joint-space inertia ``M(q)`` by CRBA, shape ``(nv, nv)`` [kg, kg·m, kg·m²].

    Mimic joints included (Cassie's geared rotors): CRBA agrees with RNEA and with the
    kinetic energy summed over the bodies on every bundled robot and Cassie
    (``tests/test_dynamics.py``), given joints in depth-first order, which
    :func:`~pinleg.model.mechanism.build_mechanism` requires.
    """
    model, data = mech.model, mech.data
    return symmetric_from_upper(pin.crba(model, data, q).copy())
