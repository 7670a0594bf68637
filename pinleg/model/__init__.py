"""The model layer: robot descriptions become a :class:`Mechanism`.

Modules: :mod:`~pinleg.model.closures` (loop closures: cut joints, their residual, Jacobian
and drift), :mod:`~pinleg.model.mechanism` (the :class:`Mechanism` and its builder),
:mod:`~pinleg.model.registry` (the bundled robots: xacro sources, generated URDFs,
parameters), :mod:`~pinleg.model.loader` (:func:`load`, one entry point for every source),
:mod:`~pinleg.model.formats` (URDF/xacro, SDF, MJCF and example-robot-data readers),
:mod:`~pinleg.model.drives` (series elastic actuators, DC motors and their scaling laws).
"""

from pinleg.model.closures import LoopClosure
from pinleg.model.loader import load
from pinleg.model.mechanism import ASSEMBLY_TOL, FOOT_TOL, Mechanism, build_mechanism

__all__ = ["ASSEMBLY_TOL", "FOOT_TOL", "LoopClosure", "Mechanism", "build_mechanism", "load"]
