"""Loop residual, loop Jacobian and its rank for a mechanism."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from pinleg.model import closures as _closures
from pinleg.model.mechanism import Mechanism
from pinleg.numerics.checks import as_vector
from pinleg.numerics.linalg import numerical_rank


def as_configuration(mech: Mechanism, q: ArrayLike) -> np.ndarray:
    """``q`` as a finite float vector of shape ``(nq,)``.

    Raises:
        InvalidInput: Wrong shape, NaN or inf.
    """
    return as_vector(q, mech.nq, "q")


def loop_residual(mech: Mechanism, q: ArrayLike) -> np.ndarray:
    """Stacked loop residual ``φ(q)`` [m, rad], shape ``(n_rows,)``; zero when all loops close."""
    return _closures.residual(mech.model, mech.data, mech.closures, as_configuration(mech, q))


def loop_jacobian(mech: Mechanism, q: ArrayLike) -> np.ndarray:
    """Loop Jacobian ``∂φ/∂q``, frame ``LOCAL_WORLD_ALIGNED``, shape ``(n_rows, nv)``."""
    return _closures.jacobian(mech.model, mech.data, mech.closures, as_configuration(mech, q))


def loop_rank(mech: Mechanism, q: ArrayLike) -> int:
    """Numerical rank of the loop Jacobian at ``q`` (redundant rows do not count)."""
    return numerical_rank(loop_jacobian(mech, q))

