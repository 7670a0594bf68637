"""Return (Poincaré) maps of hybrid gaits, their fixed points and stability."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
import scipy.optimize

from pinleg._api import keyword_only
from pinleg.dynamics.hybrid.modes import Mode, Transition
from pinleg.dynamics.hybrid.simulate import HybridSimulation, simulate_hybrid
from pinleg.dynamics.integrate import TorqueFn
from pinleg.exceptions import NoEvent, NoPeriodicOrbit, UnknownName
from pinleg.model.mechanism import Mechanism


@keyword_only
def return_map(
    mech: Mechanism,
    modes: Mapping[str, Mode],
    start: str,
    *,
    event: str,
    build: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]],
    measure: Callable[[np.ndarray, np.ndarray], np.ndarray],
    dt: float,
    max_time: float,
    law: TorqueFn | None = None,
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
        dt: RK4 step [s] (fixed steps keep ``P`` smooth for central differences).
        max_time: Longest cycle to simulate [s].
        law: The torque law of modes without their own [N or N·m].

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
            mode.law,
        )
        for name, mode in modes.items()
    }

    def step(z: np.ndarray) -> tuple[np.ndarray, HybridSimulation]:
        q, v = build(np.asarray(z, dtype=float))
        # fixed RK4 steps: P is then smooth in z, as find_periodic_orbit's central
        # differences need (an adaptive step sequence would change between z ± h)
        sim = simulate_hybrid(
            mech, stopped, start, q, v, duration=max_time, dt=dt, law=law, method="rk4"
        )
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


@keyword_only
def periodic_orbit(
    step: Callable[[np.ndarray], tuple[np.ndarray, HybridSimulation]],
    z0: np.ndarray,
    *,
    tol: float = 1e-9,
    fd_step: float = 1e-6,
) -> PeriodicOrbit:
    """A fixed point ``P(z) = z`` of a return map, and its stability.

    Newton's method on ``P(z) − z`` with the central-difference Jacobian of the start
    (a few steps, until ``max |P(z) − z| ≤ tol``); if that does not converge, MINPACK's
    hybrid method from the best point. Then the eigenvalues of ``∂P/∂z`` at the fixed
    point: the Jacobian is evaluated again unless the point moved less than a hundredth
    of ``fd_step`` from where it was (a shift far below the differences' own resolution).
    A start that is a fixed point to ``tol`` already (an orbit designed in the zero
    dynamics, say) costs one step and one Jacobian.

    Args:
        step: A return map (:func:`return_map`).
        z0: A starting point (a state a few steps into a simulation that settles is good).
        tol: Required ``max |P(z) − z|`` (in the units of ``z``).
        fd_step: Step of the central differences of ``∂P/∂z`` (in the units of ``z``).

    Raises:
        NoPeriodicOrbit: The search did not reach ``tol``.
    """
    z0 = np.asarray(z0, dtype=float)
    eye = np.eye(len(z0))

    def jac(z: np.ndarray) -> np.ndarray:
        cols = []
        for k in range(len(z)):
            e = np.zeros(len(z))
            e[k] = fd_step
            cols.append((step(z + e)[0] - step(z - e)[0]) / (2 * fd_step))
        return np.column_stack(cols)

    def residual_at(z: np.ndarray) -> tuple[np.ndarray, float, HybridSimulation]:
        image, cycle = step(z)
        return image - z, float(np.max(np.abs(image - z))), cycle

    z = z0
    r, residual, cycle = residual_at(z)
    dp, at = None, z0
    for _ in range(8):  # Newton with the start's Jacobian (the chord method)
        if residual <= tol:
            break
        if dp is None:
            dp, at = jac(z), z.copy()
        try:
            z_new = z - np.linalg.solve(dp - eye, r)
        except np.linalg.LinAlgError:
            break
        r_new, res_new, cycle_new = residual_at(z_new)
        if not res_new < residual:  # no progress: leave it to MINPACK
            break
        z, r, residual, cycle = z_new, r_new, res_new, cycle_new
    if not residual <= tol:
        sol = scipy.optimize.root(
            lambda z: step(z)[0] - z, z, jac=lambda z: jac(z) - eye, tol=1e-14
        )
        z = sol.x
        r, residual, cycle = residual_at(z)
        if not residual <= tol:
            raise NoPeriodicOrbit(residual, sol.message)
        dp = None
    if dp is None or np.max(np.abs(z - at)) > 1e-2 * fd_step:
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
