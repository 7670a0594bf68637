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

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from pinleg import kinematics as kin
from pinleg import loops as _loops
from pinleg.dynamics._common import check_state, foot_ids, mass_matrix, max_abs
from pinleg.exceptions import InvalidInput, PinlegError
from pinleg.mechanism import Mechanism


class ImpactInfeasible(PinlegError):
    """The impact constraints contradict each other.

    For example locked actuators on a fixed-base leg: its foot cannot stop without the
    actuators moving.
    """

    def __init__(self, residual: float):
        self.residual = float(residual)
        super().__init__(
            f"impact constraints cannot all hold (residual {self.residual:.3e} m/s): "
            "a fixed-base leg with locked actuators cannot stop its foot; use "
            "actuators='free' or a floating base"
        )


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


def impact(
    mech: Mechanism,
    q: np.ndarray,
    v_minus: np.ndarray,
    contacts: Sequence[str],
    restitution: float = 0.0,
    actuators: str = "locked",
) -> Impact:
    """Rigid impact of feet on the ground, loops kept closed.

    Args:
        mech: The mechanism.
        q: Configuration at impact (closed loops), shape ``(nq,)``.
        v_minus: Pre-impact velocity, shape ``(nv,)``.
        contacts: Feet that strike (3D point contacts).
        restitution: Coefficient ``e`` in ``[0, 1]`` of the contact normal and tangential
            velocities (0: perfectly inelastic, the seed 004 collision). It applies to the
            contact rows only: locked actuators hold their rates, which absorbs energy even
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
    if actuators not in ("locked", "free"):
        raise InvalidInput("actuators", f"'locked' or 'free', got {actuators!r}")
    model, data = mech.model, mech.data
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    fids = foot_ids(mech, contacts)
    jc = (
        np.vstack([pin.getFrameJacobian(model, data, f, pin.LOCAL_WORLD_ALIGNED)[:3] for f in fids])
        if fids
        else np.zeros((0, mech.nv))
    )
    jl = _loops.jacobian(model, data, mech.closures) if mech.closures else np.zeros((0, mech.nv))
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
    return Impact(
        v_plus=v_plus,
        contact_impulses=lam[:nc].reshape(-1, 3),
        loop_impulses=lam[nc : nc + nl],
        actuator_impulses=lam[nc + nl :] if actuators == "locked" else np.zeros(mech.n_act),
        kinetic_energy_loss=float(t_minus - t_plus),
    )


def swap_legs_three_link(q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Relabel the three-link biped after touchdown: the swing leg becomes the stance leg.

    In ``three_link_biped`` coordinates ``(stance, swing_hip, torso_hip)`` (stance absolute,
    the others relative to the stance leg), the new stance angle is the old swing leg's
    absolute angle, and the relative angles are re-measured from it:
    ``(θ1 + θ2, −θ2, θ3 − θ2)``; velocities map the same way (the map is linear). For the
    floating variant the base coordinates are kept.

    Args:
        q: Configuration, shape ``(3,)`` (pinned) or ``(5,)`` (floating, base first).
        v: Velocity of the same shape.
    """
    r = np.array([[1.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, -1.0, 1.0]])
    q, v = np.asarray(q, dtype=float), np.asarray(v, dtype=float)
    if q.shape != v.shape or q.shape not in ((3,), (5,)):
        raise InvalidInput("q, v", f"shapes {q.shape}, {v.shape}: expected (3,) or (5,)")
    base = len(q) - 3
    qn, vn = q.copy(), v.copy()
    qn[base:], vn[base:] = r @ q[base:], r @ v[base:]
    return qn, vn


@dataclass(frozen=True)
class PrescribedJump:
    """Impulses that make a mechanism follow a prescribed velocity jump ``v⁻ → v⁺``.

    Attributes:
        actuator_impulses: ``(Gᵀ M (v⁺ − v⁻))[actuators]`` [N·s or N·m·s], shape ``(n_act,)``.
        actuator_work: Work of those impulses, ``Λ · (q̇⁺ + q̇⁻) / 2`` [J], shape ``(n_act,)``.
        unbalanced: The part on the free coordinates no actuator delivers, ``(n_free,)``.
    """

    actuator_impulses: np.ndarray
    actuator_work: np.ndarray
    unbalanced: np.ndarray


def prescribed_jump(
    mech: Mechanism, q: np.ndarray, v_minus: np.ndarray, v_plus: np.ndarray
) -> PrescribedJump:
    """Actuator impulses for a velocity jump imposed by the actuators themselves.

    A gait whose foot velocity jumps at touchdown or lift-off (a swing curve ending at rest
    meeting a constant-velocity stance) asks the actuators for an impulse: with both
    velocities loop-consistent, ``M Δv = Jᵀ Λ`` projected on ``G`` gives the generalized impulse
    ``Gᵀ M Δv`` on the independent coordinates, of which the actuator entries are delivered by
    the actuators (no other impulsive force acts: the ground's share, if any, is not modelled).

    Args:
        mech: The mechanism.
        q: Configuration at the jump.
        v_minus: Velocity just before, loop-consistent.
        v_plus: Velocity just after, loop-consistent.
    """
    from pinleg.dynamics._common import independent_columns

    q, v_minus = check_state(mech, q, v_minus)
    _, v_plus = check_state(mech, q, v_plus)
    g = kin.velocity_basis(mech, q)
    imp = g.T @ (mass_matrix(mech, q) @ (v_plus - v_minus))
    act, free = independent_columns(mech)
    lam = imp[act]
    qd_mean = 0.5 * (v_plus + v_minus)[mech.actuated_v]
    return PrescribedJump(actuator_impulses=lam, actuator_work=lam * qd_mean, unbalanced=imp[free])


def unilateral_impact(
    mech: Mechanism,
    q: np.ndarray,
    v: np.ndarray,
    candidates: Sequence[str],
    restitution: float = 0.0,
    actuators: str = "free",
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
    from itertools import combinations

    candidates = tuple(candidates)
    for size in range(len(candidates), -1, -1):
        for feet in combinations(candidates, size):
            hit = impact(mech, q, v, list(feet), restitution, actuators)
            if feet and np.min(hit.contact_impulses[:, 2]) < -tol:
                continue
            rest = [f for f in candidates if f not in feet]
            if any(
                kin.foot_velocity(mech, q, hit.v_plus, f)[2] < -tol * max(1.0, max_abs(v))
                for f in rest
            ):
                continue
            return feet, hit
    raise NoConsistentImpact(candidates)


class NoConsistentImpact(PinlegError):
    """No set of striking feet gives pushing impulses while the other feet leave."""

    def __init__(self, candidates: Sequence[str]):
        self.candidates = tuple(candidates)
        super().__init__(
            f"no consistent impact of the feet {self.candidates}: every set of striking feet "
            "needs a pulling impulse or sends another foot into the ground"
        )
