"""Impact maps: touchdown with the loops kept closed, and the biped's relabelling.

A rigid impact at feet ``c`` changes the velocity by ``M Δv = Jᵀ Λ`` where the rows of ``J`` are
the contacts, the loops and (``actuators="locked"``) the actuated coordinates, and the
post-impact velocity satisfies

    J_c v⁺ = −e J_c v⁻,   J_loop v⁺ = 0,   Δv_act = 0 (locked actuators).

``Λ = (J M⁻¹ Jᵀ)⁺ b`` (minimum norm: redundant loop rows are harmless) gives the impulses at
the contacts, at every cut joint and at every actuator [N·s]. Pinocchio 4.1's
``impulseDynamics`` with constraint models leaves ``J_loop v⁺ ≠ 0`` on loop closures; this
map is checked against its raw-Jacobian overload where that is full rank.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from pinleg import kinematics as kin
from pinleg._api import keyword_only
from pinleg.dynamics._common import check_state, foot_ids, mass_matrix
from pinleg.dynamics.forward import RollingContact, SlidingFoot, rolling_rows
from pinleg.exceptions import ImpactInfeasible, InvalidInput, NoConsistentImpact, UnknownName
from pinleg.model import closures as _closures
from pinleg.model.mechanism import Mechanism
from pinleg.numerics.linalg import max_abs
from pinleg.types import ImpactActuators, check_choice


@dataclass(frozen=True)
class Impact:
    """Result of :func:`impact`.

    Attributes:
        v_plus: Post-impact velocity, shape ``(nv,)``.
        contact_impulses: Impulse of the ground on each foot, world axes [N·s],
            shape ``(n_contacts, 3)``.
        loop_impulses: Impulse that link2 exerts on link1 at each cut joint, world axes
            [N·s], stacked as the loop rows.
        actuator_impulses: Impulse each actuator delivers [N·s or N·m·s], shape ``(n_act,)``
            (zero with ``actuators="free"``).
        kinetic_energy_loss: ``T⁻ − T⁺`` [J] (≥ 0 for ``restitution ≤ 1``).
    """

    v_plus: np.ndarray
    contact_impulses: np.ndarray
    loop_impulses: np.ndarray
    actuator_impulses: np.ndarray
    kinetic_energy_loss: float


@keyword_only
def impact(
    mech: Mechanism,
    q: ArrayLike,
    v_minus: ArrayLike,
    *,
    contacts: Sequence[str | RollingContact | SlidingFoot],
    restitution: float = 0.0,
    actuators: ImpactActuators = "locked",
) -> Impact:
    """Rigid impact of feet on the ground, loops kept closed.

    Args:
        mech: The mechanism.
        q: Configuration at impact (closed loops), shape ``(nq,)``.
        v_minus: Pre-impact velocity, shape ``(nv,)``.
        contacts: Feet that strike: names (3D point contacts),
            :class:`~pinleg.dynamics.SlidingFoot` s (on a frictionless floor: only the normal
            velocity stops) or :class:`~pinleg.dynamics.RollingContact` s (a round foot or a
            wheel whose contact point stops, Remy et al.'s Eq. 4).
        restitution: Coefficient ``e`` in ``[0, 1]`` of the contact normal and tangential
            velocities (0: perfectly inelastic, the collision of Remy et al. 2012). It applies to
            the contact rows only: locked actuators hold their rates, which absorbs energy even
            at ``e = 1``.
        actuators: ``"locked"`` (stiff actuators: their rates do not jump, they take an
            impulse) or ``"free"`` (no impulsive actuator force).

    Raises:
        InvalidInput: Bad restitution or actuator mode.
        ImpactInfeasible: The constraints contradict each other.
    """
    q, v = check_state(mech, q, v_minus)
    if not 0.0 <= restitution <= 1.0:
        raise InvalidInput("restitution", f"must be in [0, 1], got {restitution}")
    check_choice("actuators", actuators, ImpactActuators)
    model, data = mech.model, mech.data
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    rows: list[np.ndarray] = []
    normals: list[np.ndarray | None] = []
    for c in contacts:
        if isinstance(c, RollingContact):
            rows.append(rolling_rows(model, data, c))
            normals.append(None)
        elif isinstance(c, SlidingFoot):
            (fid,) = foot_ids(mech, [c.foot])
            n = c.direction()
            rows.append(n @ pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)[:3])
            normals.append(n)
        else:
            (fid,) = foot_ids(mech, [c])
            rows.append(pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)[:3])
            normals.append(None)
    jc = np.vstack([np.atleast_2d(r) for r in rows]) if rows else np.zeros((0, mech.nv))
    jl = _closures.jacobian(model, data, mech.closures) if mech.closures else np.zeros((0, mech.nv))
    ja = np.eye(mech.nv)[mech.actuated_v] if actuators == "locked" else np.zeros((0, mech.nv))
    jac = np.vstack([jc, jl, ja])
    b = np.concatenate([-(1.0 + restitution) * (jc @ v), -(jl @ v), np.zeros(len(ja))])
    m = mass_matrix(mech, q)
    minv_jt = np.linalg.solve(m, jac.T)
    lam = np.linalg.pinv(jac @ minv_jt, rcond=1e-12) @ b
    v_plus = v + minv_jt @ lam
    target = np.concatenate([-restitution * (jc @ v), np.zeros(len(jl)), ja @ v])
    residual = float(np.max(np.abs(jac @ v_plus - target), initial=0.0))
    if residual > 1e-8 * max(1.0, float(np.max(np.abs(v)))):
        raise ImpactInfeasible(residual)
    nc, nl = len(jc), len(jl)
    t_minus = 0.5 * v @ m @ v
    t_plus = 0.5 * v_plus @ m @ v_plus
    per_contact, row = [], 0
    for normal in normals:  # a sliding foot's one row, as a 3-vector along its normal
        per_contact.append(lam[row : row + 3] if normal is None else lam[row] * normal)
        row += 3 if normal is None else 1
    return Impact(
        v_plus=v_plus,
        contact_impulses=np.reshape(per_contact, (-1, 3)),
        loop_impulses=lam[nc : nc + nl],
        actuator_impulses=lam[nc + nl :] if actuators == "locked" else np.zeros(mech.n_act),
        kinetic_energy_loss=float(t_minus - t_plus),
    )


@keyword_only
def unilateral_impact(
    mech: Mechanism,
    q: ArrayLike,
    v: ArrayLike,
    *,
    candidates: Sequence[str],
    restitution: float = 0.0,
    actuators: ImpactActuators = "free",
    tol: float = 1e-9,
) -> tuple[tuple[str, ...], Impact]:
    """A rigid impact where each candidate foot either takes a pushing impulse or leaves.

    Moreau's inelastic impact with unilateral contacts: the feet ``A`` that strike take
    impulses whose vertical component is ``≥ 0`` and come to rest (no slip), every other
    candidate leaves with a vertical velocity ``≥ 0``. The subsets of ``candidates`` are tried
    from the largest down; the first that satisfies both is the answer.

    Args:
        mech: The mechanism.
        q: Configuration at impact, shape ``(nq,)``.
        v: Pre-impact velocity, shape ``(nv,)`` [m/s, rad/s].
        candidates: Feet at the ground that may strike.
        restitution: Coefficient ``e`` in ``[0, 1]``.
        actuators: ``"free"`` or ``"locked"`` (see :func:`impact`).
        tol: Slack on the sign tests: impulses [N·s], and velocities [m/s] relative to
            ``max(1, max |v|)``.

    Returns:
        The striking feet and their :class:`~pinleg.dynamics.Impact`.

    Raises:
        ImpactInfeasible: No subset satisfies the conditions.
    """
    q, v = check_state(mech, q, v)
    from itertools import combinations

    candidates = tuple(candidates)
    for size in range(len(candidates), -1, -1):
        for feet in combinations(candidates, size):
            hit = impact(
                mech, q, v, contacts=list(feet), restitution=restitution, actuators=actuators
            )
            if feet and np.min(hit.contact_impulses[:, 2]) < -tol:
                continue
            rest = [f for f in candidates if f not in feet]
            if any(
                kin.foot_velocity(mech, q, hit.v_plus, foot=f)[2] < -tol * max(1.0, max_abs(v))
                for f in rest
            ):
                continue
            return feet, hit
    raise NoConsistentImpact(candidates)


def _relabel_indices(
    mech: Mechanism, joints: Sequence[str], matrix: ArrayLike
) -> tuple[list[int], list[int], np.ndarray]:
    names = list(mech.model.names)
    iq, iv = [], []
    for jn in joints:
        if jn not in names:
            raise UnknownName("joint", jn, names[1:], mech.name)
        j = mech.model.joints[names.index(jn)]
        if j.nq != 1 or j.nv != 1:
            raise InvalidInput("joints", f"{jn!r} is not a one-dof joint")
        iq.append(j.idx_q)
        iv.append(j.idx_v)
    r = np.asarray(matrix, dtype=float)
    if r.shape != (len(joints), len(joints)):
        raise InvalidInput("matrix", f"shape {r.shape}, expected ({len(joints)}, {len(joints)})")
    return iq, iv, r


def relabel_matrix(mech: Mechanism, joints: Sequence[str], matrix: ArrayLike) -> np.ndarray:
    """:func:`linear_relabel` as one matrix on ``v`` (identity off ``joints``), ``(nv, nv)``.

    For models with ``nq == nv`` (every joint one-dof) it maps ``q`` too.
    """
    _, iv, r = _relabel_indices(mech, joints, matrix)
    out = np.eye(mech.nv)
    out[np.ix_(iv, iv)] = r
    return out


@keyword_only
def mirror_relabel(
    mech: Mechanism, joints: Sequence[str], matrix: ArrayLike, *, base: str | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """The left-right relabelling of a 3-D robot with a floating base: ``(R_q, R_v)``.

    The one-dof ``joints`` map by ``matrix`` (a left joint onto its right twin, with the sign
    their axes need), and the free-flyer ``base`` (the root free-flyer by default) is
    mirrored across the world x-z plane: its position ``(x, y, z) → (x, −y, z)``, its
    quaternion ``(q_x, q_y, q_z, q_w) → (−q_x, q_y, −q_z, q_w)`` (the rotation ``M R M``
    with ``M = diag(1, −1, 1)``), its local velocity ``(v, ω) → (M v, −M ω)``. ``R_q`` acts
    on the raw coordinates ``(nq, nq)``, ``R_v`` on velocities ``(nv, nv)``; a
    :class:`~pinleg.optimize.collocation.ImpactJoin` takes the pair as its ``relabel``.

    Raises:
        UnknownName: A joint the model does not have.
        InvalidInput: A joint that is not one-dof, ``matrix`` of the wrong shape, or no
            free-flyer ``base``.
    """
    iq, iv, r = _relabel_indices(mech, joints, matrix)
    model = mech.model
    rq, rv = np.eye(mech.nq), np.eye(mech.nv)
    rq[np.ix_(iq, iq)] = r
    rv[np.ix_(iv, iv)] = r
    flyers = [j for j in range(1, model.njoints) if "FreeFlyer" in model.joints[j].shortname()]
    if base is not None:
        if not model.existJointName(base):
            raise UnknownName("joint", base, list(model.names)[1:], mech.name)
        flyers = [j for j in flyers if j == model.getJointId(base)]
    if not flyers:
        raise InvalidInput("base", f"{mech.name} has no free-flyer {base or ''}".rstrip())
    jm = model.joints[flyers[0]]
    q0, v0 = jm.idx_q, jm.idx_v
    rq[q0 : q0 + 7, q0 : q0 + 7] = np.diag([1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0])
    rv[v0 : v0 + 6, v0 : v0 + 6] = np.diag([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])
    return rq, rv


@keyword_only
def mirror_twins(
    mech: Mechanism,
    twins: Mapping[str, str],
    *,
    base: str | None = None,
    tol: float = 1e-9,
) -> tuple[np.ndarray, np.ndarray]:
    """The left-right relabelling of a mirror-symmetric robot, found from its joint names.

    ``twins`` maps name prefixes onto their mirror twins (``{"FL_": "FR_", "HL_": "HR_"}``):
    every one-dof joint ``FL_x`` swaps with ``FR_x``, and each pair's sign is measured rather
    than assumed. At the neutral configuration a joint's motion (its spatial Jacobian column
    in world axes, ``(v, ω)``) mirrored across the x-z plane is ``(M v, −M ω)``,
    ``M = diag(1, −1, 1)``; its twin's motion must be that times ``+1`` or ``−1`` (axes
    built mirrored or the same way). A one-dof joint of no pair (on the plane of symmetry)
    maps onto itself with its own sign. A ball joint (Cassie's pitch rods) swaps with its
    twin the same way, its three columns by a measured diagonal ``D`` of signs with
    ``det D = +1`` (the rotation ``D R D`` of the twin's frame: its quaternion's vector part
    times ``D``, its velocity times ``D``). The result is :func:`mirror_relabel`'s pair
    ``(R_q, R_v)`` with those signs, for an :class:`~pinleg.optimize.collocation.ImpactJoin`.

    Args:
        mech: The robot.
        twins: Name prefixes onto their twins' (one direction; the swap is both ways).
        base: The free-flyer mirrored across the x-z plane (default: the root free-flyer).
        tol: How closely a twin's motion must match the mirrored one (relative): a robot
            file whose numbers are rounded (Cassie's SDF: 1e-5) needs a looser one.

    Raises:
        InvalidInput: No joint with a prefix, a joint without its twin, a twin that is not its
            mirror image (signs fitting no way to ``tol``, relative), or a joint of more than
            one dof besides the free-flyer ``base`` and the paired ball joints.
        UnknownName: A ``base`` the model does not have (:func:`mirror_relabel`).
    """
    model = mech.model
    signs = _MirrorSigns(mech, tol)
    names = {model.names[j]: j for j in range(1, model.njoints) if _kind(model, j) != "other"}
    pairs: list[tuple[str, str]] = []
    for a in names:
        prefix = next((p for p in twins if a.startswith(p)), None)
        if prefix is None:
            continue
        b = twins[prefix] + a[len(prefix) :]
        if b not in names:
            raise InvalidInput("twins", f"{mech.name}: joint {a!r} has no twin {b!r}")
        if _kind(model, names[b]) != _kind(model, names[a]):
            raise InvalidInput(
                "twins", f"{mech.name}: joint {a!r} and its twin {b!r} are not the same kind"
            )
        pairs.append((a, b))
    if not pairs:
        raise InvalidInput(
            "twins", f"{mech.name}: no one-dof or ball joint starts with {list(twins)}"
        )
    paired = {n for pair in pairs for n in pair}
    _check_mirror_joints(mech, paired, base)
    ones = [(a, b) for a, b in pairs if _kind(model, names[a]) == "one"]
    alone = [n for n in names if n not in paired and _kind(model, names[n]) == "one"]
    k = len(ones)
    matrix = np.zeros((2 * k + len(alone),) * 2)
    d = np.diag([signs(a, b)[0] for a, b in ones])
    matrix[:k, k : 2 * k] = d
    matrix[k : 2 * k, :k] = d
    for i, n in enumerate(alone):
        matrix[2 * k + i, 2 * k + i] = signs(n, n)[0]
    joints = [a for a, _ in ones] + [b for _, b in ones] + alone
    rq, rv = mirror_relabel(mech, joints, matrix, base=base)
    for a, b in pairs:
        if _kind(model, names[a]) == "ball":
            ja, jb = model.joints[names[a]], model.joints[names[b]]
            s = signs(a, b)
            for x, y in ((ja, jb), (jb, ja)):
                rq[x.idx_q : x.idx_q + 4] = 0.0
                rq[x.idx_q : x.idx_q + 4, y.idx_q : y.idx_q + 4] = np.diag([*s, 1.0])
                rv[x.idx_v : x.idx_v + 3] = 0.0
                rv[x.idx_v : x.idx_v + 3, y.idx_v : y.idx_v + 3] = np.diag(s)
    return rq, rv


def _kind(model: pin.Model, j: int) -> str:
    """``"one"`` (one-dof), ``"ball"`` (a quaternion ball joint) or ``"other"``."""
    jm = model.joints[j]
    if jm.nv == 1 and jm.nq == 1:
        return "one"
    if jm.nq == 4 and jm.nv == 3 and "Spherical" in jm.shortname():
        return "ball"
    return "other"


def _check_mirror_joints(mech: Mechanism, paired: set[str], base: str | None) -> None:
    """Refuse a joint :func:`mirror_twins` cannot map: more than one dof, unpaired, not the base."""
    model = mech.model
    for j in range(1, model.njoints):
        flyer = "FreeFlyer" in model.joints[j].shortname() and base in (None, model.names[j])
        ok = _kind(model, j) == "one" or (_kind(model, j) == "ball" and model.names[j] in paired)
        if model.joints[j].nv and not (ok or flyer):
            raise InvalidInput(
                "twins",
                f"{mech.name}: joint {model.names[j]!r} is neither one-dof, a paired ball "
                "nor the base",
            )


class _MirrorSigns:
    """The signs that map a joint's motion, mirrored across the x-z plane, onto its twin's."""

    flip = np.diag([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])

    def __init__(self, mech: Mechanism, tol: float):
        self.mech, self.tol = mech, tol
        self.data = mech.model.createData()
        pin.computeJointJacobians(mech.model, self.data, pin.neutral(mech.model))

    def motion(self, name: str) -> np.ndarray:
        model = self.mech.model
        j = model.getJointId(name)
        jm = model.joints[j]
        return pin.getJointJacobian(model, self.data, j, pin.WORLD)[:, jm.idx_v : jm.idx_v + jm.nv]

    def __call__(self, a: str, b: str) -> np.ndarray:
        """Per column of ``b``, ``+1`` or ``−1`` (a ball's three with a positive product)."""
        mirrored, twin = self.flip @ self.motion(a), self.motion(b)
        scale = max(np.abs(twin).max(), 1.0)
        d = np.sign(np.diag(np.linalg.lstsq(mirrored, twin, rcond=None)[0]))
        fits = np.all(d != 0) and np.abs(twin - mirrored * d).max() <= self.tol * scale
        if fits and (len(d) == 1 or np.prod(d) > 0):
            return d
        what = "is not the mirror image of" if a != b else "is not mirror-symmetric about"
        plane = "itself" if a == b else repr(a)
        raise InvalidInput("twins", f"{self.mech.name}: joint {b!r} {what} {plane} (the x-z plane)")


def linear_relabel(
    mech: Mechanism, joints: Sequence[str], matrix: ArrayLike
) -> Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """A reset map that relabels the legs linearly: ``q⁺[j] = R q⁻[j]``, ``v⁺[j] = R v⁻[j]``.

    After a walker's impact the swing leg becomes the stance leg; for a planar biped in
    relative coordinates the new coordinates are a linear map of the old ones. The map of a
    bundled robot is stated in its ``robot.toml`` (``[robot.relabel]``, for example
    ``three_link_biped``'s stance/swing swap).

    Args:
        mech: The mechanism.
        joints: Names of the one-dof joints the map acts on (their coordinates, in order).
        matrix: ``R``, shape ``(len(joints), len(joints))``.

    Returns:
        ``(q, v) -> (q⁺, v⁺)``; every other coordinate is kept.

    Raises:
        UnknownName: A joint the model does not have.
        InvalidInput: A joint that is not one-dof, or ``R`` of the wrong shape.
    """
    iq, iv, r = _relabel_indices(mech, joints, matrix)

    def relabel(q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        qn, vn = check_state(mech, q, v)
        qn, vn = qn.copy(), vn.copy()
        qn[iq], vn[iv] = r @ qn[iq], r @ vn[iv]
        return qn, vn

    return relabel
