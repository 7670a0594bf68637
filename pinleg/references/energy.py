"""The quadruped paper's energy method: a closed chain's Lagrangian dynamics in its coordinates.

The quadruped paper (*Dynamics of a Hybrid Serial-Parallel Quadruped Bionic Robot*,
docs/references.md) derives its leg's dynamics in foot coordinates ``p`` from the energies of
its links: each body's CoM velocity and angular velocity are linear in ``ṗ`` (``v_C = G_C ṗ``,
``ω = G_ω ṗ``), so

    T = ½ ṗᵀ M(p) ṗ,   M = Σ_b (m_b G_Cᵀ G_C + G_ωᵀ I_C G_ω),   U = −Σ_b m_b gᵀ c_b,

and Lagrange's equations give ``M(p) p̈ + C(p, ṗ) ṗ + G(p) = F`` with ``G = ∂U/∂p`` and the
Coriolis and centrifugal force from the Christoffel symbols of ``M``,

    (C ṗ)_i = Σ_jk (∂M_ij/∂p_k − ½ ∂M_jk/∂p_i) ṗ_j ṗ_k.

This module codes that route for any closed chain with given independent coordinates
(:class:`Coordinates`), apart from pinleg's dynamics: it uses only the kinematics (closing the
loops, the loop-closure and coordinate Jacobians, Pinocchio's body Jacobians) and the bodies'
inertias (``model.inertias``, and ``model.armature`` as rotor inertia on its joint). The
velocity map ``q̇ = Γ(p) ṗ`` is solved from the loop-closure Jacobian and the coordinates'
Jacobian (no finite differences); ``G(p)`` follows from the CoM Jacobians by the chain rule;
only ``∂M/∂p`` is taken by central differences of ``M`` at re-closed configurations. The
joints' passive elements (springs, dampers, friction) are not part of it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from pinleg import kinematics as kin
from pinleg.exceptions import InvalidInput, SingularConfiguration
from pinleg.model.mechanism import Mechanism
from pinleg.numerics.linalg import LOOP_COND_MAX

#: Step of the central differences of ``M`` [unit of p]: 1e-5 m on a leg of decimetres keeps
#: the truncation (≈ (h/L)² ≈ 1e-8) and the round-off of loops closed to 1e-14 (≈ 1e-9) far
#: below a 1e-6 comparison.
STEP = 1e-5
#: Loop residual [m, rad] the re-closed configurations of the differences are solved to.
CLOSE_TOL = 1e-14


@dataclass(frozen=True)
class Coordinates:
    """Independent coordinates ``p = π(q)`` of a closed chain (``k`` of them).

    Attributes:
        position: ``π(q)``, shape ``(k,)``.
        jacobian: ``∂π/∂q`` acting on tangent velocities (``ṗ = J_π q̇``), shape ``(k, nv)``.
        configuration: ``q(p)`` near a guess, loops closed: ``(p, q_guess) → q``, shape ``(nq,)``.
        loop_jacobian: The loop-closure Jacobian at ``q`` (``J_loop q̇ = 0``), shape
            ``(n_rows, nv)``.
    """

    position: Callable[[np.ndarray], np.ndarray]
    jacobian: Callable[[np.ndarray], np.ndarray]
    configuration: Callable[[np.ndarray, np.ndarray], np.ndarray]
    loop_jacobian: Callable[[np.ndarray], np.ndarray]


def foot_coordinates(mech: Mechanism, foot: str | None = None) -> Coordinates:
    """The quadruped paper's coordinates: the foot point in world axes [m] (a 3-actuator leg).

    ``J_π`` is the foot frame's linear Jacobian (LOCAL_WORLD_ALIGNED, ``(3, nv)``); ``q(p)``
    is pinleg's inverse kinematics to the point, loops closed to :data:`CLOSE_TOL`.
    """
    name, fid = kin.foot_frame(mech, foot)
    model, data = mech.model, pin.Data(mech.model)

    def jacobian(q: np.ndarray) -> np.ndarray:
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        return pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)[:3]

    def configuration(p: np.ndarray, q_guess: np.ndarray) -> np.ndarray:
        return kin.assemble(mech, targets={name: p}, q_guess=q_guess, tol=CLOSE_TOL, foot_tol=1e-13)

    return Coordinates(
        position=lambda q: kin.foot_position(mech, q, name),
        jacobian=jacobian,
        configuration=configuration,
        loop_jacobian=lambda q: kin.loop_jacobian(mech, q),
    )


def joint_coordinates(mech: Mechanism) -> Coordinates:
    """The positions of the independent one-dof joints [m or rad], ordered as ``independent_v``.

    Raises:
        InvalidInput: An independent coordinate is not a one-dof joint's.
    """
    joints = {int(j.idx_v): j for j in mech.model.joints[1:] if j.nq == 1 and j.nv == 1}
    if any(int(i) not in joints for i in mech.independent_v):
        raise InvalidInput("joint_coordinates", "every independent coordinate a one-dof joint's")
    iq = np.array([joints[int(i)].idx_q for i in mech.independent_v], dtype=int)
    select = np.eye(mech.nv)[mech.independent_v]

    def configuration(p: np.ndarray, q_guess: np.ndarray) -> np.ndarray:
        q = np.array(q_guess, dtype=float)
        q[iq] = p
        return kin.assemble(mech, q_guess=q, tol=CLOSE_TOL)

    return Coordinates(
        position=lambda q: np.asarray(q, dtype=float)[iq],
        jacobian=lambda q: select,
        configuration=configuration,
        loop_jacobian=lambda q: kin.loop_jacobian(mech, q),
    )


def velocity_map(coords: Coordinates, q: np.ndarray) -> np.ndarray:
    """The closed chain's velocity map ``Γ(p)``: ``q̇ = Γ ṗ``, shape ``(nv, k)``.

    The unique solution of ``J_loop Γ = 0`` (the loops stay closed) and ``J_π Γ = I`` (the
    coordinates move as ``ṗ``); ``G_C = J_C Γ`` and ``G_ω = J_ω Γ`` for each body.

    Raises:
        SingularConfiguration: The stacked rows do not fix ``q̇`` (a singular pose, or
            coordinates that do not parameterise the chain).
    """
    jp = coords.jacobian(q)
    a = np.vstack([coords.loop_jacobian(q), jp])
    b = np.vstack([np.zeros((len(a) - len(jp), len(jp))), np.eye(len(jp))])
    s = np.linalg.svd(a, compute_uv=False)
    cond = float(s[0] / s[-1]) if len(s) >= a.shape[1] and s[-1] > 0 else float("inf")
    if cond > LOOP_COND_MAX:
        raise SingularConfiguration("the loop and coordinate rows", cond, LOOP_COND_MAX)
    return np.linalg.lstsq(a, b, rcond=None)[0]


def _body_jacobians(model: pin.Model, data: pin.Data, q: np.ndarray) -> list:
    """Each body's mass, CoM inertia, CoM Jacobian (world axes) and angular Jacobian (local)."""
    pin.computeJointJacobians(model, data, q)
    out = []
    for i in range(1, model.njoints):
        body = model.inertias[i]
        j = pin.getJointJacobian(model, data, i, pin.LOCAL)  # body twist, joint frame
        jc = j[:3] - pin.skew(body.lever) @ j[3:]  # v_C = v_O + ω × c
        out.append((body.mass, body.inertia, data.oMi[i].rotation @ jc, j[3:]))
    return out


def inertia(model: pin.Model, q: np.ndarray, g_map: np.ndarray) -> np.ndarray:
    """``M(p) = Σ_b (m_b G_Cᵀ G_C + G_ωᵀ I_C G_ω)`` (+ rotor armature), shape ``(k, k)``.

    Args:
        model: The tree whose inertias are summed.
        q: Configuration with closed loops, shape ``(nq,)``.
        g_map: The velocity map :func:`velocity_map`, shape ``(nv, k)``.
    """
    data = model.createData()
    m = g_map.T @ (np.asarray(model.armature)[:, None] * g_map)
    for mass, i_c, jc, jw in _body_jacobians(model, data, q):
        gc, gw = jc @ g_map, jw @ g_map
        m += mass * gc.T @ gc + gw.T @ i_c @ gw
    return 0.5 * (m + m.T)


def potential_energy(model: pin.Model, q: np.ndarray) -> float:
    """``U = −Σ_b m_b gᵀ c_b`` [J], ``c_b`` each body's CoM in the world frame."""
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    g = model.gravity.linear
    return -sum(
        model.inertias[i].mass * float(g @ (data.oMi[i].act(model.inertias[i].lever)))
        for i in range(1, model.njoints)
    )


def gravity(model: pin.Model, q: np.ndarray, g_map: np.ndarray) -> np.ndarray:
    """``G(p) = ∂U/∂p = −Σ_b m_b G_Cᵀ g`` [N or N·m], shape ``(k,)`` (the chain rule on ``U``)."""
    data = model.createData()
    g = model.gravity.linear
    out = np.zeros(g_map.shape[1])
    for mass, _, jc, _ in _body_jacobians(model, data, q):
        out -= mass * (jc @ g_map).T @ g
    return out


@dataclass(frozen=True)
class EnergyDynamics:
    """``M(p) p̈ + C(p, ṗ) ṗ + G(p) = F`` by the energy method, at one state.

    Attributes:
        M: Inertia in the coordinates, shape ``(k, k)`` [kg, kg·m², …].
        Cv: Coriolis and centrifugal force ``C(p, ṗ) ṗ``, shape ``(k,)``.
        gravity: ``G(p) = ∂U/∂p``, shape ``(k,)``.
        velocity_map: ``q̇ = Γ(p) ṗ``, shape ``(nv, k)``; its rows of the actuated joints are
            the paper's ``J_v`` (``q̇_act = J_v ṗ``).
    """

    M: np.ndarray
    Cv: np.ndarray
    gravity: np.ndarray
    velocity_map: np.ndarray


def energy_dynamics(
    model: pin.Model, coords: Coordinates, q: np.ndarray, pdot: np.ndarray, *, step: float = STEP
) -> EnergyDynamics:
    """The Lagrangian terms at ``q`` and ``ṗ``; ``∂M/∂p`` by central differences of step ``step``.

    Args:
        model: The tree whose inertias and gravity make the energies (its kinematics must be
            the one ``coords`` closes).
        coords: The independent coordinates.
        q: Configuration with closed loops, shape ``(nq,)``.
        pdot: ``ṗ``, shape ``(k,)``.
        step: Difference step in ``p``.
    """
    q = np.asarray(q, dtype=float)
    pdot = np.asarray(pdot, dtype=float)
    g_map = velocity_map(coords, q)
    k = g_map.shape[1]
    p = coords.position(q)
    dm = np.empty((k, k, k))  # dm[c] = ∂M/∂p_c
    for c in range(k):
        e = step * np.eye(k)[c]
        q_plus, q_minus = coords.configuration(p + e, q), coords.configuration(p - e, q)
        m_plus = inertia(model, q_plus, velocity_map(coords, q_plus))
        m_minus = inertia(model, q_minus, velocity_map(coords, q_minus))
        dm[c] = (m_plus - m_minus) / (2 * step)
    cv = np.einsum("cij,j,c->i", dm, pdot, pdot) - 0.5 * np.einsum("ijc,j,c->i", dm, pdot, pdot)
    return EnergyDynamics(
        M=inertia(model, q, g_map), Cv=cv, gravity=gravity(model, q, g_map), velocity_map=g_map
    )


def actuator_forces(
    dyn: EnergyDynamics,
    actuated_v: np.ndarray,
    pddot: np.ndarray,
    force: np.ndarray | None = None,
) -> np.ndarray:
    """The paper's inverse dynamics ``τ = J_v⁻ᵀ (M p̈ + C ṗ + G − F)``, shape ``(k,)``.

    ``J_v`` is the velocity map's rows ``actuated_v`` (virtual work: ``Fᵀ δp = τᵀ J_v δp``);
    ``F`` the external generalized force on the coordinates (for foot coordinates, the ground's
    force on the foot [N]).

    Raises:
        InvalidInput: ``actuated_v`` does not give ``k`` rows.
    """
    jv = dyn.velocity_map[np.asarray(actuated_v, dtype=int)]
    if jv.shape != dyn.M.shape:
        raise InvalidInput("actuated_v", f"{len(dyn.M)} actuated coordinates, got {len(jv)}")
    rhs = dyn.M @ np.asarray(pddot, dtype=float) + dyn.Cv + dyn.gravity
    if force is not None:
        rhs = rhs - np.asarray(force, dtype=float)
    return np.linalg.solve(jv.T, rhs)
