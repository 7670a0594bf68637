"""Errors raised by pinleg.

Every error a user can cause is a :class:`PinlegError`; each subclass keeps the offending data as
attributes and builds its own message from it, so a caller can both print and inspect it.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from os import PathLike

import numpy as np


class PinlegError(Exception):
    """Base class of every error pinleg raises on bad input or an impossible request.

    Errors pickle with their constructor's arguments and attributes, so an error raised in
    a worker process (:func:`pinleg.analysis.sweep`) reaches the caller intact.
    """

    _init_args: tuple[tuple, dict]

    def __new__(cls, *args: object, **kwargs: object):  # noqa: D102 (keeps the arguments)
        self = super().__new__(cls, *args)
        self._init_args = (args, kwargs)
        return self

    def __reduce__(self):
        args, kwargs = getattr(self, "_init_args", (self.args, {}))
        state = {k: v for k, v in self.__dict__.items() if k != "_init_args"}
        return (_rebuild, (type(self), args, kwargs, state))


def _rebuild(cls: type, args: tuple, kwargs: dict, state: dict) -> PinlegError:
    error = cls(*args, **kwargs)
    error.__dict__.update(state)
    return error


def _fmt(values: Sequence[float] | np.ndarray) -> str:
    return "[" + ", ".join(f"{float(v):.6g}" for v in np.ravel(values)) + "]"


def _plural(noun: str) -> str:
    """``study`` → ``studies``, ``foot`` → ``feet``, ``joint`` → ``joints``."""
    last = noun.rsplit(" ", 1)[-1]
    irregular = {"foot": "feet"}
    if last in irregular:
        return noun[: len(noun) - len(last)] + irregular[last]
    if last.endswith("y") and last[-2:-1] not in "aeiou":
        return noun[:-1] + "ies"
    return noun + "s"


def _names(names: Iterable[str], limit: int = 40) -> str:
    names = list(names)
    shown = ", ".join(names[:limit])
    return shown + (f", ... ({len(names) - limit} more)" if len(names) > limit else "")


class DescriptionError(PinlegError):
    """A robot description (xacro, URDF, SDF, MJCF) is malformed or inconsistent."""

    def __init__(self, source: str, problem: str):
        self.source = source
        self.problem = problem
        super().__init__(f"{source}: {problem}")


class UnknownRobot(PinlegError):
    """A robot name that is neither bundled, an example-robot-data robot, nor a file."""

    def __init__(self, name: str, available: Iterable[str]):
        self.name = name
        self.available = list(available)
        super().__init__(
            f"unknown robot {name!r}; bundled robots: {_names(self.available)} "
            "(or give a path to a .urdf, .xacro, .sdf or .xml file)"
        )


class MissingData(PinlegError):
    """A data file pinleg ships (a bundled robot's source, parameters or URDF) is missing.

    The installation is incomplete: a wheel built without ``robots/`` and ``urdf/``, or a
    source tree with files deleted.
    """

    def __init__(self, what: str, path: str | PathLike[str]):
        self.what, self.path = what, str(path)
        super().__init__(
            f"missing data for {what}: {self.path} does not exist; the installation is "
            "incomplete (reinstall pinleg, or restore the file from the repository)"
        )


class UnknownName(PinlegError):
    """A link, joint, frame or foot name that the model does not have."""

    def __init__(self, kind: str, name: str, available: Iterable[str], where: str = ""):
        self.kind = kind
        self.name = name
        self.available = list(available)
        place = f" in {where}" if where else ""
        super().__init__(
            f"unknown {kind} {name!r}{place}; available {_plural(kind)}: {_names(self.available)}"
        )


class UnknownLink(UnknownName):
    """A link name that the model does not have (for example in a ``<loop_joint>``)."""

    def __init__(self, name: str, available: Iterable[str], where: str = ""):
        super().__init__("link", name, available, where)


class InvalidInput(PinlegError):
    """A numeric input with the wrong shape, or containing NaN or inf."""

    def __init__(self, what: str, problem: str):
        self.what = what
        self.problem = problem
        super().__init__(f"{what}: {problem}")


class NearSingular(UserWarning):
    """A result computed close to a singular pose: finite, but ill-conditioned.

    Warned (not raised) when the loop Jacobian's dependent block has a condition number
    above :data:`pinleg.numerics.linalg.LOOP_COND_WARN` (but below the refusal threshold
    :data:`~pinleg.numerics.linalg.LOOP_COND_MAX`): forces there grow like the condition
    number; or when the actuator forces exceed
    :data:`~pinleg.numerics.linalg.FORCE_AMPLIFICATION_WARN` times the largest joint-space
    load (``measure`` says which). For a strict mode, make it an error with Python's
    warning filters:
    ``warnings.simplefilter("error", pinleg.exceptions.NearSingular)``.
    """

    def __init__(
        self, what: str, cond: float, warn_above: float, measure: str = "condition number"
    ):
        self.what, self.cond, self.warn_above = what, float(cond), float(warn_above)
        self.measure = measure
        super().__init__(
            f"{what} is near a singular pose: {measure} {self.cond:.3g} "
            f"(warned above {self.warn_above:.0e}); its forces may be large and inaccurate"
        )


class ShortStroke(UserWarning):
    """An actuator's declared range is wider than the loops let it move.

    Warned when a robot is loaded whose loops close, from the reference posture, over only
    part of an actuator's declared stroke (the message names the file, the actuator, both
    intervals and what stops it). A geometry search (:func:`pinleg.analysis.design.evaluate`)
    records it on the candidate instead of printing it.
    """


class LoopNotClosed(PinlegError):
    """The loops are not closed to the tolerance.

    Raised by assembly when it cannot close them (and meet the foot targets), and by the
    functions that need a closed state when they are given an open one
    (``quantity="position"``: ``max |φ(q)|`` [m]) or a velocity that breaks the loops
    (``quantity="velocity"``: ``max |J v|`` [m/s]).
    """

    def __init__(
        self,
        residual: float,
        tol: float,
        loops: Sequence[str] = (),
        hint: str = "",
        quantity: str = "position",
    ):
        self.residual = float(residual)
        self.tol = float(tol)
        self.loops = list(loops)
        self.quantity = quantity
        self.hint = hint
        which = f" (worst: {', '.join(self.loops)})" if self.loops else ""
        extra = f"; {hint}" if hint else ""
        what, unit = ("velocity residual", "m/s") if quantity == "velocity" else ("residual", "m")
        super().__init__(
            f"loop closure {what} {self.residual:.3e} {unit} exceeds tolerance "
            f"{self.tol:.1e}{which}{extra}"
        )


class TargetOutOfWorkspace(PinlegError):
    """A foot target that no admissible configuration reaches."""

    def __init__(self, foot: str, target: np.ndarray, distance: float, reached: np.ndarray):
        self.foot = foot
        self.target = np.asarray(target, dtype=float)
        self.distance = float(distance)
        self.reached = np.asarray(reached, dtype=float)
        super().__init__(
            f"foot {foot!r} target {_fmt(self.target)} m is outside the workspace: the closest "
            f"reachable point {_fmt(self.reached)} m is {self.distance * 1e3:.3f} mm away"
        )


class OrientationOutOfReach(TargetOutOfWorkspace):
    """A foot orientation target that no admissible configuration reaches."""

    def __init__(self, foot: str, angle: float):
        self.foot = foot
        self.target = np.zeros(3)
        self.distance = float(angle)
        self.reached = np.zeros(3)
        PinlegError.__init__(
            self,
            f"foot {foot!r} orientation target is out of reach: the closest reachable "
            f"orientation is {np.degrees(self.distance):.4g} degrees away (the foot's "
            "actuators may not control every rotation axis)",
        )


class StrokeExceeded(PinlegError):
    """An actuator coordinate (stroke or angle) outside its limits."""

    def __init__(self, actuator: str, value: float, lower: float, upper: float):
        self.actuator = actuator
        self.value = float(value)
        self.lower = float(lower)
        self.upper = float(upper)
        super().__init__(
            f"actuator {actuator!r} at {self.value:.6g} is outside its limits "
            f"[{self.lower:.6g}, {self.upper:.6g}] (m or rad)"
        )


class DriveLimitExceeded(PinlegError):
    """A motor asked for more force, speed or voltage than it has (Remy et al. (2012), Eq. 8)."""

    def __init__(self, drive: str, quantity: str, value: float, limit: float, sample: int):
        self.drive, self.quantity = drive, quantity
        self.value, self.limit, self.sample = float(value), float(limit), int(sample)
        super().__init__(
            f"{drive}: |{quantity}| = {self.value:.6g} exceeds its limit {self.limit:.6g} "
            f"(at sample {self.sample})"
        )


class NoDriveModel(PinlegError):
    """A quantity needs an actuator's drive model (a DC motor) that its description lacks."""

    def __init__(self, robot: str, quantity: str, detail: str):
        self.robot, self.quantity = robot, quantity
        super().__init__(
            f"{robot}: {quantity} needs a motor model: {detail} (add <pinleg:dc_motor> to the "
            "transmission's <actuator>)"
        )


class SingularConfiguration(PinlegError):
    """A configuration where the loop or foot Jacobian loses rank."""

    def __init__(self, what: str, condition_number: float, threshold: float):
        self.what = what
        self.condition_number = float(condition_number)
        self.threshold = float(threshold)
        super().__init__(
            f"singular configuration: {what} has condition number "
            f"{self.condition_number:.3e} (threshold {self.threshold:.1e})"
        )


class NonFiniteResult(PinlegError):
    """Finite inputs gave NaN or inf: a singular system, or a state far outside the model."""

    def __init__(self, what: str, detail: str):
        self.what = what
        self.detail = detail
        super().__init__(f"{what} is not finite: {detail}")


class UnsupportedLoop(PinlegError):
    """A loop closure pinleg cannot turn into an exact constraint."""

    def __init__(self, loop: str, problem: str):
        self.loop = loop
        self.problem = problem
        super().__init__(f"loop {loop!r}: {problem}")


class MissingDependency(PinlegError):
    """An optional dependency is needed for this feature."""

    def __init__(self, package: str, feature: str, extra: str):
        self.package = package
        self.extra = extra
        super().__init__(f'{feature} needs the package {package!r}: pip install "pinleg[{extra}]"')


class NoPeriodicOrbit(PinlegError):
    """The search for a fixed point of a return map did not converge."""

    def __init__(self, residual: float, detail: str):
        self.residual = float(residual)
        super().__init__(
            f"no periodic orbit found: |P(z) - z| = {self.residual:.3e} ({detail}); try "
            "another starting point"
        )


class NoEquilibrium(PinlegError):
    """The search for a static equilibrium did not converge."""

    def __init__(self, residual: float, detail: str):
        self.residual = float(residual)
        super().__init__(
            f"no static equilibrium found: largest unbalanced force {self.residual:.3e} N or "
            f"N·m ({detail}); start nearer to one (q_guess), or hold more coordinates"
        )


class NoEvent(PinlegError):
    """A return map's event did not happen (the time ran out, or another event ended it)."""

    def __init__(self, event: str, why: str):
        self.event, self.why = event, why
        super().__init__(f"no {event!r} event: {why}")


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


class NoConsistentImpact(PinlegError):
    """No set of striking feet gives pushing impulses while the other feet leave."""

    def __init__(self, candidates: Sequence[str]):
        self.candidates = tuple(candidates)
        super().__init__(
            f"no consistent impact of the feet {self.candidates}: every set of striking feet "
            "needs a pulling impulse or sends another foot into the ground"
        )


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


class LoadInfeasible(PinlegError):
    """No foot forces inside the friction cones carry the body load."""

    def __init__(self, feet: Sequence[str], residual: float):
        self.feet = list(feet)
        self.residual = float(residual)
        super().__init__(
            f"the stance feet {self.feet} cannot carry the body load inside their "
            f"friction cones (force/moment residual {self.residual:.3g})"
        )


class SimulationFailed(PinlegError):
    """A simulation that could not go on; it carries what it computed up to then.

    Attributes:
        t: Time [s] of the last sample before the failure.
        cause: What stopped it.
        partial: The samples up to ``t`` (a :class:`~pinleg.dynamics.simulation.Simulation`).
    """

    def __init__(self, t: float, cause: str, partial: object):
        self.t, self.cause, self.partial = float(t), cause, partial
        super().__init__(
            f"the simulation failed after t = {self.t:.6g} s: {cause} (the samples up to "
            "then are in this error's .partial)"
        )


class OptimizationFailed(PinlegError):
    """The optimizer stopped without converging; it carries its last iterate.

    Attributes:
        status: The solver's status code (IPOPT: 2 infeasible, -1 iteration limit, ...).
        solution: The last iterate (a :class:`~pinleg.optimize.nlp.Solution`).
    """

    def __init__(
        self, status: int, message: str, iterations: int, violation: float, solution: object
    ):
        self.status, self.solution = int(status), solution
        super().__init__(
            f"the optimization did not converge after {iterations} iterations (status "
            f"{status}: {message}); largest constraint violation {violation:.3e}. The last "
            "iterate is in this error's .solution: start again from it, or from a better guess"
        )


class UnsupportedModel(PinlegError):
    """A model this algorithm cannot handle (and why)."""

    def __init__(self, robot: str, feature: str, why: str):
        self.robot, self.feature = robot, feature
        super().__init__(f"{feature} does not support {robot!r}: {why}")
