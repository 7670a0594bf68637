"""Simulation of the closed-chain dynamics: error-controlled integration, loops kept closed.

:func:`simulate` samples the motion every ``dt``. Between two samples it integrates
``q̇ = v``, ``v̇ = a(t, q, v)`` (the prepared forward dynamics, :class:`ForwardSolver`) with
scipy's ``solve_ivp`` and its DOP853 method (an 8th-order Runge-Kutta pair with error
control: the step is refined where the motion needs it, for example near a parallel
singularity), in local coordinates on the configuration manifold: ``q(t) = q_k ⊕ δ(t)``
with ``δ̇ = (∂(q_k ⊕ δ)/∂δ)⁻¹ v`` (Pinocchio's ``dIntegrate``; the identity for joints whose
configuration is a vector). At each sample the state is projected back onto the loops with
a tolerance matched to the integrator's, **without** enforcing joint limits (see below),
and the projection's correction is reported.

Reported with the motion (:class:`Simulation`): the loop drift the projection removed,
the mechanical energy and the actuator work at every sample (so ``E − E₀ − W`` is the
integration's energy error; zero for an exact solution, since loops and held contacts do no
work), and every sample where a one-dof joint lies beyond its limits (the dynamics, like
Pinocchio's, ignores joint limits; they are reported, not enforced).

A run that fails (a singular pose the projection cannot close, non-finite accelerations)
raises :class:`~pinleg.exceptions.SimulationFailed` carrying everything computed up to the
failure and the cause.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
import scipy.integrate
from numpy.typing import ArrayLike

from pinleg import kinematics as kin
from pinleg.dynamics._common import check_state
from pinleg.dynamics.energy import mechanical_energy
from pinleg.dynamics.forward import Contact, forward_solver
from pinleg.dynamics.integrate import TorqueFn, project_onto_loops, torque_law
from pinleg.exceptions import InvalidInput, PinlegError, SimulationFailed
from pinleg.model.mechanism import Mechanism
from pinleg.numerics.lsq import bounded_v

#: Default relative and absolute tolerances of the integrator (per step, on q and v).
RTOL = 1e-9
ATOL = 1e-10


@dataclass(frozen=True)
class LimitContact:
    """A joint found beyond one of its position limits at a sample.

    Attributes:
        t: Time of the sample [s].
        joint: Joint name.
        value: Its coordinate [rad or m].
        bound: The limit it passed [rad or m].
    """

    t: float
    joint: str
    value: float
    bound: float


@dataclass(frozen=True)
class Simulation:
    """A simulated trajectory.

    Attributes:
        t: Times [s], shape ``(N,)``.
        q: Configurations, shape ``(N, nq)``.
        v: Velocities, shape ``(N, nv)``.
        tau_act: Actuator forces at each sample [N or N·m], shape ``(N, n_act)``.
        position_drift: Max loop residual removed by the projection at each sample [m],
            shape ``(N,)``.
        velocity_drift: Max ``|J v|`` removed at each sample [m/s], shape ``(N,)``.
        energy: Mechanical energy (kinetic plus gravitational) at each sample [J], ``(N,)``.
        work: Work done by the actuators since the start [J], shape ``(N,)`` (their power
            ``τ · q̇_act`` integrated with the motion, to the integrator's tolerance).
        limit_contacts: The samples at which a joint lies beyond its limits.
        evaluations: Accelerations the integrator computed (its right-hand-side calls; DOP853
            takes 12 per step, so about ``evaluations / 12`` steps).
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    tau_act: np.ndarray
    position_drift: np.ndarray
    velocity_drift: np.ndarray
    energy: np.ndarray = field(default_factory=lambda: np.zeros(0))
    work: np.ndarray = field(default_factory=lambda: np.zeros(0))
    limit_contacts: tuple[LimitContact, ...] = ()
    evaluations: int = 0

    @property
    def energy_error(self) -> np.ndarray:
        """``E − E₀ − W`` at each sample [J]: the energy the integration made or lost."""
        if not len(self.energy):
            return np.zeros(0)
        return self.energy - self.energy[0] - self.work

    @property
    def energy_drift(self) -> float:
        """``max |E − E₀ − W|`` [J] over the run."""
        return float(np.max(np.abs(self.energy_error), initial=0.0))


def _check_times(duration: float, dt: float) -> int:
    if not (math.isfinite(duration) and duration >= 0):
        raise InvalidInput("duration", f"a finite time >= 0 [s], got {duration}")
    if not (math.isfinite(dt) and dt > 0):
        raise InvalidInput("dt", f"a finite step > 0 [s], got {dt}")
    return int(round(duration / dt))


def _limit_contacts(mech: Mechanism, t: float, q: np.ndarray) -> list[LimitContact]:
    model = mech.model
    bv, bq, finite = bounded_v(model)
    out = []
    for q_idx, has in zip(bq, finite, strict=True):
        if not has:
            continue
        lo, hi = model.lowerPositionLimit[q_idx], model.upperPositionLimit[q_idx]
        value = q[q_idx]
        if value < lo - 1e-9 or value > hi + 1e-9:
            jid = next(j for j in range(1, model.njoints) if model.joints[j].idx_q == q_idx)
            bound = lo if value < lo else hi
            out.append(LimitContact(t, model.names[jid], float(value), float(bound)))
    return out


def simulate(
    mech: Mechanism,
    q0: ArrayLike,
    v0: ArrayLike,
    duration: float,
    dt: float,
    tau_act: TorqueFn | None = None,
    contacts: Sequence[Contact] = (),
    rtol: float = RTOL,
    atol: float = ATOL,
) -> Simulation:
    """Integrate the closed-chain dynamics with error control, keeping the loops closed.

    Args:
        mech: The mechanism.
        q0: Initial configuration (closed loops), shape ``(nq,)``.
        v0: Initial loop-consistent velocity, shape ``(nv,)``.
        duration: Simulated time [s], ``>= 0``.
        dt: Sampling interval [s], ``> 0`` (the integrator chooses its own steps).
        tau_act: ``(t, q, v) -> τ_act`` [N or N·m] (default: zero, a passive mechanism).
        contacts: Contacts held throughout (feet, rolling wheels, held actuators).
        rtol: Relative tolerance of the integrator.
        atol: Absolute tolerance of the integrator [m, rad, m/s, rad/s]; the loop
            projection closes the loops to ``max(atol, mech.assembly_tol)`` [m].

    Returns:
        The :class:`Simulation`, ``N = round(duration / dt) + 1`` samples.

    Raises:
        InvalidInput: A negative or non-finite ``duration``, ``dt <= 0``, bad states.
        LoopNotClosed: ``q0`` or ``v0`` breaks the loops.
        SimulationFailed: The run failed part-way; it carries the samples computed up to
            the failure (``partial``) and the cause.
    """
    n = _check_times(duration, dt)
    q, v = check_state(mech, q0, v0)
    kin.check_closed(mech, q, v)
    torque = torque_law(mech, tau_act)
    solver = forward_solver(mech, contacts)
    model = mech.model
    nv = mech.nv
    euclidean = mech.nq == nv
    proj_tol = max(atol, mech.assembly_tol)
    record: dict[str, list] = {k: [] for k in ("t", "q", "v", "tau", "pd", "vd", "e", "w")}
    limits: list[LimitContact] = []
    evaluations = 0

    def keep(t: float, qq: np.ndarray, vv: np.ndarray, dp: float, dv: float, w: float) -> None:
        tau = np.asarray(torque(t, qq, vv), dtype=float)
        values = (t, qq, vv, tau, dp, dv, w)
        for key, value in zip(("t", "q", "v", "tau", "pd", "vd", "w"), values, strict=True):
            record[key].append(value)
        record["e"].append(mechanical_energy(mech, qq, vv))
        limits.extend(_limit_contacts(mech, t, qq))

    def result() -> Simulation:
        return Simulation(
            t=np.array(record["t"]),
            q=np.array(record["q"]),
            v=np.array(record["v"]),
            tau_act=np.array(record["tau"]),
            position_drift=np.array(record["pd"]),
            velocity_drift=np.array(record["vd"]),
            energy=np.array(record["e"]),
            work=np.array(record["w"]),
            limit_contacts=tuple(limits),
            evaluations=evaluations,
        )

    work = 0.0
    keep(0.0, q, v, 0.0, 0.0, work)
    for k in range(n):
        t0 = k * dt
        q_start = q

        def rhs(t: float, y: np.ndarray, q_start: np.ndarray = q_start) -> np.ndarray:
            """``(δ̇, v̇, Ẇ)``: the last entry is the actuators' power ``τ · q̇_act``."""
            delta, vel = y[:nv], y[nv : 2 * nv]
            qq = pin.integrate(model, q_start, delta)
            tau = np.asarray(torque(t, qq, vel), dtype=float)
            acc = solver.accelerations(qq, vel, tau)
            power = [float(tau @ vel[mech.actuated_v])]
            if euclidean:
                return np.concatenate([vel, acc, power])
            jac = pin.dIntegrate(model, q_start, delta, pin.ArgumentPosition.ARG1)
            return np.concatenate([np.linalg.solve(jac, vel), acc, power])

        try:
            sol = scipy.integrate.solve_ivp(
                rhs, (t0, t0 + dt), np.concatenate([np.zeros(nv), v, [work]]),
                method="DOP853", rtol=rtol, atol=atol,
            )
            evaluations += int(sol.nfev)
            if not sol.success:
                raise SimulationFailed(t0, f"the integrator stopped: {sol.message}", result())
            y = sol.y[:, -1]
            q_new = pin.integrate(model, q_start, y[:nv])
            q, v, dp, dv = project_onto_loops(mech, q_new, y[nv : 2 * nv], proj_tol)
            work = float(y[-1])
        except SimulationFailed:
            raise
        except PinlegError as err:
            raise SimulationFailed(t0, str(err), result()) from err
        keep(t0 + dt, q, v, dp, dv, work)
    return result()
