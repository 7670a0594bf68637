"""Loop closures (pinleg.model.closures): residual, Jacobian and drift against finite
differences, on every looped robot and Cassie."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from conftest import mech
from helpers import sample_actuators

from pinleg import kinematics as kin
from pinleg.model import closures
from pinleg.model.registry import bundled_robots

LOOPED = [n for n in bundled_robots() if mech(n).closures] + ["cassie"]


def phi(m, q):
    return closures.residual(m.model, m.model.createData(), m.closures, q)


@pytest.mark.parametrize("name", LOOPED)
def test_loop_jacobian_is_the_derivative_of_the_residual(name, rng):
    """J v = dφ/dt along q(t) = q ⊕ t v, for loop-consistent and for arbitrary v."""
    m = mech(name)
    eps = 1e-6
    for q in sample_actuators(m, rng, 3, 0.3):
        jac = closures.jacobian(m.model, m.model.createData(), m.closures, q)
        consistent = kin.velocity_basis(m, q) @ rng.normal(size=len(m.independent_v))
        for v in (consistent, rng.normal(size=m.nv)):
            plus, minus = pin.integrate(m.model, q, eps * v), pin.integrate(m.model, q, -eps * v)
            fd = (phi(m, plus) - phi(m, minus)) / (2 * eps)
            assert np.allclose(jac @ v, fd, atol=1e-7 * max(1.0, np.abs(fd).max())), name


@pytest.mark.parametrize("name", LOOPED)
def test_drift_is_the_second_derivative_of_the_residual(name, rng):
    """γ = J̇ v = d²φ/dt² along q(t) = q ⊕ t v (zero joint acceleration), v loop-consistent."""
    m = mech(name)
    eps = 1e-4
    for q in sample_actuators(m, rng, 3, 0.3):
        v = kin.velocity_basis(m, q) @ rng.normal(size=len(m.independent_v))
        gamma = closures.drift(m.model, m.model.createData(), m.closures, q, v)
        plus, minus = pin.integrate(m.model, q, eps * v), pin.integrate(m.model, q, -eps * v)
        fd = (phi(m, plus) - 2 * phi(m, q) + phi(m, minus)) / eps**2
        scale = max(1.0, np.abs(gamma).max())
        assert np.allclose(gamma, fd, atol=1e-5 * scale), (name, np.abs(gamma - fd).max())


def test_drift_of_point_closures_holds_for_any_velocity(rng):
    """A point closure's rows are p1 − p2: γ is exact for any v, not only consistent ones."""
    m = mech("ostrich_leg")
    q = m.q0
    v = rng.normal(size=m.nv)
    eps = 1e-4
    gamma = closures.drift(m.model, m.model.createData(), m.closures, q, v)
    plus, minus = pin.integrate(m.model, q, eps * v), pin.integrate(m.model, q, -eps * v)
    fd = (phi(m, plus) - 2 * phi(m, q) + phi(m, minus)) / eps**2
    assert np.allclose(gamma, fd, atol=1e-5 * max(1.0, np.abs(gamma).max()))
    assert np.abs(gamma).max() > 1e-3  # the check is not of zeros


def test_close_reports_an_unreachable_closure():
    m = mech("ostrich_leg")
    q = m.q0.copy()
    q[m.actuated_q[0]] += 3.0  # a crank angle the five-bar cannot close at
    res = closures.close(m.model, m.model.createData(), m.closures, q, m.dependent_v, 1e-12)
    assert not res.converged and res.norm > 1e-6
