"""Second-order jets: a value with its exact gradient and Hessian, through arithmetic.

A :class:`Jet` is forward-mode automatic differentiation to second order over a few
variables (a cost or constraint term's local variables in :mod:`pinleg.optimize`): sums,
products, quotients and integer powers carry ``(value, ∇, ∇²)`` exactly, so a term written
once on jets gives the gradient its Jacobian needs and the Hessian IPOPT's Newton step needs,
without finite differences. ``hessian=False`` jets skip the Hessian (first order, for the
Jacobian's evaluations).

The sizes are small (tens of variables), so the Hessians are dense ``numpy`` arrays.
"""

from __future__ import annotations

import numpy as np


class Jet:
    """A scalar ``value`` with its gradient ``grad`` (n,) and Hessian ``hess`` (n, n) or None."""

    __slots__ = ("grad", "hess", "value")

    def __init__(self, value: float, grad: np.ndarray, hess: np.ndarray | None) -> None:
        self.value = float(value)
        self.grad = grad
        self.hess = hess

    @classmethod
    def variable(cls, value: float, index: int, n: int, hessian: bool = True) -> Jet:
        """The ``index``-th of ``n`` variables, at ``value``."""
        g = np.zeros(n)
        g[index] = 1.0
        return cls(value, g, np.zeros((n, n)) if hessian else None)

    @classmethod
    def constant(cls, value: float, n: int, hessian: bool = True) -> Jet:
        """A constant over ``n`` variables."""
        return cls(value, np.zeros(n), np.zeros((n, n)) if hessian else None)

    @property
    def second(self) -> bool:
        """Whether the jet carries its Hessian."""
        return self.hess is not None

    @property
    def hessian(self) -> np.ndarray:
        """The Hessian (a first-order jet has none: ``ValueError``)."""
        if self.hess is None:
            raise ValueError("a first-order jet carries no Hessian")
        return self.hess

    # -- arithmetic ------------------------------------------------------------------------
    def __add__(self, other: Jet | float) -> Jet:
        if isinstance(other, Jet):
            h = None
            if self.hess is not None and other.hess is not None:
                h = self.hess + other.hess
            return Jet(self.value + other.value, self.grad + other.grad, h)
        return Jet(self.value + other, self.grad, self.hess)

    __radd__ = __add__

    def __neg__(self) -> Jet:
        return Jet(-self.value, -self.grad, -self.hess if self.hess is not None else None)

    def __sub__(self, other: Jet | float) -> Jet:
        return self + (-other)

    def __rsub__(self, other: float) -> Jet:
        return (-self) + other

    def __mul__(self, other: Jet | float) -> Jet:
        if not isinstance(other, Jet):
            h = self.hess * other if self.hess is not None else None
            return Jet(self.value * other, self.grad * other, h)
        a, b = self, other
        h = None
        if a.hess is not None and b.hess is not None:
            cross = np.outer(a.grad, b.grad)
            h = a.value * b.hess + b.value * a.hess + cross + cross.T
        return Jet(a.value * b.value, a.value * b.grad + b.value * a.grad, h)

    __rmul__ = __mul__

    def _apply(self, f: float, df: float, d2f: float) -> Jet:
        """``φ(self)`` for a scalar function with ``φ = f, φ' = df, φ'' = d2f`` at the value."""
        h = None
        if self.hess is not None:
            h = df * self.hess + d2f * np.outer(self.grad, self.grad)
        return Jet(f, df * self.grad, h)

    def reciprocal(self) -> Jet:
        """``1 / self``."""
        x = self.value
        return self._apply(1.0 / x, -1.0 / x**2, 2.0 / x**3)

    def __truediv__(self, other: Jet | float) -> Jet:
        if isinstance(other, Jet):
            return self * other.reciprocal()
        return self * (1.0 / other)

    def __rtruediv__(self, other: float) -> Jet:
        return self.reciprocal() * other

    def __pow__(self, p: float) -> Jet:
        x = self.value
        return self._apply(x**p, p * x ** (p - 1), p * (p - 1) * x ** (p - 2))
