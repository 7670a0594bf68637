"""Trajectory optimization cost: IPOPT on pinleg's collocation, exact vs quasi-Newton Hessian.

* the five-bar's rest-to-rest crank swing (one loop, 20 intervals);
* the floating three-link biped's periodic step (impact and relabelling, 12 intervals);
* trapezoidal vs Hermite–Simpson: error against an error-controlled simulation per wall time;
* multiple shooting of a PD walker: one segment flow with sensitivities, the orbit solve and
  the curves' redesign;
* seed 003's gait design on the hybrid zero dynamics (20 intervals, goal < 10 s), the same
  design by full-order collocation warm-started from it, and the closed-loop walk's
  simulated steps per second (against real time);
* seed 004's hops and running strides at the study's resolution (issue 29's goals: 1-D
  ≤ 10 s, 2-D ≤ 60 s per optimization), with the terms' exact second derivatives against
  their forward differences (the baseline, same process), and the 1-D hops of the costs the
  study's variants solve that way with ``hessian_approximation="auto"`` (L-BFGS first);
  with ``--study`` the whole study.

The others are solved with pinleg's Hessian (per term: exact second derivatives where the
term gives them, forward differences of its exact first derivatives otherwise) and, as the
baseline in the same process, IPOPT's limited-memory quasi-Newton Hessian. Printed: wall
time, iterations, the ratio, and the cost of one Jacobian evaluation.
Run ``python benchmarks/bench_optimize.py [--study]``. Figures, not tests.
"""

from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import pinleg  # noqa: E402
from pinleg import optimize as opt  # noqa: E402


def five_bar(nodes: int = 20) -> opt.Transcription:
    from test_optimize import five_bar_swing  # the tests' swing: one definition

    return five_bar_swing(nodes)[1]


def biped(nodes: int = 12) -> opt.Transcription:
    from test_optimize import biped_problem  # the tests' gait: one definition

    _, t, _ = biped_problem(nodes)
    opt.terms.effort(t)
    return t


def run(name: str, build) -> None:
    t = build()
    x = t.problem.guess
    t0 = time.perf_counter()
    for _ in range(5):
        t.problem.jacobian_values(x)
    jac = (time.perf_counter() - t0) / 5
    print(
        f"{name}: {t.problem.n} variables, {t.problem.m} constraints, "
        f"one Jacobian {1e3 * jac:.1f} ms"
    )
    rows = {}
    for label, hessian in (("exact", "exact"), ("quasi-Newton", "limited-memory")):
        t = build()
        try:
            sol = opt.solve(t.problem, options={"hessian_approximation": hessian})
            rows[label] = (sol.wall_time, sol.iterations, sol.objective)
        except pinleg.PinlegError as err:
            s = err.solution  # type: ignore[attr-defined]
            rows[label] = (s.wall_time, s.iterations, float("nan"))
        w, it, obj = rows[label]
        print(f"  {label:13s}: {w:6.1f} s, {it:4d} iterations, objective {obj:.6g}")
    print(f"  quasi-Newton / exact wall time: {rows['quasi-Newton'][0] / rows['exact'][0]:.1f}x")


def hzd(nodes: int = 20) -> None:
    from test_optimize import design_problem, full_order_design_problem  # the tests'

    from pinleg import dynamics as dyn
    from pinleg.control import walking_modes

    zd, gait = design_problem(nodes)
    sol = opt.solve(gait.problem)
    print(
        f"HZD gait design ({nodes} intervals, {gait.problem.n} variables): "
        f"{sol.wall_time:.1f} s, {sol.iterations} iterations (goal < 10 s: "
        f"{sol.wall_time / 10:.2f} of it)"
    )
    g = gait.gait(sol.values)
    t, _ = full_order_design_problem(zd, g, nodes)
    full = opt.solve(t.problem)
    print(
        f"  full order ({t.problem.n} variables), warm-started from it: {full.wall_time:.1f} s, "
        f"{full.iterations} iterations ({full.wall_time / sol.wall_time:.1f}x the HZD solve)"
    )
    modes = walking_modes(
        zd, g["alpha"], theta_plus=g["theta_plus"], theta_minus=g["theta_minus"], kp=400.0, kd=40.0
    )
    step = zd.step(g["alpha"], g["theta_plus"], g["theta_minus"])
    q, d1, _ = zd.surface(g["alpha"], g["theta_plus"], g["theta_minus"], 0.0)
    qf, vf = zd.floating_state(q, d1 * step.delta * -((2 * step.fixed_point) ** 0.5))
    t0 = time.perf_counter()
    walk = dyn.simulate_hybrid(
        zd.floating, modes, "single", qf, vf, duration=10 * g["t"][-1], dt=2e-3
    )
    wall = time.perf_counter() - t0
    print(
        f"  closed-loop walk (RK4, 2 ms): {len(walk.events) / wall:.1f} steps/s, "
        f"{walk.t[-1] / wall:.2f}x real time"
    )


def rules() -> None:
    """Trapezoidal vs Hermite–Simpson: final-state error of the parallel ankle's passive fall
    (the tests' ``passive_fall``) against DOP853, and the solve's wall time."""
    import numpy as np
    from conftest import mech
    from test_optimize import passive_fall

    from pinleg import dynamics as dyn

    m = mech("parallel_ankle")
    ref = dyn.simulate(
        m, m.q0, np.zeros(m.nv), duration=0.3, dt=0.3, rtol=1e-11, atol=1e-12, joint_limits="ignore"
    )
    print("passive fall of the parallel ankle, 0.3 s (error of q at the end vs DOP853):")
    base = None
    for method in opt.METHODS:
        for nodes in (4, 8, 16):
            t0 = time.perf_counter()
            _, tr = passive_fall(method, nodes)
            wall = time.perf_counter() - t0
            base = base or wall
            err = np.abs(tr["q"][-1] - ref.q[-1]).max()
            print(
                f"  {method:15s} {nodes:3d} intervals: error {err:.2e} rad, {wall:5.2f} s "
                f"({wall / base:.1f}x trapezoidal at 4)"
            )


def shooting() -> None:
    """Multiple shooting of the PD walker (4 segments of 10 RK4 steps): one flow with its
    sensitivities, the square orbit solve and the curve redesign (the tests' setup)."""
    import numpy as np
    from test_optimize import pd_curve_design

    t0 = time.perf_counter()
    fixed, sol, t, _, _ = pd_curve_design()
    total = time.perf_counter() - t0
    flow = t.flows["step"]
    x = np.concatenate([sol.values["step[0].q"], sol.values["step[0].v"]])
    p, dur = sol.values["parameters"], float(sol.values["step.T"][0])
    t0 = time.perf_counter()
    for k in range(5):
        flow(x + 1e-9 * k, p, dur)  # distinct inputs: no cache hit
    one = (time.perf_counter() - t0) / 5
    print(
        f"multiple shooting, PD walker ({t.problem.n} variables): one segment flow with "
        f"sensitivities {1e3 * one:.1f} ms ({t.steps} RK4 steps)"
    )
    print(
        f"  orbit on fixed curves (square, quasi-Newton): {fixed.wall_time:.1f} s, "
        f"{fixed.iterations} iterations"
    )
    print(
        f"  curves redesigned (exact Hessian by differences): {sol.wall_time:.1f} s, "
        f"{sol.iterations} iterations, effort {sol.objective:.4g} vs {fixed.objective:.4g} "
        f"on the zero-dynamics curves ({total:.0f} s with the setup)"
    )


def _differences(t: opt.Transcription) -> opt.Transcription:
    """The same transcription with every term's Hessian by forward differences of its exact
    gradient (pinleg's Hessian before the terms gave exact second derivatives)."""
    p = t.problem
    p.constraints[:] = [dataclasses.replace(c, hessian=None) for c in p.constraints]
    p.costs[:] = [dataclasses.replace(c, hessian=None) for c in p.costs]
    if hasattr(p, "_layout"):
        del p._layout
    return t


def seed004(study: bool = False) -> None:
    """Seed 004 at the study's resolution: each 1-D cost and the three 2-D strides (issue
    29's goals: 1-D ≤ 10 s, 2-D ≤ 60 s per optimization), each with the terms' exact second
    derivatives and, as the baseline in the same process, their forward differences."""
    from pinleg.studies import seed004 as s4

    settings = s4.Settings()
    run("seed 004 hop, c_loss", lambda: s4.hop(settings, "loss").transcription)
    goal = {1: 10.0, 2: 60.0}
    gaits = {}

    def auto(t: opt.Transcription) -> opt.Transcription:
        t.problem.options["hessian_approximation"] = "auto"
        return t

    def timed(cost: str, dims: int, base=None) -> None:
        walls = []
        ways = [("exact", lambda t: t), ("differences", _differences)]
        if dims == 1 and cost not in s4.EXACT_HESSIAN:  # the study's variants' choice
            ways.append(("auto", auto))
        for label, build in ways:
            h = s4.hop(settings, cost, settings.apex, dims, base)
            build(h.transcription)
            try:
                sol = opt.solve(h.transcription.problem)
            except pinleg.PinlegError as err:
                sol = err.solution  # type: ignore[attr-defined]
            walls.append(sol.wall_time)
            print(
                f"  {dims}-D {cost:5s} {label:11s}: {sol.wall_time:6.1f} s, "
                f"{sol.iterations:4d} iterations, objective {sol.objective:.7g}"
                + (
                    f" = {sol.wall_time / goal[dims]:.2f} of the goal"
                    if label != "differences"
                    else ""
                )
                + (f" ({sol.method})" if label == "auto" else "")
            )
        print(
            f"    differences / exact: {walls[1] / walls[0]:.2f}x"
            + (f", exact / auto: {walls[0] / walls[2]:.2f}x" if len(walls) > 2 else "")
        )

    for cost in s4.COSTS:
        timed(cost, 1)
        gaits[cost] = s4.optimize(settings, cost)
    for cost in s4.RUNNING_COSTS:
        timed(cost, 2, gaits[cost])
    if study:
        t0 = time.perf_counter()
        s4.run(settings)
        print(f"  the whole study: {time.perf_counter() - t0:.0f} s (2 processes)")


def quadruped_hessian(repeats: int = 3) -> None:
    """One Lagrangian Hessian of design001's trot (hybrid_quadruped, 6 intervals), the
    velocity and acceleration rows' exact ``v`` blocks against their forward differences
    (the baseline, same process): what each of the study's Newton steps costs."""
    import numpy as np

    from pinleg import dynamics as dyn
    from pinleg.model.loader import load
    from pinleg.studies import design001 as d1

    s, m = d1.Settings(), load(d1.ROBOT)
    walls = {}
    for label in ("exact v blocks", "differences"):
        t = d1._transcription(m, s, 5.88e6, dyn.mirror_twins(m, d1.TWINS))
        qs, vs = d1._prescribed_trot(m, s, t.vars["trot"].fractions)
        d1._guess(t, qs, vs)
        p = t.problem
        if label == "differences":
            rows = (".velocity", ".acceleration")
            p.constraints[:] = [
                dataclasses.replace(c, hessian=None) if c.name.endswith(rows) else c
                for c in p.constraints
            ]
            if hasattr(p, "_layout"):
                del p._layout
        lam = np.random.default_rng(0).normal(size=p.m)
        p.hessian_values(p.guess, lam, 1.0)  # the layout, once
        t0 = time.perf_counter()
        for _ in range(repeats):
            p.hessian_values(p.guess, lam, 1.0)
        walls[label] = (time.perf_counter() - t0) / repeats
        print(f"design001 trot, one Hessian, {label:14s}: {walls[label]:.2f} s")
    print(f"  differences / exact v blocks: {walls['differences'] / walls['exact v blocks']:.1f}x")


if __name__ == "__main__":
    quadruped_hessian()
    seed004("--study" in sys.argv)
    shooting()
    rules()
    run("five-bar swing", five_bar)
    run("biped step", biped)
    hzd()
