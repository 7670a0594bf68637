"""pinleg: exact kinematics and dynamics of legged robots with closed-chain legs.

Quick start::

    import pinleg
    from pinleg import kinematics as kin

    leg = pinleg.load("ostrich_leg")          # xacro/URDF with <loop_joint> closures
    q = kin.assemble(leg, q_act=[0.1, -0.1, 0.0])
    p = kin.foot_position(leg, q)             # [m], world frame
    J_v = kin.actuator_jacobian(leg, q)       # q̇_act = J_v ṗ
"""

from pinleg import exceptions, kinematics, model
from pinleg._version import __version__
from pinleg.exceptions import PinlegError
from pinleg.model import Mechanism, load

__all__ = [
    "Mechanism",
    "PinlegError",
    "__version__",
    "exceptions",
    "kinematics",
    "load",
    "model",
]
