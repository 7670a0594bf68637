"""References from the papers (docs/references.md), coded independently of pinleg's path.

The closed-form kinematics (:mod:`~pinleg.references.pantograph`, ``demirel``, ``fivebar``,
``parallel_ankle``, ``three_link``) use no Pinocchio; the energy method
(:mod:`~pinleg.references.energy`: the Lagrangian ``M``, ``C``, ``G`` from the links' kinetic and
potential energies) uses pinleg's kinematics and Pinocchio's body Jacobians, never pinleg's
dynamics. They are what pinleg's kinematics and dynamics are tested against: nothing in
:mod:`pinleg.kinematics` or :mod:`pinleg.dynamics` calls them.
"""
