"""Seed 003: gait design on the three-link biped's hybrid zero dynamics, and walking on it.

The seed designs a walking gait by optimizing Bezier virtual constraints in the zero dynamics'
two-dimensional state space, then walks with feedback linearization. pinleg does the same from
the biped's xacro: the zero dynamics and the restricted Poincaré map come from Pinocchio
(control.ZeroDynamics, closed form), the gait from IPOPT on a collocation of the zero dynamics
with exact derivatives (optimize.hzd), the walk from the floating biped's hybrid simulation
under the linearizing controller.

Coordinates: the seed's q1 is pinleg's stance (both give the hip at r(sin(−q1), cos(−q1))),
q2 is swing_hip (Eq. 6), and q3 = torso_hip + π, reading the seed's torso position (Eq. 2,
whose r + l factor is taken as a misprint of the hip plus l along the torso).

The paper's problem first. Its f lists q1⁻, q̇1⁻ and "the 3rd to 5th Bezier coefficients" per
joint; its guess for q2 ends at −2 q1⁻, the touchdown value, so the 5th coefficient is the
last: degree M = 4, the first two coefficients from impact invariance. Its fmincon box bounds
all eight parameters (z⁻ ± ε for q1⁻ and q̇1⁻, the guess α ± ε for the coefficients, ε = 15°,
ε_v = 75°/s), and its cost "J = J + ‖u‖" summed over its integrator's points is taken as
∫‖u‖ dt. pinleg solves that problem, evaluates the manual f under the same reading, and then
each of its own relaxations of it as a named variant (no box, a rate bound, a clearance, degree
5, a friction cone); the cost comparison and the walks use pinleg's formulation, all five at
once. Under degree 5 the torso's last coefficient is not stated anywhere: that variant reads the
manual f with the value that makes its q̇1⁻ periodic, if one exists, and with α₅ = α₄.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from scipy.optimize import brentq

from pinleg._parallel import progress_bar
from pinleg.control.zero_dynamics import ZeroDynamics, walking_modes
from pinleg.dynamics import (
    forward_dynamics,
    impact,
    periodic_orbit,
    relabel_matrix,
    return_map,
    simulate_hybrid,
)
from pinleg.exceptions import PinlegError
from pinleg.kinematics import foot_position, foot_velocity
from pinleg.model import load
from pinleg.model.mechanism import Mechanism
from pinleg.model.registry import bundled
from pinleg.optimize import terms
from pinleg.optimize.collocation import ImpactJoin, Phase, Transcription
from pinleg.optimize.hzd import ZeroDynamicsGait
from pinleg.optimize.nlp import CLOSE_GUESS_OPTIONS, Solution, solve
from pinleg.optimize.outputs import VirtualConstraints
from pinleg.studies.base import Animation, Study, describe
from pinleg.studies.findings import Check, Finding, save_figure, save_results, within

#: The seed's initial guess: z⁻ = (q1⁻, q̇1⁻) and α₃..₅ of q2 and of q3.
SEED_GUESS = {"z": (-0.2618, -1.2), "q2": (0.2, 0.40, 0.5236), "q3": (2.3, 2.50, 2.618)}
#: The seed's manually tuned decision vector f = [q1⁻, q̇1⁻, α₃..₅(q2), α₃..₅(q3)].
SEED_F = (-0.2371, -2.5081, 0.0204, 0.2206, 0.3940, 2.5591, 2.4610, 2.3839)
#: The seed's search box half-widths (its "epsilon for angle" and "for velocity").
SEED_EPS = (15 * np.pi / 180, 75 * np.pi / 180)
#: The search box of q1⁻ (the seed's z₁ ± ε, kept below 0).
SEARCH_BOX = (SEED_GUESS["z"][0] - SEED_EPS[0], min(SEED_GUESS["z"][0] + SEED_EPS[0], -1e-2))
#: Intervals of the coarse solve that warm-starts each design.
COARSE_NODES = 12
#: IPOPT's Hessian in every solve: L-BFGS first, the exact Hessian only where L-BFGS does
#: not converge (:func:`pinleg.optimize.solve`'s ``"auto"``). Measured against the exact
#: Hessian alone: the same optimum of every cost (to 1e-6), the paper's problem in 0.9 s
#: instead of 10 s (its 12-interval solve 32 iterations instead of 134), the full-order
#: collocation in 1.4 s instead of 60 s; the exact Hessian's differences of the
#: zero-dynamics rows cost far more per iteration than L-BFGS saves in iterations.
HESSIAN = "auto"
#: Outputs on the manifold after the first impact [rad] (the start is ``Settings.offset`` off).
OUTPUT_TOL = 1e-3
#: Agreement of the full-order and zero-dynamics optima: the transcriptions' costs (relative),
#: curves [rad].
FULL_ORDER_TOL = (0.05, 0.02)


#: The smallest rate ``|θ̇|`` of the paper's problem [rad/s], since the zero dynamics' time
#: ``∫dθ/θ̇`` needs ``θ̇`` away from 0 (the paper states no bound; the report says whether it
#: is active).
PAPER_MIN_RATE = 0.05
#: A bound is active when the optimum is this close to it (absolute, in its units).
ACTIVE_TOL = 1e-6
#: The manual f is periodic under the paper's reading when the restricted map's fixed point is
#: within this fraction of its q̇1⁻ (two integrators of one model differ by far less)...
PERIODIC_TOL = 0.01
#: ... and its swing foot is on the ground at the impact, within this height [m].
TOUCHDOWN_TOL = 1e-3


@dataclass(frozen=True)
class Formulation:
    """A zero-dynamics design problem: the paper's, or one of pinleg's variants of it.

    Attributes:
        name: How the findings name it.
        degree: Bezier degree ``M``.
        box: The paper's box on all eight parameters (else q1⁻'s alone, kept below 0).
        min_rate: ``|θ̇| ≥ min_rate`` at every node [rad/s].
        clearance: The swing foot's height once ahead of the stance foot [m] (None: free).
        mu: The stance foot's friction cone (None: none).
        why: Why pinleg adds it (empty for the paper's problem).
    """

    name: str
    degree: int = 4
    box: bool = True
    min_rate: float = PAPER_MIN_RATE
    clearance: float | None = None
    mu: float | None = None
    why: str = ""


#: The paper's problem (degree 4, its box on all eight parameters, ∫‖u‖ dt, nothing else).
PAPER = Formulation("the paper's problem")


def variants(s: Settings) -> tuple[Formulation, ...]:
    """The relaxations pinleg adds to the paper's problem, one change each."""
    return (
        Formulation(
            "no box",
            box=False,
            why="the box is the paper's search window around its guess, not a property of "
            "walking; without it the optimum shows what the cost itself prefers (q1⁻ is "
            f"still kept in [{SEARCH_BOX[0]:.4f}, {SEARCH_BOX[1]:.2f}] rad: a step forward, "
            "the impact defined)",
        ),
        Formulation(
            f"|θ̇| ≥ {s.min_rate} rad/s",
            min_rate=s.min_rate,
            why="a walk, not a crawl: added to the paper's problem, box kept, the bound "
            "tells whether its optimum walks that fast; pinleg's formulation, without the "
            "box, presses on it (the cost there drives the walk toward standstill)",
        ),
        Formulation(
            f"clearance {100 * s.clearance:.0f} cm",
            clearance=s.clearance,
            why="a swing foot that lifts: the paper's problem lets it skim or pass through the "
            "ground once ahead of the stance foot",
        ),
        Formulation(
            "degree 5",
            degree=5,
            why="a sixth coefficient per joint (the reading pinleg used before): more freedom "
            "between the impact's two coefficients and the end",
        ),
        Formulation(
            f"friction μ = {s.mu}",
            mu=s.mu,
            why="a foot that does not slip: the paper's model holds the stance foot with any force",
        ),
    )


def pinleg_formulation(s: Settings) -> Formulation:
    """The formulation pinleg walks on: every variant at once (costs compared, walks)."""
    return Formulation(
        "pinleg's formulation",
        degree=5,
        box=False,
        min_rate=s.min_rate,
        clearance=s.clearance,
        mu=s.mu,
        why="all five relaxations at once",
    )


class CostSpec(NamedTuple):
    """A cost of the study.

    ``∫‖u‖^power dt`` (per step length if ``per_length``), or with ``power`` None the cost
    of transport (positive actuator work per ``m g L``).
    """

    power: int | None
    per_length: bool


#: The costs compared.
COSTS = {
    "seed: ∫‖u‖dt": CostSpec(1, False),
    "∫‖u‖²dt / L": CostSpec(2, True),
    "∫‖u‖dt / L": CostSpec(1, True),
    "CoT": CostSpec(None, True),
}
#: Weight of the ∫‖u‖² dt that keeps the torques determined where the cost of transport does
#: not see them (arcs of negative power) [1/(N² m² s)].
COT_REGULARISATION = 1e-6
#: The cost whose design is repeated by full-order collocation: a smooth one. ∫‖u‖ dt
#: concentrates torque in short bursts that the two transcriptions' nodes (uniform in s,
#: uniform in t) resolve differently, so its two optima differ by more than either's error.
FULL_ORDER_COST = "∫‖u‖²dt / L"


@dataclass(frozen=True)
class Settings:
    """Study parameters."""

    nodes: int = 40
    mu: float = 0.7  # friction coefficient of the stance foot (pinleg's choice)
    min_rate: float = 0.5  # |θ̇| at every node [rad/s]: a walk, not a crawl
    clearance: float = 0.02  # swing foot height once ahead of the stance foot [m]
    #: the kneeless legs cross at mid-step with the swing foot at the ground: allow it
    #: through the ground before s = 0.5 (compass-gait convention), and measure the price of not
    scuff: bool = True
    steps: int = 20
    perturbation: float = 0.2  # relative error of the first post-impact rate
    offset: float = 0.05  # the actuated joints' start off the curves [rad]: off the manifold
    gains: tuple[float, float] = (400.0, 40.0)
    #: ε of the smoothed ‖u‖ = √(‖u‖² + ε²) − ε [N·m]: ∫‖u‖ dt is a group-sparsity cost
    #: whose optima rest the actuators (u = 0) on arcs, at the norm's kink; with ε = 0.01
    #: IPOPT cycles there. The exact orbits' costs use the true norm.
    smoothing: float = 0.1
    saturation: float = 1.2  # torque limit of the saturated walk / the orbit's peak torque
    dt: float = 2e-3

    @classmethod
    def quick(cls) -> Settings:
        """Coarse: 20 nodes, 6 steps."""
        return cls(nodes=20, steps=6)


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
    min_height: float  # lowest swing foot inside the step, 201 samples of the orbit [m]
    ahead_height: float  # lowest swing foot with it and the hip ahead of the stance foot [m]
    impulse_normal: float  # the ground's impulse on the landing foot, vertical [N·s]
    trailing_lift: float  # the trailing foot's vertical speed just after the impact [m/s]
    s: np.ndarray
    theta: np.ndarray
    theta_dot: np.ndarray
    q: np.ndarray
    u: np.ndarray
    t: np.ndarray


@dataclass(frozen=True)
class FullOrder:
    """The seed cost's design by full-order collocation, and the zero-dynamics one's."""

    gait: Gait  # its curves' exact zero-dynamics orbit
    objective: float  # the transcription's cost
    zd_objective: float  # the zero-dynamics transcription's cost
    iterations: int
    wall_time: float
    violation: float


@dataclass(frozen=True)
class Walk:
    """A closed-loop walk of the floating biped."""

    distance: np.ndarray  # |θ̇⁻ − θ̇*| at each impact [rad/s]
    t: np.ndarray  # sample times [s]
    q: np.ndarray  # floating coordinates per sample (base x, z [m]; angles [rad])
    v: np.ndarray  # their rates [m/s, rad/s]
    tau: np.ndarray  # actuator torques per sample [N·m]
    friction_ratio: np.ndarray  # F_x / F_z at the stance foot
    saturated: float  # fraction of torque samples at the limit
    dt: float  # of the samples [s]
    output_error: np.ndarray  # largest |y| = |q_act − Φ_act(s)| per sample [rad]
    first_impact: float  # the time of the first impact [s]


@dataclass(frozen=True)
class Seed003Results:
    """Everything the study measured."""

    settings: Settings
    seed_manual: Gait  # the manual f under the paper's reading (degree 4)
    seed_touchdown: float  # its swing foot's height where the step ends [m]
    paper: Design  # the paper's problem's optimum
    variants: dict[str, Design]  # pinleg's relaxations of it, one change each
    seed_periodic: Gait | None  # degree 5: the seed's f, torso α₅ making its q̇1⁻ periodic
    seed_flat: Gait  # degree 5: the seed's f, torso α₅ = α₄
    seed_alpha5: float  # the periodic value (nan if none)
    optima: dict[str, Gait]
    # per cost, each IPOPT solve on the way to its optimum: (what, iterations, wall time
    # [s], violation), the smooth start (shared by every cost) first
    solver: dict[str, tuple[tuple[str, int, float, float], ...]]
    other_clearance: Gait  # the seed cost's optimum with the other scuff setting
    full_order: FullOrder
    walk: Walk  # from a perturbed start
    saturated: Walk  # the same, torques clipped
    torque_limit: float  # of the saturated walk [N·m]
    eigenvalues: np.ndarray  # of the full-order return map, largest first
    # the other clearance's solve: (what, iterations, wall time [s], violation)
    other_solve: tuple[str, int, float, float] = ("", 0, float("nan"), float("nan"))


def _relabel(mech) -> np.ndarray:
    """The legs' swap at an impact, on ``mech``'s coordinates (the robot file's relabel)."""
    spec = bundled("three_link_biped").relabel
    return relabel_matrix(mech, spec["joints"], spec["matrix"])


def _setup():
    pinned, floating = load("three_link_biped"), load("three_link_biped_floating")
    relabel = _relabel(pinned)
    zd = ZeroDynamics(pinned, floating, relabel, "swing_foot", "stance_foot")
    return pinned, floating, relabel, zd


def _no_orbit(name: str, alpha, theta_plus, theta_minus, rate: float, step) -> Gait:
    """A gait whose curves have no orbit (no fixed point, or a rate vanishing in the step).

    Its step's map, and NaN for everything the orbit would give.
    """
    nan, empty = float("nan"), np.zeros(0)
    return Gait(
        name=name,
        alpha=alpha,
        theta_plus=theta_plus,
        theta_minus=theta_minus,
        rate_minus=rate,
        eigenvalue=step.eigenvalue,
        costs=dict.fromkeys(COSTS, nan),
        step_length=nan,
        duration=nan,
        min_normal=nan,
        max_friction=nan,
        max_torque=nan,
        min_height=nan,
        ahead_height=nan,
        impulse_normal=nan,
        trailing_lift=nan,
        s=step.s,
        theta=step.theta,
        theta_dot=empty,
        q=empty,
        u=empty,
        t=empty,
    )


def evaluate(
    zd: ZeroDynamics, name: str, alpha, theta_plus, theta_minus, samples: int = 201
) -> Gait:
    """The exact orbit of curves (the restricted map's fixed point) and its costs."""
    step = zd.step(alpha, theta_plus, theta_minus, samples=samples)
    zeta_minus = step.fixed_point
    rate = -np.sqrt(2 * zeta_minus) if zeta_minus > 0 else float("nan")
    orbit = (
        zd.step(alpha, theta_plus, theta_minus, step.delta**2 * zeta_minus, samples)
        if zeta_minus > 0
        else step
    )
    zeta = orbit.zeta
    if not (zeta_minus > 0 and np.all(zeta > 0)):
        return _no_orbit(name, alpha, theta_plus, theta_minus, rate, step)
    rates = -np.sqrt(2 * zeta)
    model = zd.pinned.model
    data = model.createData()
    qs, us, vs, forces = [], [], [], []
    mass = sum(i.mass for i in model.inertias)
    for s, w in zip(orbit.s, rates, strict=True):
        q, d1, d2 = zd.surface(alpha, theta_plus, theta_minus, s)
        k1, k2 = zd.kappa(alpha, theta_plus, theta_minus, s)
        wd = k1 * w**2 + k2
        v, a = d1 * w, d1 * wd + d2 * w**2
        pin.centerOfMass(model, data, q, v, a)
        forces.append(mass * (data.acom[0] - model.gravity.linear))
        qs.append(q)
        vs.append(v)
        us.append(zd.torques(alpha, theta_plus, theta_minus, s, w))
    q, u, f = np.array(qs), np.array(us), np.array(forces)
    positive = np.maximum(u * np.array(vs)[:, zd.act], 0.0).sum(axis=1)
    dtheta = np.diff(orbit.theta)
    t = np.concatenate([[0.0], np.cumsum(0.5 * dtheta * (1 / rates[:-1] + 1 / rates[1:]))])
    length = abs(foot_position(zd.pinned, q[-1], zd.swing_foot)[0])
    feet = np.array([foot_position(zd.pinned, x, zd.swing_foot) for x in q])
    height = float(feet[1:-1, 2].min())
    ahead_height = _ahead_height(zd, q, feet)
    impulse_normal, trailing_lift = _impact_checks(zd, alpha, theta_plus, theta_minus, rates[-1])
    norm = np.linalg.norm(u, axis=1)
    costs = {}
    for key, spec in COSTS.items():
        if spec.power is None:
            costs[key] = float(np.trapezoid(positive, t)) / (
                mass * np.linalg.norm(model.gravity.linear) * length
            )
            continue
        val = float(np.trapezoid(norm**spec.power, t))
        costs[key] = val / length if spec.per_length else val
    return Gait(
        name=name,
        alpha=alpha,
        theta_plus=theta_plus,
        theta_minus=theta_minus,
        rate_minus=rate,
        eigenvalue=step.eigenvalue,
        costs=costs,
        step_length=length,
        duration=float(t[-1]),
        min_normal=float(f[:, 2].min()),
        max_friction=float(np.max(np.abs(f[:, 0]) / f[:, 2])),
        max_torque=float(np.abs(u).max()),
        min_height=height,
        ahead_height=ahead_height,
        impulse_normal=impulse_normal,
        trailing_lift=trailing_lift,
        s=orbit.s,
        theta=orbit.theta,
        theta_dot=rates,
        q=q,
        u=u,
        t=t,
    )


def _ahead_height(zd: ZeroDynamics, q: np.ndarray, feet: np.ndarray) -> float:
    """The lowest swing foot [m] where the hip and the swing foot are ahead of the stance foot.

    There, with legs of one length, a foot below the ground has swung past its landing pose
    (the stance leg's mirror image about the vertical through the hip): the real step would
    end there, early. Elsewhere the kneeless legs must pass through the ground (the
    compass-gait convention). NaN when the window is empty; the step's ends are left out.
    """
    model = zd.pinned.model
    data = model.createData()
    hip = model.getJointId("swing_hip")
    hips = []
    for x in q[1:-1]:
        pin.forwardKinematics(model, data, x)
        hips.append(data.oMi[hip].translation[0])
    ahead = np.sign(feet[-1, 0])  # the direction of the step
    inner = feet[1:-1]
    window = (ahead * np.array(hips) > 0) & (ahead * inner[:, 0] > 0)
    return float(inner[window, 2].min()) if window.any() else float("nan")


def _impact_checks(
    zd: ZeroDynamics, alpha, theta_plus: float, theta_minus: float, rate_minus: float
) -> tuple[float, float]:
    """The landing's vertical impulse [N·s] and the trailing foot's vertical speed after [m/s].

    A valid impact pushes the landing foot up (impulse > 0) and lets the old stance foot
    leave the ground (speed ≥ 0).
    """
    q, d1, _ = zd.surface(alpha, theta_plus, theta_minus, 1.0)
    qf, vf = zd.floating_state(q, d1 * rate_minus)
    res = impact(zd.floating, qf, vf, contacts=[zd.swing_foot], actuators="free")
    impulse = float(np.asarray(res.contact_impulses).reshape(-1, 3)[0][2])
    lift = float(foot_velocity(zd.floating, qf, res.v_plus, foot=zd.stance_foot)[2])
    return impulse, lift


def _seed_curves(gait: ZeroDynamicsGait, zd: ZeroDynamics, f, torso_end: float):
    theta_minus = f[0]
    interior = np.array([f[2:5], [x - np.pi for x in f[5:8]]]).T
    end = np.array([-2 * theta_minus, torso_end])
    return gait.invariant_curves(zd, theta_minus, interior, end)


class _Models(NamedTuple):
    """The biped's models (pinned, floating), the legs' swap at an impact, its zero dynamics."""

    pinned: Mechanism
    floating: Mechanism
    relabel: np.ndarray
    zd: ZeroDynamics


def _periodic_defect(a5: float, g0: ZeroDynamicsGait, zd: ZeroDynamics) -> float:
    """How far the seed's f, with torso end ``a5``, is from making q̇1⁻ periodic."""
    f = SEED_F
    al, tp = _seed_curves(g0, zd, f, a5)
    st = zd.step(al, tp, f[0], samples=3)
    return st.fixed_point - 0.5 * f[1] ** 2


def _seed_gaits(m: _Models, s: Settings) -> tuple[Gait, Gait | None, float]:
    """The seed's f: with the flat torso end, with the periodic one (if any), that end."""
    g0 = ZeroDynamicsGait(
        m.pinned,
        m.floating,
        m.relabel,
        "stance_foot",
        "swing_foot",
        degree=5,
        nodes=s.nodes,
        min_rate=s.min_rate,
    )
    zd, f = m.zd, SEED_F
    flat_alpha, flat_tp = _seed_curves(g0, zd, f, f[7] - np.pi)
    seed_flat = evaluate(zd, "seed f, torso α₅ = α₄", flat_alpha, flat_tp, f[0])
    grid = np.linspace(-0.5, 0.5, 21) + f[7] - np.pi
    defects = []
    for a5 in grid:
        try:
            defects.append(_periodic_defect(a5, g0, zd))
        except PinlegError:  # curves on which the zero dynamics are singular
            defects.append(np.nan)
    vals = np.array(defects)
    brackets = [
        (a, b)
        for a, b, va, vb in zip(grid[:-1], grid[1:], vals[:-1], vals[1:], strict=True)
        if np.isfinite(va) and np.isfinite(vb) and va * vb < 0
    ]
    roots = [
        x
        for x in (brentq(_periodic_defect, a, b, args=(g0, zd)) for a, b in brackets)
        if abs(_periodic_defect(x, g0, zd)) < 1e-8
    ]  # a sign change across the map's pole is none
    seed_alpha5 = min(roots, key=lambda r: abs(r - (f[7] - np.pi))) if roots else float("nan")
    seed_periodic = None
    if roots:
        al, tp = _seed_curves(g0, zd, f, seed_alpha5)
        seed_periodic = evaluate(zd, "seed f, torso α₅ periodic", al, tp, f[0])
    return seed_flat, seed_periodic, seed_alpha5


def _design(
    m: _Models, s: Settings, nodes: int, cost: CostSpec, scuff: bool, form: Formulation
) -> ZeroDynamicsGait:
    """The transcription of ``cost`` under ``form`` on ``nodes`` intervals."""
    g = ZeroDynamicsGait(
        m.pinned,
        m.floating,
        m.relabel,
        "stance_foot",
        "swing_foot",
        degree=form.degree,
        nodes=nodes,
        min_rate=form.min_rate,
    )
    g.problem.options["hessian_approximation"] = HESSIAN
    if form.box:
        for var, (lo, hi) in _box(g, form.min_rate).items():
            g.problem.set_bounds(var, lo, hi)
    else:
        g.problem.set_bounds(g.theta_minus, *SEARCH_BOX)
    if form.mu is not None:
        g.friction(form.mu)
    if form.clearance is not None:
        g.clearance(form.clearance, start=0.5, scuff=scuff)
    if cost.power is None:
        g.minimize_cost_of_transport()
        g.minimize_effort(power=2, weight=COT_REGULARISATION)
    else:
        g.minimize_effort(power=cost.power, per_step_length=cost.per_length, smoothing=s.smoothing)
    return g


def _box(g: ZeroDynamicsGait, min_rate: float) -> dict:
    """The paper's box on ``g``'s variables: q1⁻ and q̇1⁻ (both kept negative), α₂ … α_M."""
    z, (eps, eps_v) = SEED_GUESS, SEED_EPS
    model = g.pinned.model
    lo = np.tile(model.lowerPositionLimit[g.act], (g.m + 1, 1))
    hi = np.tile(model.upperPositionLimit[g.act], (g.m + 1, 1))
    guess = _guess_coefficients()  # the paper's 3rd to 5th coefficients (α₂ … α₄ from 0)
    lo[2:5], hi[2:5] = guess - eps, guess + eps
    rate_hi = min(z["z"][1] + eps_v, -min_rate)
    return {
        g.theta_minus.name: (z["z"][0] - eps, min(z["z"][0] + eps, -1e-2)),
        g.rate[-1].name: (z["z"][1] - eps_v, rate_hi),
        g.alpha.name: (lo, hi),
    }


def _guess_coefficients() -> np.ndarray:
    """The seed's guess α₃ … α₅ of q2 and q3, in pinleg's units: shape ``(3, 2)``."""
    z = SEED_GUESS
    return np.array([z["q2"], [x - np.pi for x in z["q3"]]]).T


def active_bounds(
    g: ZeroDynamicsGait, values: dict[str, np.ndarray], min_rate: float
) -> tuple[str, ...]:
    """The paper's eight parameters at a bound of its box, in the paper's names."""
    out = []
    names = ["q1⁻", "q̇1⁻"] + [
        f"α{k + 1}({j})" for k in range(2, 5) for j in ("q2", "q3")
    ]  # the paper counts coefficients from 1
    vals = [values[g.theta_minus.name], values[g.rate[-1].name]]
    vals.append(values[g.alpha.name][2:5])
    box = _box(g, min_rate)
    keys = [g.theta_minus.name, g.rate[-1].name, g.alpha.name]
    los = [np.asarray(box[k][0])[2:5] if k == g.alpha.name else box[k][0] for k in keys]
    his = [np.asarray(box[k][1])[2:5] if k == g.alpha.name else box[k][1] for k in keys]
    flat_v = np.concatenate([np.ravel(v) for v in vals])
    flat_lo = np.concatenate([np.ravel(v) for v in los])
    flat_hi = np.concatenate([np.ravel(v) for v in his])
    for name, v, lo, hi in zip(names, flat_v, flat_lo, flat_hi, strict=True):
        if v - lo <= ACTIVE_TOL:
            out.append(f"{name} at its lower bound {lo:.4f}")
        elif hi - v <= ACTIVE_TOL:
            out.append(f"{name} at its upper bound {hi:.4f}")
    return tuple(out)


def _smooth_start(m: _Models, s: Settings, form: Formulation) -> Solution:
    """∫‖u‖² dt on a coarse grid from the seed's initial guess: every design's start."""
    z = SEED_GUESS
    first = _design(m, s, COARSE_NODES, CostSpec(2, False), s.scuff, form)
    guess = _guess_coefficients()
    interior = guess[: first.m - 2]  # degree 4: α₃, α₄ (the paper's count); 5: α₃ … α₅
    end = np.array([-2 * z["z"][0], guess[-1, 1]])
    guess_alpha, guess_tp = first.invariant_curves(m.zd, z["z"][0], interior, end)
    first.set_guess(m.zd, guess_alpha, guess_tp, z["z"][0])
    return solve(first.problem)


def _optimize(
    m: _Models, s: Settings, start: Solution, cost: CostSpec, scuff: bool, form: Formulation
) -> tuple[ZeroDynamicsGait, Solution, tuple[tuple[str, int, float, float], ...]]:
    """A cost's optimum under ``form``: on the coarse grid from the smooth start, refined.

    Warm starts: ∫‖u‖ dt from the seed's guess directly cycles on the norm's kink where a
    torque changes sign. Returns the design, its last solve, and every solve's own
    ``(what, iterations, wall time [s], violation)``, the smooth start's first.
    """
    coarse = _design(m, s, COARSE_NODES, cost, scuff, form)
    coarse.problem.set_guesses(start.values)
    sol = solve(coarse.problem)
    solves = [_solve_log("smooth start", start), _solve_log(f"{COARSE_NODES} intervals", sol)]
    g = coarse
    if s.nodes != COARSE_NODES:
        g = _design(m, s, s.nodes, cost, scuff, form)
        g.set_guess_from(coarse, sol.values)
        sol = solve(g.problem)
        solves.append(_solve_log(f"{s.nodes} intervals", sol))
    return g, sol, tuple(solves)


class Design(NamedTuple):
    """A formulation's optimum of the paper's cost: its exact orbit and how it was found."""

    form: Formulation
    gait: Gait
    solves: tuple[tuple[str, int, float, float], ...]  # (what, iterations, wall [s], violation)
    active: tuple[str, ...]  # the paper's parameters at a bound of its box
    converged: bool  # IPOPT's status "solved" on the last solve
    objective: float  # the transcription's cost at the optimum


def _paper_designs(m: _Models, s: Settings) -> tuple[Design, dict[str, Design], Gait, float]:
    """The paper's problem, each variant of it, and the manual f under the paper's reading.

    A variant of the paper's degree starts from the paper's optimum (one change each); the
    degree-5 variant from the seed's guess, as the paper's problem does. Returns the paper's
    design, the variants by name, the manual f's gait and its swing foot's height at the
    impact [m].
    """
    key = next(iter(COSTS))
    cost = COSTS[key]
    g, sol, solves = _optimize(m, s, _smooth_start(m, s, PAPER), cost, s.scuff, PAPER)
    paper = _as_design(m, PAPER, g, sol, solves)
    out = {}
    for form in variants(s):
        if form.degree == PAPER.degree:
            gv = _design(m, s, s.nodes, cost, s.scuff, form)
            gv.problem.set_guesses(sol.values)
            sv = solve(gv.problem)
            out[form.name] = _as_design(m, form, gv, sv, (_solve_log("from the paper's", sv),))
        else:
            gv, sv, sl = _optimize(m, s, _smooth_start(m, s, form), cost, s.scuff, form)
            out[form.name] = _as_design(m, form, gv, sv, sl)
    manual, height = _manual_f(m, g)
    return paper, out, manual, height


def _as_design(
    m: _Models,
    form: Formulation,
    g: ZeroDynamicsGait,
    sol: Solution,
    solves: tuple[tuple[str, int, float, float], ...],
) -> Design:
    res = g.gait(sol.values)
    gait = evaluate(m.zd, form.name, res["alpha"], res["theta_plus"], res["theta_minus"])
    active = active_bounds(g, sol.values, form.min_rate) if form.box else ()
    return Design(form, gait, tuple(solves), active, sol.status == 0, sol.objective)


def _manual_f(m: _Models, g: ZeroDynamicsGait) -> tuple[Gait, float]:
    """The manual f read as the paper's problem states it (degree 4).

    Returns its gait and its swing foot's height where the step ends [m] (0: on the ground
    at the impact).
    """
    f = SEED_F
    interior = np.array([f[2:4], [f[5] - np.pi, f[6] - np.pi]]).T
    end = np.array([f[4], f[7] - np.pi])
    alpha, theta_plus = g.invariant_curves(m.zd, f[0], interior, end)
    gait = evaluate(m.zd, "manual f, degree 4", alpha, theta_plus, f[0])
    q, _, _ = m.zd.surface(alpha, theta_plus, f[0], 1.0)
    return gait, float(foot_position(m.zd.pinned, q, m.zd.swing_foot)[2])


def _solve_log(what: str, sol: Solution) -> tuple[str, int, float, float]:
    """One IPOPT solve as the findings report it.

    What (and how its steps were made), iterations, wall time, violation.
    """
    return f"{what} ({sol.method})", sol.iterations, sol.wall_time, sol.violation


def _other_clearance(
    m: _Models, s: Settings, key: str, values: dict[str, np.ndarray]
) -> tuple[Gait, tuple[str, int, float, float]]:
    """The cost ``key`` with the other scuff setting, warm-started from its optimum.

    Returns the gait and its solve (what, iterations, wall time [s], violation).
    """
    g = _design(m, s, s.nodes, COSTS[key], not s.scuff, pinleg_formulation(s))
    # the exact Hessian: from this start L-BFGS ends in a local optimum 3.2 times as
    # expensive (measured: 18.1 against 5.63 N·m·s)
    g.problem.options["hessian_approximation"] = "exact"
    g.problem.set_guesses(values)
    sol = solve(g.problem)
    res = g.gait(sol.values)
    gait = evaluate(
        m.zd, f"{key}, scuff {not s.scuff}", res["alpha"], res["theta_plus"], res["theta_minus"]
    )
    return gait, ("from this optimum", sol.iterations, sol.wall_time, sol.violation)


def _full_order(m: _Models, s: Settings, zsol: Solution, zres: dict[str, np.ndarray]) -> FullOrder:
    """The smooth cost's design again, by full-order collocation of the floating biped.

    ``zsol`` and ``zres`` are its zero-dynamics design's solution and gait (the guess).
    """
    floating, smooth = m.floating, FULL_ORDER_COST
    t = Transcription(
        floating,
        [Phase("step", ("stance_foot",), s.nodes, (0.1, 3.0))],
        cycle=ImpactJoin(("swing_foot",), relabel=_relabel(floating)),
        free=["base_x"],
        # measured: with the defects' closed-form Hessian (equal to these differences to
        # 1e-7) IPOPT took 668 iterations (274 s) to the same optimum as 106 (48 s) here;
        # L-BFGS first (HESSIAN) reaches it in 30 (1.4 s)
        hessian="differences",
    )
    t.problem.options["hessian_approximation"] = HESSIAN
    vc = VirtualConstraints(
        t, "step", "stance", ["swing_hip", "torso_hip"], degree=5, min_rate=s.min_rate
    )
    t.problem.set_bounds(vc.theta_minus, *SEARCH_BOX)
    vc.clearance("swing_foot", s.clearance, start=0.5, scuff=s.scuff)
    vc.lifts_off("cycle", "stance_foot")
    terms.friction_cone(t, s.mu)
    spec = COSTS[smooth]
    assert spec.power is not None
    terms.effort(t, power=spec.power, per_distance="base_x" if spec.per_length else None)
    vc.set_guess(m.zd, zres)
    # the zero-dynamics optimum is close: from IPOPT's default barrier the 40-interval solve
    # took 894 iterations (395 s) to the same optimum as 106 (26 s) from the guess itself
    fsol = solve(t.problem, options=CLOSE_GUESS_OPTIONS)
    full_order = evaluate(m.zd, "full-order collocation", *vc.curves(fsol.values))
    return FullOrder(
        full_order, fsol.objective, zsol.objective, fsol.iterations, fsol.wall_time, fsol.violation
    )


def run(settings: Settings | None = None, processes: int | None = None) -> Seed003Results:
    """Solve the paper's problem and its variants, then pinleg's formulation and walks.

    The seed's f is evaluated under both readings, each cost optimized in pinleg's
    formulation, and the biped walks on the seed cost's optimum.
    """
    s = settings or Settings()
    m = _Models(*_setup())
    zd = m.zd
    # progress (a terminal or a notebook): the paper's problem and its variants, each cost's
    # optimum, the other clearance, the full-order check, two walks and the return map
    bar = progress_bar(total=len(COSTS) + 6, desc="seed 003")
    bar.set_postfix_str("the paper's problem")
    paper, paper_variants, manual, touchdown = _paper_designs(m, s)
    bar.update()
    seed_flat, seed_periodic, seed_alpha5 = _seed_gaits(m, s)
    # pinleg's optima, from the seed's initial guess (through the smooth start)
    start = _smooth_start(m, s, pinleg_formulation(s))
    optima, solver, designs = {}, {}, {}
    for key, spec in COSTS.items():
        bar.set_postfix_str(key)
        g, sol, solver[key] = _optimize(m, s, start, spec, s.scuff, pinleg_formulation(s))
        bar.update()
        res = g.gait(sol.values)
        designs[key] = (g, sol, res)
        optima[key] = evaluate(zd, key, res["alpha"], res["theta_plus"], res["theta_minus"])
    # the seed cost with the other clearance, warm-started from its optimum: from the coarse
    # start it ends in a local optimum several times as expensive
    key = next(iter(COSTS))
    other, other_solve = _other_clearance(m, s, key, designs[key][1].values)
    bar.update()
    _, zsol, zres = designs[FULL_ORDER_COST]
    full = _full_order(m, s, zsol, zres)
    bar.update()

    # closed-loop walking on the seed cost's optimum: perturbed, saturated, its return map
    main = optima[key]
    peak = s.saturation * main.max_torque
    free_walk = _walk(zd, main, s, None)
    bar.update()
    saturated = _walk(zd, main, s, peak)
    bar.update()
    eig = _return_map_eigenvalues(zd, main, s)
    bar.update()
    bar.close()
    return Seed003Results(
        s,
        manual,
        touchdown,
        paper,
        paper_variants,
        seed_periodic,
        seed_flat,
        seed_alpha5,
        optima,
        solver,
        other,
        full,
        free_walk,
        saturated,
        peak,
        eig,
        other_solve,
    )


def _post_impact(zd: ZeroDynamics, g: Gait, factor: float = 1.0):
    """The orbit's post-impact floating state, its ``θ̇⁺`` scaled by ``factor``."""
    q, d1, _ = zd.surface(g.alpha, g.theta_plus, g.theta_minus, 0.0)
    delta = zd.impact_ratio(g.alpha, g.theta_plus, g.theta_minus)[0]
    return q, d1 * delta * g.rate_minus * factor


def _walk(zd: ZeroDynamics, g: Gait, s: Settings, max_torque: float | None) -> Walk:
    """The floating biped walking ``s.steps`` steps under feedback linearization.

    It starts at the orbit's post-impact state with ``θ̇⁺`` off by ``s.perturbation`` and the
    actuated joints ``s.offset`` off the curves: off the zero-dynamics manifold.
    """
    modes = walking_modes(
        zd,
        g.alpha,
        theta_plus=g.theta_plus,
        theta_minus=g.theta_minus,
        kp=s.gains[0],
        kd=s.gains[1],
        max_torque=max_torque,
    )
    q0, v0 = _post_impact(zd, g, 1 + s.perturbation)
    q0 = q0.copy()
    q0[zd.act] += s.offset
    qf, vf = zd.floating_state(q0, v0)
    sim = simulate_hybrid(
        zd.floating, modes, "single", qf, vf, duration=(s.steps + 0.5) * 1.3 * g.duration, dt=s.dt
    )
    rates = np.array([e.v_minus[zd.cols[zd.i_theta]] for e in sim.events])
    keep = np.arange(0, len(sim.t), 5)
    ratio = []
    for k in keep:
        fd = forward_dynamics(
            zd.floating,
            sim.q[k],
            sim.v[k],
            sim.tau_act[k],
            contacts=[zd.stance_foot],
            check_loops=False,
        )
        f = fd.contact_forces[0]
        ratio.append(f[0] / f[2])
    limit = np.inf if max_torque is None else max_torque
    return Walk(
        np.abs(rates - g.rate_minus),
        sim.t[keep],
        sim.q[keep],
        sim.v[keep],
        sim.tau_act[keep],
        np.array(ratio),
        float(np.mean(np.abs(sim.tau_act) >= limit * (1 - 1e-9))),
        5 * s.dt,
        np.array([_output_error(zd, g, sim.q[k]) for k in keep]),
        float(sim.events[0].t) if sim.events else float("nan"),
    )


def _output_error(zd: ZeroDynamics, g: Gait, qf: np.ndarray) -> float:
    """The largest ``|y| = |q_act − Φ_act(s)|`` of a floating state, ``s`` from its ``θ``."""
    q = qf[zd.cols]
    s = float(np.clip((q[zd.i_theta] - g.theta_plus) / (g.theta_minus - g.theta_plus), 0, 1))
    surf, _, _ = zd.surface(g.alpha, g.theta_plus, g.theta_minus, s)
    return float(np.abs(q[zd.act] - surf[zd.act]).max())


def _return_map_eigenvalues(zd: ZeroDynamics, g: Gait, s: Settings) -> np.ndarray:
    """Eigenvalues of the closed-loop walk's full-order return map at the orbit.

    The section's coordinates are the post-impact joint angles and rates; the Jacobian is
    by central differences of simulated steps.
    """
    modes = walking_modes(
        zd,
        g.alpha,
        theta_plus=g.theta_plus,
        theta_minus=g.theta_minus,
        kp=s.gains[0],
        kd=s.gains[1],
    )

    def build(z):
        return zd.floating_state(z[:3], z[3:])

    def measure(q, v):
        return np.concatenate([q[zd.cols], v[zd.cols]])

    step = return_map(
        zd.floating,
        modes,
        "single",
        event="touchdown",
        build=build,
        measure=measure,
        dt=s.dt,
        max_time=2 * g.duration,
    )
    z0 = np.concatenate(_post_impact(zd, g))
    orbit = periodic_orbit(step, z0, tol=1e-8, fd_step=1e-5)
    return orbit.eigenvalues[np.argsort(-np.abs(orbit.eigenvalues))]


def orbit_distance(a: Gait, b: Gait) -> float:
    """Largest ``|Δq|`` (rad) or ``|Δq̇1|`` (rad/s) between two orbits at equal phase ``s``."""
    if not (len(a.theta_dot) and len(b.theta_dot)):
        return float("nan")
    return float(max(np.abs(a.q - b.q).max(), np.abs(a.theta_dot - b.theta_dot).max()))


def _fmt(g: Gait | None) -> str:
    if g is None:
        return "none"
    if not np.isfinite(g.rate_minus):
        return f"no orbit (restricted map slope {g.eigenvalue:.3f})"
    return (
        f"θ̇⁻* = {g.rate_minus:.4f} rad/s, slope {g.eigenvalue:.3f}, step {g.step_length:.3f} m"
        f" in {g.duration:.3f} s, ∫‖u‖dt = {g.costs['seed: ∫‖u‖dt']:.3f} N·m·s, "
        f"|u| ≤ {g.max_torque:.1f} N·m, min F_z {g.min_normal:.1f} N, max |F_x/F_z| "
        f"{g.max_friction:.3f}"
    )


def _converged(d: np.ndarray, slope: float) -> bool:
    """The error shrank at least at the pace ``slope + 0.03`` per step."""
    return len(d) > 1 and bool(d[-1] <= d[0] * (slope + 0.03) ** (len(d) - 1))


def _solves_text(solves: tuple[tuple[str, int, float, float], ...]) -> str:
    return ", ".join(f"{what} {it} iterations in {wall:.1f} s" for what, it, wall, _ in solves)


def _walk_finding(r: Seed003Results, best: Gait) -> Finding:
    s, d, ds = r.settings, r.walk.distance, r.saturated.distance
    ratio = float(np.median(d[1:] / d[:-1])) if len(d) > 1 else float("nan")
    lam = r.eigenvalues
    pace = best.eigenvalue
    grip = max(np.abs(r.walk.friction_ratio).max(), np.abs(r.saturated.friction_ratio).max())
    tenth = np.log(0.1) / np.log(pace) if 0 < pace < 1 else np.inf
    after = [w.output_error[w.t > w.first_impact] for w in (r.walk, r.saturated)]
    late = max((float(a.max()) for a in after if len(a)), default=float("nan"))
    checks = [
        Check(
            f"both walks start {s.offset} rad off the curves (|y| {r.walk.output_error[0]:.3f} "
            f"rad) and are on them from the first impact on: |y| ≤ {OUTPUT_TOL:g} rad after it "
            f"(largest {late:.1e} rad)",
            bool(late <= OUTPUT_TOL),
        ),
        Check(
            f"the walk's median error ratio per step {ratio:.3f} is below 1 and within 0.03 "
            f"of the restricted map's slope {pace:.3f}",
            bool(ratio < 1 and abs(ratio - pace) <= 0.03),
        ),
        Check(
            "both walks' errors shrink at least at that slope + 0.03 per step",
            _converged(d, pace) and _converged(ds, pace),
        ),
        Check(
            f"the full-order map's dominant |λ| {abs(lam[0]):.3f} is that slope (within 0.03), "
            "all others smaller",
            abs(abs(lam[0]) - pace) <= 0.03 and bool(np.all(np.abs(lam[1:]) < abs(lam[0]))),
        ),
    ]
    binds = (
        f"{100 * r.saturated.saturated:.1f} % of samples at the limit"
        if r.saturated.saturated > 0
        else "no sample reaches the limit: the clip never binds, so this walk is the "
        "unclipped one and tests nothing more"
    )
    return Finding.judge(
        "Feedback linearization attracts the biped to the zero-dynamics manifold and walks.",
        f"On pinleg's formulation's ∫‖u‖dt optimum: {len(d)} steps from a start "
        f"{100 * s.perturbation:.0f} % fast and {s.offset} rad off the curves: |θ̇⁻ − θ̇*| from {d[0]:.3e} to {d[-1]:.3e} rad/s "
        f"(a tenth of the error takes {tenth:.0f} steps). With torques clipped at "
        f"{r.torque_limit:.1f} N·m ({r.settings.saturation}× the orbit's peak; "
        f"{binds}): from {ds[0]:.3e} to "
        f"{ds[-1]:.3e} rad/s. Full-order return map (post-impact angles and rates) at the "
        f"orbit: |λ| = {', '.join(f'{abs(x):.3g}' for x in lam)}. Largest |F_x/F_z| of "
        f"both walks {grip:.3f} (pinleg's μ {s.mu}: "
        + ("inside the cone)." if grip <= s.mu else "outside the cone)."),
        checks,
        "The controller brings the outputs to the manifold within the first step, impact "
        "invariance keeps them there, and the zero dynamics set the pace. The friction ratio "
        "is reported, not judged: the paper states no friction coefficient.",
    )


def _manual_f_row(r: Seed003Results) -> Finding:
    """The manual f under the paper's reading (degree 4); pinleg's degree-5 readings after."""
    f, sm, sp = SEED_F, r.seed_manual, r.seed_periodic
    edge = SEED_GUESS["z"][1] - SEED_EPS[1]
    periodic = bool(np.isfinite(sm.rate_minus) and within(sm.rate_minus, f[1], PERIODIC_TOL))
    checks = [
        Check(
            f"the swing foot is on the ground where the step ends (|height| ≤ "
            f"{1e3 * TOUCHDOWN_TOL:g} mm): {1e3 * r.seed_touchdown:+.1f} mm",
            abs(r.seed_touchdown) <= TOUCHDOWN_TOL,
        ),
        Check(
            f"f's q̇1⁻ = {f[1]} is the restricted map's fixed point (within "
            f"{100 * PERIODIC_TOL:g} %): θ̇⁻* = {sm.rate_minus:.4f} rad/s",
            periodic,
        ),
        Check(
            f"the ground pushes over the step (F_z > 0): min F_z {sm.min_normal:.1f} N",
            bool(sm.min_normal > 0),
        ),
    ]
    degree5 = f"torso α₅ = α₄: {_fmt(r.seed_flat)}; torso α₅ chosen to make q̇1⁻ periodic: " + (
        f"α₅ = {r.seed_alpha5 + np.pi:.4f} (q3 units): {_fmt(sp)}" if sp else "none exists"
    )
    return Finding.judge(
        "The manually tuned f = [−0.2371, −2.5081, …] is a periodic walking gait.",
        "Read as the paper states it (degree 4: α₃ … α₅ the last three of five coefficients, "
        f"the first two from impact invariance): {_fmt(sm)}. Its q̇1⁻ lies "
        f"{f[1] - edge:.4f} rad/s inside the box's edge z₂ − ε_v = {edge:.4f}. pinleg's "
        f"variant, degree 5 with a sixth coefficient the paper does not state: {degree5}.",
        checks,
        "The touchdown condition is geometry alone (q2 ends at 0.3940, not at −2 q1⁻ = "
        f"{-2 * f[0]:.4f}); the fixed point and the ground force are on pinleg's masses and "
        "lengths (the paper states none). The degree-5 readings are pinleg's variant and do "
        f"not decide the verdict. The {100 * PERIODIC_TOL:g} % tolerance: two integrators of "
        "one model agree far closer.",
    )


def _paper_problem_row(r: Seed003Results) -> Finding:
    """The paper's problem as it states it, solved: a walking gait or not."""
    key = next(iter(COSTS))
    d, manual = r.paper, r.seed_manual
    g = d.gait
    exists = bool(np.isfinite(g.rate_minus))
    slowest = float(np.abs(g.theta_dot).min()) if len(g.theta_dot) else float("nan")
    checks = [
        Check(
            f"IPOPT solved it (violation ≤ 1e-8): violation {d.solves[-1][3]:.1e}",
            d.converged and d.solves[-1][3] <= 1e-8,
        ),
        Check("its curves carry a periodic orbit (a fixed point, ζ > 0 over the step)", exists),
        Check(
            f"the ground pushes over the step: min F_z {g.min_normal:.1f} N",
            bool(g.min_normal > 0),
        ),
        Check(
            "the swing foot stays above the ground where it and the hip are ahead of the "
            f"stance foot (within {1e3 * TOUCHDOWN_TOL:g} mm: below, it has swung past its "
            "landing pose and the real step ends early; before, the kneeless legs must pass "
            f"through the ground, the compass-gait convention): lowest {1e3 * g.ahead_height:.1f} mm",
            bool(g.ahead_height >= -TOUCHDOWN_TOL),
        ),
        Check(
            f"the impact pushes the landing foot up: vertical impulse {g.impulse_normal:.2f} N·s",
            bool(g.impulse_normal > 0),
        ),
        Check(
            "the trailing foot leaves the ground at the impact: vertical speed "
            f"{g.trailing_lift:.3f} m/s ≥ 0",
            bool(g.trailing_lift >= 0),
        ),
    ]
    return Finding.judge(
        "Optimization in the zero dynamics (fmincon over f = [q1⁻, q̇1⁻, α₃…₅(q2), "
        "α₃…₅(q3)] within z⁻ ± (ε, ε_v) and α ± ε, minimizing Σ‖u‖) gives a feasible, "
        "periodic walking gait.",
        f"The paper's problem (degree 4, its box on all eight parameters, its Σ‖u‖ read as "
        f"∫‖u‖dt, smoothed in the solve as √(‖u‖² + ε²) − ε with ε = {r.settings.smoothing:g} "
        "N·m, every cost printed the exact orbit's true norm; no friction cone, clearance or "
        f"walking-rate bound; |θ̇| ≥ {PAPER_MIN_RATE:g} rad/s so that time is defined, slowest |θ̇| {slowest:.3f} rad/s): {_fmt(g)}; "
        f"restricted map slope {g.eigenvalue:.3f} "
        f"({'stable' if 0 <= g.eigenvalue < 1 else 'unstable'}); q1⁻ = {g.theta_minus:.4f} "
        "rad; at the box: "
        + (", ".join(d.active) if d.active else "no bound")
        + f"; holding its foot needs μ ≥ {g.max_friction:.3f}; the manual f under the same "
        f"reading costs {manual.costs[key]:.3f} N·m·s. IPOPT, each solve: "
        + _solves_text(d.solves)
        + ".",
        checks,
        "On pinleg's biped (robots/three_link_biped: the paper states no masses or lengths). "
        "The paper states no friction coefficient: the cone is pinleg's variant below.",
    )


def _variant_row(r: Seed003Results, name: str) -> Finding:
    """One of pinleg's relaxations of the paper's problem: what it changes."""
    key = next(iter(COSTS))
    d, paper = r.variants[name], r.paper.gait
    g = d.gait
    if np.isfinite(g.rate_minus):
        what = (
            f"{_fmt(g)}; q1⁻ = {g.theta_minus:.4f} rad, ∫‖u‖dt "
            f"{g.costs[key] / paper.costs[key]:.2f}× the paper's problem's"
        )
    else:
        what = (
            f"the optimum shrinks the step to q1⁻ = {g.theta_minus:.4f} rad (the paper's "
            f"{paper.theta_minus:.4f}), where its curves carry no periodic orbit ({_fmt(g)}); "
            f"the transcription's ∫‖u‖dt {d.objective:.3g} against the paper's problem's "
            f"{r.paper.objective:.3g}: without a floor on the step, a cost per step favours "
            "no step"
        )
    slowest = float(np.abs(g.theta_dot).min()) if len(g.theta_dot) else float("nan")
    if d.form.min_rate > PAPER_MIN_RATE and slowest > 1.02 * d.form.min_rate:
        what += f" (the bound is inactive here: slowest |θ̇| {slowest:.3f} rad/s)"
    return Finding.not_judged(
        f"pinleg's variant of the paper's problem: {name}.",
        what
        + (f"; at the box: {', '.join(d.active)}" if d.active else "")
        + f". IPOPT: {_solves_text(d.solves)}.",
        f"Not a claim of the paper (not judged): {d.form.why}.",
    )


def _other_solve_text(r: Seed003Results) -> str:
    """The other clearance's IPOPT solve, its own iterations and time ("" if not recorded)."""
    _, it, wall, _ = r.other_solve
    return f": IPOPT {it} iterations in {wall:.1f} s" if np.isfinite(wall) else ""


def _optimum_row(r: Seed003Results) -> Finding:
    """The optimum of the seed's cost in pinleg's formulation: the gait the walks use."""
    s = r.settings
    key = next(iter(COSTS))
    best = r.optima[key]
    slowest = float(np.abs(best.theta_dot).min()) if len(best.theta_dot) else float("nan")
    alt = r.other_clearance
    scuff = (
        f"the swing foot dips to {1e3 * best.min_height:.1f} mm at mid-step, where the "
        "kneeless legs cross (allowed: the compass-gait convention); held above the "
        f"ground there too (solved from this optimum{_other_solve_text(r)}), the optimum "
        f"costs {alt.costs[key]:.3g} ({alt.costs[key] / best.costs[key]:.1f}×; held at the "
        f"nodes, lowest between them {1e3 * alt.min_height:.1f} mm)"
        if s.scuff
        else f"the swing foot's lowest point inside the step {1e3 * best.min_height:.1f} mm; "
        f"allowed through the ground at mid-step (solved from this optimum"
        f"{_other_solve_text(r)}) the optimum costs {alt.costs[key]:.3g}"
    )
    return Finding.not_judged(
        "pinleg's formulation (all five variants at once): the ∫‖u‖dt gait the walks use.",
        f"Degree 5, q1⁻ boxed alone, μ = {s.mu}, |θ̇| ≥ {s.min_rate} rad/s, clearance "
        f"{s.clearance} m ahead: {_fmt(best)}, ∫‖u‖dt "
        f"{best.costs[key] / r.paper.gait.costs[key]:.2f}× the paper's problem's; restricted map "
        f"slope {best.eigenvalue:.3f}; IPOPT, each solve: "
        + _solves_text(r.solver[key])
        + f" (violation {r.solver[key][-1][3]:.1e}). Slowest |θ̇| on the exact orbit "
        f"{slowest:.3f} rad/s"
        + (
            " (the rate bound is active: the cost wants a slower walk)"
            if slowest <= 1.02 * s.min_rate
            else ""
        )
        + f"; {scuff}.",
        "Not a claim of the paper (not judged): pinleg's walking gait, the start of the "
        "cost comparison and of the walks below.",
    )


def _full_order_row(r: Seed003Results) -> Finding:
    """The full-order collocation's optimum against the zero-dynamics one."""
    s = r.settings
    fo, ref_fo = r.full_order, r.optima[FULL_ORDER_COST]
    d_alpha = float(np.abs(fo.gait.alpha - ref_fo.alpha).max())
    d_cost = abs(fo.objective / fo.zd_objective - 1)
    return Finding.judge(
        "The zero dynamics are the biped's dynamics on the constraint surface: a gait "
        "designed in (q1, q̇1) is the full biped's gait.",
        f"The design for {FULL_ORDER_COST} (pinleg's formulation) again by full-order "
        f"collocation of the floating biped ({s.nodes} intervals uniform in t; equations of "
        "motion, held stance foot and impact in full, the curves held at every node; IPOPT "
        f"{fo.iterations} iterations, {fo.wall_time:.1f} s, violation {fo.violation:.1e}): "
        f"θ⁻ {abs(fo.gait.theta_minus - ref_fo.theta_minus):.4f} rad apart; the exact orbits "
        f"of their curves (full-order, zero-dynamics): θ̇⁻* {fo.gait.rate_minus:.4f} and "
        f"{ref_fo.rate_minus:.4f} rad/s, {FULL_ORDER_COST} {fo.gait.costs[FULL_ORDER_COST]:.4g} "
        f"and {ref_fo.costs[FULL_ORDER_COST]:.4g}.",
        [
            Check(
                f"the two transcriptions' own objectives (full-order, zero-dynamics; the "
                f"judged pair) agree within {100 * FULL_ORDER_TOL[0]:.0f} %: "
                f"{fo.objective:.4g} and {fo.zd_objective:.4g} ({100 * d_cost:.1f} %)",
                d_cost <= FULL_ORDER_TOL[0],
            ),
            Check(
                f"their curves within {FULL_ORDER_TOL[1]} rad (largest α): {d_alpha:.4f} rad",
                d_alpha <= FULL_ORDER_TOL[1],
            ),
        ],
        "The optima of one continuous problem, discretized two ways (uniform in s and in t, "
        "trapezoidal, O(h²)); a wrong reduction (κ₁, κ₂, the impact map) would move the "
        "zero-dynamics optimum, not the full-order one.",
    )


def _distinct_cycles_row(r: Seed003Results) -> Finding:
    """Whether the costs' optima are distinct limit cycles."""
    s = r.settings
    names = list(r.optima)
    pairs = [(a, b) for i, a in enumerate(names) for b in names[i + 1 :]]
    dist = {(a, b): orbit_distance(r.optima[a], r.optima[b]) for a, b in pairs}
    closest = min(dist.values())
    cross = "; ".join(
        f"{a}: " + ", ".join(f"{c} {r.optima[a].costs[c]:.3g}" for c in names) for a in names
    )
    own_best = all(
        r.optima[c].costs[c] * 1.001 < min(r.optima[a].costs[c] for a in names if a != c)
        for c in names
    )
    pressed = all(np.abs(r.optima[c].theta_dot).min() <= 1.02 * s.min_rate for c in names)
    # one problem, two discretizations: how far apart its two optima's orbits are
    resolution = orbit_distance(r.full_order.gait, r.optima[FULL_ORDER_COST])
    return Finding.judge(
        "Different cost functions give different limit cycles.",
        "pinleg's formulation, four costs. Distance between the optima's orbits (largest "
        "|Δq|, |Δq̇1| at equal s): "
        + ", ".join(f"{a} to {b} {d:.3f}" for (a, b), d in dist.items())
        + f"; each optimum under each cost: {cross}.",
        [
            Check(
                "each optimum is the cheapest gait under its own cost by more than 0.1 % "
                "(distinct optima, and each solve found its own)",
                own_best,
            ),
            Check(
                "every two orbits farther apart (rad, rad/s) than one problem's optima "
                f"discretized two ways ({FULL_ORDER_COST}, zero-dynamics and full-order: "
                f"{resolution:.4f}): closest {closest:.3f}",
                bool(closest > resolution),
            ),
        ],
        f"All press on the rate bound |θ̇| ≥ {s.min_rate} rad/s, which holds them together."
        if pressed
        else "",
    )


def findings(r: Seed003Results) -> list[Finding]:
    """The findings table: the paper's problem first, pinleg's variants after."""
    return [
        _paper_problem_row(r),
        _manual_f_row(r),
        *(_variant_row(r, name) for name in r.variants),
        _optimum_row(r),
        _full_order_row(r),
        _walk_finding(r, r.optima[next(iter(COSTS))]),
        _distinct_cycles_row(r),
    ]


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
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.5))
    for walk, label in ((r.walk, "feedback linearization"), (r.saturated, "torques clipped")):
        axes[0].semilogy(np.arange(1, len(walk.distance) + 1), walk.distance, "o-", label=label)
    axes[0].set_xlabel("step")
    axes[0].set_ylabel("|θ̇⁻ − θ̇*| [rad/s]")
    axes[0].legend(fontsize=7)
    i_th = 2  # the floating biped's stance coordinate (base_x, base_z, stance, ...)
    axes[1].plot(r.walk.q[:, i_th], r.walk.v[:, i_th], lw=0.8, label="walk (perturbed start)")
    axes[1].plot(main.theta, main.theta_dot, "k--", label="zero-dynamics orbit")
    axes[1].set_xlabel("q1 [rad]")
    axes[1].set_ylabel("q̇1 [rad/s]")
    axes[1].legend(fontsize=7)
    save_figure(fig, out / "walk_convergence.png", files)
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.2))
    w = r.saturated
    axes[0].plot(w.t, w.q[:, 2:])
    axes[0].set_ylabel("q [rad]")
    axes[0].legend(["stance", "swing_hip", "torso_hip"], fontsize=7)
    axes[1].plot(w.t, w.tau)
    axes[1].axhline(r.torque_limit, color="k", lw=0.5)
    axes[1].axhline(-r.torque_limit, color="k", lw=0.5)
    axes[1].set_ylabel("u [N·m] (clipped)")
    axes[2].plot(r.walk.t, r.walk.friction_ratio, label="walk")
    axes[2].plot(w.t, w.friction_ratio, label="clipped")
    axes[2].axhline(r.settings.mu, color="k", lw=0.5)
    axes[2].axhline(-r.settings.mu, color="k", lw=0.5)
    axes[2].set_ylabel("F_x / F_z at the stance foot")
    axes[2].legend(fontsize=7)
    for ax in axes:
        ax.set_xlabel("t [s]")
    save_figure(fig, out / "walk.png", files)
    arrays = {
        "walk_distance": r.walk.distance,
        "saturated_distance": r.saturated.distance,
        "walk_q": r.walk.q,
        "walk_tau": r.walk.tau,
        "eigenvalues": r.eigenvalues,
        "full_order_alpha": r.full_order.gait.alpha,
    }
    for k, g in enumerate(r.optima.values()):
        arrays[f"optimum{k}_alpha"] = g.alpha
        arrays[f"optimum{k}_theta_dot"] = g.theta_dot
    return save_results(out, "seed003", arrays, findings(r), files)


def animation(r: Seed003Results) -> Animation:
    """The perturbed walk of the floating biped."""
    return Animation("three_link_biped_floating", r.walk.q, r.walk.dt)


STUDY = Study(
    "seed003",
    "003",
    "three_link_biped",
    *describe(__doc__),
    settings=Settings,
    run=run,
    write=write,
    findings=findings,
    animation=animation,
    typical=90,  # s, measured on the 2-core machine (in a report beside seed 004)
)
