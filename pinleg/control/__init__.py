"""Control of legged robots: virtual constraints, output feedback, LQR.

A walking or running robot has fewer actuators than degrees of freedom; its gait is shaped by
driving as many outputs ``y = h(q)`` as it has actuators to zero. Seed 003's virtual
constraints are ``y = q_act − h_d(s)``: each actuated coordinate follows a Bezier curve of a
phase ``s`` that grows monotonically along the step (hybrid zero dynamics).

:class:`OutputController` computes the actuator forces that make ``ÿ = −K_p y − K_d ẏ``
exactly, for the mechanism with its loops and the feet a phase holds on the ground. The
accelerations are affine in the actuator forces, ``v̇ = a₀ + A τ`` (``a₀`` at ``τ = 0``, the
columns of ``A`` from unit forces: ``n_act + 1`` calls of the prepared forward dynamics), and
``ÿ = H v̇ + Ḣ v`` with ``H = ∂h/∂q``, so

    (H A) τ = −K_p y − K_d ẏ − H a₀ − Ḣ v.

``H A`` is the decoupling matrix (``L_g L_f h``); the controller raises
:class:`~pinleg.exceptions.SingularConfiguration` where it loses rank.

Modules: :mod:`~pinleg.control.virtual_constraints` (outputs and phases),
:mod:`~pinleg.control.output` (the linearising controller), :mod:`~pinleg.control.lqr`
(LQR, the cart-pole of a wheeled robot, finite-difference linearisation).
"""

from pinleg.control.lqr import CartPole, composite_cart_pole, linearise, lqr
from pinleg.control.output import DECOUPLING_COND_MAX, OutputController
from pinleg.control.virtual_constraints import Outputs, Phase, phase, virtual_constraints

__all__ = [
    "DECOUPLING_COND_MAX",
    "CartPole",
    "OutputController",
    "Outputs",
    "Phase",
    "composite_cart_pole",
    "linearise",
    "lqr",
    "phase",
    "virtual_constraints",
]
