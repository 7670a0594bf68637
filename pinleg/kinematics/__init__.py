"""Closed-chain kinematics: assembly, foot kinematics, velocity basis, actuator Jacobians.

Conventions: positions in the model's world frame [m]; Jacobians in ``LOCAL_WORLD_ALIGNED``
(the velocity of a point, in world axes). ``q`` has shape ``(nq,)``, ``v`` shape ``(nv,)``,
actuator coordinates ``q_act`` are ordered as ``mech.actuators``. The mathematics is in
``docs/derivations.md``.

Modules: :mod:`~pinleg.kinematics.loops` (residual, Jacobian, rank),
:mod:`~pinleg.kinematics.assembly` (closing the loops, inverse kinematics),
:mod:`~pinleg.kinematics.feet` (foot frames), :mod:`~pinleg.kinematics.velocity` (``G``,
``J_p``, ``J_v``, singularity measures), :mod:`~pinleg.kinematics.batch` (many samples at
once).
"""

from pinleg.kinematics.assembly import (
    IKSolution,
    assemble,
    inverse_kinematics,
    keyframe,
    reachable_stroke,
)
from pinleg.kinematics.feet import foot_frame, foot_position, foot_positions, foot_rotation
from pinleg.kinematics.loops import (
    STATE_LOOP_TOL,
    STATE_VELOCITY_TOL,
    as_configuration,
    check_closed,
    loop_jacobian,
    loop_rank,
    loop_residual,
)
from pinleg.kinematics.velocity import (
    Singularity,
    actuator_jacobian,
    foot_jacobian,
    foot_velocity,
    singularity,
    velocity_basis,
)
from pinleg.numerics.linalg import FOOT_COND_MAX, LOOP_COND_MAX

__all__ = [
    "FOOT_COND_MAX",
    "IKSolution",
    "LOOP_COND_MAX",
    "STATE_LOOP_TOL",
    "STATE_VELOCITY_TOL",
    "Singularity",
    "actuator_jacobian",
    "as_configuration",
    "assemble",
    "keyframe",
    "reachable_stroke",
    "check_closed",
    "foot_frame",
    "foot_jacobian",
    "foot_position",
    "foot_positions",
    "foot_rotation",
    "foot_velocity",
    "inverse_kinematics",
    "loop_jacobian",
    "loop_rank",
    "loop_residual",
    "singularity",
    "velocity_basis",
]
