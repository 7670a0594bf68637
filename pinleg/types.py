"""The string options of pinleg's API, as ``Literal`` types (mypy and IDEs check them).

Each alias lists the accepted values; :func:`check_choice` refuses anything else at run
time with :class:`~pinleg.exceptions.InvalidInput` naming the option and the values.
"""

from __future__ import annotations

from typing import Literal, get_args

from pinleg.exceptions import InvalidInput

#: What :func:`~pinleg.dynamics.simulate` does at a joint's position limit: ``"stop"`` (an
#: inelastic stop holds the joint until the motion leaves it) or ``"ignore"``.
JointLimits = Literal["stop", "ignore"]
#: The integrator of :func:`~pinleg.dynamics.simulate_hybrid`: ``"rk4"`` (fixed steps,
#: guards located inside a step) or ``"dop853"`` (error-controlled, as
#: :func:`~pinleg.dynamics.simulate`).
HybridMethod = Literal["rk4", "dop853"]
#: What :func:`~pinleg.dynamics.rollouts` does with a run that fails: ``"raise"``
#: (``SimulationFailed``) or ``"mark"`` (NaN from there on, the cause recorded).
OnFailure = Literal["raise", "mark"]
#: The actuators during an impact: ``"locked"`` (held by their drives, impulses reported)
#: or ``"free"`` (they move with the impact).
ImpactActuators = Literal["locked", "free"]
#: What loading does with principal moments that break the triangle inequality.
ImplausibleInertia = Literal["raise", "warn"]
#: The collocation scheme of :class:`~pinleg.optimize.Transcription`.
CollocationMethod = Literal["trapezoidal", "hermite-simpson"]
#: How a :class:`~pinleg.optimize.Transcription` gives IPOPT the collocation defects'
#: second derivatives: in closed form, or by differences of their exact Jacobians.
DefectHessian = Literal["exact", "differences"]
#: The horizontal swing profile of a :class:`~pinleg.gait.LegGait`.
SwingXY = Literal["parabolic", "cycloidal", "linear"]
#: The vertical swing profile of a :class:`~pinleg.gait.LegGait`.
SwingZ = Literal["cycloidal", "sine"]
#: The frame a swing is planned in: ``"ground"`` or ``"hip"``.
SwingFrame = Literal["ground", "hip"]
#: Which work :func:`~pinleg.analysis.energy_index` counts: ``"net"`` (∫ τ v),
#: ``"positive"`` (∫ max(τ v, 0)) or ``"absolute"`` (∫ |τ v|).
WorkMeasure = Literal["net", "positive", "absolute"]
#: How MJCF export writes a loop's rods: as ``"bodies"`` closed by ``<connect>`` or as
#: ``"tendons"``.
MjcfRods = Literal["bodies", "tendons"]


def check_choice(option: str, value: object, choices: object) -> None:
    """Refuse a ``value`` that is not one of the ``Literal`` alias ``choices``.

    Raises:
        InvalidInput: Naming ``option``, the value given and the accepted ones.
    """
    allowed = get_args(choices)
    if value not in allowed:
        raise InvalidInput(option, f"one of {', '.join(map(repr, allowed))}, got {value!r}")
