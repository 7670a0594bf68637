"""Hybrid simulation: phases with their own feet on the ground, guards and reset maps.

A legged robot's motion is a sequence of continuous phases (flight, single support, stance)
joined by discrete events (touchdown, lift-off). Here a phase is a :class:`Mode`: the feet it
holds on the ground (bilateral point contacts, no slip) and the :class:`Transition` s that
leave it. A transition fires when its guard ``g(t, q, v)`` crosses zero from above; its reset
map turns the state just before the event into the state just after (an impact, a
relabelling of the legs, or nothing), and the motion continues in the target mode.

:func:`simulate_hybrid` integrates each phase with RK4 (loops projected after every step, as
:func:`pinleg.dynamics.simulate`), locates each guard crossing inside its step by Brent's
method on the step length, and records every event with the states on both sides. Guards and
resets for the usual cases: :func:`foot_height`, :func:`normal_force`,
:func:`friction_margin`, :func:`impact_reset`. Seed 003's walking biped is
``single support → (swing foot reaches the ground: impact, legs swapped) → single support``;
seed 004's hopper is
``flight → (touchdown: impact) → stance → (normal force reaches zero) → flight``.
:func:`contact_modes` builds the modes of a robot with several feet (every set of feet on
the ground, touchdowns resolved by unilateral impacts). :func:`return_map` and
:func:`periodic_orbit` give a gait's step-to-step map, its fixed point and its stability.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import scipy.optimize

from pinleg import kinematics as kin
from pinleg.dynamics._common import check_state, foot_ids, max_abs
from pinleg.dynamics.forward import (
    TorqueFn,
    _project,
    forward_dynamics,
    forward_solver,
    rk4_step,
    torque_law,
)
from pinleg.dynamics.impact import impact, unilateral_impact
from pinleg.exceptions import InvalidInput, NonFiniteResult, PinlegError, UnknownName
from pinleg.mechanism import Mechanism

GuardFn = Callable[[float, np.ndarray, np.ndarray], float]
ResetFn = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]

#: Events are located to this tolerance on the time of the crossing [s].
EVENT_TIME_TOL = 1e-13
#: A guard below ``-ENTRY_TOL`` (in its own units) when its mode is entered, or that starts
#: within ``ENTRY_TOL`` of zero and is below ``-ENTRY_TOL`` after the first step, fires at
#: the entry: the phase lasts no time (a foot that touches down while its actuators pull it
#: up lifts off at once).
ENTRY_TOL = 1e-9


class TooManyEvents(PinlegError):
    """More events than allowed: guards that keep firing (chattering, Zeno behaviour)."""

    def __init__(self, count: int, t: float, last: str):
        self.count, self.t, self.last = count, float(t), last
        super().__init__(
            f"{count} events by t = {t:.6g} s (the last: {last!r}); guards keep firing. "
            "Either the motion really has ever more events (raise max_events), or each mode "
            "is entered past another's guard: for example a no-slip foot that lifts off while "
            "the ground still pushes it sideways falls back at once (watch friction_margin)"
        )


@dataclass(frozen=True)
class Transition:
    """A way out of a mode.

    Attributes:
        name: Name of the event (``"touchdown"``).
        guard: ``g(t, q, v)``; the transition fires when it crosses zero from above.
        target: Name of the mode entered; ``None`` ends the simulation at the event (a fall,
            a foot that starts to slip); or ``(q⁺, v⁺) -> name`` to choose it from the state
            after the reset (which feet an impact left on the ground).
        reset: ``(q⁻, v⁻) -> (q⁺, v⁺)``; ``None`` keeps the state.
    """

    name: str
    guard: GuardFn
    target: str | None | Callable[[np.ndarray, np.ndarray], str]
    reset: ResetFn | None = None


@dataclass(frozen=True)
class Mode:
    """A continuous phase.

    Attributes:
        contacts: Feet held on the ground during the phase.
        transitions: The events that end it.
        tau_act: The phase's own torque law ``(t, q, v) -> τ_act`` (a stance controller, a
            flight controller); ``None`` uses the simulation's.
    """

    contacts: tuple[str, ...] = ()
    transitions: tuple[Transition, ...] = ()
    tau_act: TorqueFn | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "contacts", tuple(self.contacts))
        object.__setattr__(self, "transitions", tuple(self.transitions))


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
        position_drift: Loop residual removed by the projection after each step [m].
        contact_drift: Largest displacement of a held foot from where its phase began [m].
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    tau_act: np.ndarray
    mode: np.ndarray
    events: tuple[Event, ...]
    position_drift: np.ndarray
    contact_drift: np.ndarray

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


def foot_height(mech: Mechanism, foot: str, ground: float = 0.0) -> GuardFn:
    """Guard: height of ``foot`` above a horizontal ground at ``z = ground`` [m].

    Crossing from above is touchdown. A walking biped's swing foot passes the ground at
    mid-stride; a guard that only lands a foot ahead of the stance foot, and stays continuous
    (a jump in a guard reads as a crossing), is
    ``max(height(t, q, v), x_stance(q) − x_swing(q))``.
    """
    foot_ids(mech, [foot])  # raises UnknownName early

    def guard(t: float, q: np.ndarray, v: np.ndarray) -> float:
        return float(kin.foot_position(mech, q, foot)[2] - ground)

    return guard


def _ground_force(
    mech: Mechanism, foot: str, contacts: Sequence[str], tau_act: TorqueFn | None
) -> Callable[[float, np.ndarray, np.ndarray], np.ndarray]:
    """``(t, q, v) ->`` the ground's force on ``foot`` [N] in a phase holding ``contacts``."""
    contacts = tuple(contacts)
    if foot not in contacts:
        raise InvalidInput("foot", f"{foot!r} is not among the contacts {contacts}")
    index = contacts.index(foot)
    torque = torque_law(mech, tau_act)

    def force(t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        return forward_dynamics(mech, q, v, torque(t, q, v), contacts).contact_forces[index]

    return force


def normal_force(
    mech: Mechanism,
    foot: str,
    contacts: Sequence[str],
    tau_act: TorqueFn | None = None,
    axis: int = 2,
) -> GuardFn:
    """Guard: the ground's force on ``foot`` along world ``axis`` in a phase holding ``contacts``.

    Crossing from above is lift-off (a unilateral contact stops pushing). The tangential
    force is not watched: where it matters add :func:`friction_margin`. ``tau_act`` must be
    the torque law the simulation uses (default zero).
    """
    force = _ground_force(mech, foot, contacts, tau_act)

    def guard(t: float, q: np.ndarray, v: np.ndarray) -> float:
        return float(force(t, q, v)[axis])

    return guard


def friction_margin(
    mech: Mechanism,
    foot: str,
    contacts: Sequence[str],
    mu: float,
    tau_act: TorqueFn | None = None,
) -> GuardFn:
    """Guard: ``μ F_z − ‖F_t‖`` of the ground's force on ``foot`` (horizontal ground).

    The held feet are no-slip contacts that take any tangential force; crossing zero from
    above is where a foot with friction coefficient ``mu`` would start to slip. Pair it with
    ``target=None`` to stop there, or with a mode of your own. ``tau_act`` must be the torque
    law the simulation uses.
    """
    if not mu > 0:
        raise InvalidInput("mu", f"friction coefficient must be positive, got {mu}")
    force = _ground_force(mech, foot, contacts, tau_act)

    def guard(t: float, q: np.ndarray, v: np.ndarray) -> float:
        f = force(t, q, v)
        return float(mu * f[2] - np.hypot(f[0], f[1]))

    return guard


def impact_reset(
    mech: Mechanism,
    contacts: Sequence[str],
    restitution: float = 0.0,
    actuators: str = "free",
    relabel: ResetFn | None = None,
) -> ResetFn:
    """Reset map: a rigid impact of ``contacts``, then an optional relabelling.

    The impact is :func:`pinleg.dynamics.impact` (perfectly inelastic by default, actuators
    free); the relabelling, for instance seed 003's
    :func:`~pinleg.dynamics.swap_legs_three_link`.
    """
    contacts = tuple(contacts)
    foot_ids(mech, contacts)

    def reset(q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        v_plus = impact(mech, q, v, contacts, restitution, actuators).v_plus
        return (q, v_plus) if relabel is None else relabel(q, v_plus)

    return reset


def _check_modes(mech: Mechanism, modes: Mapping[str, Mode], start: str) -> None:
    names = list(modes)
    if start not in modes:
        raise UnknownName("mode", start, names, mech.name)
    for name, mode in modes.items():
        foot_ids(mech, mode.contacts)
        for tr in mode.transitions:
            if isinstance(tr.target, str) and tr.target not in modes:
                raise UnknownName(f"target mode of {name}/{tr.name}", tr.target, names, mech.name)


def _guard_value(tr: Transition, t: float, q: np.ndarray, v: np.ndarray) -> float:
    g = float(tr.guard(t, q, v))
    if not np.isfinite(g):
        raise NonFiniteResult(f"guard {tr.name!r}", f"g = {g} at t = {t:.6g} s")
    return g


def simulate_hybrid(
    mech: Mechanism,
    modes: Mapping[str, Mode],
    start: str,
    q0: np.ndarray,
    v0: np.ndarray,
    duration: float,
    dt: float,
    tau_act: TorqueFn | None = None,
    max_events: int = 1000,
) -> HybridSimulation:
    """Integrate a hybrid system of modes, guards and resets.

    A transition fires when its guard crosses zero from above inside a step, or at the entry
    of its mode when the state comes in already past the guard (see :data:`ENTRY_TOL`):
    that phase then lasts no time.

    Args:
        mech: The mechanism.
        modes: ``{name: Mode}``.
        start: The mode at ``t = 0``.
        q0: Initial configuration (closed loops), shape ``(nq,)``.
        v0: Initial velocity, consistent with the loops and the start mode's contacts.
        duration: Simulated time [s].
        dt: RK4 step [s]; a step that crosses a guard is cut at the crossing.
        tau_act: ``(t, q, v) -> τ_act`` [N or N·m] for the modes without their own
            (default zero).
        max_events: Raise :class:`TooManyEvents` beyond this many events.

    Returns:
        The :class:`HybridSimulation`.

    Raises:
        UnknownName: A mode, target mode or foot that does not exist.
        TooManyEvents: Guards kept firing.
        NonFiniteResult: A guard or the dynamics gave NaN or inf.
    """
    _check_modes(mech, modes, start)
    q, v = check_state(mech, q0, v0)
    if not (dt > 0 and duration >= 0):
        raise InvalidInput("dt, duration", f"need dt > 0 and duration ≥ 0, got {dt}, {duration}")
    law = [torque_law(mech, tau_act)]  # the torque law of the current mode

    def torque(t: float, qq: np.ndarray, vv: np.ndarray) -> np.ndarray:
        return law[0](t, qq, vv)

    model = mech.model
    name, t = start, 0.0
    ts, qs, vs, taus, names, pdrift, cdrift = [], [], [], [], [], [], []
    events: list[Event] = []

    def record(tt: float, qq: np.ndarray, vv: np.ndarray, mode: str, dp: float, anchors) -> None:
        ts.append(tt)
        qs.append(qq)
        vs.append(vv)
        taus.append(torque(tt, qq, vv))
        names.append(mode)
        pdrift.append(dp)
        cdrift.append(
            max(
                (float(np.linalg.norm(kin.foot_position(mech, qq, f) - p0)) for f, p0 in anchors),
                default=0.0,
            )
        )

    while True:
        mode = modes[name]
        law[0] = torque_law(mech, mode.tau_act if mode.tau_act is not None else tau_act)
        solver = forward_solver(mech, mode.contacts)
        anchors = [(f, kin.foot_position(mech, q, f)) for f in mode.contacts]

        def accel(tt: float, qq: np.ndarray, vv: np.ndarray, solver=solver) -> np.ndarray:
            return solver.accelerations(qq, vv, torque(tt, qq, vv))

        record(t, q, v, name, 0.0, anchors)
        g_now = [_guard_value(tr, t, q, v) for tr in mode.transitions]
        # a state that enters a mode already past one of its guards leaves it at once
        fired = next((i for i, g in enumerate(g_now) if g < -ENTRY_TOL), None)
        first = True
        while t < duration - 1e-15 and fired is None:
            h = min(dt, duration - t)
            q1, v1 = rk4_step(model, accel, t, q, v, h)
            g_next = [_guard_value(tr, t + h, q1, v1) for tr in mode.transitions]
            pairs = list(zip(g_now, g_next, strict=True))
            crossing = [i for i, (a, b) in enumerate(pairs) if a > 0 >= b]
            if first and not crossing:  # entered on a guard (≈ 0) and moving past it
                fired = next(
                    (i for i, (a, b) in enumerate(pairs) if a <= 0 and b < -ENTRY_TOL), None
                )
                if fired is not None:
                    break
            first = False
            if crossing:
                fired, s = _locate(mode, crossing, accel, model, t, q, v, h, g_now)
                q1, v1 = rk4_step(model, accel, t, q, v, s) if s < h else (q1, v1)
                h = s
            q1, v1, dp, _ = _project(mech, q1, v1)
            t, q, v = t + h, q1, v1
            record(t, q, v, name, dp, anchors)
            g_now = g_next
        if fired is None:
            break
        tr = mode.transitions[fired]
        g_at = _guard_value(tr, t, q, v)
        q_plus, v_plus = (q, v) if tr.reset is None else tr.reset(q, v)
        q_plus, v_plus = check_state(mech, q_plus, v_plus)
        target = tr.target(q_plus, v_plus) if callable(tr.target) else tr.target
        if target is not None and target not in modes:
            raise UnknownName(f"target mode of {name}/{tr.name}", target, list(modes), mech.name)
        events.append(Event(t, tr.name, name, target, q, v, q_plus, v_plus, g_at))
        if len(events) > max_events:
            raise TooManyEvents(len(events), t, tr.name)
        if target is None:
            break
        name, q, v = target, q_plus, v_plus  # recorded at the top of the next phase
    return HybridSimulation(
        t=np.array(ts),
        q=np.array(qs),
        v=np.array(vs),
        tau_act=np.array(taus),
        mode=np.array(names),
        events=tuple(events),
        position_drift=np.array(pdrift),
        contact_drift=np.array(cdrift),
    )


def _locate(mode, crossing, accel, model, t, q, v, h, g_now) -> tuple[int, float]:
    """The earliest guard crossing in the step: (transition index, step length to it)."""
    best = None
    for i in crossing:
        tr = mode.transitions[i]

        def g_of(s: float, tr: Transition = tr) -> float:
            qs, vs = rk4_step(model, accel, t, q, v, s)
            return _guard_value(tr, t + s, qs, vs)

        # g(0) > 0 ≥ g(h): a root lies in (0, h]
        s = h if g_of(h) == 0.0 else scipy.optimize.brentq(g_of, 0.0, h, xtol=EVENT_TIME_TOL)
        if best is None or s < best[1]:
            best = (i, s)
    return best


class NoEvent(PinlegError):
    """A return map's event did not happen (the time ran out, or another event ended it)."""

    def __init__(self, event: str, why: str):
        self.event, self.why = event, why
        super().__init__(f"no {event!r} event: {why}")


def return_map(
    mech: Mechanism,
    modes: Mapping[str, Mode],
    start: str,
    event: str,
    build: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]],
    measure: Callable[[np.ndarray, np.ndarray], np.ndarray],
    dt: float,
    max_time: float,
    tau_act: TorqueFn | None = None,
) -> Callable[[np.ndarray], tuple[np.ndarray, HybridSimulation]]:
    """The Poincaré (step-to-step) map of a hybrid gait on the section after ``event``.

    ``P(z) = measure(q⁺, v⁺)``, where ``(q⁺, v⁺)`` is the state just after the first
    ``event`` transition fired by a simulation started in mode ``start`` at ``build(z)``.
    ``build`` and ``measure`` choose the coordinates of the section (for a walker: the
    post-impact joint angles and rates, leaving out the position along the ground, which
    advances every step).

    Args:
        mech: The mechanism.
        modes: ``{name: Mode}``.
        start: The mode each cycle starts in.
        event: Name of the transition whose post-reset state is the section.
        build: ``z -> (q, v)``, a consistent state on the section.
        measure: ``(q⁺, v⁺) -> z``.
        dt: RK4 step [s].
        max_time: Longest cycle to simulate [s].
        tau_act: The torque law of modes without their own [N or N·m].

    Returns:
        ``P``: ``z -> (P(z), the simulation of that cycle)``.

    Raises (when ``P`` is called):
        NoEvent: ``event`` did not fire within ``max_time``, or another terminal event came
            first.
    """
    if not any(tr.name == event for mode in modes.values() for tr in mode.transitions):
        names = sorted({tr.name for mode in modes.values() for tr in mode.transitions})
        raise UnknownName("transition", event, names, mech.name)
    stopped = {
        name: Mode(
            mode.contacts,
            tuple(
                Transition(tr.name, tr.guard, None, tr.reset) if tr.name == event else tr
                for tr in mode.transitions
            ),
            mode.tau_act,
        )
        for name, mode in modes.items()
    }

    def step(z: np.ndarray) -> tuple[np.ndarray, HybridSimulation]:
        q, v = build(np.asarray(z, dtype=float))
        sim = simulate_hybrid(mech, stopped, start, q, v, max_time, dt, tau_act)
        last = sim.events[-1] if sim.events else None
        if last is None or last.name != event:
            why = f"none within {max_time} s" if last is None else f"{last.name!r} came first"
            raise NoEvent(event, why)
        return np.asarray(measure(last.q_plus, last.v_plus), dtype=float), sim

    return step


@dataclass(frozen=True)
class PeriodicOrbit:
    """A fixed point of a return map, and its stability.

    Attributes:
        z: The fixed point ``P(z) = z``.
        residual: ``max |P(z) − z|``.
        jacobian: ``∂P/∂z`` at ``z`` (central differences).
        eigenvalues: Of ``jacobian``; the orbit is locally stable when all ``|λ| < 1``.
        stable: Whether all ``|λ| < 1``.
        period: Duration of one cycle [s].
        cycle: The simulation of one cycle from ``z``.
    """

    z: np.ndarray
    residual: float
    jacobian: np.ndarray
    eigenvalues: np.ndarray
    stable: bool
    period: float
    cycle: HybridSimulation


class NoPeriodicOrbit(PinlegError):
    """The search for a fixed point of a return map did not converge."""

    def __init__(self, residual: float, detail: str):
        self.residual = float(residual)
        super().__init__(
            f"no periodic orbit found: |P(z) - z| = {self.residual:.3e} ({detail}); try "
            "another starting point"
        )


def periodic_orbit(
    step: Callable[[np.ndarray], tuple[np.ndarray, HybridSimulation]],
    z0: np.ndarray,
    tol: float = 1e-9,
    fd_step: float = 1e-6,
) -> PeriodicOrbit:
    """A fixed point ``P(z) = z`` of a return map, and its stability.

    Root finding on ``P(z) − z`` (MINPACK's hybrid method with central-difference
    Jacobians), then the eigenvalues of ``∂P/∂z`` at the fixed point.

    Args:
        step: A return map (:func:`return_map`).
        z0: A starting point (a state a few steps into a simulation that settles is good).
        tol: Required ``max |P(z) − z|`` (in the units of ``z``).
        fd_step: Step of the central differences of ``∂P/∂z`` (in the units of ``z``).

    Raises:
        NoPeriodicOrbit: The search did not reach ``tol``.
    """
    z0 = np.asarray(z0, dtype=float)

    def jac(z: np.ndarray) -> np.ndarray:
        cols = []
        for k in range(len(z)):
            e = np.zeros(len(z))
            e[k] = fd_step
            cols.append((step(z + e)[0] - step(z - e)[0]) / (2 * fd_step))
        return np.column_stack(cols)

    sol = scipy.optimize.root(
        lambda z: step(z)[0] - z, z0, jac=lambda z: jac(z) - np.eye(len(z)), tol=1e-14
    )
    z = sol.x
    image, cycle = step(z)
    residual = float(np.max(np.abs(image - z)))
    if not residual <= tol:
        raise NoPeriodicOrbit(residual, sol.message)
    dp = jac(z)
    eig = np.linalg.eigvals(dp)
    return PeriodicOrbit(
        z=z,
        residual=residual,
        jacobian=dp,
        eigenvalues=eig,
        stable=bool(np.all(np.abs(eig) < 1)),
        period=float(cycle.t[-1]),
        cycle=cycle,
    )


def mode_name(feet: Sequence[str]) -> str:
    """Name of the contact mode holding ``feet``: ``"flight"``, or the feet joined by ``+``."""
    return "+".join(sorted(feet)) if feet else "flight"


def contact_modes(
    mech: Mechanism,
    feet: Sequence[str] | None = None,
    restitution: float = 0.0,
    ground: float = 0.0,
    mu: float | None = None,
    tau_act: TorqueFn | None = None,
    touch_tol: float = 1e-9,
) -> dict[str, Mode]:
    """A mode for every set of feet on a horizontal ground, with the events between them.

    From the mode holding the feet ``S`` (named by :func:`mode_name`):

    * a foot ``f ∉ S`` reaching the ground fires ``"touchdown <f>"``: a
      :func:`unilateral_impact` among ``S``, ``f`` and every other foot at the ground
      (within ``touch_tol``) decides which feet strike together, and the motion continues in
      the mode of the feet left at rest on the ground;
    * a foot ``f ∈ S`` whose vertical ground force reaches zero fires ``"liftoff <f>"``;
    * with ``mu``, a foot whose friction margin ``μ F_z − |F_t|`` reaches zero fires
      ``"slip <f>"``, which ends the simulation (sliding is not modelled).

    ``tau_act`` must be the torque law of the simulation (the lift-off and slip guards
    evaluate the ground forces with it).

    Args:
        mech: The mechanism.
        feet: The feet that may touch the ground (default: all).
        restitution: Of the touchdown impacts, in ``[0, 1]``.
        ground: Height of the ground [m].
        mu: Friction coefficient of the slip guards [1]; ``None``: no slip guards.
        tau_act: ``(t, q, v) -> τ_act`` [N or N·m].
        touch_tol: Height within which a foot counts as at the ground [m].
    """
    feet = tuple(mech.feet if feet is None else feet)
    foot_ids(mech, feet)

    def resting(q: np.ndarray, v: np.ndarray) -> str:
        on = [
            f
            for f in feet
            if abs(kin.foot_position(mech, q, f)[2] - ground) <= touch_tol
            and np.max(np.abs(kin.foot_velocity(mech, q, v, f))) <= 1e-9 * max(1.0, max_abs(v))
        ]
        return mode_name(on)

    def landing(held: tuple[str, ...], foot: str) -> ResetFn:
        def reset(q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            near = [
                f
                for f in feet
                if f not in held
                and f != foot
                and abs(kin.foot_position(mech, q, f)[2] - ground) <= touch_tol
            ]
            _, hit = unilateral_impact(mech, q, v, (*held, foot, *near), restitution)
            return q, hit.v_plus

        return reset

    from itertools import combinations

    modes: dict[str, Mode] = {}
    for size in range(len(feet) + 1):
        for held in combinations(feet, size):
            out = [
                Transition(
                    f"touchdown {f}", foot_height(mech, f, ground), resting, landing(held, f)
                )
                for f in feet
                if f not in held
            ]
            for f in held:
                rest = tuple(g for g in held if g != f)
                out.append(
                    Transition(
                        f"liftoff {f}", normal_force(mech, f, held, tau_act), mode_name(rest)
                    )
                )
                if mu is not None:
                    out.append(
                        Transition(f"slip {f}", friction_margin(mech, f, held, mu, tau_act), None)
                    )
            modes[mode_name(held)] = Mode(held, tuple(out))
    return modes
