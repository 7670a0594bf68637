"""Energetics: kinetic and potential energy, actuator and electrical power, work."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from pinleg.dynamics._common import check_state, mass_matrix
from pinleg.exceptions import InvalidInput, NoDriveModel
from pinleg.model.mechanism import Mechanism
from pinleg.model.mimic import has_mimic


def kinetic_energy(mech: Mechanism, q: ArrayLike, v: ArrayLike) -> float:
    """Kinetic energy ``½ vᵀ M(q) v`` [J] (with the joints' armature in ``M``).

    From the mass matrix for models with mimic joints (which ``computeKineticEnergy``
    refuses) and with armature, which Pinocchio 4.1's ``computeKineticEnergy`` leaves out
    on some joint types (``RevoluteUnaligned``) while CRBA keeps it on all.
    """
    q, v = check_state(mech, q, v)
    if has_mimic(mech.model) or mech.passive.armature.any():
        return float(0.5 * v @ mass_matrix(mech, q) @ v)
    return float(pin.computeKineticEnergy(mech.model, mech.data, q, v))


def potential_energy(mech: Mechanism, q: ArrayLike) -> float:
    """Gravitational potential energy ``−m gᵀ c`` [J] (model gravity, zero at the origin).

    For models with mimic joints (which ``computePotentialEnergy`` refuses) it is the sum
    over the bodies, ``−Σ m_i gᵀ c_i``, from the placements.
    """
    q, _ = check_state(mech, q, np.zeros(mech.nv))
    model, data = mech.model, mech.data
    if has_mimic(model):
        pin.forwardKinematics(model, data, q)
        g = np.asarray(model.gravity.linear)
        return float(
            -sum(
                model.inertias[j].mass * g @ data.oMi[j].act(model.inertias[j].lever)
                for j in range(1, model.njoints)
            )
        )
    return float(pin.computePotentialEnergy(model, data, q))


def spring_energy(mech: Mechanism, q: ArrayLike) -> float:
    """Energy stored in the joints' springs, ``Σ ½ k (q − q_ref)²`` [J] (0 without springs).

    The springs are :attr:`Mechanism.passive <pinleg.model.mechanism.Mechanism.passive>`'s.
    """
    q, _ = check_state(mech, q, np.zeros(mech.nv))
    return float(mech.passive.energy(q))


def dissipated_power(mech: Mechanism, v: ArrayLike) -> float:
    """Power the joints' dampers and friction take out of the motion, ``≥ 0`` [W]."""
    _, v = check_state(mech, mech.q0, v)
    return float(mech.passive.dissipation(v))


def mechanical_energy(mech: Mechanism, q: ArrayLike, v: ArrayLike) -> float:
    """Kinetic plus potential energy (gravity and the joints' springs) [J]."""
    return kinetic_energy(mech, q, v) + potential_energy(mech, q) + spring_energy(mech, q)


def actuator_power(tau_act: np.ndarray, qd_act: np.ndarray) -> np.ndarray:
    """Mechanical power of each actuator ``τ q̇`` [W], same shape as the inputs."""
    tau, qd = np.asarray(tau_act, dtype=float), np.asarray(qd_act, dtype=float)
    if tau.shape != qd.shape:
        raise InvalidInput("actuator_power", f"shapes {tau.shape} and {qd.shape} differ")
    return tau * qd


@dataclass(frozen=True)
class Work:
    """Work of each actuator over a trajectory [J], each of shape ``(n_act,)``.

    Attributes:
        net: ``∫ P dt``.
        positive: ``∫ max(P, 0) dt``.
        negative: ``∫ min(P, 0) dt`` (≤ 0).
        absolute: ``∫ |P| dt``.
    """

    net: np.ndarray
    positive: np.ndarray
    negative: np.ndarray
    absolute: np.ndarray


def work(t: np.ndarray, power: np.ndarray) -> Work:
    """Integrate sampled actuator power ``(N, n_act)`` [W] over times ``(N,)`` [s].

    The trapezoid rule; the positive and negative parts are integrated exactly on each
    interval where the power changes sign (linear interpolation), so that
    ``positive + negative = net`` holds to rounding.
    """
    t = np.asarray(t, dtype=float)
    p = np.asarray(power, dtype=float)
    if p.ndim == 1:
        p = p[:, None]
    if t.ndim != 1 or len(t) != len(p) or len(t) < 2:
        raise InvalidInput("work", f"times {t.shape} and power {p.shape} do not match")
    dt = np.diff(t)[:, None]
    p0, p1 = p[:-1], p[1:]
    net = np.sum(0.5 * (p0 + p1) * dt, axis=0)
    # positive part of a linear segment from p0 to p1 over dt
    same = p0 * p1 >= 0
    pos_same = np.where(p0 + p1 > 0, 0.5 * (p0 + p1) * dt, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        frac = np.where(same, 0.0, p0 / (p0 - p1))  # fraction of dt before the crossing
    pos_cross = np.where(p0 > 0, 0.5 * p0 * frac * dt, 0.5 * p1 * (1 - frac) * dt)
    positive = np.sum(np.where(same, pos_same, pos_cross), axis=0)
    negative = net - positive
    return Work(net=net, positive=positive, negative=negative, absolute=positive - negative)


def electrical_power(
    mech: Mechanism,
    tau_act: ArrayLike,
    qd_act: ArrayLike,
    qdd_act: ArrayLike | None = None,
) -> np.ndarray:
    """Electrical power each stiffly driven actuator draws [W], shape like ``tau_act``.

    For actuators whose description gives a DC motor (:attr:`Mechanism.drives`, Remy et al.'s
    Eq. 7-9): with the transmission's reduction ``n`` (actuator speed ``n q̇``, force
    ``τ/n``, ROS's convention), the motor's force adds its rotor's ``ü j_unsc/u̇_max²``
    (``qdd_act`` given), and the power is ``F u̇`` plus the copper losses; negative power is
    regenerated. Samples over the motor's limits raise
    :class:`~pinleg.exceptions.DriveLimitExceeded`.

    Args:
        mech: The mechanism.
        tau_act: Actuator forces [N or N·m], ``(n_act,)`` or ``(N, n_act)``.
        qd_act: Actuator coordinate rates [m/s or rad/s], the same shape.
        qdd_act: Their accelerations (for the rotor's inertia), the same shape; ``None``
            ignores the rotor.

    Raises:
        NoDriveModel: An actuator without a motor model (nothing is made up), or one whose
            motor drives a series elastic spring (its motor moves as ``u``, not as the joint:
            the SEA models compute that power).
        InvalidInput: Shapes that do not match ``n_act``.
    """
    tau = np.asarray(tau_act, dtype=float)
    qd = np.asarray(qd_act, dtype=float)
    if tau.shape != qd.shape or tau.shape[-1:] != (mech.n_act,):
        raise InvalidInput(
            "electrical_power", f"shapes {tau.shape}, {qd.shape}; need (..., {mech.n_act})"
        )
    qdd = np.zeros_like(tau) if qdd_act is None else np.asarray(qdd_act, dtype=float)
    if qdd.shape != tau.shape:
        raise InvalidInput("qdd_act", f"shape {qdd.shape}, expected {tau.shape}")
    missing = [a for a in mech.actuators if a not in mech.drives or mech.drives[a].motor is None]
    sprung = [a for a in mech.actuators if a in mech.drives and mech.drives[a].spring is not None]
    if missing or sprung:
        raise NoDriveModel(
            mech.name,
            "electrical power",
            f"actuators without a DC motor model: {missing}"
            if missing
            else f"actuators behind series elastic springs (their motors move as u): {sprung}",
        )
    out = np.empty_like(tau)
    for i, name in enumerate(mech.actuators):
        drive = mech.drives[name]
        motor, n = drive.motor, drive.reduction
        assert motor is not None
        speed = n * qd[..., i]
        force = motor.motor_force(tau[..., i] / n, n * qdd[..., i])
        motor.check(force, speed, name)
        out[..., i] = motor.electrical_power(force, speed)
    return out
