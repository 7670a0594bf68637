"""Seed 003: gait design on the three-link biped's hybrid zero dynamics, and walking on it.

The seed designs a walking gait by optimising Bezier virtual constraints in the zero dynamics'
two-dimensional state space, then walks with feedback linearisation. pinleg does the same from
the biped's xacro: the zero dynamics and the restricted Poincaré map come from Pinocchio
(control.ZeroDynamics, closed form), the gait from IPOPT on a collocation of the zero dynamics
with exact derivatives (optimize.hzd), the walk from the floating biped's hybrid simulation
under the linearising controller.

Coordinates: the seed's q1 is pinleg's stance (both give the hip at r(sin(−q1), cos(−q1))),
q2 is swing_hip (Eq. 6), and q3 = torso_hip + π, reading the seed's torso position (Eq. 2,
whose r + l factor is taken as a misprint of the hip plus l along the torso). The seed's f
lists q1⁻, q̇1⁻ and the 3rd to 5th of six Bezier coefficients per joint (degree M = 5); the
first two follow from impact invariance, the swing leg's last from the foot on the ground
(q2⁻ = −2 q1⁻). The torso's last coefficient is not stated anywhere: pinleg reports the seed's
f with the value that makes its q̇1⁻ periodic, if one exists, and with the flat end α₅ = α₄.
The seed's cost "J = J + ‖u‖" summed over its integrator's points is taken as ∫‖u‖ dt.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
from scipy.optimize import brentq

from pinleg.control.zero_dynamics import ZeroDynamics, walking_modes
from pinleg.dynamics import relabel_matrix, simulate_hybrid
from pinleg.exceptions import PinlegError
from pinleg.kinematics import foot_position
from pinleg.model import load
from pinleg.model.registry import bundled
from pinleg.optimize.hzd import ZeroDynamicsGait
from pinleg.optimize.nlp import solve
from pinleg.studies.base import Animation, Study, describe
from pinleg.studies.findings import Finding, save_figure, save_results

#: The seed's initial guess: z⁻ = (q1⁻, q̇1⁻) and α₃..₅ of q2 and of q3.
SEED_GUESS = {"z": (-0.2618, -1.2), "q2": (0.2, 0.40, 0.5236), "q3": (2.3, 2.50, 2.618)}
#: The seed's manually tuned decision vector f = [q1⁻, q̇1⁻, α₃..₅(q2), α₃..₅(q3)].
SEED_F = (-0.2371, -2.5081, 0.0204, 0.2206, 0.3940, 2.5591, 2.4610, 2.3839)
#: The seed's search box half-widths (its "epsilon for angle" and "for velocity").
SEED_EPS = (15 * np.pi / 180, 75 * np.pi / 180)
#: Intervals of the coarse solve that warm-starts each design.
COARSE_NODES = 12
#: The costs compared: name -> (power, per step length).
COSTS = {"seed: ∫‖u‖dt": (1, False), "∫‖u‖²dt / L": (2, True), "∫‖u‖dt / L": (1, True)}


@dataclass(frozen=True)
class Settings:
    """Study parameters."""

    nodes: int = 40
    mu: float = 0.7  # friction coefficient of the stance foot (pinleg's choice)
    min_rate: float = 0.5  # |θ̇| at every node [rad/s]: a walk, not a crawl
    clearance: float = 0.02  # swing foot height once ahead of the stance foot [m]
    steps: int = 20
    perturbation: float = 0.2  # relative error of the first post-impact rate
    gains: tuple[float, float] = (400.0, 40.0)
    dt: float = 2e-3

    @classmethod
    def quick(cls) -> Settings:
        """Coarse: 12 nodes, 6 steps."""
        return cls(nodes=12, steps=6)


@dataclass(frozen=True)
class Gait:
    """A gait: its curves, the exact zero-dynamics orbit, and what it costs."""

    name: str
    alpha: np.ndarray
    theta_plus: float
    theta_minus: float
    rate_minus: float  # the restricted map's fixed point θ̇⁻ [rad/s] (nan: none)
    eigenvalue: float
    costs: dict[str, float]
    step_length: float
    duration: float
    min_normal: float  # smallest ground normal force over the step [N]
    max_friction: float  # largest |F_x| / F_z
    max_torque: float
    s: np.ndarray
    theta: np.ndarray
    theta_dot: np.ndarray
    q: np.ndarray
    u: np.ndarray
    t: np.ndarray


@dataclass(frozen=True)
class Seed003Results:
    """Everything the study measured."""

    settings: Settings
    seed_periodic: Gait | None  # the seed's f, torso α₅ making its q̇1⁻ periodic
    seed_flat: Gait  # the seed's f, torso α₅ = α₄
    seed_alpha5: float  # the periodic value (nan if none)
    optima: dict[str, Gait]
    solver: dict[str, tuple[int, float, float]]  # iterations, wall time [s], violation
    walk_distance: np.ndarray  # |θ̇⁻ − θ̇*| at each impact of the perturbed walk
    walk_q: np.ndarray
    walk_dt: float


def _setup():
    pinned, floating = load("three_link_biped"), load("three_link_biped_floating")
    spec = bundled("three_link_biped").relabel
    relabel = relabel_matrix(pinned, spec["joints"], spec["matrix"])
    zd = ZeroDynamics(pinned, floating, relabel, "swing_foot", "stance_foot")
    return pinned, floating, relabel, zd


def evaluate(zd: ZeroDynamics, name: str, alpha, theta_plus, theta_minus,
             samples: int = 201) -> Gait:
    """The exact orbit of curves (the restricted map's fixed point) and its costs."""
    step = zd.step(alpha, theta_plus, theta_minus, samples=samples)
    zeta_minus = step.fixed_point
    rate = -np.sqrt(2 * zeta_minus) if zeta_minus > 0 else float("nan")
    orbit = zd.step(alpha, theta_plus, theta_minus, step.delta**2 * zeta_minus, samples) \
        if zeta_minus > 0 else step
    zeta = orbit.zeta
    nan = float("nan")
    if not (zeta_minus > 0 and np.all(zeta > 0)):
        empty = np.zeros(0)
        return Gait(name, alpha, theta_plus, theta_minus, rate, step.eigenvalue,
                    dict.fromkeys(COSTS, nan), nan, nan, nan, nan, nan, step.s, step.theta,
                    empty, empty, empty, empty)
    rates = -np.sqrt(2 * zeta)
    model = zd.pinned.model
    data = model.createData()
    qs, us, forces = [], [], []
    mass = sum(i.mass for i in model.inertias)
    for s, w in zip(orbit.s, rates, strict=True):
        q, d1, d2 = zd.surface(alpha, theta_plus, theta_minus, s)
        k1, k2 = zd.kappa(alpha, theta_plus, theta_minus, s)
        wd = k1 * w**2 + k2
        v, a = d1 * w, d1 * wd + d2 * w**2
        pin.centerOfMass(model, data, q, v, a)
        forces.append(mass * (data.acom[0] - model.gravity.linear))
        qs.append(q)
        us.append(zd.torques(alpha, theta_plus, theta_minus, s, w))
    q, u, f = np.array(qs), np.array(us), np.array(forces)
    dtheta = np.diff(orbit.theta)
    t = np.concatenate([[0.0], np.cumsum(0.5 * dtheta * (1 / rates[:-1] + 1 / rates[1:]))])
    length = abs(foot_position(zd.pinned, q[-1], zd.swing_foot)[0])
    norm = np.linalg.norm(u, axis=1)
    costs = {}
    for key, (power, per) in COSTS.items():
        val = float(np.trapezoid(norm**power, t))
        costs[key] = val / length if per else val
    return Gait(name, alpha, theta_plus, theta_minus, rate, step.eigenvalue, costs, length,
                float(t[-1]), float(f[:, 2].min()), float(np.max(np.abs(f[:, 0]) / f[:, 2])),
                float(np.abs(u).max()), orbit.s, orbit.theta, rates, q, u, t)


def _seed_curves(gait: ZeroDynamicsGait, zd: ZeroDynamics, f, torso_end: float):
    theta_minus = f[0]
    interior = np.array([f[2:5], [x - np.pi for x in f[5:8]]]).T
    end = np.array([-2 * theta_minus, torso_end])
    return gait.invariant_curves(zd, theta_minus, interior, end)


def run(settings: Settings | None = None, processes: int | None = None) -> Seed003Results:
    """Evaluate the seed's f, optimise three costs, walk on the seed's cost's optimum."""
    s = settings or Settings()
    pinned, floating, relabel, zd = _setup()

    def builder() -> ZeroDynamicsGait:
        return ZeroDynamicsGait(pinned, floating, relabel, "stance_foot", "swing_foot",
                                degree=5, nodes=s.nodes, min_rate=s.min_rate)

    g0 = builder()
    f = SEED_F
    flat_alpha, flat_tp = _seed_curves(g0, zd, f, f[7] - np.pi)
    seed_flat = evaluate(zd, "seed f, torso α₅ = α₄", flat_alpha, flat_tp, f[0])

    def periodic_defect(a5: float) -> float:
        al, tp = _seed_curves(g0, zd, f, a5)
        st = zd.step(al, tp, f[0], samples=3)
        return st.fixed_point - 0.5 * f[1] ** 2

    grid = np.linspace(-0.5, 0.5, 21) + f[7] - np.pi
    defects = []
    for a5 in grid:
        try:
            defects.append(periodic_defect(a5))
        except PinlegError:  # curves on which the zero dynamics are singular
            defects.append(np.nan)
    vals = np.array(defects)
    brackets = [(a, b) for a, b, va, vb in zip(grid[:-1], grid[1:], vals[:-1], vals[1:],
                                               strict=True)
                if np.isfinite(va) and np.isfinite(vb) and va * vb < 0]
    roots = [x for x in (brentq(periodic_defect, a, b) for a, b in brackets)
             if abs(periodic_defect(x)) < 1e-8]  # a sign change across the map's pole is none
    seed_alpha5 = min(roots, key=lambda r: abs(r - (f[7] - np.pi))) if roots else float("nan")
    seed_periodic = None
    if roots:
        al, tp = _seed_curves(g0, zd, f, seed_alpha5)
        seed_periodic = evaluate(zd, "seed f, torso α₅ periodic", al, tp, f[0])

    # pinleg's optima, from the seed's initial guess
    optima, solver = {}, {}
    def design(nodes: int, power: int, per: bool) -> ZeroDynamicsGait:
        g = ZeroDynamicsGait(pinned, floating, relabel, "stance_foot", "swing_foot",
                             degree=5, nodes=nodes, min_rate=s.min_rate)
        lo, hi = SEED_GUESS["z"][0] - SEED_EPS[0], SEED_GUESS["z"][0] + SEED_EPS[0]
        g.problem.set_bounds(g.theta_minus, lo, min(hi, -1e-2))  # the seed's search box
        g.friction(s.mu)
        g.clearance(s.clearance, start=0.5)
        g.minimize_effort(power=power, per_step_length=per, smoothing=1e-2)
        return g

    for key, (power, per) in COSTS.items():
        # from the seed's initial guess on a coarse grid, then refined (a warm start)
        z = SEED_GUESS
        coarse = design(COARSE_NODES, power, per)
        interior = np.array([z["q2"], [x - np.pi for x in z["q3"]]]).T
        end = np.array([-2 * z["z"][0], z["q3"][-1] - np.pi])
        guess_alpha, guess_tp = coarse.invariant_curves(zd, z["z"][0], interior, end)
        coarse.set_guess(zd, guess_alpha, guess_tp, z["z"][0])
        sol = solve(coarse.problem)
        g = coarse
        if s.nodes != COARSE_NODES:
            g = design(s.nodes, power, per)
            g.set_guess_from(coarse, sol.values)
            wall = sol.wall_time
            sol = solve(g.problem)
            sol = dataclasses.replace(sol, wall_time=sol.wall_time + wall)
        solver[key] = (sol.iterations, sol.wall_time, sol.violation)
        res = g.gait(sol.values)
        optima[key] = evaluate(zd, key, res["alpha"], res["theta_plus"], res["theta_minus"])

    # closed-loop walking on the seed cost's optimum, from a perturbed start
    main = optima[next(iter(COSTS))]
    modes = walking_modes(zd, main.alpha, main.theta_plus, main.theta_minus, *s.gains)
    q, d1, _ = zd.surface(main.alpha, main.theta_plus, main.theta_minus, 0.0)
    delta = zd.impact_ratio(main.alpha, main.theta_plus, main.theta_minus)[0]
    qf, vf = zd.floating_state(q, d1 * delta * main.rate_minus * (1 + s.perturbation))
    sim = simulate_hybrid(floating, modes, "single", qf, vf,
                          (s.steps + 0.5) * 1.3 * main.duration, s.dt)
    rates = np.array([e.v_minus[zd.cols[zd.i_theta]] for e in sim.events])
    return Seed003Results(s, seed_periodic, seed_flat, seed_alpha5, optima, solver,
                          np.abs(rates - main.rate_minus), sim.q[::5], 5 * s.dt)


def _fmt(g: Gait | None) -> str:
    if g is None:
        return "none"
    if not np.isfinite(g.rate_minus):
        return f"no orbit (restricted map slope {g.eigenvalue:.3f})"
    return (f"θ̇⁻* = {g.rate_minus:.4f} rad/s, slope {g.eigenvalue:.3f}, step {g.step_length:.3f} m"
            f" in {g.duration:.3f} s, ∫‖u‖dt = {g.costs['seed: ∫‖u‖dt']:.3f} N·m·s, "
            f"|u| ≤ {g.max_torque:.1f} N·m, min F_z {g.min_normal:.1f} N, max |F_x/F_z| "
            f"{g.max_friction:.3f}")


def findings(r: Seed003Results) -> list[Finding]:
    """The findings table, each row decided by a stated criterion."""
    s = r.settings
    rows = []
    sp = r.seed_periodic
    feasible = (sp is not None and np.isfinite(sp.rate_minus) and sp.min_normal > 0
                and sp.max_friction <= s.mu)
    rows.append(Finding(
        "The manually tuned f = [−0.2371, −2.5081, …] is a periodic walking gait.",
        f"Torso α₅ = α₄: {_fmt(r.seed_flat)}. The torso α₅ the seed does not state, chosen "
        f"to make q̇1⁻ = −2.5081 the fixed point: "
        + (f"α₅ = {r.seed_alpha5 + np.pi:.4f} (q3 units): {_fmt(sp)}." if sp else "none exists."),
        "agree" if feasible else ("partly" if sp is not None else "disagree"),
        "Criterion: some torso α₅ makes the seed's q̇1⁻ the restricted map's fixed point with "
        "F_z > 0 and |F_x/F_z| ≤ μ. "
        + ("It exists: the seed's f is periodic once its missing coefficient is chosen."
           if feasible else "It fails: " + ("no value of the missing coefficient makes it "
                                            "periodic." if sp is None else
                                            "the orbit exists but breaks the ground limits.")),
    ))
    edge = SEED_GUESS["z"][1] - SEED_EPS[1]
    rows.append(Finding(
        "f comes from an optimisation within the search box z⁻ ± (15°, 75°/s).",
        f"The tuned q̇1⁻ = {SEED_F[1]} lies {abs(SEED_F[1] - edge):.4f} rad/s from the box's "
        f"edge z₂ − ε_v = {edge:.4f}.",
        "partly" if abs(SEED_F[1] - edge) < 0.01 else "agree",
        "Criterion: an optimiser's answer strictly inside its box (≥ 0.01 rad/s from an edge) "
        "is an interior optimum; on the edge the bound, not the cost, decided q̇1⁻.",
    ))
    key = next(iter(COSTS))
    best = r.optima[key]
    ref = sp or r.seed_flat
    better = np.isfinite(best.costs[key]) and (not np.isfinite(ref.costs[key])
                                               or best.costs[key] <= ref.costs[key])
    rows.append(Finding(
        "Optimisation in the zero dynamics gives a feasible, periodic, efficient gait.",
        f"pinleg's optimum of ∫‖u‖dt (μ = {s.mu}, |θ̇| ≥ {s.min_rate} rad/s, clearance "
        f"{s.clearance} m ahead): {_fmt(best)}; IPOPT {r.solver[key][0]} iterations, "
        f"{r.solver[key][1]:.1f} s, violation {r.solver[key][2]:.1e}.",
        "agree" if better and best.min_normal > 0 else "disagree",
        "Criterion: the optimum's orbit exists (ζ > 0 over the step), F_z > 0, and its cost is "
        "no higher than the seed's f's. Its restricted map's slope "
        f"{best.eigenvalue:.3f} {'<' if best.eigenvalue < 1 else '≥'} 1: "
        f"{'stable' if 0 <= best.eigenvalue < 1 else 'unstable'}.",
    ))
    d = r.walk_distance
    ratio = float(np.median(d[1:] / d[:-1])) if len(d) > 1 else float("nan")
    ok = ratio < 1 and abs(ratio - best.eigenvalue) <= 0.03
    tenth = np.log(0.1) / np.log(best.eigenvalue) if 0 < best.eigenvalue < 1 else np.inf
    rows.append(Finding(
        "Feedback linearisation attracts the biped to the zero-dynamics manifold and walks.",
        f"{len(d)} steps from a start {100 * s.perturbation:.0f} % fast: |θ̇⁻ − θ̇*| from "
        f"{d[0]:.3e} to {d[-1]:.3e} rad/s, median ratio per step {ratio:.3f} (restricted map "
        f"slope {best.eigenvalue:.3f}: a tenth of the error takes {tenth:.0f} steps).",
        "agree" if ok else "disagree",
        "Criterion: the walk converges to the orbit, its error shrinking each step by the "
        "restricted Poincaré map's slope (within 0.03, below 1): the outputs are back on the "
        "manifold after each impact and the zero dynamics set the pace.",
    ))
    names = list(r.optima)
    spread = max(abs(r.optima[a].rate_minus - r.optima[b].rate_minus) for a in names
                 for b in names)
    cross = "; ".join(
        f"{a}: " + ", ".join(f"{c} {r.optima[a].costs[c]:.3g}" for c in names) for a in names)
    own_best = all(r.optima[c].costs[c] <= min(r.optima[a].costs[c] for a in names) * 1.001
                   for c in names)
    rows.append(Finding(
        "Different cost functions give different limit cycles.",
        f"Largest difference of θ̇⁻* between the optima {spread:.3f} rad/s; each optimum "
        f"under each cost: {cross}.",
        "agree" if spread > 0.05 and own_best else ("partly" if spread > 0.05 else "disagree"),
        "Criterion: the optima's pre-impact rates differ by more than 0.05 rad/s, and each "
        "optimum is the cheapest gait under its own cost (a check that each solve found its "
        "own optimum).",
    ))
    return rows


def write(r: Seed003Results, out: Path) -> list[Path]:
    """Figures (phase portrait, joint angles and torques, walk), data and findings."""
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    fig, ax = plt.subplots(figsize=(6, 4))
    for g in [*r.optima.values(), r.seed_periodic]:
        if g is not None and len(g.theta_dot):
            ax.plot(g.theta, g.theta_dot, label=g.name)
    ax.set_xlabel("q1 (stance) [rad]")
    ax.set_ylabel("q̇1 [rad/s]")
    ax.legend(fontsize=7)
    ax.set_title("Zero-dynamics orbits (one step each)")
    save_figure(fig, out / "phase_portrait.png", files)
    main = r.optima[next(iter(COSTS))]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.5))
    axes[0].plot(main.t, main.q)
    axes[0].set_xlabel("t [s]")
    axes[0].set_ylabel("q [rad]")
    axes[0].legend(["stance", "swing_hip", "torso_hip"], fontsize=7)
    axes[1].plot(main.t, main.u)
    axes[1].set_xlabel("t [s]")
    axes[1].set_ylabel("u [N·m]")
    axes[1].legend(["swing_hip", "torso_hip"], fontsize=7)
    save_figure(fig, out / "gait.png", files)
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.semilogy(np.arange(1, len(r.walk_distance) + 1), r.walk_distance, "o-")
    ax.set_xlabel("step")
    ax.set_ylabel("|θ̇⁻ − θ̇*| [rad/s]")
    save_figure(fig, out / "walk_convergence.png", files)
    arrays = {"walk_distance": r.walk_distance, "walk_q": r.walk_q}
    for k, g in enumerate(r.optima.values()):
        arrays[f"optimum{k}_alpha"] = g.alpha
        arrays[f"optimum{k}_theta_dot"] = g.theta_dot
    return save_results(out, "seed003", arrays, findings(r), files)


def animation(r: Seed003Results) -> Animation:
    """The perturbed walk of the floating biped."""
    return Animation("three_link_biped_floating", r.walk_q, r.walk_dt)


STUDY = Study("seed003", "003", "three_link_biped", *describe(__doc__), settings=Settings,
              run=run, write=write, findings=findings, animation=animation)
