"""Study of seed 000: actuator loads and energy of the hybrid quadruped leg along gaits.

Reproduces the seed's analysis on ``hybrid_quadruped_leg`` (pinleg's own geometry: the seed
gives no dimensions, see ``robots/hybrid_quadruped_leg/params.xacro``):

1. the three cylinder forces over one cycle of straight and of lateral walking, 1200 N of
   vertical ground force in stance (the seed's load; swing first half, stance second half,
   parabolic x/y and cycloidal z swing, as the seed describes);
2. when each force peaks, and whether the peak depends on the swing height;
3. peak force against step length: τ2, τ4 straight, τ8 lateral;
4. the energy index η against step length and lift height (straight) and against lateral step
   length, in three variants (net, positive and absolute actuator work);
5. the touchdown transient: the leg held by its cylinders meets the ground at a stated
   vertical speed carrying the mass whose weight is the stance load, through a rigid impact
   (each cylinder's impulse) and through a foot-mounted spring-damper buffer whose
   stiffness is swept (each cylinder's peak force against the stiffness: the buffer-design
   curve the seed motivates), at the touchdown postures of both gaits;
6. the landings over the range of speeds the gait implies, from the cycloid's soft touchdown
   (no speed) to the swing's fastest descent, on every swept buffer;
7. the seed's kinematic and static relations at the poses of the two cycles: the foot point
   in closed form, ``J_v`` against finite differences, ``τ = J_v⁻ᵀ F`` for the ground force;
8. the seed's Lagrangian foot-space dynamics by its own energy route
   (:mod:`pinleg.references.energy`) against pinleg's, at a few poses of each cycle;
9. a findings table built from those numbers.

The hip is fixed and the body moves at constant velocity (the hip frame is inertial); the
robot's mass for η is ``m_body + 4 × m_leg`` from the URDF.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import get_args

import numpy as np
import pinocchio as pin

from pinleg import analysis, gait
from pinleg import dynamics as dyn
from pinleg import kinematics as kin
from pinleg.analysis.sizing import L_PER_MIN, MPA, Sizing, size_actuators
from pinleg.analysis.touchdown import TouchdownCurve, buffer_curve, buffered_landing
from pinleg.model.loader import load
from pinleg.model.mechanism import Mechanism
from pinleg.model.registry import parameters
from pinleg.references import energy, pantograph
from pinleg.studies.base import Animation, Study, describe, gait_animation
from pinleg.studies.findings import Check, Finding, largest_of, save_figure, save_results
from pinleg.types import WorkMeasure

ROBOT = "hybrid_quadruped_leg"
STANCE_FORCE = (0.0, 0.0, 1200.0)  # [N] seed 000
VARIANTS: tuple[WorkMeasure, ...] = get_args(WorkMeasure)


@dataclass(frozen=True)
class Settings:
    """Study parameters (SI).

    Attributes:
        height: Stance height of the foot below the hip [m] (negative).
        period: Gait period [s].
        duty: Stance fraction [1] (seed: stance is the second half).
        step: Step length of the single-cycle plots, straight [m].
        lateral_step: Lateral step length of the single-cycle plots [m].
        lift: Swing height of the single-cycle plots [m].
        steps: Straight step lengths of the sweep [m].
        lateral_steps: Lateral step lengths of the sweep [m] (down to 5 mm, so that
            whether lateral η has an interior optimum is judged on a grid that reaches
            small steps).
        lifts: Lift heights of the sweep [m].
        mixed: Steps ``(dx, dy)`` of the mixed (diagonal) gaits the dominance claim covers
            ("all hybrid motions involving lateral stepping") [m], at the lift ``lift``.
        samples: Samples per cycle.
        touchdown_speed: Vertical foot speed at the touchdown transient's contact [m/s]
            (0.3 m/s: a 4.6 mm drop, a terrain or timing error of the swing).
        buffer_stiffness: Foot-buffer stiffnesses of the sweep [N/m].
        buffer_damping: Damping ratio of every buffer [1].
        landing_speeds: How many landing speeds the touchdown sweep takes, evenly from no
            speed (the cycloidal swing's nominal touchdown) to the swing's fastest descent
            (a touchdown early in the descent, on ground higher than planned).
    """

    height: float = -0.43
    period: float = 1.0
    duty: float = 0.5
    step: float = 0.20
    lateral_step: float = 0.10
    lift: float = 0.06
    steps: tuple[float, ...] = tuple(np.round(np.linspace(0.05, 0.30, 10), 4))
    lateral_steps: tuple[float, ...] = (0.005, 0.01, 0.015, 0.02) + tuple(
        np.round(np.linspace(0.025, 0.25, 10), 4)
    )
    lifts: tuple[float, ...] = (0.02, 0.04, 0.06, 0.08, 0.10)
    mixed: tuple[tuple[float, float], ...] = (
        (0.1, 0.05),
        (0.2, 0.05),
        (0.1, 0.1),
        (0.2, 0.1),
        (0.05, 0.15),
    )
    samples: int = 200
    touchdown_speed: float = 0.3
    buffer_stiffness: tuple[float, ...] = tuple(np.round(np.logspace(4, 7, 13), 1))
    buffer_damping: float = 0.3
    landing_speeds: int = 6

    @classmethod
    def quick(cls) -> Settings:
        """A coarse version for tests (4 or 5 × 3 grids, 60 samples)."""
        return cls(
            steps=(0.05, 0.13, 0.21, 0.29),
            lateral_steps=(0.01, 0.04, 0.1, 0.16, 0.22),
            lifts=(0.03, 0.06, 0.09),
            mixed=((0.1, 0.05), (0.05, 0.15)),
            samples=60,
            buffer_stiffness=(1e4, 1e5, 1e6, 1e7),
        )


def _leg_gait(
    s: Settings, step: float | tuple[float, float], lift: float, lateral: bool
) -> gait.LegGait:
    if isinstance(step, tuple):  # a mixed step (dx, dy)
        xy = step
    else:
        xy = (0.0, step) if lateral else (step, 0.0)
    return gait.LegGait(s.period, s.duty, xy, lift, (0.0, 0.0, s.height))


def _run(args: tuple[Settings, float | tuple[float, float], float, bool]) -> analysis.GaitResult:
    s, step, lift, lateral = args
    return analysis.run_gait(
        load(ROBOT), _leg_gait(s, step, lift, lateral), stance_force=STANCE_FORCE, samples=s.samples
    )


#: Step of the central finite differences in the cylinder lengths [m] (1 µm: truncation
#: and round-off both far below the criterion's 1e-6).
FD_STEP = 1e-6


@dataclass(frozen=True)
class ModelChecks:
    """The seed's kinematic and static relations, checked at the poses of the two cycles.

    Attributes:
        poses: How many poses (every sample of the straight and the lateral cycle).
        fk_residual: The largest distance of the foot from the seed's closed form
            ``4 l cosθ (−sinψ, cosψ sinφ, −cosψ cosφ)`` at the leg's ``(φ, θ, ψ)`` [m].
        jv_residual: The largest entry of ``J_v J_fd − I`` [1], with ``J_fd`` the foot's
            central finite differences in the cylinder lengths (step :data:`FD_STEP`).
        stance_samples: How many stance samples the force relation is checked at.
        tau_residual: The largest ``|τ − τ_0 + J_v⁻ᵀ Q|`` [N] over them: ``τ`` the cycle's
            forces, ``τ_0`` the same motion's without the ground force ``Q``.
        tau_scale: The largest ``|τ|`` over the same samples [N].
        energy_poses: How many poses the energy route is compared at (:data:`ENERGY_POSES`
            evenly over each cycle, swing and stance).
        energy_m: The largest difference of the energy route's ``M(p)`` from
            ``foot_space_dynamics``' over those poses, relative to its largest entry [1].
        energy_cv: The same for ``C(p, ṗ) ṗ`` at the cycle's ``ṗ`` [1].
        energy_gravity: The same for ``G(p)`` [1].
        energy_tau_cycle: The largest difference of ``τ = J_v⁻ᵀ (M p̈ + C ṗ + G − Q)`` by the
            energy route from the cycle's forces (pinleg's closed-chain inverse dynamics),
            relative to the largest ``|τ|`` [1].
    """

    poses: int
    fk_residual: float
    jv_residual: float
    stance_samples: int
    tau_residual: float
    tau_scale: float
    energy_poses: int
    energy_m: float
    energy_cv: float
    energy_gravity: float
    energy_tau_cycle: float


@dataclass(frozen=True)
class Seed000Results:
    """Everything the study computed.

    Attributes:
        settings: The parameters.
        mass: Robot mass used for η [kg].
        straight: One cycle of straight walking.
        lateral: One cycle of lateral walking.
        peaks_straight: Peak force [N] per (step, lift, actuator), shape ``(S, L, 3)``.
        peaks_lateral: Same for lateral steps, shape ``(S, L, 3)``.
        peak_phase_straight: Phase of each peak, shape ``(S, L, 3)``.
        peak_phase_lateral: Same, lateral.
        eta_straight: η per (variant, step, lift), shape ``(3, S, L)``.
        eta_lateral: Same, lateral.
        touchdown_phase: Phase of touchdown [1].
        peaks_mixed: Peak force [N] per mixed step and actuator, shape ``(M, 3)``.
        sizing: The actuator sizing of the straight and the lateral cycle
            (:func:`pinleg.analysis.sizing.size_actuators`: cylinder pressures and flows).
        touchdown: The touchdown transients at the straight and the lateral cycle's
            touchdown postures (:func:`pinleg.analysis.touchdown.buffer_curve`).
        landing_speeds: The landing speeds of the sweep per gait (straight, lateral) [m/s],
            shape ``(2, V)``, from 0 to the swing's fastest descent.
        landing_peaks: Each actuator's peak force landing at those speeds on each swept
            buffer [N], shape ``(2, V, K, 3)``.
        model: The seed's kinematic and static relations at the two cycles' poses.
        findings: The findings table.
    """

    settings: Settings
    mass: float
    straight: analysis.GaitResult
    lateral: analysis.GaitResult
    peaks_straight: np.ndarray
    peaks_lateral: np.ndarray
    peak_phase_straight: np.ndarray
    peak_phase_lateral: np.ndarray
    eta_straight: np.ndarray
    eta_lateral: np.ndarray
    touchdown_phase: float
    peaks_mixed: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    sizing: tuple[Sizing, ...] = ()
    touchdown: tuple[TouchdownCurve, ...] = ()
    landing_speeds: np.ndarray = field(default_factory=lambda: np.zeros((2, 0)))
    landing_peaks: np.ndarray = field(default_factory=lambda: np.zeros((2, 0, 0, 3)))
    model: ModelChecks | None = None
    findings: list[Finding] = field(default_factory=list)


def robot_mass() -> float:
    """``m_body + 4 m_leg`` [kg] from the bundled URDFs."""
    leg = load(ROBOT)
    return float(parameters(ROBOT)["hq_m_body"] + 4 * pin.computeTotalMass(leg.model))


def run(settings: Settings | None = None, processes: int | None = None) -> Seed000Results:
    """Run the study (about 100 gait cycles; parallel over the cores)."""
    s = settings or Settings()
    mass = robot_mass()
    grid = [(st, li) for st in s.steps for li in s.lifts]
    lat_grid = [(st, li) for st in s.lateral_steps for li in s.lifts]
    jobs = (
        [(s, s.step, s.lift, False), (s, s.lateral_step, s.lift, True)]
        + [(s, st, li, False) for st, li in grid]
        + [(s, st, li, True) for st, li in lat_grid]
        + [(s, xy, s.lift, False) for xy in s.mixed]
    )
    results = analysis.sweep(_run, jobs, processes=processes, label="seed 000")
    straight, lateral = results[0], results[1]
    leg = load(ROBOT)
    res_s = results[2 : 2 + len(grid)]
    res_l = results[2 + len(grid) : 2 + len(grid) + len(lat_grid)]
    res_m = results[2 + len(grid) + len(lat_grid) :]
    shape = (len(s.steps), len(s.lifts))
    lshape = (len(s.lateral_steps), len(s.lifts))

    def peaks(rs: list, shp: tuple) -> tuple[np.ndarray, np.ndarray]:
        val = np.array([[pk.value for pk in r.peaks().values()] for r in rs]).reshape(*shp, 3)
        ph = np.array([[pk.phase for pk in r.peaks().values()] for r in rs]).reshape(*shp, 3)
        return val, ph

    def etas(rs: list, shp: tuple) -> np.ndarray:
        return np.array(
            [[analysis.energy_index(r, mass=mass, variant=v) for r in rs] for v in VARIANTS]
        ).reshape(len(VARIANTS), *shp)

    landing = [_landing(leg, c, s, lat) for c, lat in ((straight, False), (lateral, True))]
    ps, phs = peaks(res_s, shape)
    pl, phl = peaks(res_l, lshape)
    out = Seed000Results(
        settings=s,
        mass=mass,
        straight=straight,
        lateral=lateral,
        peaks_straight=ps,
        peaks_lateral=pl,
        peak_phase_straight=phs,
        peak_phase_lateral=phl,
        eta_straight=etas(res_s, shape),
        eta_lateral=etas(res_l, lshape),
        touchdown_phase=1.0 - s.duty,
        peaks_mixed=np.array([[pk.value for pk in r.peaks().values()] for r in res_m]).reshape(
            len(res_m), 3
        ),
        sizing=(size_actuators(leg, straight), size_actuators(leg, lateral)),
        touchdown=tuple(_touchdown(leg, cycle, s) for cycle in (straight, lateral)),
        landing_speeds=np.array([landing[0][0], landing[1][0]]),
        landing_peaks=np.array([landing[0][1], landing[1][1]]),
        model=_model_checks(leg, (straight, lateral)),
    )
    return Seed000Results(**{**out.__dict__, "findings": findings(out)})


def _touchdown(leg: Mechanism, cycle: analysis.GaitResult, s: Settings) -> TouchdownCurve:
    """The touchdown transient at a cycle's touchdown posture (its first stance sample).

    The carried mass is the one whose weight is the stance load.
    """
    q = cycle.q[int(np.argmax(cycle.stance))]
    mass = STANCE_FORCE[2] / -leg.model.gravity.linear[2]
    return buffer_curve(leg, q, mass, s.touchdown_speed, s.buffer_stiffness, s.buffer_damping)


def _fastest_descent(s: Settings, lateral: bool) -> float:
    """The swing's fastest downward foot speed [m/s] in a single cycle's gait."""
    g = _leg_gait(s, s.lateral_step if lateral else s.step, s.lift, lateral)
    fs = g.sample(np.linspace(0.0, s.period, 4001))
    return float(max(0.0, -fs.pd[~fs.stance, 2].min()))


def _landing(
    leg: Mechanism, cycle: analysis.GaitResult, s: Settings, lateral: bool
) -> tuple[np.ndarray, np.ndarray]:
    """Landings at the cycle's touchdown posture over the speeds the gait implies.

    Returns the speeds [m/s], shape ``(V,)``, from 0 to the swing's fastest descent, and
    each actuator's peak on each swept buffer [N], shape ``(V, K, n_act)``. No speed is the
    weight arriving at once (a landing at 1e-9 m/s).
    """
    q = cycle.q[int(np.argmax(cycle.stance))]
    mass = STANCE_FORCE[2] / -leg.model.gravity.linear[2]
    speeds = np.linspace(0.0, _fastest_descent(s, lateral), s.landing_speeds)
    curves = [
        buffer_curve(leg, q, mass, max(v, 1e-9), s.buffer_stiffness, s.buffer_damping)
        for v in speeds
    ]
    return speeds, np.array([c.peak_actuator for c in curves])


def _joint_q(leg: Mechanism, joint: str, q: np.ndarray) -> float:
    return float(q[leg.model.joints[leg.model.getJointId(joint)].idx_q])


def _model_checks(leg: Mechanism, cycles: tuple[analysis.GaitResult, ...]) -> ModelChecks:
    """The foot point, ``J_v`` and ``τ = J_v⁻ᵀ F`` at every sample of the cycles."""
    p = parameters(ROBOT)
    fk = jv_res = tau_res = tau_scale = 0.0
    poses = stance = 0
    for c in cycles:
        for i, q in enumerate(c.q):
            poses += 1
            phi = _joint_q(leg, "abad", q)
            q_f, q_e = _joint_q(leg, "joint_O_F", q), _joint_q(leg, "joint_O_E", q)
            ref = pantograph.foot(p["hq_l"], phi, p["hq_theta0"] + (q_f - q_e) / 2, (q_f + q_e) / 2)
            fk = max(fk, float(np.abs(kin.foot_position(leg, q) - ref).max()))
            jv = kin.actuator_jacobian(leg, q)
            qa = q[leg.actuated_q]
            cols = []
            for k in range(leg.n_act):
                d = np.zeros(leg.n_act)
                d[k] = FD_STEP
                qp = kin.assemble(leg, q_act=qa + d, q_guess=q, tol=1e-14)
                qm = kin.assemble(leg, q_act=qa - d, q_guess=q, tol=1e-14)
                cols.append(
                    (kin.foot_position(leg, qp) - kin.foot_position(leg, qm)) / (2 * FD_STEP)
                )
            jv_res = max(
                jv_res, float(np.abs(jv @ np.column_stack(cols) - np.eye(leg.n_act)).max())
            )
            if c.stance[i] and c.v is not None and c.a is not None:
                stance += 1
                free = dyn.inverse_dynamics(leg, q, c.v[i], c.a[i]).tau_act
                load_part = -np.linalg.inv(jv).T @ c.foot_force[i]
                tau_res = max(tau_res, float(np.abs(c.tau_act[i] - free - load_part).max()))
                tau_scale = max(tau_scale, float(np.abs(c.tau_act[i]).max()))
    return ModelChecks(poses, fk, jv_res, stance, tau_res, tau_scale, **_energy_route(leg, cycles))


#: Poses per cycle at which the energy route is compared (evenly spaced: swing and stance).
ENERGY_POSES = 6


def _foot_state(leg: Mechanism, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> tuple:
    """The foot's velocity and acceleration [m/s, m/s²] in world axes (the kinematics)."""
    data = leg.model.createData()
    pin.forwardKinematics(leg.model, data, q, v, a)
    fid = leg.model.getFrameId(leg.feet[0])
    pd = pin.getFrameVelocity(leg.model, data, fid, pin.LOCAL_WORLD_ALIGNED).linear
    pdd = pin.getFrameClassicalAcceleration(leg.model, data, fid, pin.LOCAL_WORLD_ALIGNED).linear
    return pd.copy(), pdd.copy()


def _energy_route(leg: Mechanism, cycles: tuple[analysis.GaitResult, ...]) -> dict:
    """The seed's energy route against ``foot_space_dynamics`` and the cycles' forces.

    Largest differences over :data:`ENERGY_POSES` poses of each cycle, each relative to the
    largest magnitude of the compared quantity over those poses.
    """
    coords = energy.foot_coordinates(leg)
    diff = {k: 0.0 for k in ("m", "cv", "gravity", "tau_cycle")}
    scale = dict.fromkeys(diff, 0.0)
    poses = 0
    for c in cycles:
        if c.v is None or c.a is None:
            continue
        for i in np.unique(np.linspace(0, len(c.q) - 1, ENERGY_POSES).round().astype(int)):
            poses += 1
            pd, pdd = _foot_state(leg, c.q[i], c.v[i], c.a[i])
            ref = energy.energy_dynamics(leg.model, coords, c.q[i], pd)
            fs = dyn.foot_space_dynamics(leg, c.q[i], pd)
            tau_ref = energy.actuator_forces(ref, leg.actuated_v, pdd, c.foot_force[i])
            for key, mine, theirs in (
                ("m", ref.M, fs.M),
                ("cv", ref.Cv, fs.Cv),
                ("gravity", ref.gravity, fs.gravity),
                ("tau_cycle", tau_ref, c.tau_act[i]),
            ):
                diff[key] = max(diff[key], float(np.abs(mine - theirs).max()))
                scale[key] = max(scale[key], float(np.abs(theirs).max()))
    rel = {k: diff[k] / scale[k] if scale[k] > 0 else float("inf") for k in diff}
    return {"energy_poses": poses, **{f"energy_{k}": v for k, v in rel.items()}}


def _monotonic(x: np.ndarray) -> str:
    d = np.diff(x)
    if np.all(d > 0):
        return "increasing"
    if np.all(d < 0):
        return "decreasing"
    return "not monotonic"


def _r2(x: np.ndarray, y: np.ndarray) -> float:
    coef = np.polyfit(x, y, 1)
    res = y - np.polyval(coef, x)
    spread = float(np.sum((y - y.mean()) ** 2))
    return 1.0 if spread == 0 else float(1 - res @ res / spread)  # a constant: a line


#: "Around 100 mm" in the seed: the lateral optimum's location [m] ...
OPTIMUM_STEP = 0.1
#: ... printed to one significant figure ("around 100"): half a unit of its leading digit.
ABOUT = 0.5
#: "Increases about linearly": a straight line explains at least this share of the variance.
LINEAR_R2 = 0.95
#: "Zero": at most the seed's own force precision, its ADAMS agreement of about ±2 N [N].
ZERO_FORCE = 2.0
#: "Significantly larger displacements at the foot": the foot's travel at least this many
#: times the planar cylinders' stroke (the rhombus at least halves the stroke a cylinder
#: driving the foot directly would need).
AMPLIFICATION = 2.0
#: The seed's kinematic identities hold to numerical precision: the foot point within this
#: [m] of the closed form (pinleg closes its loops far tighter) ...
FK_TOL = 1e-9
#: ... ``J_v J_fd`` within this of the identity, and ``τ = J_v⁻ᵀ F`` within this fraction of
#: the largest force (the seed's own ADAMS agreement, ±2 N, is 1e-3 of its kilonewtons).
IDENTITY_TOL = 1e-6

#: The energy route agrees with pinleg's dynamics to this fraction of each quantity's
#: largest magnitude: its only approximation, ``∂M/∂p`` by central differences of 1e-5 m with
#: the loops closed to 1e-14, is good to about 1e-8 (truncation ``(h/L)²``, round-off
#: ``1e-14/h``); a wrong model is far above it (a 1 % heavier cylinder rod: 2e-4 in M).
ENERGY_TOL = 1e-6

#: The gaits the seed names and the cylinders (columns) each one loads. Straight walking's
#: lateral cylinder is left out: the seed has its force zero there (its own row), so it has
#: no maximum to place or to compare.
GAIT_CYLINDERS: dict[str, tuple[int, ...]] = {"straight": (0, 1), "lateral": (0, 1, 2)}


def _lift_index(s: Settings) -> int:
    """The index of the single-cycle lift in the sweep's lifts (else the middle one)."""
    return s.lifts.index(s.lift) if s.lift in s.lifts else len(s.lifts) // 2


def _span(x: np.ndarray, fmt: str = ".2f") -> str:
    """``a`` if every value prints the same, else ``a-b``."""
    lo, hi = format(float(np.min(x)), fmt), format(float(np.max(x)), fmt)
    return lo if lo == hi else f"{lo}-{hi}"


def _model_not_judged(claim: str) -> Finding:
    return Finding.not_judged(
        claim,
        "not computed",
        "these results hold no model checks (a results object made without them); run() "
        "checks the relation at every pose of the straight and the lateral cycle",
    )


def _foot_point_row(r: Seed000Results) -> Finding:
    """The dual rhombus' foot point against the seed's closed form."""
    claim = (
        "The foot point of the dual rhombus: p = 4 l cosθ (−sinψ, cosψ sinφ, −cosψ cosφ) "
        "(the forward kinematics)"
    )
    m = r.model
    if m is None:
        return _model_not_judged(claim)
    return Finding.judge(
        claim,
        f"at the {m.poses} poses of the straight and the lateral cycle, the foot pinleg's "
        f"closed chains place is at most {m.fk_residual:.1e} m from the closed form at the "
        "leg's (φ, θ, ψ)",
        [
            Check(
                f"the largest distance at most {FK_TOL:.0e} m: {m.fk_residual:.1e} m",
                m.fk_residual <= FK_TOL,
            )
        ],
        note="An identity: a wrong formula or geometry shows at the millimetre. "
        "tests/test_references.py::test_pantograph_foot_matches_seed000_closed_form checks "
        "it on 200 random postures of the leg and of the quadruped, with the seed's inverse "
        "recovering (φ, θ, ψ).",
    )


def _amplification_row(r: Seed000Results) -> Finding:
    """The dual rhombus' stroke amplification, over the straight cycle."""
    s = r.settings
    c = r.straight
    xz = c.foot[:, [0, 2]]
    travel = float(np.linalg.norm(xz[:, None, :] - xz[None, :, :], axis=-1).max())
    strokes = np.ptp(c.q_act[:, :2], axis=0)
    ratio = travel / float(strokes.max()) if strokes.max() > 0 else float("inf")
    return Finding.judge(
        "The dual rhombus amplifies the planar actuators' small displacements into "
        "significantly larger foot displacements",
        f"straight cycle, step {1e3 * s.step:.0f} mm, lift {1e3 * s.lift:.0f} mm: the foot's "
        f"path spans {1e3 * travel:.0f} mm in the sagittal plane while cyl2 and cyl4 stroke "
        f"{1e3 * strokes[0]:.1f} and {1e3 * strokes[1]:.1f} mm: {ratio:.3g} times the larger",
        [
            Check(
                f"the foot's travel at least {AMPLIFICATION:g} times the larger planar stroke: "
                f"{ratio:.3g}",
                ratio >= AMPLIFICATION,
            )
        ],
        note=f"'Significantly larger' read as at least {AMPLIFICATION:g} times: the rhombus "
        "at least halves the stroke a cylinder driving the foot directly would need; the "
        "lateral cylinder is left out, it swings the leg through the serial four-bar, not "
        "through the rhombus.",
    )


def _jv_row(r: Seed000Results) -> Finding:
    """``J_v`` against finite differences of the closed chains."""
    claim = (
        "The linear velocity Jacobian J_v maps the foot velocity to the actuator rates (q̇ = J_v v)"
    )
    m = r.model
    if m is None:
        return _model_not_judged(claim)
    return Finding.judge(
        claim,
        f"at the {m.poses} poses of the two cycles, J_v times the foot's central finite "
        f"differences in the cylinder lengths (step {1e6 * FD_STEP:.0f} µm, the loops "
        f"re-closed) differs from the identity by at most {m.jv_residual:.1e}",
        [
            Check(
                f"|J_v J_fd − I| at most {IDENTITY_TOL:.0e}: {m.jv_residual:.1e}",
                m.jv_residual <= IDENTITY_TOL,
            )
        ],
        note="An identity to numerical precision: a wrong Jacobian is off by order one. "
        "tests/test_kinematics.py::test_actuator_jacobian_matches_fd checks J_p against "
        "finite differences (1e-6) and J_v J_p = I (1e-9) on random postures.",
    )


def _virtual_work_row(r: Seed000Results) -> Finding:
    """``τ = J_v⁻ᵀ F``: the ground force's share of the cycle's actuator forces."""
    claim = "The actuator forces follow from the foot force by virtual work (τ = J_v⁻ᵀ F)"
    m = r.model
    if m is None:
        return _model_not_judged(claim)
    rel = m.tau_residual / m.tau_scale if m.tau_scale > 0 else float("inf")
    return Finding.judge(
        claim,
        f"at the {m.stance_samples} stance samples of the two cycles, the cycle's forces "
        "(pinleg's closed-chain inverse dynamics with the 1200 N ground force Q) less the "
        f"same motion's without Q differ from −J_v⁻ᵀ Q by at most {m.tau_residual:.1e} N, "
        f"{rel:.0e} of the largest force ({m.tau_scale:.4g} N)",
        [
            Check(
                f"the difference at most {IDENTITY_TOL:.0e} of the largest force: {rel:.0e}",
                rel <= IDENTITY_TOL,
            )
        ],
        note="The loads reach the cylinders through the loop-closure forces, J_v through the "
        "kinematics: the two routes agree. This row checks the ground force's share; the "
        "leg's own share, M v̇ + C v + G, is held against the seed's energy route in the "
        "Lagrangian row: independent of pinleg's dynamics solver, it shares pinleg's "
        "kinematics (loop Jacobians, assembly) and the model's masses and inertias, which "
        "the foot-point and J_v rows check. "
        "tests/test_dynamics.py::test_statics_is_virtual_work (τ = −J_pᵀ F) checks the "
        "relation on random postures.",
    )


def _lagrangian_row(r: Seed000Results) -> Finding:
    """The seed's energy-method dynamics against pinleg's, and the forces they give."""
    claim = (
        "The Lagrangian dynamics in foot coordinates, M(p) v̇ + C(p, v) v + G(p) from the "
        "links' kinetic and potential energies, give the actuator forces "
        "τ = J_v⁻ᵀ (M v̇ + C v + G − Q)"
    )
    m = r.model
    if m is None:
        return _model_not_judged(claim)
    tol = f"{ENERGY_TOL:.0e}"

    def ok(rel: float) -> bool:
        return rel <= ENERGY_TOL

    return Finding.judge(
        claim,
        f"at {m.energy_poses} poses of the two cycles (swing and stance), the seed's energy "
        "route (the bodies' kinetic energies through the loops' velocity map, the potential "
        "from their CoM heights, C from the Christoffel symbols of M) differs from pinleg's "
        f"foot_space_dynamics by at most {m.energy_m:.0e} in M, {m.energy_cv:.0e} in C v and "
        f"{m.energy_gravity:.0e} in G, and its τ = J_v⁻ᵀ (M p̈ + C ṗ + G − Q) from the cycle's "
        f"forces (pinleg's closed-chain inverse dynamics, 1200 N in stance) by "
        f"{m.energy_tau_cycle:.0e} (relative to each quantity's largest magnitude)",
        [
            Check(f"within {tol} of foot_space_dynamics': {m.energy_m:.0e}", ok(m.energy_m), "M"),
            Check(f"within {tol}: {m.energy_cv:.0e}", ok(m.energy_cv), "C v"),
            Check(f"within {tol}: {m.energy_gravity:.0e}", ok(m.energy_gravity), "G"),
            Check(
                f"within {tol} of the cycle's forces: {m.energy_tau_cycle:.0e}",
                ok(m.energy_tau_cycle),
                "τ",
            ),
        ],
        note="The energy route (pinleg/references/energy.py) is independent of pinleg's "
        "dynamics solver but shares its kinematics (the loop Jacobians, the assembly) and "
        "the model's masses and inertias, which the foot-point and J_v rows check (the "
        "masses are pinleg's own, not the seed's). τ is checked once, against the cycle's "
        "forces: τ follows from M, C v, G and J_v, and foot_space_dynamics is an exact "
        "decomposition of inverse_dynamics, so a τ from its terms would be no second test. "
        "Its one approximation is ∂M/∂p by "
        f"central differences of {1e6 * energy.STEP:.0f} µm, good to about 1e-8, hence the "
        f"tolerance {tol}. tests/test_energy_method.py checks it on random postures and "
        "velocities of this leg and of the ostrich leg's closed chain, and that a heavier "
        "body or a reversed gravity in the reference's model shows as a disagreement.",
    )


def _cycle_forces_row(r: Seed000Results) -> Finding:
    """The cylinder forces over a cycle against the seed's ADAMS model."""
    s = r.settings
    names = ("cyl2", "cyl4", "cyl8")
    pk_s, pk_l = r.straight.peaks(), r.lateral.peaks()
    return Finding.not_judged(
        "Cylinder forces over a cycle with 1200 N stance load match an ADAMS model "
        "within about ±2 N",
        f"straight walk, step {1e3 * s.step:.0f} mm: peaks "
        + ", ".join(f"{n} {pk_s[n].value:.4g} N" for n in names)
        + f"; lateral walk, step {1e3 * s.lateral_step:.0f} mm: peaks "
        + ", ".join(f"{n} {pk_l[n].value:.4g} N" for n in names),
        "Not judged: pinleg's leg geometry and masses are its own (the seed gives none), so "
        "its forces cannot be compared number for number with the seed's ADAMS model, which "
        "pinleg does not have; pinleg's inverse dynamics is checked instead against "
        "independent references (the virtual-work row here; closed forms, virtual work and "
        "forward dynamics in the test suite).",
    )


def _peak_at_touchdown_row(r: Seed000Results) -> Finding:
    """Whether each force peaks at touchdown, judged on the seed's simulated gait.

    The seed's observation is "from the simulation", its validation gait: lateral walking,
    so its three cylinders are the parts. Straight walking is reported beside it, pinleg's
    extension, not judged.
    """
    s = r.settings
    names = r.straight.actuators
    tol = 2.0 / s.samples
    td = r.touchdown_phase
    phases = {"straight": r.peak_phase_straight, "lateral": r.peak_phase_lateral}
    single = {"straight": r.straight, "lateral": r.lateral}
    checks, measured, extension = [], [], []
    for g, cols in GAIT_CYLINDERS.items():
        per = []
        c = single[g]
        i_td = int(np.argmax(c.stance))
        for k in cols:
            ph = phases[g][:, :, k].ravel()
            at = np.abs(ph - td) <= tol
            peak = float(c.tau_act[int(np.argmax(np.abs(c.tau_act[:, k]))), k])
            top = abs(peak)
            ratio = float(c.tau_act[i_td, k]) / peak if top > 0 else float("nan")
            per.append(f"{names[k]} {_span(ph)}")
            text = (
                f"the peak within two samples ({tol:.3f} of the cycle) of touchdown in "
                f"every {g} gait: in {int(at.sum())} of {at.size} (the single {g} "
                f"cycle's force at touchdown {ratio:+.3f} times its peak "
                f"{peak:.4g} N)"
            )
            if g == "lateral":
                checks.append(Check(text, bool(at.all()), part=f"{g} {names[k]}"))
            else:
                extension.append(f"{names[k]}: {text} ({'holds' if at.all() else 'fails'})")
        measured.append(f"{g} walking: " + ", ".join(per))
    impulse = float(
        max(np.abs(r.straight.join_impulses[0]).max(), np.abs(r.lateral.join_impulses[0]).max())
    )
    return Finding.judge(
        "Each actuator's maximum force occurs at foot touchdown (start of stance), a key "
        "observation from the seed's simulation (its validation gait: lateral walking)",
        f"phase of each peak over the sweep's {len(s.lateral_steps)} lateral (and "
        f"{len(s.steps)} straight) steps × {len(s.lifts)} lifts (touchdown "
        f"{td:.2f}, lift-off 1.00): " + "; ".join(measured),
        checks,
        note="Judged on the gait the seed simulated, lateral walking, all three cylinders. "
        "Straight walking, pinleg's extension (not judged): " + "; ".join(extension) + ". "
        "pinleg's gait meets the ground at rest (touchdown impulses at most "
        f"{impulse:.1e} N·s) under a constant 1200 N, so each cylinder peaks where the "
        "lever geometry puts that load; straight stance runs fore-aft symmetric, so what "
        "one planar cylinder meets at touchdown the other meets at lift-off. The seed's "
        "touchdown peak is its impact, which the gait leaves out (the impact row adds it, "
        "pinleg's landing variant). "
        "The verdict is on the peak's phase; the touchdown-to-peak ratios show how small the "
        "margins are (+1: the peak is at touchdown; near +1: a near-tie; negative: a force "
        "of the other sign at touchdown). "
        "Straight walking's cyl8 is left out: "
        "the seed has its force zero there, and in pinleg it is a near-constant "
        f"{np.abs(r.peaks_straight[:, :, 2]).max():.2g} N.",
    )


def _lift_independence_row(r: Seed000Results) -> Finding:
    """Whether each cylinder's cycle peak stays put over the swing heights of the sweep."""
    s = r.settings
    names = r.straight.actuators
    peaks = {"straight": r.peaks_straight, "lateral": r.peaks_lateral}
    parts, checks = [], []
    for g, cols in GAIT_CYLINDERS.items():
        for k in cols:
            p = np.abs(peaks[g][:, :, k])
            change = float(np.ptp(p, axis=1).max())  # [N], the worst step
            parts.append(f"{g} {names[k]} {change:.2g} N ({100 * change / p.max():.2g} %)")
            checks.append(
                Check(
                    f"{g} {names[k]}: its peak moves at most {ZERO_FORCE:g} N: {change:.2g} N",
                    change <= ZERO_FORCE,
                    f"{g} {names[k]}",
                )
            )
    return Finding.judge(
        "The maximum force is largely independent of the swing height",
        f"the largest change of each cylinder's cycle peak over lift heights "
        f"{1e3 * s.lifts[0]:.0f}-{1e3 * s.lifts[-1]:.0f} mm, at the worst of the sweep's "
        "steps: " + ", ".join(parts),
        checks,
        f"{ZERO_FORCE:g} N: the seed's own force precision (its ADAMS agreement). Judged on "
        "the seed's gait, whose swing (a cycloid, as pinleg's) lands at rest at every lift: "
        "the stance peak does not depend on the lift, so the claim fails only if a swing "
        "force, which grows with the lift, overtakes it. What a lift's touchdown speed "
        "would add at an impact is the landing rows' (pinleg's variant, below). Straight "
        "walking's cyl8 is left out (its force is zero in the seed).",
    )


def _straight_lateral_zero_row(r: Seed000Results) -> Finding:
    """Whether straight walking leaves the lateral cylinder unloaded."""
    t2 = np.abs(r.peaks_straight[:, _lift_index(r.settings), 0])
    t8s = float(np.abs(r.peaks_straight[:, :, 2]).max())
    share = t8s / float(t2.max())
    return Finding.judge(
        "Straight walking: the lateral actuator force is zero",
        f"|τ8| ≤ {t8s:.3g} N over every straight gait, {share:.0e} of the largest |τ2|",
        [
            Check(
                f"|τ8| at most {ZERO_FORCE:g} N over every straight gait: {t8s:.3g} N",
                t8s <= ZERO_FORCE,
            )
        ],
        note=f"'Zero' read at the seed's own force precision: its model and ADAMS agree "
        f"within about ±{ZERO_FORCE:g} N, so a force below that is zero as the seed could "
        "tell. What is left is cylinder 8 holding the lateral linkage's own weight moment.",
    )


def _straight_monotonic_row(r: Seed000Results) -> Finding:
    """Whether the straight peaks of τ2 and τ4 grow with the step length."""
    s = r.settings
    li = _lift_index(s)
    steps = np.array(s.steps)
    checks = []
    for k, name in ((0, "τ2"), (1, "τ4")):
        t = np.abs(r.peaks_straight[:, li, k])
        checks.append(
            Check(
                f"|{name}| increasing over the steps: {t[0]:.0f} → {t[-1]:.0f} N ({_monotonic(t)})",
                _monotonic(t) == "increasing",
                part=name,
            )
        )
    return Finding.judge(
        "Straight walking: peak τ2 and τ4 increase monotonically with step length",
        f"peaks over steps {1e3 * steps[0]:.0f}-{1e3 * steps[-1]:.0f} mm at lift "
        f"{1e3 * s.lifts[li]:.0f} mm: "
        + ", ".join(
            f"|τ{n}| " + " → ".join(f"{x:.0f}" for x in np.abs(r.peaks_straight[:, li, k])) + " N"
            for k, n in ((0, 2), (1, 4))
        ),
        checks,
        note="A longer step puts the stance foot further from the hip, lengthening the lever "
        "of the load about the pantograph pivots.",
    )


def _lateral_linear_row(r: Seed000Results) -> Finding:
    """Whether the lateral peak of τ8 grows about linearly with the lateral step."""
    s = r.settings
    t8 = np.abs(r.peaks_lateral[:, _lift_index(s), 2])
    r2 = _r2(np.array(s.lateral_steps), t8)
    trend = _monotonic(t8)
    return Finding.judge(
        "Lateral walking: peak τ8 increases about linearly with lateral step length",
        f"|τ8| {t8[0]:.0f} → {t8[-1]:.0f} N over lateral steps "
        f"{1e3 * s.lateral_steps[0]:.0f}-{1e3 * s.lateral_steps[-1]:.0f} mm ({trend}, "
        f"linear fit R² = {r2:.3f})",
        [
            Check(f"|τ8| increasing over the steps: {trend}", trend == "increasing"),
            Check(f"a linear fit's R² at least {LINEAR_R2:g}: {r2:.3f}", r2 >= LINEAR_R2),
        ],
        note=f"'About linearly' read as a straight line explaining at least "
        f"{100 * LINEAR_R2:.0f} % of the variance. τ8 balances the moment of the load about "
        "the swing axis, whose arm grows about linearly with the lateral foot offset.",
    )


def _lateral_dominance_row(r: Seed000Results) -> Finding:
    """Whether the lateral cylinder carries the largest force when stepping sideways."""
    s = r.settings
    names = ("cyl2", "cyl4", "cyl8")
    lever = parameters(ROBOT)["hq_a"]
    largest = np.abs(r.peaks_lateral[:, _lift_index(s), :]).argmax(axis=1)
    mixed_largest = np.abs(r.peaks_mixed).argmax(axis=1) if len(r.peaks_mixed) else np.zeros(0, int)
    every = np.concatenate([largest, mixed_largest])
    n8 = int(np.sum(every == 2))
    lateral = np.abs(r.peaks_lateral[:, _lift_index(s), :])
    mixed_text = ", ".join(
        f"({1e3 * dx:.0f}, {1e3 * dy:.0f}) mm: {largest_of(p, names)}"
        for (dx, dy), p in zip(s.mixed, np.abs(r.peaks_mixed), strict=True)
    )
    return Finding.judge(
        "Across the motions with lateral stepping the lateral cylinder (τ8) carries "
        "the largest force",
        f"the largest of the three per lateral step: {', '.join(largest_of(p, names) for p in lateral)}"
        + (f"; per mixed step (dx, dy): {mixed_text}" if mixed_text else ""),
        [
            Check(
                f"τ8 the largest in every lateral and mixed gait ('consistently'): in {n8} "
                f"of {len(every)}",
                n8 == len(every),
            )
        ],
        note=(
            "In pinleg's geometry the planar cylinders carry the load through "
            f"{1e3 * lever:.0f} mm levers and stay the most loaded, where the seed's "
            "lateral cylinder acts as a force-amplifying lever; the design000 study maps "
            "the lateral-linkage geometries where the claim holds."
            if n8 < len(every)
            else "The lateral linkage's lever makes τ8 the largest."
        ),
    )


def _straight_eta_row(r: Seed000Results, claim: str, axis: str, want: str, label: str) -> Finding:
    """η of straight walking along the steps (at every lift) or the lifts (at every step)."""
    s = r.settings
    eta_net = float(np.abs(r.eta_straight[0]).max())
    pos = r.eta_straight[VARIANTS.index("positive")]
    ab = r.eta_straight[VARIANTS.index("absolute")]
    twice = float(np.abs(ab - 2 * pos).max() / np.abs(ab).max())
    if axis == "step":  # one series per lift, along the steps
        series = [(f"lift {1e3 * x:.0f} mm", pos[:, j]) for j, x in enumerate(s.lifts)]
    else:  # one series per step, along the lifts
        series = [(f"step {1e3 * x:.0f} mm", pos[i, :]) for i, x in enumerate(s.steps)]
    trends = [_monotonic(x) for _, x in series]
    ok = sum(t == want for t in trends)
    return Finding.judge(
        claim,
        f"{label}, η_positive: "
        + "; ".join(
            f"{name} {x[0]:.4f} → {x[-1]:.4f} ({t})"
            for (name, x), t in zip(series, trends, strict=True)
        ),
        [
            Check(
                f"η_positive {want} along the {axis}s at every "
                f"{'lift' if axis == 'step' else 'step'}: {ok} of {len(series)}",
                ok == len(series),
            )
        ],
        note="A rigid, conservative leg does no net work over a periodic cycle (|η_net| ≤ "
        f"{eta_net:.1e} on every gait), so the seed's η is read as the actuators' positive "
        "work (their energy output; negative work not recovered). Paying the negative work "
        f"too (η_absolute) is the same reading: with no net work it is exactly twice "
        f"η_positive (to {twice:.0e}), so it is no second test. m is the URDF's whole robot "
        "(m_body + 4 m_leg, the seed's 'total mass including payload'); the 1200 N stance "
        "load is the seed's separate per-leg validation load, kept as the seed states it"
        + (
            "; the planar cylinders trade work through the pantograph in stance."
            if axis == "step"
            else "; a higher swing lifts and lowers the leg further."
        ),
    )


def _eta_formula_row(r: Seed000Results) -> Finding:
    """The seed's energy index as it defines it (not judged: a definition)."""
    net = VARIANTS.index("net")
    pos = VARIANTS.index("positive")
    literal = max(float(np.abs(r.eta_straight[net]).max()), float(np.abs(r.eta_lateral[net]).max()))
    low = min(float(r.eta_straight[pos].min()), float(r.eta_lateral[pos].min()))
    high = max(float(r.eta_straight[pos].max()), float(r.eta_lateral[pos].max()))
    return Finding.not_judged(
        "The energy consumption index η = P_E / (m g L₁), P_E = Σᵢ Σⱼ ∫₀ᵀ τᵢⱼ vᵢⱼ dt over "
        "the four legs' three actuators and one gait cycle",
        f"Taken literally (τ v signed, η_net): |η| ≤ {literal:.1e} on every straight and "
        f"lateral gait of the sweeps ({literal / high:.0e} of the largest η_positive); with P_E the actuators' positive work (η_positive, "
        f"the η rows' reading): {low:.4f} to {high:.4f}",
        "Not judged: a definition, not a claim. Taken literally it is the cycle's net "
        "work, which a rigid, conservative leg returns over a periodic cycle, so the literal "
        "index is zero to the cycle's quadrature and ranks no gait: the seed's trends cannot come from "
        "it. The η rows read P_E as the energy the actuators put out (their positive work, "
        "negative work not recovered), pinleg's reading, which the seed's words 'total "
        "mechanical energy output' support.",
    )


def _eta_step_row(r: Seed000Results) -> Finding:
    """Whether η of straight walking falls with the step length."""
    s = r.settings
    steps = np.array(s.steps)
    return _straight_eta_row(
        r,
        "Straight walking: η decreases with step length",
        "step",
        "decreasing",
        f"over steps {1e3 * steps[0]:.0f}-{1e3 * steps[-1]:.0f} mm",
    )


def _eta_lift_row(r: Seed000Results) -> Finding:
    """Whether η of straight walking grows with the lift height."""
    s = r.settings
    steps = np.array(s.steps)
    return _straight_eta_row(
        r,
        "Straight walking: η increases with lift height",
        "lift",
        "increasing",
        f"over lifts {1e3 * s.lifts[0]:.0f}-{1e3 * s.lifts[-1]:.0f} mm, {len(steps)} steps",
    )


def _lateral_minima(r: Seed000Results) -> tuple[np.ndarray, list[bool], str]:
    """Each lift's minimum of lateral η_positive: the step, whether interior, the text."""
    s = r.settings
    lsteps = np.array(s.lateral_steps)
    best = [
        int(np.argmin(r.eta_lateral[VARIANTS.index("positive"), :, k])) for k in range(len(s.lifts))
    ]
    interior = [0 < b < len(lsteps) - 1 for b in best]
    at = lsteps[best]
    per_lift = ", ".join(
        f"lift {1e3 * lift:.0f} mm: {1e3 * x:.0f} mm" + ("" if inner else " (edge)")
        for lift, x, inner in zip(s.lifts, at, interior, strict=True)
    )
    text = (
        f"the minimum of η_positive over lateral steps {1e3 * lsteps[0]:.0f}-"
        f"{1e3 * lsteps[-1]:.0f} mm: {per_lift}"
    )
    return at, interior, text


def _lateral_optimum_row(r: Seed000Results) -> Finding:
    """Whether η of lateral walking has an interior optimum (not monotonic in the step)."""
    _, interior, text = _lateral_minima(r)
    return Finding.judge(
        "Lateral walking: η is non-monotonic in the lateral step, with an optimum at a "
        "moderate step",
        text,
        [
            Check(
                f"an interior minimum (an optimum, not an end of the range) at every lift: "
                f"{sum(interior)} of {len(interior)}",
                all(interior),
            )
        ],
        note="η divides the cycle's work by the distance travelled: an optimum exists iff "
        "the work per cycle grows slower than the stride at short steps and faster at long "
        "ones. At short steps the swing's lift work stays while the distance shrinks, so η "
        "rises towards the smallest step; the grid reaches "
        f"{1e3 * r.settings.lateral_steps[0]:.0f} mm so that a minimum at its short end "
        "would be an edge, not an optimum missed below the grid. Its location is the next "
        "row.",
    )


def _lateral_optimum_location_row(r: Seed000Results) -> Finding:
    """Where the lateral optimum lies, judged on the location (on pinleg's leg)."""
    at, interior, text = _lateral_minima(r)
    lo, hi = OPTIMUM_STEP * (1 - ABOUT), OPTIMUM_STEP * (1 + ABOUT)
    near = [
        bool(inner and lo - 1e-12 <= x <= hi + 1e-12) for x, inner in zip(at, interior, strict=True)
    ]
    return Finding.judge(
        "Lateral walking: the η optimum lies around 100 mm of lateral step (for the analyzed "
        "robot geometry)",
        text,
        [
            Check(
                f"an interior minimum within {1e3 * lo:.0f}-{1e3 * hi:.0f} mm ('around 100', "
                f"one significant figure) at every lift: {sum(near)} of {len(near)}",
                all(near),
            )
        ],
        "A location claim, judged on the location, on pinleg's leg as the τ8 row is (the "
        "seed's leg has no dimensions in the paper). Where the work per cycle overtakes the "
        "stride depends on the leg's dimensions and masses, so the verdict says whether "
        "this architecture puts the optimum there, not where the seed's own leg does. The "
        "existence of an optimum is judged in the row above.",
    )


def _lateral_eta_lift_row(r: Seed000Results) -> Finding:
    """Whether η of lateral walking grows with the lift height, at every lateral step."""
    s = r.settings
    eta = r.eta_lateral[VARIANTS.index("positive")]
    trends = [_monotonic(eta[i, :]) for i in range(len(s.lateral_steps))]
    ok = sum(t == "increasing" for t in trends)
    return Finding.judge(
        "Lateral walking: η increases with lift height",
        f"η_positive over lifts {1e3 * s.lifts[0]:.0f}-{1e3 * s.lifts[-1]:.0f} mm: "
        + "; ".join(
            f"lateral step {1e3 * x:.0f} mm {eta[i, 0]:.4f} → {eta[i, -1]:.4f} ({t})"
            for i, (x, t) in enumerate(zip(s.lateral_steps, trends, strict=True))
        ),
        [
            Check(
                f"η_positive increasing over the lifts at every lateral step: {ok} of "
                f"{len(trends)}",
                ok == len(trends),
            )
        ],
        note="A higher swing lifts and lowers the leg's mass further each cycle, work the "
        "actuators cannot take back (η_absolute is twice η_positive: no second reading).",
    )


def findings(r: Seed000Results) -> list[Finding]:
    """The findings table, built from the computed arrays (no typed numbers)."""
    rows = [
        _foot_point_row(r),
        _amplification_row(r),
        _jv_row(r),
        _virtual_work_row(r),
        _lagrangian_row(r),
        _cycle_forces_row(r),
        _peak_at_touchdown_row(r),
        _lift_independence_row(r),
        _straight_lateral_zero_row(r),
        _straight_monotonic_row(r),
        _lateral_linear_row(r),
        _lateral_dominance_row(r),
        _eta_formula_row(r),
        _eta_step_row(r),
        _eta_lift_row(r),
        _lateral_optimum_row(r),
        _lateral_optimum_location_row(r),
        _lateral_eta_lift_row(r),
    ]
    if r.sizing:
        rows.append(_hydraulics(r))
    if r.touchdown:
        rows += [_impact_row(r), _buffer_row(r)]
    return rows


def _touchdown_gait_peaks(r: Seed000Results) -> tuple[dict, dict]:
    """Each gait's (cycle, touchdown curve) and its cycle's absolute peak forces."""
    cycles = {"straight": (r.straight, r.touchdown[0]), "lateral": (r.lateral, r.touchdown[1])}
    gait_peak = {g: np.abs([pk.value for pk in c.peaks().values()]) for g, (c, _) in cycles.items()}
    return cycles, gait_peak


def _impact_row(r: Seed000Results) -> Finding:
    """The impact claim: landings over the speeds the gait implies, on every buffer."""
    s = r.settings
    names = r.straight.actuators
    claim = (
        "Each actuator's maximum force comes at foot impact at the beginning of stance, "
        "governed by the need to decelerate the leg's mass and manage the impact impulse"
    )
    cycles, gait_peak = _touchdown_gait_peaks(r)
    curve = r.touchdown[1]  # the seed's validation gait
    impulses = ", ".join(f"{n} {abs(curve.impulse[k]):.3g} N·s" for k, n in enumerate(names))
    if r.landing_peaks.shape[1] == 0:
        return Finding.not_judged(
            claim,
            f"a rigid impact at {s.touchdown_speed:g} m/s at the lateral touchdown gives the "
            f"impulses {impulses}",
            "Not judged: these results hold no landing-speed sweep; run() lands the held leg "
            "at speeds from 0 to the swing's fastest descent on every swept buffer.",
        )
    stiff = float(s.buffer_stiffness[-1])
    checks, measured, ratios = [], [], []
    for gi, (g, cols) in enumerate(GAIT_CYLINDERS.items()):
        speeds = r.landing_speeds[gi]
        standing = np.abs(cycles[g][1].standing)
        per = []
        for k in cols:
            lows = np.abs(r.landing_peaks[gi, :, -1, k])  # the stiff foot, at each speed
            moving = speeds > 0  # speed 0 is the nominal touchdown, not an impact
            cyc = float(gait_peak[g][k])
            ratios.append(f"{g} {names[k]} {cyc / standing[k]:.3g}")
            if moving.any():
                iv = int(np.flatnonzero(moving)[np.argmin(lows[moving])])
                ok = bool(lows[iv] > cyc)
                text = (
                    f"the landing peak above the cycle's peak {cyc:.4g} N at every nonzero "
                    f"swept speed: lowest {lows[iv]:.4g} N at {speeds[iv]:.2g} m/s"
                )
            else:
                ok, text = False, "the landing peak above the cycle's peak: no nonzero speed swept"
            per.append(
                f"{names[k]} " + " → ".join(f"{x:.4g}" for x in lows) + f" N (cycle {cyc:.4g} N)"
            )
            checks.append(Check(text, ok, part=f"{g} {names[k]}"))
        measured.append(
            f"{g} touchdown, speeds "
            + ", ".join(f"{v:.2g}" for v in speeds)
            + " m/s: "
            + "; ".join(per)
        )
    base = float(np.abs(r.landing_peaks[1, 0, -1, 0]))
    gain = float(np.abs(r.landing_peaks[1, -1, -1, 0])) / base if base > 0 else float("inf")
    return Finding.judge(
        claim,
        "pinleg's landing model (a variant: every input of the scenario is pinleg's, "
        "none is the seed's): a held leg landing at its touchdown postures on a stiff foot "
        f"({stiff:.0e} N/m, damping ratio {s.buffer_damping:g}: no buffer), carrying the "
        f"{curve.carried_mass:.0f} kg whose weight is the stance load, at speeds from 0 (the "
        "cycloidal swing's nominal touchdown) to the swing's fastest descent (a touchdown "
        "early in it); each cylinder's landing peak: "
        + "; ".join(measured)
        + f"; a rigid impact at {s.touchdown_speed:g} m/s at the lateral touchdown gives the "
        f"impulses {impulses}",
        checks,
        note="Speed 0 is the cycloid's nominal touchdown, not an impact, so it is reported "
        "but not judged: there the weight arrives at once and overshoots the standing load "
        f"{curve.sudden:.3g} times at the study's chosen damping ratio {s.buffer_damping:g} "
        "(a setting, not a number of the seed), and a cylinder's landing peak beats its cycle "
        "peak iff that overshoot exceeds the cycle peak over the standing load at the "
        "touchdown posture (" + ", ".join(ratios) + "), so the slow end depends on ζ. "
        "The speed (the impulse) raises the peaks, on the stiff foot "
        f"{gain:.3g} times at the fastest descent. The seed gives no landing: its cycloid "
        "touches down at rest, and it states no speed, foot stiffness, damping or mass, so "
        "the landing speeds, the foot's stiffness and damping ratio and the carried mass "
        "are pinleg's choices and the verdict is on this variant. The mass read: the seed "
        "says 'the leg's mass'; pinleg lands the leg carrying the mass whose weight is the "
        "seed's 1200 N stance load (the leg's own included), because in the seed's "
        "validation that load arrives at touchdown; the literal reading, the leg's own mass "
        "alone landing, is not swept (a mass several times smaller, with smaller impulses). "
        "A buffer lowers the peaks (next row). pinleg's gait "
        "itself has no impact (its swing meets the ground at rest); straight walking's cyl8 "
        "is left out (its force is zero in the seed).",
    )


def _buffer_row(r: Seed000Results) -> Finding:
    """The foot buffer the seed sizes from the impact peak."""
    s = r.settings
    names = r.straight.actuators
    planar = [names.index(n) for n in ("cyl2", "cyl4")]
    cycles, gait_peak = _touchdown_gait_peaks(r)
    curve = r.touchdown[1]  # the seed's validation gait
    k_top = float(curve.stiffness[-1])
    grows = bool(np.all(np.diff(np.abs(curve.peak_actuator[:, planar]), axis=0) > 0))
    limits = load(ROBOT).actuator_effort_limits
    parts, rated = [], {}
    for g, (_, c) in cycles.items():
        rated[g] = c.stiffest_within(limits)
        floor = c.sudden * np.abs(c.standing[planar]).max()
        parts.append(
            f"{g} touchdown: the stiffest buffer within the force limits "
            + (f"{rated[g]:.3g} N/m" if np.isfinite(rated[g]) else "none")
            + " (peak foot force there "
            + (
                f"{c.peak_foot_force[list(c.stiffness).index(rated[g])]:.4g} N"
                if np.isfinite(rated[g])
                else "n/a"
            )
            + f"); the softest buffer's planar peak "
            f"{np.abs(c.peak_actuator[0, planar]).max():.4g} N against the sudden "
            f"load's floor {c.sudden:.3g} u M g = {floor:.4g} N and the cycle's "
            f"{gait_peak[g][planar].max():.4g} N"
        )
    soft_ok = bool(np.isfinite(rated["lateral"]))
    stiff_over = bool(np.any(np.abs(curve.peak_actuator[-1]) > np.abs(limits)))
    return Finding.judge(
        "Buffer mechanisms, such as a foot-mounted spring system, mitigate shock loads and "
        "protect the actuation system (the seed's design insight from the touchdown peak)",
        f"pinleg's landing model (a variant, as in the impact row): landings at "
        f"{s.touchdown_speed:g} m/s on buffers of {curve.stiffness[0]:.0e}-"
        f"{k_top:.0e} N/m; the stiffest foot exceeds a limit: {stiff_over}; " + "; ".join(parts),
        [
            Check(
                "the planar cylinders' landing peaks at the lateral touchdown (the seed's "
                "validation gait) fall at every step to a softer buffer: "
                + ("they do" if grows else "they do not"),
                grows,
                "mitigate",
            ),
            Check(
                "some swept buffer keeps every cylinder within its URDF force limit at the "
                "lateral touchdown: "
                + (f"up to {rated['lateral']:.3g} N/m" if soft_ok else "none of the swept"),
                soft_ok,
                "protect",
            ),
        ],
        "Judged on pinleg's landing variant (the seed's gait lands at rest and it sizes no "
        "buffer): the landing speed is the study's touchdown_speed setting, a scenario (a "
        "terrain or timing error of the swing), not a number of the seed. The buffer "
        "spreads the impulse over its compression time, about "
        f"π √(M/k)/2, so a softer buffer lowers the peak, down to {curve.sudden:.3g} times "
        "the standing load (the whole weight arriving at once overshoots it).",
    )


def _hydraulics(r: Seed000Results) -> Finding:
    """The hydraulic system the two single cycles ask for (from the sizing)."""
    s = r.settings
    parts, worst = [], (0.0, "", "")
    for label, sz in zip(("straight", "lateral"), r.sizing, strict=True):
        cyl = sz.cylinders
        top = max(cyl, key=lambda n: cyl[n].peak_pressure)
        c = cyl[top]
        side = (
            "cap side (a push)" if c.cap_loaded[int(np.argmax(c.pressure))] else "rod side (a pull)"
        )
        if c.peak_pressure > worst[0]:
            worst = (c.peak_pressure, top, side)
        parts.append(
            f"{label} walk: peak pressure {c.peak_pressure / MPA:.3g} MPa ({top}, {side}), "
            f"supply {sz.supply_pressure / MPA:.3g} MPa, pump flow peak "
            f"{sz.pump_peak_flow / L_PER_MIN:.3g} L/min and mean {sz.pump_mean_flow / L_PER_MIN:.3g} "
            f"L/min, supply energy {sz.supply_energy:.4g} J per cycle against "
            f"{sum(sz.positive_work):.4g} J of positive work"
        )
    bores = {(c.cylinder.bore, c.cylinder.rod) for sz in r.sizing for c in sz.cylinders.values()}
    ratios = [sz.supply_energy / sum(sz.positive_work) for sz in r.sizing]
    bore_text = "; ".join(f"bore {1e3 * b:.3g} mm, rod {1e3 * d:.3g} mm" for b, d in bores)
    return Finding.not_judged(
        "The peak cylinder forces set the hydraulic system's pressure rating",
        f"with pinleg's assumed cylinders ({bore_text}), steps "
        f"{1e3 * s.step:.0f} / {1e3 * s.lateral_step:.0f} mm: " + "; ".join(parts),
        "Not judged: the seed states the use, not a rating to compare with; the study sizes "
        f"the hydraulics instead. The rating must cover {worst[0] / MPA:.3g} MPa ({worst[1]}, "
        f"{worst[2]}"
        + (
            ": a pull loads the smaller rod-side area, so the pressure peak need not come "
            "with the force peak)"
            if "rod" in worst[2]
            else ")"
        )
        + f", and a constant-pressure supply spends {min(ratios):.2g} to "
        f"{max(ratios):.2g} times the cylinders' positive work, the rest throttled in the "
        "valves.",
    )


def _plot_forces_cycle(r: Seed000Results, out: Path, files: list[Path]) -> None:
    """The cylinder forces over one straight and one lateral cycle."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8), sharey=False)
    for ax, res, title in (
        (axes[0], r.straight, "straight walk"),
        (axes[1], r.lateral, "lateral walk"),
    ):
        for k, name in enumerate(res.actuators):
            ax.plot(res.phase, res.tau_act[:, k] / 1e3, label=name)
        ax.axvline(r.touchdown_phase, color="k", lw=0.8, ls="--")
        ax.set_xlabel("phase (swing | stance)")
        ax.set_ylabel("cylinder force [kN]")
        ax.set_title(title)
        ax.legend()
    save_figure(fig, out / "forces_cycle.png", files)


def _plot_peaks_vs_step(r: Seed000Results, out: Path, files: list[Path]) -> None:
    """The peak forces against the step length, straight and lateral."""
    import matplotlib.pyplot as plt

    s = r.settings
    li = _lift_index(s)
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8))
    for k, name in enumerate(("cyl2", "cyl4")):
        axes[0].plot(
            1e3 * np.array(s.steps), np.abs(r.peaks_straight[:, li, k]) / 1e3, "o-", label=name
        )
    axes[0].set_title("straight walk: peak force vs step length")
    for k, name in enumerate(("cyl2", "cyl4", "cyl8")):
        axes[1].plot(
            1e3 * np.array(s.lateral_steps),
            np.abs(r.peaks_lateral[:, li, k]) / 1e3,
            "o-",
            label=name,
        )
    axes[1].set_title("lateral walk: peak force vs lateral step")
    for ax in axes:
        ax.set_xlabel("step length [mm]")
        ax.set_ylabel("|peak force| [kN]")
        ax.legend()
    save_figure(fig, out / "peaks_vs_step.png", files)


def _plot_eta(r: Seed000Results, out: Path, files: list[Path]) -> None:
    """η (positive work) against the step length, per lift, straight and lateral."""
    import matplotlib.pyplot as plt

    s = r.settings
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8))
    for j, lift in enumerate(s.lifts):
        axes[0].plot(
            1e3 * np.array(s.steps),
            r.eta_straight[1, :, j],
            "o-",
            label=f"lift {1e3 * lift:.0f} mm",
        )
        axes[1].plot(
            1e3 * np.array(s.lateral_steps),
            r.eta_lateral[1, :, j],
            "o-",
            label=f"lift {1e3 * lift:.0f} mm",
        )
    axes[0].set_title("straight walk: η (positive work)")
    axes[1].set_title("lateral walk: η (positive work)")
    for ax in axes:
        ax.set_xlabel("step length [mm]")
        ax.set_ylabel("η [1]")
        ax.legend(fontsize=7)
    save_figure(fig, out / "eta.png", files)


def _plot_hydraulics(r: Seed000Results, out: Path, files: list[Path]) -> None:
    """The oil each cylinder asks for along the two cycles (pressure and flow)."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(11, 6), sharex=True)
    for col, (label, cycle, sz) in enumerate(
        zip(("straight walk", "lateral walk"), (r.straight, r.lateral), r.sizing, strict=True)
    ):
        for name, c in sz.cylinders.items():
            axes[0, col].plot(cycle.phase, c.pressure / MPA, label=name)
            axes[1, col].plot(cycle.phase, c.flow / L_PER_MIN, label=name)
        axes[0, col].set_title(
            f"{label}: loaded-chamber pressure (supply {sz.supply_pressure / MPA:.2g} MPa)"
        )
        axes[1, col].set_title(
            f"flow into the growing chamber (pump peak {sz.pump_peak_flow / L_PER_MIN:.3g} L/min)"
        )
        axes[0, col].set_ylabel("MPa")
        axes[1, col].set_ylabel("L/min")
        axes[1, col].set_xlabel("phase")
        axes[0, col].legend()
    save_figure(fig, out / "hydraulics.png", files)


def _plot_buffer(r: Seed000Results, out: Path, files: list[Path]) -> None:
    """The buffer-design curve and the foot force of three buffers' landings."""
    import matplotlib.pyplot as plt

    s = r.settings
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8))
    limits = np.abs(load(ROBOT).actuator_effort_limits)
    for label, tc, ls in (("straight", r.touchdown[0], "--"), ("lateral", r.touchdown[1], "-")):
        for k, name in enumerate(tc.actuators):
            axes[0].loglog(
                tc.stiffness,
                np.abs(tc.peak_actuator[:, k]),
                ls,
                marker="o",
                ms=3,
                color=f"C{k}",
                label=f"{name}, {label} touchdown",
            )
    for k in range(len(limits)):
        axes[0].axhline(limits[k], color=f"C{k}", lw=0.8, ls=":")
    axes[0].set_xlabel("buffer stiffness [N/m]")
    axes[0].set_ylabel("peak cylinder force [N] (dotted: force limits)")
    axes[0].set_title(f"landing at {s.touchdown_speed:g} m/s, damping ratio {s.buffer_damping:g}")
    axes[0].legend(fontsize=6)
    tc = r.touchdown[1]
    for k in sorted({0, len(tc.stiffness) // 2, len(tc.stiffness) - 1}):
        resp = buffered_landing(tc.carried_mass, tc.speed, tc.stiffness[k], tc.damping_ratio)
        axes[1].plot(1e3 * resp.t, resp.force / 1e3, label=f"k = {tc.stiffness[k]:.0e} N/m")
    axes[1].axhline(tc.carried_mass * 9.81 / 1e3, color="k", lw=0.8, ls="--", label="standing load")
    axes[1].set_xlabel("time from contact [ms]")
    axes[1].set_ylabel("foot force [kN]")
    axes[1].set_xscale("log")
    axes[1].set_title(f"foot force until the fall turns ({tc.carried_mass:.0f} kg)")
    axes[1].legend(fontsize=7)
    save_figure(fig, out / "buffer.png", files)


def _data_arrays(r: Seed000Results) -> dict:
    """The arrays of ``seed000.npz``."""
    s = r.settings
    return dict(
        steps=s.steps,
        lateral_steps=s.lateral_steps,
        lifts=s.lifts,
        peaks_straight=r.peaks_straight,
        peaks_lateral=r.peaks_lateral,
        peaks_mixed=r.peaks_mixed,
        mixed_steps=np.array(s.mixed),
        peak_phase_straight=r.peak_phase_straight,
        peak_phase_lateral=r.peak_phase_lateral,
        eta_straight=r.eta_straight,
        eta_lateral=r.eta_lateral,
        variants=VARIANTS,
        mass=r.mass,
        buffer_stiffness=np.array(s.buffer_stiffness),
        buffer_peaks=np.array([c.peak_actuator for c in r.touchdown]),
        touchdown_impulses=np.array([c.impulse for c in r.touchdown]),
        landing_speeds=r.landing_speeds,
        landing_peaks=r.landing_peaks,
    )


def write(r: Seed000Results, out: Path) -> list[Path]:
    """Figures (PNG), data (npz, CSV) and the findings table into ``out``."""
    import matplotlib

    matplotlib.use("Agg")

    out.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    _plot_forces_cycle(r, out, files)
    _plot_peaks_vs_step(r, out, files)
    _plot_eta(r, out, files)
    if r.sizing:  # the oil each cylinder asks for along the two cycles
        _plot_hydraulics(r, out, files)
    if r.touchdown:  # the buffer-design curve
        _plot_buffer(r, out, files)
    r.straight.save_csv(out / "straight_cycle.csv")
    r.lateral.save_csv(out / "lateral_cycle.csv")
    return save_results(out, "seed000", _data_arrays(r), r.findings, files)


def animation(r: Seed000Results) -> Animation:
    """One cycle of straight walking, with the stance force and the cylinder forces."""
    return gait_animation(ROBOT, r.straight)


STUDY = Study(
    "seed000",
    "000",
    ROBOT,
    *describe(__doc__),
    settings=Settings,
    run=run,
    write=write,
    findings=lambda r: r.findings,
    animation=animation,
)
