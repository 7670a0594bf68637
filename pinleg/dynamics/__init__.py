"""Closed-chain dynamics: inverse and forward dynamics, impacts, hybrid simulation, energy.

Layouts: ``q (nq,)``, ``v, a (nv,)`` as Pinocchio's; actuator vectors ordered as
``mech.actuators``; forces in world axes unless a docstring says otherwise.
"""

from pinleg.dynamics.actuation import FourierMotion, motor_power, series_elastic_law
from pinleg.dynamics.derivatives import (
    ForwardDynamicsDerivatives,
    InverseDynamicsDerivatives,
    forward_dynamics_derivatives,
    inverse_dynamics_derivatives,
)
from pinleg.dynamics.energy import (
    Work,
    actuator_power,
    dissipated_power,
    electrical_power,
    kinetic_energy,
    mechanical_energy,
    potential_energy,
    spring_energy,
    work,
)
from pinleg.dynamics.forward import (
    ForwardDynamics,
    ForwardSolve,
    ForwardSolver,
    HeldActuators,
    HeldJoints,
    RollingContact,
    SlidingFoot,
    constraint_rows,
    forward_dynamics,
    forward_solver,
)
from pinleg.dynamics.hybrid import (
    Event,
    HybridSimulation,
    Mode,
    PeriodicOrbit,
    Transition,
    contact_modes,
    foot_height,
    friction_margin,
    impact_reset,
    mode_name,
    normal_force,
    periodic_orbit,
    return_map,
    simulate_hybrid,
)
from pinleg.dynamics.impact import (
    Impact,
    impact,
    linear_relabel,
    relabel_matrix,
    unilateral_impact,
)
from pinleg.dynamics.integrate import project_onto_loops, rk4_step, torque_law
from pinleg.dynamics.inverse import (
    InverseDynamics,
    PrescribedJump,
    actuator_forces,
    inverse_dynamics,
    prescribed_jump,
)
from pinleg.dynamics.lagrangian import (
    FootSpaceDynamics,
    ReducedDynamics,
    foot_space_dynamics,
    reduced_dynamics,
)
from pinleg.dynamics.motion import (
    Motion,
    motion_from_actuators,
    motion_from_feet,
    state_from_actuators,
    state_from_feet,
)
from pinleg.dynamics.rollouts import Rollouts, rollouts
from pinleg.dynamics.simulation import JointStop, LimitContact, Simulation, simulate
from pinleg.dynamics.statics import StaticEquilibrium, static_equilibrium
from pinleg.dynamics.trajectory import TrajectoryInverseDynamics, inverse_dynamics_trajectory

__all__ = [
    "FourierMotion",
    "motor_power",
    "series_elastic_law",
    "Event",
    "HybridSimulation",
    "Mode",
    "PeriodicOrbit",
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
    "unilateral_impact",
    "FootSpaceDynamics",
    "ForwardDynamics",
    "ForwardDynamicsDerivatives",
    "InverseDynamicsDerivatives",
    "forward_dynamics_derivatives",
    "inverse_dynamics_derivatives",
    "ForwardSolve",
    "ForwardSolver",
    "HeldActuators",
    "HeldJoints",
    "RollingContact",
    "constraint_rows",
    "Impact",
    "InverseDynamics",
    "JointStop",
    "LimitContact",
    "Motion",
    "PrescribedJump",
    "ReducedDynamics",
    "Simulation",
    "SlidingFoot",
    "StaticEquilibrium",
    "TrajectoryInverseDynamics",
    "Work",
    "actuator_power",
    "dissipated_power",
    "electrical_power",
    "foot_space_dynamics",
    "forward_dynamics",
    "forward_solver",
    "impact",
    "inverse_dynamics",
    "actuator_forces",
    "inverse_dynamics_trajectory",
    "kinetic_energy",
    "mechanical_energy",
    "motion_from_actuators",
    "motion_from_feet",
    "potential_energy",
    "prescribed_jump",
    "project_onto_loops",
    "reduced_dynamics",
    "rk4_step",
    "simulate",
    "Rollouts",
    "rollouts",
    "spring_energy",
    "static_equilibrium",
    "state_from_actuators",
    "state_from_feet",
    "linear_relabel",
    "relabel_matrix",
    "torque_law",
    "work",
]
