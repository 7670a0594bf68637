"""Batched rollouts (issue 17): the same dynamics as the one-run paths, for many runs at once."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import mech
from helpers import sample_actuators

import pinleg
from pinleg import dynamics as dyn
from pinleg import kinematics as kin
from pinleg.dynamics.forward import _kkt_forward
from pinleg.dynamics.rollouts import Rollouts, _Stepper, rollouts
from pinleg.exceptions import InvalidInput, LoopNotClosed, SimulationFailed

LOOPED = ["ostrich_leg", "demirel_leg", "hybrid_quadruped_leg", "parallel_ankle"]


def moving(m: pinleg.Mechanism, rng: np.random.Generator, n: int, speed: float) -> np.ndarray:
    """``n`` loop-consistent velocities at ``q0``, ``(n, nv)``."""
    g = kin.velocity_basis(m, m.q0)
    return (g @ rng.normal(size=(g.shape[1], n)) * speed).T


@pytest.mark.parametrize("name", LOOPED)
def test_accelerations_are_the_kkt_solution(name, rng):
    """The batched Schur-complement step equals the KKT solve of each run to 1e-10 relative."""
    m = mech(name)
    n = 6
    q = np.array(sample_actuators(m, rng, n, 0.3))
    v = np.array([kin.velocity_basis(m, qk) @ rng.normal(size=len(m.independent_v))
                  for qk in q])
    tau = np.zeros((n, m.nv))
    tau[:, m.actuated_v] = rng.normal(size=(n, m.n_act))
    a = _Stepper.of(m).accelerations(q, v, tau, 1)
    for k in range(n):
        ref, _ = _kkt_forward(m, q[k], v[k], tau[k], ())
        assert np.abs(a[k] - ref).max() <= 1e-10 * max(1.0, np.abs(ref).max())


def test_runs_do_not_couple(rng):
    """A run in a batch is the same run done alone."""
    m = mech("ostrich_leg")
    v0 = moving(m, rng, 5, 0.3)
    both = rollouts(m, m.q0, v0, 0.05, 1e-3)
    alone = rollouts(m, m.q0, v0[3], 0.05, 1e-3)
    assert np.abs(both.q[3] - alone.q[0]).max() <= 1e-12
    assert np.abs(both.v[3] - alone.v[0]).max() <= 1e-10


def test_fourth_order_and_the_loops_closed(rng):
    """RK4's error against the error-controlled simulate falls 16-fold per halved step."""
    m = mech("demirel_leg")
    v0 = moving(m, rng, 1, 2.0)[0]
    tau = np.array([0.3, -0.2, 0.1])
    law = lambda t, q, v: np.tile(tau, (len(q), 1))  # noqa: E731
    ref = dyn.simulate(m, m.q0, v0, 0.1, 0.01, tau_act=lambda t, q, v: tau, rtol=1e-12,
                       atol=1e-13, joint_limits="ignore")
    errors = []
    for substeps in (1, 2):
        r = rollouts(m, m.q0, v0, 0.1, 0.01, tau_act=law, substeps=substeps)
        errors.append(np.abs(r.q[0, -1] - ref.q[-1]).max())
        assert r.evaluations == 4 * 10 * substeps
        assert np.abs(kin.loop_residual(m, r.q[0, -1])).max() <= m.assembly_tol
        assert np.abs(kin.loop_jacobian(m, r.q[0, -1]) @ r.v[0, -1]).max() <= 1e-12
    assert errors[1] > 0
    assert 10 <= errors[0] / errors[1] <= 25, errors


def test_energy_and_work(rng):
    """Energy at the start is the one-run energy; E − E₀ − W stays at the fixed step's error."""
    m = mech("ostrich_leg")
    v0 = moving(m, rng, 3, 0.3)
    gains = np.array([[2.0], [5.0], [10.0]])  # per-run parameters: one PD gain per run

    def law(t, q, v):
        return -gains * (q[:, m.actuated_q] - m.q0[m.actuated_q]) - 0.1 * v[:, m.actuated_v]

    r = rollouts(m, m.q0, v0, 0.3, 1e-3, tau_act=law)
    for k in range(3):
        assert r.energy[k, 0] == pytest.approx(dyn.mechanical_energy(m, m.q0, v0[k]), rel=1e-12)
        e_end = dyn.mechanical_energy(m, r.q[k, -1], r.v[k, -1])
        assert r.energy[k, -1] == pytest.approx(e_end, rel=1e-12, abs=1e-12)
    assert np.abs(r.work[:, -1]).min() > 1e-3  # the actuators did work
    assert np.abs(r.energy_error).max() <= 1e-6 * np.abs(r.work).max()
    assert r.tau_act.shape == (3, 301, m.n_act)
    assert np.allclose(r.tau_act[:, 0], law(0.0, np.tile(m.q0, (3, 1)), v0))


def test_a_failing_run_is_marked_and_the_others_go_on(rng):
    """A NaN torque in one run fails that run alone; by default the failure raises."""
    m = mech("ostrich_leg")
    v0 = moving(m, rng, 3, 0.3)

    def law(t, q, v):
        out = np.zeros((len(q), m.n_act))
        if t >= 0.02:
            out[1] = np.nan
        return out

    r = rollouts(m, m.q0, v0, 0.05, 1e-3, tau_act=law, on_failure="mark")
    assert list(r.failed) == [False, True, False]
    assert r.failed_at[1] == pytest.approx(0.02)
    assert "not finite" in r.causes[1] and r.causes[0] == ""
    assert np.isnan(r.q[1, -1]).all() and np.isfinite(r.q[1, 19]).all()
    alone = rollouts(m, m.q0, v0[2], 0.05, 1e-3)
    assert np.abs(r.q[2] - alone.q[0]).max() <= 1e-12
    with pytest.raises(SimulationFailed, match="1 of 3 runs failed, run 1") as err:
        rollouts(m, m.q0, v0, 0.05, 1e-3, tau_act=law)
    assert isinstance(err.value.partial, Rollouts)


def test_limits_are_reported_not_enforced():
    """A joint pushed past its limit passes it (no hard stops) and is reported where it is."""
    m = mech("three_link_biped")
    r = rollouts(m, m.q0, np.zeros(m.nv), 0.5, 1e-2,
                 tau_act=lambda t, q, v: np.full((len(q), m.n_act), 20.0))
    expected = np.zeros(r.t.shape, bool)
    for _, iq, _, lo, hi in m.limited_joints:
        expected |= (r.q[0, :, iq] < lo - 1e-9) | (r.q[0, :, iq] > hi + 1e-9)
    assert expected.any() and not expected[0]
    assert (r.beyond_limits[0] == expected).all()


def test_bad_input(rng):
    m = mech("ostrich_leg")
    with pytest.raises(InvalidInput, match="shapes"):
        rollouts(m, np.zeros((2, m.nq + 1)), np.zeros(m.nv), 0.1, 1e-3)
    with pytest.raises(InvalidInput, match="NaN"):
        rollouts(m, m.q0, np.full(m.nv, np.nan), 0.1, 1e-3)
    with pytest.raises(InvalidInput, match="must return shape"):
        rollouts(m, m.q0, np.zeros(m.nv), 0.1, 1e-3, tau_act=lambda t, q, v: np.zeros(3))
    with pytest.raises(InvalidInput, match="substeps"):
        rollouts(m, m.q0, np.zeros(m.nv), 0.1, 1e-3, substeps=0)
    with pytest.raises(InvalidInput, match="on_failure"):
        rollouts(m, m.q0, np.zeros(m.nv), 0.1, 1e-3, on_failure="ignore")
    with pytest.raises(InvalidInput, match="dt"):
        rollouts(m, m.q0, np.zeros(m.nv), 0.1, 0.0)
    opened = m.q0.copy()
    opened[m.dependent_v[0]] += 0.1
    with pytest.raises(LoopNotClosed, match="sample 0"):
        rollouts(m, opened, np.zeros(m.nv), 0.1, 1e-3)
    with pytest.raises(LoopNotClosed):
        rollouts(m, m.q0, rng.normal(size=m.nv), 0.1, 1e-3)
    with pytest.raises(InvalidInput, match="free flyer"):
        o = mech("ostrich")
        rollouts(o, o.q0, np.zeros(o.nv), 0.1, 1e-3)
