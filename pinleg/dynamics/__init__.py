"""Closed-chain dynamics: inverse and forward dynamics, impacts, hybrid simulation, energy.

Layouts: ``q (nq,)``, ``v, a (nv,)`` as Pinocchio's; actuator vectors ordered as
``mech.actuators``; forces in world axes unless a docstring says otherwise.
"""

from pinleg.dynamics.energy import (
    Work,
    actuator_power,
    kinetic_energy,
    mechanical_energy,
    potential_energy,
    work,
)
from pinleg.dynamics.forward import (
    ForwardDynamics,
    ForwardSolver,
    Simulation,
    forward_dynamics,
    forward_solver,
    rk4_step,
    simulate,
)
from pinleg.dynamics.hybrid import (
    Event,
    HybridSimulation,
    Mode,
    NoEvent,
    NoPeriodicOrbit,
    PeriodicOrbit,
    TooManyEvents,
    Transition,
    foot_height,
    friction_margin,
    impact_reset,
    normal_force,
    periodic_orbit,
    return_map,
    simulate_hybrid,
)
from pinleg.dynamics.impact import (
    Impact,
    ImpactInfeasible,
    PrescribedJump,
    impact,
    prescribed_jump,
    swap_legs_three_link,
)
from pinleg.dynamics.inverse import (
    FootSpaceDynamics,
    InverseDynamics,
    ReducedDynamics,
    foot_space_dynamics,
    inverse_dynamics,
    reduced_dynamics,
)
from pinleg.dynamics.motion import (
    Motion,
    motion_from_actuators,
    motion_from_feet,
    state_from_actuators,
    state_from_feet,
)
from pinleg.dynamics.trajectory import TrajectoryInverseDynamics, inverse_dynamics_trajectory

__all__ = [
    "Event",
    "HybridSimulation",
    "Mode",
    "NoEvent",
    "NoPeriodicOrbit",
    "PeriodicOrbit",
    "TooManyEvents",
    "Transition",
    "foot_height",
    "friction_margin",
    "impact_reset",
    "normal_force",
    "periodic_orbit",
    "return_map",
    "simulate_hybrid",
    "FootSpaceDynamics",
    "ForwardDynamics",
    "ForwardSolver",
    "Impact",
    "ImpactInfeasible",
    "InverseDynamics",
    "Motion",
    "PrescribedJump",
    "ReducedDynamics",
    "Simulation",
    "TrajectoryInverseDynamics",
    "Work",
    "actuator_power",
    "foot_space_dynamics",
    "forward_dynamics",
    "forward_solver",
    "impact",
    "inverse_dynamics",
    "inverse_dynamics_trajectory",
    "kinetic_energy",
    "mechanical_energy",
    "motion_from_actuators",
    "motion_from_feet",
    "potential_energy",
    "prescribed_jump",
    "reduced_dynamics",
    "rk4_step",
    "simulate",
    "state_from_actuators",
    "state_from_feet",
    "swap_legs_three_link",
    "work",
]
