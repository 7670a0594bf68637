"""Design study of the whole hybrid quadruped: a trot optimised for its hydraulic supply.

Seed 000 prescribes each leg's foot path in the hip frame under an assumed stance force and
sizes nothing; pinleg's extension asks what the whole robot needs. On ``hybrid_quadruped``
(free-flyer, four legs of six loops each, twelve cylinders):

1. the prescribed gait, as seed 000's study reads it: one leg (``hybrid_quadruped_leg``)
   on the seed's straight-walking path (step 200 mm, lift 60 mm, period 1 s, duty 0.5)
   under its 1200 N stance force, sized (:func:`pinleg.analysis.size_actuators`): the
   supply pressure it needs, its supply energy and its peak cylinder forces;
2. the same foot path as a flight-free trot of the whole robot (diagonal pairs half a
   cycle apart, the body at the path's speed, every configuration assembled on its loops):
   the trot's guess, and the supply energy its motion takes;
3. the trot found by direct collocation (:mod:`pinleg.optimize`): half a cycle on the
   diagonal pair FL + HR, the other pair's inelastic impact and the left-right mirror
   (:func:`pinleg.dynamics.mirror_twins`) closing the cycle, the step and the lift of the
   prescribed gait, friction ``μ = 0.7``, minimising the energy a constant-pressure supply
   at the prescribed gait's pressure spends (:func:`pinleg.optimize.terms.hydraulic_supply`,
   which also bounds every cylinder's force by what that pressure can push or pull);
   IPOPT's L-BFGS from the prescribed trot, then Newton steps on the exact Hessian to
   verify the optimum;
4. the optimum re-simulated (:func:`pinleg.dynamics.simulate_hybrid`, error-controlled)
   from its first state under its own cylinder forces plus a stiff servo about its cylinder
   motions, to the swing pair's touchdown;
5. a findings table: the re-simulation judged, the forces and supply energy against the
   prescribed gait's reported (pinleg's own findings: the seed makes no claim about them).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from pinleg import dynamics as dyn
from pinleg import gait
from pinleg import kinematics as kin
from pinleg import optimize as opt
from pinleg.analysis.run import GaitResult, run_gait
from pinleg.analysis.sizing import MPA, Sizing, size_actuators
from pinleg.exceptions import OptimizationFailed
from pinleg.model.loader import load
from pinleg.model.mechanism import Mechanism
from pinleg.model.registry import bundled
from pinleg.studies.base import Animation, Study, describe
from pinleg.studies.findings import Check, Finding, save_figure, save_results

ROBOT = "hybrid_quadruped"
LEG = "hybrid_quadruped_leg"
#: The left-right twins of the robot's joints (FL onto FR, HL onto HR).
TWINS = {"FL_": "FR_", "HL_": "HR_"}
#: The diagonal pair held in the transcribed half cycle, and the pair that swings.
STANCE = ("FL_foot", "HR_foot")
SWING = ("FR_foot", "HL_foot")
#: The kinds of cylinder, each leg's actuators by suffix.
KINDS = ("cyl2", "cyl4", "cyl8")
#: IPOPT's stop for L-BFGS, which on the supply cost's flow slacks can creep (objective
#: changes of 1e-5 per iteration for hundreds of iterations): the objective's relative change
#: below ``Settings.creep`` over 15 iterations, with the constraints held to 1e-8 (IPOPT's
#: "acceptable level"); the exact Hessian's Newton steps then verify the optimum.
CREEP = {
    "acceptable_tol": 1e3,
    "acceptable_iter": 15,
    "acceptable_constr_viol_tol": 1e-8,
    "acceptable_compl_inf_tol": 1e-6,
}


@dataclass(frozen=True)
class Settings:
    """The study's parameters.

    Attributes:
        nodes: Collocation intervals of the half cycle (trapezoidal).
        step: The foot's stroke relative to the hip [m] (seed 000's straight walk).
        lift: Swing height [m] (the prescribed gait's, and the trot's clearance at mid-swing).
        period: Gait cycle [s].
        duty: Stance fraction [1].
        mu: Friction coefficient of the ground.
        samples: Samples of the prescribed one-leg cycle.
        creep: L-BFGS stops at the acceptable level when the objective changes by less than
            this (relative) per iteration over 15 iterations.
        iterations: Most L-BFGS iterations.
        polish: Most exact-Hessian iterations after L-BFGS (0: none, L-BFGS's point stands).
        servo: Stiffness [N/m] and damping [N·s/m] of the re-simulation's servo about the
            optimised cylinder motions.
        position_tol: The re-simulated base position at touchdown within this of the
            optimised one [m] (a foot-placement error a stance controller corrects in a step).
        attitude_tol: Its attitude within this [deg].
    """

    nodes: int = 6
    step: float = 0.2
    lift: float = 0.06
    period: float = 1.0
    duty: float = 0.5
    mu: float = 0.7
    samples: int = 120
    creep: float = 1e-5
    iterations: int = 3000
    polish: int = 60
    servo: tuple[float, float] = (1e6, 2e4)
    position_tol: float = 0.01
    attitude_tol: float = 1.0

    @classmethod
    def quick(cls) -> Settings:
        """A coarse run: a check that the study runs, in seconds.

        Two intervals, 100 L-BFGS iterations and no Newton steps: its trot is not converged.
        """
        return cls(nodes=2, samples=40, iterations=100, polish=0)


@dataclass(frozen=True)
class Solve:
    """One IPOPT run of the study: what it minimised, how, and how it ended.

    Attributes:
        name: What the run was.
        objective: Its final objective [J] (supply energy plus the small effort term).
        iterations: IPOPT iterations.
        seconds: Wall time [s].
        status: IPOPT's status (0 converged, 1 acceptable level, negative: stopped short).
        method: How its steps were made (:attr:`~pinleg.optimize.nlp.Solution.method`).
        violation: Largest constraint or bound violation at its end [m, rad, N, ...].
    """

    name: str
    objective: float
    iterations: int
    seconds: float
    status: int
    method: str
    violation: float


@dataclass(frozen=True)
class Design001Results:
    """What the study computed.

    Attributes:
        settings: The settings.
        actuators: The robot's actuators.
        prescribed: The prescribed gait on one leg (a cycle).
        sizing: Its sizing: supply pressure, supply energy, peak forces.
        guess_supply: The supply energy of the prescribed path as a trot of the whole robot,
            half a cycle [J].
        t: The optimised half cycle's sample times [s].
        q: Its configurations ``(N + 1, nq)``.
        v: Its velocities ``(N + 1, nv)``.
        tau: Its cylinder forces ``(N + 1, n_act)`` [N].
        supply: Its supply energy, half a cycle [J].
        solves: The IPOPT runs in order.
        sim_t: The re-simulation's times [s].
        sim_q: Its configurations.
        touchdown: The re-simulated touchdown time [s] (NaN: none).
        base_error: The re-simulated base position's error at touchdown [m] ``(3,)``.
        attitude_error: Its attitude error there [deg].
        swing_heights: The swing feet's heights at the re-simulated touchdown [m].
        findings: The findings table.
    """

    settings: Settings
    actuators: tuple[str, ...]
    prescribed: GaitResult
    sizing: Sizing
    guess_supply: float
    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    tau: np.ndarray
    supply: float
    solves: tuple[Solve, ...]
    sim_t: np.ndarray
    sim_q: np.ndarray
    touchdown: float
    base_error: np.ndarray
    attitude_error: float
    swing_heights: np.ndarray
    findings: list[Finding] = field(default_factory=list)

    @property
    def pressure(self) -> float:
        """The supply pressure the trot is optimised at: the prescribed gait's [Pa]."""
        return self.sizing.supply_pressure

    def kind_peaks(self) -> dict[str, tuple[float, float]]:
        """Per kind of cylinder: the prescribed leg's peak and the trot's (over its legs) [N]."""
        out = {}
        for kind in KINDS:
            k = self.sizing.actuators.index(kind)
            cols = [i for i, a in enumerate(self.actuators) if a.endswith(kind)]
            out[kind] = (
                float(self.sizing.peak_force[k]),
                float(np.abs(self.tau[:, cols]).max()),
            )
        return out


def _transcription(m: Mechanism, s: Settings, pressure: float, relabel) -> opt.Transcription:
    """The half cycle on FL + HR, closed by the other pair's impact and the mirror.

    It minimises the supply energy at ``pressure`` (a small effort term steadies the
    cylinders that do not flow).
    """
    half = s.period * s.duty
    t = opt.Transcription(
        m,
        [opt.Phase("trot", STANCE, s.nodes, half)],
        cycle=opt.ImpactJoin(SWING, relabel),
        free=["root_joint:x"],
    )
    opt.terms.hydraulic_supply(t, pressure)
    opt.terms.effort(t, weight=1e-6)
    opt.terms.displacement(t, "root_joint:x", s.step / s.duty * half / s.period)
    opt.terms.friction_cone(t, s.mu)
    for foot in SWING:
        opt.terms.clearance(t, "trot", foot, s.lift)
    return t


def _prescribed_trot(m: Mechanism, s: Settings, fractions: np.ndarray) -> tuple:
    """The prescribed foot path as a trot: ``(q, v)`` at the half cycle's sample fractions.

    FL + HR in stance over the half cycle (the path's second half), the body at the path's
    speed and height, FL's foot at the world origin at the start, every pose assembled.
    """
    height = bundled(LEG).gait["stance_height"]
    legs = gait.trot(s.step, s.lift, period=s.period, duty=s.duty, height=height, feet=m.feet)
    paths = legs.legs()
    hips = {
        f: m.model.jointPlacements[m.model.getJointId(f.split("_")[0] + "_abad")].translation
        for f in m.feet
    }
    half = s.period * s.duty
    times = s.period - half + half * fractions
    speed = s.step / s.duty / s.period
    qs, q, origin = [], m.q0.copy(), None
    for tk in times:
        base = np.array([speed * (tk - times[0]), 0.0, -height])
        targets = {f: base + hips[f] + paths[f].sample(np.array([tk])).p[0] for f in m.feet}
        if origin is None:
            origin = targets[STANCE[0]][:2].copy()
        for f in targets:
            targets[f][:2] -= origin
        q = q.copy()
        q[:3], q[3:7] = base, (0.0, 0.0, 0.0, 1.0)
        q[:2] -= origin
        q = kin.assemble(m, targets=targets, q_guess=q)
        qs.append(q)
    tk = half * fractions
    vs = [
        pin.difference(m.model, qs[max(k - 1, 0)], qs[min(k + 1, len(qs) - 1)])
        / (tk[min(k + 1, len(qs) - 1)] - tk[max(k - 1, 0)])
        for k in range(len(qs))
    ]
    return np.array(qs), np.array(vs)


def _guess(t: opt.Transcription, qs: np.ndarray, vs: np.ndarray) -> None:
    """The prescribed trot as the guess, completed (inputs, impact, slacks)."""
    p, pv = t.problem, t.vars["trot"]
    for x, q in zip(pv.q, qs, strict=True):
        p.set_guess(x, q)
    for x, v in zip(pv.v, vs, strict=True):
        p.set_guess(x, v)
    t.guess_inputs()
    t.guess_impacts()
    opt.terms.guess_slacks(t)


def _solve(name: str, problem, options: dict, warm=None) -> tuple[opt.Solution, Solve]:
    """One IPOPT run; one that stops short is kept with its status (the findings say so)."""
    started = time.perf_counter()
    try:
        sol = opt.solve(problem, options=options, warm=warm)
    except OptimizationFailed as failed:
        sol = failed.solution  # type: ignore[assignment]
    return sol, Solve(
        name,
        sol.objective,
        sol.iterations,
        time.perf_counter() - started,
        sol.status,
        sol.method,
        sol.violation,
    )


def _resimulate(m: Mechanism, s: Settings, tr: dict) -> tuple:
    """The optimum under its own forces plus a servo, to the swing pair's touchdown."""
    aq, av = np.asarray(m.actuated_q), np.asarray(m.actuated_v)
    ts, half = tr["t"], float(tr["t"][-1])
    kp, kd = s.servo

    def at(x: np.ndarray, tt: float) -> np.ndarray:
        return np.array([np.interp(tt, ts, col) for col in x.T])

    def law(tt: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        tt = min(tt, half)
        return (
            at(tr["tau"], tt)
            + kp * (at(tr["q"][:, aq], tt) - q[aq])
            + kd * (at(tr["v"][:, av], tt) - v[av])
        )

    def touchdown(tt: float, q: np.ndarray, v: np.ndarray) -> float:
        # the swing feet start on the ground: their height is a guard after mid-swing only
        low = min(kin.foot_position(m, q, f)[2] for f in SWING)
        return max(low, 0.5 * half - tt)

    modes = {"trot": dyn.Mode(STANCE, (dyn.Transition("touchdown", touchdown, None),))}
    sim = dyn.simulate_hybrid(
        m, modes, "trot", tr["q"][0], tr["v"][0], duration=1.5 * half, dt=half / 40, law=law
    )
    end = sim.q[-1]
    hit = float(sim.events[0].t) if sim.events else float("nan")
    diff = pin.difference(m.model, tr["q"][-1], end)
    return (
        sim,
        hit,
        end[:3] - tr["q"][-1][:3],
        float(np.degrees(np.linalg.norm(diff[3:6]))),
        np.array([kin.foot_position(m, end, f)[2] for f in SWING]),
    )


def run(settings: Settings | None = None, processes: int | None = None) -> Design001Results:
    """Run the study (one process: the solves are sequential)."""
    s = settings or Settings()
    leg = load(LEG)
    defaults = bundled(LEG).gait
    path = gait.straight_walk(
        s.step, s.lift, period=s.period, duty=s.duty, height=defaults["stance_height"]
    ).leg
    force = tuple(float(f) for f in defaults["stance_force"])
    prescribed = run_gait(leg, path, stance_force=force, samples=s.samples)
    sizing = size_actuators(leg, prescribed)
    m = load(ROBOT)
    relabel = dyn.mirror_twins(m, TWINS)
    supply = _transcription(m, s, sizing.supply_pressure, relabel)
    qs, vs = _prescribed_trot(m, s, supply.vars["trot"].fractions)
    _guess(supply, qs, vs)
    guess_supply = supply.problem.objective(supply.problem.guess)
    solves = []
    sol, info = _solve(
        "supply energy, L-BFGS from the prescribed trot",
        supply.problem,
        {
            "hessian_approximation": "limited-memory",
            "acceptable_obj_change_tol": s.creep,
            "max_iter": s.iterations,
            **CREEP,
        },
    )
    solves.append(info)
    if s.polish:
        polished, info = _solve(
            "supply energy, exact Hessian from there",
            supply.problem,
            {"hessian_approximation": "exact", "max_iter": s.polish},
            warm=sol,
        )
        solves.append(info)
        if polished.success or not sol.success:
            sol = polished  # else L-BFGS's point stands (the findings say which)
    tr = supply.trajectory(sol.values, "trot")
    sim, hit, base_error, attitude, heights = _resimulate(m, s, tr)
    energy = _supply_energy(m, sizing.supply_pressure, tr, supply.vars["trot"].weights)
    out = Design001Results(
        s,
        tuple(m.actuators),
        prescribed,
        sizing,
        float(guess_supply),
        np.asarray(tr["t"]),
        np.asarray(tr["q"]),
        np.asarray(tr["v"]),
        np.asarray(tr["tau"]),
        energy,
        tuple(solves),
        sim.t,
        sim.q,
        hit,
        base_error,
        attitude,
        heights,
    )
    return Design001Results(**{**out.__dict__, "findings": findings(out)})


def _supply_energy(m: Mechanism, pressure: float, tr: dict, weights: np.ndarray) -> float:
    """``p_s ∫ Σ Q dt`` of a collocated half cycle from its velocities (the sizing's flows)."""
    speed = tr["v"][:, np.asarray(m.actuated_v)]
    flows = np.zeros_like(speed)
    for k, name in enumerate(m.actuators):
        cylinder = m.drives[name].cylinder
        if cylinder is not None:
            flows[:, k] = cylinder.flow(speed[:, k])
    return float(pressure * tr["t"][-1] * weights @ flows.sum(axis=1))


def _resimulation_row(r: Design001Results) -> Finding:
    s = r.settings
    half = float(r.t[-1])
    interval = half / s.nodes
    err = float(np.linalg.norm(r.base_error))
    late = r.touchdown - half
    checks = [
        Check(
            f"the swing pair lands within one collocation interval ({1e3 * interval:.0f} ms) "
            f"of the optimised {1e3 * half:.0f} ms: {1e3 * late:+.0f} ms",
            bool(np.isfinite(late) and abs(late) <= interval),
        ),
        Check(
            f"the base there within {1e3 * s.position_tol:.0f} mm of the optimised: "
            f"{1e3 * err:.1f} mm",
            err <= s.position_tol,
        ),
        Check(
            f"its attitude within {s.attitude_tol:g}°: {r.attitude_error:.2f}°",
            r.attitude_error <= s.attitude_tol,
        ),
    ]
    return Finding.judge(
        "pinleg's extension: the optimised trot is a motion of the robot (re-simulated, it "
        "lands where the collocation says)",
        f"DOP853 from the optimum's first state under its cylinder forces plus a servo "
        f"({s.servo[0]:.0e} N/m, {s.servo[1]:.0e} N·s/m) about its cylinder motions: "
        f"touchdown at {1e3 * r.touchdown:.0f} ms, base off by "
        f"({', '.join(f'{1e3 * e:+.1f}' for e in r.base_error)}) mm and "
        f"{r.attitude_error:.2f}°; the swing feet then at "
        f"{', '.join(f'{1e3 * h:.1f}' for h in r.swing_heights)} mm "
        f"({', '.join(SWING)})",
        checks,
        f"The trapezoidal mesh has {s.nodes} intervals; the servo holds the cylinders on "
        "their optimised motions, so what it tests is whether the optimised forces and the "
        "loops' and feet's dynamics are the robot's (the diagonal support leaves the body "
        "free to roll about the diagonal: open loop it drifts within the half cycle).",
    )


def _forces_row(r: Design001Results) -> Finding:
    peaks = r.kind_peaks()
    limit = r.pressure * min(c.cylinder.annulus_area for c in r.sizing.cylinders.values())
    per_cycle = 2 * r.supply
    prescribed_robot = 4 * r.sizing.supply_energy
    parts = "; ".join(f"{k} {a:.0f} N → {b:.0f} N" for k, (a, b) in peaks.items())
    return Finding.not_judged(
        "pinleg's extension: the whole robot's trot against seed 000's prescribed gait "
        "(peak cylinder forces and supply energy)",
        f"at the prescribed gait's supply pressure {r.pressure / MPA:.3g} MPa: peak force per "
        f"kind of cylinder, prescribed leg → optimised trot (its largest over the four "
        f"legs): {parts} (the pressure's pull limit p_s A_ann = {limit:.0f} N); supply "
        f"energy per cycle: optimised trot {per_cycle:.0f} J, the prescribed path as a "
        f"trot of the whole robot {2 * r.guess_supply:.0f} J "
        f"({_change(r.supply, r.guess_supply)}), the prescribed leg's "
        f"sizing × 4 legs {prescribed_robot:.0f} J",
        "Not judged: the seed sizes nothing and states no force or energy of a whole-robot "
        "gait. The prescribed leg carries an assumed 1200 N in stance; the trot carries "
        f"the robot's own weight ({_weight(r):.0f} N over two feet) and the legs' inertia, "
        "and its forces stop at what the supply pressure allows.",
    )


def _change(value: float, reference: float) -> str:
    """``"31 % less"`` or ``"8 % more"``."""
    rel = value / reference - 1.0
    return f"{100 * abs(rel):.0f} % {'less' if rel < 0 else 'more'}"


def _weight(r: Design001Results) -> float:
    m = load(ROBOT)
    return float(pin.computeTotalMass(m.model) * 9.81)


def _solves_row(r: Design001Results) -> Finding:
    text = "; ".join(
        f"{x.name}: {x.iterations} iterations, {x.seconds:.1f} s, {x.method}, "
        f"{'converged' if x.status == 0 else 'stopped at the acceptable level' if x.status == 1 else f'IPOPT status {x.status}'}"
        f", objective {x.objective:.6g}, violation {x.violation:.1e}"
        for x in r.solves
    )
    best = min(r.solves, key=lambda x: (x.status != 0, x.violation))
    return Finding.judge(
        "pinleg's extension: the trot is an optimum of its problem",
        text,
        [
            Check(
                "a run ends at IPOPT's tolerance (status 0: a KKT point to 1e-6), constraints "
                f"to 1e-8: {best.name}, status {best.status}, violation {best.violation:.1e}",
                best.status == 0 and best.violation <= 1e-8,
            )
        ],
        "Newton steps on the exact Hessian, warm from L-BFGS's end, verify a local optimum "
        "(one start, the prescribed trot: other local optima may exist).",
    )


def findings(r: Design001Results) -> list[Finding]:
    """The findings table from the computed arrays, one row per finding."""
    return [_solves_row(r), _resimulation_row(r), _forces_row(r)]


def write(r: Design001Results, out: Path) -> list[Path]:
    """Figures, data and the findings table into ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8), sharey=True)
    leg_t = r.prescribed.t
    half = float(r.t[-1])
    for ax, kind in zip(axes, KINDS, strict=True):
        k = r.sizing.actuators.index(kind)
        ax.plot(leg_t, r.prescribed.tau_act[:, k], c="0.4", label="prescribed leg")
        for prefix, style in (("FL", "-"), ("HR", "--"), ("FR", "-."), ("HL", ":")):
            i = r.actuators.index(f"{prefix}_{kind}")
            stance = prefix + "_foot" in STANCE
            ax.plot(
                r.t + (r.settings.period - half),
                r.tau[:, i],
                style,
                c="tab:red" if stance else "tab:blue",
                label=f"trot {prefix} ({'stance' if stance else 'swing'})",
            )
        ax.set(title=kind, xlabel="time in the cycle [s]")
    axes[0].set_ylabel("cylinder force [N]")
    axes[0].legend(fontsize=7)
    fig.suptitle("cylinder forces: seed 000's prescribed leg and the optimised trot's half cycle")
    save_figure(fig, out / "forces.png", files)
    arrays = {
        "t": r.t,
        "q": r.q,
        "v": r.v,
        "tau": r.tau,
        "sim_t": r.sim_t,
        "sim_q": r.sim_q,
        "actuators": np.array(r.actuators),
    }
    return save_results(out, "design001", arrays, r.findings, files)


def animation(r: Design001Results) -> Animation:
    """The re-simulated half cycle of the whole robot."""
    keep = np.r_[np.diff(r.sim_t) > 0, True]  # the event's second sample dropped
    return Animation(robot=ROBOT, q=r.sim_q[keep], dt=float(np.median(np.diff(r.sim_t[keep]))))


STUDY = Study(
    "design001",
    "000",
    ROBOT,
    *describe(__doc__),
    settings=Settings,
    run=run,
    write=write,
    findings=lambda r: r.findings,
    animation=animation,
    typical=255,  # s, measured on the 2-core machine (one BLAS thread, as in the report)
)
