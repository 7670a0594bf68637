"""Hybrid motion: phases with their own feet on the ground, guards and reset maps.

A legged robot's motion is a sequence of continuous phases (flight, single support, stance)
joined by discrete events (touchdown, lift-off). Here a phase is a :class:`Mode`: the feet it
holds on the ground (bilateral point contacts, no slip) and the :class:`Transition` s that
leave it. A transition fires when its guard ``g(t, q, v)`` crosses zero from above; its reset
map turns the state just before the event into the state just after (an impact, a
relabelling of the legs, or nothing), and the motion continues in the target mode.

:func:`simulate_hybrid` integrates each phase with RK4 (loops projected after every step, as
:func:`pinleg.dynamics.simulate`) or, with ``method="dop853"``, with ``simulate``'s
error-controlled integrator and joint stops; it locates each guard crossing by Brent's
method (on the RK4 step, or on the error-controlled integration), and records every event
with the states on both sides. Guards and
resets for the usual cases: :func:`foot_height`, :func:`normal_force`,
:func:`friction_margin`, :func:`impact_reset`. The three-link report's walking biped is
``single support → (swing foot reaches the ground: impact, legs swapped) → single support``;
Remy et al.'s hopper is
``flight → (touchdown: impact) → stance → (normal force reaches zero) → flight``.
:func:`contact_modes` builds the modes of a robot with several feet (every set of feet on
the ground, touchdowns resolved by unilateral impacts). :func:`return_map` and
:func:`periodic_orbit` give a gait's step-to-step map, its fixed point and its stability.

Modules: :mod:`~pinleg.dynamics.hybrid.modes` (modes and transitions),
:mod:`~pinleg.dynamics.hybrid.guards` (the usual guards and resets),
:mod:`~pinleg.dynamics.hybrid.simulate` (the event-locating integrator),
:mod:`~pinleg.dynamics.hybrid.return_map` (return maps, periodic orbits),
:mod:`~pinleg.dynamics.hybrid.contact_modes` (modes for every set of feet).
"""

from pinleg.dynamics.hybrid.contact_modes import contact_modes
from pinleg.dynamics.hybrid.guards import foot_height, friction_margin, impact_reset, normal_force
from pinleg.dynamics.hybrid.modes import GuardFn, Mode, ResetFn, Transition, mode_name
from pinleg.dynamics.hybrid.return_map import PeriodicOrbit, periodic_orbit, return_map
from pinleg.dynamics.hybrid.simulate import Event, HybridSimulation, simulate_hybrid

__all__ = [
    "Event",
    "GuardFn",
    "HybridSimulation",
    "Mode",
    "PeriodicOrbit",
    "ResetFn",
    "Transition",
    "contact_modes",
    "foot_height",
    "friction_margin",
    "impact_reset",
    "mode_name",
    "normal_force",
    "periodic_orbit",
    "return_map",
    "simulate_hybrid",
]
