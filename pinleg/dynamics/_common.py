"""Shared pieces of the dynamics modules (internal)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pinocchio as pin
import scipy.linalg

from pinleg._cache import derived, per_model
from pinleg.exceptions import SingularConfiguration, UnknownName
from pinleg.kinematics import as_vector
from pinleg.mechanism import Mechanism


def check_state(mech: Mechanism, q: object, v: object, a: object | None = None) -> tuple:
    """Validate ``q (nq,)``, ``v (nv,)`` and optionally ``a (nv,)``."""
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
    mech: Mechanism, forces: Mapping[str, np.ndarray] | None
) -> list[tuple[int, np.ndarray]]:
    """``[(frame_id, F (3,))]`` from ``{foot: force in the world frame [N]}``."""
    if not forces:
        return []
    out = []
    for name, f in forces.items():
        (fid,) = foot_ids(mech, [name])
        out.append((fid, as_vector(f, 3, f"force on foot {name!r}")))
    return out


def independent_columns(mech: Mechanism) -> tuple[np.ndarray, np.ndarray]:
    """Columns of ``G`` (positions in ``independent_v``) of the actuators and free coordinates.

    The free coordinates are the passive independent ones (a floating base, a stance angle).
    Computed once per mechanism and kept with it (the arrays are read-only).
    """
    return derived(mech, "independent columns", lambda: _independent_columns(mech))


def _independent_columns(mech: Mechanism) -> tuple[np.ndarray, np.ndarray]:
    ind = list(mech.independent_v)
    act = np.array([ind.index(int(v)) for v in mech.actuated_v], dtype=int)
    free = np.array(
        [k for k, v in enumerate(ind) if v not in set(mech.actuated_v.tolist())], dtype=int
    )
    act.flags.writeable = free.flags.writeable = False
    return act, free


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


def has_mimic(model: pin.Model) -> bool:
    """Whether the model has mimic joints (Cassie's geared rotors); cached per live model."""
    return per_model(
        model, "has mimic", lambda: any("Mimic" in j.shortname() for j in model.joints)
    )


def mass_matrix(mech: Mechanism, q: np.ndarray) -> np.ndarray:
    """Joint-space inertia ``M(q)``, shape ``(nv, nv)`` [kg, kg·m, kg·m²].

    CRBA, except for models with mimic joints: there Pinocchio 4.1's CRBA disagrees with its
    RNEA and with the kinetic energy summed over the bodies (Cassie: 14.77 J against
    13.74 J for the same velocity), so ``M`` is built from RNEA columns
    ``M e_i = RNEA(q, 0, e_i) − RNEA(q, 0, 0)``, which agree with the body sum.
    """
    model, data = mech.model, mech.data
    if has_mimic(model):
        z = np.zeros(model.nv)
        g = pin.rnea(model, data, q, z, z).copy()
        m = np.column_stack([pin.rnea(model, data, q, z, e) - g for e in np.eye(model.nv)])
        return 0.5 * (m + m.T)
    m = pin.crba(model, data, q)
    return np.triu(m) + np.triu(m, 1).T


#: Relative singular-value cutoff of the minimum-norm constraint reactions.
REACTION_RCOND = 1e-10


def min_norm_reactions(jac: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Minimum-norm ``λ`` with ``Jᵀ λ = rhs`` (least squares if inconsistent).

    Directions of ``J`` with singular values below ``REACTION_RCOND · σ_max`` carry no
    reaction: they are redundant rows (exactly zero) or a nearly degenerate loop whose reaction
    is statically ill-determined. Inverse and forward dynamics use this one rule, so they
    report the same reactions.
    """
    return np.linalg.lstsq(jac.T, rhs, rcond=REACTION_RCOND)[0]


def max_abs(x: np.ndarray) -> float:
    """``max |x_i|`` (0 for an empty array): the scale of a velocity in tolerances."""
    return float(np.max(np.abs(x), initial=0.0))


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
