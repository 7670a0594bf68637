"""Study of seed 002: the bionic ostrich wheel-legged robot (five-bar legs, LQR balance).

On ``ostrich_leg`` and ``ostrich`` (pinleg's own lengths and masses: the seed gives none):

1. the five-bar's workspace over the crank ranges, with its singular poses: serial (the
   foot Jacobian loses rank, cond(J_p) → ∞) and parallel (the passive joints lose their
   determination: A-B-C or A = C aligned), reached by continuation from the working
   branch (a few poses past a parallel singularity lie on the other assembly);
   the seed's forward and inverse kinematics (:mod:`pinleg.references.fivebar`) against
   pinleg's assembly at every pose of the map;
2. statics: the crank torques for a vertical foot force, from pinleg's virtual work
   (``τ = −J_pᵀ F``), against the seed's ``M_O = x_E F`` and ``M_D = (x_E − L5) F`` for
   what the leg's driven ends O and D carry (they are the moments of F about O and D, what
   a serial hip would carry), and the torques at the five-bar's dead point (crank DC in
   line with rod CB);
3. balance: the robot on its wheels as an inverted pendulum on a cart, with the pendulum's
   mass, centre of mass and inertia computed from the full Pinocchio model at each leg height
   (legs locked), linearized at upright, and the seed's reduced model (a point mass at the
   same height, the wheels a sliding cart) beside it; the seed's design (an LQR on its
   point-mass cart-pole, ``scipy.linalg.solve_continuous_are``, its force input carried by
   the wheel torque) applied to the full robot's linearization at each leg height and to the
   full nonlinear model after a push; pinleg's own LQR on the full model for a push, a speed
   change and an emergency stop;
4. the wheel motor's electrical dynamics: the seed's motor table (12 V, 0.53 A, 0.11 N·m,
   945 and 1250 rpm) read as one DC motor, the state extended with its current and the
   voltage as input (:func:`pinleg.studies.wheeled.electrical`); the seed's LQR on
   ``(θ, ω, i)`` with cost ``q₁₁ θ² + q₂₂ ω² + q₃₃ i² + r U²`` applied to the whole robot,
   and pinleg's on ``(x, θ, ẋ, θ̇, i)``, recovering the push within the 12 V supply;
5. a findings table.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pinocchio as pin

from pinleg import analysis, control, dynamics, gait
from pinleg import dynamics as dyn
from pinleg import kinematics as kin
from pinleg.analysis import LipmWalk, lipm_walk
from pinleg.analysis.sizing import Sizing, size_actuators
from pinleg.control import CartPole
from pinleg.control.lqr import GRAVITY
from pinleg.exceptions import PinlegError
from pinleg.model.loader import load
from pinleg.model.mechanism import Mechanism
from pinleg.model.registry import parameters
from pinleg.references import fivebar
from pinleg.studies import wheeled
from pinleg.studies.base import Animation, Study, describe
from pinleg.studies.findings import Check, Finding, save_figure, save_results, within
from pinleg.studies.wheeled import WheelMotor

ROBOT = "ostrich_leg"
#: The seed's wheel motor, as its table prints it (the 3510 gimbal motor): rated voltage
#: [V], current [A] and torque [N·m], rated and maximum speed [rpm].
SEED_MOTOR = {
    "voltage": 12.0,
    "current": 0.53,
    "torque": 0.11,
    "rated_rpm": 945.0,
    "max_rpm": 1250.0,
}
#: Half a unit of the last digit the seed's table prints of each value: its precision.
SEED_MOTOR_ROUNDING = {
    "voltage": 0.5,
    "current": 0.005,
    "torque": 0.005,
    "rated_rpm": 0.5,
    "max_rpm": 0.5,
}
RPM = 2 * np.pi / 60
#: The name, in :attr:`Seed002Results.runs`, of the push recovery under the seed's design.
SEED_PUSH = "push recovery, seed's design"


@dataclass(frozen=True)
class Settings:
    """Study parameters (SI).

    Attributes:
        grid: Samples per crank axis of the workspace map.
        spread: Fraction of each crank's range that the map covers.
        foot_force: Vertical ground force on the foot for the statics [N].
        heights: Leg heights (wheel axle below the hips) of the balance study [m].
        q_weights: LQR state weights on (x, θ, ẋ, θ̇).
        r_weight: LQR input weight.
        push: Initial pitch rate of the push recovery [rad/s].
        speed: Reference speed of the speed change [m/s].
        duration: Simulated time of each scenario [s].
        run_step, run_lift, run_period, run_samples: The running gait of the kinetostatics
            (step [m], lift [m], period [s], samples per cycle).
        lipm_step, lipm_time: Step length [m] and step time [s] of the LIPM walk.
        lipm_lift: Swing wheel's lift in that walk [m].
        lipm_samples: Samples per step of that walk.
        contact_patch: Half the length of a wheel's contact patch along the tread [m] (a
            pinleg assumption for a small rubber tyre): with the wheel's half width, the
            support region of a stance wheel about its contact point.
        motor_inductance: The wheel motor's inductance [H] (the seed's table gives none: a
            pinleg assumption, of the order of a gimbal motor's).
        current_weight: LQR weight on the current, ``q₃₃`` [1/A²].
        voltage_weight: LQR weight on the voltage, ``r`` [1/V²].
    """

    grid: int = 41
    spread: float = 0.9
    foot_force: float = 30.0
    heights: tuple[float, ...] = (0.30, 0.34, 0.38)
    q_weights: tuple[float, float, float, float] = (10.0, 100.0, 1.0, 10.0)
    r_weight: float = 1.0
    push: float = 1.0
    speed: float = 0.5
    duration: float = 4.0
    run_step: float = 0.10
    run_lift: float = 0.03
    run_period: float = 0.5
    run_samples: int = 120
    lipm_step: float = 0.15
    lipm_time: float = 0.5
    lipm_lift: float = 0.03
    lipm_samples: int = 50
    contact_patch: float = 0.005
    motor_inductance: float = 2e-3
    current_weight: float = 0.01
    voltage_weight: float = 0.1

    @classmethod
    def quick(cls) -> Settings:
        """A coarse version for tests."""
        return cls(grid=15, run_samples=40, lipm_samples=20)


def _pivots(leg: Mechanism, q: np.ndarray) -> tuple[np.ndarray, ...]:
    """Pivots O, A, B (the cut joint on AB's side) and D at ``q`` [m], leg frame."""
    data = leg.data
    pin.forwardKinematics(leg.model, data, q)
    cut = leg.closures[0]
    b = (data.oMi[cut.joint1] * cut.placement1).translation
    o, a, d = (
        data.oMi[leg.model.getJointId(n)].translation for n in ("crank_O", "knee_A", "crank_D")
    )
    return o.copy(), a.copy(), b.copy(), d.copy()


@dataclass(frozen=True)
class MultibodyWalk:
    """The LIPM walk carried out by the full ``ostrich`` model.

    Attributes:
        t: Sample times [s], shape ``(N,)``.
        q: Configurations: the CoM on the plan, the stance wheel on its support point, the
            swing wheel on a cycloid, the body upright, shape ``(N, nq)``.
        zmp: The full model's ZMP (:func:`pinleg.analysis.zmp.multibody_zmp`) [m],
            shape ``(N, 2)``.
        support: The stance wheel's contact point [m], shape ``(N, 2)``.
        valid: Samples away from the support switches, where finite differences in time
            are smooth (the ZMP jumps at a switch), shape ``(N,)``.
        com_error: Largest distance of the model's CoM from the plan [m].
    """

    t: np.ndarray
    q: np.ndarray
    zmp: np.ndarray
    support: np.ndarray
    valid: np.ndarray
    com_error: float


def multibody_walk(walk: LipmWalk, lift: float, com_height: float) -> MultibodyWalk:
    """Carry out a planned LIPM walk with the whole ``ostrich`` model and take its ZMP.

    At every sample the base is moved so that the model's centre of mass sits on the plan
    (x from the LIPM, z at ``com_height`` above the ground, y and the body's attitude as in
    the reference posture), with the stance wheel's axle above its support point and the
    swing wheel on a cycloid (``lift`` [m] high) from the previous support to the next; the
    legs reach them by :func:`pinleg.kinematics.inverse_kinematics`. Velocities and
    accelerations are central differences in time on the configuration manifold.
    """
    rob = load("ostrich")
    r_w = parameters(ROBOT)["ost_r_wheel"]
    feet = rob.feet  # left first: the left wheel stands on the even steps
    pin.framesForwardKinematics(rob.model, rob.data, rob.q0)
    side_y = [rob.data.oMf[rob.model.getFrameId(f)].translation[1] for f in feet]
    dt = float(walk.t[1] - walk.t[0])
    step_len = float(walk.feet[1] - walk.feet[0])
    q = rob.q0.copy()  # stood on the ground, its CoM over the plan's start
    c0 = pin.centerOfMass(rob.model, rob.data, q)
    q[:3] += [walk.com[0] - c0[0], 0.0, com_height - c0[2]]
    qs, support, com_err = [], [], 0.0
    n_per = int(np.sum(walk.step == 0))
    for i, (x_c, k) in enumerate(zip(walk.com, walk.step, strict=True)):
        tau = (i % n_per) / n_per  # phase within the step
        stance, swing = k % 2, 1 - k % 2
        x0, x1 = walk.feet[k] - step_len, walk.feet[k] + step_len
        s_ = tau - np.sin(2 * np.pi * tau) / (2 * np.pi)
        targets = {
            feet[stance]: np.array([walk.feet[k], side_y[stance], r_w]),
            feet[swing]: np.array(
                [x0 + (x1 - x0) * s_, side_y[swing], r_w + lift * (1 - np.cos(2 * np.pi * tau)) / 2]
            ),
        }
        for _ in range(30):  # move the base until the CoM is on the plan
            q = kin.inverse_kinematics(rob, targets=targets, q_guess=q).q
            c = pin.centerOfMass(rob.model, rob.data, q)
            err = np.array([x_c - c[0], 0.0, com_height - c[2]])
            if np.abs(err).max() < 1e-10:
                break
            q[:3] += err
        com_err = max(com_err, float(np.abs(err).max()))
        qs.append(q.copy())
        support.append((walk.feet[k], side_y[stance]))
    qa = np.array(qs)
    n = len(qa)
    v = np.zeros((n, rob.nv))
    a = np.zeros((n, rob.nv))
    for i in range(1, n - 1):
        back = pin.difference(rob.model, qa[i - 1], qa[i])
        ahead = pin.difference(rob.model, qa[i], qa[i + 1])
        v[i], a[i] = (back + ahead) / (2 * dt), (ahead - back) / dt**2
    valid = np.zeros(n, bool)
    valid[1:-1] = True
    switch = np.flatnonzero(np.diff(walk.step)) + 1  # first sample of each new step
    for j in switch:
        valid[max(0, j - 1) : j + 2] = False
    zmp_all = np.full((n, 2), np.nan)
    zmp_all[valid] = analysis.multibody_zmp(rob, qa[valid], v[valid], a[valid])
    return MultibodyWalk(
        t=walk.t, q=qa, zmp=zmp_all, support=np.array(support), valid=valid, com_error=com_err
    )


def seed_motor(inductance: float) -> WheelMotor:
    """The seed's wheel motor as one DC motor (hub drive, gear 1).

    ``k = U/ω_max`` from the no-load speed and ``R = (U − k ω_rated)/I_rated`` from the rated
    point: the voltage side of its table. Its rated torque would need ``k = τ/I``, which the
    findings compare.
    """
    m = SEED_MOTOR
    k = m["voltage"] / (m["max_rpm"] * RPM)
    r = (m["voltage"] - k * m["rated_rpm"] * RPM) / m["current"]
    return WheelMotor(constant=k, resistance=r, inductance=inductance, voltage=m["voltage"])


#: The seed's LQR state within pinleg's ``(x, θ, ẋ, θ̇, i)``: pitch, pitch rate, current.
SEED_STATE = [1, 3, 4]


def _motor_designs(
    robot: wheeled.WheeledRobot, a: np.ndarray, b: np.ndarray, motor: WheelMotor, s: Settings
) -> tuple[np.ndarray, np.ndarray, tuple]:
    """The LQR with the motor (pinleg's state), and the seed's on ``(θ, ω, i)`` (design, whole robot)."""
    a5, b5 = wheeled.electrical(robot, a, b, motor)
    k5, eig5 = control.lqr(a5, b5, (*s.q_weights, s.current_weight), s.voltage_weight)
    sel = SEED_STATE
    q3 = [(*s.q_weights, s.current_weight)[i] for i in sel]
    k3, eig3 = control.lqr(a5[np.ix_(sel, sel)], b5[sel], q3, s.voltage_weight)
    whole = np.zeros((1, 5))
    whole[0, sel] = k3[0]
    return k5, eig5, (eig3, np.linalg.eigvals(a5 - b5 @ whole))


def _lqr(a: np.ndarray, b: np.ndarray, s: Settings) -> tuple[np.ndarray, np.ndarray]:
    """The study's LQR design: gain and closed-loop eigenvalues with its weights."""
    return control.lqr(a, b, s.q_weights, s.r_weight)


def _seed_gain(
    robot: wheeled.WheeledRobot, b_full: np.ndarray, point: CartPole, s: Settings
) -> np.ndarray:
    """The seed's design as a wheel-torque gain on the full robot's ``(x, θ, ẋ, θ̇)``.

    The LQR of the seed's point-mass cart-pole (force ``u`` on the cart, the study's
    weights); ``u`` is carried by the two wheels' torques, ``u = 2 τ / r``, in the sense
    that drives the axle forward (the sign of the full model's ``∂ẍ/∂τ``).
    """
    k_force = _lqr(*point.matrices(), s)[0]
    return float(np.sign(b_full[2, 0])) * robot.radius / 2 * k_force


@dataclass(frozen=True)
class Seed002Results:
    """Everything the study computed.

    Attributes:
        settings: The parameters.
        alpha, beta: Crank angles of the map [rad], shape ``(G,)`` each.
        foot: Foot E over the map [m], shape ``(G, G, 2)`` (x, z; NaN where not assembled).
        cond: cond(J_p) over the map, shape ``(G, G)`` (inf at a singular pose).
        cond_dependent: Largest entry of the velocity basis G, the passive joints' rate per
            crank rate [1] (large near a parallel singularity, where a condition number of
            the passive block alone can stay moderate), shape ``(G, G)``.
        parallel_singular: Where the passive joints lose their determination, ``(G, G)``.
        tau: pinleg's crank torques for the foot force [N·m], shape ``(G, G, 2)``.
        seed_moments: The seed's ``M_O, M_D`` [N·m], shape ``(G, G, 2)``, from the model's
            crank and link angles.
        moments: The moments of the foot force about O and D from the model's foot position
            (about −y, the seed's sense) [N·m], shape ``(G, G, 2)``.
        dead_point_tau_d: Crank D's torque at the five-bar's dead point (crank DC in line
            with rod CB, at the reference crank O angle) for the foot force [N·m].
        dead_point_tau_o: Crank O's torque there [N·m].
        dead_point_rod_angle: Rod CB's angle from the vertical there [rad].
        plants: ``{height: (full, point_mass)}`` cart-poles.
        eigs: ``{height: closed-loop eigenvalues}`` with the full-model LQR.
        eigs_point: The seed's point-mass cart-pole's own LQR (force input).
        eigs_cartpole: The composite cart-pole's own LQR (force input), to compare with it.
        runs: ``{scenario: (t, states)}`` on the full multibody model at the middle height,
            states ``(x, θ, ẋ, θ̇)``: pinleg's LQR's push recovery, speed change and
            emergency stop, and the push under the seed's design (:data:`SEED_PUSH`).
        a_gap: ``{height: max |A_full − A_cart-pole|}``: the full model's identified state
            matrix against the composite cart-pole's.
        wheel_drift: Largest wheel-height error of those runs [m].
        hinge_reactions: ``{hinge: (N,)}`` reaction magnitudes [N] along the running gait
            (O, D, A, C: tree joints; B: the cut joint).
        run_phase: Phase of those samples [1], shape ``(N,)``.
        run_tau: Crank torques along the run [N·m], shape ``(N, 2)``.
        lipm: The planned LIPM walk.
        lipm_com_height: Its CoM height (the robot's, at the reference posture) [m].
        walk_multibody: The same walk carried out by the full model, with its ZMP.
        run_sizing: The actuator sizing of the running gait
            (:func:`pinleg.analysis.sizing.size_actuators`).
        motor: The seed's wheel motor as one DC motor (:func:`seed_motor`), or None.
        eigs_seed_design: ``{height: eigenvalues}`` of the full robot's linearization under
            the seed's design: the LQR of its point-mass cart-pole, the force ``u`` on the
            cart carried by the wheel torque ``τ = u r / 2`` on each wheel.
        fall_rates: ``{height: rate}``: the full robot's open-loop unstable eigenvalue with
            free wheels [1/s].
        eigs_motor: ``{height: eigenvalues}`` of pinleg's LQR on ``(x, θ, ẋ, θ̇, i)``.
        eigs_seed_state: ``{height: (design, whole)}``: the eigenvalues of the seed's LQR on
            ``(θ, ω, i)``, on that sub-model and on the whole robot's ``(x, θ, ẋ, θ̇, i)``.
        motor_run: ``(t, states, voltage)`` of the push recovery with the motor at the middle
            height, states ``(x, θ, ẋ, θ̇, i)``, voltage [V] clipped to the supply.
        seed_pushes: ``{height: (t, states)}``: the push under the seed's design at every
            height, on the full nonlinear model.
        seed_weight_sweep: ``{height: (W,)}``: the largest real part [1/s] of the full
            robot's closed-loop poles under the seed's design with each of
            :data:`WEIGHT_SCALES`'s weight sets.
        findings: The findings table.
    """

    settings: Settings
    alpha: np.ndarray
    beta: np.ndarray
    foot: np.ndarray
    cond: np.ndarray
    cond_dependent: np.ndarray
    parallel_singular: np.ndarray
    tau: np.ndarray
    seed_moments: np.ndarray
    moments: np.ndarray
    dead_point_tau_d: float
    dead_point_tau_o: float
    plants: dict
    eigs: dict
    eigs_point: dict
    runs: dict
    eigs_cartpole: dict
    a_gap: dict
    wheel_drift: float
    hinge_reactions: dict
    run_phase: np.ndarray
    run_tau: np.ndarray
    lipm: LipmWalk
    lipm_com_height: float
    run_sizing: Sizing | None = None
    motor: WheelMotor | None = None
    eigs_motor: dict = field(default_factory=dict)
    eigs_seed_state: dict = field(default_factory=dict)
    motor_run: tuple = ()
    walk_multibody: MultibodyWalk | None = None
    dead_point_rod_angle: float = float("nan")
    eigs_seed_design: dict = field(default_factory=dict)
    fall_rates: dict = field(default_factory=dict)
    seed_pushes: dict = field(default_factory=dict)
    seed_weight_sweep: dict = field(default_factory=dict)
    findings: list[Finding] = field(default_factory=list)


def _crank_map(
    s: Settings, leg: Mechanism, m0: Mechanism, fb: fivebar.FiveBar
) -> tuple[np.ndarray, ...]:
    """The workspace map over the crank grid, by continuation on the working branch.

    ``m0`` is ``leg`` without gravity (the foot force alone, as the seed's formulas).

    Returns the crank offsets ``da``, ``db`` and, per grid pose, the foot, cond(J_p), the
    velocity basis' largest entry, the parallel-singular mask, the crank torques, the
    seed's moments and the moments of the foot force about O and D.
    """
    lo, hi = leg.actuator_limits
    ka, kd = leg.actuator_index("crank_O"), leg.actuator_index("crank_D")
    da = np.linspace(s.spread * lo[ka], s.spread * hi[ka], s.grid)
    db = np.linspace(s.spread * lo[kd], s.spread * hi[kd], s.grid)
    g = s.grid
    foot = np.full((g, g, 2), np.nan)
    cond = np.full((g, g), np.inf)
    cond_dep = np.full((g, g), np.inf)
    par = np.zeros((g, g), bool)
    tau = np.full((g, g, 2), np.nan)
    seed = np.full((g, g, 2), np.nan)
    moments = np.full((g, g, 2), np.nan)
    force = np.array([0.0, 0.0, s.foot_force])
    z = np.zeros(leg.nv)
    row_start = leg.q0
    for i, a in enumerate(da):
        q_prev = None
        for j, b in enumerate(db):
            guess = row_start if j == 0 else q_prev
            try:
                q = kin.assemble(m0, q_act=[a, b, 0.0], q_guess=guess)
                kin.velocity_basis(m0, q)
            except PinlegError:
                par[i, j] = True
                continue
            q_prev = q
            if j == 0:
                row_start = q
            e = kin.foot_position(m0, q)
            foot[i, j] = e[[0, 2]]
            cond[i, j] = kin.singularity(m0, q).condition_number
            cond_dep[i, j] = np.abs(kin.velocity_basis(m0, q)).max()
            tau[i, j] = dyn.inverse_dynamics(
                m0, q, z, z, foot_forces_world={"foot_E": force}
            ).tau_act[[ka, kd]]
            # the seed's formulas from the model's own link angles (α of OA, θ of AB) ...
            o, a_, b_, d = _pivots(m0, q)
            alpha = np.arctan2(a_[2] - o[2], a_[0] - o[0])
            theta = np.arctan2(b_[2] - a_[2], b_[0] - a_[0])
            seed[i, j] = fivebar.seed_crank_moments(fb, alpha, theta, s.foot_force)
            # ... against the moments of F about O and D from the model's foot E
            moments[i, j] = -np.cross(e - o, force)[1], -np.cross(e - d, force)[1]
    return da, db, foot, cond, cond_dep, par, tau, seed, moments


def _dead_point(
    s: Settings, leg: Mechanism, m0: Mechanism, fb: fivebar.FiveBar, p: dict[str, float]
) -> tuple[np.ndarray, float]:
    """The five-bar's dead point (D, C, B in line) at the reference crank O angle.

    Returns:
        ``(tau, angle)``: the actuator torques for the foot force [N·m] and rod CB's angle
        from the vertical [rad].
    """
    z = np.zeros(leg.nv)
    force = np.array([0.0, 0.0, s.foot_force])
    beta_dp = fivebar.dead_point_beta(fb, p["ost_alpha0"])
    q_dp = kin.assemble(m0, q_act=[0.0, beta_dp - p["ost_beta0"], 0.0])
    b = _pivots(m0, q_dp)[2]  # also places the joints for C
    cb = b - m0.data.oMi[m0.model.getJointId("knee_C")].translation
    angle = float(np.arccos(min(1.0, abs(cb[2]) / np.linalg.norm(cb))))
    tau = dyn.inverse_dynamics(m0, q_dp, z, z, foot_forces_world={"foot_E": force}).tau_act
    return tau, angle


def _balance_designs(s: Settings, motor: WheelMotor) -> tuple[dict, ...]:
    """The cart-poles and the LQR designs at each leg height.

    Returns ``(plants, eigs, eigs_point, eigs_cartpole, a_gap, eigs_motor, eigs_seed,
    eigs_seed_design, fall_rates)``, each by height.
    """
    plants, eigs, eigs_pt, eigs_cp, a_gap = {}, {}, {}, {}, {}
    eigs_motor, eigs_seed, eigs_sd, fall = {}, {}, {}, {}
    for h in s.heights:
        full, point, _ = wheeled.cart_pole(h)
        plants[h] = (full, point)
        robot = wheeled.standing(h)
        a_full, b_full = wheeled.linearize(robot)
        fall[h] = float(np.linalg.eigvals(a_full).real.max())
        eigs[h] = _lqr(a_full, b_full, s)[1]  # the full multibody model's own design
        # the seed's design (its point-mass cart-pole's LQR) on the full robot
        eigs_sd[h] = np.linalg.eigvals(a_full - b_full @ _seed_gain(robot, b_full, point, s))
        _, eigs_motor[h], eigs_seed[h] = _motor_designs(robot, a_full, b_full, motor, s)
        eigs_pt[h] = _lqr(*point.matrices(), s)[1]
        eigs_cp[h] = _lqr(*full.matrices(), s)[1]
        a_gap[h] = float(np.abs(a_full - full.matrices()[0]).max())
    return plants, eigs, eigs_pt, eigs_cp, a_gap, eigs_motor, eigs_seed, eigs_sd, fall


#: The weight sets of the seed's design's sweep: each of the four state weights and the
#: input weight in turn scaled by these factors (the nominal set first).
WEIGHT_FACTORS: tuple[float, ...] = (0.1, 10.0)


def _weight_sets(s: Settings) -> list[tuple[tuple[float, float, float, float], float]]:
    """The nominal weights, then each weight scaled by each of :data:`WEIGHT_FACTORS`."""
    out = [(s.q_weights, s.r_weight)]
    for i in range(5):
        for f in WEIGHT_FACTORS:
            w = [*s.q_weights, s.r_weight]
            w[i] *= f
            out.append(((w[0], w[1], w[2], w[3]), w[4]))
    return out


def _seed_design_sweep(s: Settings, plants: dict) -> tuple[dict, dict]:
    """The seed's design at every height: its push and its poles over the weight sets.

    Returns ``(pushes, sweep)``: ``{height: (t, states)}`` of the push on the full nonlinear
    model, and ``{height: (W,)}`` the largest closed-loop real part for each weight set.
    """
    pushes, sweep = {}, {}
    for h, (_, point) in plants.items():
        robot = wheeled.standing(h)
        a_full, b_full = wheeled.linearize(robot)
        worst = []
        for q, rw in _weight_sets(s):
            k = _seed_gain(robot, b_full, point, replace(s, q_weights=q, r_weight=rw))
            worst.append(float(np.linalg.eigvals(a_full - b_full @ k).real.max()))
        sweep[h] = np.array(worst)
        k = _seed_gain(robot, b_full, point, s)
        t, z, _ = wheeled.simulate(robot, k, 0.0, s.push, lambda t: 0.0, s.duration)
        pushes[h] = (t, z)
    return pushes, sweep


def _scenarios(s: Settings, motor: WheelMotor, point: CartPole) -> tuple[dict, float, tuple]:
    """The scenarios at the middle height, and the push recovery through the motor.

    ``point`` is the seed's point-mass cart-pole at that height: the push is also taken
    under the seed's design (:func:`_seed_gain`).

    Returns ``(runs, wheel drift, (t, states, voltage))``.
    """
    mid = s.heights[len(s.heights) // 2]
    robot = wheeled.standing(mid)
    a_mid, b_mid = wheeled.linearize(robot)
    k, _ = _lqr(a_mid, b_mid, s)
    k_seed = _seed_gain(robot, b_mid, point, s)
    dur = s.duration
    runs, drift = {}, 0.0
    for name, gain, xdot0, rate0, ref in (
        ("push recovery", k, 0.0, s.push, lambda t: 0.0),
        ("speed change", k, 0.0, 0.0, lambda t: s.speed if t > 0.2 else 0.0),
        ("emergency stop", k, s.speed, 0.0, lambda t: 0.0),
        (SEED_PUSH, k_seed, 0.0, s.push, lambda t: 0.0),
    ):
        t, z, d = wheeled.simulate(robot, gain, xdot0, rate0, ref, dur)
        runs[name] = (t, z)
        drift = max(drift, d)
    k5 = _motor_designs(robot, a_mid, b_mid, motor, s)[0]
    t5, z5, _ = wheeled.simulate(robot, k5, 0.0, s.push, lambda t: 0.0, dur, motor=motor)
    held = np.zeros_like(z5)
    held[:, 0] = z5[:, 0]  # the position is not regulated, as in the scenarios
    volts = np.clip(-(z5 - held) @ k5[0], -motor.voltage, motor.voltage)
    return runs, drift, (t5, z5, volts)


def _lipm_plan(s: Settings, p: dict[str, float]) -> tuple[float, LipmWalk]:
    """The LIPM walk's CoM height (the robot's, at the reference posture) and its plan."""
    rob = load("ostrich")
    pin.framesForwardKinematics(rob.model, rob.data, rob.q0)
    feet_z = min(rob.data.oMf[rob.model.getFrameId(f)].translation[2] for f in rob.feet)
    z_c = float(pin.centerOfMass(rob.model, rob.data, rob.q0)[2] - feet_z + p["ost_r_wheel"])
    return z_c, lipm_walk(s.lipm_step, s.lipm_time, z_c, steps=4, samples_per_step=s.lipm_samples)


def run(settings: Settings | None = None, processes: int | None = None) -> Seed002Results:
    """Run the study (``processes``: the common interface; this study runs in one process)."""
    del processes
    s = settings or Settings()
    leg = load(ROBOT)
    p = parameters(ROBOT)
    fb = fivebar.from_params(p)
    m0 = leg.with_gravity([0.0, 0.0, 0.0])  # the foot force alone, as the seed's formulas
    ka, kd = leg.actuator_index("crank_O"), leg.actuator_index("crank_D")
    da, db, foot, cond, cond_dep, par, tau, seed, moments = _crank_map(s, leg, m0, fb)
    tau_dp, rod_angle = _dead_point(s, leg, m0, fb, p)
    # balance
    motor = seed_motor(s.motor_inductance)
    designs = _balance_designs(s, motor)
    plants, eigs, eigs_pt, eigs_cp, a_gap, eigs_motor, eigs_seed, eigs_sd, fall = designs
    runs, drift, motor_run = _scenarios(s, motor, plants[s.heights[len(s.heights) // 2]][1])
    seed_pushes, sweep = _seed_design_sweep(s, plants)
    hinges, phase, run_tau, run_sizing = _kinetostatics(s)
    z_c, walk = _lipm_plan(s, p)
    out = Seed002Results(
        settings=s,
        alpha=p["ost_alpha0"] + da,
        beta=p["ost_beta0"] + db,
        foot=foot,
        cond=cond,
        cond_dependent=cond_dep,
        parallel_singular=par,
        tau=tau,
        seed_moments=seed,
        moments=moments,
        dead_point_tau_d=float(tau_dp[kd]),
        dead_point_tau_o=float(tau_dp[ka]),
        plants=plants,
        eigs=eigs,
        eigs_point=eigs_pt,
        runs=runs,
        eigs_cartpole=eigs_cp,
        a_gap=a_gap,
        wheel_drift=drift,
        hinge_reactions=hinges,
        run_phase=phase,
        run_tau=run_tau,
        lipm=walk,
        lipm_com_height=z_c,
        run_sizing=run_sizing,
        motor=motor,
        eigs_motor=eigs_motor,
        eigs_seed_state=eigs_seed,
        motor_run=motor_run,
        walk_multibody=multibody_walk(walk, s.lipm_lift, z_c),
        dead_point_rod_angle=rod_angle,
        eigs_seed_design=eigs_sd,
        fall_rates=fall,
        seed_pushes=seed_pushes,
        seed_weight_sweep=sweep,
    )
    return Seed002Results(**{**out.__dict__, "findings": findings(out)})


def _kinetostatics(s: Settings) -> tuple[dict, np.ndarray, np.ndarray, Sizing]:
    """Hinge reactions along a running gait: the robot's weight on the wheel in stance.

    The gait's duty factor is 0.5, so with the two legs alternating one leg is in stance at
    every instant (single support): its wheel carries the whole weight.
    """
    leg = load(ROBOT)
    weight = 9.81 * pin.computeTotalMass(load("ostrich").model)
    centre = tuple(kin.foot_position(leg, leg.q0))
    lg = gait.LegGait(
        s.run_period,
        0.5,
        (s.run_step, 0.0),
        s.run_lift,
        centre,
        swing_xy="cycloidal",
        swing_z="cycloidal",
    )
    res = analysis.run_gait(leg, lg, stance_force=(0.0, 0.0, weight), samples=s.run_samples)
    names = {"O": "crank_O", "D": "crank_D", "A": "knee_A", "C": "knee_C"}
    out = {h: np.empty(len(res.t)) for h in (*names, "B")}
    assert res.v is not None and res.a is not None  # run_gait records the motion
    for i in range(len(res.t)):
        ident = dynamics.inverse_dynamics(
            leg,
            res.q[i],
            res.v[i],
            res.a[i],
            foot_forces_world={"foot_E": res.foot_force[i]},
            joint_forces=True,
        )
        jf = ident.joint_forces
        assert jf is not None  # requested
        for hinge, joint in names.items():
            out[hinge][i] = np.linalg.norm(jf[leg.model.getJointId(joint) - 1][:3])
        out["B"][i] = np.linalg.norm(ident.loop_forces)
    cranks = [leg.actuator_index("crank_O"), leg.actuator_index("crank_D")]
    return out, res.phase, res.tau_act[:, cranks], size_actuators(leg, res)


def _wrap(angle: float) -> float:
    """An angle difference in (−π, π] [rad]."""
    return float(np.angle(np.exp(1j * angle)))


def _kinematics_residuals(r: Seed002Results) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The seed's forward and inverse kinematics at the map's assembled poses.

    Returns:
        ``(fk, branch, ik)`` per assembled pose: the foot's distance from the closer of the
        forward formula's two branches [m], that branch's sign (±1), and the crank angles'
        largest residual for the best of the inverse formulas' four sign choices [rad]
        (inf where none has a real solution).
    """
    fb = fivebar.from_params(parameters(ROBOT))
    fk, branch, ik = [], [], []
    for i, alpha in enumerate(r.alpha):
        for j, beta in enumerate(r.beta):
            e = r.foot[i, j]
            if not np.isfinite(e).all():
                continue
            gaps = {}
            for sign in (-1, 1):
                try:
                    gaps[sign] = float(np.linalg.norm(fivebar.forward(fb, alpha, beta, sign) - e))
                except ValueError:  # no real θ on this branch
                    gaps[sign] = np.inf
            best = min(gaps, key=lambda k: gaps[k])
            fk.append(gaps[best])
            branch.append(best)
            angles = np.inf
            for sa in (-1, 1):
                for sb in (-1, 1):
                    try:
                        a, b = fivebar.inverse(fb, float(e[0]), float(e[1]), sa, sb)
                    except ValueError:  # no real solution with these signs
                        continue
                    angles = min(angles, max(abs(_wrap(a - alpha)), abs(_wrap(b - beta))))
            ik.append(angles)
    return np.array(fk), np.array(branch), np.array(ik)


def _forward_kinematics_row(r: Seed002Results, res: tuple[np.ndarray, ...]) -> Finding:
    """The seed's forward kinematics against pinleg's assembly over the map."""
    fk, branch, _ = res
    tol = 1e-6
    worst = float(fk.max()) if len(fk) else np.inf
    return Finding.judge(
        claim="The five-bar's forward kinematics, θ = 2 arctan((B ± √(A² + B² − C²))/(A + C)) "
        "and E = A + (L3 + L6)(cos θ, sin θ), give the foot E from the crank angles α and β",
        measured=f"At the {len(fk)} assembled poses of the map (the cranks over "
        f"{100 * r.settings.spread:.0f} % of their ranges), the closer of the formula's two "
        f"branches puts E {worst:.1e} m at most from pinleg's foot (Pinocchio, loops "
        f"closed): the formula's '−' branch (B below AC, the branch of pinleg's reference "
        f"pose) at {int(np.sum(branch < 0))} poses, its '+' branch at "
        f"{int(np.sum(branch > 0))} (poses the map reaches past a parallel singularity, "
        "where pinleg's assembly crosses from the one branch to the other)",
        checks=[
            Check(
                f"at every assembled pose one of the two branches within {1e6 * tol:g} µm of "
                f"pinleg's foot: largest residual {worst:.1e} m",
                worst <= tol,
            )
        ],
        note="The formula is exact: 1 µm, far below any part's machining tolerance, leaves "
        "rounding only. tests/test_references.py::test_fivebar_forward_kinematics checks the "
        "'−' branch on 200 random poses of ostrich_leg and ostrich.",
    )


def _inverse_kinematics_row(r: Seed002Results, res: tuple[np.ndarray, ...]) -> Finding:
    """The seed's inverse kinematics against the map's crank angles."""
    _, _, ik = res
    l1 = fivebar.from_params(parameters(ROBOT)).L1
    tol = 1e-6 / l1  # 1 µm at the crank's end
    worst = float(ik.max()) if len(ik) else np.inf
    return Finding.judge(
        claim="The five-bar's inverse kinematics, α = 2 arctan((b ± √(a² + b² − c²))/(a + c)) "
        "and β = 2 arctan((e ± √(d² + e² − f²))/(d + f)), give the crank angles from the foot E",
        measured=f"From pinleg's foot at the {len(ik)} assembled poses of the map, the best "
        f"of the formulas' four sign choices returns the pose's crank angles to "
        f"{worst:.1e} rad at most ({int(np.sum(~np.isfinite(ik)))} poses without a real "
        "solution)",
        checks=[
            Check(
                f"at every assembled pose one of the sign choices within {tol:.0e} rad (1 µm "
                f"at the {1e3 * l1:.0f} mm crank OA) of the pose's α and β: largest residual "
                f"{worst:.1e} rad",
                worst <= tol,
            )
        ],
        note="The formulas are exact, so the residual is rounding (largest near the "
        "singular poses, where the foot's rounding maps to larger angles). "
        "tests/test_references.py::test_fivebar_inverse_kinematics_both_branches checks, on "
        "200 random poses, that the (−, +) choice returns pinleg's crank angles and that all "
        "four reach the foot.",
    )


def _moment_formula_row(r: Seed002Results) -> Finding:
    """The seed's M_O, M_D as what the driven ends carry, against the cranks' torques."""
    s = r.settings
    ok = np.isfinite(r.tau).all(axis=2)
    regular = ok & (r.cond < 100) & (r.cond_dependent < 10)
    identity = float(np.abs(r.seed_moments[ok] - r.moments[ok]).max() / np.abs(r.moments[ok]).max())
    tau = r.tau[regular]
    held = -r.seed_moments[regular]  # the torque that holds a moment M is −M
    scale = float(np.abs(held).max())
    tol = 1e-6 * scale
    checks, shares = [], []
    for k, (name, crank) in enumerate((("M_O", "crank O"), ("M_D", "crank D"))):
        gap = np.abs(tau[:, k] - held[:, k])
        size = np.maximum(np.abs(held[:, k]), 1e-12 * scale)
        close = float(np.mean(gap <= 0.1 * size))
        mag = float(np.mean(np.abs(np.abs(tau[:, k]) - np.abs(held[:, k])) <= 0.1 * size))
        checks.append(
            Check(
                f"{crank}'s torque τ within {tol:.1e} N·m of −{name} (1e-6 of the largest "
                f"|M|, {scale:.2f} N·m) at every regular pose: largest gap {gap.max():.2f} N·m",
                bool(gap.max() <= tol),
                part=name,
            )
        )
        shares.append(
            f"{crank}: median gap {100 * np.median(gap / size):.0f} % of |{name}|, τ within "
            f"10 % of −{name} at {100 * close:.0f} % of the poses, |τ| within 10 % of |{name}| "
            f"at {100 * mag:.0f} %"
        )
    return Finding.judge(
        claim="'The constraint reaction force of the force acting at E (set as F) on the "
        "robot leg end (O and D) can be expressed as' M_O = ((L3 + L6) cos θ + L1 cos α) F "
        "and M_D = ((L3 + L6) cos θ + L1 cos α − L5) F (read as what the driven cranks at O "
        "and D must supply: the seed's 'driving torque required by the crank')",
        measured=f"At the {int(regular.sum())} regular poses of the map (cond(J_p) < 100, "
        f"passive rates below 10 times the crank rates; F = {s.foot_force:g} N up at E, no "
        f"gravity), pinleg's crank torques (virtual work, τ = −J_pᵀ F) reach "
        f"{np.abs(tau).max():.2f} N·m against formula moments of up to {scale:.2f} N·m; "
        + "; ".join(shares)
        + f". The formulas, with the model's α and θ, are the moments of F about O and D "
        f"from pinleg's foot to {identity:.0e} of their largest value",
        checks=checks,
        note="The formulas and pinleg's statics are both exact for the massless leg at rest "
        "with the same lengths, so a correct formula matches to rounding; the 10 % shares "
        "show the gap is no matter of tolerance or sign. The formulas are the moments of F "
        "about O and D (x_E F and (x_E − L5) F), what a serial hip at O or D would carry; in "
        "the closed chain the two cranks share F through the links, so neither carries its "
        "moment. The other reading, the moments of F about the points O and D, is an "
        "identity of the geometry (it holds to rounding above) and cannot fail; the row "
        "judges the reading the seed uses the formulas for, the cranks' driving torques.",
    )


def _dead_point_row(r: Seed002Results) -> Finding:
    """The seed's dead point: not modelled; the five-bar analogue's torques are the finding."""
    s = r.settings
    return Finding.not_judged(
        claim="At the dead point (rod BC vertical) the servo holds the robot standing with "
        "no torque",
        measured=f"The five-bar analogue, crank DC in line with rod CB (at the reference "
        f"crank O angle; CB {np.degrees(r.dead_point_rod_angle):.0f}° from the vertical "
        f"there), with the {s.foot_force:g} N foot force up at E: crank D, the one in line "
        f"with the rod, needs {r.dead_point_tau_d:.1e} N·m; crank O needs "
        f"{r.dead_point_tau_o:.3f} N·m: the dead point relieves the servo in line with the "
        "rod, not the other.",
        reason="The seed's dead point belongs to its wheel/foot conversion mechanism, which "
        "pinleg does not model (the paper gives no dimensions for it). The analogue's zero "
        "torque on crank D is a geometric identity (a rod's force passes through D's pivot), "
        "so it cannot test the claim: its holding torques are stated as the finding.",
    )


def _held_rate(c: CartPole) -> float:
    """The fall rate of a cart-pole's pendulum on a held cart: √(m g l / (I + m l²)) [1/s]."""
    return float(np.sqrt(c.m_pend * GRAVITY * c.l / (c.inertia + c.m_pend * c.l**2)))


def _cart_pole_row(r: Seed002Results) -> Finding:
    """The seed's point-mass cart-pole against the full robot, part by part."""
    s = r.settings
    tol = 0.10
    rates = {
        h: (float(np.linalg.eigvals(point.matrices()[0]).real.max()), r.fall_rates[h])
        for h, (_, point) in r.plants.items()
    }
    held = {h: (_held_rate(point), _held_rate(full)) for h, (full, point) in r.plants.items()}
    held_gap = max(abs(p / f - 1) for p, f in held.values())
    cart_gap = max(abs(point.m_cart / full.m_cart - 1) for full, point in r.plants.values())
    scale = max(float(np.abs(full.matrices()[0]).max()) for full, _ in r.plants.values())
    form_gap = max(r.a_gap.values()) / scale
    mid = s.heights[len(s.heights) // 2]
    full, point = r.plants[mid]
    share = full.inertia / (full.m_pend * full.l**2)
    free_gap = max(abs(p / f - 1) for p, f in rates.values())
    return Finding.judge(
        claim="The robot is an inverted pendulum on a cart, (M + m) ẍ + m l cos θ θ̈ − "
        "m l sin θ θ̇² = u and m l cos θ ẍ + m l² θ̈ − m g l sin θ = 0: the main structure a "
        "point mass at the robot's height l, the wheels the cart",
        measured=f"The seed's model with pinleg's masses (everything but the wheels, "
        f"{point.m_pend:.2f} kg, a point at its centre of mass; the wheels' "
        f"{point.m_cart:.2f} kg the cart) against the full multibody model (legs held, "
        "wheels rolling freely). Fall rate on a held cart (the pendulum alone): "
        + ", ".join(f"{1e3 * h:.0f} mm: {p:.2f} against {f:.2f} 1/s" for h, (p, f) in held.items())
        + "; with the cart free: "
        + ", ".join(f"{1e3 * h:.0f} mm: {p:.2f} against {f:.2f} 1/s" for h, (p, f) in rates.items())
        + f" (up to {100 * free_gap:.0f} % apart: the free cart's rate turns on the small cart "
        f"mass). What the point mass leaves out, at {1e3 * mid:.0f} mm: the pendulum's pitch "
        f"inertia about its centre of mass, {full.inertia:.4f} kg·m² ({100 * share:.0f} % of "
        f"m l², l = {1e3 * full.l:.0f} mm), and the wheels' rolling inertia, "
        f"I_w/r² = {full.m_cart - point.m_cart:.2f} kg beside their {point.m_cart:.2f} kg. "
        "With them (pinleg's composite cart-pole, the same equations) the state matrix is "
        f"the full model's to {max(r.a_gap.values()):.1e} "
        "(tests/test_seed002.py::test_full_multibody_model_is_the_composite_cart_pole)",
        checks=[
            Check(
                "the full model's linearized state matrix is the cart-pole's of these "
                "equations (with the pendulum's pitch inertia and the wheels' rolling inertia) "
                f"to 1e-6 of its largest entry: {form_gap:.1e}",
                form_gap <= 1e-6,
                part="the equations",
            ),
            Check(
                f"the point mass's fall rate on a held cart, √(g/l), within {100 * tol:.0f} % "
                "of the structure's with its pitch inertia, √(m g l/(I + m l²)), at every "
                f"height: largest gap {100 * held_gap:.1f} %",
                held_gap <= tol,
                part="the main structure a point mass",
            ),
            Check(
                f"the wheels' mass within {100 * tol:.0f} % of the cart's effective mass with "
                f"their rolling inertia, m_w + I_w/r²: {100 * cart_gap:.0f} % below",
                cart_gap <= tol,
                part="the wheels the cart",
            ),
        ],
        note="The seed's text calls M the pendulum's point mass and m the cart's, against its "
        "own equations (where m is the pendulum's and M + m the total), and prints "
        "'ml cos ẍ' for m l cos θ ẍ: pinleg reads the equations, which are the point-mass "
        "cart-pole's. 'Mainly' gives no number: each approximation is read as leaving out "
        f"at most a tenth; any tolerance from {100 * held_gap:.0f} % to {100 * cart_gap:.0f} % "
        "gives the same verdict. Each part is judged on its own comparator: the held "
        "cart's rate turns on the pitch inertia alone, the cart's mass on the rolling "
        "inertia alone.",
    )


def _push_decays(t: np.ndarray, pitch: np.ndarray, slowest: float) -> tuple[bool, float, float]:
    """Whether a push's pitch decays at least as fast as the slowest closed-loop pole says.

    Returns ``(holds, final, bound)``: the final |θ| and the bound |θ|_peak e^{σ (t_end −
    t_peak)}, σ the largest real part of the linearization's closed-loop poles (< 0); it
    holds if the peak falls in the run's first half and the final |θ| is within the bound.
    """
    k = int(np.argmax(np.abs(pitch)))
    bound = float(np.abs(pitch[k]) * np.exp(slowest * (t[-1] - t[k])))
    final = float(abs(pitch[-1]))
    early = t[k] - t[0] <= 0.5 * (t[-1] - t[0])  # a recovered push peaks early
    return bool(slowest < 0 and early and final <= bound), final, bound


def _balance_row(r: Seed002Results) -> Finding:
    """The seed's design (its point-mass cart-pole's LQR) applied to the full robot."""
    s = r.settings
    mid = s.heights[len(s.heights) // 2]
    seed_worst = {h: float(e.real.max()) for h, e in r.eigs_seed_design.items()}
    stable = bool(seed_worst) and all(v < 0 for v in seed_worst.values())
    pushes = dict(r.seed_pushes) or {mid: r.runs[SEED_PUSH]}
    pushes[mid] = r.runs[SEED_PUSH]
    decay = {
        h: _push_decays(t, z[:, 1], seed_worst.get(h, np.inf))
        for h, (t, z) in sorted(pushes.items())
    }
    sweep = {h: np.asarray(v) for h, v in r.seed_weight_sweep.items()}
    n_sets = len(_weight_sets(s))
    sweep_ok = len(sweep) == len(s.heights) and all(np.all(v < 0) for v in sweep.values())
    own = max(float(e.real.max()) for e in r.eigs.values())
    gap = max(
        float(np.abs(np.sort(r.eigs_cartpole[h].real) - np.sort(r.eigs_point[h].real)).max())
        for h in r.eigs
    )
    t, z = r.runs[SEED_PUSH]
    pr = r.runs["push recovery"][1]
    _, sc = r.runs["speed change"]
    es = r.runs["emergency stop"][1]
    return Finding.judge(
        claim="LQR balances the wheel-legged robot (inverted pendulum on a cart with the leg "
        "height as pendulum length) at every leg height",
        measured=f"The seed's design: the LQR of its point-mass cart-pole at each height "
        f"(pinleg's weights {', '.join(f'{w:g}' for w in s.q_weights)} on (x, θ, ẋ, θ̇) and "
        f"{s.r_weight:g} on u: the seed gives none), its force u carried by the wheel "
        f"torque u = 2τ/r, on the full multibody model (legs held, wheels rolling); on "
        f"the nonlinear model after a {s.push:g} rad/s push: "
        + ", ".join(
            f"{1e3 * h:.0f} mm: peak pitch {np.degrees(np.abs(zz[:, 1]).max()):.1f}°, final "
            f"{np.degrees(abs(zz[-1, 1])):.2g}°"
            for h, (_, zz) in sorted(pushes.items())
        )
        + f". With each weight in turn scaled by {' or '.join(f'{f:g}' for f in WEIGHT_FACTORS)} "
        f"({n_sets} sets), the largest closed-loop real part on the full robot: "
        + (
            ", ".join(f"{1e3 * h:.0f} mm: {v.max():.2f} 1/s" for h, v in sweep.items())
            if sweep
            else "not computed"
        )
        + f". Beside it, pinleg's own LQR on the full "
        f"model (stable by construction: slowest real part {own:.2f} 1/s) on the nonlinear "
        f"model at {1e3 * mid:.0f} mm: push peak pitch {np.degrees(np.abs(pr[:, 1]).max()):.1f}°, "
        f"final {np.degrees(abs(pr[-1, 1])):.2g}°; speed change to {s.speed:g} m/s, final "
        f"speed {sc[-1, 2]:.3f} m/s; emergency stop from {s.speed:g} m/s, final speed "
        f"{abs(es[-1, 2]):.2g} m/s; wheel-height drift {r.wheel_drift:.1e} m. With the "
        f"seed's force input, the point-mass model's own closed-loop poles differ from the "
        f"composite model's by up to {gap:.2f} 1/s",
        checks=[
            Check(
                "the seed's design puts every closed-loop pole of the full robot's "
                "linearization in the left half-plane at every height: largest real parts "
                + ", ".join(f"{1e3 * h:.0f} mm: {v:.2f} 1/s" for h, v in seed_worst.items()),
                stable,
            ),
            Check(
                f"so it does for each of the {n_sets} weight sets at every height",
                sweep_ok,
            ),
            Check(
                "on the full nonlinear model, after the push at every height, the pitch "
                "peaks in the run's first half and decays at least as fast as the "
                "linearization's slowest pole says (final |θ| ≤ peak · e^{σ (t_end − t_peak)}): "
                + ", ".join(
                    f"{1e3 * h:.0f} mm: {fin:.1e} ≤ {bnd:.1e} rad"
                    for h, (_, fin, bnd) in decay.items()
                ),
                len(decay) == len(s.heights) and all(d[0] for d in decay.values()),
            ),
        ],
        note="An LQR on the model it is designed on is stable by construction, so the test "
        "is the seed's design on the robot; the full model's input is the wheel torque, "
        "whose reaction acts on the body, and its pendulum has the body's inertia and the "
        "wheels' rolling inertia, which the seed's point mass has not. The weights are "
        "pinleg's (the seed prints none): the sweep shows the verdict does not hang on them. "
        "The decay bound ties the nonlinear run to the linear stability: a push the "
        "nonlinear model does not recover, or recovers slower than its poles, fails it.",
    )


def _kinetostatics_row(r: Seed002Results) -> Finding:
    """The hinge reactions and crank torques along the running gait."""
    s = r.settings
    peak = {h: float(v.max()) for h, v in r.hinge_reactions.items()}
    leg = load(ROBOT)
    limit = float(leg.actuator_effort_limits[leg.actuator_index("crank_O")])
    over = bool(np.abs(r.run_tau).max() > limit)
    return Finding.not_judged(
        claim="Kinetostatics by D'Alembert's principle gives every hinge's constraint reaction "
        "and the crank torques along the motion (verified with ADAMS in the seed)",
        measured=f"running gait ({1e3 * s.run_step:.0f} mm steps, {s.run_period:g} s, duty "
        "0.5: single support, the robot's whole weight on the stance wheel): peak reactions "
        + ", ".join(f"{h} {v:.1f} N" for h, v in peak.items())
        + f"; peak crank torques O {np.abs(r.run_tau[:, 0]).max():.2f} N·m, D "
        f"{np.abs(r.run_tau[:, 1]).max():.2f} N·m against the servos' {limit:.2f} N·m limit"
        + (" (exceeded: this gait asks too much of the servos)" if over else ""),
        reason="Not judged: the seed gives its reactions and torques as ADAMS plots without "
        "values and with its own gait, lengths and masses, which it does not print, so there "
        "is nothing to compare with. The study computes pinleg's along its running gait "
        "(above, pinleg's lengths and masses); tests/test_dynamics.py::"
        "test_joint_reactions_balance_every_body checks that such reactions balance every "
        "body.",
    )


def findings(r: Seed002Results) -> list[Finding]:
    """The findings table from the computed arrays."""
    res = _kinematics_residuals(r)
    rows = [
        _forward_kinematics_row(r, res),
        _inverse_kinematics_row(r, res),
        _moment_formula_row(r),
        _dead_point_row(r),
        _cart_pole_row(r),
        _balance_row(r),
        _kinetostatics_row(r),
    ]
    if r.walk_multibody is not None:
        rows.append(_zmp_row(r))
    if r.run_sizing is not None:
        rows.append(_servos(r))
    if r.motor is not None:
        rows += [_motor_table_row(r), _seed_state_lqr_row(r), _motor_push_row(r)]
    return rows


def _zmp_row(r: Seed002Results) -> Finding:
    """The LIPM walk's ZMP on the full model: not judged (the seed gives formulas only)."""
    s, mw = r.settings, r.walk_multibody
    assert mw is not None
    half_width = parameters(ROBOT)["ost_w_wheel"] / 2
    dev = np.abs(mw.zmp[mw.valid] - mw.support[mw.valid])
    lipm_gap = float(np.abs(r.lipm.zmp - r.lipm.feet[r.lipm.step]).max())
    return Finding.not_judged(
        claim="A walk planned with the linear inverted pendulum keeps the ZMP in the support "
        "(single support: the stance wheel's contact)",
        measured=f"pinleg's walk: the full multibody model's ZMP (from its centroidal momentum "
        f"rate) carrying out pinleg's plan (4 steps of {1e3 * s.lipm_step:.0f} mm in "
        f"{s.lipm_time:g} s, CoM {1e3 * r.lipm_com_height:.0f} mm high, swing lift "
        f"{1e3 * s.lipm_lift:.0f} mm), at every sample away from the support switches, "
        f"leaves the contact point by up to {1e3 * dev[:, 0].max():.1f} mm along x (against "
        f"an assumed ±{1e3 * s.contact_patch:g} mm contact patch) and "
        f"{1e3 * dev[:, 1].max():.1f} mm along y (against the wheel's ±{1e3 * half_width:g} "
        f"mm half width); the model's CoM follows the plan to {mw.com_error:.1e} m (the "
        f"pendulum's own ZMP is its support to {lipm_gap:.1e} m, by construction, as the "
        "seed's formula p_x = −τ_y/(m g) says)",
        reason="Not judged: the seed gives the ZMP and linear-inverted-pendulum formulas, "
        "which hold for the pendulum by construction, not a walk on its robot whose ZMP it "
        "reports; the walk, its step and lift and the contact patch are pinleg's. Its "
        "numbers above show what the point mass leaves out: along x the swing wheel's "
        "momentum moves the ZMP off the contact; across, the sagittal plan and the planar "
        "legs cannot sway the body over the stance wheel (structural), so in single "
        "support the ZMP stays between the wheels.",
    )


def _motor_table_row(r: Seed002Results) -> Finding:
    """The wheel motor's table read as one DC motor."""
    m, motor = SEED_MOTOR, r.motor
    assert motor is not None
    k_torque = m["torque"] / m["current"]
    k_speed = motor.constant
    k_reach = m["voltage"] / (m["rated_rpm"] * RPM)  # the most that reaches the rated speed
    rnd = SEED_MOTOR_ROUNDING
    tol = sum(rnd[n] / m[n] for n in ("torque", "current", "voltage", "max_rpm"))
    consistent = within(k_torque, k_speed, tol)
    p_out = m["torque"] * m["rated_rpm"] * RPM
    p_in = m["voltage"] * m["current"]
    return Finding.judge(
        claim=f"The wheel motor (the seed's table: {m['voltage']:g} V, {m['current']:g} A, "
        f"{m['torque']:g} N·m rated at {m['rated_rpm']:g} rpm, {m['max_rpm']:g} rpm "
        "maximum) is one DC motor",
        measured=f"τ/I = {k_torque:.3f} N·m/A, U/ω_max = {k_speed:.4f} V·s/rad; at the rated "
        f"speed the back-EMF leaves {m['voltage'] - k_speed * m['rated_rpm'] * RPM:.2f} V "
        f"for R I, so R = {motor.resistance:.2f} Ω and the stall torque k U/R = "
        f"{motor.stall_torque:.3f} N·m",
        checks=[
            Check(
                f"the torque constant τ/I within {100 * tol:.1f} % of the back-EMF constant "
                f"U/ω_max (one motor has one k; the tolerance adds the table's rounding, half "
                f"a unit of each value's last printed digit): {100 * (k_torque / k_speed - 1):+.0f} %",
                consistent,
            ),
            Check(
                f"the rated output τ ω = {m['torque']:g} N·m × {m['rated_rpm']:g} rpm = "
                f"{p_out:.1f} W at most the electrical input U I = {m['voltage']:g} V × "
                f"{m['current']:g} A = {p_in:.2f} W (efficiency ≤ 100 %): "
                f"{100 * p_out / p_in:.0f} %",
                p_out <= p_in,
            ),
        ],
        note="The table's numbers describe one motor."
        if consistent
        else f"With k = τ/I the back-EMF at the rated speed would be "
        f"{k_torque * m['rated_rpm'] * RPM:.1f} V, above the {m['voltage']:g} V supply "
        f"(k ≤ {k_reach:.3f} reaches it): no DC motor has this table; pinleg takes the "
        f"voltage side (k = U/ω_max, R from the rated point), which gives "
        f"{k_speed * m['current']:.3f} N·m at the rated current.",
    )


def _seed_state_lqr_row(r: Seed002Results) -> Finding:
    """The seed's LQR on the motor's state (θ, ω, i): a motor loop, not judged."""
    motor = r.motor
    assert motor is not None
    design = {h: e[0] for h, e in r.eigs_seed_state.items()}
    whole = {h: float(e[1].real.max()) for h, e in r.eigs_seed_state.items()}
    pitch_ok = all(np.all(e.real < 0) for e in design.values())
    return Finding.not_judged(
        claim="An LQR on the motor's state (θ, ω, i) with the voltage U as input, cost "
        "q₁₁ θ² + q₂₂ ω² + q₃₃ i² + r U², balances the robot",
        measured="pinleg's variant, θ read as the pitch and ω as the pitch rate: the design "
        f"on the (θ, ω, i) sub-model of pinleg's linearized robot with the motor "
        f"(L = {1e3 * motor.inductance:g} mH, assumed), its gain fed back on the whole robot "
        f"(x, θ, ẋ, θ̇, i). Its own poles, on the sub-model, stable at every height: "
        f"{pitch_ok} (by construction); on the whole robot the largest real parts "
        + ", ".join(f"{1e3 * h:.0f} mm: {v:+.3g} 1/s" for h, v in whole.items())
        + (
            " (unstable: that state leaves out the wheel speed, which the back-EMF and the "
            "pendulum couple to the pitch)"
            if any(v > 1e-9 for v in whole.values())
            else ""
        ),
        reason="Not judged: the seed's θ and ω are ambiguous, and the motor's angle and "
        "speed is the more plausible reading: the cost stands under 'Motor Parameter "
        "Acquisition', with the motor's current and voltage, and 'θ is divergent … does not "
        "converge', so it feeds back Δθ, which fits a wheel angle that grows as the robot "
        "rolls, not a pitch held at zero. Read so, it is a motor servo loop (position, speed, "
        "current), which pinleg does not model or test; the pitch reading above is pinleg's "
        "variant, reported beside it.",
    )


def _motor_push_row(r: Seed002Results) -> Finding:
    """The push recovery with the motor's electrical state in the model."""
    s, m, motor = r.settings, SEED_MOTOR, r.motor
    assert motor is not None
    t, z, volts = r.motor_run
    sat = float(np.mean(np.abs(volts) >= motor.voltage * (1 - 1e-9)))
    mid = s.heights[len(s.heights) // 2]
    slowest = float(r.eigs_motor[mid].real.max()) if mid in r.eigs_motor else np.inf
    settled, final, bound = _push_decays(t, z[:, 1], slowest)
    peak_i = float(np.abs(z[:, 4]).max())
    rms_i = float(np.sqrt(np.mean(z[:, 4] ** 2)))
    stable = all(np.all(e.real < 0) for e in r.eigs_motor.values())
    return Finding.judge(
        claim="With the motor in the model, the LQR recovers the balance after a push "
        "(the wheel motor suffices)",
        measured=f"pinleg's LQR on (x, θ, ẋ, θ̇, i) with the voltage input (its poles stable "
        f"at every height: {stable}, by construction), on the full nonlinear model, the "
        f"voltage clipped to ±{motor.voltage:g} V, after a {s.push:g} rad/s push: peak pitch "
        f"{np.degrees(np.abs(z[:, 1]).max()):.2f}°, final {np.degrees(abs(z[-1, 1])):.2g}°; "
        f"the voltage at the supply limit {100 * sat:.0f}% of the time; peak current "
        f"{peak_i:.2f} A ({peak_i / m['current']:.1f} times the rated {m['current']:g} A), "
        f"RMS current {rms_i:.2f} A, peak wheel torque {motor.constant * peak_i:.3f} N·m",
        checks=[
            Check(
                "the pitch peaks in the run's first half and decays at least as fast as the "
                "linearization's slowest pole "
                f"({slowest:.2f} 1/s) says (final |θ| ≤ peak · e^{{σ (t_end − t_peak)}}): "
                f"{final:.1e} ≤ {bound:.1e} rad",
                settled,
            ),
            Check(
                f"the current's RMS over the {t[-1]:g} s run within the rated "
                f"{m['current']:g} A (the continuous current the motor's heating allows): "
                f"{rms_i:.2f} A",
                rms_i <= m["current"],
            ),
        ],
        note=f"The controller is pinleg's LQR (the seed's own, on (θ, ω, i), is its row "
        f"above). The peak current {peak_i:.2f} A is the stall current U/R = "
        f"{motor.voltage / motor.resistance:.2f} A the supply allows, briefly; the rated "
        "current is the continuous one, so its RMS is the test. The electrical time constant L/R = "
        f"{1e3 * motor.inductance / motor.resistance:.2f} ms is far below the pendulum's, "
        "so the current follows the voltage and the loop behaves as the torque-input "
        "design" + (", with the voltage saturating while the push is taken." if sat > 0 else "."),
    )


def _servos(r: Seed002Results) -> Finding:
    """The crank servos against the running gait (from the sizing)."""
    sz = r.run_sizing
    assert sz is not None
    s = r.settings
    names = ("crank_O", "crank_D")
    cranks = [sz.actuators.index(n) for n in names]
    use = [float(sz.limit_use[k]) for k in cranks]
    stall = [float(sz.peak_force[k] / sz.limit_use[k]) for k in cranks]
    seed_stall = 10 * GRAVITY / 100  # "10kg": 10 kg·cm
    same = all(u <= 1 for u in use) == all(sz.peak_force[k] <= seed_stall for k in cranks)
    return Finding.judge(
        claim="The selected SPT5410HV (10 kg) servos suffice for the cranks (seed 002's motor "
        "selection)",
        measured=f"pinleg's running gait (step {1e3 * s.run_step:.0f} mm, period "
        f"{s.run_period:.3g} s, duty 0.5: single support, the robot's whole weight on the "
        "stance wheel): "
        + "; ".join(
            f"{n}: peak {sz.peak_force[k]:.3g} N·m, RMS {sz.rms_force[k]:.3g} N·m, peak speed "
            f"{sz.peak_speed[k]:.3g} rad/s"
            for n, k in zip(names, cranks, strict=True)
        ),
        checks=[
            Check(
                f"{n}'s peak torque {sz.peak_force[k]:.3g} N·m within the servo's stall torque "
                f"{stall[i]:.3g} N·m: {use[i]:.0%}",
                use[i] <= 1,
            )
            for i, (n, k) in enumerate(zip(names, cranks, strict=True))
        ],
        note="One claim: the selection suffices only if it covers both cranks. The stall "
        f"torque is params.xacro's effort limit; the seed's '10kg' (10 kg·cm) is "
        f"{seed_stall:.2f} N·m, which {'gives the same' if same else 'would give another'} "
        f"verdict ({' and '.join(f'{sz.peak_force[k] / seed_stall:.0%}' for k in cranks)}). "
        + " ".join(
            f"{n} needs {u:.2f} times the servo's stall torque on this run."
            for n, u in zip(names, use, strict=True)
            if u > 1
        ),
    )


def _plot_workspace(r: Seed002Results, out: Path, files: list[Path]) -> None:
    """The foot's workspace and cond(J_p) over the crank space."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    ok = np.isfinite(r.foot[..., 0])
    sc = ax[0].scatter(
        r.foot[ok][:, 0], r.foot[ok][:, 1], c=np.log10(r.cond[ok]), s=8, cmap="viridis"
    )
    fig.colorbar(sc, ax=ax[0], label="log10 cond(J_p)")
    ax[0].set_title("foot E workspace (working branch)")
    ax[0].set_xlabel("x [m]")
    ax[0].set_ylabel("z [m]")
    ax[0].axis("equal")
    im = ax[1].imshow(
        np.log10(np.where(ok, r.cond, np.nan)).T,
        origin="lower",
        aspect="auto",
        extent=[
            np.degrees(r.alpha[0]),
            np.degrees(r.alpha[-1]),
            np.degrees(r.beta[0]),
            np.degrees(r.beta[-1]),
        ],
    )
    par = np.argwhere(r.parallel_singular)
    if len(par):
        ax[1].plot(
            np.degrees(r.alpha[par[:, 0]]),
            np.degrees(r.beta[par[:, 1]]),
            "rx",
            ms=3,
            label="parallel singular / not assembled",
        )
        ax[1].legend(fontsize=7)
    fig.colorbar(im, ax=ax[1], label="log10 cond(J_p)")
    ax[1].set_xlabel("α [deg]")
    ax[1].set_ylabel("β [deg]")
    ax[1].set_title("crank space")
    save_figure(fig, out / "workspace.png", files)


def _plot_balance(r: Seed002Results, out: Path, files: list[Path]) -> None:
    """The balance scenarios and the closed-loop poles per leg height."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 3, figsize=(13, 3.5))
    for name, (t, y) in r.runs.items():
        ax[0].plot(t, np.degrees(y[:, 1]), label=name)
        ax[1].plot(t, y[:, 2], label=name)
    ax[0].set_ylabel("pitch [deg]")
    ax[1].set_ylabel("speed [m/s]")
    for e_full, e_pt, h in ((r.eigs[h], r.eigs_point[h], h) for h in r.eigs):
        ax[2].plot(e_full.real, e_full.imag, "o", label=f"full, {1e3 * h:.0f} mm")
        ax[2].plot(e_pt.real, e_pt.imag, "x", label=f"point mass, {1e3 * h:.0f} mm")
    ax[2].axvline(0, color="k", lw=0.8)
    ax[2].set_xlabel("Re [1/s]")
    ax[2].set_ylabel("Im [1/s]")
    ax[2].legend(fontsize=6)
    for a in ax[:2]:
        a.set_xlabel("t [s]")
        a.legend(fontsize=7)
    save_figure(fig, out / "balance.png", files)


def _plot_motor(r: Seed002Results, out: Path, files: list[Path]) -> None:
    """The push recovery through the wheel motor (pitch, voltage, current)."""
    import matplotlib.pyplot as plt

    t, z, volts = r.motor_run
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.3))
    t, z, volts = t[1:], z[1:], volts[1:]  # a log time axis: from the first step
    ax[0].plot(t, np.degrees(z[:, 1]))
    ax[0].set_ylabel("pitch [deg]")
    ax[1].plot(t, volts)
    ax[1].axhline(r.motor.voltage if r.motor else 0.0, color="k", lw=0.8, ls="--")
    ax[1].set_ylabel("voltage [V] (dashed: supply)")
    ax[2].plot(t, z[:, 4])
    ax[2].axhline(SEED_MOTOR["current"], color="k", lw=0.8, ls="--")
    ax[2].set_ylabel("current [A] (dashed: rated)")
    for a in ax:
        a.set_xlabel("t [s]")
        a.set_xscale("log")
    ax[1].set_title("push recovery with the wheel motor's electrical state")
    save_figure(fig, out / "motor.png", files)


def _plot_kinetostatics_lipm(r: Seed002Results, out: Path, files: list[Path]) -> None:
    """The hinge reactions along the running gait, and the LIPM walk with its ZMP."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 2, figsize=(11, 3.5))
    order = np.argsort(r.run_phase, kind="stable")
    for hinge, val in r.hinge_reactions.items():
        ax[0].plot(r.run_phase[order], val[order], label=hinge)
    ax[0].set_xlabel("phase (swing | stance)")
    ax[0].set_ylabel("|hinge reaction| [N]")
    ax[0].legend()
    ax[0].set_title("kinetostatics along a running gait")
    ax[1].plot(r.lipm.t, r.lipm.com, label="CoM x")
    ax[1].step(r.lipm.t, r.lipm.feet[r.lipm.step], where="post", label="support (LIPM ZMP)")
    if r.walk_multibody is not None:
        ax[1].plot(r.lipm.t, r.walk_multibody.zmp[:, 0], ".", ms=3, label="full model's ZMP")
    ax[1].set_xlabel("t [s]")
    ax[1].set_ylabel("x [m]")
    ax[1].legend()
    ax[1].set_title("LIPM walk carried out by the full model")
    save_figure(fig, out / "kinetostatics_lipm.png", files)


def write(r: Seed002Results, out: Path) -> list[Path]:
    """Figures, data and the findings table into ``out``."""
    import matplotlib

    matplotlib.use("Agg")

    out.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    _plot_workspace(r, out, files)
    _plot_balance(r, out, files)
    if r.motor_run:  # the push recovery through the wheel motor
        _plot_motor(r, out, files)
    _plot_kinetostatics_lipm(r, out, files)
    arrays = dict(
        alpha=r.alpha,
        beta=r.beta,
        foot=r.foot,
        cond=r.cond,
        tau=r.tau,
        seed_moments=r.seed_moments,
    )
    return save_results(out, "seed002", arrays, r.findings, files)


def animation(r: Seed002Results) -> Animation | None:
    """The full model carrying out the LIPM walk (the stance wheel marked)."""
    mw = r.walk_multibody
    if mw is None:
        return None
    feet = load("ostrich").feet
    stance = {f: np.array([k % 2 == i for k in r.lipm.step]) for i, f in enumerate(feet)}
    return Animation(robot="ostrich", q=mw.q, dt=float(mw.t[1] - mw.t[0]), stance=stance)


STUDY = Study(
    "seed002",
    "002",
    ROBOT,
    *describe(__doc__),
    settings=Settings,
    run=run,
    write=write,
    findings=lambda r: r.findings,
    animation=animation,
    typical=20,  # s, measured on the 2-core machine
)
