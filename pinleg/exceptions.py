"""Errors raised by pinleg.

Every error a user can cause is a :class:`PinlegError`; each subclass keeps the offending data as
attributes and builds its own message from it, so a caller can both print and inspect it.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np


class PinlegError(Exception):
    """Base class of every error pinleg raises on bad input or an impossible request."""


def _fmt(values: Sequence[float] | np.ndarray) -> str:
    return "[" + ", ".join(f"{float(v):.6g}" for v in np.ravel(values)) + "]"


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


class UnknownName(PinlegError):
    """A link, joint, frame or foot name that the model does not have."""

    def __init__(self, kind: str, name: str, available: Iterable[str], where: str = ""):
        self.kind = kind
        self.name = name
        self.available = list(available)
        place = f" in {where}" if where else ""
        super().__init__(
            f"unknown {kind} {name!r}{place}; available {kind}s: {_names(self.available)}"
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


class LoopNotClosed(PinlegError):
    """Assembly could not close the loops (and meet the foot targets) to the tolerance."""

    def __init__(self, residual: float, tol: float, loops: Sequence[str] = (), hint: str = ""):
        self.residual = float(residual)
        self.tol = float(tol)
        self.loops = list(loops)
        which = f" (worst: {', '.join(self.loops)})" if self.loops else ""
        extra = f"; {hint}" if hint else ""
        super().__init__(
            f"loop closure residual {self.residual:.3e} m exceeds tolerance {self.tol:.1e}{which}"
            f"{extra}"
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
        super().__init__(f"{feature} needs the package {package!r}: pip install 'pinleg[{extra}]'")
