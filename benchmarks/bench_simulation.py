"""Simulation cost and loop drift: pinleg's simulate beside MuJoCo on the exported model.

For each looped leg, 10 s of passive motion from the reference posture at rest (gravity only,
pinleg with its joints' hard stops, MuJoCo with the exported joint ranges):

* pinleg's ``simulate`` (DOP853 with error control, projection onto the loops at each
  sample): wall time per simulated second, right-hand-side evaluations, the time per
  evaluation against a bare ``pin.constraintDynamics`` call (its floor), the largest loop
  residual a projection removed, and the residual at 10 s;
* MuJoCo on the same robot exported by :func:`pinleg.model.formats.mjcf_writer.to_mjcf`
  (light rods as tendons): ``mj_step`` with the Euler and the RK4 integrator at the file's
  0.5 ms, time per step and per simulated second, and its loop residual at 10 s (MuJoCo's
  loops are soft: the residual is what its equality constraints leave).

Then the batched RK4 step per run on four looped legs against four bare
``pin.constraintDynamics`` calls at the runs' states (issue 17's target for a simulation
step: 1.5x), and batched rollouts (:func:`pinleg.dynamics.rollouts`, issue 17's target: 256
five-bar runs of 1 s at 1 kHz within 10 s on 2 cores): ``ostrich_leg`` from 256 random
loop-consistent velocities under a PD law, fixed-step RK4 at 1 ms, with 1 and 2 threads;
the time per run and evaluation against a bare ``pin.constraintDynamics`` and a bare
``pin.aba`` call, the loop drift, the largest energy error, and the same runs one by one
with ``simulate`` (a few of them, scaled to 256) as the baseline; and the cost per run and
evaluation of the batched step and of the one-run-at-a-time step for 1 to 128 runs (where
``rollouts.BATCH_MIN`` should sit).

Then one hybrid case, seed 004's drop (``sea_hopper_1d`` from the 1.3 m apex, motor at rest
behind its spring: touchdown, stance, lift-off, touchdown in 3 s) by ``simulate_hybrid``:
RK4 at the study's dt (1 ms) against DOP853 (``method="dop853"``) at tolerances from 1e-6
to 1e-12, the wall time and the event-time and final-state errors against RK4 at 0.1 ms
(and its distance to DOP853 at rtol 1e-13: the reference's own uncertainty), and the
loosest DOP853 that matches RK4's accuracy.

The two do not integrate the same dynamics to the same accuracy: pinleg holds the loops to
its assembly tolerance and the integration to its tolerances; MuJoCo steps at a fixed step
with soft loops. Run ``python benchmarks/bench_simulation.py`` (needs mujoco). Figures, not
tests.
"""

from __future__ import annotations

import sys
import time

import mujoco
import numpy as np
import pinocchio as pin
from bench_kinematics import per_call

import pinleg
from pinleg import dynamics as dyn
from pinleg import kinematics as kin
from pinleg.model.formats.mjcf_writer import to_mjcf

DURATION = 10.0


def bench(name: str) -> float:
    """10 s of passive motion (see the module docstring); returns simulate's time per
    evaluation over a bare ``constraintDynamics`` call."""
    m = pinleg.load(name)
    v0 = np.zeros(m.nv)
    t0 = time.perf_counter()
    # the joints' hard stops on (the default): with them ignored the passive
    # hybrid_quadruped_leg collapses past its limits into a singular pose at 0.64 s
    sim = dyn.simulate(m, m.q0, v0, duration=DURATION, dt=0.01)
    wall = wall_sim = time.perf_counter() - t0
    c = dyn.forward_solver(m)
    tau = np.zeros(m.nv)
    t_cd = per_call(
        lambda: pin.constraintDynamics(m.model, c.data, m.q0, v0, tau, c.models, c.datas, c.prox)
    )
    print(
        f"\n{name} (nv = {m.nv}, {len(m.closures)} loops), {DURATION:g} s passive, "
        f"{len(sim.stops)} hard-stop events"
    )
    print(
        f"  pinleg simulate: {wall / DURATION * 1e3:8.1f} ms per simulated s, "
        f"{sim.evaluations} evaluations, {wall / sim.evaluations * 1e6:.1f} µs each = "
        f"{wall / sim.evaluations / t_cd:.1f} x pin.constraintDynamics "
        f"({t_cd * 1e6:.1f} µs); largest residual a projection removed "
        f"{sim.position_drift.max():.1e} m, at {DURATION:g} s "
        f"{np.abs(kin.loop_residual(m, sim.q[-1])).max():.1e} m"
    )
    # sampled at 1 kHz: the integration across samples against a restart at every sample
    simulation = sys.modules["pinleg.dynamics.simulation"]
    walls = []
    for by_sample in (False, True):
        simulation.SAMPLE_BY_SAMPLE = by_sample
        t0 = time.perf_counter()
        fine = dyn.simulate(m, m.q0, v0, duration=1.0, dt=1e-3)
        walls.append((time.perf_counter() - t0, fine.evaluations))
    simulation.SAMPLE_BY_SAMPLE = False
    print(
        f"  sampled at 1 kHz, 1 s: {walls[0][0] * 1e3:.0f} ms ({walls[0][1]} evaluations) "
        f"integrating across samples, {walls[1][0] * 1e3:.0f} ms ({walls[1][1]}) restarting "
        f"at every sample: {walls[1][0] / walls[0][0]:.1f}x"
    )
    exported = to_mjcf(m, rods="tendons")
    for integrator in ("EULER", "RK4"):
        model = mujoco.MjModel.from_xml_string(exported.xml)
        model.opt.integrator = getattr(mujoco.mjtIntegrator, f"mjINT_{integrator}")
        data = mujoco.MjData(model)
        data.qpos[:] = exported.qpos(m.q0)
        n = int(round(DURATION / model.opt.timestep))
        t0 = time.perf_counter()
        for _ in range(n):
            mujoco.mj_step(model, data)
        wall = time.perf_counter() - t0
        mujoco.mj_forward(model, data)
        loops = data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY
        print(
            f"  MuJoCo mj_step {integrator:<5} (dt {model.opt.timestep * 1e3:g} ms): "
            f"{wall / DURATION * 1e3:8.1f} ms per simulated s, {wall / n * 1e6:.1f} µs per "
            f"step; loop residual at {DURATION:g} s "
            f"{np.abs(data.efc_pos[loops]).max(initial=0.0):.1e}"
        )
    return wall_sim / sim.evaluations / t_cd


def bench_rollout_step(
    runs: int = 256, duration: float = 0.2, dt: float = 1e-3
) -> dict[str, float]:
    """The batched RK4 step per run against four bare ``constraintDynamics`` calls.

    Issue 17's target for a simulation step: at most 1.5x its floor, the four accelerations
    of an RK4 step from Pinocchio. Passive runs from random loop-consistent velocities; the
    step includes the projection onto the loops and the energy bookkeeping. Returns the
    ratio per robot.
    """
    ratios = {}
    print(
        f"\nbatched RK4 step per run ({runs} runs, {duration:g} s at {1 / dt:g} Hz, 1 thread) "
        "against 4 pin.constraintDynamics"
    )
    for name in ("ostrich_leg", "parallel_ankle", "demirel_leg", "hybrid_quadruped_leg"):
        m = pinleg.load(name)
        rng = np.random.default_rng(3)
        g = kin.velocity_basis(m, m.q0)
        v0 = (g @ rng.normal(size=(g.shape[1], runs)) * 0.1).T
        dyn.rollouts(m, m.q0, v0[:BATCH_WARMUP], duration=dt, dt=dt)  # the stepper and pools, once
        t0 = time.perf_counter()
        r = dyn.rollouts(m, m.q0, v0, duration=duration, dt=dt, on_failure="mark")
        per_step = (time.perf_counter() - t0) / (runs * r.evaluations / 4)
        c = dyn.forward_solver(m)
        z = np.zeros(m.nv)
        # the floor at the runs' own states (moving, its proximal solver iterates more
        # than at rest)
        t_cd = (
            per_call(
                lambda m=m, c=c, z=z, vs=v0[:16]: [
                    pin.constraintDynamics(m.model, c.data, m.q0, vk, z, c.models, c.datas, c.prox)
                    for vk in vs
                ]
            )
            / 16
        )
        print(
            f"  {name:<22} {per_step * 1e6:7.2f} µs per run and step = "
            f"{per_step / (4 * t_cd):.2f} x 4 constraintDynamics ({t_cd * 1e6:.2f} µs at "
            f"the runs' initial states); {int(r.failed.sum())} failed"
        )
        ratios[name] = per_step / (4 * t_cd)
    return ratios


#: Runs of the warm-up call (at least rollouts.BATCH_MIN, so that it builds the batched step).
BATCH_WARMUP = 32


def bench_rollouts(runs: int = 256, duration: float = 1.0, dt: float = 1e-3) -> dict[int, float]:
    """256 five-bar runs under a PD law; returns the wall time [s] per thread count."""
    m = pinleg.load("ostrich_leg")
    rng = np.random.default_rng(17)
    g = kin.velocity_basis(m, m.q0)
    v0 = (g @ rng.normal(size=(g.shape[1], runs)) * 0.3).T
    act_q, act_v, ref = m.actuated_q, m.actuated_v, m.q0[m.actuated_q]
    kp = rng.uniform(5.0, 20.0, (runs, 1))  # per-run gains: a small design sweep

    def law(t, q, v):
        return -kp * (q[:, act_q] - ref) - 0.2 * v[:, act_v]

    c = dyn.forward_solver(m)
    tau = np.zeros(m.nv)
    t_cd = per_call(
        lambda: pin.constraintDynamics(
            m.model, c.data, m.q0, np.zeros(m.nv), tau, c.models, c.datas, c.prox
        )
    )
    t_aba = per_call(lambda: pin.aba(m.model, c.data, m.q0, np.zeros(m.nv), tau))
    print(
        f"\nbatched rollouts: {runs} ostrich_leg runs of {duration:g} s at {1 / dt:g} Hz "
        f"(RK4, PD law with per-run gains)"
    )
    thread_walls = {}
    for threads in (1, 2):
        t0 = time.perf_counter()
        r = dyn.rollouts(
            m, m.q0, v0, duration=duration, dt=dt, law=law, threads=threads, on_failure="mark"
        )
        wall = thread_walls[threads] = time.perf_counter() - t0
        per = wall / (runs * r.evaluations)
        print(
            f"  {threads} thread(s): {wall:6.2f} s wall, {per * 1e6:.2f} µs per run and "
            f"evaluation = {per / t_cd:.2f} x pin.constraintDynamics ({t_cd * 1e6:.1f} µs), "
            f"{per / t_aba:.1f} x pin.aba ({t_aba * 1e6:.2f} µs); {int(r.failed.sum())} "
            f"failed; largest drift removed {np.nanmax(r.position_drift):.1e} m; largest "
            f"energy error {np.nanmax(np.abs(r.energy_error)):.1e} J"
        )
    # the crossover between the two steps: batched (fixed cost per call) and one run at a
    # time (Pinocchio per sample), same runs, same law
    rollouts_module = sys.modules["pinleg.dynamics.rollouts"]
    batch_min = rollouts_module.BATCH_MIN
    print(f"  per run and evaluation, batched / one run at a time (BATCH_MIN = {batch_min}):")
    for size in (1, 8, 32, 128):
        walls = []
        for least in (1, 10**9):
            rollouts_module.BATCH_MIN = least
            sub = lambda t, q, v: -kp[: len(q)] * (q[:, act_q] - ref) - 0.2 * v[:, act_v]  # noqa: E731
            t0 = time.perf_counter()
            r = dyn.rollouts(m, m.q0, v0[:size], duration=0.2, dt=dt, law=sub)
            walls.append((time.perf_counter() - t0) / (size * r.evaluations))
        rollouts_module.BATCH_MIN = batch_min
        print(
            f"    N = {size:4d}: {walls[0] * 1e6:8.2f} / {walls[1] * 1e6:8.2f} µs "
            f"({walls[0] / t_cd:.1f} / {walls[1] / t_cd:.1f} x pin.constraintDynamics)"
        )
    few = 4
    t0 = time.perf_counter()
    for k in range(few):
        dyn.simulate(
            m,
            m.q0,
            v0[k],
            duration=duration,
            dt=dt,
            law=lambda t, q, v, k=k: -kp[k] * (q[act_q] - ref) - 0.2 * v[act_v],
        )
    one = (time.perf_counter() - t0) / few
    print(
        f"  simulate one run at a time (DOP853, hard stops): {one:.2f} s per run, "
        f"{one * runs:.0f} s for {runs} (scaled from {few})"
    )
    return thread_walls


def bench_hybrid(duration: float = 3.0, dt: float = 1e-3) -> dict[str, float]:
    """Seed 004's drop by simulate_hybrid: RK4 at the study's dt against DOP853.

    Returns the wall times [s] of RK4 and of the loosest DOP853 at least as accurate
    (``"rk4"``, ``"dop853"``; NaN when none is).
    """
    from pinleg.studies import seed004

    m = pinleg.load("sea_hopper_1d")
    law = dyn.series_elastic_law(m, {seed004.LEG: dyn.FourierMotion.rest(1.0, 3)})
    q0, v0 = np.array([seed004.base_height(m, 1.3), 0.0]), np.zeros(m.nv)

    def run(**kw):
        t0 = time.perf_counter()
        sim = dyn.simulate_hybrid(
            m,
            seed004.modes(m, law),
            "flight",
            q0,
            v0,
            duration=duration,
            law=law,
            max_events=50,
            **kw,
        )
        return sim, time.perf_counter() - t0

    def error(sim, ref) -> tuple[float, float]:
        if [e.name for e in sim.events] != [e.name for e in ref.events]:
            return float("inf"), float("inf")
        events = max(
            (abs(a.t - b.t) for a, b in zip(sim.events, ref.events, strict=True)), default=0.0
        )
        state = np.abs(np.concatenate([sim.q[-1] - ref.q[-1], sim.v[-1] - ref.v[-1]])).max()
        return float(events), float(state)

    ref, wall_ref = run(dt=1e-4, method="rk4")
    check, _ = run(dt=dt, method="dop853", rtol=1e-13, atol=1e-14)
    print(
        f"\nsimulate_hybrid, seed 004's drop ({duration:g} s, events "
        f"{', '.join(e.name for e in ref.events)}): reference RK4 at 0.1 ms "
        f"({wall_ref:.2f} s), its distance to DOP853 at rtol 1e-13: events "
        "{:.1e} s, final state {:.1e}".format(*error(check, ref))
    )
    rk4, wall_rk4 = run(dt=dt, method="rk4")
    err_rk4 = error(rk4, ref)
    print(
        f"  RK4 at dt {dt * 1e3:g} ms:          {wall_rk4 * 1e3:7.1f} ms, "
        f"{4 * (len(rk4.t) - len(rk4.events) - 1)} evaluations (4 a step; Brent's not counted), "
        f"events {err_rk4[0]:.1e} s, final state {err_rk4[1]:.1e}"
    )
    matching = float("nan")
    for rtol in (1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12):
        sim, wall = run(dt=dt, method="dop853", rtol=rtol, atol=rtol / 10)
        err = error(sim, ref)
        as_good = err[0] <= err_rk4[0] and err[1] <= err_rk4[1]
        if as_good and not np.isfinite(matching):
            matching = wall
        print(
            f"  DOP853 rtol {rtol:.0e} (atol rtol/10): {wall * 1e3:7.1f} ms, "
            f"{sim.evaluations} evaluations, events {err[0]:.1e} s, final state "
            f"{err[1]:.1e}{'  <- as accurate as RK4' if as_good else ''}"
        )
    print(
        f"  the loosest DOP853 as accurate as RK4 at {dt * 1e3:g} ms: "
        + (f"{wall_rk4 / matching:.1f}x faster" if np.isfinite(matching) else "none")
    )
    return {"rk4": wall_rk4, "dop853": matching}


if __name__ == "__main__":
    for robot in sys.argv[1:] or ["ostrich_leg", "hybrid_quadruped_leg", "parallel_ankle"]:
        bench(robot)
    bench_rollout_step()
    bench_rollouts()
    bench_hybrid()
