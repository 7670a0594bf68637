"""Seed 004: five cost functions for hopping and running on series elastic actuators.

Remy, Buffinton and Siegwart excite a hopper's series elastic springs with motors that move
as Fourier series (Eq. 11) and compare the gaits that five costs choose: ∫F_l²dt (Eq. 14), the
motor's copper losses (Eq. 15), positive mechanical (Eq. 19) and electrical (Eq. 20) work, and
the smallest motor (Eq. 21). pinleg does the same on sea_hopper_1d (Table I, normalized,
body and upper leg lumped): a flight-stance-flight cycle from apex to apex by Hermite–Simpson
collocation with exact derivatives (IPOPT), the leg spring's force from the Fourier motion at
every sample, the touchdown a perfectly inelastic impact, lift-off where the normal force
reaches zero, each solve started from the seed's guess (the robot dropped from the apex with
its motor at rest, simulated), the costs that need more than the spring also from the c_loss
optimum and c_F2 from every other cost's and from its own optimum with the shortest phase
kept (the costs are not convex: the best optimum is kept, every start's recorded).

Then the planar runner (sea_hopper) at ẋ = 1 under c_loss, c_mech and c_el, as the seed
does: both joints behind their springs, the round foot rolling without slip in stance (Eq. 2),
each stride started from the 1-D optimum of its cost.

Every optimized gait is re-simulated by simulate_hybrid from its apex under its own motor
motions (touchdown and lift-off found as events) and evaluated on that simulation under every
cost, the transmission (and for c_peak the motor size) chosen for each gait, actuator and
cost as the seed's Fig. 7 does; the motor is the seed's prototype scaling (5 kg, 0.4 m, 0.6 kg
of motors, Eq. 10) at ρ_mot = 1.

Readings of the seed: the hopping height is the hip's height over the ground at the apex; in
1-D the rolling foot is the contact point r_foot below the foot centre. The leg spring's
damping ratio refers to the lower leg it is attached to (the study also runs the whole-robot
reading). c_F2 is solved without the extension limit and the shortest phase pinleg adds
elsewhere, which its optimum presses on and the seed does not state (``paper_problem``), and
also under them (the variant "pinleg's bounds").
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from pinleg import analysis
from pinleg.analysis.duty import MotorDuty
from pinleg.dynamics import (
    FourierMotion,
    HybridSimulation,
    Mode,
    RollingContact,
    Transition,
    foot_height,
    impact,
    impact_reset,
    normal_force,
    series_elastic_law,
    simulate_hybrid,
)
from pinleg.exceptions import InvalidInput, OptimizationFailed, PinlegError
from pinleg.model import load
from pinleg.model.drives import MotorScaling, SeriesElastic
from pinleg.model.mechanism import Mechanism
from pinleg.optimize import terms
from pinleg.optimize.collocation import ImpactJoin, Phase, Transcription
from pinleg.optimize.nlp import Solution, Var, solve
from pinleg.studies.base import Animation, Study, describe
from pinleg.studies.findings import Check, Finding, save_figure, save_results, within
from pinleg.types import CollocationMethod

#: The costs, in the seed's order (Eq. 14, 15, 19, 20, 21).
COSTS = ("F2", "loss", "mech", "el", "peak")
#: How the tables name them.
LABELS = {"F2": "c_F2", "loss": "c_loss", "mech": "c_mech", "el": "c_el", "peak": "c_peak"}
#: The seed's prototype: robot mass [kg], leg length [m], motor mass [kg] (Eq. 10).
PROTOTYPE = (5.0, 0.4, 0.6)
#: Table I: the foot's radius [l0].
FOOT_RADIUS = 0.05
#: The leg's actuator (the 1-D hopper's only one).
LEG = "leg"
#: The robots: in-place hopping (1-D) and running (2-D).
ROBOTS = {1: "sea_hopper_1d", 2: "sea_hopper"}
#: The costs the seed runs in 2-D (c_peak converged too poorly, it says).
RUNNING_COSTS = ("loss", "mech", "el")
#: c_loss from the drop: 68 s (519 iterations) with L-BFGS against 4.4 s exact, and its 2-D
#: stride did not converge in 3000 L-BFGS iterations (13.8 s exact).
EXACT_HESSIAN = ("loss",)
#: Bounds of each phase's duration [√(l0/g)].
DURATION = (0.05, 3.0)
#: Bounds of the optimized transmission u̇_max [√(g l0)] and motor scale ρ_mot.
SPEED_BOUNDS, RHO_BOUNDS = (1e-2, 50.0), (1e-3, 10.0)


@dataclass(frozen=True)
class Settings:
    """The study's parameters (normalized units: m0 = l0 = g = 1).

    Attributes:
        nodes: Collocation intervals per phase (Hermite–Simpson).
        terms: Fourier pairs of the motor motion (the seed: 5).
        apex: Hip height over the ground at the apex [l0] (the seed: 1.2).
        heights: Apex heights of the sweep of c_el/c_mech [l0] (the seed: 1.1 to 1.3).
        rho: Motor scale ρ_mot of c_loss and c_el (the seed: 1, "ample power").
        dt: Step of the re-simulations [√(l0/g)].
        mu: Friction coefficient (1-D: only unilaterality matters).
        speed: The runner's average forward speed [√(g l0)] (the seed: 1).
        running: Also run the 2-D runner (minutes per cost; the quick variant does not).
        readings: Also solve c_loss, c_mech, c_el and c_peak with the damping ratio referred
            to the whole robot (:data:`ROBOT_DAMPING`; the quick variant does not).
        paper_rule: Also solve every cost with the seed's own integration law,
            :data:`PAPER_METHOD`, on the same mesh (:data:`PAPER_RULE`; the quick variant
            does not).
        extension: The leg's largest extension beyond its rest length [l0] (None: the
            description's joint limit; the seed states none).
        damping: The leg spring's damping b [m0 √(g/l0)] (None: the description's, ζ = 0.2
            referred to the lower leg; the seed does not say which mass).
        shortest: The shortest phase [√(l0/g)] (the seed states none; c_F2 is solved with
            :data:`PAPER_SHORTEST`, see :func:`paper_problem`).
        method: The collocation rule (:data:`pinleg.optimize.METHODS`).
    """

    nodes: int = 10
    terms: int = 5
    apex: float = 1.2
    heights: tuple[float, ...] = (1.1, 1.15, 1.2, 1.25, 1.3)
    rho: float = 1.0
    dt: float = 1e-3
    mu: float = 1.0
    speed: float = 1.0
    running: bool = True
    readings: bool = True
    paper_rule: bool = True
    extension: float | None = None
    damping: float | None = None
    shortest: float = DURATION[0]
    method: CollocationMethod = "hermite-simpson"

    @classmethod
    def quick(cls) -> Settings:
        """Coarse: 6 intervals per phase, 3 Fourier pairs, one more height, 1-D, one reading.

        The damping ratio is read as the description's only (``readings=False``), and the
        seed's own integration law is not solved (``paper_rule=False``).
        """
        return cls(
            nodes=6,
            terms=3,
            heights=(1.3,),
            dt=2e-3,
            running=False,
            readings=False,
            paper_rule=False,
        )


def scaling() -> MotorScaling:
    """Eq. 10 in normalized units: the seed's regression scaled to its prototype."""
    m0, l0, motor_mass = PROTOTYPE
    return MotorScaling().normalized(m0, l0, motor_mass)


def base_height(mech: Mechanism, apex: float, rolling: bool = False) -> float:
    """The base coordinate at which the hip is ``apex`` over the ground.

    At ``q = 0`` the hip stands at the body frame's height and the foot touches the ground.
    The 1-D hopper's point contact holds the foot centre at ``z = 0``, ``r_foot`` above the
    ground under the foot (``rolling=False``); the 2-D runner's rolling foot holds it at
    ``z = r_foot`` over the ground ``z = 0``.
    """
    model, data = mech.model, mech.data
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    hip = float(data.oMf[model.getFrameId("body")].translation[2])
    return apex - hip - (0.0 if rolling else FOOT_RADIUS)


def _index(mech: Mechanism, joint: str) -> int:
    """A joint's index in ``q`` (and ``v``: the models are flat)."""
    return int(mech.model.joints[mech.model.getJointId(joint)].idx_q)


# -- the optimal control problem ------------------------------------------------------------
@dataclass
class Hop:
    """One cost's transcription of a hop (1-D, in place) or a running stride (2-D).

    Attributes:
        mech: ``sea_hopper_1d`` or ``sea_hopper``.
        transcription: Phases ``fall``, ``stance``, ``rise`` (continuous cycle).
        cost: One of :data:`COSTS`.
        dims: 1 (in-place hopping) or 2 (running).
        speeds: The optimized transmissions' blocks by actuator, where the cost has them.
        rho: The optimized motor scale's block (``c_peak``).
    """

    mech: Mechanism
    transcription: Transcription
    cost: str
    dims: int = 1
    speeds: dict[str, Var] = field(default_factory=dict)
    rho: Var | None = None


def foot_contact(dims: int) -> str | RollingContact:
    """The stance contact: the 1-D hopper's point, the 2-D runner's rolling foot (Eq. 2)."""
    return "foot" if dims == 1 else RollingContact("foot", FOOT_RADIUS)


def modes(mech: Mechanism, law, dims: int = 1) -> dict[str, Mode]:
    """The hybrid system: flight, touchdown (inelastic, Eq. 3-4), stance, lift-off."""
    foot = foot_contact(dims)
    ground = 0.0 if dims == 1 else FOOT_RADIUS  # the foot centre's height at touchdown
    return {
        "flight": Mode(
            (),
            (
                Transition(
                    "touchdown",
                    foot_height(mech, "foot", ground=ground),
                    "stance",
                    impact_reset(mech, [foot]),
                ),
            ),
        ),
        "stance": Mode(
            (foot,),
            (
                Transition(
                    "liftoff", normal_force(mech, "foot", contacts=[foot], law=law), "flight"
                ),
            ),
        ),
    }


def drop(mech: Mechanism, apex: float, terms_: int, dt: float = 1e-3):
    """The seed's guess: the 1-D hopper dropped from the apex with the motor at rest.

    The drop is simulated through touchdown into stance; at rest the motor feeds no energy,
    so the robot does not spring back to the apex: the stance guess ends at lift-off, or
    where the body has sprung back to its touchdown height (or stops rising), and the rise
    is the fall reversed.

    Returns ``[(t, q, v)]`` of the fall, stance and rise, each from its own start.
    """
    law = series_elastic_law(mech, {LEG: FourierMotion.rest(1.0, terms_)})
    q0 = np.array([base_height(mech, apex), 0.0])
    sim = simulate_hybrid(
        mech,
        modes(mech, law),
        "flight",
        q0,
        np.zeros(2),
        duration=3.0,
        dt=dt,
        law=law,
        max_events=50,
        # the recorded studies' guess: at the quick mesh a guess moved by RK4's error
        # (~1e-6) takes c_loss's solve to a less periodic local optimum
        method="rk4",
    )
    cuts = [*(np.flatnonzero(np.diff(sim.t) == 0) + 1), len(sim.t)]  # resets split phases
    cut, stop = int(cuts[0]), int(cuts[1])
    fall = (sim.t[:cut], sim.q[:cut], sim.v[:cut])
    t, q, v = sim.t[cut:stop] - sim.t[cut], sim.q[cut:stop], sim.v[cut:stop]
    rising = np.flatnonzero(v[:, 0] > 0)
    if not len(rising):
        raise InvalidInput("drop", "the dropped hopper never springs back")
    after = np.arange(len(t)) > rising[0]
    end = np.flatnonzero(after & ((q[:, 0] >= q[0, 0]) | (v[:, 0] <= 0)))
    k = int(end[0]) + 1 if len(end) else len(t)
    stance = (t[:k], q[:k], v[:k])
    rise = (fall[0][-1] - fall[0][::-1], fall[1][::-1], -fall[2][::-1])
    return [fall, stance, rise]


def running_guess(mech: Mechanism, hop1d: Gait, speed: float):
    """The 2-D runner's guess from a 1-D hop (the seed builds 2-D on its 1-D results).

    Height and leg length as the hop's, the base moving on at ``speed``, the body level, and
    the leg swung about the hip so the foot centre stays over its touchdown point in stance
    (forward at touchdown, back at lift-off, swung forward again in flight).

    Returns ``[(t, q, v)]`` of the fall, stance and rise, each from its own start.
    """
    sim = hop1d.sim
    cuts = [0, *(np.flatnonzero(np.diff(sim.t) == 0) + 1), len(sim.t)]
    lift = base_height(mech, 0.0, True) - base_height(load("sea_hopper_1d"), 0.0)
    i_x, i_z, i_hip, i_leg = (_index(mech, j) for j in ("base_x", "base_z", "hip", LEG))
    td, lo = np.cumsum(hop1d.durations)[:2]
    half = np.arcsin(min(0.9, 0.5 * speed * (lo - td)))  # the leg's angle at touchdown
    out = []
    for k in range(3):
        idx = np.arange(cuts[k], cuts[k + 1]) if k < len(cuts) - 1 else np.zeros(0, int)
        t = sim.t[idx]
        q = np.zeros((len(t), mech.nq))
        q[:, i_x] = speed * t
        q[:, i_z] = sim.q[idx, 0] + lift
        q[:, i_leg] = sim.q[idx, 1]
        v = np.zeros_like(q)
        v[:, i_x] = speed
        v[:, i_z], v[:, i_leg] = sim.v[idx, 0], sim.v[idx, 1]
        if k == 1:
            rate = -2 * half / (lo - td)
            angle = half + rate * (t - td)
        else:  # flight: from −half at lift-off through 0 at the apex to +half at touchdown
            rate = 2 * half / (hop1d.period - lo + td)
            # the fall runs from the apex to touchdown, the rise from lift-off to the apex
            angle = rate * (t + hop1d.period - lo) - half if k == 0 else rate * (t - lo) - half
        q[:, i_hip] = angle
        v[:, i_hip] = rate
        out.append((t - t[0], q, v))
    return out


def _mechanism(settings: Settings, dims: int) -> Mechanism:
    """The robot of ``dims``, its leg spring's damping replaced if ``settings`` give one."""
    mech = load(ROBOTS[dims])
    if settings.damping is not None:
        drive = mech.drives[LEG]
        assert drive.spring is not None
        spring = dataclasses.replace(drive.spring, damping=settings.damping)
        mech.drives[LEG] = dataclasses.replace(drive, spring=spring)
    return mech


def _transcription(settings: Settings, mech: Mechanism, rolling: bool) -> Transcription:
    """The fall, stance and rise phases (continuous cycle), every actuator behind its spring."""
    n, duration = settings.nodes, (settings.shortest, DURATION[1])
    phases = [
        Phase("fall", (), n, duration),
        Phase("stance", ("foot",), n, duration),
        Phase("rise", (), n, duration),
    ]
    t = Transcription(
        mech,
        phases,
        joins=[ImpactJoin(("foot",)), None],
        cycle="continuous",
        method=settings.method,
        free=["base_x"] if rolling else [],
        rolling={"foot": FOOT_RADIUS} if rolling else None,
    )
    for actuator in mech.actuators:
        terms.series_elastic(t, actuator, settings.terms)
    return t


@functools.lru_cache(maxsize=16)
def _drop_guess(damping: float | None, apex: float, terms_: int):
    """:func:`drop` of the 1-D robot (``damping`` as :class:`Settings`), once per process.

    A study's solves from the drop share a few (damping, apex, terms): the drop's simulation
    is computed once for each, its arrays read-only.
    """
    mech = _mechanism(Settings(damping=damping, terms=terms_), 1)
    phases = drop(mech, apex, terms_)
    for arrays in phases:
        for a in arrays:
            a.flags.writeable = False
    return phases


def _set_guess(t: Transcription, settings: Settings, apex: float, base: Gait | None) -> None:
    """The guess: the seed's drop (1-D), or the running guess from ``base`` (2-D)."""
    mech, p = t.mech, t.problem
    if base is None:
        guess = _drop_guess(settings.damping, apex, settings.terms)
    else:
        guess = running_guess(mech, base, settings.speed)
        p.set_guess(f"{LEG}.fourier", base.values[f"{LEG}.fourier"])
    for name, (tt, q, v) in zip(t.vars, guess, strict=True):
        t.set_guess(name, tt, q, v)
    t.guess_impacts()


def _bound_apex_and_liftoff(t: Transcription, apex: float, rolling: bool) -> None:
    """The fall starts at the apex (its height, no vertical speed); stance ends at lift-off."""
    mech, p = t.mech, t.problem
    fall, stance = t.vars["fall"], t.vars["stance"]
    i_z = _index(mech, "base_z")
    lower, upper = (b[fall.q[0].index].copy() for b in p.bounds)
    lower[i_z] = upper[i_z] = base_height(mech, apex, rolling)
    p.set_bounds(fall.q[0], lower, upper)
    lower, upper = (b[fall.v[0].index].copy() for b in p.bounds)
    lower[i_z] = upper[i_z] = 0.0  # the apex
    p.set_bounds(fall.v[0], lower, upper)
    _, axes = stance.foot_rows["foot"]
    lower, upper = (b[stance.forces[-1].index].copy() for b in p.bounds)
    lower[axes == 2] = upper[axes == 2] = 0.0  # lift-off: the normal force reaches zero
    p.set_bounds(stance.forces[-1], lower, upper)


def _bound_stroke(t: Transcription, extension: float) -> None:
    """The leg's extension beyond its rest length at most ``extension`` at every node."""
    p = t.problem
    i_leg = _index(t.mech, LEG)
    for pv in t.vars.values():
        for q in pv.q:
            lower, upper = (b[q.index].copy() for b in p.bounds)
            upper[i_leg] = extension
            p.set_bounds(q, lower, upper)


def _set_cost(out: Hop, settings: Settings, base: Gait | None) -> None:
    """The hop's cost, with its transmission (and for ``c_peak`` motor size) variables."""
    t, mech, cost, p = out.transcription, out.mech, out.cost, out.transcription.problem
    motor = scaling().motor(settings.rho, 1.0)
    if cost == "F2":
        terms.effort(t)
    elif cost == "mech":
        for actuator in mech.actuators:
            terms.motor_cost(t, actuator, "mech")
    elif cost in ("loss", "el"):
        for actuator in mech.actuators:
            start = base.max_speeds.get(actuator, 1.0) if base is not None else 1.0
            out.speeds[actuator] = p.variable(f"{actuator}.max_speed", 1, *SPEED_BOUNDS, start)
            terms.motor_cost(t, actuator, cost, motor, max_speed=out.speeds[actuator])
    else:
        out.rho = p.variable(f"{LEG}.rho", 1, *RHO_BOUNDS, 1.0)
        out.speeds[LEG] = p.variable(f"{LEG}.max_speed", 1, *SPEED_BOUNDS, 1.0)
        terms.motor_limits(t, LEG, scaling(), out.rho, out.speeds[LEG])
        p.minimize("c_peak", [out.rho], lambda r: (float(r[0]), [np.ones(1)]))


def hop(
    settings: Settings,
    cost: str,
    apex: float | None = None,
    dims: int = 1,
    base: Gait | None = None,
) -> Hop:
    """The transcription of a hop (``dims=1``) or running stride (``dims=2``) under ``cost``.

    The 1-D hop is guessed from the seed's drop; the 2-D stride from ``base``, a 1-D
    optimum (:func:`running_guess`, its leg motion and durations), and runs at
    ``settings.speed`` on its rolling foot with both actuators behind their springs.

    Raises:
        InvalidInput: An unknown cost, a 2-D stride without a 1-D base or under a cost the
            seed does not run in 2-D.
    """
    if cost not in COSTS:
        raise InvalidInput("cost", f"one of {COSTS}, got {cost!r}")
    if dims == 2 and (base is None or cost not in RUNNING_COSTS):
        raise InvalidInput(
            "running", f"needs a 1-D optimum to start from and a cost of {RUNNING_COSTS}"
        )
    apex = settings.apex if apex is None else apex
    mech = _mechanism(settings, dims)
    rolling = dims == 2
    t = _transcription(settings, mech, rolling)
    _set_guess(t, settings, apex, base)
    _bound_apex_and_liftoff(t, apex, rolling)
    terms.friction_cone(t, settings.mu)  # the ground only pushes
    floor = FOOT_RADIUS if rolling else 0.0
    for name in ("fall", "rise"):  # the foot flies above the ground, the apex too
        terms.clearance(t, name, "foot", 0.0, floor=floor, ends=name == "fall")
    if rolling:
        terms.average_speed(t, "base_x", settings.speed)
    if settings.extension is not None:
        _bound_stroke(t, settings.extension)
    out = Hop(mech, t, cost, dims)
    _set_cost(out, settings, base)
    if base is not None:  # the 2-D guess: slacks at the power
        terms.guess_slacks(t)
        t.problem.options["mu_max"] = RUNNING_MU_MAX
    return out


# -- an optimized gait, re-simulated and evaluated ----------------------------------------
@dataclass(frozen=True)
class Start:
    """One start of a problem solved from several, and the local optimum it reached.

    Attributes:
        start: Where the solve started (a :attr:`Gait.start`).
        objective: The optimum's cost (NaN: IPOPT did not converge, or the re-simulation
            was not this hop).
        momentum_share: Its touchdown impulse over m0 g T (NaN where it failed).
        at_bounds: The bounds it presses on.
        events: Its re-simulation's events, in order (``None``: not recorded, as in results
            computed before the field existed).
        periodicity: Its re-simulation's :attr:`Gait.periodicity` (NaN: not recorded).
    """

    start: str
    objective: float
    momentum_share: float = float("nan")
    at_bounds: tuple[str, ...] = ()
    events: tuple[str, ...] | None = None
    periodicity: float = float("nan")


@dataclass(frozen=True)
class Gait:
    """One optimized hop or running stride, its re-simulation and its costs.

    Attributes:
        cost: The cost it minimizes.
        apex: Its apex height [l0].
        dims: 1 (in-place hopping, ``sea_hopper_1d``) or 2 (running, ``sea_hopper``).
        objective: The optimizer's value of its cost (``c_peak``: ρ_mot).
        status: IPOPT's status (0: solved); ``iterations``, ``wall_time`` [s], ``violation``.
        durations: Fall, stance and rise [√(l0/g)].
        motions: Each actuator's Fourier motor motion.
        max_speeds: The optimized transmissions u̇_max by actuator, where the cost has them.
        rho: The optimized ρ_mot (``c_peak``).
        values: The optimizer's blocks by name (a guess for neighbouring problems).
        sim: The re-simulation from its apex under its motions, one period.
        costs: Every cost of the re-simulated stride, summed over the actuators, each
            actuator on its best transmission (``peak``: 1-D only, NaN in 2-D).
        actuator_costs: The same by actuator.
        speeds: The best transmissions ``{cost: {actuator: u̇_max}}`` for ``loss``, ``el``
            (and ``peak``).
        periodicity: Largest ``|state(T) − state(0)|`` of the re-simulation (``base_x``'s
            position excepted).
        event_error: Largest ``|event time − phase end|`` (the optimizer's) [√(l0/g)].
        momentum_share: Touchdown impulse over the stride's gravity impulse m0 g T.
        collision_loss: Kinetic energy lost at touchdown [m0 g l0].
        damping_losses: Energy each spring's damper dissipates over the stride [m0 g l0].
        springs: Each actuator's series elastic spring.
        joints: Each actuator's index in ``q`` and ``v``.
        at_bounds: The bounds the optimum presses on (phase durations, the leg's stroke,
            the actuator force, the transmission and motor size), as text.
        variant: ``""`` for the study's main set-up, else the variant's name.
        start: Where the solve started: ``"drop"`` (the seed's guess) or the optimum it was
            warm-started from.
        restarts: Every start of the problem and what it reached, where the study solved it
            from several and kept the best (:func:`keep_best`); ``()``: one start only.
        x, multipliers: IPOPT's solution vector and multipliers ``(λ_g, z_L, z_U)``: a
            warm start of the same cost at a neighbouring height (:func:`optimize`).
    """

    cost: str
    apex: float
    dims: int
    objective: float
    status: int
    iterations: int
    wall_time: float
    violation: float
    durations: np.ndarray
    motions: dict[str, FourierMotion]
    max_speeds: dict[str, float]
    rho: float | None
    values: dict[str, np.ndarray]
    sim: HybridSimulation
    costs: dict[str, float]
    actuator_costs: dict[str, dict[str, float]]
    speeds: dict[str, dict[str, float]]
    periodicity: float
    event_error: float
    momentum_share: float
    collision_loss: float
    damping_losses: dict[str, float]
    springs: dict[str, SeriesElastic]
    joints: dict[str, int]
    at_bounds: tuple[str, ...] = ()
    variant: str = ""
    start: str = "drop"
    restarts: tuple[Start, ...] = ()
    x: np.ndarray | None = field(default=None, repr=False)
    multipliers: tuple[np.ndarray, np.ndarray, np.ndarray] | None = field(default=None, repr=False)

    @property
    def period(self) -> float:
        """The stride's duration [√(l0/g)]."""
        return float(self.durations.sum())

    @property
    def motion(self) -> FourierMotion:
        """The leg motor's motion."""
        return self.motions[LEG]

    @property
    def max_speed(self) -> float | None:
        """The leg's optimized transmission u̇_max, where the cost has one."""
        return self.max_speeds.get(LEG)

    @property
    def damping_loss(self) -> float:
        """The leg spring's damping loss per stride [m0 g l0]."""
        return self.damping_losses[LEG]

    @property
    def spring(self) -> SeriesElastic:
        """The leg's spring."""
        return self.springs[LEG]

    def duty(self, actuator: str = LEG) -> MotorDuty:
        """An actuator's motor duty along the re-simulation (trapezoidal rule)."""
        return duty_of(self.sim, self.motions, actuator)


def duty_of(
    sim: HybridSimulation, motions: Mapping[str, FourierMotion], actuator: str
) -> MotorDuty:
    """An actuator's motor duty along a simulation driven by ``motions`` (in actuator order)."""
    k = list(motions).index(actuator)
    _, ud, udd = motions[actuator](sim.t)
    return MotorDuty.trapezoidal(sim.t, sim.tau_act[:, k], ud, udd)


def evaluate(
    duty: MotorDuty, rho: float, peak: bool = True
) -> tuple[dict[str, float], dict[str, float]]:
    """Every cost of a duty, each with its best transmission (Fig. 7), and those speeds."""
    motor = scaling().motor(rho, 1.0)
    loss, el = duty.loss_optimal(motor), duty.electrical_optimal(motor)
    peak_rho, peak_speed = float("nan"), float("nan")
    if peak:
        try:
            peak_rho, smallest = duty.smallest_motor(scaling())
            peak_speed = smallest.max_speed
        except InvalidInput:  # no motor of the scaling's range does it
            peak_rho = float("inf")
    costs = {
        "F2": duty.force_squared(),
        "loss": duty.copper_loss(loss),
        "mech": duty.positive_work(),
        "el": duty.electrical_work(el),
        "peak": peak_rho,
    }
    return costs, {"loss": loss.max_speed, "el": el.max_speed, "peak": peak_speed}


def optimize(
    settings: Settings,
    cost: str,
    apex: float | None = None,
    guess: Mapping[str, np.ndarray] | Gait | None = None,
    variant: str = "",
    start: str = "drop",
    dims: int = 1,
    base: Gait | None = None,
) -> Gait:
    """Optimize one cost at one apex height, re-simulate and evaluate it.

    The 1-D hop starts from the seed's drop, or from ``guess`` (a neighbouring optimum's
    ``values``, named ``start``); the 2-D stride (``dims=2``) from ``base``, the 1-D
    optimum of the same cost. ``variant`` names a set-up other than the study's main one.
    A ``guess`` given as the :class:`Gait` of the same cost (a neighbouring height's) is a
    warm start from its primal and dual point (:data:`pinleg.optimize.WARM_START_OPTIONS`),
    and from its values alone if IPOPT fails from there.

    Raises:
        OptimizationFailed: IPOPT did not converge (the last iterate in ``.solution``).
        TooManyEvents: The re-simulation leaves the stride's phases for good.
    """
    apex = settings.apex if apex is None else apex
    h = hop(settings, cost, apex, dims, base)
    t, mech = h.transcription, h.mech
    warm = None
    if isinstance(guess, Gait):
        if _same_layout(guess, cost, dims, t.problem):
            assert guess.x is not None
            warm = dataclasses.replace(_WARM, x=guess.x, multipliers=guess.multipliers)
        guess = guess.values
    if guess is not None:
        t.problem.set_guesses(guess)
        if dims == 2:  # another cost's stride: its slacks (if any) are not this cost's
            terms.guess_slacks(t)
    sol: Solution | None = None
    if warm is not None:
        try:
            sol = solve(t.problem, warm=warm)
        except OptimizationFailed:  # from the values alone (as pinleg.optimize.sweep does)
            sol = None
    if sol is None:
        restart = warm is None and (guess is not None or apex != settings.apex)
        if (
            dims == 1
            and cost not in EXACT_HESSIAN
            and variant != PAPER_RULE
            and (restart or (guess is None and variant in QUASI_NEWTON_VARIANTS))
        ):
            t.problem.options["hessian_approximation"] = "auto"
        sol = solve(t.problem)
    vals = sol.values
    durations = np.array([float(vals[f"{n}.T"][0]) for n in t.vars])
    motions = {}
    for actuator in mech.actuators:
        c = vals[f"{actuator}.fourier"]
        motions[actuator] = FourierMotion(1.0 / durations.sum(), tuple(c[:, 0]), tuple(c[:, 1]))
    law = series_elastic_law(mech, motions)
    q0, v0 = vals["fall[0].q"], vals["fall[0].v"]
    sim = simulate_hybrid(
        mech,
        modes(mech, law, dims),
        "flight",
        q0,
        v0,
        duration=float(durations.sum()),
        dt=settings.dt,
        law=law,
        max_events=20,
    )
    ends = np.cumsum(durations)[:2]
    times = np.array([e.t for e in sim.events])
    # more events than touchdown and lift-off: the hybrid dynamics do not follow the phases
    event_error = float(np.abs(times - ends).max()) if len(times) == 2 else float("inf")
    moved = np.zeros(mech.nq)  # the runner moves on: base_x is not periodic
    if dims == 2:
        i_x = _index(mech, "base_x")
        moved[i_x] = sim.q[-1, i_x] - q0[i_x]
    periodicity = float(np.abs(np.concatenate([sim.q[-1] - q0 - moved, sim.v[-1] - v0])).max())
    joints = {a: int(mech.actuated_v[k]) for k, a in enumerate(mech.actuators)}
    springs: dict[str, SeriesElastic] = {}
    per: dict[str, dict[str, float]] = {}
    speeds: dict[str, dict[str, float]] = {}
    damping: dict[str, float] = {}
    for a in mech.actuators:
        duty = duty_of(sim, motions, a)
        per[a], sp = evaluate(duty, settings.rho, peak=dims == 1)
        for kind, speed in sp.items():
            speeds.setdefault(kind, {})[a] = speed
        spring = mech.drives[a].spring
        assert spring is not None
        springs[a] = spring
        damping[a] = float(duty.weights @ spring.damping_loss(sim.v[:, joints[a]], duty.speed))
    total = {c: float(sum(per[a][c] for a in mech.actuators)) for c in COSTS}
    touchdown = next(e for e in sim.events if e.name == "touchdown")
    hit = impact(
        mech, touchdown.q_minus, touchdown.v_minus, contacts=[foot_contact(dims)], actuators="free"
    )
    weight = float(pin.computeTotalMass(mech.model) * -mech.model.gravity.linear[2])
    return Gait(
        cost,
        apex,
        dims,
        float(sol.objective),
        sol.status,
        sol.iterations,
        sol.wall_time,
        sol.violation,
        durations,
        motions,
        {a: float(vals[f"{a}.max_speed"][0]) for a in mech.actuators if f"{a}.max_speed" in vals},
        float(vals[f"{LEG}.rho"][0]) if f"{LEG}.rho" in vals else None,
        vals,
        sim,
        total,
        per,
        speeds,
        periodicity,
        event_error,
        float(hit.contact_impulses[0][2]) / (weight * durations.sum()),
        float(hit.kinetic_energy_loss),
        damping,
        springs,
        joints,
        at_bounds(h, sol),
        variant,
        start,
        x=sol.x,
        multipliers=sol.multipliers,
    )


#: A warm start's template (:func:`optimize` fills in ``x`` and the multipliers).
_WARM = Solution(np.zeros(0), {}, np.nan, 0, "", 0, 0.0, 0.0)


def _same_layout(g: Gait, cost: str, dims: int, problem) -> bool:
    """Whether ``g``'s solution warm-starts ``problem`` (its cost's, the same blocks and rows)."""
    return (
        g.cost == cost
        and g.dims == dims
        and g.x is not None
        and g.multipliers is not None
        and g.x.shape == (problem.n,)
        and len(g.multipliers[0]) == problem.m
    )


def at_bounds(h: Hop, sol: Solution, tol: float = 1e-6) -> tuple[str, ...]:
    """The bounds an optimum presses on, as text (durations, stroke, force, motor)."""
    t, p = h.transcription, h.transcription.problem
    lower, upper = p.bounds
    i_leg = _index(h.mech, LEG)
    out = []

    def check(label: str, var, element: int = 0) -> None:
        x = sol.x[var.index][element]
        lo, hi = lower[var.index][element], upper[var.index][element]
        if lo == hi:
            return
        for side, b in (("≥", lo), ("≤", hi)):
            if np.isfinite(b) and abs(x - b) <= tol * (1 + abs(b)):
                out.append(f"{label} {side} {b:g}")

    for name, pv in t.vars.items():
        check(f"{name} duration", pv.duration)
        before = len(out)
        for var in pv.q:
            check(f"{LEG} stroke in {name}", var, i_leg)
        for var in pv.tau:
            for k, actuator in enumerate(h.mech.actuators):
                check(f"{actuator} force in {name}", var, k)
        out[before:] = sorted(set(out[before:]))
    for extra in (*h.speeds.values(), h.rho):
        if extra is not None:
            check(extra.name, extra)
    return tuple(out)


# -- the study ------------------------------------------------------------------------------
@dataclass(frozen=True)
class Seed004Results:
    """What the study computed.

    Attributes:
        settings: Its settings.
        gaits: The optimum of each cost at the apex height, by cost; c_F2's on the seed's
            problem (:func:`paper_problem`), the best of the drop and the other costs' optima.
        sweep: The optima of ``loss``, ``mech`` and ``el`` at each height of the sweep
            (the apex height's are the ``gaits``), ``{height: {cost: Gait}}``.
        variants: The same problems on other readings of the seed, ``{variant: {cost:
            Gait}}``: :data:`PINLEG_BOUNDS` (c_F2 with the leg's extension limit and the
            shortest phase pinleg adds elsewhere), :data:`FREE_STROKE` (c_F2 with the
            shortest phase only) and :data:`ROBOT_DAMPING` (the leg's damping ratio referred
            to the whole robot).
        running: The 2-D runner's optimum of each of :data:`RUNNING_COSTS` (started from the
            1-D optimum of the same cost), by cost.
        failures: ``(cost, height, message)`` of the solves that did not converge; a restart's
            cost reads ``"<cost> from <start>"``.
    """

    settings: Settings
    gaits: dict[str, Gait]
    sweep: dict[float, dict[str, Gait]]
    variants: dict[str, dict[str, Gait]]
    failures: list[tuple[str, float, str]]
    running: dict[str, Gait] = field(default_factory=dict)


#: The costs of the height sweep.
SWEEP_COSTS = ("loss", "mech", "el")
#: IPOPT's largest barrier parameter on the 2-D stride (its default, 1e5, let the adaptive
#: barrier rise to 1e2 within ten iterations and carry the stride far from its guess: c_mech
#: took 534 iterations from the 1-D optimum, 57 with the barrier held at 10, to the same
#: optimum; c_loss 100 against 36, c_el 331 against 132).
RUNNING_MU_MAX = 10.0
#: The 2-D strides c_loss is restarted from: its cost has two local optima on the stride
#: (0.0550 and 0.0577 in m0 g l0 at the study's settings) and which one the start from the
#: 1-D optimum reaches depends on the solver's path; from these strides it takes 10-20
#: iterations. c_mech and c_el restarted from the c_loss stride reach their own optima again
#: in 300-400 iterations (measured), so they are not restarted.
RUNNING_RESTARTS = {"loss": ("mech", "el")}
#: The variants: c_F2 under the bounds pinleg adds to the other costs' problems (the
#: description's extension limit, the shortest phase :data:`DURATION`), c_F2 with the leg
#: free to extend but the shortest phase kept (a start of the seed's problem: continuation
#: in the shortest phase), and the damping ratio referred to the whole robot instead of the
#: lower leg.
PINLEG_BOUNDS, FREE_STROKE = "pinleg's bounds", "leg free to extend"
ROBOT_DAMPING = "damping ratio of the whole robot"
#: The variant solved with the seed's integration law (:data:`PAPER_METHOD`).
PAPER_RULE = "the seed's integration law"
#: The variants' hops from the drop take IPOPT's L-BFGS first (:func:`pinleg.optimize.solve`'s
#: ``"auto"``), but for the costs of :data:`EXACT_HESSIAN`; every other solve the exact
#: Hessian: the main set's drops (the convergence row compares their Newton iterations),
#: the seed's integration law (its iterations are compared too; measured, L-BFGS reaches
#: other local optima of c_F2 and c_peak there), warm starts, restarts, the 2-D strides.
#: Measured from the drop, the same optimum both ways: c_mech 3.6 s with L-BFGS against
#: 17.2 s, c_el 3.2 against 11.7, c_F2 2.6 against 8.3, c_peak 2.1 against 4.2; the
#: damping variant's and the F2 variants' optima the same too, in a fifth of the time.
QUASI_NEWTON_VARIANTS = (ROBOT_DAMPING, PINLEG_BOUNDS, FREE_STROKE)
#: The start of c_F2's problem from the :data:`FREE_STROKE` optimum.
FREE_START = "free-stroke optimum"
#: Table I's damping ratio of the leg spring.
TABLE_I_ZETA = 0.2
#: The leg's extension limit of c_F2's problem (:func:`paper_problem`) [l0].
FREE_EXTENSION = 1.0
#: The shortest phase of c_F2's problem (:func:`paper_problem`) [√(l0/g)].
PAPER_SHORTEST = 1e-3
#: Two starts reached the same local optimum when their objectives are this close
#: (relative): a thousand times IPOPT's tolerance, far below the minima's own spread.
SAME_OPTIMUM = 1e-5


def paper_problem(settings: Settings) -> Settings:
    """c_F2's problem as the seed poses it: without the bounds pinleg adds that it presses on.

    With the description's extension limit (0.1 l0) c_F2's optimum presses on it, and with
    the leg free to extend on the shortest phase :data:`DURATION` (0.05 √(l0/g)); the seed
    states neither. Both are relaxed to what the physics allows, and every remaining bound is
    physical (:func:`at_bounds` reports any the optimum presses on):

    - the extension at most :data:`FREE_EXTENSION` (1 l0): the lower leg, l0 from the hip to
      the foot at rest, slid out by its whole length is the longest the telescoping leg can
      be (and c_F2's optima stay within 0.2 l0 of the rest length);
    - the compression at most the description's stroke (0.5 l0, the foot halfway to the
      hip) and the force at most its limit (10 m0 g): c_F2 spreads the force over the stride
      and stays clear of both;
    - every phase at least :data:`PAPER_SHORTEST` (10⁻³ √(l0/g), a six-hundredth of the
      stride): a phase of zero length is a touchdown that is at once a lift-off, which the
      fall-stance-rise sequence cannot express, and a shorter stance than the re-simulation's
      step could not be checked; at most :data:`DURATION`'s 3 √(l0/g), which the apex's
      height (the flight) and the spring's half-period (the stance) keep far off.
    """
    return dataclasses.replace(settings, extension=FREE_EXTENSION, shortest=PAPER_SHORTEST)


def robot_damping(mech: Mechanism) -> float:
    """The leg spring's damping with ζ referred to the whole robot's mass [m0 √(g/l0)]."""
    spring = mech.drives[LEG].spring
    assert spring is not None
    mass = pin.computeTotalMass(mech.model)
    return SeriesElastic.from_damping_ratio(spring.stiffness, TABLE_I_ZETA, mass).damping


def keep_best(tried: list[tuple[str, Gait | tuple]]) -> Gait | None:
    """The best optimum of a problem solved from several starts, every start recorded.

    ``tried`` holds ``(start, result)`` in order of preference, a result a :class:`Gait` or a
    failure ``(cost, apex, message)``. The lowest objective wins; a start within
    :data:`SAME_OPTIMUM` of it reached the same optimum, and the first such is kept. The kept
    gait's :attr:`Gait.restarts` lists every start. ``None``: no start converged.
    """
    solved = [g for _, g in tried if isinstance(g, Gait)]
    if not solved:
        return None
    low = min(g.objective for g in solved)
    best = next(g for g in solved if g.objective <= low + SAME_OPTIMUM * abs(low))
    starts = tuple(
        Start(
            start,
            g.objective,
            g.momentum_share,
            g.at_bounds,
            tuple(e.name for e in g.sim.events),
            g.periodicity,
        )
        if isinstance(g, Gait)
        else Start(start, float("nan"))
        for start, g in tried
    )
    return dataclasses.replace(best, restarts=starts) if len(tried) > 1 else best


def _attempt(job: tuple):
    """:func:`optimize` of a job's arguments, or its failure ``(cost, apex, message)``.

    A job is ``(settings, cost, apex, guess, variant, start[, dims, base])``, or
    ``("chain", settings, heights, optima, top, costs, losses)`` for :func:`_continue`.
    """
    if job[0] == "chain":
        return _continue(*job[1:])
    try:
        return optimize(*job)
    except PinlegError as exc:  # no convergence, or a re-simulation that is not this hop
        return (job[1], job[2], f"{type(exc).__name__}: {exc}")


def _continue(
    settings: Settings,
    heights: list[float],
    optima: dict[str, Gait],
    top: float | None = None,
    costs: tuple[str, ...] = SWEEP_COSTS,
    losses: Mapping[float, Gait] | None = None,
) -> list:
    """The sweep's optima of ``costs``, height after height, each from the previous height's.

    c_mech and c_el also start from the same height's c_loss optimum (``losses``, by height,
    when the c_loss chain ran before; else this chain's own), and at the height ``top`` every
    cost also from the drop (the apex height's start): the best is kept (:func:`keep_best`,
    continuation's start first). Failures come back as ``(cost, apex, message)``, a
    restart's as ``("<cost> from <start>", apex, message)``.
    """
    out: list = []
    for h in heights:
        here: dict[str, Gait] = {}
        for c in costs:
            tries: list[tuple[Mapping[str, np.ndarray] | Gait | None, str]] = []
            if c in optima:  # a warm start: the neighbour's primal and dual point
                tries.append((optima[c], f"the {optima[c].apex:g} optimum"))
            loss = here.get("loss") if losses is None else losses.get(h)
            if c != "loss" and loss is not None:
                tries.append((loss.values, "c_loss optimum"))
            if top is not None and abs(h - top) < 1e-9:
                tries.append((None, "drop"))
            tried = [
                (start, _attempt((settings, c, h, guess, "", start))) for guess, start in tries
            ]
            best = keep_best(tried)
            if best is not None:
                here[c] = best
                out.append(best)
            for k, (start, x) in enumerate(tried):
                if not isinstance(x, Gait):
                    out.append(x if k == 0 else (f"{c} from {start}", *x[1:]))
        optima = {**optima, **here}
    return out


def _chains(s: Settings) -> list[tuple[list[float], float | None]]:
    """The height sweep's chains: up from the apex height, and down.

    Each is ``(heights, top)``: the up chain's highest point is also solved from the drop.
    """
    up = sorted(h for h in s.heights if h > s.apex + 1e-9)
    chains = [(up, up[-1] if up else None)]
    chains += [(sorted((h for h in s.heights if h < s.apex - 1e-9), reverse=True), None)]
    return [(chain, top) for chain, top in chains if chain]


def _second_round(
    s: Settings, first: dict[str, Gait], variants: Mapping[str, Mapping[str, Gait]]
) -> list[tuple]:
    """The second round's jobs, from the first round's optima ``first`` (from the drop).

    Second starts (the costs are not convex; the best local optimum is kept): c_F2 from
    every other cost's optimum and from the :data:`FREE_STROKE` optimum (``variants``: the
    shortest phase relaxed by continuation), the costs that need more than the spring from
    the c_loss optimum; the 2-D runner from the 1-D optima; and the height sweep by
    continuation, up and down from the apex height, its highest point also from the drop.
    """
    paper = paper_problem(s)
    jobs: list[tuple] = []
    if s.running:
        jobs += [
            (s, c, s.apex, None, "", "1-D optimum", 2, first[c])
            for c in RUNNING_COSTS
            if c in first
        ]
    jobs += [
        (paper, "F2", s.apex, first[c].values, "", f"{LABELS[c]} optimum")
        for c in COSTS
        if c != "F2" and c in first
    ]
    if "F2" in variants.get(FREE_STROKE, {}):
        jobs += [(paper, "F2", s.apex, variants[FREE_STROKE]["F2"].values, "", FREE_START)]
    if "loss" in first:
        jobs += [
            (s, c, s.apex, first["loss"].values, "", "c_loss optimum")
            for c in ("mech", "el", "peak")
        ]
    # the sweep's c_loss chains here, c_mech's and c_el's after them (they also start from
    # c_loss's optimum at each height): each cost's chain is a job of its own
    base = {c: first[c] for c in SWEEP_COSTS if c in first}
    jobs += [("chain", s, chain, base, top, ("loss",), None) for chain, top in _chains(s)]
    return jobs


def _other_chains(
    s: Settings, first: Mapping[str, Gait], by_height: Mapping[float, Mapping[str, Gait]]
) -> list[tuple]:
    """The sweep's c_mech and c_el chains, given the c_loss optima by height (``by_height``)."""
    losses = {h: x["loss"] for h, x in by_height.items() if "loss" in x}
    base = {c: first[c] for c in SWEEP_COSTS if c in first}
    return [
        ("chain", s, chain, base, top, (c,), losses)
        for chain, top in _chains(s)
        for c in SWEEP_COSTS
        if c != "loss"
    ]


def _restart_strides(
    s: Settings,
    first: Mapping[str, Gait],
    running: dict[str, Gait],
    failures: list[tuple[str, float, str]],
    processes: int | None,
) -> dict[str, Gait]:
    """The 2-D strides of :data:`RUNNING_RESTARTS` restarted from the other costs' strides.

    The best of each cost's starts is kept (:func:`keep_best`, every start recorded);
    failures are added to ``failures``.
    """
    jobs = [
        (s, c, s.apex, running[d].values, "", f"the 2-D {LABELS[d]} optimum", 2, first[c])
        for c, others in RUNNING_RESTARTS.items()
        if c in running
        for d in others
        if d in running
    ]
    if not jobs:
        return running
    tried: dict[str, list[tuple[str, Gait | tuple]]] = {
        c: [("1-D optimum", g)] for c, g in running.items()
    }
    for r, job in zip(
        analysis.sweep(_attempt, jobs, processes=processes, label="seed 004 strides"),
        jobs,
        strict=True,
    ):
        tried[job[1]].append((job[5], r))
        if not isinstance(r, Gait):
            failures.append((f"{r[0]} (2-D) from {job[5]}", r[1], r[2]))
    kept = {c: keep_best(x) for c, x in tried.items()}
    return {c: g for c, g in kept.items() if g is not None}


def _keep_chain(
    r: list, by_height: dict[float, dict[str, Gait]], failures: list[tuple[str, float, str]]
) -> None:
    """A chain's optima into ``by_height``, its failures into ``failures``."""
    for x in r:
        if isinstance(x, Gait):
            by_height.setdefault(x.apex, {})[x.cost] = x
        else:
            failures.append(x)


def run(settings: Settings | None = None, processes: int | None = None) -> Seed004Results:
    """Optimize each cost and the variants, then restart them and sweep the heights.

    c_F2 is solved on the seed's problem (:func:`paper_problem`), from the drop and again
    from each other cost's optimum and the :data:`FREE_STROKE` one (its local optima
    differ); c_mech, c_el and c_peak start
    again from the c_loss optimum; the best optimum of each is kept (:func:`keep_best`). The
    heights are continued from the apex height's optima (see :func:`_continue`), the highest
    also restarted from the drop. The 2-D strides start from the 1-D optima, c_loss's again
    from the other strides (:data:`RUNNING_RESTARTS`).
    """
    s = settings or Settings()
    failures: list[tuple[str, float, str]] = []
    damped = dataclasses.replace(s, damping=robot_damping(load("sea_hopper_1d")))
    jobs: list[tuple] = [(paper_problem(s) if c == "F2" else s, c, s.apex, None, "") for c in COSTS]
    jobs += [(s, "F2", s.apex, None, PINLEG_BOUNDS)]
    free = dataclasses.replace(s, extension=FREE_EXTENSION)
    jobs += [(free, "F2", s.apex, None, FREE_STROKE)]
    if s.readings:
        jobs += [(damped, c, s.apex, None, ROBOT_DAMPING) for c in ("loss", "mech", "el", "peak")]
    if s.paper_rule and s.method != PAPER_METHOD:
        jobs += [
            (
                dataclasses.replace(paper_problem(s) if c == "F2" else s, method=PAPER_METHOD),
                c,
                s.apex,
                None,
                PAPER_RULE,
            )
            for c in COSTS
        ]
    tried: dict[str, list[tuple[str, Gait | tuple]]] = {}
    variants: dict[str, dict[str, Gait]] = {}
    results = analysis.sweep(_attempt, jobs, processes=processes, label="seed 004")
    for r, job in zip(results, jobs, strict=True):
        if job[4]:
            if isinstance(r, Gait):
                variants.setdefault(r.variant, {})[r.cost] = r
            else:
                failures.append(r)
        else:
            tried[job[1]] = [("drop", r)]
            if not isinstance(r, Gait):
                failures.append(r)
    first = {c: x[0][1] for c, x in tried.items() if isinstance(x[0][1], Gait)}
    jobs = _second_round(s, first, variants)
    running: dict[str, Gait] = {}
    by_height: dict[float, dict[str, Gait]] = {}
    for r, job in zip(
        analysis.sweep(_attempt, jobs, processes=processes, label="seed 004 continued"),
        jobs,
        strict=True,
    ):
        if job[0] == "chain":
            _keep_chain(r, by_height, failures)
        elif len(job) > 6:  # the 2-D runner
            if isinstance(r, Gait):
                running[r.cost] = r
            else:
                failures.append((f"{r[0]} (2-D)", r[1], r[2]))
        else:
            tried[job[1]].append((job[5], r))
            if not isinstance(r, Gait):
                failures.append((f"{r[0]} from {job[5]}", r[1], r[2]))
    chains = _other_chains(s, first, by_height)
    for r in analysis.sweep(_attempt, chains, processes=processes, label="seed 004 heights"):
        _keep_chain(r, by_height, failures)
    running = _restart_strides(s, first, running, failures, processes)
    gaits: dict[str, Gait] = {}
    for c, x in tried.items():
        best = keep_best(x)
        if best is not None:
            gaits[c] = best
    by_height[s.apex] = {c: gaits[c] for c in SWEEP_COSTS if c in gaits}
    return Seed004Results(s, gaits, dict(sorted(by_height.items())), variants, failures, running)


# -- what the findings read off a gait ------------------------------------------------------
def body_weight(mech: Mechanism) -> float:
    """``m_mb g``: the weight the leg spring carries (everything above the leg joint)."""
    model = mech.model
    leg = model.getJointId(LEG)
    below = sum(
        model.inertias[j].mass
        for j in range(1, model.njoints)
        if j == leg or leg in model.supports[j].tolist()
    )
    return float((pin.computeTotalMass(model) - below) * -model.gravity.linear[2])


@dataclass(frozen=True)
class LossAnalysis:
    """Eq. 16-18 on a gait: the active acceleration and the analytical optimum.

    Attributes:
        mean_force: ``F̄_mot``, the motor force's stride average [m0 g].
        weight: ``m_mb g`` [m0 g] (the impulse balance says ``F̄_mot = m_mb g``).
        sigma: ``σ(ü_act)``, the RMS of the active acceleration [g].
        max_speed: Eq. 17's ``u̇_max = √(j_unsc σ / (m_mb g))`` [√(g l0)].
        loss: Eq. 18's ``c_loss = 2 T m_mb g σ j_unsc / P_max`` [m0 g l0].
        active: ``ü_act`` at the re-simulation's samples [g].
    """

    mean_force: float
    weight: float
    sigma: float
    max_speed: float
    loss: float
    active: np.ndarray


def loss_analysis(g: Gait, rho: float, mech: Mechanism) -> LossAnalysis:
    """Eq. 16-18 on a gait's re-simulation, on the gait's copper-loss-optimal transmission."""
    duty = g.duty()
    motor = scaling().motor(rho, g.speeds["loss"][LEG])
    force = motor.motor_force(duty.load, duty.acceleration)
    period = float(duty.weights.sum())
    mean = float(duty.weights @ force) / period
    j = motor.inertia
    active = (force - mean) * motor.max_speed**2 / j
    sigma = float(np.sqrt(duty.weights @ active**2 / period))
    weight = body_weight(mech)
    return LossAnalysis(
        mean,
        weight,
        sigma,
        float(np.sqrt(j * sigma / weight)),
        2 * period * weight * sigma * j / motor.peak_power,
        active,
    )


def stance_window(g: Gait, first: bool = True) -> np.ndarray:
    """The re-simulation's samples in the first (or second) half of stance."""
    td, lo = np.cumsum(g.durations)[:2]
    mid = 0.5 * (td + lo)
    return (g.sim.t >= td) & (g.sim.t <= mid) if first else (g.sim.t >= mid) & (g.sim.t <= lo)


def idle_share(g: Gait) -> float:
    """``max |u̇|`` in the first half of stance over ``max |u̇|`` over the stride."""
    speed = np.abs(g.duty().speed)
    return float(speed[stance_window(g)].max() / speed.max())


def motionless_share(g: Gait) -> float:
    """The share of the stride (flight included) the motor spends motionless.

    Motionless: ``|u̇|`` below :data:`MOTIONLESS` of its peak over the stride.
    """
    d = g.duty()
    speed = np.abs(d.speed)
    still = speed < MOTIONLESS * speed.max()
    return float(d.weights @ still / d.weights.sum())


def negative_share(g: Gait) -> float:
    """The motor's negative work ``∫ min(F_l u̇, 0) dt`` over its positive work (magnitude)."""
    d = g.duty()
    power = d.load * d.speed
    return float(-(d.weights @ np.minimum(power, 0.0)) / (d.weights @ np.maximum(power, 0.0)))


def negative_split(g: Gait) -> tuple[float, float]:
    """The motor's negative work in stance and in flight, each over its positive work."""
    d = g.duty()
    power = d.load * d.speed
    stance = g.sim.mode == "stance"
    positive = float(d.weights @ np.maximum(power, 0.0))
    neg = -np.minimum(power, 0.0) * d.weights
    return float(neg[stance].sum() / positive), float(neg[~stance].sum() / positive)


def retraction_in_stance(g: Gait) -> float:
    """The motor's fastest retraction in stance over its peak ``|u̇|`` (≤ 0: it retracts)."""
    speed = g.duty().speed
    return float(speed[g.sim.mode == "stance"].min() / np.abs(speed).max())


def extension_late(g: Gait) -> float:
    """The motor's fastest extension in the second half of stance over its peak ``|u̇|``."""
    speed = g.duty().speed
    return float(speed[stance_window(g, first=False)].max() / np.abs(speed).max())


def stance_phase(g: Gait) -> tuple[np.ndarray, np.ndarray]:
    """The stance samples of the re-simulation and their place in stance (0 to 1)."""
    td, lo = np.cumsum(g.durations)[:2]
    stance = g.sim.mode == "stance"
    return stance, (g.sim.t - td) / (lo - td)


@dataclass(frozen=True)
class PowerProfile:
    """Fig. 5 on a gait: where in stance the motor injects its energy.

    Attributes:
        centroid: The positive motor power's centre in stance, ``∫ s max(F_l u̇, 0) dt /
            ∫ max(F_l u̇, 0) dt`` over stance (0: touchdown, 1: lift-off).
        removed_late: The negative work in the second half of stance over the stride's
            positive work.
        peakiness: The peak of ``F_l u̇`` in stance over its positive mean in stance.
    """

    centroid: float
    removed_late: float
    peakiness: float


def power_profile(g: Gait) -> PowerProfile:
    """Where in stance a gait's motor injects energy (Fig. 5)."""
    d = g.duty()
    power = d.load * d.speed
    stance, s = stance_phase(g)
    w = d.weights * stance
    pos = np.maximum(power, 0.0)
    late = d.weights * (stance & (s > 0.5))
    return PowerProfile(
        float(w @ (pos * s) / (w @ pos)),
        float(-(late @ np.minimum(power, 0.0)) / (d.weights @ pos)),
        float(power[stance].max() / (w @ pos / w.sum())),
    )


def ramp_fit(g: Gait, rho: float, mech: Mechanism) -> float:
    """Fig. 3: the share of ``ü_act``'s variance in stance a straight line in time explains."""
    active = loss_analysis(g, rho, mech).active
    stance, s = stance_phase(g)
    y, x = active[stance], s[stance]
    fit = np.polyval(np.polyfit(x, y, 1), x)
    return float(1.0 - np.sum((y - fit) ** 2) / np.sum((y - y.mean()) ** 2))


def motion_difference(a: Gait, b: Gait, samples: int = 400) -> float:
    """Two gaits' leg motor motions apart: RMS difference over the mean of their RMS.

    Both over the stride's fraction t/T from the apex.
    """
    s = np.arange(samples) / samples
    ua, ub = a.motion(s * a.period)[0], b.motion(s * b.period)[0]

    def rms(u: np.ndarray) -> float:
        return float(np.sqrt(np.mean(u**2)))

    return rms(ua - ub) / (0.5 * (rms(ua) + rms(ub)))


def smallest_motor_at(
    duty: MotorDuty, max_speed: float, scale: MotorScaling | None = None
) -> float:
    """The smallest ``ρ_mot`` within Eq. 8's limits on a fixed transmission ``u̇_max``.

    A grid in ``log ρ`` over (1e-3, 1e3), then bisection; where the feasible sizes are
    narrower than the grid, the least-used size near the grid's best is searched for.
    ``inf`` if no motor of that range does the duty.
    """
    from scipy.optimize import brentq, minimize_scalar

    sc = scale or scaling()

    def use(log_rho: float) -> float:
        return float(np.log(duty.limit_use(sc.motor(float(np.exp(log_rho)), max_speed))))

    grid = np.linspace(np.log(1e-3), np.log(1e3), 121)
    uses = np.array([use(x) for x in grid])
    ok = np.flatnonzero(uses <= 0)
    if len(ok):
        k = int(ok[0])
        if k == 0:
            return 1e-3
        return float(np.exp(brentq(use, grid[k - 1], grid[k], xtol=1e-12)))
    k = int(np.argmin(uses))
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    best = minimize_scalar(use, bounds=(lo, hi), method="bounded", options={"xatol": 1e-12})
    if best.fun > 1e-9:  # log of the limits' use: within 1e-9 of them is at them
        return float("inf")
    if best.fun > 0 or use(lo) <= 0:
        return float(np.exp(best.x if best.fun > 0 else lo))
    return float(np.exp(brentq(use, lo, best.x, xtol=1e-12)))


#: Eq. 10 as the seed prints it (its constants rounded: 24, 0.6, 0.07); pinleg's
#: :func:`scaling` computes them from the regression and the prototype.
PRINTED_EQ10 = MotorScaling((24.0, 1.35), (0.6, 1.26), (0.07, -0.37))


def smallest_motor_printed(g: Gait) -> float:
    """A gait's smallest motor (transmission re-chosen) on Eq. 10's printed constants."""
    try:
        return g.duty().smallest_motor(PRINTED_EQ10)[0]
    except InvalidInput:
        return float("inf")


# -- findings -------------------------------------------------------------------------------
#: The optimizer's cost against the re-simulation's (relative) and the re-simulated state
#: after one period against the start [l0, √(g l0)]: three digits, as the seed prints its
#: results (ρ_mot = 0.145).
RESIM_TOL = 1e-3
#: An analytical estimate (Eq. 17, 18) against the numerical optimum it corroborates.
ANALYTIC_TOL = 0.05
#: The step the seed's energy shares are printed to [%]: its round percentages (15 %, 55 %,
#: "up to 50 %") are multiples of 5. A share reads as one of them within half this step, and
#: a share the seed calls none ("avoids negative work entirely") as none within
#: :data:`NONE`, the same half step.
PERCENT_STEP = 5.0
#: A share of work or energy that reads as none: half of :data:`PERCENT_STEP`.
NONE = 0.5 * PERCENT_STEP / 100
#: A motor counts as motionless below this share of its peak speed (and a retraction slower
#: than that as none); a stretch of the stride as a negligible part of it below this share.
MOTIONLESS = 0.1
#: A quantity is "independent" of (or "nearly constant" over) a change when its logarithm
#: moves by at most this share of what moves its causes' logarithms.
INDEPENDENT = 0.1


def rounds_to(value: float, target: float, step: float) -> bool:
    """Whether ``value`` rounds to the seed's ``target`` at its printed ``step``.

    A number the seed prints with decimals is read to the step of its last digit (0.145:
    0.001; 4.7 and 2.5: 0.1); its round percentages to :data:`PERCENT_STEP` (15 %, 55 %,
    "up to 50 %"); its round words to their evident step ("about 30°": 10°; "double", "a
    factor of two": 1). The value agrees within half a step.
    """
    return bool(np.isfinite(value) and abs(value - target) <= 0.5 * step * (1 + 1e-9))


def _rounds(
    what: str, value: float, target: float, step: float, fmt: str = ".3g", part: str = ""
) -> Check:
    """The check that ``value`` rounds to the seed's ``target`` at ``step``."""
    return Check(
        f"{what} rounds to the seed's {target:g} at its printed step {step:g} "
        f"(±{0.5 * step:g}): {value:{fmt}}",
        rounds_to(value, target, step),
        part,
    )


def _start_name(start: str) -> str:
    """A start as text ("the drop", "the c_loss optimum", ...)."""
    return start if start.startswith("the ") else f"the {start}"


def _start(g: Gait) -> str:
    """Where a gait's solve started, as text ("the drop", "the c_loss optimum", ...)."""
    return _start_name(g.start)


def _by_cost(r: Seed004Results, fn, fmt: str = ".3g") -> str:
    return ", ".join(f"{LABELS[c]} {fn(g):{fmt}}" for c, g in r.gaits.items())


def _missing(r: Seed004Results, *costs: str) -> list[str]:
    return [LABELS[c] for c in costs if c not in r.gaits]


def _unsolved(claim: str, missing: list[str]) -> Finding:
    return Finding.not_judged(
        claim,
        f"The optimum of {', '.join(missing)} was not found (see the first row's failures).",
        "Not judged: IPOPT did not converge from the seed's guess for the costs the claim "
        "compares; with their optima the study measures the claim on their re-simulations.",
    )


def _leg_limits(mech: Mechanism) -> tuple[float, float, float]:
    """The description's leg stroke (lower, upper) [l0] and force limit [m0 g]."""
    i_q = _index(mech, LEG)
    i_v = int(mech.model.joints[mech.model.getJointId(LEG)].idx_v)
    return (
        float(mech.model.lowerPositionLimit[i_q]),
        float(mech.model.upperPositionLimit[i_q]),
        float(mech.model.effortLimit[i_v]),
    )


#: The seed's "second-order numerical integration law" (its Sec. III), which pinleg offers as
#: the "trapezoidal" method; its default is Hermite–Simpson (``Settings.method``).
PAPER_METHOD: CollocationMethod = "trapezoidal"


def drop_start(g: Gait) -> Start | None:
    """The start from the seed's drop among a gait's starts (``None``: not solved from it)."""
    if not g.restarts:
        return (
            Start(
                g.start,
                g.objective,
                g.momentum_share,
                g.at_bounds,
                tuple(e.name for e in g.sim.events),
                g.periodicity,
            )
            if g.start == "drop"
            else None
        )
    return next((x for x in g.restarts if x.start == "drop"), None)


def _drop_checks(c: str, x: Gait, failed: set[str]) -> tuple[list[Check], str]:
    """One cost's checks of the collocation row, on its solve from the drop, and a remark.

    The kept gait is that solve's where the drop's optimum was kept; else the drop's
    :class:`Start` is judged, its re-simulation where the start recorded it, its convergence
    (a finite objective) where it did not (the kept gait, another start's, is the one
    re-simulated).
    """
    part = LABELS[c]
    d = drop_start(x)
    if d is None or not np.isfinite(d.objective) or c in failed:
        return [Check("IPOPT converged from the drop: no", False, part)], ""
    names: list[str] | None
    if x.start == "drop":
        names, periodicity = [e.name for e in x.sim.events], x.periodicity
        converged = f"IPOPT converged from the drop (status {x.status})"
        remark = ""
    else:
        names = list(d.events) if d.events is not None else None
        periodicity = d.periodicity
        converged = (
            f"IPOPT converged from the drop ({part} {d.objective:.4g}; the kept optimum, "
            f"{x.objective:.4g}, is {_start(x)}'s, the best of {len(x.restarts)} starts)"
        )
        remark = (
            f"{part}'s drop solve is judged on what its start records"
            + (
                " (its convergence only: its re-simulation was not recorded)"
                if names is None
                else ""
            )
            + f"; the {part} gait kept and re-simulated here is {_start(x)}'s"
        )
    ok = x.status == 0 if x.start == "drop" else bool(np.isfinite(d.objective))
    checks = [Check(converged, ok, part)]
    if names is not None:
        checks.append(_events_check(names, part))
    if np.isfinite(periodicity) or names is not None:
        checks.append(_periodicity_check(periodicity, part))
    return checks, remark


def _events_check(names: list[str], part: str) -> Check:
    """A re-simulation meets touchdown and lift-off, and nothing else."""
    return Check(
        f"its re-simulation meets touchdown and lift-off only: {', '.join(names)}",
        names == ["touchdown", "liftoff"],
        part,
    )


def _periodicity_check(periodicity: float, part: str) -> Check:
    """A re-simulation returns to its start within :data:`RESIM_TOL` after one period."""
    return Check(
        f"the state after one period within {RESIM_TOL:g} of the start: {periodicity:.1e}",
        bool(periodicity <= RESIM_TOL),
        part,
    )


def _collocation_row(r: Seed004Results) -> Finding:
    """Whether each cost's solve from the drop converges to a periodic gait (re-simulated).

    Judged on the solve from the seed's guess, the claim's; the optimizer's cost against the
    re-simulation's (the mesh's resolution, not the gait's periodicity) is in the note.
    """
    s, g = r.settings, r.gaits
    failed = {f[0] for f in r.failures if isinstance(f[1], float) and f[1] == s.apex}
    checks: list[Check] = []
    remarks: list[str] = []
    for c in COSTS:
        if c not in g:
            checks.append(Check("an optimum found from the drop: none", False, LABELS[c]))
            continue
        more, remark = _drop_checks(c, g[c], failed)
        checks += more
        if remark:
            remarks.append(remark)
    own = {c: abs(x.objective / x.costs[c] - 1) for c, x in g.items()}
    coarse = [LABELS[c] for c, v in own.items() if not v <= RESIM_TOL]
    elsewhere = [f for f in r.failures if f[0] not in failed]
    rule = s.method.capitalize().replace("-s", "–S")
    return Finding.judge(
        "Direct collocation with a second-order integration law finds periodic hopping "
        "gaits for every cost from the seed's guess (the robot dropped from the apex, "
        "motor at rest).",
        f"{rule} collocation (pinleg's variant: the seed's second-order law is the "
        f"{PAPER_METHOD} rule, Settings.method = '{PAPER_METHOD}' in pinleg), {s.nodes} "
        f"intervals per phase, {s.terms} Fourier pairs: "
        + "; ".join(
            f"{LABELS[c]} {x.iterations} iterations, {x.wall_time:.1f} s"
            + (f" (the kept optimum, from {_start(x)})" if x.start != "drop" else "")
            for c, x in g.items()
        )
        + f". Re-simulated by simulate_hybrid (RK4, dt = {s.dt}) from each kept optimum's "
        "apex under its own motor motion: events within "
        + ", ".join(f"{LABELS[c]} {x.event_error:.1e}" for c, x in g.items())
        + " of the phase ends, periodicity "
        + ", ".join(f"{LABELS[c]} {x.periodicity:.1e}" for c, x in g.items())
        + (f"; {'; '.join(remarks)}" if remarks else "")
        + (f"; not converged elsewhere (sweep, variants, 2-D): {elsewhere}" if elsewhere else "")
        + ".",
        checks,
        f"{RESIM_TOL:g}: the three digits the seed prints its results to (ρ_mot = 0.145). "
        "Not part of the criterion, since it measures the mesh's resolution, not whether a "
        "periodic gait was found: the optimizer's cost against the re-simulation's, "
        + ", ".join(f"{LABELS[c]} {v:.1e}" for c, v in own.items())
        + (
            f" ({', '.join(coarse)} beyond {RESIM_TOL:g}: the costs with positive parts and "
            "a maximum over the samples are the ones the mesh resolves worst)"
            if coarse
            else f" (all within {RESIM_TOL:g})"
        )
        + f". The study solves by {s.method}, not the seed's {PAPER_METHOD} rule (the row "
        "above judges the seed's law on the same mesh); the claim is about direct "
        "collocation finding the gaits, which either rule tests.",
    )


def _paper_rule_row(r: Seed004Results) -> Finding:
    """The collocation claim on the seed's own integration law, the same mesh and starts."""
    s = r.settings
    claim = (
        "Direct collocation with a second-order integration law finds periodic hopping "
        f"gaits for every cost from the seed's guess: the seed's law ({PAPER_METHOD}), on "
        "the study's mesh."
    )
    if not s.paper_rule or s.method == PAPER_METHOD:
        return Finding.not_judged(
            claim,
            f"Not solved (the settings: paper_rule = {s.paper_rule}, method = {s.method!r}).",
            "Not judged: the quick settings leave the seed's law out"
            if not s.paper_rule
            else f"Not judged here: the study itself solves by {PAPER_METHOD} (the next row).",
        )
    x = r.variants.get(PAPER_RULE, {})
    checks: list[Check] = []
    for c in COSTS:
        part = LABELS[c]
        if c not in x:
            checks.append(Check("IPOPT converged from the drop: no", False, part))
            continue
        g = x[c]
        checks += [
            Check(f"IPOPT converged from the drop (status {g.status})", g.status == 0, part),
            _events_check([e.name for e in g.sim.events], part),
            _periodicity_check(g.periodicity, part),
        ]
    hs = r.gaits
    return Finding.judge(
        claim,
        f"The {PAPER_METHOD} rule (second order), {s.nodes} intervals per phase, "
        f"{s.terms} Fourier pairs, each cost from the drop: "
        + "; ".join(
            f"{LABELS[c]} {g.iterations} iterations, {g.wall_time:.1f} s, cost {g.objective:.4g}"
            + (f" (Hermite–Simpson's from the drop {drop_objective(hs[c]):.4g})" if c in hs else "")
            + f", periodicity of its re-simulation {g.periodicity:.1e}"
            for c, g in x.items()
        )
        + ".",
        checks,
        f"The same criterion as the next row (pinleg's Hermite–Simpson variant, the rule "
        f"every other row uses), {RESIM_TOL:g} the three digits the seed prints. The seed "
        "states no mesh: this is its law on the study's. The trapezoidal rule's defects are "
        "O(h²), Hermite–Simpson's O(h⁴): on the same intervals the trapezoidal optima are "
        "gaits of the discretized dynamics that the re-simulation (RK4, the true dynamics to "
        "its step) does not close, which is why the study uses Hermite–Simpson. The verdict "
        "is the seed's law on this mesh: " + _mesh_needed(x, s.nodes) + ".",
    )


def _mesh_needed(x: dict[str, Gait], nodes: int) -> str:
    """The intervals per phase each O(h²) solve would need for its re-simulation to close."""
    open_ = {c: g.periodicity for c, g in x.items() if g.periodicity > RESIM_TOL}
    if not open_:
        return "every re-simulation closes on it"
    need = {c: math.ceil(nodes * math.sqrt(p / RESIM_TOL)) for c, p in open_.items()}
    return (
        "a finer one would close it, at about "
        + ", ".join(f"{LABELS[c]} {n}" for c, n in need.items())
        + f" intervals per phase (the periodicity falling as h², from {nodes}; not solved "
        "here: the seed states no mesh)"
    )


def drop_objective(g: Gait) -> float:
    """The objective of a gait's solve from the drop, in its cost's units (NaN: none)."""
    d = drop_start(g)
    return float(d.objective) if d is not None else float("nan")


def _convergence_row(r: Seed004Results) -> Finding:
    """c_loss converges best of the costs with a motor model, c_peak worst of all."""
    g = r.gaits
    drop = {c: x.iterations for c, x in g.items() if x.start == "drop" and x.status == 0}
    law = r.variants.get(PAPER_RULE, {})
    claim = (
        "With an actuator model c_loss has the best convergence behavior; that of c_peak was "
        "rather poor in comparison to the other cost functions."
    )
    measured = (
        "IPOPT iterations of each cost's solve from the drop (Hermite–Simpson, the study's): "
        + ", ".join(
            f"{LABELS[c]} {drop[c]}"
            if c in drop
            else f"{LABELS[c]} (its kept optimum is another start's)"
            for c in g
        )
        + (
            "; on the seed's law: "
            + ", ".join(f"{LABELS[c]} {x.iterations}" for c, x in law.items())
            if law
            else ""
        )
        + "."
    )
    motor = [c for c in ("loss", "el", "peak") if c in drop]
    if "loss" not in drop or "peak" not in drop or len(motor) < 2:
        return Finding.not_judged(
            claim,
            measured,
            "Not judged: c_loss's or c_peak's optimum was not kept from the drop, so their "
            "solves from the seed's guess cannot be compared.",
        )
    best = min(motor, key=drop.__getitem__)
    worst = max(drop, key=drop.__getitem__)
    return Finding.judge(
        claim,
        measured,
        [
            Check(
                "c_loss the fewest iterations of c_loss, c_el and c_peak: "
                f"{LABELS[best]}'s {drop[best]}",
                best == "loss",
                "c_loss best",
            ),
            Check(
                f"c_peak the most of every cost solved from the drop: {LABELS[worst]}'s "
                f"{drop[worst]}",
                worst == "peak",
                "c_peak poor",
            ),
        ],
        "The iterations from the seed's guess are the measure of convergence the study has "
        "(only converged solves are counted); the seed's 'erratic' c_peak over the design "
        "parameters is not tested here.",
    )


def _conventions_row(r: Seed004Results) -> Finding:
    """What the study's numbers hinge on that the seed does not state (not judged)."""
    s = r.settings
    mech = _mechanism(s, 1)
    lower, upper, force = _leg_limits(mech)
    spring = mech.drives[LEG].spring
    assert spring is not None
    (a_p, e_p), (a_j, e_j), (a_c, e_c) = scaling().power, scaling().inertia, scaling().loss_limit
    extension = (
        f"{upper:g} l0 (the description's" if s.extension is None else f"{s.extension:g} l0 ("
    )
    return Finding.not_judged(
        "pinleg's conventions (not in the paper).",
        f"Eq. 11 without a constant term (i = 1 … {s.terms}: the motor's mean position is "
        "the spring's rest); the apex height "
        f"{s.apex:g} l0 measured on the hip, over the ground (the 1-D foot's contact point "
        f"r_foot = {FOOT_RADIUS:g} l0 below its centre); the leg's stroke from {lower:g} l0 "
        f"to an extension of {extension}; c_F2's {FREE_EXTENSION:g} l0) and its force "
        f"limit {force:g} m0 g; every phase between {s.shortest:g} (c_F2's "
        f"{PAPER_SHORTEST:g}) and {DURATION[1]:g} "
        f"√(l0/g); the mesh: {s.nodes} {s.method} intervals per phase, re-simulated by "
        f"RK4 at dt = {s.dt:g}; Eq. 10 unrounded, P_max = {a_p:.4g} ρ^{e_p:g}, j_unsc = "
        f"{a_j:.4g} ρ^{e_j:g}, c_lim = {a_c:.4g} ρ^{e_c:g} (the seed prints 24, 0.6, 0.07); "
        f"u̇_max in {SPEED_BOUNDS} √(g l0), ρ_mot in {RHO_BOUNDS}; ζ_l = {TABLE_I_ZETA:g} "
        f"referred to the lower leg (b = {spring.damping:.4g} m0 √(g/l0)); friction μ = "
        f"{s.mu:g}; c_mech, c_el and c_peak also solved from the c_loss optimum and c_F2 "
        "from each other cost's and its free-stroke optimum (the best kept), the height "
        "sweep continued from height to "
        "height, its highest point also solved from the drop. The 2-D runner: its forward "
        f"speed fixed as the stride's average, ẋ = {s.speed:g} √(g l0) (the seed fixes it "
        "'at least for the air phase'); each of its two actuators (leg and hip) driven by "
        "Eq. 10's motor at ρ_mot, the whole prototype's 0.6 kg scaling (the seed scales "
        "the motors' total mass and does not say how two actuators share it).",
        "Not judged: these are pinleg's choices where the seed states nothing, but for the "
        "runner's speed, where it states another: the seed fixes ẋ at least in the air "
        "phase, pinleg the stride's average, so every 2-D row is on that variant (another "
        "problem, not a relaxation: under the seed's the stride's average may differ from "
        "1, under pinleg's the flight's speed does). The rows "
        "that hinge on them say so: the stroke and the shortest phase bound c_F2's "
        "strategy under pinleg's bounds (its variants), Eq. 10's rounding moves ρ_mot, the "
        "damping's reading every energy number, the mesh every value; the runner's speed "
        "and motors every 2-D number.",
    )


def _eq10_row() -> Finding:
    """Eq. 10's constants from the regression and the prototype against the printed ones."""
    sc = scaling()
    m0, l0, motor_mass = PROTOTYPE
    rows = (
        ("P_max", sc.power[0], 24.0, 1.0, "m0 g √(g l0)"),
        ("j_unsc", sc.inertia[0], 0.6, 0.1, "m0 g l0"),
        ("c_lim", sc.loss_limit[0], 0.07, 0.01, ""),
    )
    checks = [
        Check(
            f"{name} = {value:.4g} rounds to the seed's {seed:g} (±{0.5 * step:g})",
            rounds_to(value, seed, step),
            name,
        )
        for name, value, seed, step, _ in rows
    ]
    return Finding.judge(
        "Eq. 10: the prototype (5 kg, 0.4 m, 0.6 kg of motors) gives P_max ≈ 24 ρ^1.35, "
        "j_unsc ≈ 0.6 ρ^1.26, c_lim ≈ 0.07 ρ^−0.37 in normalized units.",
        f"The regression (4700 m^1.35 W, 23.4 m^1.26 J, 0.055 m^−0.37) at m_mot = "
        f"{motor_mass:g} kg, normalized by m0 = {m0:g} kg, l0 = {l0:g} m, g = 9.81: "
        + ", ".join(f"{name} = {value:.4g} {unit}".rstrip() for name, value, _, _, unit in rows)
        + ".",
        checks,
        "The study uses the unrounded constants (its conventions row).",
    )


#: The claim of the momentum row (also when c_F2 was not solved).
_MOMENTUM_CLAIM = (
    "c_F2 transfers 83 % of the momentum gravity induces to the foot, where "
    "the touchdown collision eliminates it."
)


def local_optima(g: Gait) -> list[Start]:
    """The distinct local optima a gait's starts reached, lowest first (failures left out).

    Starts within :data:`SAME_OPTIMUM` of each other reached the same optimum: the first
    start that reached it names it.
    """
    starts = g.restarts or (Start(g.start, g.objective, g.momentum_share, g.at_bounds),)
    out: list[Start] = []
    for x in sorted((x for x in starts if np.isfinite(x.objective)), key=lambda x: x.objective):
        if not out or x.objective > out[-1].objective + SAME_OPTIMUM * abs(out[-1].objective):
            out.append(x)
    return out


def _starts_text(g: Gait, share: bool = False) -> str:
    """Each start of a gait and the optimum it reached (objective, and share if asked)."""
    starts = g.restarts or (Start(g.start, g.objective, g.momentum_share, g.at_bounds),)

    def one(x: Start) -> str:
        if not np.isfinite(x.objective):
            return f"{_start_name(x.start)} no convergence"
        extra = f", {100 * x.momentum_share:.1f} %" if share else ""
        return f"{_start_name(x.start)} {x.objective:.4g}{extra}"

    return "; ".join(one(x) for x in starts)


def _same_optimum(a: float, b: float) -> bool:
    """Whether two objectives are the same local optimum (:data:`SAME_OPTIMUM`)."""
    return bool(abs(a - b) <= SAME_OPTIMUM * max(abs(a), abs(b)))


def _momentum_starts_text(main: Gait, drop: Start | None) -> str:
    """Which starts reach the drop's optimum and the kept one, and the kept one's phases."""
    out = ""
    if drop is not None and np.isfinite(drop.objective):
        with_drop = [
            x
            for x in main.restarts
            if x.start != "drop"
            and np.isfinite(x.objective)
            and _same_optimum(x.objective, drop.objective)
        ]
        share = 100 * drop.momentum_share
        out += (
            " The drop's optimum (the seed's own procedure"
            + (f"; and {len(with_drop)} other starts" if with_drop else "")
            + f") gives {share:.1f} %, which "
            + (
                "rounds to the seed's 83 (±0.5)"
                if rounds_to(share, 83.0, 1.0)
                else "fails (it does not round to the seed's 83, ±0.5)"
            )
        )
        if not _same_optimum(drop.objective, main.objective):
            to_best = [
                _start_name(x.start)
                for x in main.restarts
                if np.isfinite(x.objective) and _same_optimum(x.objective, main.objective)
            ]
            out += (
                f"; only {' and '.join(to_best)} reached the lower optimum, with "
                f"{100 * main.momentum_share:.1f} %"
            )
        out += "."
    fall, stance, rise = (float(v) for v in main.durations)
    pressed = [b for b in main.at_bounds if "duration" in b]
    out += (
        f" The kept optimum's phases: fall {fall:.4f}, stance {stance:.4f}, rise {rise:.4f} "
        f"√(l0/g); its stance {stance / PAPER_SHORTEST:.3g}× the {PAPER_SHORTEST:g} phase "
        "minimum, "
        + (f"pressing on {'; '.join(pressed)}" if pressed else "on no duration bound")
        + "."
    )
    return out


def _momentum_row(r: Seed004Results) -> Finding:
    """c_F2's share of the gravity impulse through the foot, on the seed's problem.

    Judged on the best of c_F2's starts (the drop, every other cost's optimum and the
    :data:`FREE_STROKE` one) on the problem without the bounds pinleg adds
    (:func:`paper_problem`), where that optimum presses on none of the bounds left; the
    variants under pinleg's bounds are reported beside it.
    """
    main = r.gaits["F2"]
    bounded = r.variants.get(PINLEG_BOUNDS, {}).get("F2")
    free = r.variants.get(FREE_STROKE, {}).get("F2")
    upper = _leg_limits(_mechanism(r.settings, 1))[1]
    optima = local_optima(main)
    drop = next((x for x in main.restarts if x.start == "drop"), None)
    problem = (
        f"the seed's problem (extension ≤ {FREE_EXTENSION:g} l0, phases ≥ "
        f"{PAPER_SHORTEST:g} √(l0/g))"
    )
    measured = (
        f"Touchdown impulse over m0 g T: {_by_cost(r, lambda x: 100 * x.momentum_share, '.1f')}"
        f" (%). c_F2 on {problem}: {100 * main.momentum_share:.1f} % on the best of "
        f"{len(main.restarts) or 1} starts, reached from {_start(main)} (c_F2 "
        f"{main.objective:.4g}), pressing on: {'; '.join(main.at_bounds) or 'none'}. "
        f"{len(optima)} distinct local optima (c_F2 apart by more than {SAME_OPTIMUM:g}); "
        f"each start's c_F2 and share: {_starts_text(main, share=True)}."
        + (
            f" Under pinleg's bounds (extension ≤ {upper:g} l0, phases ≥ {DURATION[0]:g} "
            f"√(l0/g)), from the drop: {100 * bounded.momentum_share:.1f} %, c_F2 "
            f"{bounded.objective:.4g}, pressing on: {'; '.join(bounded.at_bounds) or 'none'}."
            if bounded
            else ""
        )
        + (
            f" Free to extend but phases ≥ {DURATION[0]:g} √(l0/g) (the {FREE_START}'s "
            f"problem): {100 * free.momentum_share:.1f} %, c_F2 {free.objective:.4g}, pressing "
            f"on: {'; '.join(free.at_bounds) or 'none'}."
            if free
            else ""
        )
    )
    pressed = [
        f"{name} on {'; '.join(x.at_bounds)}"
        for name, x in (("under pinleg's bounds", bounded), ("free to extend", free))
        if x is not None and x.at_bounds
    ]
    bounds_note = (
        f"The variants' optima press, {', '.join(pressed)}: those bounds, which the seed "
        "does not state, set their shares."
        if pressed
        else ""
    )
    measured += _momentum_starts_text(main, drop)
    if main.at_bounds:
        return Finding.not_judged(
            _MOMENTUM_CLAIM,
            measured + " (the seed: 83 %).",
            "Not judged: the best c_F2 optimum on the seed's problem still presses on "
            f"{'; '.join(main.at_bounds)}, a bound the physics sets (see paper_problem), so "
            "that bound, not the cost, decides the share; the seed states none. "
            + (bounds_note + " " if bounds_note else "")
            + "The impulse is pinleg's impact map at the re-simulated touchdown.",
        )
    from_drop = (
        f", whose optimum here has {100 * drop.momentum_share:.1f} % (c_F2 {drop.objective:.4g})"
        if drop is not None and np.isfinite(drop.objective)
        else ""
    )
    depends = ""
    if drop is not None and np.isfinite(drop.objective):
        on_drop = rounds_to(100 * drop.momentum_share, 83.0, 1.0)
        on_best = rounds_to(100 * main.momentum_share, 83.0, 1.0)
        depends = (
            "The drop's optimum is the one judged: the verdict is the seed's procedure's."
            if _same_optimum(drop.objective, main.objective)
            else "The verdict depends on the start: judged on the drop's optimum alone (the "
            f"seed's procedure) it would {'hold' if on_drop else 'fail'} "
            f"({100 * drop.momentum_share:.1f} %), on the best one it "
            f"{'holds' if on_best else 'fails'} ({100 * main.momentum_share:.1f} %)."
        )
    note = " ".join(
        x
        for x in (
            f"Judged on the best of c_F2's local optima on the seed's problem, reached from "
            f"{_start(main)}: the seed reports the optimum, states no stroke limit and no "
            f"shortest phase, and starts from the drop{from_drop}.",
            depends,
            bounds_note,
            "The impulse is pinleg's impact map at the re-simulated touchdown.",
        )
        if x
    )
    checks = [
        _rounds(
            f"the share of the best c_F2 optimum (from {_start(main)})",
            100 * main.momentum_share,
            83.0,
            1.0,
            ".1f",
        ),
    ]
    return Finding.judge(_MOMENTUM_CLAIM, measured, checks, note)


def _f2_accelerations_row(r: Seed004Results) -> Finding:
    """c_F2's actuator accelerations and collision losses against the other gaits'."""
    g = r.gaits
    others = [c for c in g if c != "F2"]
    peak_acc = {c: float(np.abs(x.duty().acceleration).max()) for c, x in g.items()}
    top_acc = max(others, key=lambda c: peak_acc[c])
    top_hit = max(others, key=lambda c: g[c].collision_loss)
    return Finding.judge(
        "c_F2 produces very large actuator accelerations and high collision losses.",
        f"The optima with the description's extension limit "
        f"({_leg_limits(_mechanism(r.settings, 1))[1]:g} l0; c_F2's on the seed's problem, "
        f"extension ≤ {FREE_EXTENSION:g} l0). Peak |ü|: "
        f"{_by_cost(r, lambda x: np.abs(x.duty().acceleration).max())}; "
        f"kinetic energy lost at touchdown: {_by_cost(r, lambda x: x.collision_loss)}.",
        [
            Check(
                f"c_F2's peak |ü| at least twice every other gait's: {peak_acc['F2']:.3g} "
                f"against {LABELS[top_acc]}'s {peak_acc[top_acc]:.3g}",
                peak_acc["F2"] >= 2 * peak_acc[top_acc],
                "accelerations",
            ),
            Check(
                f"c_F2's touchdown loss at least twice every other gait's: "
                f"{g['F2'].collision_loss:.3g} against {LABELS[top_hit]}'s "
                f"{g[top_hit].collision_loss:.3g}",
                g["F2"].collision_loss >= 2 * g[top_hit].collision_loss,
                "collision losses",
            ),
        ],
    )


def _eq17_row(r: Seed004Results, a: LossAnalysis) -> Finding:
    """Eq. 17's transmission against the numerical c_loss optimum's."""
    loss = r.gaits["loss"]
    v_opt = loss.max_speed or float("nan")
    return Finding.judge(
        "Eq. 17: the optimal transmission of c_loss is u̇_max = √(j_unsc σ(ü_act) / m_mb g).",
        f"On the c_loss optimum: F̄_mot = {a.mean_force:.4f} against m_mb g = {a.weight:.4f} "
        f"(the impulse balance), σ(ü_act) = {a.sigma:.4f}; Eq. 17 gives u̇_max = "
        f"{a.max_speed:.4f}, the optimizer {v_opt:.4f} (the re-simulated motion's exact "
        f"optimum {loss.speeds['loss'][LEG]:.4f}).",
        [
            Check(
                f"Eq. 17 within {100 * ANALYTIC_TOL:.0f} % of the optimizer's u̇_max: "
                f"{100 * (a.max_speed / v_opt - 1):+.1f} %",
                within(a.max_speed, v_opt, ANALYTIC_TOL),
            )
        ],
        f"{100 * ANALYTIC_TOL:.0f} %: what an analytical estimate may miss by and still "
        "corroborate the numerical optimum, as the seed uses it. Eq. 17 treats ü_act as "
        "fixed while the transmission changes (ü_act holds (F_l − F̄) u̇_max²/j_unsc); the "
        "exact optimum of a fixed motion is u̇_max⁴ = j_unsc² ∫ü² / ∫F_l². "
        + _flat_optimum_note(r, a),
    )


def _eq18_row(r: Seed004Results, a: LossAnalysis) -> Finding:
    """Eq. 18's c_loss against the numerical c_loss optimum's."""
    c_opt = r.gaits["loss"].objective
    return Finding.judge(
        "Eq. 18: c_loss = 2 T m_mb g σ(ü_act) j_unsc / P_max.",
        f"Eq. 18 gives {a.loss:.4f}; the optimizer {c_opt:.4f} (T = {r.gaits['loss'].period:.3f}).",
        [
            Check(
                f"Eq. 18 within {100 * ANALYTIC_TOL:.0f} % of the optimizer's c_loss: "
                f"{100 * (a.loss / c_opt - 1):+.1f} %",
                within(a.loss, c_opt, ANALYTIC_TOL),
            )
        ],
        f"{100 * ANALYTIC_TOL:.0f} %: as for Eq. 17. " + _flat_optimum_note(r, a),
    )


def _flat_optimum_note(r: Seed004Results, a: LossAnalysis) -> str:
    """Why Eq. 17 and Eq. 18 can be judged apart: c_loss is flat at its transmission."""
    x = a.max_speed / (r.gaits["loss"].max_speed or float("nan"))
    penalty = (x**2 + x**-2) / 2 - 1
    return (
        "Eq. 18 is Eq. 17's transmission put into the cost, and c_loss is flat at its "
        "optimal transmission: for a fixed motion a transmission x times the optimal one "
        "costs (x² + x⁻²)/2 − 1 more, so Eq. 17's "
        f"{100 * (x - 1):+.1f} % in u̇_max costs {100 * penalty:.2f} %. The two rows are one "
        "discrepancy seen through that flat optimum: the transmission is judged on where it "
        "is, the cost on what it is."
    )


#: The motor sizes of the size-independence row.
SIZES = (0.1, 1.0, 10.0)


def _size_row(r: Seed004Results) -> Finding:
    """Eq. 18's copper losses of the c_loss gait over two decades of motor size (not judged).

    With the transmission re-optimized for a fixed gait, Eq. 10 makes c_loss ∝ j_unsc/P_max,
    so the slope over ρ_mot is j_unsc's exponent less P_max's whatever the gait: no
    criterion on it can fail.
    """
    duty = r.gaits["loss"].duty()
    loss = {rho: duty.copper_loss(duty.loss_optimal(scaling().motor(rho, 1.0))) for rho in SIZES}
    slope = float(np.log(loss[SIZES[-1]] / loss[SIZES[0]]) / np.log(SIZES[-1] / SIZES[0]))
    e_p, e_j = scaling().power[1], scaling().inertia[1]
    return Finding.not_judged(
        "The electrical (thermal) losses are rather independent of the size of the "
        "actuators: j_unsc and P_max scale very similarly with it (Eq. 18).",
        "c_loss of the c_loss gait on its best transmission: "
        + ", ".join(f"ρ_mot = {rho:g}: {v:.4g}" for rho, v in loss.items())
        + f"; over ρ_mot {SIZES[0]:g} to {SIZES[-1]:g} it goes as ρ_mot^{slope:.3f} "
        f"(P_max as ρ_mot^{e_p:g}, j_unsc as ρ_mot^{e_j:g}: Eq. 10's j_unsc/P_max goes as "
        f"ρ_mot^{e_j - e_p:.3f}).",
        "Not judged: the criterion cannot fail given Eq. 10's exponents. For a fixed gait "
        "with the transmission free, c_loss ∝ j_unsc/P_max, so its slope over the motor size "
        f"is j_unsc's exponent less P_max's ({e_j:g} − {e_p:g} = {e_j - e_p:.3f}) by "
        "arithmetic, whatever the gait; the computed slope only confirms that identity "
        "(Eq. 18's reading of the claim), it cannot test the gaits. Re-optimizing at "
        "another size cannot either: the cost is j_unsc/P_max times a function of the gait "
        "alone, so the c_loss optimum's gait is the same at every size. What would test "
        "the claim is a motor family whose inertia and power do not scale alike, which "
        "Eq. 10 is not.",
    )


def _fig3_row(r: Seed004Results, mech: Mechanism) -> Finding:
    """Fig. 3: c_loss's active acceleration in stance a ramp, c_el's and c_peak's less so."""
    g = r.gaits
    fit = {c: ramp_fit(g[c], r.settings.rho, mech) for c in ("loss", "el", "peak")}
    checks = [
        Check(
            f"a line in time explains at least 90 % of c_loss's ü_act in stance: "
            f"R² = {fit['loss']:.3f}",
            fit["loss"] >= 0.9,
            "c_loss",
        )
    ]
    checks += [
        Check(
            f"{LABELS[c]}'s unexplained share 1 − R² at least twice c_loss's: "
            f"{1 - fit[c]:.3f} against {1 - fit['loss']:.3f}",
            1 - fit[c] >= 2 * (1 - fit["loss"]),
            LABELS[c],
        )
        for c in ("el", "peak")
    ]
    return Finding.judge(
        "Fig. 3: under c_loss the active acceleration follows roughly a point mass's "
        "optimum, ramping linearly from touchdown to lift-off; c_el and c_peak alter it.",
        "R² of a straight line fitted to ü_act over stance (each gait on its copper-loss-"
        "optimal transmission): " + ", ".join(f"{LABELS[c]} {v:.3f}" for c, v in fit.items()) + ".",
        checks,
        "90 % and twice: stated so that 'roughly' and 'alter' can fail; the seed shows the "
        "profiles only as curves (the study's hop_profiles.png plots them).",
    )


def _idle_row(r: Seed004Results) -> Finding:
    """Whether c_mech's motor rests in the first half of stance, c_loss's moves all stride."""
    g = r.gaits
    idle = idle_share(g["mech"])
    late = extension_late(g["mech"])
    still = motionless_share(g["loss"])
    return Finding.judge(
        "Under c_mech the actuator remains motionless during the first half of stance and "
        "extends in the second; under c_loss its motion spreads over the stride.",
        "max |u̇| in the first half of stance over the stride's: "
        + _by_cost(r, idle_share, ".2f")
        + "; fastest extension in the second half over the stride's peak |u̇|: "
        + _by_cost(r, extension_late, ".2f")
        + f"; share of the stride (flight included) with |u̇| below {MOTIONLESS:g} of its "
        "peak: "
        + _by_cost(r, motionless_share, ".2f")
        + (
            "; running, max |u̇| in the first half of stance: "
            + ", ".join(f"{LABELS[c]} {idle_share(x):.2f}" for c, x in r.running.items())
            if r.running
            else ""
        )
        + ".",
        [
            Check(
                f"c_mech's motor below {MOTIONLESS:g} of its peak speed throughout the first "
                f"half: {idle:.3f}",
                idle <= MOTIONLESS,
                "c_mech",
            ),
            Check(
                f"it extends in the second half at least at half its peak speed: {late:.2f}",
                late >= 0.5,
                "c_mech",
            ),
            Check(
                f"c_loss's motor motionless (below {MOTIONLESS:g} of its peak speed) for at "
                f"most {MOTIONLESS:g} of the stride: {still:.3f}",
                still <= MOTIONLESS,
                "c_loss",
            ),
        ],
        f"'Motionless' read as below {MOTIONLESS:g} of the motor's peak speed (the module's "
        "MOTIONLESS), 'extends' as at least half of it; 'spreads over the stride' (the "
        "seed's Fig. 4: 'homogeneously distributed over the full stride') as motionless for "
        f"no more than {MOTIONLESS:g} of the stride, flight included"
        + (
            f" (c_mech's motor is motionless for {motionless_share(g['mech']):.2f} of it)"
            if "mech" in g
            else ""
        )
        + ".",
    )


_NONE_BAND = (
    f"{100 * NONE:.1f} %: none, half the {PERCENT_STEP:g}-point step the seed's energy "
    "shares are printed to (PERCENT_STEP)."
)
_NONE_NOTE = (
    _NONE_BAND + " Judged in stance: the seed's argument (the motor "
    "must not retract, u̇ ≥ 0, during stance while the spring pushes) and its Fig. 5 are "
    "about stance (its caption: energy 'injected early in the stance phase', power "
    "'spread out more evenly over the stance phase'); in flight the motor swings the "
    "unloaded lower leg."
)


def _negative_work_row(r: Seed004Results) -> Finding:
    """Whether c_mech avoids negative actuator work, over the stride its Fig. 5 plots.

    The caption's sentence describes its plots, which span the stride; the stance share
    (the seed's argument) is reported beside it, not judged: one claim, one reading.
    """
    neg = negative_share(r.gaits["mech"])
    stance, flight = negative_split(r.gaits["mech"])
    return Finding.judge(
        "Negative actuator power is fully avoided when trying to minimize the positive "
        "mechanical work c_mech (Fig. 5's caption; its plots span the full stride).",
        "Negative over positive work of F_l u̇ over the stride: "
        + _by_cost(r, negative_share, ".1e")
        + f"; c_mech's in stance {stance:.1e}, in flight {flight:.1e}"
        + (" (stance alone, the seed's argument, within the band)." if stance <= NONE else "."),
        [
            Check(
                f"c_mech's negative work over the stride at most {100 * NONE:.1f} % of its "
                f"positive work: {100 * neg:.2f} %"
                + (", most of it in flight" if flight > stance else ""),
                neg <= NONE,
            ),
        ],
        _NONE_BAND + " Judged over the stride: the caption describes its figure, whose plots "
        "span the stride. The seed's argument is about stance (the motor must not retract, "
        "u̇ ≥ 0, while the spring pushes), reported above and not judged apart: it is the "
        "reason given, not a second claim. In flight the motor swings the unloaded lower leg "
        "back to its start.",
    )


def _el_negative_row(r: Seed004Results) -> Finding:
    """Whether c_el avoids negative work, its motor extending throughout stance (Fig. 5)."""
    x = r.gaits["el"]
    neg, back = negative_share(x), retraction_in_stance(x)
    stance, flight = negative_split(x)
    return Finding.judge(
        "Under c_el negative actuator work is avoided too: the actuator is always "
        "extending while the leg is in ground contact (Fig. 5).",
        f"c_el's negative over positive work {100 * neg:.2f} % (stance {100 * stance:.2f} %, "
        f"flight {100 * flight:.2f} %); its slowest u̇ in stance over its peak |u̇|: "
        + _by_cost(r, retraction_in_stance, ".2f")
        + ".",
        [
            Check(
                f"c_el's negative work in stance at most {100 * NONE:.1f} % of its positive "
                f"work: {100 * stance:.2f} %",
                stance <= NONE,
                "negative work",
            ),
            Check(
                f"its motor retracts in stance no faster than {MOTIONLESS:g} of its peak "
                f"speed (motionless, the module's MOTIONLESS): {back:+.3f}",
                back >= -MOTIONLESS,
                "extending in stance",
            ),
        ],
        _NONE_NOTE,
    )


def _fig5_row(r: Seed004Results) -> Finding:
    """Fig. 5: where in stance each energy cost injects its energy."""
    g = r.gaits
    p = {c: power_profile(g[c]) for c in ("loss", "mech", "el", "peak")}
    even = min(p, key=lambda c: p[c].peakiness)
    return Finding.judge(
        "Fig. 5: c_loss injects energy early in stance and removes some in its second half; "
        "c_mech injects it late; c_el in mid-stance, a trade-off between them; c_peak "
        "spreads the power most evenly over stance.",
        "Centre of the positive motor power F_l u̇ in stance (0 touchdown, 1 lift-off): "
        + ", ".join(f"{LABELS[c]} {x.centroid:.2f}" for c, x in p.items())
        + "; negative work in the second half of stance over the stride's positive work: "
        + ", ".join(f"{LABELS[c]} {100 * x.removed_late:.1f} %" for c, x in p.items())
        + "; peak over mean positive power in stance: "
        + ", ".join(f"{LABELS[c]} {x.peakiness:.2f}" for c, x in p.items())
        + ".",
        [
            Check(
                f"c_loss's centre before mid-stance: {p['loss'].centroid:.2f}",
                p["loss"].centroid < 0.5,
                "c_loss",
            ),
            Check(
                f"it removes more than {100 * NONE:.1f} % (none) in the second half: "
                f"{100 * p['loss'].removed_late:.1f} %",
                p["loss"].removed_late > NONE,
                "c_loss",
            ),
            Check(
                f"c_mech's centre after mid-stance: {p['mech'].centroid:.2f}",
                p["mech"].centroid > 0.5,
                "c_mech",
            ),
            Check(
                f"c_el's centre between c_loss's and c_mech's: {p['loss'].centroid:.2f} < "
                f"{p['el'].centroid:.2f} < {p['mech'].centroid:.2f}",
                p["loss"].centroid < p["el"].centroid < p["mech"].centroid,
                "c_el",
            ),
            Check(
                f"and within a tenth of stance of its middle: {p['el'].centroid:.2f}",
                abs(p["el"].centroid - 0.5) <= 0.1,
                "c_el",
            ),
            Check(
                f"c_peak's peak over mean power the smallest of the four: {LABELS[even]}'s "
                f"{p[even].peakiness:.2f}",
                even == "peak",
                "c_peak",
            ),
        ],
    )


def late_stance_damping(g: Gait) -> float:
    """The leg damper's dissipation in the second half of stance [m0 g l0].

    The re-simulation's samples from mid-stance to lift-off, weighted as the stride's
    trapezoidal rule weights them.
    """
    duty = g.duty()
    power = g.spring.damping_loss(g.sim.v[:, g.joints[LEG]], duty.speed)
    td, lo = np.cumsum(g.durations)[:2]
    late = (g.sim.mode == "stance") & (g.sim.t >= 0.5 * (td + lo))
    return float(duty.weights[late] @ power[late])


def _damping_order_row(r: Seed004Results) -> Finding:
    """The leg damper's losses under c_mech, c_el and c_loss, in order, and in late stance."""
    g = r.gaits
    d = {c: x.damping_loss for c, x in g.items()}
    late = {c: late_stance_damping(x) for c, x in g.items()}
    least = min(d, key=d.__getitem__)
    others = [c for c in g if c != "mech"]
    over_stride = d["mech"] / min(d[c] for c in others)
    over_late = late["mech"] / min(late[c] for c in others)
    return Finding.judge(
        "Damping losses are smallest under c_mech ('greatly reduced in comparison to "
        "optimizations with other cost functions, especially in the second half of "
        "stance'); c_el is a trade-off between c_loss and c_mech.",
        "Leg damper's dissipation per stride: "
        + _by_cost(r, lambda x: x.damping_loss)
        + "; in the second half of stance: "
        + _by_cost(r, late_stance_damping)
        + ".",
        [
            Check(
                f"c_mech's the smallest of every gait's: {LABELS[least]}'s {d[least]:.4g}",
                least == "mech",
                "c_mech smallest",
            ),
            Check(
                "c_mech's share of the next smallest smaller in the second half of stance "
                f"than over the stride: {over_late:.2f} against {over_stride:.2f}",
                bool(over_late < over_stride),
                "especially late in stance",
            ),
            Check(
                f"c_mech ≤ c_el ≤ c_loss: {d['mech']:.4g} ≤ {d['el']:.4g} ≤ {d['loss']:.4g}",
                d["mech"] <= d["el"] <= d["loss"],
                "c_el between",
            ),
        ],
        "'Greatly' is left to the numbers (no tolerance would be the seed's); 'especially in "
        "the second half of stance' is read as the reduction being larger there than over "
        "the stride.",
    )


def _running_reading(r: Seed004Results, cost: str, fn, target: float, what: str) -> str:
    """The 2-D stride's reading of a hopping energy claim, for a 1-D row's note.

    ``fn(c_cost, c_mech)`` of the running optima gives the percentage the seed's ``target``
    is read against; not judged (the seed states the figures on hopping).
    """
    run = r.running
    if cost not in run or "mech" not in run:
        why = (
            "the quick settings leave it out"
            if not r.settings.running
            else f"the 2-D optima of {LABELS[cost]} and c_mech were not both found"
        )
        return f"The 2-D runner's reading: not available ({why})."
    v = fn(run[cost].objective, run["mech"].objective)
    return (
        f"The 2-D runner's reading (ẋ = {r.settings.speed:g}, each stride optimized): {what} "
        f"on the strides ({LABELS[cost]} {run[cost].objective:.4g} against c_mech "
        f"{run['mech'].objective:.4g}): {v:.1f} %, which "
        + ("rounds" if rounds_to(v, target, PERCENT_STEP) else "does not round")
        + f" to the seed's {target:g}; reported, not judged: the seed states the figure on "
        "in-place hopping."
    )


def loss_on_printed(g: Gait, rho: float) -> tuple[float, float]:
    """A gait's copper losses on its best transmission [m0 g l0]: Eq. 10 unrounded, printed.

    c_loss depends on the motor constants only through j_unsc/P_max (the transmission
    free), and the c_loss optimum's gait does not depend on them at all (its cost is that
    ratio times a function of the gait), so the second is the c_loss optimum of the
    printed constants' problem.
    """
    duty = g.duty()
    return tuple(  # type: ignore[return-value]
        duty.copper_loss(duty.loss_optimal(m.motor(rho, 1.0))) for m in (scaling(), PRINTED_EQ10)
    )


def _thermal_row(r: Seed004Results) -> Finding:
    """The thermal losses' optimum over the positive mechanical work's."""
    g = r.gaits
    ratio = g["loss"].objective / g["mech"].objective
    here, printed = loss_on_printed(g["loss"], r.settings.rho)
    move = _printed_move(ratio, printed, here)
    return Finding.judge(
        "Thermal losses are about 15 % of the positive mechanical work, each cost "
        "optimized separately.",
        f"c_loss of its optimum {g['loss'].objective:.4f}, c_mech of its optimum "
        f"{g['mech'].objective:.4f}: {100 * ratio:.2f} %; on Eq. 10's printed constants "
        f"(c_mech does not depend on them) {100 * ratio * printed / here:.2f} %.",
        [_figure_check("c_loss/c_mech [%]", 100 * ratio, 15.0, PERCENT_STEP, move)],
        f"The seed's 'approximately 15 %' read to {PERCENT_STEP:g} points, the step of its "
        "round percentages (PERCENT_STEP), widened as the motor rows are by how far the "
        "number moves on Eq. 10's printed constants (the study computes them unrounded; "
        "which the seed used, it does not say). "
        + _running_reading(r, "loss", lambda lo, me: 100 * lo / me, 15.0, "c_loss/c_mech"),
    )


def el_thermal_share(g: Gait, rho: float) -> tuple[float, float]:
    """The c_el gait's copper losses on its c_el transmission, and that over its c_el."""
    motor = scaling().motor(rho, g.speeds["el"][LEG])
    loss = g.duty().copper_loss(motor)
    return loss, loss / g.costs["el"]


def _el_thermal_row(r: Seed004Results) -> Finding:
    """The thermal losses' share of the electrical work on the c_el optimum.

    Judged on the share of c_el, the paper's reading ("contribution" to the energy spent,
    which "do NOT dominate energy expenditure" is about); the readings over the c_mech
    optimum and over the c_el gait's own positive mechanical work are reported beside it.
    """
    g = r.gaits
    el = g["el"]
    loss, share = el_thermal_share(el, r.settings.rho)
    readings = (
        ("of c_el", el.costs["el"], share),
        ("of the c_mech optimum", g["mech"].objective, loss / g["mech"].objective),
        (
            "of the c_el gait's own positive mechanical work",
            el.costs["mech"],
            loss / el.costs["mech"],
        ),
    )
    off = [
        f"{what} ({100 * v:.1f} %)"
        for what, _, v in readings[1:]
        if not rounds_to(100 * v, 15.0, PERCENT_STEP)
    ]

    def outcome(v: float) -> str:
        return "rounds to 15" if rounds_to(100 * v, 15.0, PERCENT_STEP) else "does not round to 15"

    return Finding.judge(
        "Under c_el the contribution of thermal losses is only 15 %: they do NOT dominate "
        "energy expenditure.",
        f"The c_el optimum on its c_el transmission (u̇_max {el.speeds['el'][LEG]:.3f}, "
        f"ρ_mot = {r.settings.rho:g}): copper losses {loss:.4f}, c_el {el.costs['el']:.4f}. "
        "Each reading of the share: "
        + "; ".join(
            f"{what} ({of:.4f}): {100 * v:.1f} % ({outcome(v)})" for what, of, v in readings
        )
        + ".",
        [
            _rounds("the losses over c_el [%]", 100 * share, 15.0, PERCENT_STEP, ".1f", "15 %"),
            Check(
                f"they are less than half of c_el: {100 * share:.1f} %",
                share < 0.5,
                "do not dominate",
            ),
        ],
        f"15 % read to {PERCENT_STEP:g} points (PERCENT_STEP); 'dominate' as more than half "
        "of the energy spent. The verdict depends on the reading: judged on the share of "
        "c_el, the paper's, since its 'contribution' is to the electrical energy c_el "
        "measures, which the same sentence says the losses do not dominate. "
        + (
            "The other readings round to 15 too."
            if not off
            else "Read as the share " + " or ".join(off) + ", the 15 % part would fail."
        ),
    )


def _el_excess_row(r: Seed004Results) -> Finding:
    """c_el's optimum over c_mech's."""
    g = r.gaits
    excess = g["el"].objective / g["mech"].objective - 1
    return Finding.judge(
        "c_el exceeds c_mech by about 55 %.",
        f"c_el of its optimum {g['el'].objective:.4f} against c_mech's "
        f"{g['mech'].objective:.4f}: +{100 * excess:.1f} %.",
        [_rounds("c_el/c_mech − 1 [%]", 100 * excess, 55.0, PERCENT_STEP, ".1f")],
        f"The seed's 'about 55 %' read to {PERCENT_STEP:g} points, the step of its round "
        "percentages (PERCENT_STEP). "
        + _running_reading(r, "el", lambda el, me: 100 * (el / me - 1), 55.0, "c_el/c_mech − 1"),
    )


def _printed_move(value: float, on_printed: float, resimulated: float) -> float:
    """How far ``value`` moves, relatively, on Eq. 10's printed constants.

    A re-simulated quantity's ``resimulated`` against ``on_printed`` (0 where either is not
    finite).
    """
    move = on_printed / resimulated - 1
    return abs(move) if np.isfinite(move) and np.isfinite(value) else 0.0


def _figure_check(
    what: str, value: float, target: float, step: float, move: float, part: str = ""
) -> Check:
    """``value`` against the seed's ``target``, within half its printed ``step``.

    Widened by ``move`` (relative): how far the value moves on Eq. 10's printed constants.
    """
    tol = 0.5 * step + move * abs(value)
    return Check(
        f"{what} within {tol:.3g} of the seed's {target:g} (half its last printed digit "
        f"{step:g}, plus its {100 * move:.1f} % move on Eq. 10's printed constants 24, 0.6, "
        f"0.07): {value:.3g}",
        bool(np.isfinite(value) and abs(value - target) <= tol * (1 + 1e-9)),
        part,
    )


def _peak_rho_row(r: Seed004Results) -> Finding:
    """The smallest motor c_peak finds."""
    x = r.gaits["peak"]
    rho, on_printed = x.objective, smallest_motor_printed(x)
    move = _printed_move(rho, on_printed, x.costs["peak"])
    return Finding.judge(
        "c_peak reduces the motor to ρ_mot = 0.145.",
        f"ρ_mot = {rho:.3f} (u̇_max {x.max_speed:.3f}); the smallest motor of the "
        f"re-simulated gait {x.costs['peak']:.3f}, on Eq. 10's printed constants "
        f"{on_printed:.3f}; the optimum presses on: {'; '.join(x.at_bounds) or 'none'}.",
        [_figure_check("ρ_mot", rho, 0.145, 0.001, move)],
        "Eq. 10's constants are printed to one or two digits (24, 0.6, 0.07); the study "
        "computes them unrounded, and the smallest motor moves with them.",
    )


def _el_motor_row(r: Seed004Results) -> Finding:
    """The smallest motor for the c_el gait over c_peak's."""
    el, peak = r.gaits["el"], r.gaits["peak"]
    rho, rho_el = peak.objective, el.costs["peak"]
    el_printed, peak_printed = smallest_motor_printed(el), smallest_motor_printed(peak)
    ratio = rho_el / rho
    ratio_printed = el_printed / peak_printed
    fixed = smallest_motor_at(el.duty(), el.max_speed) if el.max_speed else float("nan")
    return Finding.judge(
        "The c_el gait needs ρ_mot = 0.681, 4.7 times c_peak's.",
        f"The smallest motor for the c_el gait, its transmission re-optimized (Fig. 7): "
        f"ρ_mot = {rho_el:.3f} (u̇_max {el.speeds['peak'][LEG]:.3f}), {ratio:.2f}× c_peak's "
        f"{rho:.3f}; on Eq. 10's printed constants {el_printed:.3f}, "
        f"{ratio_printed:.2f}× c_peak's gait's {peak_printed:.3f}. On the c_el gait's own "
        f"transmission, fixed (u̇_max {el.max_speed or float('nan'):.3f}): ρ_mot = "
        f"{fixed:.3f}, {fixed / rho:.2f}× c_peak's.",
        [
            _figure_check(
                "ρ_mot",
                rho_el,
                0.681,
                0.001,
                _printed_move(rho_el, el_printed, rho_el),
                "ρ_mot = 0.681",
            ),
            _figure_check(
                "the ratio",
                ratio,
                4.7,
                0.1,
                _printed_move(ratio, ratio_printed, rho_el / peak.costs["peak"]),
                "4.7 times",
            ),
        ],
        "Judged on the re-optimized transmission: Fig. 7, where the seed's figures come "
        "from, optimizes u̇_max for each gait and cost 'to obtain a truly minimal value of "
        "cost'. The fixed-transmission reading (the c_el optimum's own u̇_max, chosen for "
        f"c_el at ρ_mot = {r.settings.rho:g}) is reported beside it, not judged.",
    )


def _energy_ratios(x: Mapping[str, Gait]) -> tuple[float, float]:
    """``c_loss / c_mech`` and ``c_el / c_mech − 1`` of a set of optima."""
    return (x["loss"].objective / x["mech"].objective, x["el"].objective / x["mech"].objective - 1)


DAMPING_CLAIM = (
    "Table I: the leg spring's damping ratio ζ_l = 0.2 (the seed does not say which mass it "
    "refers to)."
)


def _damping_reading_row(r: Seed004Results, other: Mapping[str, Gait]) -> Finding:
    """The damping ratio's two readings (``other``: the whole robot's optima), not judged."""
    g = r.gaits
    here, there = _energy_ratios(g), _energy_ratios(other)
    return Finding.not_judged(
        DAMPING_CLAIM,
        f"Referred to the lower leg (b = {g['mech'].spring.damping:.3f}, pinleg's "
        f"description): c_loss/c_mech {100 * here[0]:.0f} %, c_el − c_mech "
        f"+{100 * here[1]:.0f} %"
        + (f", ρ_mot {g['peak'].objective:.3f}" if "peak" in g else "")
        + f". Referred to the whole robot (b = {other['mech'].spring.damping:.3f}): "
        f"{100 * there[0]:.0f} %, +{100 * there[1]:.0f} %"
        + (f", ρ_mot {other['peak'].objective:.3f}" if "peak" in other else "")
        + " (the seed: 15 %, +55 %, ρ_mot 0.145).",
        "Not judged: which mass ζ_l refers to is a convention the seed leaves open, not a "
        "claim; choosing the reading that fits the seed's figures best proves nothing. "
        "The study takes the lower leg (the description's); the sensitivity above shows "
        "the reading moves every energy number, since the damper dissipates most of the "
        "mechanical work.",
    )


def height_change(r: Seed004Results, cost: str = "el") -> tuple[float, float]:
    """A cost's own motion change over the height sweep, and the height it is largest at.

    The largest difference (:func:`motion_difference`) of its optimum at a swept height
    from its apex optimum (NaN, NaN without another height).
    """
    base = r.gaits[cost]
    apart = {
        h: motion_difference(x[cost], base)
        for h, x in r.sweep.items()
        if cost in x and abs(h - r.settings.apex) > 1e-9
    }
    if not apart:
        return float("nan"), float("nan")
    h = max(apart, key=apart.__getitem__)
    return apart[h], h


def _cross_evaluation_row(r: Seed004Results) -> Finding:
    """Fig. 7: each gait under every cost; how far c_el's motor motion is from the others'."""
    g = r.gaits
    own_best = {c: min(g, key=lambda a: g[a].costs[c]) for c in g}
    wrong = [
        c for c, best in own_best.items() if best != c and g[c].costs[c] > 1.001 * g[best].costs[c]
    ]
    names = list(g)
    pairs = {
        (a, b): motion_difference(g[a], g[b]) for i, a in enumerate(names) for b in names[i + 1 :]
    }
    claim = (
        "Fig. 7: each gait evaluated under every cost (the transmission, for c_peak the "
        "motor, chosen per gait and cost); the trajectories c_el produces and those of the "
        "other costs differ widely."
    )
    measured = (
        "Cost of each gait (rows: optimized for) under each cost: "
        + "; ".join(
            f"{LABELS[x]}: " + ", ".join(f"{LABELS[c]} {g[x].costs[c]:.3g}" for c in g) for x in g
        )
        + ". Under every cost its own optimum is the cheapest gait within 0.1 %"
        + (f", except {', '.join(LABELS[c] for c in wrong)}" if wrong else "")
        + ". RMS difference of the leg motor motions u(t/T) over their mean RMS: "
        + ", ".join(f"{LABELS[x]}–{LABELS[y]} {v:.2f}" for (x, y), v in pairs.items())
    )
    own, h = height_change(r) if "el" in g else (float("nan"), float("nan"))
    if not np.isfinite(own):
        return Finding.not_judged(
            claim,
            measured + ".",
            "Not judged: the threshold is c_el's own motion change over the height sweep, "
            "and no c_el optimum at another height was found; with one the study judges "
            "c_el's motion against each other cost's.",
        )
    others = [c for c in g if c != "el"]
    diff = {c: motion_difference(g["el"], g[c]) for c in others}
    return Finding.judge(
        claim,
        measured + f"; c_el's own optimum at {h:g} against at {r.settings.apex:g}: {own:.2f}.",
        [
            Check(
                f"c_el's and {LABELS[c]}'s motions differ by more than c_el's own over the "
                f"height sweep: {diff[c]:.2f} against {own:.2f}",
                diff[c] > own,
                f"c_el against {LABELS[c]}",
            )
            for c in others
        ],
        "The threshold: how much c_el's motion changes when the task changes over the "
        f"study's height sweep ({', '.join(f'{x:g}' for x in sorted(r.sweep))} l0; the "
        "seed's 1.1 to 1.3 l0, over which it finds the energetics nearly the same); a cost "
        "that moves the motion less than that does not make it differ widely. Each cost's "
        "own optimum being the cheapest under it checks the solves, not the claim: it is "
        "reported above.",
    )


def _transmission_row(speeds: Mapping[str, float], hip: Mapping[str, float]) -> Finding:
    """The leg's optimal transmissions ``{cost: u̇_max}`` and the hip's: reported.

    The abstract does not say which transmissions differ by its factor of two; the hip's
    reading is judged in the running table's last row.
    """

    def spread(x: Mapping[str, float]) -> float:
        return max(x.values()) / min(x.values())

    readings = [("the 1-D leg, c_loss, c_el and c_peak", spread(speeds))]
    no_peak = {c: v for c, v in speeds.items() if c != "peak"}
    if "peak" in speeds and len(no_peak) >= 2:
        readings.append(("the 1-D leg without c_peak", spread(no_peak)))
    if len(hip) >= 2:
        readings.append(("the 2-D hip, c_el over c_loss", hip["el"] / hip["loss"]))

    def outcome(v: float) -> str:
        return "rounds" if rounds_to(v, 2.0, 1.0) else "does not round"

    return Finding.not_judged(
        "The optimal transmissions differ by a factor of two between cost functions.",
        "Each gait under its own cost: 1-D leg "
        + ", ".join(f"{LABELS[c]} u̇_max {v:.3f}" for c, v in speeds.items())
        + (
            "; 2-D hip " + ", ".join(f"{LABELS[c]} u̇_max {v:.3f}" for c, v in hip.items())
            if hip
            else "; 2-D hip not available (the runner was not run or not solved)"
        )
        + ". Fastest over slowest: "
        + "; ".join(f"{what} {v:.2f}× ({outcome(v)} to the seed's 2)" for what, v in readings)
        + ".",
        "Not judged here: the abstract does not say which transmissions differ by its factor "
        "of two. Fig. 7 optimizes u̇_max per gait and cost for c_loss, c_el and c_peak (as "
        "the study does), and the body ties the difference in gear to the 2-D runner's hip "
        "(a low gear under c_mech and c_el, a higher one under c_loss), which the running "
        "table's last row judges; the 1-D leg's readings, with and without c_peak (whose "
        "u̇_max sizes the smallest motor, not the copper losses), are reported above.",
    )


@dataclass(frozen=True)
class Restarted:
    """A sweep point solved by continuation and again from other starts (one cost).

    Attributes:
        continued: The optimum of the continuation's starts (the neighbouring height's
            optimum and, for c_mech and c_el, the same height's c_loss optimum): the kept one,
            or the lowest where the drop's was kept.
        drop: The drop's optimum (NaN: no convergence).
        kept: The start of the optimum kept.
    """

    continued: Start
    drop: Start
    kept: str

    @property
    def continuation_best(self) -> bool:
        """Whether continuation reached the best optimum (the drop none lower)."""
        return self.kept != "drop"


def restarted(g: Gait) -> Restarted | None:
    """A sweep optimum's continuation against its restart from the drop.

    None where the drop was not a restart of a continued point (no start from a
    neighbouring height's optimum, as at the apex height, where the drop is the first start).
    """
    drop = next((x for x in g.restarts if x.start == "drop"), None)
    continued = [x for x in g.restarts if x.start != "drop" and np.isfinite(x.objective)]
    if drop is None or not any(x.start.startswith("the ") for x in g.restarts):
        return None
    if not continued:
        return None
    kept = [x for x in continued if x.start == g.start]  # continuation's, where it was kept
    return Restarted(kept[0] if kept else min(continued, key=lambda x: x.objective), drop, g.start)


def _restart_note(heights: Mapping[float, Mapping[str, Gait]]) -> tuple[str, list[float]]:
    """What the sweep's restarts from the drop found, and the heights restarted."""
    parts, done = [], []
    for h in sorted(heights):
        found = {c: restarted(g) for c, g in heights[h].items()}
        here = {c: x for c, x in found.items() if x is not None}
        if not here:
            continue
        done.append(h)
        each = "; ".join(
            f"{LABELS[c]} continuation {x.continued.objective:.4g} (from "
            f"{_start_name(x.continued.start)}), the drop "
            + (f"{x.drop.objective:.4g}" if np.isfinite(x.drop.objective) else "no convergence")
            + (
                " (the same optimum)"
                if x.continuation_best
                and np.isfinite(x.drop.objective)
                and x.drop.objective <= x.continued.objective * (1 + SAME_OPTIMUM) + SAME_OPTIMUM
                else ""
            )
            for c, x in here.items()
        )
        lower = [c for c, x in here.items() if not x.continuation_best]
        verdict = (
            "continuation's optimum is the best for every cost"
            if not lower
            else "the drop's optimum is lower for "
            + ", ".join(
                f"{LABELS[c]} (by "
                f"{100 * (1 - here[c].drop.objective / here[c].continued.objective):.2f} %)"
                for c in lower
            )
            + ": continuation had reached another local optimum there, and the row is "
            "judged on the best"
        )
        parts.append(f"At {h:g}, restarted from the drop: {each}; {verdict}.")
    return " ".join(parts), done


def _height_ratio_row(heights: Mapping[float, Mapping[str, Gait]]) -> Finding:
    """c_el / c_mech over the swept heights (``{height: {cost: Gait}}``)."""
    hs = sorted(heights)
    excess = {h: 100 * (heights[h]["el"].objective / heights[h]["mech"].objective - 1) for h in hs}
    lo, hi = min(excess.values()), max(excess.values())
    steps = np.diff([excess[h] for h in hs])
    jumps, ends = [], []
    for k, step in enumerate(steps):
        others = np.abs(np.delete(steps, k))
        if len(others) and abs(step) > 2 * float(np.median(others)) and abs(step) > 1.0:
            jumps.append(f"{hs[k]:g} to {hs[k + 1]:g} ({step:+.1f} points)")
            ends.append(hs[k + 1])
    starts = "; ".join(
        f"{h:g}: c_el from {_start(heights[h]['el'])}, c_mech from {_start(heights[h]['mech'])}"
        for h in hs
    )
    restarts, done = _restart_note(heights)
    if jumps:
        unchecked = [h for h in ends if h not in done]
        note = f"The ratio jumps from {', '.join(jumps)}" + (
            f": the point at {', '.join(f'{h:g}' for h in unchecked)} may be another local "
            "optimum, reached by continuation; restarts from other guesses are not run there."
            if unchecked
            else ": that point is the best of its restarts (below)."
        )
    elif len(steps) < 2:
        note = "One step only: the sweep cannot show whether a point jumps."
    else:
        note = "No step stands out (none above twice the others' median and a point)."

    def log_span(values: list[float]) -> float:
        logs = np.log(np.asarray(values, dtype=float))
        return float(logs.max() - logs.min())

    ratio_span = log_span([1 + excess[h] / 100 for h in hs])
    cost_span = {c: log_span([heights[h][c].objective for h in hs]) for c in ("mech", "el")}
    least = min(cost_span, key=cost_span.__getitem__)
    return Finding.judge(
        "The ratio of electrical to mechanical energy is nearly constant over hopping "
        "heights 1.1 to 1.3.",
        "c_el/c_mech − 1 (each optimized): "
        + ", ".join(f"{h:g}: +{v:.1f} %" for h, v in excess.items())
        + f" ({lo:.1f} to {hi:.1f} %); over the heights ln(c_el/c_mech) spans "
        f"{ratio_span:.3f}, ln c_mech {cost_span['mech']:.3f}, ln c_el "
        f"{cost_span['el']:.3f}. Starts: {starts}.",
        [
            Check(
                f"ln(c_el/c_mech) spans at most {INDEPENDENT:g} of what the costs' own "
                f"logarithms span over the heights ({LABELS[least]}'s {cost_span[least]:.3f}): "
                f"{ratio_span:.3f} against {INDEPENDENT * cost_span[least]:.3f}",
                ratio_span <= INDEPENDENT * cost_span[least],
            )
        ],
        f"{INDEPENDENT:g}: 'nearly constant' as for the losses' independence of the motor "
        "size (INDEPENDENT): the ratio moves by at most a tenth as much, in logarithm, as "
        "the costs it is the quotient of. " + note + (" " + restarts if restarts else ""),
    )


def findings(r: Seed004Results) -> list[Finding]:
    """The findings table, each row decided by a stated criterion."""
    s, g = r.settings, r.gaits
    mech = load("sea_hopper_1d")
    rows: list[Finding] = []
    if g:
        rows += [_paper_rule_row(r), _collocation_row(r), _convergence_row(r)]
    rows += [_conventions_row(r), _eq10_row()]
    # c_F2: momentum through the foot
    if "F2" in g:
        rows += [_momentum_row(r), _f2_accelerations_row(r)]
    else:
        rows.append(_unsolved(_MOMENTUM_CLAIM, ["c_F2"]))
    # Eq. 17-18 against the numerical c_loss optimum; Fig. 3
    if "loss" in g:
        a = loss_analysis(g["loss"], s.rho, mech)
        rows += [_eq17_row(r, a), _eq18_row(r, a), _size_row(r)]
    else:
        rows.append(_unsolved("Eq. 17-18: the analytical c_loss optimum.", ["c_loss"]))
    if not _missing(r, "loss", "el", "peak"):
        rows.append(_fig3_row(r, mech))
    # c_mech: motionless in the first half of stance, no negative work; Fig. 5; damping
    if not _missing(r, "mech", "loss", "el"):
        rows += [_idle_row(r), _negative_work_row(r), _el_negative_row(r)]
        if "peak" in g:
            rows.append(_fig5_row(r))
        rows += [_damping_order_row(r), _thermal_row(r), _el_thermal_row(r), _el_excess_row(r)]
    if not _missing(r, "peak", "el"):
        rows += [_peak_rho_row(r), _el_motor_row(r)]
    other = r.variants.get(ROBOT_DAMPING, {})
    if not _missing(r, "loss", "mech", "el") and all(c in other for c in ("loss", "mech", "el")):
        rows.append(_damping_reading_row(r, other))
    elif not r.settings.readings:
        rows.append(
            Finding.not_judged(
                DAMPING_CLAIM,
                "The whole robot's reading was not solved (quick settings: readings = False).",
                "Not judged: the quick settings solve the description's reading only; the full "
                "study solves c_loss, c_mech, c_el and c_peak again with ζ_l referred to the "
                "whole robot and reports how every energy number moves (a convention the seed "
                "leaves open, not judged there either).",
            )
        )
    # Fig. 7: the cross-evaluation
    if len(g) >= 2:
        rows.append(_cross_evaluation_row(r))
    speeds: dict[str, float] = {c: g[c].speeds[c][LEG] for c in ("loss", "el", "peak") if c in g}
    hip: dict[str, float] = {
        c: r.running[c].speeds[c]["hip"] for c in ("loss", "el") if c in r.running
    }
    if len(speeds) >= 2:
        rows.append(_transmission_row(speeds, hip))
    heights = {h: x for h, x in r.sweep.items() if "el" in x and "mech" in x}
    if len(heights) >= 2:
        rows.append(_height_ratio_row(heights))
    rows += running_findings(r)
    return rows


# -- the 2-D runner ---------------------------------------------------------------------------
def touchdown_angle(g: Gait) -> float:
    """The leg's angle from the vertical at touchdown (pitch + hip) [deg]."""
    mech = load(ROBOTS[g.dims])
    q = next(e for e in g.sim.events if e.name == "touchdown").q_minus
    return float(np.degrees(q[_index(mech, "base_pitch")] + q[_index(mech, "hip")]))


def spring_energy(g: Gait, actuator: str) -> np.ndarray:
    """An actuator spring's stored energy along the re-simulation [m0 g l0]."""
    u, _, _ = g.motions[actuator](g.sim.t)
    return g.springs[actuator].energy(g.sim.q[:, g.joints[actuator]], u)


def stance_energy(g: Gait, actuator: str = "hip") -> float:
    """A spring's mean stored energy over the middle 80 % of stance [m0 g l0]."""
    td, lo = np.cumsum(g.durations)[:2]
    inner = (g.sim.t >= td + 0.1 * (lo - td)) & (g.sim.t <= lo - 0.1 * (lo - td))
    return float(spring_energy(g, actuator)[inner].mean())


def pitch_amplitude(g: Gait) -> float:
    """Half the body's pitch range over the stride [rad]."""
    return 0.5 * float(np.ptp(g.sim.q[:, _index(load(ROBOTS[g.dims]), "base_pitch")]))


def compression_speed(g: Gait) -> float:
    """The leg's fastest compression in stance, ``max(−l̇)`` [√(g l0)].

    The leg joint is the leg's extension, so it compresses where ``l̇ < 0``; its extension
    later in stance is not a compression speed.
    """
    stance = g.sim.mode == "stance"
    return float(max(0.0, -g.sim.v[stance, g.joints[LEG]].min()))


def motor_amplitude(g: Gait, actuator: str = LEG) -> float:
    """The range of an actuator's motor position over the stride [l0 or rad]."""
    return float(np.ptp(g.motions[actuator](g.sim.t)[0]))


def motion_correlation(a: Gait, b: Gait, samples: int = 400) -> float:
    """The correlation of two gaits' leg motor motions over the stride (t/T, from the apex)."""
    s = np.arange(samples) / samples
    return float(np.corrcoef(a.motion(s * a.period)[0], b.motion(s * b.period)[0])[0, 1])


#: The claims of the 2-D analysis, in the table's order.
_RUNNING_CLAIMS = (
    "From in-place hopping to running at ẋ = 1 the cost rises 2.5-fold, equally for "
    "c_loss, c_mech and c_el.",
    "The increase comes mostly from the prismatic leg.",
    "The leg's excitation is qualitatively that of hopping, its amplitude almost doubled.",
    "Leg compression speed rises by up to 50 %; damping losses double and make most of "
    "the mechanical losses.",
    "The leg hits the ground at an angle of attack of about 30°.",
    "Only c_loss stores energy in the hip spring; c_mech and c_el use the hip SEA as a "
    "force source, and c_loss's stored energy pitches the body by over 0.15 rad.",
    "The hip's optimal transmissions differ: a low gear (fast) under c_mech and c_el, a "
    "higher one under c_loss.",
)
#: What the full study measures for each claim of :data:`_RUNNING_CLAIMS`.
_RUNNING_MEASURES = (
    "each cost's running optimum over its hopping one",
    "the leg actuator's share of each cost's increase from hopping to running",
    "the leg motor's range running over hopping and the correlation of the two motions",
    "the peak leg compression speed and the leg damper's loss running over hopping, and "
    "the dampers' share of c_mech",
    "the leg's angle from the vertical at touchdown",
    "the hip spring's mean stored energy in stance under each cost and the body's pitch amplitude",
    "the hip's optimal transmission under c_el and under c_loss",
)


#: The step of the seed's "2.5fold" rise: its last printed digit.
RISE_STEP = 0.1


def _running_cost_row(
    run: Mapping[str, Gait], hop1: Mapping[str, Gait], costs: list[str]
) -> Finding:
    """Each cost's running optimum over its hopping one."""
    ratio = {c: run[c].objective / hop1[c].objective for c in costs}
    return Finding.judge(
        _RUNNING_CLAIMS[0],
        "Running over hopping, each optimized: "
        + ", ".join(
            f"{LABELS[c]} {run[c].objective:.4g} / {hop1[c].objective:.4g} = {ratio[c]:.2f}×"
            for c in costs
        )
        + ".",
        [_rounds(f"{LABELS[c]}'s rise", ratio[c], 2.5, RISE_STEP, ".2f", LABELS[c]) for c in costs]
        + [
            Check(
                f"the rises within one printed step {RISE_STEP:g} of one another: "
                f"{min(ratio.values()):.2f} to {max(ratio.values()):.2f}",
                max(ratio.values()) - min(ratio.values()) <= RISE_STEP * (1 + 1e-9),
                "equally for all three",
            )
        ],
        f"The seed's '2.5fold' read to its last printed digit ({RISE_STEP:g}); 'equally' as "
        "the rises differing by no more than that step. Each stride starts from its cost's "
        "1-D optimum"
        + "".join(
            f"; {LABELS[c]}'s again from "
            + ", ".join(f"{x.start} ({x.objective:.4g})" for x in run[c].restarts[1:])
            + f", the best kept ({run[c].start})"
            for c in costs
            if len(run[c].restarts) > 1
        )
        + ".",
    )


def _running_leg_share_row(
    run: Mapping[str, Gait], hop1: Mapping[str, Gait], costs: list[str]
) -> Finding:
    """The leg actuator's part of each cost's increase from hopping to running."""
    share = {
        c: (run[c].actuator_costs[LEG][c] - hop1[c].costs[c]) / (run[c].costs[c] - hop1[c].costs[c])
        for c in costs
    }
    return Finding.judge(
        _RUNNING_CLAIMS[1],
        "The leg's part of the increase (re-simulated costs): "
        + ", ".join(f"{LABELS[c]} {100 * share[c]:.0f} %" for c in costs)
        + ".",
        [
            Check(
                f"more than half of the increase the leg's: {100 * share[c]:.0f} %",
                share[c] > 0.5,
                LABELS[c],
            )
            for c in costs
        ],
    )


def _running_amplitude_row(
    run: Mapping[str, Gait], hop1: Mapping[str, Gait], costs: list[str]
) -> Finding:
    """The leg motor's range running over hopping, and how alike the two motions are."""
    amp = {c: motor_amplitude(run[c]) / motor_amplitude(hop1[c]) for c in costs}
    alike = {c: motion_correlation(run[c], hop1[c]) for c in costs}
    checks: list[Check] = []
    for c in costs:
        checks += [
            Check(
                f"the motions' correlation at least 0.9: {alike[c]:.2f}", alike[c] >= 0.9, LABELS[c]
            ),
            _rounds("the range running over hopping", amp[c], 2.0, 1.0, ".2f", LABELS[c]),
        ]
    return Finding.judge(
        _RUNNING_CLAIMS[2],
        "Leg motor range, running over hopping: "
        + ", ".join(f"{LABELS[c]} {amp[c]:.2f}×" for c in costs)
        + "; correlation of the running and hopping motions over t/T: "
        + ", ".join(f"{LABELS[c]} {alike[c]:.2f}" for c in costs)
        + ".",
        checks,
        "'Almost doubled' read to 1 (the step of 'double'); 'qualitatively that of hopping' "
        "as a correlation of 0.9.",
    )


def _running_damping_row(
    run: Mapping[str, Gait], hop1: Mapping[str, Gait], costs: list[str]
) -> Finding:
    """The leg's compression speed and damping losses running over hopping."""
    speed = {c: compression_speed(run[c]) / compression_speed(hop1[c]) for c in costs}
    damp = {c: run[c].damping_loss / hop1[c].damping_loss for c in costs}
    part = {c: sum(run[c].damping_losses.values()) / run[c].costs["mech"] for c in costs}
    checks = [
        _rounds(
            f"{LABELS[c]}'s speed ratio",
            speed[c],
            1.5,
            PERCENT_STEP / 100,
            ".3f",
            "compression speed",
        )
        for c in costs
    ]
    checks += [
        _rounds(f"{LABELS[c]}'s damping ratio", damp[c], 2.0, 1.0, ".2f", "damping doubles")
        for c in costs
    ]
    checks += [
        Check(
            f"{LABELS[c]}'s damping losses above half its positive mechanical work: "
            f"{100 * part[c]:.0f} %",
            part[c] > 0.5,
            "most of the losses",
        )
        for c in costs
    ]
    return Finding.judge(
        _RUNNING_CLAIMS[3],
        "Running over hopping, peak leg compression speed −l̇ in stance: "
        + ", ".join(f"{LABELS[c]} {speed[c]:.2f}×" for c in costs)
        + "; leg damping loss: "
        + ", ".join(f"{LABELS[c]} {damp[c]:.2f}×" for c in costs)
        + "; damping over positive mechanical work in running: "
        + ", ".join(f"{LABELS[c]} {100 * part[c]:.0f} %" for c in costs)
        + ".",
        checks,
        f"'Up to 50 %' read to {PERCENT_STEP:g} points, the step of the seed's round "
        "percentages (PERCENT_STEP); 'double' to 1.",
    )


def _running_angle_row(run: Mapping[str, Gait], costs: list[str]) -> Finding:
    """The leg's angle of attack at touchdown."""
    angle = {c: touchdown_angle(run[c]) for c in costs}
    return Finding.judge(
        _RUNNING_CLAIMS[4],
        "Leg angle from the vertical at touchdown: "
        + ", ".join(f"{LABELS[c]} {angle[c]:.1f}°" for c in costs)
        + ".",
        [_rounds("|angle| [°]", abs(angle[c]), 30.0, 10.0, ".1f", LABELS[c]) for c in costs],
        "The seed's 'about 30°' read to 10°.",
    )


def _running_hip_spring_row(run: Mapping[str, Gait], costs: list[str]) -> Finding:
    """The hip spring's stored energy and the body's pitch in running."""
    energy = {c: float(spring_energy(run[c], "hip").max()) for c in costs}
    held = {c: stance_energy(run[c]) for c in costs}
    pitch = {c: pitch_amplitude(run[c]) for c in costs}
    others = [held[c] for c in costs if c != "loss"]
    stores = "loss" in held and bool(others) and held["loss"] >= 3 * max(others)
    return Finding.judge(
        _RUNNING_CLAIMS[5],
        "Mean energy in the hip spring over the middle 80 % of stance: "
        + ", ".join(f"{LABELS[c]} {held[c]:.3g}" for c in costs)
        + "; its peak over the stride: "
        + ", ".join(f"{LABELS[c]} {energy[c]:.3g}" for c in costs)
        + "; pitch amplitude: "
        + ", ".join(f"{LABELS[c]} {pitch[c]:.3f} rad" for c in costs)
        + ".",
        [
            Check(
                "c_loss's mean stance energy at least 3× every other cost's: "
                f"{held.get('loss', float('nan')):.3g} against "
                f"{max(others) if others else float('nan'):.3g}",
                stores,
                "only c_loss stores",
            ),
            Check(
                "c_loss's pitch amplitude (half the pitch range, the seed's word "
                f"'amplitude') over 0.15 rad: {pitch.get('loss', float('nan')):.3f}",
                pitch.get("loss", 0.0) > 0.15,
                "pitch",
            ),
        ],
        "The seed: the others compress the hip spring only around touchdown and lift-off. "
        "Read as the peak-to-peak range instead, c_loss's pitch is "
        f"{2 * pitch.get('loss', float('nan')):.3f} rad, "
        + ("also below" if 2 * pitch.get("loss", 0.0) <= 0.15 else "over")
        + " 0.15 rad.",
    )


def _running_hip_gear_row(hip: Mapping[str, float]) -> Finding:
    """The hip's best transmissions ``{cost: u̇_max}`` under c_el and c_loss."""
    spread = hip["el"] / hip["loss"]
    return Finding.judge(
        _RUNNING_CLAIMS[6],
        f"The hip's best u̇_max, each gait under its own cost: c_el {hip['el']:.3f}, "
        f"c_loss {hip['loss']:.3f} ({spread:.2f}×).",
        [
            Check(
                f"c_el's hip geared faster than c_loss's: {spread:.2f}×",
                spread > 1,
                "lower gear under c_el",
            ),
            _rounds("the ratio", spread, 2.0, 1.0, ".2f", "the abstract's factor of two"),
        ],
        "c_mech has no motor model, hence no transmission.",
    )


def running_findings(r: Seed004Results) -> list[Finding]:
    """The rows of the 2-D analysis (or why they are not judged)."""
    run, hop1 = r.running, r.gaits
    costs = [c for c in RUNNING_COSTS if c in run and c in hop1]
    if not costs:
        if not r.settings.running:
            measured = "The 2-D runner was not run (the quick settings: running = False)."
            why = (
                "Not judged: the quick settings leave the 2-D runner out; the full study "
                f"(pinleg study seed004) optimizes the planar runner at ẋ = "
                f"{r.settings.speed:g} under c_loss, c_mech and c_el, each from its 1-D "
                "optimum, and measures {}."
            )
        else:
            measured = "No 2-D optimum was found (the first row lists the failures)."
            why = "Not judged: no 2-D optimum converged; with one the study measures {}."
        return [
            Finding.not_judged(c, measured, why.format(m))
            for c, m in zip(_RUNNING_CLAIMS, _RUNNING_MEASURES, strict=True)
        ]
    rows = [
        _running_cost_row(run, hop1, costs),
        _running_leg_share_row(run, hop1, costs),
        _running_amplitude_row(run, hop1, costs),
        _running_damping_row(run, hop1, costs),
        _running_angle_row(run, costs),
        _running_hip_spring_row(run, costs),
    ]
    hip = {c: run[c].speeds[c]["hip"] for c in costs if c in ("loss", "el")}
    if len(hip) == 2:
        rows.append(_running_hip_gear_row(hip))
    else:
        rows.append(
            Finding.not_judged(
                _RUNNING_CLAIMS[6],
                "The 2-D optima of c_el and c_loss were not both found.",
                f"Not judged: it needs both; the study measures {_RUNNING_MEASURES[6]}.",
            )
        )
    return rows


# -- figures, data, animation ---------------------------------------------------------------
def _stride(ax, g: Gait, y: np.ndarray, label: str) -> None:
    """Plot over the stride t/T, marking touchdown and lift-off on the curve."""
    x = g.sim.t / g.period
    (line,) = ax.plot(x, y, lw=1.0, label=label)
    for e in g.sim.events:
        k = int(np.searchsorted(g.sim.t, e.t))
        ax.plot(x[k], y[k], "|", color=line.get_color(), ms=10)


def _panels(fig, axes, titles, path: Path, files: list[Path]) -> None:
    """Title the 2×2 panels over the stride, add legends and save."""
    for ax, name in zip(axes.flat, titles, strict=True):
        ax.set_title(name, fontsize=9)
        ax.legend(fontsize=7)
    for ax in axes[1]:
        ax.set_xlabel("t / T (apex to apex; ticks: touchdown, lift-off)")
    save_figure(fig, path, files)


def _heat_map(
    gaits: Mapping[str, Gait], columns, title: str, path: Path, files: list[Path]
) -> None:
    """Fig. 7: each gait (rows) under each cost (columns).

    Shaded by the ratio to the column's best, the best transmissions in parentheses.
    """
    import matplotlib.pyplot as plt

    names = list(gaits)
    values = np.array([[gaits[a].costs[c] for c in columns] for a in names])
    rel = values / values.min(axis=0)
    fig, ax = plt.subplots(figsize=(7, 0.6 + 0.75 * len(names)))
    ax.imshow(np.log(rel), cmap="viridis_r", aspect="auto")
    for i, a in enumerate(names):
        for j, c in enumerate(columns):
            sp = [v for v in gaits[a].speeds.get(c, {}).values() if np.isfinite(v)]
            note = "\n(" + ", ".join(f"{v:.2f}" for v in sp) + ")" if sp else ""
            ax.text(
                j,
                i,
                f"{values[i, j]:.3g}{note}",
                ha="center",
                va="center",
                fontsize=7,
                color="white" if rel[i, j] > 2 else "black",
            )
    ax.set_xticks(range(len(columns)), [LABELS[c] for c in columns])
    ax.set_yticks(range(len(names)), [f"optimized for {LABELS[a]}" for a in names])
    ax.set_title(title, fontsize=9)
    save_figure(fig, path, files)


def write(r: Seed004Results, out: Path) -> list[Path]:
    """Figures (the seed's Fig. 2-5 and 7 for the 1-D hop, the height sweep), data, findings."""
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    mech = load("sea_hopper_1d")
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.5), sharex=True)
    for c, g in r.gaits.items():
        if c == "F2":  # an order of magnitude off every scale: its numbers are in the table
            continue
        d = g.duty()
        u, ud, _ = g.motion(g.sim.t)
        _stride(axes[0, 0], g, u, LABELS[c])
        _stride(axes[0, 1], g, loss_analysis(g, r.settings.rho, mech).active, LABELS[c])
        _stride(axes[1, 0], g, g.spring.damping_loss(g.sim.v[:, g.joints[LEG]], ud), LABELS[c])
        _stride(axes[1, 1], g, d.load * d.speed, LABELS[c])
    _panels(
        fig,
        axes,
        (
            "motor position u [l0] (Fig. 4a)",
            "active acceleration ü_act [g] (Fig. 3)",
            "damping loss b (u̇ − l̇)² [m0 g √(g l0)] (Fig. 4b)",
            "motor power F_l u̇ [m0 g √(g l0)] (Fig. 5)",
        ),
        out / "hop_profiles.png",
        files,
    )
    if r.gaits:
        _heat_map(
            r.gaits,
            COSTS,
            "Fig. 7, 1-D: each gait under each cost (u̇_max)",
            out / "cross_evaluation.png",
            files,
        )
    fig, ax = plt.subplots(figsize=(5, 3.5))
    hs = [h for h, x in r.sweep.items() if "el" in x and "mech" in x]
    ax.plot(
        hs,
        [r.sweep[h]["el"].objective / r.sweep[h]["mech"].objective for h in hs],
        "o-",
        label="c_el / c_mech",
    )
    ax.plot(
        [h for h in hs if "loss" in r.sweep[h]],
        [
            r.sweep[h]["loss"].objective / r.sweep[h]["mech"].objective
            for h in hs
            if "loss" in r.sweep[h]
        ],
        "s-",
        label="c_loss / c_mech",
    )
    ax.set_xlabel("hopping height [l0]")
    ax.legend(fontsize=7)
    save_figure(fig, out / "heights.png", files)
    if r.running:
        files.extend(_running_figures(r, out))
    arrays: dict[str, np.ndarray] = {"costs": np.array(COSTS)}
    for c, g in r.running.items():
        arrays[f"running_{c}_t"], arrays[f"running_{c}_q"] = g.sim.t, g.sim.q
        arrays[f"running_{c}_tau"] = g.sim.tau_act
        arrays[f"running_{c}_evaluated"] = np.array([g.costs[k] for k in COSTS])
    for c, g in r.gaits.items():
        arrays[f"{c}_t"], arrays[f"{c}_q"], arrays[f"{c}_v"] = g.sim.t, g.sim.q, g.sim.v
        arrays[f"{c}_force"] = g.sim.tau_act[:, 0]
        arrays[f"{c}_fourier"] = np.column_stack([g.motion.sine, g.motion.cosine])
        arrays[f"{c}_durations"] = g.durations
        arrays[f"{c}_evaluated"] = np.array([g.costs[k] for k in COSTS])
    return save_results(out, "seed004", arrays, findings(r), files)


def _running_figures(r: Seed004Results, out: Path) -> list[Path]:
    """Fig. 6 (leg and hip motors, the hip spring's energy, the pitch) and the 2-D Fig. 7."""
    import matplotlib.pyplot as plt

    files: list[Path] = []
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.5), sharex=True)
    mech = load(ROBOTS[2])
    for c, g in r.running.items():
        _stride(axes[0, 0], g, g.motions[LEG](g.sim.t)[0], f"{LABELS[c]} running")
        if c in r.gaits:
            h = r.gaits[c]
            axes[0, 0].plot(
                h.sim.t / h.period, h.motion(h.sim.t)[0], "--", lw=0.8, label=f"{LABELS[c]} hopping"
            )
        _stride(axes[0, 1], g, g.motions["hip"](g.sim.t)[0], LABELS[c])
        _stride(axes[1, 0], g, spring_energy(g, "hip"), LABELS[c])
        _stride(axes[1, 1], g, g.sim.q[:, _index(mech, "base_pitch")], LABELS[c])
    _panels(
        fig,
        axes,
        (
            "leg motor u_l [l0] (Fig. 6a)",
            "hip motor u_α [rad]",
            "hip spring energy [m0 g l0] (Fig. 6b)",
            "body pitch [rad]",
        ),
        out / "running_profiles.png",
        files,
    )
    _heat_map(
        r.running,
        [c for c in COSTS if c != "peak"],
        "Fig. 7, running: each gait under each cost (u̇_max per actuator)",
        out / "running_cross_evaluation.png",
        files,
    )
    return files


def animation(r: Seed004Results) -> Animation | None:
    """Three strides of the c_el runner (the seed's most faithful energy cost), or hop."""
    g = r.running.get("el") or r.gaits.get("el") or next(iter(r.gaits.values()), None)
    if g is None:
        return None
    mech = load(ROBOTS[g.dims])
    dt = 1.0 / 60.0
    idx = g.sim.at(np.arange(0.0, g.period, dt))
    q = np.tile(g.sim.q[idx], (3, 1))
    if g.dims == 2:  # the runner moves on by a stride's length each stride
        i_x = _index(mech, "base_x")
        q[:, i_x] += np.repeat(np.arange(3), len(idx)) * (g.sim.q[-1, i_x] - g.sim.q[0, i_x])
    stance = np.tile(g.sim.mode[idx] == "stance", 3)
    return Animation(
        ROBOTS[g.dims], q, dt, stance={"foot": stance}, tau_act=np.tile(g.sim.tau_act[idx], (3, 1))
    )


STUDY = Study(
    "seed004",
    "004",
    "sea_hopper",
    *describe(__doc__),
    settings=Settings,
    run=run,
    write=write,
    findings=findings,
    animation=animation,
    typical=270,  # s, measured on the 2-core machine (in a report beside the others)
)
