"""Closed-chain dynamics derivatives against one finite-difference Jacobian, same process.

For ``hybrid_quadruped_leg`` (issue 35's target: the analytic derivatives ≥ 5× faster) and,
for scale, ``hybrid_quadruped`` on its four feet:

* ``inverse_dynamics_derivatives`` (``τ_act`` with respect to ``q``, ``v``, ``a``) against one
  forward-difference Jacobian of ``inverse_dynamics`` over the same inputs (``3 nv + 1``
  calls, tangent-space ``q`` steps, no loop check: the cheapest finite differences);
* ``forward_dynamics_derivatives`` (``a`` and the constraint forces with respect to ``q``,
  ``v``, ``τ_act``) against one forward-difference Jacobian of ``forward_dynamics``
  (``2 nv + n_act + 1`` calls, with its forces).

Both sides skip the loop check (``check_loops=False``): the finite differences must (their
steps open the loops), and the check is input validation, the same for both, not the
derivatives' cost.

Run ``python benchmarks/bench_derivatives.py``. Figures, not tests.
"""

from __future__ import annotations

import warnings

import numpy as np
import pinocchio as pin
from bench_kinematics import per_call

import pinleg
from pinleg import dynamics as dyn
from pinleg import kinematics as kin

TARGET = 5.0  # issue 35: analytic ≥ 5× one finite-difference Jacobian on hybrid_quadruped_leg


def state(m: pinleg.Mechanism, seed: int = 0) -> tuple[np.ndarray, ...]:
    """An assembled state near ``q0`` with a loop-consistent velocity and acceleration."""
    rng = np.random.default_rng(seed)
    q = kin.assemble(m, m.q0[m.actuated_q] + 0.02 * rng.standard_normal(m.n_act))
    g = kin.velocity_basis(m, q)
    v = g @ rng.standard_normal(g.shape[1])
    jac, drift = dyn.constraint_rows(m, q, v)
    a = g @ rng.standard_normal(g.shape[1]) - np.linalg.pinv(jac) @ drift
    return q, v, a


def fd_inverse(m: pinleg.Mechanism, q, v, a, h: float = 1e-7) -> np.ndarray:
    """Forward differences of ``τ_act`` over ``(q, v, a)``: ``(n_act, 3 nv)``."""

    def f(qq, vv, aa):
        return dyn.inverse_dynamics(m, qq, vv, aa, check_loops=False).tau_act

    f0, cols = f(q, v, a), []
    for i in range(m.nv):
        e = np.zeros(m.nv)
        e[i] = h
        cols.append(f(pin.integrate(m.model, q, e), v, a))
    for i in range(m.nv):
        e = np.zeros(m.nv)
        e[i] = h
        cols.append(f(q, v + e, a))
    for i in range(m.nv):
        e = np.zeros(m.nv)
        e[i] = h
        cols.append(f(q, v, a + e))
    return (np.array(cols).T - f0[:, None]) / h


def fd_forward(m: pinleg.Mechanism, q, v, tau, contacts, h: float = 1e-7) -> np.ndarray:
    """Forward differences of ``(a, forces)`` over ``(q, v, τ_act)``."""

    def f(qq, vv, tt):
        r = dyn.forward_dynamics(m, qq, vv, tt, contacts=contacts, check_loops=False)
        return np.concatenate([r.a, r.loop_forces, r.contact_forces.ravel()])

    f0, cols = f(q, v, tau), []
    for i in range(m.nv):
        e = np.zeros(m.nv)
        e[i] = h
        cols.append(f(pin.integrate(m.model, q, e), v, tau))
        cols.append(f(q, v + e, tau))
    for i in range(m.n_act):
        e = np.zeros(m.n_act)
        e[i] = h
        cols.append(f(q, v, tau + e))
    return (np.array(cols).T - f0[:, None]) / h


def run(name: str, contacts: list[str]) -> tuple[float, float]:
    """Print and return the two speed-ups (finite differences / analytic)."""
    m = pinleg.load(name)
    q, v, a = state(m)
    forces = None
    if contacts:  # the quadruped standing on its feet: its weight carried evenly
        weight = sum(i.mass for i in m.model.inertias) * 9.81 / len(contacts)
        forces = {f: np.array([0.0, 0.0, weight]) for f in contacts}
    tau = dyn.inverse_dynamics(m, q, v, a, foot_forces_world=forces).tau_act
    t_id = per_call(lambda: dyn.inverse_dynamics_derivatives(m, q, v, a, check_loops=False))
    t_id_fd = per_call(lambda: fd_inverse(m, q, v, a))
    t_fd = per_call(
        lambda: dyn.forward_dynamics_derivatives(m, q, v, tau, contacts=contacts, check_loops=False)
    )
    t_fd_fd = per_call(lambda: fd_forward(m, q, v, tau, contacts))
    print(f"{name} (nv = {m.nv}, {len(m.closures)} loops, contacts {contacts or 'none'}):")
    print(
        f"  inverse dynamics derivatives  {t_id * 1e3:8.3f} ms   one FD Jacobian "
        f"({3 * m.nv + 1} calls) {t_id_fd * 1e3:8.3f} ms   {t_id_fd / t_id:5.1f}× faster"
    )
    print(
        f"  forward dynamics derivatives  {t_fd * 1e3:8.3f} ms   one FD Jacobian "
        f"({2 * m.nv + m.n_act + 1} calls) {t_fd_fd * 1e3:8.3f} ms   {t_fd_fd / t_fd:5.1f}× faster"
    )
    return t_id_fd / t_id, t_fd_fd / t_fd


if __name__ == "__main__":
    warnings.simplefilter("ignore")  # NearSingular at some finite-difference steps
    inv, fwd = run("hybrid_quadruped_leg", [])
    run("hybrid_quadruped", list(pinleg.load("hybrid_quadruped").feet))
    worst = min(inv, fwd)
    verdict = "met" if worst >= TARGET else "NOT met"
    print(f"target (issue 35): ≥ {TARGET:.0f}× on hybrid_quadruped_leg: {worst:.1f}× ({verdict})")
