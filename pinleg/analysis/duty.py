"""A motor's duty along a motion, and the gear and motor that serve it best.

:class:`MotorDuty` holds what a series elastic actuator's motor does along a motion (its
spring's force, its speed and acceleration at samples with quadrature weights), so that every
cost of Remy et al. (2012) is a function of the motor and its transmission alone; its methods
search the transmission that minimizes the losses or the electrical work and the smallest
motor that does the duty within its limits (:mod:`pinleg.model.drives` holds the models).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import brentq, minimize, minimize_scalar

from pinleg.exceptions import InvalidInput
from pinleg.model.drives import DCMotor, MotorScaling


@dataclass(frozen=True)
class MotorDuty:
    """What a motor does along a motion: its costs as functions of the motor and gear.

    A series elastic actuator's motor position ``u(t)`` and its spring's force ``F_l(t)`` at
    samples with quadrature weights fix every cost of Remy et al. (2012) up to the motor and its
    transmission: the costs of one motion under any motor, and the transmission (``u̇_max``,
    with ``P_max``, ``c_lim``, ``j_unsc`` fixed, as Remy et al. (2012) does) or the motor size
    (``ρ_mot``) that minimizes them (Remy et al.'s Fig. 7 evaluates each gait so).

    Attributes:
        weights: Quadrature weights of the samples [s] (``∫ f dt ≈ Σ w f``).
        load: The spring's force on the motor ``F_l`` [N or N·m].
        speed: ``u̇`` [m/s or rad/s].
        acceleration: ``ü`` [m/s² or rad/s²].
    """

    weights: np.ndarray
    load: np.ndarray
    speed: np.ndarray
    acceleration: np.ndarray

    def __post_init__(self) -> None:
        arrays = [
            np.asarray(getattr(self, f), dtype=float).ravel()
            for f in ("weights", "load", "speed", "acceleration")
        ]
        if len({a.size for a in arrays}) != 1 or not arrays[0].size:
            raise InvalidInput(
                "MotorDuty", "need weights, load, speed and acceleration of one non-zero length"
            )
        if not all(np.all(np.isfinite(a)) for a in arrays):
            raise InvalidInput("MotorDuty", "contains NaN or inf")
        for f, a in zip(("weights", "load", "speed", "acceleration"), arrays, strict=True):
            object.__setattr__(self, f, a)

    @classmethod
    def trapezoidal(
        cls, t: ArrayLike, load: ArrayLike, speed: ArrayLike, acceleration: ArrayLike
    ) -> MotorDuty:
        """Samples at times ``t``, integrated by the trapezoidal rule.

        Times must not decrease; a time repeated at an event adds nothing.
        """
        t = np.asarray(t, dtype=float).ravel()
        dt = np.diff(t)
        if np.any(dt < 0):
            raise InvalidInput("t", "times must not decrease")
        w = np.zeros_like(t)
        w[:-1] += 0.5 * dt
        w[1:] += 0.5 * dt
        return cls(w, np.asarray(load), np.asarray(speed), np.asarray(acceleration))

    def _integral(self, f: np.ndarray) -> float:
        return float(self.weights @ f)

    def force_squared(self) -> float:
        """``c_F2 = ∫ F_l² dt`` (Eq. 14) [N² s]."""
        return self._integral(self.load**2)

    def positive_work(self) -> float:
        """``c_mech = ∫ max(F_l u̇, 0) dt`` (Eq. 19) [J]."""
        return self._integral(np.maximum(self.load * self.speed, 0.0))

    def copper_loss(self, motor: DCMotor) -> float:
        """``c_loss = ∫ F_mot² u̇_max²/P_max dt`` (Eq. 15), ``F_mot`` from Eq. 9 [J]."""
        return self._integral(motor.thermal_loss(motor.motor_force(self.load, self.acceleration)))

    def electrical_work(self, motor: DCMotor) -> float:
        """``c_el = ∫ max(F_mot u̇ + P_loss, 0) dt`` (Eq. 20) [J]."""
        force = motor.motor_force(self.load, self.acceleration)
        return self._integral(np.maximum(motor.electrical_power(force, self.speed), 0.0))

    def loss_optimal(self, motor: DCMotor) -> DCMotor:
        """The motor on the transmission that minimizes :meth:`copper_loss`.

        ``c_loss(v) = (v² ∫F_l² + 2 j ∫F_l ü + j² ∫ü²/v²)/P_max`` with ``j = j_unsc``, so
        ``v⁴ = j² ∫ü² / ∫F_l²`` exactly (Eq. 17 is its estimate from the active acceleration).
        """
        f2, a2 = self.force_squared(), self._integral(self.acceleration**2)
        if f2 <= 0 or a2 <= 0 or motor.inertia <= 0:
            raise InvalidInput(
                "MotorDuty",
                "the copper losses have no optimal transmission "
                "without load, acceleration and rotor inertia",
            )
        return dataclasses.replace(
            motor, max_speed=float(np.sqrt(motor.inertia) * (a2 / f2) ** 0.25)
        )

    def electrical_optimal(self, motor: DCMotor, span: float = 100.0) -> DCMotor:
        """The motor on the transmission that minimizes :meth:`electrical_work`.

        A bounded scalar search in ``log u̇_max`` within ``span`` either side of the
        copper-loss optimum (a coarse grid first: the positive part makes the cost
        piecewise smooth).
        """
        centre = np.log(self.loss_optimal(motor).max_speed)

        def cost(log_v: float) -> float:
            return self.electrical_work(dataclasses.replace(motor, max_speed=float(np.exp(log_v))))

        grid = centre + np.linspace(-np.log(span), np.log(span), 41)
        k = int(np.argmin([cost(x) for x in grid]))
        lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
        best = minimize_scalar(cost, bounds=(lo, hi), method="bounded", options={"xatol": 1e-10})
        return dataclasses.replace(motor, max_speed=float(np.exp(best.x)))

    def limit_use(self, motor: DCMotor) -> float:
        """The largest ratio of Eq. 8's quantities to their limits (≤ 1: within)."""
        force = np.abs(motor.motor_force(self.load, self.acceleration)).max()
        return float(max(force / motor.force_limit, np.abs(self.speed).max() / motor.speed_limit))

    def smallest_motor(
        self, scaling: MotorScaling, bounds: tuple[float, float] = (1e-3, 1e3)
    ) -> tuple[float, DCMotor]:
        """``c_peak``: the smallest ``ρ_mot`` (Eq. 21) within Eq. 8's limits, and its motor.

        The motor is ``scaling.motor(ρ, u̇_max)`` on the best transmission.

        For each ``u̇_max`` the smallest ``ρ`` with ``limit_use ≤ 1`` (a grid in ``log ρ``,
        then bisection: a bigger motor is stronger, but its heavier rotor needs more force,
        so the feasible sizes need not reach the upper bound); the transmission then
        minimizes it (a grid, then a bounded search in ``log u̇_max``).

        Raises:
            InvalidInput: No motor within ``bounds`` can do the duty.
        """
        lo, hi = np.log(bounds[0]), np.log(bounds[1])
        peak_speed = float(np.abs(self.speed).max())

        def use(log_rho: float, log_v: float) -> float:
            return np.log(
                self.limit_use(scaling.motor(float(np.exp(log_rho)), float(np.exp(log_v))))
            )

        rhos = np.linspace(lo, hi, 121)
        # Eq. 10's laws on the whole grid of sizes at once: P_max, c_lim and j_unsc per ρ
        (ap, ep), (aj, ej), (ac, ec) = scaling.power, scaling.inertia, scaling.loss_limit
        masses = np.exp(rhos)
        powers, limits = ap * masses**ep, np.minimum(ac * masses**ec, 1.0)
        inertias = aj * masses**ej

        def uses_of(log_v: float) -> np.ndarray:
            # limit_use of every size on the grid (what use() gives one by one)
            v = float(np.exp(log_v))
            force = np.abs(self.load + np.outer(inertias / v**2, self.acceleration)).max(axis=1)
            with np.errstate(divide="ignore"):
                return np.log(
                    np.maximum(force / (limits * powers / v), peak_speed / (v * (1.0 - limits)))
                )

        def rho_of(log_v: float) -> float:
            # a bigger motor is stronger but its rotor heavier: the feasible sizes are an
            # interval, found on a grid, its lower end refined by bisection
            uses = uses_of(log_v)
            ok = np.flatnonzero(uses <= 0)
            if not len(ok):
                return hi + float(uses.min())  # infeasible: above the bound, graded
            k = int(ok[0])
            if k == 0:
                return lo
            return float(brentq(use, rhos[k - 1], rhos[k], args=(log_v,), xtol=1e-12))

        centre = np.log(max(peak_speed, 1e-9))
        grid = centre + np.linspace(-1.0, np.log(1e3), 61)
        values = [rho_of(x) for x in grid]
        k = int(np.argmin(values))
        if values[k] > hi:
            raise InvalidInput("MotorDuty", f"no motor with ρ_mot in {bounds} does this duty")
        a, b = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
        best = minimize_scalar(rho_of, bounds=(a, b), method="bounded", options={"xatol": 1e-10})
        start = (float(best.fun), float(best.x)) if best.fun <= values[k] else (values[k], grid[k])

        # the optimum may sit where the feasible sizes shrink to a point (narrower than the
        # grid): polish (log ρ, log u̇_max) under every sample's limits
        def margins(x: np.ndarray) -> np.ndarray:
            motor = scaling.motor(*(float(y) for y in np.exp(x)))
            force = np.abs(motor.motor_force(self.load, self.acceleration))
            return np.concatenate(
                [1 - force / motor.force_limit, 1 - np.abs(self.speed) / motor.speed_limit]
            )

        polished = minimize(
            lambda x: x[0],
            np.array(start),
            jac=lambda x: np.array([1.0, 0.0]),
            method="SLSQP",
            constraints=[{"type": "ineq", "fun": margins}],
            bounds=[(lo, hi), (None, None)],
            options={"ftol": 1e-12},
        )
        log_rho, log_v = start
        if polished.success and margins(polished.x).min() >= -1e-12 and polished.x[0] < log_rho:
            log_rho, log_v = (float(x) for x in polished.x)
        rho = float(np.exp(log_rho))
        return rho, scaling.motor(rho, float(np.exp(log_v)))
