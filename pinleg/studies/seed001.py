"""Study of seed 001: the Demirel hybrid leg along its ovoid walking cycle.

Reproduces the paper's simulation on ``demirel_leg`` (Table 2 dimensions, Table 3 masses):

1. the ovoid cycle of its Fig. 3: ``S_L = 200 mm``, ``S_H = 50 mm``, 1 s per step, points
   A (t = 0) - B (0.33 s) - C (0.5 s) - D (0.66 s) - A (1 s); the straight support segment
   D-A-B at constant speed, the curved swing B-C-D (constant speed forward, half-sine lift);
   three steps;
2. inverse kinematics through pinleg (and the paper's Eq. 2-3 as a check): ``θ1(t)``,
   ``θ2(t) = 0``, ``s(t)``;
3. inverse dynamics with the leg in the air, as the paper's "static walking" (its reactions of
   about 6 N against a 7.5 N leg mean no ground contact): ``τ1``, ``F_L``, the reactions of hip
   joints A and B and knee joint U1 (pinleg's minimum-norm split, and their range over every
   split with the four redundant cables taut: :func:`reaction_ranges`), the velocities and accelerations of the knee and foot
   platform centres;
4. a variant: the same cycle with its corners at B and D blended (``LegGait.blend``: C²
   through both, over a swept blend time), whose accelerations are finite where the sharp
   cycle's velocity jumps are impulses; the blend time is a free parameter the paper does
   not give, and the blend shortens the step and the lift;
5. one more blended cycle, its blend time fitted to the paper's a_KX (which the blend alone
   sets), at which the other printed values are reported: pinleg's variant, not judged
   (the blend shrinks the cycle, and the paper makes no such claim);
6. a findings table against the numbers the paper prints: the value rows judged on the sharp
   cycle (the swept blends reported beside, deciding none of them), the reactions on the
   split with the cables taut at their least tension, the weight one-sided (Table 3 lacks
   the linear actuator's mass), the phase-change row on every swept blend.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from pinleg import analysis, dynamics, gait
from pinleg.kinematics import loop_jacobian
from pinleg.model.loader import load
from pinleg.model.mechanism import Mechanism
from pinleg.model.registry import parameters
from pinleg.numerics.linalg import REACTION_RCOND
from pinleg.references import demirel
from pinleg.studies.base import Animation, Study, describe, gait_animation
from pinleg.studies.findings import Check, Finding, save_figure, save_results

ROBOT = "demirel_leg"

#: The paper's printed results (Section 3), in its units: the values the table compares with.
PAPER = {
    "weight_kg": 0.75,
    "dtheta1_deg": 42.0,
    "ds_mm": 0.72,
    "tau1_max": 0.271,
    "FL_max_N": 2.6,
    "reaction_N": 6.0,
    "V_KX": 611.0,
    "V_KZ": 305.0,
    "a_KX": 6669.0,
    "a_KZ": 0.2,
    "V_FX": 611.0,
    "V_FZ": 204.0,
    "a_FX": 6669.0,
    "a_FZ": 2044.0,
}
#: The last digit the paper prints of each value (its precision), in the same units.
DIGIT = {
    "weight_kg": 0.01,
    "dtheta1_deg": 1.0,
    "ds_mm": 0.01,
    "tau1_max": 0.001,
    "FL_max_N": 0.1,
    "reaction_N": 1.0,
    "V_KX": 1.0,
    "V_KZ": 1.0,
    "a_KX": 1.0,
    "a_KZ": 0.1,
    "V_FX": 1.0,
    "V_FZ": 1.0,
    "a_FX": 1.0,
    "a_FZ": 1.0,
}


@dataclass(frozen=True)
class Settings:
    """Study parameters (SI).

    Attributes:
        step_length: ``S_L`` [m].
        step_height: ``S_H`` [m].
        period: One step [s].
        t_B: Time of point B (end of support) [s].
        t_D: Time of point D (end of swing) [s].
        samples: Samples per step.
        blends: Corner blend times of the blended cycles [s] (each below the swing's 1/3 s).
    """

    step_length: float = 0.200
    step_height: float = 0.050
    period: float = 1.0
    t_B: float = 1.0 / 3.0
    t_D: float = 2.0 / 3.0
    samples: int = 300
    blends: tuple[float, ...] = (0.02, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3)

    @classmethod
    def quick(cls) -> Settings:
        """Fewer samples, for tests."""
        return cls(samples=90, blends=(0.05, 0.15, 0.25, 0.3))


def ovoid(s: Settings, blend: float = 0.0) -> gait.LegGait:
    """The ovoid cycle as a leg gait; its phase 0 is B (lift-off); ``blend`` [s] rounds B, D."""
    p = parameters(ROBOT)
    duty = 1.0 - (s.t_D - s.t_B) / s.period
    return gait.LegGait(
        s.period,
        duty,
        (s.step_length, 0.0),
        s.step_height,
        (0.0, 0.0, -(p["dml_l1"] + p["dml_l2"])),
        offset=-s.t_B / s.period % 1.0,
        swing_xy="linear",
        swing_z="sine",
        swing_frame="hip",  # the paper's cycle is the foot relative to the hip (leg in the air)
        blend=blend,
    )


@dataclass(frozen=True)
class Seed001Results:
    """Everything the study computed (times on the paper's clock, t = 0 at A).

    Attributes:
        settings: The parameters.
        t: Times [s], shape ``(N,)``.
        theta1, theta2, s: Actuator coordinates [rad, rad, m], shape ``(N,)``.
        tau1, tau2, F_L: Actuator torques [N·m] and force [N], shape ``(N,)``.
        reactions: ``{joint: (N, 3)}`` reaction forces of hip joints A, B and knee U1 [N],
            world axes (what the parent exerts on the child).
        knee_v, knee_a, foot_v, foot_a: Velocity [m/s] and acceleration [m/s²] of the knee and
            foot platform centres, world axes, shape ``(N, 3)``.
        jumps: Actuator impulses at B and D [N·m·s or N·s], shape ``(2, 3)``.
        support: Support-phase flag of each sample, shape ``(N,)``.
        eq23_error: Largest difference between pinleg's θ1, s and the paper's Eq. 2-3 [rad, m].
        blended: ``{blend [s]: peaks}`` on the blended cycles: ``peaks`` maps ``"V_KX"``,
            ``"a_FZ"``... (the paper's names) to the largest magnitude [m/s, m/s²],
            ``"tau1"`` and ``"F_L"`` to τ1's [N·m] and F_L's [N], and ``"step"`` and
            ``"lift"`` to the foot's x and z ranges [m] (the blend shortens both).
            Each also holds ``"tau1_BD"``, ``"tau1_rest"``, ``"F_L_BD"``, ``"F_L_rest"``: the
            largest ``|τ1|`` [N·m] and ``|F_L|`` [N] within the blend window (b/2 and two samples) of
            B or D, and elsewhere.
        fitted: The blended cycle whose blend time is fitted to the paper's a_KX (``"blend"``
            [s]) and its peaks, keyed as one entry of ``blended``; empty without blends.
        static_tau1: τ1 holding the leg still at B and at D (the stroke ends) [N·m], ``(2,)``.
        foot: The foot point H [m], world axes, shape ``(N, 3)``.
        foot_rotation: The largest rotation of the foot platform from its orientation at the
            first sample along the sharp cycle [rad].
        cycle: The sharp cycle's gait result (for the animation).
        reaction_ranges: The reactions of A, B and U1 over the admissible cable tensions
            along the sharp cycle (:func:`reaction_ranges`); None: not computed.
        findings: The findings table.
    """

    settings: Settings
    t: np.ndarray
    theta1: np.ndarray
    theta2: np.ndarray
    s: np.ndarray
    tau1: np.ndarray
    tau2: np.ndarray
    F_L: np.ndarray
    reactions: dict[str, np.ndarray]
    knee_v: np.ndarray
    knee_a: np.ndarray
    foot_v: np.ndarray
    foot_a: np.ndarray
    jumps: np.ndarray
    support: np.ndarray
    eq23_error: float
    blended: dict[float, dict[str, float]] = field(default_factory=dict)
    fitted: dict[str, float] = field(default_factory=dict)
    static_tau1: np.ndarray = field(default_factory=lambda: np.zeros(2))
    foot: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    foot_rotation: float = float("nan")
    cycle: analysis.GaitResult | None = None
    reaction_ranges: ReactionRanges | None = None
    findings: list[Finding] = field(default_factory=list)


JOINTS = {"hip A": "theta1", "hip B": "theta2", "knee U1": "knee_u1"}


def run(settings: Settings | None = None, processes: int | None = None) -> Seed001Results:
    """Run the study (one step; the cycle is periodic, the paper shows three).

    ``processes`` is accepted for the common study interface; this study runs in one process.
    """
    del processes
    s = settings or Settings()
    leg = load(ROBOT)
    p = parameters(ROBOT)
    res = analysis.run_gait(leg, ovoid(s), stance_force=(0.0, 0.0, 0.0), samples=s.samples)
    q_act = res.q_act
    k1, k2, ks = (leg.actuator_index(n) for n in ("theta1", "theta2", "s"))
    # the paper's Eq. 2-3 from the foot point (its z points down)
    err = 0.0
    for i in range(len(res.t)):
        x, _, z = res.foot[i]
        t1 = demirel.eq2_theta1(p["dml_l1"], x)
        err = max(
            err,
            abs(t1 - q_act[i, k1]),
            abs(demirel.eq3_stroke(p["dml_l1"], p["dml_l2"], -z, t1) - q_act[i, ks]),
        )
    reactions, kv, ka, fv, fa = _trace(leg, res)
    blended = {float(b): _blended_peaks(leg, s, float(b)) for b in s.blends}
    fitted: dict[str, float] = {}
    b_fit = blend_for(blended, "a_KX", 1e-3 * PAPER["a_KX"])
    if b_fit is not None:  # one more cycle, at the blend fitted to the paper's a_KX
        fitted = {"blend": b_fit, **_blended_peaks(leg, s, b_fit)}
    z = np.zeros(leg.nv)
    ends = (res.q[0], res.q[int(np.argmax(res.stance))])  # B (lift-off) and D (touchdown)
    static = np.array([dynamics.inverse_dynamics(leg, q, z, z).tau_act[k1] for q in ends])
    t = (res.t + s.t_B) % s.period  # the paper's clock: A at t = 0
    out = Seed001Results(
        settings=s,
        t=t,
        theta1=q_act[:, k1],
        theta2=q_act[:, k2],
        s=q_act[:, ks],
        tau1=res.tau_act[:, k1],
        tau2=res.tau_act[:, k2],
        F_L=res.tau_act[:, ks],
        reactions=reactions,
        knee_v=kv,
        knee_a=ka,
        foot_v=fv,
        foot_a=fa,
        jumps=res.join_impulses,
        support=res.stance,
        eq23_error=err,
        blended=blended,
        fitted=fitted,
        static_tau1=static,
        foot=res.foot,
        foot_rotation=_largest_rotation(leg, res),
        cycle=res,
        reaction_ranges=reaction_ranges(leg, res),
    )
    return Seed001Results(**{**out.__dict__, "findings": findings(out)})


def _blended_peaks(leg: Mechanism, s: Settings, blend: float) -> dict[str, float]:
    """The peaks of the cycle blended over ``blend`` [s] (one entry of ``blended``)."""
    k1, ks = leg.actuator_index("theta1"), leg.actuator_index("s")
    cyc = analysis.run_gait(leg, ovoid(s, blend), stance_force=(0.0, 0.0, 0.0), samples=s.samples)
    _, bkv, bka, bfv, bfa = _trace(leg, cyc, reactions=False)
    t = (cyc.t + s.t_B) % s.period  # the paper's clock
    dist = np.min(
        [np.abs((t - tk + s.period / 2) % s.period - s.period / 2) for tk in (s.t_B, s.t_D)],
        axis=0,
    )
    near = dist <= blend / 2 + 2 * s.period / s.samples + 1e-9
    tau1, f_l = np.abs(cyc.tau_act[:, k1]), np.abs(cyc.tau_act[:, ks])
    return {
        **{
            f"{kind}_{body}{ax.upper()}": float(np.abs(arr[:, i]).max())
            for kind, body, arr in (
                ("V", "K", bkv),
                ("V", "F", bfv),
                ("a", "K", bka),
                ("a", "F", bfa),
            )
            for i, ax in ((0, "x"), (2, "z"))
        },
        "tau1": float(tau1.max()),
        "F_L": float(f_l.max()),
        "tau1_BD": float(tau1[near].max()),
        "tau1_rest": float(tau1[~near].max()) if (~near).any() else 0.0,
        "F_L_BD": float(f_l[near].max()),
        "F_L_rest": float(f_l[~near].max()) if (~near).any() else 0.0,
        "step": float(np.ptp(cyc.foot[:, 0])),
        "lift": float(np.ptp(cyc.foot[:, 2])),
    }


def _largest_rotation(leg: Mechanism, res: analysis.GaitResult) -> float:
    """The largest rotation [rad] of the foot platform from its first sample's orientation."""
    model, data = leg.model, leg.model.createData()
    fid = model.getFrameId("foot_H")
    rots = []
    for q in res.q:
        pin.framesForwardKinematics(model, data, q)
        rots.append(data.oMf[fid].rotation.copy())
    return float(max(np.linalg.norm(pin.log3(rots[0].T @ r)) for r in rots))


def _trace(
    leg: Mechanism, res: analysis.GaitResult, reactions: bool = True
) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Joint reactions (if asked) and the knee's and foot platform's motion along a cycle."""
    model, data = leg.model, leg.model.createData()
    react = {name: np.empty((len(res.t), 3)) for name in JOINTS} if reactions else {}
    kv, ka, fv, fa = (np.empty((len(res.t), 3)) for _ in range(4))
    fid_k, fid_f = model.getFrameId("knee"), model.getFrameId("foot_H")
    assert res.v is not None and res.a is not None  # run_gait records the motion
    for i in range(len(res.t)):
        q, v, a = res.q[i], res.v[i], res.a[i]
        pin.forwardKinematics(model, data, q, v, a)
        pin.updateFramePlacements(model, data)
        if reactions:
            jf = dynamics.inverse_dynamics(leg, q, v, a, joint_forces=True).joint_forces
            assert jf is not None  # requested
            for name, joint in JOINTS.items():
                jid = model.getJointId(joint)
                react[name][i] = data.oMi[jid].rotation @ jf[jid - 1][:3]
        for fid, vel, acc in ((fid_k, kv, ka), (fid_f, fv, fa)):
            vel[i] = pin.getFrameVelocity(model, data, fid, pin.LOCAL_WORLD_ALIGNED).linear
            acc[i] = pin.getFrameClassicalAcceleration(
                model, data, fid, pin.LOCAL_WORLD_ALIGNED
            ).linear
    return react, kv, ka, fv, fa


#: The cables' tensions must be at least this [N] (zero up to rounding): cables only pull.
TAUT = -1e-9


@dataclass(frozen=True)
class CableSplits:
    """Every split of one sample's load between the thigh and the four cables.

    The loop forces consistent with the motion are ``λ = λ₀ + N α``: pinleg's minimum-norm
    split ``λ₀`` plus any self-stress ``N α`` (``N`` spans the null space of ``Jᵀ``, the
    loop Jacobian's transpose: the redundant cables' pre-tension, which the thigh balances
    in compression), all with the same actuator forces and accelerations. Each cable is a
    rod with a U-joint at the hip and a spherical closure at the knee (``robots/demirel_leg``:
    ``cable_*_u1``, ``cable_*_u2`` and the loop ``cable_*_knee_S``); its closure's force is
    what the knee platform exerts on the cable's end, world axes, and the cable's tension is
    its component along the cable, from the hip anchor to the knee anchor (positive: the knee
    pulls). At the hip end the tension is the component along the cable, towards the hip,
    of the force the hip exerts through ``cable_*_u1``; the two differ by the cable's own
    weight and inertia (1 g). Tensions, reactions and ``α`` are affine: ``t₀ + C α``,
    ``r₀ + D α``.

    Attributes:
        loop_forces: ``λ₀`` [N], shape ``(12,)``, the loop rows (as ``mech.closures``).
        modes: ``N``, orthonormal self-stress modes, shape ``(12, m)`` (``m`` = 2 here).
        tension: ``t₀``: each cable's tension at its knee end, then each at its hip end
            [N], shape ``(8,)``, cables as ``mech.closures``.
        tension_modes: ``C`` [N per unit ``α``], shape ``(8, m)``.
        reactions: ``{joint: r₀}``, the reactions of hips A, B and knee U1 at ``λ₀`` [N],
            world axes (what the parent exerts on the child), shape ``(3,)`` each.
        reaction_modes: ``{joint: D}`` [N per unit ``α``], shape ``(3, m)`` each.
    """

    loop_forces: np.ndarray
    modes: np.ndarray
    tension: np.ndarray
    tension_modes: np.ndarray
    reactions: dict[str, np.ndarray]
    reaction_modes: dict[str, np.ndarray]


def _tree_reactions(
    leg: Mechanism, data: pin.Data, q: np.ndarray, v: np.ndarray, a: np.ndarray, lam: np.ndarray
) -> np.ndarray:
    """Each tree joint's force [N] from its parent to its child, world axes, ``(njoints - 1, 3)``.

    With the loop forces ``lam`` (pinleg's convention: what link2 exerts on link1).
    """
    model = leg.model
    pin.framesForwardKinematics(model, data, q)
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    for k, loop in enumerate(leg.closures):  # the cables' spherical closures: 3 rows each
        f = lam[3 * k : 3 * k + 3]
        p = (data.oMi[loop.joint1] * loop.placement1).translation  # = the knee anchor
        fext[loop.joint1] += data.oMi[loop.joint1].actInv(pin.Force(f, np.cross(p, f)))
        fext[loop.joint2] += data.oMi[loop.joint2].actInv(pin.Force(-f, np.cross(p, -f)))
    pin.rnea(model, data, q, v, a, fext)
    return np.array([data.oMi[j].rotation @ data.f[j].linear for j in range(1, model.njoints)])


def cable_splits(leg: Mechanism, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> CableSplits:
    """The load splits of one sample ``(q, v, a)`` of a loop-consistent motion."""
    model, data = leg.model, leg.model.createData()
    lam0 = dynamics.inverse_dynamics(leg, q, v, a).loop_forces
    jac = loop_jacobian(leg, q)
    u, sv, _ = np.linalg.svd(jac)
    rank = int(np.sum(sv > REACTION_RCOND * sv[0]))  # pinleg's rule for a redundant row
    modes = u[:, rank:]
    base = _tree_reactions(leg, data, q, v, a, lam0)
    moved = [_tree_reactions(leg, data, q, v, a, lam0 + n) - base for n in modes.T]
    pin.forwardKinematics(model, data, q)
    axes, hips = [], []
    for loop in leg.closures:  # the unit vector along each cable, hip anchor to knee anchor
        end = (data.oMi[loop.joint1] * loop.placement1).translation
        along = end - data.oMi[loop.joint1].translation
        axes.append(along / np.linalg.norm(along))
        hips.append(model.parents[loop.joint1] - 1)  # cable_*_u1: from the hip

    def tensions(lam: np.ndarray, tree: np.ndarray) -> np.ndarray:
        knee = [lam[3 * k : 3 * k + 3] @ e for k, e in enumerate(axes)]
        return np.array(knee + [-tree[j] @ e for j, e in zip(hips, axes, strict=True)])

    ids = {name: model.getJointId(joint) - 1 for name, joint in JOINTS.items()}
    return CableSplits(
        loop_forces=lam0,
        modes=modes,
        tension=tensions(lam0, base),
        tension_modes=np.array([tensions(n, m) for n, m in zip(modes.T, moved, strict=True)])
        .reshape(modes.shape[1], 2 * len(axes))
        .T,
        reactions={name: base[j] for name, j in ids.items()},
        reaction_modes={
            name: np.array([m[j] for m in moved]).reshape(modes.shape[1], 3).T
            for name, j in ids.items()
        },
    )


def least_tension(t0: np.ndarray, c: np.ndarray) -> np.ndarray | None:
    """The self-stress ``α`` of the least total tension with every tension at least 0.

    Linear programme (scipy's HiGHS): minimise the sum of the tensions ``t₀ + C α`` (both
    ends of every cable) subject to ``t₀ + C α ≥ 0``; None if no ``α`` has every cable taut.
    """
    from scipy.optimize import linprog

    m = c.shape[1]
    if m == 0:
        return np.zeros(0) if t0.min(initial=0.0) >= TAUT else None
    out = linprog(c.sum(axis=0), A_ub=-c, b_ub=t0 - TAUT, bounds=[(None, None)] * m)
    return np.asarray(out.x) if out.status == 0 else None


def least_reaction(
    r0: np.ndarray, d: np.ndarray, t0: np.ndarray, c: np.ndarray
) -> tuple[float, np.ndarray]:
    """The smallest ``|r₀ + D α|`` [N] with every tension ``t₀ + C α ≥ 0``, and its ``α``.

    A convex QP in ``α`` (proxsuite's dense ProxQP): minimise ``|r₀ + D α|²``. NaN if its
    solution leaves a cable pushing (beyond 1e-6 N): no admissible split.
    """
    import proxsuite

    m = d.shape[1]
    if m == 0:
        return float(np.linalg.norm(r0)), np.zeros(0)
    res = proxsuite.proxqp.dense.solve(
        2 * d.T @ d,
        2 * d.T @ r0,
        None,
        None,
        c,
        TAUT - t0,
        np.full(len(t0), 1e20),
        eps_abs=1e-12,
        verbose=False,
    )
    alpha = np.asarray(res.x)
    if not np.isfinite(alpha).all() or np.min(t0 + c @ alpha) < 1e3 * TAUT:
        return float("nan"), alpha  # no taut split (or the solver failed): no value
    return float(np.linalg.norm(r0 + d @ alpha)), alpha


def largest_reaction(r0: np.ndarray, d: np.ndarray, t0: np.ndarray, c: np.ndarray) -> float:
    """The largest ``|r₀ + D α|`` [N] with every tension ``t₀ + C α ≥ 0`` (inf: unbounded).

    Unbounded if a direction ``δ`` that keeps every tension growing or constant
    (``C δ ≥ 0``: a pre-tension) changes the reaction (``D δ ≠ 0``), found by six linear
    programmes (scipy's HiGHS) on ``|δ| ≤ 1``; otherwise the norm, convex, is largest at a
    vertex of the admissible tensions, which are enumerated.
    """
    from itertools import combinations

    from scipy.optimize import linprog

    m = d.shape[1]
    if m == 0:
        return float(np.linalg.norm(r0))
    scale = max(1.0, float(np.abs(d).max()))
    for row in (*d, *-d):
        out = linprog(-row, A_ub=-c, b_ub=np.zeros(len(c)), bounds=[(-1.0, 1.0)] * m)
        if out.status == 0 and -out.fun > 1e-9 * scale:
            return float("inf")
    best = float("nan")
    for rows in combinations(range(len(c)), m):
        sub = c[list(rows)]
        if abs(np.linalg.det(sub)) <= 1e-12 * max(1.0, float(np.abs(sub).max())) ** m:
            continue
        alpha = np.linalg.solve(sub, TAUT - t0[list(rows)])
        if np.min(t0 + c @ alpha) >= 2 * TAUT:
            best = float(np.fmax(best, np.linalg.norm(r0 + d @ alpha)))
    return best


@dataclass(frozen=True)
class ReactionRanges:
    """The thigh's U-joint reactions over every admissible split, along the cycle.

    Admissible: the motion's loop forces (:class:`CableSplits`) with every cable's tension,
    at both of its ends, at least zero (cables only pull). The self-stress is chosen anew
    at each sample and for each joint on its own (the cables' tension is set by their
    compliance and pre-tension, which the rigid model does not fix).

    Attributes:
        index: The cycle's samples used, shape ``(K,)``.
        least: ``{joint: (K,)}`` the smallest ``|reaction|`` at each sample [N] (NaN: no
            admissible split).
        most: ``{joint: largest}`` the largest ``|reaction|`` over the samples and the
            admissible splits [N] (inf: unbounded, a pre-tension the thigh balances).
        at_least_tension: ``{joint: (K,)}`` ``|reaction|`` with the cables at their least
            total tension, every cable taut (the designer's slack-free zero pre-tension) [N].
        least_total_tension: The least total tension, both ends of every cable [N], ``(K,)``.
        split_tension: The smallest tension of pinleg's minimum-norm split [N], ``(K,)``.
        modes: The number of self-stress modes (redundant loop rows).
    """

    index: np.ndarray
    least: dict[str, np.ndarray]
    most: dict[str, float]
    at_least_tension: dict[str, np.ndarray]
    least_total_tension: np.ndarray
    split_tension: np.ndarray
    modes: int

    def peak_range(self, joint: str) -> tuple[float, float]:
        """The smallest and the largest achievable peak ``|reaction|`` of ``joint`` [N]."""
        return float(self.least[joint].max()), self.most[joint]


#: At most this many samples of the cycle for the reaction ranges (every one up to it).
RANGE_SAMPLES = 300


def reaction_ranges(leg: Mechanism, res: analysis.GaitResult) -> ReactionRanges:
    """The ranges of the reactions of hips A, B and knee U1 along the cycle ``res``."""
    assert res.v is not None and res.a is not None  # run_gait records the motion
    n = len(res.t)
    index = np.unique(np.linspace(0, n - 1, min(n, RANGE_SAMPLES)).round().astype(int))
    least = {name: np.full(len(index), np.nan) for name in JOINTS}
    at_least = {name: np.full(len(index), np.nan) for name in JOINTS}
    most = dict.fromkeys(JOINTS, 0.0)
    total, split = np.full(len(index), np.nan), np.empty(len(index))
    for k, i in enumerate(index):
        sp = cable_splits(leg, res.q[i], res.v[i], res.a[i])
        t0, c = sp.tension, sp.tension_modes
        split[k] = float(t0.min())
        alpha = least_tension(t0, c)
        for name in JOINTS:
            r0, d = sp.reactions[name], sp.reaction_modes[name]
            if alpha is None:
                most[name] = float("nan")
                continue
            at_least[name][k] = float(np.linalg.norm(r0 + d @ alpha))
            least[name][k] = least_reaction(r0, d, t0, c)[0]
            if np.isfinite(most[name]):  # once unbounded (or empty), it stays so
                most[name] = max(most[name], largest_reaction(r0, d, t0, c))
        if alpha is not None:
            total[k] = float(np.sum(t0 + c @ alpha))
    return ReactionRanges(index, least, most, at_least, total, split, sp.modes.shape[1])


#: The paper's printed times of B and D (0.33 s, 0.66 s) are rounded to 0.005 s, so the
#: swing's duration is known to ±0.01 s of 0.33 s: the cycle's speeds (∝ 1/T) to ±3 % and its
#: accelerations and inertial loads (∝ 1/T²) to ±6 %. The value rows' tolerances: these, or
#: half the last digit the paper prints, whichever is larger.
SPEED_REL = 0.01 / 0.33
ACCEL_REL = 2 * SPEED_REL
#: Numerical zero of two computations of the same kinematics [rad, m]: the assembly places
#: the foot to 1e-10 m, which Eq. 2's arcsin amplifies by 1 / (l1 cos θ1) ≈ 10 /m here.
NUMERIC = 1e-8


def _numeric_zero(what: str, largest: float, unit: str) -> Check:
    """The condition that a quantity the paper states as zero is zero to :data:`NUMERIC`."""
    return Check(
        f"the largest {what} {largest:.2g} {unit} at most {NUMERIC:g} {unit}",
        bool(largest <= NUMERIC),
    )


#: The trajectory every row is judged on.
SHARP = "the sharp ovoid cycle (S_L = 200 mm, S_H = 50 mm, 1 s)"


def _value_check(
    what: str, ours: float, key: str, unit: str, rel: float = 0.0, kind: str = ""
) -> Check:
    """``ours`` against the paper's printed ``PAPER[key]``, one condition.

    Within half its last printed digit or ``rel`` of it (what the printed timing leaves
    ``kind`` uncertain by), the larger.
    """
    paper = PAPER[key]
    digit = 0.5 * DIGIT[key]
    tol = max(digit, rel * abs(paper))
    basis = (
        f"the printed times of B and D leave {kind} ±{100 * rel:.0f} %"
        if rel * abs(paper) > digit
        else "half the paper's last printed digit"
    )
    return Check(
        f"{what} {ours:.4g} {unit} within {tol:.3g} {unit} of the paper's {paper:g} {unit} "
        f"({basis})",
        bool(np.isfinite(ours) and abs(ours - paper) <= tol),
    )


def lift_bounds(height: float, swing_time: float) -> tuple[float, float]:
    """The least peak vertical speed and acceleration of a lift of ``height`` and back.

    Within ``swing_time`` ``T``: ``2 h / T`` (one side of the apex lasts at most ``T/2`` and
    rises or falls ``h``) and ``8 h / T²`` (at the apex the vertical speed is zero, so
    ``h ≤ ½ a t²`` with ``t ≤ T/2`` on that side).
    """
    return 2 * height / swing_time, 8 * height / swing_time**2


def _bound_row(claim: str, paper: float, bound: float, unit: str, how: str) -> Finding:
    """A printed value against a bound every trajectory obeys."""
    return Finding.judge(
        claim,
        f"The least value any trajectory of the paper's size and timing can have: "
        f"{bound:.4g} {unit} ({how}); the paper prints {paper:g} {unit}, "
        f"{paper / bound:.2g} of it",
        [
            Check(
                f"the paper's {paper:g} {unit} at least the bound {bound:.4g} {unit}",
                bool(paper >= bound),
            )
        ],
        note="The bound holds for every trajectory, sharp or rounded: a printed value below "
        "it is inconsistent with the paper's own cycle.",
    )


def blend_for(blended: dict[float, dict[str, float]], key: str, value: float) -> float | None:
    """The blend time [s] whose blended cycle peaks at ``value`` in ``key``.

    By log-log interpolation over the swept blends (the peaks fall as the blend widens);
    None when ``value`` lies outside the swept peaks.
    """
    b = np.array(sorted(blended))
    peaks = np.array([blended[x][key] for x in b])
    if len(b) < 2 or not (peaks.min() <= value <= peaks.max()):
        return None
    order = np.argsort(peaks)
    return float(np.exp(np.interp(np.log(value), np.log(peaks[order]), np.log(b[order]))))


def peak_at(blended: dict[float, dict[str, float]], key: str, blend: float) -> float:
    """``key``'s peak on a blend between the swept ones (log-log interpolation)."""
    b = np.array(sorted(blended))
    peaks = np.array([blended[x][key] for x in b])
    return float(np.exp(np.interp(np.log(blend), np.log(b), np.log(peaks))))


def _variant(r: Seed001Results, key: str, value: float, unit: str, scale: float = 1.0) -> str:
    """The blended variant's account of one printed value (a note: it decides no verdict).

    ``value`` and the blended peaks in SI; ``scale`` converts them to ``unit`` for the text.
    """
    bl = r.blended
    if not bl:
        return ""
    span = sorted(bl)
    peaks = ", ".join(f"{1e3 * b:.0f} ms: {scale * bl[b][key]:.4g}" for b in span)
    head = (
        f"Variant (not judged): the corners at B and D blended over b (C², LegGait.blend; the "
        f"paper gives no rounding, so b is a free parameter) peak at {peaks} {unit}; "
    )
    b = blend_for(bl, key, value)
    if b is not None:
        return head + (
            f"b ≈ {1e3 * b:.0f} ms gives the paper's value, on a cycle whose step shrinks to "
            f"{1e3 * peak_at(bl, 'step', b):.0f} mm and lift to "
            f"{1e3 * peak_at(bl, 'lift', b):.0f} mm: a value reached only by tuning b is not "
            "agreement."
        )
    low = min(span, key=lambda x: bl[x][key])
    return head + (
        f"no swept blend reaches the paper's value (the nearest, {1e3 * low:.0f} ms, "
        f"{scale * bl[low][key]:.4g} {unit}, shrinks the step to "
        f"{1e3 * bl[low]['step']:.0f} mm and the lift to {1e3 * bl[low]['lift']:.0f} mm)."
    )


def velocity_jumps(r: Seed001Results, v: np.ndarray) -> np.ndarray:
    """The jumps of a velocity ``v`` ``(N, 3)`` at the support changes B and D, ``(2, 3)``.

    The samples on either side of a change share its time (the cycle samples both).
    """
    n = len(r.support)
    idx = np.flatnonzero(r.support != np.roll(r.support, -1))
    return np.array([v[(i + 1) % n] - v[i] for i in idx])


def _weight_row(p: dict) -> Finding:
    """The leg's mass (Table 1) against Table 3's parts: a one-sided check.

    Table 3 gives no mass for the linear actuator (m_L, named in the text), so its sum is a
    lower bound of the leg's mass: it may not exceed Table 1's 0.75 kg (beyond half the
    printed digit); what is left is what m_L would weigh.
    """
    model = load(ROBOT).model
    whole = float(sum(inertia.mass for inertia in model.inertias))  # the fixed hip included

    def parts(q: dict) -> float:
        return float(
            q["dml_mH"]
            + q["dml_mK"]
            + q["dml_mF"]
            + 2 * q["dml_mU"]
            + q["dml_mL1"]
            + 2 * q["dml_mA"]
        )

    table3 = parts(p)
    cables = whole - parts(parameters(ROBOT))  # the model's mass beyond Table 3's: cables
    total = table3 + cables
    paper = PAPER["weight_kg"]
    tol = 0.5 * DIGIT["weight_kg"]
    left = paper - total
    return Finding.judge(
        "Weight 0.75 kg (Table 1; 'about 7.5 N' in Section 3)",
        f"pinleg's leg weighs {total:.4g} kg ({9.81 * total:.3g} N): {table3:.4g} kg of "
        f"Table 3's parts (m_H + m_K + m_F + 2 m_U + m_L1 + 2 m_A: two U-joints on the "
        f"thigh, rotary actuators A and B) and {cables:.2g} kg of cables (pinleg's); Table "
        f"3 has no m_L, which the paper's {paper:g} kg leaves {1e3 * left:.2g} g for",
        [
            Check(
                f"Table 3's parts and pinleg's cables, {total:.4g} kg (a lower bound: no m_L), "
                f"at most the paper's {paper:g} kg + {tol:g} kg (half its last printed digit)",
                bool(total <= paper + tol),
            )
        ],
        note="One-sided, as the paper's data allow: the text lists the linear actuator's "
        "mass m_L among the parts but Table 3 gives none, so Table 3's sum can only bound "
        "the leg's mass from below; a sum above 0.75 kg would contradict Table 1, one below "
        "it does not (m_L makes up the rest). The paper calls the cables' mass almost "
        "negligible; pinleg's are counted. The check cannot confirm the total itself, only "
        f"that the parts leave a non-negative {1e3 * left:.2g} g for m_L; the paper's 7.5 N "
        "is 0.75 kg at g ≈ 10 m/s² (7.36 N at 9.81 m/s²).",
    )


def _theta2_row(r: Seed001Results) -> Finding:
    """θ2 = 0 along the planned cycle."""
    worst = float(np.abs(r.theta2).max())
    return Finding.judge(
        "Rotary actuator B has no motion (θ2 = 0) in the planned trajectory",
        f"On {SHARP}, {len(r.t)} samples: the largest |θ2| is {worst:.2g} rad",
        [_numeric_zero("|θ2|", worst, "rad")],
        note="The cycle lies in the sagittal plane; also checked by "
        "tests/test_seed001.py::test_theta1_swing_is_arcsin_of_the_stroke.",
    )


def _ik_row(r: Seed001Results) -> Finding:
    """The assembly of pinleg against the paper's Eq. 2-3 along the cycle."""
    err = r.eq23_error
    return Finding.judge(
        "θ1 and s follow from the foot point H by the inverse kinematics Eq. 2-3",
        f"Eq. 2 θ1 = arcsin(x_p / l1) and Eq. 3 s = z_p − l1 cos θ1 − l2 (the paper's z down) "
        f"at pinleg's foot point on {len(r.t)} samples of {SHARP}, against the θ1 and s of "
        f"pinleg's closed-chain assembly: the largest difference is {err:.2g} (rad, m)",
        [
            Check(
                f"the largest difference {err:.2g} at most {NUMERIC:g} (rad, m; the assembly "
                "places the foot to 1e-10 m)",
                bool(err <= NUMERIC),
            )
        ],
        note="Also checked by tests/test_seed001.py::test_theta1_swing_is_arcsin_of_the_stroke.",
    )


def _theta_row(r: Seed001Results, p: dict) -> Finding:
    """Δθ1 over the cycle (Eq. 2)."""
    x_max = r.settings.step_length / 2
    dth = float(np.degrees(np.abs(r.theta1).max()))
    return Finding.judge(
        "Δθ1 = ±42° over the cycle (Eq. 2)",
        f"On {SHARP}: |θ1| reaches {dth:.4g}° (±) at the stroke ends x = ±{1e3 * x_max:.0f} mm",
        [_value_check("the largest |θ1|", dth, "dtheta1_deg", "°")],
        note=f"Eq. 2 at x = ±S_L/2 gives arcsin({1e3 * x_max:.0f}/{1e3 * p['dml_l1']:.0f}) = "
        f"{np.degrees(np.arcsin(x_max / p['dml_l1'])):.2f}°; the paper's 42° corresponds "
        f"to x = {1e3 * p['dml_l1'] * np.sin(np.radians(42)):.1f} mm, or to "
        f"arcsin({1e3 * x_max:.0f}/{1e3 * p['dml_l']:.0f}) = "
        f"{np.degrees(np.arcsin(x_max / p['dml_l'])):.2f}° with Table 2's platform length "
        f"l = {1e3 * p['dml_l']:.0f} mm in place of the thigh's l1 = "
        f"{1e3 * p['dml_l1']:.0f} mm.",
    )


def _stroke_row(r: Seed001Results, p: dict) -> Finding:
    """Δs, the linear actuator's stroke (Eq. 3)."""
    ds_mm = 1e3 * float(np.ptp(r.s))
    return Finding.judge(
        "Δs = 0.72 mm (linear actuator stroke, Eq. 3)",
        f"On {SHARP}: s spans {ds_mm:.4g} mm",
        [_value_check("the span of s", ds_mm, "ds_mm", "mm")],
        note=f"Eq. 3 alone makes s vary by l1 (1 − cos θ1,max) = "
        f"{1e3 * p['dml_l1'] * (1 - np.cos(np.abs(r.theta1).max())):.1f} mm in support, plus "
        f"the {1e3 * r.settings.step_height:.0f} mm lift in swing: 0.72 cannot be millimetres "
        "(a units or printing error in the paper).",
    )


def _impulses(r: Seed001Results) -> tuple[float, float]:
    """The largest actuator impulses at B and D of τ1 [N·m·s] and F_L [N·s]."""
    leg = load(ROBOT)
    k1, ks = leg.actuator_index("theta1"), leg.actuator_index("s")
    return float(np.abs(r.jumps[:, k1]).max()), float(np.abs(r.jumps[:, ks]).max())


def _tau1_row(r: Seed001Results) -> Finding:
    """τ1's peak: the paper's unit, the static load at the stroke ends, and the blends."""
    paper = PAPER["tau1_max"]
    sharp = float(np.abs(r.tau1).max())
    static = float(np.abs(r.static_tau1).max())
    j1, _ = _impulses(r)
    note = (
        f"As N·mm, 0.271 would be {1e-3 * paper / static:.1g} of the static load at the "
        "stroke ends: a unit misprint. "
    )
    below = sorted(b for b, pk in r.blended.items() if pk["tau1"] < static)
    note += (
        f"The {static:.3g} N·m that holding the leg still at the stroke ends (x = ±100 mm) "
        "takes is no lower bound of τ1's peak: on a smooth trajectory the foot is at rest at "
        "B and D in x only (it may lift or sink there) and accelerates back towards the "
        "stroke's middle, the way "
        "gravity swings the hanging leg, so the inertial torque offsets part of the static one"
    )
    if below:
        note += (
            f"; the blended cycles of b = {', '.join(f'{1e3 * b:.0f}' for b in below)} ms "
            f"peak below it (down to {r.blended[below[-1]]['tau1']:.3g} N·m)"
        )
    note += ". " + _variant(r, "tau1", paper, "N·m") + " " + _see_fit(r)
    return Finding.judge(
        "τ1,max = 0.271 'N·mm' (actuator A torque)",
        f"On {SHARP}: τ1's finite peak is {sharp:.3g} N·m (at B and D), besides impulses of "
        f"{j1:.3g} N·m·s there; holding the leg still at the stroke ends B and D takes "
        f"{static:.3g} N·m (Table 3's masses)",
        [
            _value_check(
                "τ1's finite peak (the paper's 'N·mm' read as N·m)",
                sharp,
                "tau1_max",
                "N·m",
                ACCEL_REL,
                "inertial loads",
            )
        ],
        note=note.strip(),
    )


def _force_row(r: Seed001Results, p: dict) -> Finding:
    """The linear actuator's peak force."""
    peak = float(np.abs(r.F_L).max())
    _, jl = _impulses(r)
    return Finding.judge(
        "F_L,max = 2.6 N (linear actuator)",
        f"On {SHARP}: F_L's finite peak is {peak:.4g} N, the foot platform's weight m_F g = "
        f"{9.81 * p['dml_mF']:.4g} N held over the whole support (the half-sine swing lightens "
        f"it), besides impulses of {jl:.3g} N·s at B and D",
        [_value_check("F_L's finite peak", peak, "FL_max_N", "N", ACCEL_REL, "inertial loads")],
        note=(_variant(r, "F_L", PAPER["FL_max_N"], "N") + " " + _see_fit(r)).strip(),
    )


def _taut_check(name: str, peak: float) -> Check:
    """Whether ``name``'s taut-split peak ``|reaction|`` ``peak`` [N] is the paper's.

    The peak is with the cables taut at their least tension; one part per joint.

    The tolerance of the value rows: half the last printed digit or :data:`ACCEL_REL` of it
    (what the printed timing leaves the inertial loads uncertain by), the larger.
    """
    paper = PAPER["reaction_N"]
    digit = 0.5 * DIGIT["reaction_N"]
    tol = max(digit, ACCEL_REL * paper)
    basis = (
        f"the printed times of B and D leave inertial loads ±{100 * ACCEL_REL:.0f} %"
        if ACCEL_REL * paper > digit
        else "half the paper's last printed digit"
    )
    return Check(
        f"{name}'s peak |reaction| with the cables taut at their least tension {peak:.3g} N "
        f"within {tol:.3g} N ({basis}) of the paper's {paper:g} N",
        bool(np.isfinite(peak) and abs(peak - paper) <= tol),
        part=name,
    )


def _reaction_row(r: Seed001Results, p: dict) -> Finding:
    """The joint reactions against the paper's 6 N, one part per joint.

    Judged on the split with the cables taut at their least total tension
    (:func:`reaction_ranges`), the physically defined one; the range of peaks over every
    admissible tension is reported beside, as context.
    """
    claim = "joint reactions about 6 N (hips A, B, knee U1)"
    peaks = {name: float(np.linalg.norm(v, axis=1).max()) for name, v in r.reactions.items()}
    moving = 9.81 * pin.computeTotalMass(load(ROBOT).model)
    whole = moving + 9.81 * (p["dml_mH"] + 2 * p["dml_mA"])
    split = "pinleg's minimum-norm split peaks at " + ", ".join(
        f"{k} {v:.3g} N" for k, v in peaks.items()
    )
    weights = f"the moving parts weigh {moving:.2f} N, the whole leg {whole:.2f} N"
    rr = r.reaction_ranges
    if rr is None:
        return Finding.not_judged(
            claim,
            f"On {SHARP}, the finite part (the impulses at B and D aside): {split}; {weights}",
            "Not judged: the split with the cables taut at their least tension was not "
            "computed (the minimum-norm split is one of many: the cables are redundant).",
        )
    ranges = {name: rr.peak_range(name) for name in JOINTS}
    slack = {name: float(rr.at_least_tension[name].max()) for name in JOINTS}
    gap = max(abs(slack[k] - peaks[k]) for k in slack)
    top = {n: "unbounded" if np.isinf(hi) else f"{hi:.3g} N" for n, (_, hi) in ranges.items()}
    checks = [_taut_check(name, v) for name, v in slack.items()]
    return Finding.judge(
        claim,
        f"On {SHARP}, the finite part (the impulses at B and D aside), {len(rr.index)} "
        "samples: with the cables taut at their least total tension (at most "
        f"{np.nanmax(rr.least_total_tension):.2g} N, both ends of the four cables, which "
        f"weigh {4 * 9.81 * p['dml_m_cable']:.2g} N) the peak |reaction| is "
        + ", ".join(f"{k} {v:.3g} N" for k, v in slack.items())
        + f"; {split} (its least cable tension {rr.split_tension.min():.2g} N), the same to "
        f"{gap:.1g} N; {weights}. Context, not the criterion: the achievable peak over every "
        "admissible cable tension is "
        + ", ".join(f"{k} {lo:.3g} N to {top[k]}" for k, (lo, _) in ranges.items()),
        checks,
        note="The four cables are redundant (the loop Jacobian has "
        f"{rr.modes} self-stress modes): the motion fixes the loop forces only up to a "
        "self-stress, a pre-tension of the cables that the thigh balances in compression, "
        "so the thigh's U-joint reactions (hips A and B, knee U1) are statically "
        "indeterminate. The split judged is the physically defined one: every cable taut "
        "(its axial force at both ends at least zero) at the least total tension, no "
        "pre-tension (a linear programme per sample), which is pinleg's minimum-norm split "
        f"to {gap:.1g} N. The range over every admissible split (each cable only pulling, "
        "chosen anew at each sample and for each joint; its least peak a convex QP per "
        "sample, proxsuite) is reported, not judged: "
        + (
            "it has no upper end (the reactions grow without limit with the cables' "
            "pre-tension, which the paper does not give), so any value above its least "
            "peak would be in it"
            if all(np.isinf(hi) for _, hi in ranges.values())
            else "its largest peaks are at vertices of the admissible tensions"
        )
        + ".",
    )


def _bound_note(key: str, unit: str) -> str:
    """Where the trajectory-free bound row judges the same printed value."""
    return (
        f" The row '{key} = {PAPER[key]:g} {unit} is possible on the paper's cycle' judges "
        "the printed value against the least any trajectory of the paper's size and timing "
        "can have, with no chosen curve."
    )


def _velocity_rows(r: Seed001Results) -> list[Finding]:
    """The knee's and the foot's peak velocities."""
    rows = []
    for key, arr, axis, label in (
        ("V_KX", r.knee_v, 0, "knee x-velocity"),
        ("V_KZ", r.knee_v, 2, "knee z-velocity"),
        ("V_FX", r.foot_v, 0, "foot x-velocity"),
        ("V_FZ", r.foot_v, 2, "foot z-velocity"),
    ):
        ours = 1e3 * float(np.abs(arr[:, axis]).max())
        in_support = 1e3 * float(np.abs(arr[r.support, axis]).max())
        note = (
            "Support and swing run at constant x speed (S_L over each phase) and the lift is a "
            "half sine; the paper's exact curve is not given."
        )
        if key == "V_FZ":
            note += _bound_note(key, "mm/s")
        if key == "V_KZ":
            note += (
                f" The paper prints V_KZ as a maximum, so the peak is judged; the support "
                f"phase's {in_support:.4g} mm/s (the knee riding the thigh's arc) is near the "
                "paper's value, the peak is the swing's start, where the sharp cycle's "
                "velocity jumps: which of the two the paper's curve holds is not given. "
                + _see_fit(r)
            )
        rows.append(
            Finding.judge(
                f"{key} = {PAPER[key]:g} mm/s ({label})",
                f"On {SHARP}: {ours:.4g} mm/s at most ({in_support:.4g} mm/s in support)",
                [_value_check(f"the peak {key}", ours, key, "mm/s", SPEED_REL, "speeds")],
                note=note,
            )
        )
    return rows


def _accelerations(r: Seed001Results) -> list[tuple[str, np.ndarray, np.ndarray, int, str]]:
    """The paper's four printed accelerations: (key, velocity, acceleration, axis, body)."""
    return [
        ("a_KX", r.knee_v, r.knee_a, 0, "knee"),
        ("a_KZ", r.knee_v, r.knee_a, 2, "knee"),
        ("a_FX", r.foot_v, r.foot_a, 0, "foot"),
        ("a_FZ", r.foot_v, r.foot_a, 2, "foot"),
    ]


def _acceleration_rows(r: Seed001Results) -> list[Finding]:
    """The knee's and the foot's peak accelerations on the sharp cycle."""
    rows = []
    for key, vel, acc, axis, body in _accelerations(r):
        ax = "xz"[axis // 2]
        finite = 1e3 * float(np.abs(acc[:, axis]).max())
        jumps = 1e3 * np.abs(velocity_jumps(r, vel)[:, axis])
        note = (
            "A velocity jump is an impulse, not a finite peak: the paper's finite value needs "
            "a rounded cycle, which the paper does not give."
            if jumps.max() > 1e-6
            else ""
        )
        if axis == 0:
            note += " " + _variant(r, key, 1e-3 * PAPER[key], "mm/s²", 1e3) + " " + _see_fit(r)
        else:
            note += _bound_note(key, "mm/s²")
        rows.append(
            Finding.judge(
                f"{key} = {PAPER[key]:g} mm/s² ({body} {ax}-acceleration)",
                f"On {SHARP}: at most {finite:.4g} mm/s² between the phase changes; at B and "
                f"D the {body}'s {ax}-velocity jumps by "
                + " and ".join(f"{j:.0f}" for j in jumps)
                + " mm/s (impulses)",
                [
                    _value_check(
                        f"the finite peak {key}", finite, key, "mm/s²", ACCEL_REL, "accelerations"
                    )
                ],
                note=note.strip(),
            )
        )
    return rows


def _bound_rows(r: Seed001Results, p: dict) -> list[Finding]:
    """What no trajectory of the paper's size and timing can beat."""
    s = r.settings
    swing = s.t_D - s.t_B
    v_min, a_min = lift_bounds(1e3 * s.step_height, swing)
    how = f"a {1e3 * s.step_height:.0f} mm lift and back in the {swing:.3g} s swing"
    rows = [
        _bound_row(
            f"V_FZ = {PAPER['V_FZ']:g} mm/s is possible on the paper's cycle",
            PAPER["V_FZ"],
            v_min,
            "mm/s",
            how + ": 2 S_H / T_swing",
        ),
        _bound_row(
            f"a_FZ = {PAPER['a_FZ']:g} mm/s² is possible on the paper's cycle",
            PAPER["a_FZ"],
            a_min,
            "mm/s²",
            how + ": 8 S_H / T_swing²",
        ),
    ]
    # the knee rides the thigh's arc: it is lowest at the stroke's middle (its vertical speed
    # zero) and l1 (1 − cos θ1,max) higher at the ends B and D; the swing crosses the middle,
    # and one side of that crossing lasts at most half the swing
    rise = 1e3 * p["dml_l1"] * (1 - np.cos(np.abs(r.theta1).max()))
    half = swing / 2
    rows.append(
        _bound_row(
            f"a_KZ = {PAPER['a_KZ']:g} mm/s² is possible on the paper's cycle",
            PAPER["a_KZ"],
            2 * rise / half**2,
            "mm/s²",
            f"the knee rises {rise:.3g} mm on the thigh's arc from the stroke's "
            f"middle to its end in at most {half:.3g} s: 2 Δz / t²",
        )
    )
    return rows


def _phase_change_row(r: Seed001Results) -> Finding:
    """Whether the actuators' largest torque and force fall at the phase changes B and D.

    Judged on every swept blended cycle (finite everywhere), not on the sharp one (whose
    impulses at B and D are there by construction): a property of any rounding, no tuning.
    """
    j1, jl = _impulses(r)
    bl = r.blended
    span = sorted(bl)
    checks, sharp = [], {}
    for part, name, key, values, unit in (
        ("torque", "τ1", "tau1", r.tau1, "N·m"),
        ("force", "F_L", "F_L", r.F_L, "N"),
    ):
        a = np.abs(values)
        sharp[name] = float((a >= 0.999 * a.max()).mean())
        if not span:
            continue
        pairs = ", ".join(
            f"{1e3 * b:.0f} ms: {bl[b][key + '_BD']:.4g} / {bl[b][key + '_rest']:.4g}" for b in span
        )
        checks.append(
            Check(
                f"on every swept blend, {name}'s largest |value| within the blend window (b/2 "
                f"and two samples) of B or D above its largest elsewhere by more than 1 % "
                f"(near / elsewhere, {unit}: {pairs})",
                all(bl[b][key + "_BD"] > 1.01 * bl[b][key + "_rest"] for b in span),
                part=part,
            )
        )
    measured = (
        f"On {SHARP}: τ1 and F_L are within 0.1 % of their finite peaks over "
        f"{100 * sharp['τ1']:.0f} % and {100 * sharp['F_L']:.0f} % of the cycle (F_L holds "
        f"the foot platform's weight over the whole support); impulses at B and D of "
        f"{j1:.3g} N·m·s (τ1) and {jl:.3g} N·s (F_L); on the blended cycles see the criterion"
    )
    claim = "The actuator torque and force are largest at the phase changes B and D"
    if not checks:
        return Finding.not_judged(
            claim,
            measured,
            "Not judged: no blended cycle was computed (Settings.blends empty); the study "
            "judges the peaks' place on every swept blend, where they are finite.",
        )
    return Finding.judge(
        claim,
        measured,
        checks,
        note="Judged on the blended cycles, at every swept b, so that no blend is chosen: the "
        "sharp cycle's velocity jumps make impulses at B and D by construction, and its "
        "finite F_L is flat over the support.",
    )


def _acceleration_phase_row(r: Seed001Results) -> Finding:
    """Whether the accelerations peak at B and D: reported on the sharp cycle, not judged.

    An axis whose velocity jumps at B and D has its largest acceleration there, as impulses,
    by the cycle's construction; an axis without jumps would be judged by where its finite
    peak falls.
    """
    n = len(r.support)
    changes = np.flatnonzero(r.support != np.roll(r.support, -1))
    t_bd = [float(r.t[(i + 1) % n]) for i in changes]
    period = r.settings.period
    tol = 2 * period / r.settings.samples
    where, finite, jumping = [], [], []
    for key, vel, acc, axis, body in _accelerations(r):
        jumps = np.abs(velocity_jumps(r, vel)[:, axis]) if len(changes) else np.zeros(0)
        if jumps.size and jumps.min() > 1e-6:
            where.append(
                f"{key}: the {body}'s velocity jumps by "
                + " and ".join(f"{1e3 * j:.0f}" for j in jumps)
                + " mm/s (impulses at B and D)"
            )
            jumping.append(key)
            continue
        i = int(np.argmax(np.abs(acc[:, axis])))
        t = float(r.t[i])
        gap = min((abs((t - x + period / 2) % period - period / 2) for x in t_bd), default=np.inf)
        finite.append(key)
        where.append(
            f"{key}: finite, its peak at t = {t:.3f} s, {gap:.3f} s from B or D (two samples: "
            f"{tol:.3f} s)"
        )
    return Finding.not_judged(
        "The knee's and the foot's accelerations are largest at the step phase changes B and "
        "D ('Maximum values are occurring in step phase changes (point B and D) again', Fig. 8)",
        f"On {SHARP}: " + "; ".join(where),
        "Not judged: on the sharp cycle "
        + (
            "every velocity jumps at B and D (its corners), so every acceleration's largest "
            "value is an impulse there by the cycle pinleg chose: it cannot test the claim. "
            if not finite
            else f"the velocities of {', '.join(jumping)} "
            "jump at B and D by the cycle pinleg chose, so their impulses there cannot test "
            "the claim. "
        )
        + "What would test it is the paper's curve (it gives none) or a rounding of the "
        "corners read at every blend, as the actuator row does; the blended variants' "
        "acceleration peaks are in the a_KX and a_FX rows' notes.",
    )


def _see_fit(r: Seed001Results) -> str:
    """A pointer to the cross-prediction row."""
    return (
        "The row 'One rounded cycle fitted to the printed a_KX predicts the other printed "
        "values' (pinleg's variant, not judged) reports what a cycle rounded to the printed "
        "a_KX gives."
        if r.fitted
        else ""
    )


#: What the fitted cycle predicts: (key, label, SI to printed unit, unit, rel, kind).
PREDICTED = (
    ("tau1_max", "tau1", "τ1,max", 1.0, "N·m", ACCEL_REL, "inertial loads"),
    ("FL_max_N", "F_L", "F_L,max", 1.0, "N", ACCEL_REL, "inertial loads"),
    ("V_KX", "V_KX", "V_KX", 1e3, "mm/s", SPEED_REL, "speeds"),
    ("V_FX", "V_FX", "V_FX", 1e3, "mm/s", SPEED_REL, "speeds"),
    ("V_KZ", "V_KZ", "V_KZ", 1e3, "mm/s", SPEED_REL, "speeds"),
    ("V_FZ", "V_FZ", "V_FZ", 1e3, "mm/s", SPEED_REL, "speeds"),
    ("a_KZ", "a_KZ", "a_KZ", 1e3, "mm/s²", ACCEL_REL, "accelerations"),
    ("a_FZ", "a_FZ", "a_FZ", 1e3, "mm/s²", ACCEL_REL, "accelerations"),
)


def _fit_row(r: Seed001Results) -> Finding:
    """The blend fitted to the printed a_KX and what it predicts there (pinleg's variant).

    Not judged: the construct is pinleg's, not the paper's, and its cycle is not the
    paper's (the blend shrinks the step and the lift).
    """
    claim = (
        "One rounded cycle fitted to the printed a_KX predicts the other printed values "
        "(pinleg's variant, not a claim of the paper)"
    )
    fit = r.fitted
    if not fit:
        return Finding.not_judged(
            claim,
            "No blended cycle fitted (no swept blend brackets the paper's a_KX)",
            "Not judged: pinleg's variant, not a claim of the paper; and the swept blends do "
            "not reach the paper's a_KX, so no cycle is fitted.",
        )
    held = {
        label: _value_check(f"the predicted {label}", scale * fit[peak], key, unit, rel, kind).holds
        for key, peak, label, scale, unit, rel, kind in PREDICTED
    }
    inside = [k for k, ok in held.items() if ok]
    outside = [k for k, ok in held.items() if not ok]
    return Finding.not_judged(
        claim,
        f"pinleg's variant: the ovoid cycle with its corners at B and D blended over b (C², "
        f"LegGait.blend), b fitted to the paper's a_KX = {PAPER['a_KX']:g} mm/s²: b = "
        f"{1e3 * fit['blend']:.0f} ms (its a_KX {1e3 * fit['a_KX']:.4g} mm/s²), a cycle whose "
        f"step shrinks to {1e3 * fit['step']:.0f} mm and lift to {1e3 * fit['lift']:.0f} mm "
        f"(the sharp cycle's {1e3 * r.settings.step_length:.0f} and "
        f"{1e3 * r.settings.step_height:.0f}); there it gives "
        + ", ".join(
            f"{label} {scale * fit[peak]:.4g} {unit}"
            for _, peak, label, scale, unit, _, _ in PREDICTED
        )
        + " (within the value rows' tolerance of the paper's: "
        + (", ".join(inside) or "none")
        + "; outside: "
        + (", ".join(outside) or "none")
        + ")",
        "Not judged: the fit is pinleg's construct, not a claim of the paper (the paper "
        "states one cycle, Table 1's 200 × 50 mm step, S_L = 200 mm and S_H = 50 mm), and "
        f"the blend that reaches the printed a_KX shrinks that cycle to "
        f"{1e3 * fit['step']:.0f} × {1e3 * fit['lift']:.0f} mm, so it is not the paper's "
        "cycle; its numbers show what rounding the corners would do. a_KX is fitted "
        "because the blend sets it alone (its peak is 2 Δv / b, the x-speed's jump at B "
        "and D over the blend, with no masses); a_FX equals it (the identity row). V_FZ, "
        "a_FZ and a_KZ cannot agree on any trajectory (the 'is possible on the paper's "
        "cycle' rows).",
    )


def _translation_row(r: Seed001Results) -> Finding:
    """The foot platform's orientation along the cycle."""
    rot = r.foot_rotation
    return Finding.judge(
        "The foot (moving platform) has pure translational motion (UU link and cable "
        "parallelograms)",
        f"On {SHARP}, {len(r.t)} samples: the foot platform turns by at most {rot:.2g} rad "
        f"from its orientation at the first sample, while the thigh swings by "
        f"{np.degrees(np.ptp(r.theta1)):.3g}°",
        [_numeric_zero("rotation", rot, "rad")],
        note="Only the sagittal cycle is exercised (θ2 = 0): it tests the parallelogram that "
        "carries θ1's swing, not the one for θ2.",
    )


def _anchor_row(p: dict) -> Finding:
    """d_UH = d_UK: the cable anchors about the hip's and the knee's U-joints."""
    leg = load(ROBOT)
    model, data = leg.model, leg.model.createData()
    pin.forwardKinematics(model, data, leg.q0)
    hip = data.oMi[model.getJointId("theta1")].translation
    knee = data.oMi[model.getJointId("knee_u1")].translation
    gaps, d_uh, d_uk, lengths = [], [], [], []
    for cm in leg.constraint_models:
        # the cable: a U-joint on the hip (its chain's root), its far end closed on the knee
        root = data.oMi[model.parents[cm.joint1_id]].translation
        end = data.oMi[cm.joint1_id].act(cm.joint1_placement).translation
        a_k = data.oMi[cm.joint2_id].act(cm.joint2_placement).translation
        u_h, u_k = root - hip, a_k - knee
        d_uh.append(float(np.linalg.norm(u_h)))
        d_uk.append(float(np.linalg.norm(u_k)))
        gaps.append(float(np.linalg.norm(u_h - u_k)))
        lengths.append(float(np.linalg.norm(end - root)))
    gap = max(gaps)
    long = max(abs(x - p["dml_l1"]) for x in lengths)
    return Finding.not_judged(
        "d_UH = d_UK (cable anchors about the hip's and the knee's U-joints)",
        f"pinleg's model, {len(gaps)} cables: d_UH {1e3 * min(d_uh):.4g}-{1e3 * max(d_uh):.4g} "
        f"mm, d_UK {1e3 * min(d_uk):.4g}-{1e3 * max(d_uk):.4g} mm (Table 2's d_u = "
        f"{1e3 * p['dml_du']:.4g} mm), the offsets equal as vectors to {gap:.2g} m; cable "
        f"lengths {1e3 * min(lengths):.4g}-{1e3 * max(lengths):.4g} mm (c_l = "
        f"{1e3 * p['dml_cl']:.4g}, l1 = {1e3 * p['dml_l1']:.4g} mm, to {long:.2g} m)",
        "Not judged: Table 2 prints one offset d_u for both ends, and pinleg's model is "
        "built from it, so the equality is the paper's data, not a result (the numbers above "
        "check the model's construction: a parallelogram whose other sides are the thigh). "
        "What the equality is for, constant cable lengths and so a platform that only "
        "translates, is judged in the pure translation row.",
    )


def _height_row(r: Seed001Results, p: dict) -> Finding:
    """H = 351 mm = l1 + l2 (Table 2), and the foot at A."""
    i_a = int(np.argmin(np.abs((r.t + 0.5) % 1.0 - 0.5)))  # the sample at A (t = 0)
    z_a = -float(r.foot[i_a, 2]) if len(r.foot) else float("nan")
    s_a = float(r.s[i_a])
    total = p["dml_l1"] + p["dml_l2"]
    return Finding.judge(
        "H = 351 mm = l1 + l2 (Table 2; Table 1's 351 mm height)",
        f"Table 2: l1 + l2 = {1e3 * p['dml_l1']:.4g} + {1e3 * p['dml_l2']:.4g} = "
        f"{1e3 * total:.4g} mm, H = {1e3 * p['dml_H']:.4g} mm; on {SHARP}, at A (t = "
        f"{r.t[i_a]:.3g} s) the foot point is {1e3 * z_a:.4g} mm below the hip with s = "
        f"{1e3 * s_a:.2g} mm",
        [
            Check(
                f"Table 2's l1 + l2 {1e3 * total:.4g} mm equals its H {1e3 * p['dml_H']:.4g} mm "
                "to 0.5 mm (half its last printed digit)",
                bool(abs(total - p["dml_H"]) <= 5e-4),
                part="Table 2",
            ),
            Check(
                f"pinleg's foot at A {1e3 * z_a:.4g} mm below the hip within 0.5 mm of H and "
                f"s = {1e3 * s_a:.2g} mm within 0.5 mm of 0",
                bool(abs(z_a - p["dml_H"]) <= 5e-4 and abs(s_a) <= 5e-4),
                part="pinleg's leg",
            ),
        ],
    )


def _identity_row(r: Seed001Results) -> Finding:
    """V_KX = V_FX and a_KX = a_FX all along the cycle (only z motion between them)."""
    dv = 1e3 * float(np.abs(r.knee_v[:, 0] - r.foot_v[:, 0]).max())
    da = 1e3 * float(np.abs(r.knee_a[:, 0] - r.foot_a[:, 0]).max())
    dj = 1e3 * float(
        np.abs(velocity_jumps(r, r.knee_v)[:, 0] - velocity_jumps(r, r.foot_v)[:, 0]).max()
    )
    tol = 1e3 * NUMERIC
    return Finding.judge(
        "V_KX = V_FX and a_KX = a_FX (only z motion between the knee and the foot)",
        f"On {SHARP}, {len(r.t)} samples: the knee's and the foot's x-velocities differ by at "
        f"most {dv:.2g} mm/s, their finite x-accelerations by {da:.2g} mm/s², their "
        f"x-velocity jumps at B and D by {dj:.2g} mm/s",
        [
            Check(
                f"the largest x-velocity difference {dv:.2g} mm/s at most {tol:g} mm/s",
                bool(dv <= tol),
                part="velocity",
            ),
            Check(
                f"the largest finite x-acceleration difference {da:.2g} mm/s² and jump "
                f"difference {dj:.2g} mm/s at most {tol:g}",
                bool(da <= tol and dj <= tol),
                part="acceleration",
            ),
        ],
        note="The paper's printed equal values (611, 6669) follow; the tolerance is the "
        "assembly's numerical zero.",
    )


def _timing_row(r: Seed001Results) -> Finding:
    """The cycle's points A, B, C, D at the paper's printed times."""
    s = r.settings
    n = len(r.support)
    sw = ~r.support
    lift_off = [i for i in range(n) if sw[i] and r.support[i - 1]]
    touch = [i for i in range(n) if r.support[i] and sw[i - 1]]
    # the samples on either side of a change share its time: take the change's time
    t_b = float(r.t[lift_off[0]]) if lift_off else float("nan")
    t_d = float(r.t[touch[0]]) if touch else float("nan")
    t_c = float(r.t[int(np.argmax(r.foot[:, 2]))]) if len(r.foot) else float("nan")
    i_a = int(np.argmin(np.abs(r.foot[:, 0]) + 1e3 * sw)) if len(r.foot) else 0
    t_a = float((r.t[i_a] + 0.5) % s.period - 0.5)
    dt = s.period / s.samples
    tol = max(0.01, dt / 2)
    checks = [
        Check(
            f"{name} ({what}) at {t:.3g} s within {tol:.3g} s of the printed {printed:g} s",
            bool(np.isfinite(t) and abs(t - printed) <= tol),
            part=name,
        )
        for name, what, t, printed in (
            ("A", "the foot below the hip, mid-support", t_a, 0.0),
            ("B", "lift-off", t_b, 0.33),
            ("C", "the lift's apex", t_c, 0.5),
            ("D", "touchdown", t_d, 0.66),
        )
    ]
    return Finding.not_judged(
        "Points A (t = 0 s), B (0.33 s), C (0.5 s), D (0.66 s) of the 1 s cycle",
        f"On {SHARP}, {n} samples: A at {t_a:.3g} s, B (lift-off) at {t_b:.3g} s, C (apex) "
        f"at {t_c:.3g} s, D (touchdown) at {t_d:.3g} s; each within one printed digit "
        f"({tol:.3g} s) of the paper's: "
        + (
            "yes"
            if all(c.holds for c in checks)
            else "no, " + ", ".join(c.part for c in checks if not c.holds)
        ),
        "Not judged: the times are pinleg's input, not a result. pinleg builds the cycle "
        "from them: B and D at thirds of the 1 s period (the paper's 0.33 and 0.66 s, 0.66 "
        "truncating 2/3), C at the middle of the swing, and A read as mid-support with the "
        "foot below the hip (pinleg's reading: the paper marks A on its figure only); the "
        "numbers above confirm the construction, every value row is judged on this cycle.",
    )


def findings(r: Seed001Results) -> list[Finding]:
    """The findings table from the computed arrays and the paper's printed numbers.

    The value rows are judged on the sharp ovoid cycle, the swept blended cycles reported in
    their notes (their blend time is a free parameter the paper does not give); the
    cross-prediction row on the blend fitted to a_KX, the phase-change row on every swept
    blend.
    """
    p = parameters(ROBOT)
    return [
        _weight_row(p),
        _theta2_row(r),
        _ik_row(r),
        _translation_row(r),
        _anchor_row(p),
        _height_row(r, p),
        _timing_row(r),
        _theta_row(r, p),
        _stroke_row(r, p),
        _tau1_row(r),
        _force_row(r, p),
        _reaction_row(r, p),
        *_velocity_rows(r),
        *_acceleration_rows(r),
        *_bound_rows(r, p),
        _identity_row(r),
        _fit_row(r),
        _phase_change_row(r),
        _acceleration_phase_row(r),
    ]


def write(r: Seed001Results, out: Path) -> list[Path]:
    """Figures, data and the findings table into ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    # three steps, as the paper shows (the cycle is periodic: the computed step, repeated)
    steps = 3
    one = np.argsort(r.t, kind="stable")
    order = np.tile(one, steps)
    t = np.concatenate([r.t[one] + k * r.settings.period for k in range(steps)])
    files: list[Path] = []
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.5))
    ax[0].plot(t, np.degrees(r.theta1[order]), label="θ1")
    ax[0].plot(t, np.degrees(r.theta2[order]), label="θ2")
    ax[0].set_ylabel("[deg]")
    ax[0].legend()
    ax[1].plot(t, 1e3 * r.s[order])
    ax[1].set_ylabel("s [mm]")
    ax[2].plot(t, r.tau1[order], label="τ1 [N·m]")
    ax[2].plot(t, r.F_L[order], label="F_L [N]")
    ax[2].legend()
    for a in ax:
        a.set_xlabel("t [s] (A at 0, B 0.33, C 0.5, D 0.66 in each step)")
    save_figure(fig, out / "actuators.png", files)
    fig, ax = plt.subplots(1, 2, figsize=(11, 3.5))
    for name, v in r.reactions.items():
        ax[0].plot(t, np.linalg.norm(v[order], axis=1), label=name)
    ax[0].set_ylabel("|reaction| [N]")
    ax[0].legend()
    ax[1].plot(t, 1e3 * r.knee_v[order, 0], label="V_KX")
    ax[1].plot(t, 1e3 * r.knee_v[order, 2], label="V_KZ")
    ax[1].plot(t, 1e3 * r.foot_v[order, 2], label="V_FZ")
    ax[1].set_ylabel("[mm/s]")
    ax[1].legend()
    for a in ax:
        a.set_xlabel("t [s]")
    save_figure(fig, out / "reactions_velocities.png", files)
    if r.blended:  # the blended cycles' peaks against the paper's values
        fig, ax = plt.subplots(1, 2, figsize=(11, 3.5))
        span = np.array(sorted(r.blended))
        for key, color in (("a_KX", "C0"), ("a_FX", "C1"), ("a_FZ", "C2")):
            ax[0].loglog(
                1e3 * span, [1e3 * r.blended[b][key] for b in span], "o-", color=color, label=key
            )
            ax[0].axhline(PAPER[key], color=color, ls="--", lw=0.8)
        ax[0].set_xlabel("corner blend at B and D [ms]")
        ax[0].set_ylabel("peak [mm/s²] (dashed: the paper)")
        ax[0].legend()
        ax[1].semilogx(1e3 * span, [r.blended[b]["tau1"] for b in span], "o-", label="τ1 peak")
        ax[1].axhline(PAPER["tau1_max"], color="k", ls="--", lw=0.8, label="the paper (as N·m)")
        ax[1].axhline(
            float(np.abs(r.static_tau1).max()),
            color="C3",
            ls=":",
            lw=0.8,
            label="static at the stroke ends",
        )
        ax[1].set_xlabel("corner blend at B and D [ms]")
        ax[1].set_ylabel("[N·m]")
        ax[1].legend(fontsize=7)
        save_figure(fig, out / "blends.png", files)
    arrays = dict(
        t=r.t,
        theta1=r.theta1,
        theta2=r.theta2,
        s=r.s,
        tau1=r.tau1,
        tau2=r.tau2,
        F_L=r.F_L,
        knee_v=r.knee_v,
        knee_a=r.knee_a,
        foot_v=r.foot_v,
        foot_a=r.foot_a,
        **{f"reaction {k}": v for k, v in r.reactions.items()},
    )
    return save_results(out, "seed001", arrays, r.findings, files)


def animation(r: Seed001Results) -> Animation | None:
    """One sharp ovoid cycle of the leg in the air, with its actuator forces."""
    return None if r.cycle is None else gait_animation(ROBOT, r.cycle)


STUDY = Study(
    "seed001",
    "001",
    ROBOT,
    *describe(__doc__),
    settings=Settings,
    run=run,
    write=write,
    findings=lambda r: r.findings,
    animation=animation,
)
