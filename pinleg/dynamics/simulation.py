"""Simulation of the closed-chain dynamics: error-controlled integration, loops kept closed.

:func:`simulate` samples the motion every ``dt``. It integrates ``q̇ = v``,
``v̇ = a(t, q, v)`` (the prepared forward dynamics, :class:`ForwardSolver`) with scipy's
``solve_ivp`` and its DOP853 method (an 8th-order Runge-Kutta pair with error control: the
step is refined where the motion needs it, for example near a parallel singularity), in
local coordinates on the configuration manifold: ``q(t) = q_k ⊕ δ(t)`` with
``δ̇ = (∂(q_k ⊕ δ)/∂δ)⁻¹ v`` (Pinocchio's ``dIntegrate``; the identity for joints whose
configuration is a vector). The integration runs on across samples, which are read from its
dense output (a sample the interpolant puts off the loops is integrated to from the step
before it), and each sample is a copy of the state projected onto the loops. The integrator
stops, its state is projected onto the loops (**without** enforcing joint limits, see below)
and it restarts only when the loops drift beyond the projection's tolerance (an event on the
loop residual and ``|J v|``), at a joint stop, or when its chart ``q_k ⊕ δ`` grows beyond
:data:`CHART_SPAN`; while a stop holds a joint, and after a failure, it goes sample by sample
(so a torque law that jumps at a sample leaves a stop cleanly, and a failure is placed after
the last good sample). Restarting at every sample instead costs several times more at fine
sampling, and nothing less where a stop holds a joint (``benchmarks/bench_simulation.py``
prints both; :data:`SAMPLE_BY_SAMPLE` switches it back).

Joint limits are hard stops by default (``joint_limits="stop"``): a one-dof joint that
reaches a limit stops in an inelastic impact (the loops and contacts kept, as
:func:`~pinleg.dynamics.impact` keeps them) and is held there (:class:`HeldJoints`) until
the stop's reaction would have to pull, when it is released. Both events are located by
the integrator's event detection. ``joint_limits="ignore"`` lets joints pass their limits,
as Pinocchio's dynamics does, and reports where they are.

Reported with the motion (:class:`Simulation`): the loop drift the projection removed,
the mechanical energy and the actuator work at every sample (so ``E − E₀ − W`` is the
integration's energy error; zero for an exact solution, since loops and held contacts do no
work; the stops' impacts dissipate what ``losses`` records), the stop events, and every
sample where a one-dof joint lies beyond its limits.

The same integrator runs each phase of :func:`~pinleg.dynamics.simulate_hybrid` with
``method="dop853"``: the phase's guards are its terminal events, each crossing located on
the integration itself (not only on its dense output, see ``Integrator.locate_guard``).

A run that fails (a singular pose the projection cannot close, non-finite accelerations)
raises :class:`~pinleg.exceptions.SimulationFailed` carrying everything computed up to the
failure and the cause.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pinocchio as pin
import scipy.integrate
import scipy.optimize
from numpy.typing import ArrayLike

from pinleg import kinematics as kin
from pinleg._api import keyword_only
from pinleg.dynamics._common import check_state, mass_matrix
from pinleg.dynamics.energy import kinetic_energy, mechanical_energy
from pinleg.dynamics.forward import (
    Contact,
    HeldJoints,
    constraint_rows,
    forward_solver,
)
from pinleg.dynamics.integrate import TorqueFn, project_onto_loops, torque_law
from pinleg.exceptions import InvalidInput, LoopNotClosed, PinlegError, SimulationFailed
from pinleg.model import closures as _closures
from pinleg.model.mechanism import Mechanism
from pinleg.numerics.linalg import max_abs
from pinleg.types import JointLimits, check_choice

#: Default relative and absolute tolerances of the integrator (per step, on q and v).
RTOL = 1e-9
ATOL = 1e-10
#: A restart after loop drift projects to the projection tolerance over this factor.
RESTART_MARGIN = 100.0
#: A run fails after this many drift restarts in a row, each within ``STALL_TIME`` times
#: ``max(1, duration)`` of the one before.
STALL_RESTARTS = 20
STALL_TIME = 1e-9
#: Restart the integrator at every sample (the former scheme; for comparisons).
SAMPLE_BY_SAMPLE = False
#: Most ulps a release is moved forward in time to where the stop pulls (see ``simulate``).
RELEASE_ULPS = 64
#: Largest local coordinate ``max|δ|`` of ``q = q_k ⊕ δ`` before the chart is renewed
#: (models whose configuration is not a vector: free flyers, spherical joints) [rad, m].
CHART_SPAN = 0.5
#: A hard stop releases its joint when its reaction pulls by more than this fraction of the
#: robot's largest gravity load (``max |RNEA(q0, 0, 0)|``) [1].
RELEASE_RTOL = 1e-9
#: Guard crossings are located to this tolerance on their time [s]
#: (:meth:`Integrator.locate_guard`).
EVENT_TIME_TOL = 1e-13
#: A run that starts within this of a joint's limit, not moving away, starts on its stop
#: (:meth:`Integrator.stops_at_entry`) [rad or m].
ENTRY_STOP_TOL = 1e-9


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
class JointStop:
    """A joint meeting one of its limits (a hard stop), or leaving it.

    Attributes:
        t: Time [s].
        joint: Joint name.
        bound: The limit [rad or m].
        kind: ``"hit"`` (an inelastic impact stops the joint, which is then held) or
            ``"release"`` (the stop's reaction would pull: the joint leaves the limit).
        loss: Kinetic energy the impact dissipated [J] (0 for a release).
    """

    t: float
    joint: str
    bound: float
    kind: str
    loss: float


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
        energy: Mechanical energy (kinetic, gravitational and the joints' springs) at each
            sample [J], ``(N,)``.
        work: Work done by the actuators since the start [J], shape ``(N,)`` (their power
            ``τ · q̇_act`` integrated with the motion, to the integrator's tolerance).
        limit_contacts: The samples at which a joint lies beyond its limits (with hard
            stops, only by the event tolerance).
        stops: The hard-stop events, in time order.
        losses: Kinetic energy dissipated by hard-stop impacts since the start [J], ``(N,)``.
        dissipated: Energy the joints' dampers and friction dissipated since the start [J],
            ``(N,)`` (their power integrated with the motion; zeros without them).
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
    stops: tuple[JointStop, ...] = ()
    losses: np.ndarray = field(default_factory=lambda: np.zeros(0))
    evaluations: int = 0
    dissipated: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def energy_error(self) -> np.ndarray:
        """``E − E₀ − W + losses + D`` at each sample [J]: what the integration made or lost.

        The actuators' work, the stops' impact losses and what the joints' dampers and
        friction dissipated (``D``) are accounted for.
        """
        if not len(self.energy):
            return np.zeros(0)
        losses = self.losses if len(self.losses) else 0.0
        dissipated = self.dissipated if len(self.dissipated) else 0.0
        return self.energy - self.energy[0] - self.work + losses + dissipated

    @property
    def energy_drift(self) -> float:
        """``max |E − E₀ − W + losses + D|`` [J] over the run."""
        return float(np.max(np.abs(self.energy_error), initial=0.0))


def _check_times(duration: float, dt: float) -> int:
    if not (math.isfinite(duration) and duration >= 0):
        raise InvalidInput("duration", f"a finite time >= 0 [s], got {duration}")
    if not (math.isfinite(dt) and dt > 0):
        raise InvalidInput("dt", f"a finite step > 0 [s], got {dt}")
    return int(round(duration / dt))


def _limit_contacts(mech: Mechanism, t: float, q: np.ndarray) -> list[LimitContact]:
    out = []
    for name, iq, _, lo, hi in mech.limited_joints:
        if q[iq] < lo - 1e-9 or q[iq] > hi + 1e-9:
            bound = lo if q[iq] < lo else hi
            out.append(LimitContact(t, name, float(q[iq]), bound))
    return out


def _stop_impact(
    mech: Mechanism, q: np.ndarray, v: np.ndarray, contacts: tuple[Contact, ...]
) -> np.ndarray:
    """Velocity after an inelastic impact that brings the constraint rows to rest.

    ``[[M, −Jᵀ], [J, 0]] (v⁺, Λ) = (M v⁻, 0)``, ``J`` the loops, the contacts and the held
    joints (minimum-norm ``Λ`` where rows are redundant).
    """
    m = mass_matrix(mech, q)
    jac, _ = constraint_rows(mech, q, v, contacts=contacts)
    nc = len(jac)
    kkt = np.block([[m, -jac.T], [jac, np.zeros((nc, nc))]])
    rhs = np.concatenate([m @ v, np.zeros(nc)])
    return np.linalg.lstsq(kkt, rhs, rcond=1e-14)[0][: mech.nv]


@dataclass
class _Samples:
    """The samples recorded so far, one list per :class:`Simulation` field."""

    t: list[float] = field(default_factory=list)
    q: list[np.ndarray] = field(default_factory=list)
    v: list[np.ndarray] = field(default_factory=list)
    tau_act: list[np.ndarray] = field(default_factory=list)
    position_drift: list[float] = field(default_factory=list)
    velocity_drift: list[float] = field(default_factory=list)
    work: list[float] = field(default_factory=list)
    losses: list[float] = field(default_factory=list)
    dissipated: list[float] = field(default_factory=list)
    energy: list[float] = field(default_factory=list)
    limit_contacts: list[LimitContact] = field(default_factory=list)
    stops: list[JointStop] = field(default_factory=list)

    def simulation(self, evaluations: int) -> Simulation:
        """The samples as a :class:`Simulation`."""
        return Simulation(
            t=np.array(self.t),
            q=np.array(self.q),
            v=np.array(self.v),
            tau_act=np.array(self.tau_act),
            position_drift=np.array(self.position_drift),
            velocity_drift=np.array(self.velocity_drift),
            energy=np.array(self.energy),
            work=np.array(self.work),
            limit_contacts=tuple(self.limit_contacts),
            stops=tuple(self.stops),
            losses=np.array(self.losses),
            evaluations=evaluations,
            dissipated=np.array(self.dissipated),
        )


@dataclass(frozen=True)
class _Held:
    """A joint a hard stop holds: its name, the limit, and the side (+1 lower, −1 upper)."""

    joint: str
    bound: float
    side: float


@dataclass(frozen=True)
class _Event:
    """What an integrator event means: its kind, the joint's v index, name, limit and side.

    A ``"guard"`` event's ``iv`` is the guard's index.
    """

    kind: str  # "hit", "release", "drift", "chart" or "guard"
    iv: int = -1
    joint: str = ""
    bound: float = 0.0
    side: float = 0.0


def _event(fn: Callable[[float, np.ndarray], float], direction: int) -> Callable:
    """``fn`` as a terminal ``solve_ivp`` event crossing zero in ``direction``."""

    def event(tt: float, y: np.ndarray) -> float:
        return fn(tt, y)

    event.terminal, event.direction = True, direction  # type: ignore[attr-defined]
    return event


class _Segment:
    """One integration between restarts: ``q = q_start ⊕ δ`` under fixed contacts.

    ``y = (δ, v, W, D)``: the chart coordinates, the velocity, the actuators' work and the
    dampers' dissipation since the start.
    """

    def __init__(self, run: Integrator) -> None:
        self.run = run
        self.q_start = run.q
        self.contacts = run.contacts()
        self.solver = forward_solver(run.mech, contacts=self.contacts)
        self.order = sorted(run.held)
        # the held forces of the last right-hand side, for the release events: scipy's
        # Runge-Kutta steps end with an evaluation at the step's end, where the events are
        # then evaluated (one solve per step instead of one per held joint)
        self.last_held: list = [None, None, None]

    def configuration(self, y: np.ndarray) -> np.ndarray:
        """``q_start ⊕ δ`` (the integrated configuration; not projected)."""
        return pin.integrate(self.run.model, self.q_start, y[: self.run.nv])

    def rhs(self, tt: float, y: np.ndarray) -> np.ndarray:
        """``(δ̇, v̇, Ẇ, Ḋ)``: actuator power ``τ · q̇_act``, the dampers' dissipation."""
        run = self.run
        nv, model = run.nv, run.model
        delta, vel = y[:nv], y[nv : 2 * nv]
        qq = self.q_start + delta if run.euclidean else pin.integrate(model, self.q_start, delta)
        tau = run.torque(tt, qq, vel)
        out = np.empty(2 * nv + 2)
        solved = self.solver.solve(qq, vel, tau)
        out[nv : 2 * nv] = solved.a
        if run.held:
            self.last_held[:] = tt, y[: 2 * nv].copy(), run.stop_forces(solved.held_forces).copy()
        out[-2] = tau @ vel[run.mech.actuated_v]
        out[-1] = run.passive.dissipation(vel) if run.dissipative else 0.0
        if run.euclidean:
            out[:nv] = vel
        else:
            jac = pin.dIntegrate(model, self.q_start, delta, pin.ArgumentPosition.ARG1)
            out[:nv] = np.linalg.solve(jac, vel)
        return out

    def hit(self, iq: int, iv: int, bound: float, side: float) -> Callable:
        """The event of a joint reaching a limit."""

        def fn(tt: float, y: np.ndarray) -> float:
            return side * (self.q_start[iq] + y[iv] - bound)

        return _event(fn, -1)

    def release(self, rank: int, iv: int) -> Callable:
        """The event of a held joint's stop starting to pull."""
        run = self.run
        nv = run.nv

        def fn(tt: float, y: np.ndarray) -> float:
            at, y_at, forces = self.last_held
            if not (at == tt and np.array_equal(y_at, y[: 2 * nv])):
                qq = pin.integrate(run.model, self.q_start, y[:nv])
                forces = run.held_reactions(tt, qq, y[nv : 2 * nv], self.contacts)
                self.last_held[:] = tt, y[: 2 * nv].copy(), forces.copy()
            return run.held[iv].side * forces[rank] + run.release_tol

        return _event(fn, -1)

    def drifted(self, tt: float, y: np.ndarray) -> float:
        """Above 0 once the integrated state leaves the loops by ``restart_tol``."""
        nv = self.run.nv
        return self.run.measure(self.configuration(y), y[nv : 2 * nv])[0] - 1.0

    def far(self, tt: float, y: np.ndarray) -> float:
        """Above 0 once the chart ``q_start ⊕ δ`` grows beyond :data:`CHART_SPAN`."""
        return max_abs(y[: self.run.nv]) - CHART_SPAN

    def guard(self, i: int) -> Callable:
        """The event of guard ``i`` crossing zero from above (at the integrated state)."""
        guard, nv = self.run.guards[i], self.run.nv

        def fn(tt: float, y: np.ndarray) -> float:
            return guard(tt, self.configuration(y), y[nv : 2 * nv])

        return _event(fn, -1)

    def events(self) -> tuple[list[Callable], list[_Event]]:
        """The segment's terminal events and what each means."""
        run = self.run
        events: list[Callable] = []
        meaning: list[_Event] = []
        # guards first: one that fires at the same time as another event wins
        for i, armed in enumerate(run.armed):
            if armed:
                events.append(self.guard(i))
                meaning.append(_Event("guard", i))
        for name, iq, iv, lo, hi in run.bounded:
            if iv in run.held:
                continue
            for bound, side in ((lo, 1.0), (hi, -1.0)):
                events.append(self.hit(iq, iv, bound, side))
                meaning.append(_Event("hit", iv, name, bound, side))
        for rank, iv in enumerate(self.order):
            held = run.held[iv]
            events.append(self.release(rank, iv))
            meaning.append(_Event("release", iv, held.joint, held.bound, held.side))
        if run.mech.closures:
            events.append(_event(self.drifted, 1))
            meaning.append(_Event("drift"))
        if not run.euclidean:  # the chart q_start ⊕ δ is kept small
            events.append(_event(self.far, 1))
            meaning.append(_Event("chart"))
        return events, meaning


class Integrator:
    """The state of one :func:`simulate` run: where it is, what holds, what it recorded.

    :meth:`run` integrates segment after segment (:class:`_Segment`); a segment ends at the
    last sample or at an event, handled by one method per kind (:meth:`on_drift`,
    :meth:`on_hit`, :meth:`on_release`; a chart renewal is only a restart).

    The samples are at ``times`` (the first one the start). ``guards`` (``(t, q, v) ->
    float``, for :func:`~pinleg.dynamics.simulate_hybrid`) end the run where one of them
    crosses zero from above (a terminal event, located by the integrator; :attr:`fired` is
    its index, and the last sample the state there, on the loops); only the ``armed`` ones
    are watched (all by default; sample by sample while some are not).
    """

    def __init__(
        self,
        mech: Mechanism,
        q: np.ndarray,
        v: np.ndarray,
        *,
        times: np.ndarray,
        duration: float,
        law: TorqueFn | None,
        contacts: Sequence[Contact],
        rtol: float,
        atol: float,
        joint_limits: JointLimits,
        max_stops: int,
        guards: Sequence[Callable[[float, np.ndarray, np.ndarray], float]] = (),
    ) -> None:
        self.mech, self.model, self.nv = mech, mech.model, mech.nv
        self.guards = tuple(guards)
        self.armed = [True] * len(self.guards)
        self.fired: int | None = None  # the guard that ended the run
        self.euclidean = mech.nq == mech.nv
        self.torque = torque_law(mech, law)
        self.base_contacts = tuple(contacts)
        self.rtol, self.atol, self.duration, self.max_stops = rtol, atol, duration, max_stops
        self.proj_tol = max(atol, mech.assembly_tol)
        # the integrator runs on across samples; it is stopped, its state projected onto the
        # loops and restarted once the loop residual or |J v| / max(1, max|v|) exceeds the
        # projection's tolerance: below it a sample's projection leaves the positions as they
        # are (near a singular pose moving them would change J and so the velocity)
        self.restart_tol = self.proj_tol
        self.bounded = mech.limited_joints if joint_limits == "stop" else ()
        self.passive = mech.passive
        # dampers or friction to integrate the dissipation of (most robots have none: skip it)
        self.dissipative = bool(self.passive.damping.any() or self.passive.friction.any())
        # a stop lets go when it would have to pull by more than this [N or N·m] (rounding of
        # a joint resting on its stop in equilibrium must not release and re-hit it)
        self.release_tol = RELEASE_RTOL * max(
            1.0,
            float(
                np.abs(
                    pin.rnea(self.model, mech.data, q, np.zeros(self.nv), np.zeros(self.nv))
                ).max()
            ),
        )
        self.times = np.asarray(times, dtype=float)
        self.n = len(self.times) - 1
        self.samples = _Samples()
        self.held: dict[int, _Held] = {}  # by v index
        self.evaluations = 0
        self.t, self.q, self.v = float(self.times[0]), q, v
        self.work = self.loss = self.dissipated = 0.0
        self.nxt = 1  # the next sample to record
        self.dp = self.dv = 0.0  # the largest drift projections removed since the last sample
        self.stalled = 0  # drift restarts in a row that made no progress
        self.refine = False  # a sample at a time from now on (after a failure)
        self.settle = False  # a sample at a time until the next sample (after a stop event)

    # -- what the state is -------------------------------------------------------------------
    def contacts(self) -> tuple[Contact, ...]:
        """The contacts held now: the simulation's, and the joints held on their stops."""
        if not self.held:
            return self.base_contacts
        return (
            *self.base_contacts,
            HeldJoints(tuple(self.held[iv].joint for iv in sorted(self.held))),
        )

    def result(self) -> Simulation:
        """What was recorded so far."""
        return self.samples.simulation(self.evaluations)

    def stop_forces(self, held_forces: np.ndarray) -> np.ndarray:
        """The held joints' part of a solve's ``held_forces`` (they come last)."""
        return held_forces[len(held_forces) - len(self.held) :]

    def held_reactions(self, t: float, qq: np.ndarray, vv: np.ndarray, cs: tuple) -> np.ndarray:
        """The stops' generalized forces on the held joints, in sorted v-index order.

        The held rows' generalized forces (``ForwardSolve.held_forces``; the held joints
        come last) of the solve that gives the accelerations.
        """
        solver = forward_solver(self.mech, contacts=cs)
        return self.stop_forces(solver.solve(qq, vv, self.torque(t, qq, vv)).held_forces)

    def measure(
        self, qq: np.ndarray, vv: np.ndarray
    ) -> tuple[float, tuple[float, np.ndarray] | None]:
        """How far a state leaves the loops, in ``restart_tol`` (above 1: beyond it).

        The position residual or ``|J v| / max(1, max|v|)``, whichever is larger; 0 without
        loops. Also returns ``(max |φ|, J)`` at ``qq`` for its projection (None without loops).
        """
        mech = self.mech
        if not mech.closures:
            return 0.0, None
        pos = max_abs(_closures.residual(self.model, mech.data, mech.closures, qq))
        jac = _closures.jacobian(self.model, mech.data, mech.closures, qq)
        return (max(pos, max_abs(jac @ vv) / max(1.0, max_abs(vv))) / self.restart_tol, (pos, jac))

    # -- samples -----------------------------------------------------------------------------
    def keep(
        self, t: float, qq: np.ndarray, vv: np.ndarray, dp: float, dv: float, w: float, d: float
    ) -> None:
        """Record one sample (already on the loops)."""
        s = self.samples
        s.t.append(t)
        s.q.append(qq)
        s.v.append(vv)
        s.tau_act.append(np.asarray(self.torque(t, qq, vv), dtype=float))
        s.position_drift.append(dp)
        s.velocity_drift.append(dv)
        s.work.append(w)
        s.losses.append(self.loss)
        s.dissipated.append(d)
        s.energy.append(mechanical_energy(self.mech, qq, vv))
        s.limit_contacts.extend(_limit_contacts(self.mech, t, qq))

    def sample(
        self,
        ts: float,
        qq: np.ndarray,
        vv: np.ndarray,
        w: float,
        d: float,
        at: tuple[float, np.ndarray] | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Record the projected copy ``(q, v)`` of an integrated state, and return it.

        The integration goes on from the state itself. ``at``: the loop residual and
        Jacobian at ``qq`` if measured already.
        """
        qp, vp, dp_s, dv_s = project_onto_loops(self.mech, qq, vv, tol=self.proj_tol, at=at)
        self.keep(ts, qp, vp, max(self.dp, dp_s), max(self.dv, dv_s), w, d)
        self.dp = self.dv = 0.0
        self.nxt += 1
        return qp, vp

    def record_samples(self, sol: Any, seg: _Segment) -> tuple[Any, np.ndarray | None]:
        """Record the samples a segment passed; the last one's projected state and ``y``."""
        nv = self.nv
        last, y = None, None
        for j, ts in enumerate(sol.t):
            y = sol.y[:, j]
            qq = seg.configuration(y)
            off, at = self.measure(qq, y[nv : 2 * nv])
            if off > 1.0:
                # the dense output between two steps is less exact than the steps (near
                # a singular pose it can leave the loops by 1e-6): from the step before,
                # integrate to the sample itself
                bounds = sol.sol.ts
                t_a = float(bounds[max(0, np.searchsorted(bounds, ts, side="right") - 1)])
                if t_a < ts:
                    sub = scipy.integrate.solve_ivp(
                        seg.rhs,
                        (t_a, float(ts)),
                        sol.sol(t_a),
                        method="DOP853",
                        rtol=self.rtol,
                        atol=self.atol,
                        first_step=float(ts) - t_a,
                    )
                    self.evaluations += int(sub.nfev)
                    y = sub.y[:, -1]
                    qq = seg.configuration(y)
                    at = None  # measured before this integration
            last = self.sample(float(ts), qq, y[nv : 2 * nv], float(y[-2]), float(y[-1]), at)
        return last, y

    # -- the run -----------------------------------------------------------------------------
    def run(self, until: int | None = None) -> Simulation:
        """Integrate to the last sample (or to sample ``until``; again to go on), or a guard."""
        if not self.samples.t:
            self.keep(self.t, self.q, self.v, 0.0, 0.0, 0.0, 0.0)
        last = self.n if until is None else min(until, self.n)
        while self.nxt <= last and self.fired is None:
            try:
                if self.segment():
                    break
            except SimulationFailed:
                raise
            except PinlegError as err:
                raise SimulationFailed(self.t, str(err), self.result()) from err
        return self.result()

    def segment(self) -> bool:
        """Integrate from the current state to the next event or the last sample.

        Returns:
            Whether every sample is recorded.
        """
        times, n = self.times, self.n
        while self.nxt <= n and times[self.nxt] <= self.t:  # a sample at the restart itself
            self.sample(float(times[self.nxt]), self.q, self.v, self.work, self.dissipated)
        if self.nxt > n:
            return True
        seg = _Segment(self)
        events, meaning = seg.events()
        # one sample at a time while a stop holds a joint (a torque law that jumps at a
        # sample must not leave the stop chattering) or after a failure (to find the
        # sample it happened after); otherwise on to the end
        fine = (
            bool(self.held) or self.refine or self.settle or SAMPLE_BY_SAMPLE or not all(self.armed)
        )
        span = times[self.nxt : self.nxt + 1] if fine else times[self.nxt :]
        try:
            sol = scipy.integrate.solve_ivp(
                seg.rhs,
                (self.t, float(span[-1])),
                np.concatenate([np.zeros(self.nv), self.v, [self.work, self.dissipated]]),
                method="DOP853",
                rtol=self.rtol,
                atol=self.atol,
                events=events or None,
                t_eval=span,
                dense_output=bool(self.mech.closures or self.guards),
            )
        except PinlegError:
            if fine:
                raise
            self.refine = True  # again from the same state, a sample at a time
            return False
        self.evaluations += int(sol.nfev)
        if sol.status < 0:
            raise SimulationFailed(self.t, f"the integrator stopped: {sol.message}", self.result())
        last, y = self.record_samples(sol, seg)
        fired = [(float(te[0]), i) for i, te in enumerate(sol.t_events or []) if len(te)]
        if not fired:
            if not fine:
                return True  # every sample recorded
            # on from the sample's projected copy, as from a restart
            assert last is not None and y is not None  # the span ends at its one sample
            (self.q, self.v), self.work, self.dissipated = last, float(y[-2]), float(y[-1])
            self.t = float(span[-1])
            self.settle = False
            return False
        t_e, i = min(fired)
        y_e = sol.y_events[i][0]
        if meaning[i].kind == "guard":
            t_e, y_e = self.locate_guard(sol, seg, meaning[i].iv, t_e, y_e)
        self.on_event(t_e, y_e, meaning[i], seg)
        return False

    def locate_guard(
        self, sol: Any, seg: _Segment, i: int, t_e: float, y_e: np.ndarray
    ) -> tuple[float, np.ndarray]:
        """Guard ``i``'s crossing located on the integration itself, to :data:`EVENT_TIME_TOL`.

        ``solve_ivp`` finds it on its dense output, less exact than its steps where a step is
        long (1e-11 s and m on a free fall at ``rtol = 1e-11``, steps exact to 1e-13); the
        state after the event starts the next phase. Brent's method on the step's length
        from the start of the step in which the guard crossed (each try one integration
        there); ``(t_e, y_e)`` as found where the step's ends do not bracket the crossing.
        """
        nv, guard = self.nv, self.guards[i]
        step = sol.sol.interpolants[-1]
        t_a, t_b = float(step.t_old), float(step.t)
        y_a = step(t_a)

        def state(tt: float) -> np.ndarray:
            if tt <= t_a:
                return y_a
            sub = scipy.integrate.solve_ivp(
                seg.rhs,
                (t_a, tt),
                y_a,
                method="DOP853",
                rtol=self.rtol,
                atol=self.atol,
                first_step=tt - t_a,
            )
            self.evaluations += int(sub.nfev)
            return sub.y[:, -1]

        def g(tt: float) -> float:
            y = state(tt)
            return float(guard(tt, seg.configuration(y), y[nv : 2 * nv]))

        g_b = g(t_b)
        if not (g(t_a) > 0 >= g_b):
            return t_e, y_e
        t_root = t_b if g_b == 0 else scipy.optimize.brentq(g, t_a, t_b, xtol=EVENT_TIME_TOL)
        return float(t_root), state(float(t_root))

    # -- the events --------------------------------------------------------------------------
    def on_event(self, t_e: float, y: np.ndarray, event: _Event, seg: _Segment) -> None:
        """Restart at an event: project the state onto the loops, then the event's own step."""
        nv = self.nv
        q_new = seg.configuration(y)
        # the guards before the restart moves the state (a guard the projection or a stop's
        # impact takes past zero fires there)
        before = [
            g(t_e, q_new, y[nv : 2 * nv]) if armed and event.kind != "guard" else 0.0
            for g, armed in self.on_guards()
        ]
        if event.kind == "drift":
            self.on_drift(t_e)
        # after drift, well inside the drift event's tolerance (so that it does not fire
        # at once) where rounding allows it
        try:
            q, v, dp_k, dv_k = project_onto_loops(
                self.mech,
                q_new,
                y[nv : 2 * nv],
                tol=self.proj_tol / RESTART_MARGIN if event.kind == "drift" else self.proj_tol,
            )
        except LoopNotClosed:
            if event.kind != "drift":
                raise
            q, v, dp_k, dv_k = project_onto_loops(
                self.mech, q_new, y[nv : 2 * nv], tol=self.proj_tol
            )
        self.q, self.v = q, v
        self.dp, self.dv = max(self.dp, dp_k), max(self.dv, dv_k)
        self.work, self.dissipated = float(y[-2]), float(y[-1])
        if event.kind == "guard":
            self.on_guard(t_e, event.iv)
            return
        if event.kind in ("hit", "release"):
            self.settle = True  # a sample at a time up to the next sample
        if event.kind == "hit":
            self.on_hit(t_e, event)
        elif event.kind == "release":
            t_e = self.on_release(t_e, event)
        for i, ((g, armed), b) in enumerate(zip(self.on_guards(), before, strict=True)):
            if armed and b > 0 >= g(t_e, self.q, self.v):
                self.on_guard(t_e, i)
                return
        if len(self.samples.stops) > self.max_stops:
            raise SimulationFailed(
                t_e,
                f"more than {self.max_stops} stop events (a joint chattering on "
                "its stop?); raise max_stops or use joint_limits='ignore'",
                self.result(),
            )
        self.t = t_e

    def stops_at_entry(self) -> None:
        """Joints that start on a limit (or past it), not moving away, meet their stop now.

        For a run that starts where another ended (a hybrid phase after a reset): the event
        of a joint reaching its limit would not be seen from there.
        """
        for name, iq, iv, lo, hi in self.bounded:
            for bound, side in ((lo, 1.0), (hi, -1.0)):
                past = side * (self.q[iq] - bound) <= ENTRY_STOP_TOL
                if iv not in self.held and past and side * self.v[iv] <= 0:
                    self.settle = True
                    self.on_hit(self.t, _Event("hit", iv, name, bound, side))

    def on_guards(self) -> list[tuple[Callable, bool]]:
        """The guards and whether each is watched."""
        return list(zip(self.guards, self.armed, strict=True))

    def on_guard(self, t_e: float, i: int) -> None:
        """Guard ``i`` crossed zero: the run ends with a sample of the state there."""
        s = self.samples
        while len(s.t) > 1 and s.t[-1] >= t_e:  # samples at the event or after: the event's
            at = s.t[-1]
            for values in (s.t, s.q, s.v, s.tau_act, s.position_drift, s.velocity_drift):
                values.pop()
            for values in (s.work, s.losses, s.dissipated, s.energy):
                values.pop()
            s.limit_contacts[:] = [c for c in s.limit_contacts if c.t != at]
        self.keep(t_e, self.q, self.v, self.dp, self.dv, self.work, self.dissipated)
        self.dp = self.dv = 0.0
        self.t, self.fired = t_e, i

    def on_drift(self, t_e: float) -> None:
        """Count restarts that make no progress: a run that only restarts fails."""
        stalled = t_e - self.t <= STALL_TIME * max(1.0, self.duration)
        self.stalled = self.stalled + 1 if stalled else 0
        if self.stalled >= STALL_RESTARTS:
            raise SimulationFailed(
                t_e,
                f"the loops drift off faster than the integrator can follow "
                f"({self.stalled} restarts without progress: a singular pose?)",
                self.result(),
            )

    def on_hit(self, t_e: float, event: _Event) -> None:
        """A joint reaches a limit: an inelastic impact, then the stop holds it."""
        mech, q, v = self.mech, self.q, self.v
        self.held[event.iv] = _Held(event.joint, event.bound, event.side)
        v_plus = _stop_impact(mech, q, v, self.contacts())
        lost = kinetic_energy(mech, q, v) - kinetic_energy(mech, q, v_plus)
        self.v, self.loss = v_plus, self.loss + lost
        self.samples.stops.append(JointStop(t_e, event.joint, event.bound, "hit", lost))
        # a stop that would have to pull at once does not hold the joint
        rank = sorted(self.held).index(event.iv)
        reaction = self.held_reactions(t_e, q, self.v, self.contacts())[rank]
        if event.side * reaction < -self.release_tol:
            del self.held[event.iv]
            self.samples.stops.append(JointStop(t_e, event.joint, event.bound, "release", 0.0))

    def on_release(self, t_e: float, event: _Event) -> float:
        """A held joint's stop would pull: it lets go. Returns the release's time."""
        # the root of a torque law that jumps lands a few ulps before the jump, where the
        # stop still pushes: the release is where it would pull
        rank = sorted(self.held).index(event.iv)
        for _ in range(RELEASE_ULPS):
            reactions = self.held_reactions(t_e, self.q, self.v, self.contacts())
            if event.side * reactions[rank] < -self.release_tol:
                break
            t_e = float(np.nextafter(t_e, np.inf))
        del self.held[event.iv]
        self.samples.stops.append(JointStop(t_e, event.joint, event.bound, "release", 0.0))
        return t_e


@keyword_only
def simulate(
    mech: Mechanism,
    q0: ArrayLike,
    v0: ArrayLike,
    *,
    duration: float,
    dt: float,
    law: TorqueFn | None = None,
    contacts: Sequence[Contact] = (),
    rtol: float = RTOL,
    atol: float = ATOL,
    joint_limits: JointLimits = "stop",
    max_stops: int = 1000,
) -> Simulation:
    """Integrate the closed-chain dynamics with error control, keeping the loops closed.

    Args:
        mech: The mechanism.
        q0: Initial configuration (closed loops), shape ``(nq,)``.
        v0: Initial loop-consistent velocity, shape ``(nv,)``.
        duration: Simulated time [s], ``>= 0``.
        dt: Sampling interval [s], ``> 0`` (the integrator chooses its own steps).
        law: ``(t, q, v) -> τ_act`` [N or N·m] (default: zero, a passive mechanism).
        contacts: Contacts held throughout (feet, rolling wheels, held actuators or joints).
        rtol: Relative tolerance of the integrator.
        atol: Absolute tolerance of the integrator [m, rad, m/s, rad/s]; the loop
            projection closes the loops to ``max(atol, mech.assembly_tol)`` [m].
        joint_limits: ``"stop"`` (hard stops, the default) or ``"ignore"`` (joints pass
            their limits; ``limit_contacts`` reports where).
        max_stops: Most stop events allowed (a joint chattering on its stop fails the run).

    Returns:
        The :class:`Simulation`, ``N = round(duration / dt) + 1`` samples.

    Raises:
        InvalidInput: A negative or non-finite ``duration``, ``dt <= 0``, bad states, an
            unknown ``joint_limits``.
        LoopNotClosed: ``q0`` or ``v0`` breaks the loops.
        SimulationFailed: The run failed part-way; it carries the samples computed up to
            the failure (``partial``) and the cause.
    """
    n = _check_times(duration, dt)
    check_choice("joint_limits", joint_limits, JointLimits)
    q, v = check_state(mech, q0, v0)
    kin.check_closed(mech, q, v)
    return Integrator(
        mech,
        q,
        v,
        times=np.arange(n + 1) * dt,
        duration=duration,
        law=law,
        contacts=contacts,
        rtol=rtol,
        atol=atol,
        joint_limits=joint_limits,
        max_stops=max_stops,
    ).run()
