"""The event-locating integrator of hybrid motion: :func:`simulate_hybrid`.

Each phase is integrated with RK4 (``method="rk4"``, the default: fixed steps, loops
projected after every step); each guard crossing is located inside its step by Brent's
method on the step length, and every event is recorded with the states on both sides.
``method="dop853"`` integrates each phase as :func:`pinleg.dynamics.simulate` does (its
integrator: DOP853 with error control, the loops projected when they drift, hard joint
stops on request), the guards its terminal events located by ``solve_ivp``, ``dt`` only
the sampling interval.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import partial

import numpy as np
import pinocchio as pin
import scipy.optimize
from numpy.typing import ArrayLike

from pinleg import kinematics as kin
from pinleg._api import keyword_only
from pinleg.dynamics._common import check_state, foot_ids
from pinleg.dynamics.forward import forward_solver
from pinleg.dynamics.hybrid.modes import Mode, Transition
from pinleg.dynamics.integrate import (
    AccelFn,
    TorqueFn,
    project_onto_loops,
    rk4_step,
    torque_law,
)
from pinleg.dynamics.simulation import (
    ATOL,
    EVENT_TIME_TOL,  # events are located to this on their time [s] (both methods)
    RTOL,
    Integrator,
    JointStop,
    Simulation,
)
from pinleg.exceptions import InvalidInput, NonFiniteResult, TooManyEvents, UnknownName
from pinleg.model.mechanism import Mechanism
from pinleg.types import HybridMethod, JointLimits, check_choice

#: A guard below ``-ENTRY_TOL`` (in its own units) when its mode is entered, or that starts
#: within ``ENTRY_TOL`` of zero and is below ``-ENTRY_TOL`` after the first step, fires at
#: the entry: the phase lasts no time (a foot that touches down while its actuators pull it
#: up lifts off at once).
ENTRY_TOL = 1e-9


@dataclass(frozen=True)
class Event:
    """One discrete event of a hybrid simulation.

    Attributes:
        t: Time of the guard crossing [s].
        name: The transition's name.
        source: Mode left.
        target: Mode entered (``None``: the simulation ended there).
        q_minus, v_minus: State at the crossing, before the reset.
        q_plus, v_plus: State after the reset.
        guard: The guard's value at the located crossing (≈ 0).
    """

    t: float
    name: str
    source: str
    target: str | None
    q_minus: np.ndarray
    v_minus: np.ndarray
    q_plus: np.ndarray
    v_plus: np.ndarray
    guard: float


@dataclass(frozen=True)
class HybridSimulation:
    """A simulated hybrid trajectory.

    At each event two samples share its time: the state before the reset (in the mode left)
    and after it (in the mode entered).

    Attributes:
        t: Times [s], shape ``(N,)``.
        q: Configurations, shape ``(N, nq)``.
        v: Velocities, shape ``(N, nv)``.
        tau_act: Actuator forces applied [N or N·m], shape ``(N, n_act)``.
        mode: Mode of each sample, shape ``(N,)``.
        events: The events, in time order.
        position_drift: Loop residual removed by the projection after each step [m]
            (``"dop853"``: the largest removed since the sample before).
        contact_drift: Largest displacement of a held foot from where its phase began [m].
        stops: The hard-stop events (``method="dop853"``, ``joint_limits="stop"``).
        evaluations: Accelerations the error-controlled integrator computed (0 for RK4).
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    tau_act: np.ndarray
    mode: np.ndarray
    events: tuple[Event, ...]
    position_drift: np.ndarray
    contact_drift: np.ndarray
    stops: tuple[JointStop, ...] = ()
    evaluations: int = 0

    def at(self, times: np.ndarray) -> np.ndarray:
        """Indices of the samples that hold at ``times`` (the last sample at or before each).

        For plots and animations at a uniform rate: ``sim.q[sim.at(np.arange(0, T, 1/60))]``.
        """
        idx = np.searchsorted(self.t, np.asarray(times, dtype=float), side="right") - 1
        return np.clip(idx, 0, len(self.t) - 1)

    def phases(self) -> list[tuple[str, float, float]]:
        """``(mode, start, end)`` of each continuous phase [s] (events split phases)."""
        out, start = [], 0
        for k in range(1, len(self.t) + 1):
            if k == len(self.t) or self.t[k] == self.t[k - 1]:
                out.append((str(self.mode[start]), float(self.t[start]), float(self.t[k - 1])))
                start = k
        return out


def _check_modes(mech: Mechanism, modes: Mapping[str, Mode], start: str) -> None:
    names = list(modes)
    if start not in modes:
        raise UnknownName("mode", start, names, mech.name)
    for name, mode in modes.items():
        foot_ids(mech, [c for c in mode.contacts if isinstance(c, str)])
        forward_solver(mech, contacts=mode.contacts)  # rolling contacts: raises on an unknown one
        for tr in mode.transitions:
            if isinstance(tr.target, str) and tr.target not in modes:
                raise UnknownName(f"target mode of {name}/{tr.name}", tr.target, names, mech.name)


def _guard_value(tr: Transition, t: float, q: np.ndarray, v: np.ndarray) -> float:
    g = float(tr.guard(t, q, v))
    if not np.isfinite(g):
        raise NonFiniteResult(f"guard {tr.name!r}", f"g = {g} at t = {t:.6g} s")
    return g


class _HybridSamples:
    """The samples :func:`simulate_hybrid` records, and the torque law of the current mode."""

    def __init__(self, mech: Mechanism, law: TorqueFn | None) -> None:
        self.mech, self.law = mech, law
        self.mode_law = torque_law(mech, law)
        self.t: list[float] = []
        self.q: list[np.ndarray] = []
        self.v: list[np.ndarray] = []
        self.tau: list[np.ndarray] = []
        self.modes: list[str] = []
        self.position_drift: list[float] = []
        self.contact_drift: list[float] = []
        self.events: list[Event] = []
        self.stops: list[JointStop] = []
        self.evaluations = 0

    def enter(self, mode: Mode) -> None:
        """Take a mode's own torque law, or the simulation's."""
        self.mode_law = torque_law(self.mech, mode.law if mode.law is not None else self.law)

    def torque(self, t: float, qq: np.ndarray, vv: np.ndarray) -> np.ndarray:
        """The current mode's actuator forces."""
        return self.mode_law(t, qq, vv)

    def record(
        self,
        tt: float,
        qq: np.ndarray,
        vv: np.ndarray,
        mode: str,
        dp: float,
        anchors: Sequence[tuple[str, np.ndarray]],
    ) -> None:
        """One sample, with how far the held feet moved from where they landed."""
        self.t.append(tt)
        self.q.append(qq)
        self.v.append(vv)
        self.tau.append(self.torque(tt, qq, vv))
        self.modes.append(mode)
        self.position_drift.append(dp)
        self.contact_drift.append(self.moved(qq, anchors))

    def moved(self, qq: np.ndarray, anchors: Sequence[tuple[str, np.ndarray]]) -> float:
        """How far the held feet moved from where they landed [m]."""
        return max(
            (float(np.linalg.norm(kin.foot_position(self.mech, qq, f) - p0)) for f, p0 in anchors),
            default=0.0,
        )

    def extend(self, sim: Simulation, mode: str, anchors: Sequence[tuple[str, np.ndarray]]) -> None:
        """The samples of a phase :func:`~pinleg.dynamics.simulate`'s integrator ran."""
        self.t.extend(float(tt) for tt in sim.t)
        self.q.extend(sim.q)
        self.v.extend(sim.v)
        self.tau.extend(sim.tau_act)
        self.modes.extend([mode] * len(sim.t))
        self.position_drift.extend(float(d) for d in sim.position_drift)
        self.contact_drift.extend(self.moved(qq, anchors) for qq in sim.q)
        self.stops.extend(sim.stops)
        self.evaluations += sim.evaluations

    def result(self) -> HybridSimulation:
        """The samples as a :class:`HybridSimulation`."""
        return HybridSimulation(
            t=np.array(self.t),
            q=np.array(self.q),
            v=np.array(self.v),
            tau_act=np.array(self.tau),
            mode=np.array(self.modes),
            events=tuple(self.events),
            position_drift=np.array(self.position_drift),
            contact_drift=np.array(self.contact_drift),
            stops=tuple(self.stops),
            evaluations=self.evaluations,
        )


def _transition(
    mech: Mechanism,
    modes: Mapping[str, Mode],
    name: str,
    tr: Transition,
    t: float,
    q: np.ndarray,
    v: np.ndarray,
    out: _HybridSamples,
    max_events: int,
) -> tuple[str | None, np.ndarray, np.ndarray]:
    """Fire a transition: its reset, its target mode, the event recorded."""
    g_at = _guard_value(tr, t, q, v)
    q_plus, v_plus = (q, v) if tr.reset is None else tr.reset(q, v)
    q_plus, v_plus = check_state(mech, q_plus, v_plus)
    target = tr.target(q_plus, v_plus) if callable(tr.target) else tr.target
    if target is not None and target not in modes:
        raise UnknownName(f"target mode of {name}/{tr.name}", target, list(modes), mech.name)
    out.events.append(Event(t, tr.name, name, target, q, v, q_plus, v_plus, g_at))
    if len(out.events) > max_events:
        raise TooManyEvents(len(out.events), t, tr.name)
    return target, q_plus, v_plus


@keyword_only
def simulate_hybrid(
    mech: Mechanism,
    modes: Mapping[str, Mode],
    start: str,
    q0: ArrayLike,
    v0: ArrayLike,
    *,
    duration: float,
    dt: float,
    law: TorqueFn | None = None,
    max_events: int = 1000,
    method: HybridMethod = "dop853",
    rtol: float = RTOL,
    atol: float = ATOL,
    joint_limits: JointLimits = "ignore",
    max_stops: int = 1000,
) -> HybridSimulation:
    """Integrate a hybrid system of modes, guards and resets.

    A transition fires when its guard crosses zero from above inside a step, or at the entry
    of its mode when the state comes in already past the guard (see :data:`ENTRY_TOL`; the
    first step is the first sample interval with ``"dop853"``): that phase then lasts no
    time.

    Args:
        mech: The mechanism.
        modes: ``{name: Mode}``.
        start: The mode at ``t = 0``.
        q0: Initial configuration (closed loops), shape ``(nq,)``.
        v0: Initial velocity, consistent with the loops and the start mode's contacts.
        duration: Simulated time [s].
        dt: With ``"dop853"`` (the default) the sampling interval of each phase, from its
            start (the integrator chooses its own steps and locates guards as events);
            with ``"rk4"`` the fixed step [s], cut at a guard's crossing.
        law: ``(t, q, v) -> τ_act`` [N or N·m] for the modes without their own
            (default zero).
        max_events: Raise :class:`TooManyEvents` beyond this many events.
        method: ``"dop853"`` (:func:`~pinleg.dynamics.simulate`'s error-controlled
            integration, guards as its terminal events; the default) or ``"rk4"`` (fixed
            steps, loops projected after each: a map smooth in the initial state, as
            finite-difference Jacobians of a return map need).
        rtol: Relative tolerance of ``"dop853"``, in ``(0, 1)``.
        atol: Absolute tolerance of ``"dop853"``, ``> 0`` [m, rad, m/s, rad/s].
        joint_limits: ``"ignore"`` (joints pass their limits, as RK4 lets them; the default)
            or ``"stop"`` (``"dop853"`` only: :func:`~pinleg.dynamics.simulate`'s hard stops,
            reported in ``stops``; a phase that starts on a limit starts on its stop).
        max_stops: Most stop events allowed in a phase (``"stop"``).

    Returns:
        The :class:`HybridSimulation`.

    Raises:
        UnknownName: A mode, target mode or foot that does not exist.
        InvalidInput: Bad times, an unknown ``method`` or ``joint_limits``, bad tolerances,
            ``joint_limits="stop"`` with RK4.
        TooManyEvents: Guards kept firing.
        NonFiniteResult: A guard or the dynamics gave NaN or inf.
        SimulationFailed: (``"dop853"``) a phase's integration failed; its ``partial``
            holds that phase's samples.
    """
    _check_modes(mech, modes, start)
    q, v = check_state(mech, q0, v0)
    if not (dt > 0 and duration >= 0):
        raise InvalidInput("dt, duration", f"need dt > 0 and duration ≥ 0, got {dt}, {duration}")
    check_choice("method", method, HybridMethod)
    check_choice("joint_limits", joint_limits, JointLimits)
    if not (math.isfinite(rtol) and 0 < rtol < 1):
        raise InvalidInput("rtol", f"a relative tolerance in (0, 1), got {rtol}")
    if not (math.isfinite(atol) and atol > 0):
        raise InvalidInput("atol", f"an absolute tolerance > 0, got {atol}")
    if method == "rk4" and joint_limits == "stop":
        raise InvalidInput("joint_limits", "'stop' needs method='dop853' (RK4 ignores limits)")
    options = dict(rtol=rtol, atol=atol, joint_limits=joint_limits, max_stops=max_stops)
    out = _HybridSamples(mech, law)
    name, t = start, 0.0
    while True:
        mode = modes[name]
        out.enter(mode)
        # held feet stay where they landed; rolling ones move on by design
        anchors = [(f, kin.foot_position(mech, q, f)) for f in mode.contacts if isinstance(f, str)]
        g_now = [_guard_value(tr, t, q, v) for tr in mode.transitions]
        # a state that enters a mode already past one of its guards leaves it at once
        fired = next((i for i, g in enumerate(g_now) if g < -ENTRY_TOL), None)
        if fired is None and t < duration - 1e-15:
            phase = _rk4_phase if method == "rk4" else partial(_dop853_phase, options=options)
            fired, t, q, v = phase(mech, mode, name, anchors, t, q, v, g_now, duration, dt, out)
        else:
            out.record(t, q, v, name, 0.0, anchors)
        if fired is None:
            break
        target, q_plus, v_plus = _transition(
            mech, modes, name, mode.transitions[fired], t, q, v, out, max_events
        )
        if target is None:
            break
        name, q, v = target, q_plus, v_plus  # recorded at the start of the next phase
    return out.result()


def _rk4_phase(
    mech: Mechanism,
    mode: Mode,
    name: str,
    anchors: Sequence[tuple[str, np.ndarray]],
    t: float,
    q: np.ndarray,
    v: np.ndarray,
    g_now: Sequence[float],
    duration: float,
    dt: float,
    out: _HybridSamples,
) -> tuple[int | None, float, np.ndarray, np.ndarray]:
    """One phase by RK4 steps from its entry, recorded in ``out``.

    No guard is below ``-ENTRY_TOL`` at the entry. Returns the transition that fired (None:
    the phase ran to ``duration``) and the time and state where the phase ended.
    """
    solver = forward_solver(mech, contacts=mode.contacts)
    torque, model = out.torque, mech.model

    def accel(tt: float, qq: np.ndarray, vv: np.ndarray) -> np.ndarray:
        return solver.accelerations(qq, vv, torque(tt, qq, vv))

    out.record(t, q, v, name, 0.0, anchors)
    fired: int | None = None
    first = True
    while t < duration - 1e-15 and fired is None:
        h = min(dt, duration - t)
        q1, v1 = rk4_step(model, accel, t, q, v, h)
        g_next = [_guard_value(tr, t + h, q1, v1) for tr in mode.transitions]
        pairs = list(zip(g_now, g_next, strict=True))
        crossing = [i for i, (a, b) in enumerate(pairs) if a > 0 >= b]
        if first and not crossing:  # entered on a guard (≈ 0) and moving past it
            fired = next((i for i, (a, b) in enumerate(pairs) if a <= 0 and b < -ENTRY_TOL), None)
            if fired is not None:
                break
        first = False
        if crossing:
            fired, s = _locate(mode, crossing, accel, model, t, q, v, h, g_now)
            q1, v1 = rk4_step(model, accel, t, q, v, s) if s < h else (q1, v1)
            h = s
        q1, v1, dp, _ = project_onto_loops(mech, q1, v1)
        t, q, v = t + h, q1, v1
        out.record(t, q, v, name, dp, anchors)
        g_now = g_next
    return fired, t, q, v


def _phase_times(t: float, duration: float, dt: float) -> np.ndarray:
    """A phase's sample times from ``t``: every ``dt`` (as RK4 steps), the last at the end."""
    times = [t]
    while times[-1] < duration - 1e-15:
        times.append(times[-1] + min(dt, duration - times[-1]))
    return np.array(times)


def _dop853_phase(
    mech: Mechanism,
    mode: Mode,
    name: str,
    anchors: Sequence[tuple[str, np.ndarray]],
    t: float,
    q: np.ndarray,
    v: np.ndarray,
    g_now: Sequence[float],
    duration: float,
    dt: float,
    out: _HybridSamples,
    *,
    options: dict,
) -> tuple[int | None, float, np.ndarray, np.ndarray]:
    """One phase by :func:`~pinleg.dynamics.simulate`'s integrator, as :func:`_rk4_phase`.

    The guards are the integrator's terminal events. A guard that starts on zero (within
    ``ENTRY_TOL``) is watched from the first sample on: below ``-ENTRY_TOL`` there, it
    fires at the entry (as after RK4's first step), and the phase lasts no time.
    """
    run = Integrator(
        mech,
        q,
        v,
        times=_phase_times(t, duration, dt),
        duration=duration,
        law=mode.law if mode.law is not None else out.law,
        contacts=mode.contacts,
        guards=[partial(_guard_value, tr) for tr in mode.transitions],
        **options,
    )
    run.stops_at_entry()
    on_zero = [g <= 0 for g in g_now]
    if any(on_zero):
        run.armed = [not z for z in on_zero]
        run.run(until=1)
        if run.fired is None:
            g_first = [_guard_value(tr, run.t, run.q, run.v) for tr in mode.transitions]
            pairs = zip(on_zero, g_first, strict=True)
            entry = next((i for i, (z, b) in enumerate(pairs) if z and b < -ENTRY_TOL), None)
            if entry is not None:
                out.record(t, q, v, name, 0.0, anchors)
                return entry, t, q, v
        run.armed = [True] * len(on_zero)
    run.run()
    out.extend(run.result(), name, anchors)
    return run.fired, run.t, run.q, run.v


def _locate(
    mode: Mode,
    crossing: Sequence[int],
    accel: AccelFn,
    model: pin.Model,
    t: float,
    q: np.ndarray,
    v: np.ndarray,
    h: float,
    g_now: Sequence[float],
) -> tuple[int, float]:
    """The earliest guard crossing in the step: (transition index, step length to it).

    ``crossing`` lists the transitions whose guard is positive at ``t`` and not at ``t + h``
    (at least one).
    """
    best: tuple[int, float] | None = None
    for i in crossing:
        tr = mode.transitions[i]

        def g_of(s: float, tr: Transition = tr) -> float:
            qs, vs = rk4_step(model, accel, t, q, v, s)
            return _guard_value(tr, t + s, qs, vs)

        # g(0) > 0 ≥ g(h): a root lies in (0, h]
        s = h if g_of(h) == 0.0 else scipy.optimize.brentq(g_of, 0.0, h, xtol=EVENT_TIME_TOL)
        if best is None or s < best[1]:
            best = (i, float(s))
    assert best is not None, "called with no crossing"
    return best
