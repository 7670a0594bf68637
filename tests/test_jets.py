"""Second-order jets (pinleg.numerics.jets) against finite differences."""

from __future__ import annotations

import numpy as np
import pytest

from pinleg.numerics.jets import Jet


def composite(x: np.ndarray, second: bool = True) -> Jet:
    """A function using every operation: sums, products, quotients, powers, constants."""
    a, b, c = (Jet.variable(float(x[i]), i, 3, second) for i in range(3))
    return (a * b + 2.0 - c / a) ** 2 / (1.0 + b * b) - 3.0 * c + 1.0 / c - (a - 0.5) ** 1.5


def value(x: np.ndarray) -> float:
    return composite(x, second=False).value


def test_a_jet_carries_the_exact_gradient_and_hessian(rng):
    for _ in range(5):
        x = rng.uniform(0.7, 1.5, 3)
        j = composite(x)
        h = 1e-5
        eye = np.eye(3)
        grad = np.array([(value(x + h * e) - value(x - h * e)) / (2 * h) for e in eye])
        hess = np.array(
            [
                [
                    (
                        value(x + h * (ei + ej))
                        - value(x + h * (ei - ej))
                        - value(x - h * (ei - ej))
                        + value(x - h * (ei + ej))
                    )
                    / (4 * h * h)
                    for ej in eye
                ]
                for ei in eye
            ]
        )
        assert np.allclose(j.grad, grad, rtol=1e-7, atol=1e-7)
        assert np.allclose(j.hessian, hess, rtol=1e-5, atol=1e-5)
        assert np.allclose(j.hessian, j.hessian.T)
        # a first-order jet gives the same value and gradient, and no Hessian
        first = composite(x, second=False)
        assert first.value == j.value and np.array_equal(first.grad, j.grad)
        assert not first.second
        with pytest.raises(ValueError, match="first-order"):
            _ = first.hessian


def test_a_product_is_bilinear_and_a_constant_has_no_curvature():
    a, b = Jet.variable(2.0, 0, 2), Jet.variable(3.0, 1, 2)
    p = a * b
    assert p.value == 6.0 and np.array_equal(p.grad, [3.0, 2.0])
    assert np.array_equal(p.hessian, [[0.0, 1.0], [1.0, 0.0]])
    k = Jet.constant(4.0, 2) * a + 1.0
    assert k.value == 9.0 and np.array_equal(k.hessian, np.zeros((2, 2)))
