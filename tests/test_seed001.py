"""The seed 001 study (Demirel leg, ovoid cycle)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pinleg import studies
from pinleg.app import cli
from pinleg.model.registry import parameters
from pinleg.studies import seed001


@pytest.fixture(scope="module")
def quick():
    return studies.results("seed001", quick=True)


def test_theta1_swing_is_arcsin_of_the_stroke(quick):
    """Δθ1 equals arcsin(x_max / l1) to 1e-9 (Eq. 2 at the ends of the stroke)."""
    l1 = parameters("demirel_leg")["dml_l1"]
    x_max = quick.settings.step_length / 2
    assert np.abs(quick.theta1).max() == pytest.approx(np.arcsin(x_max / l1), abs=1e-9)
    assert np.abs(quick.theta2).max() <= 1e-12  # actuator B does not move
    assert quick.eq23_error <= 1e-9  # pinleg's θ1 and s are the paper's Eq. 2-3


def test_motion_and_loads_are_physical(quick):
    support = quick.support
    assert np.abs(quick.foot_v[support, 2]).max() < 1e-9  # the support segment is straight
    assert np.allclose(quick.foot_v[support, 0], -0.3, atol=1e-9)  # S_L over 2/3 s, backwards
    # the knee platform translates with the foot in x (pure translation, seed 001)
    assert np.allclose(quick.knee_v[:, 0], quick.foot_v[:, 0], atol=1e-9)
    # hanging in the air, the linear actuator holds the foot platform's weight at rest
    m_f = parameters("demirel_leg")["dml_mF"]
    assert np.abs(quick.F_L[support]).min() == pytest.approx(m_f * 9.81, rel=0.01)


def row(results, key):
    """The findings row whose claim holds ``key``, recomputed from ``results``."""
    return next(f for f in seed001.findings(results) if key in f.claim)


def test_findings_cover_the_papers_numbers(quick):
    claims = " ".join(f.claim for f in quick.findings)
    for key in (
        "Weight",
        "θ2 = 0",
        "Eq. 2-3",
        "Δθ1",
        "Δs",
        "τ1,max",
        "F_L,max",
        "reactions",
        "V_KX",
        "V_KZ",
        "a_KX",
        "a_KZ =",
        "V_FZ",
        "a_FZ",
        "pure translational motion",
        "d_UH = d_UK",
        "H = 351 mm = l1 + l2",
        "V_KX = V_FX and a_KX = a_FX",
        "Points A (t = 0 s), B (0.33 s), C (0.5 s), D (0.66 s)",
        "One rounded cycle fitted to the printed a_KX",
    ):
        assert key in claims
    theta = next(f for f in quick.findings if f.claim.startswith("Δθ1"))
    assert f"{np.degrees(np.abs(quick.theta1).max()):.4g}" in theta.measured
    # every row is judged on the sharp cycle, and says so
    for f in quick.findings:
        if not any(k in f.claim for k in ("possible on", "Weight", "d_UH", "One rounded")):
            assert "sharp ovoid cycle" in f.measured, f.claim


def test_the_weight_the_kinematics_and_theta2_rows_can_fail(quick):
    import dataclasses

    # one-sided (Table 3 lacks m_L): its parts and pinleg's cables, 0.747 kg, at most
    # the paper's 0.75 kg + 0.005 kg
    assert row(quick, "Weight").verdict == "agree"
    assert "0.747 kg" in row(quick, "Weight").measured
    assert "a lower bound: no m_L" in row(quick, "Weight").why
    p = dict(parameters(seed001.ROBOT))
    p["dml_mH"] += 0.007  # 0.754 kg: still at most 0.755 kg
    assert seed001._weight_row(p).verdict == "agree"
    p["dml_mH"] += 0.002  # 0.756 kg: more than Table 1's total
    assert seed001._weight_row(p).verdict == "disagree"
    assert row(quick, "Eq. 2-3").verdict == "agree"
    assert row(dataclasses.replace(quick, eq23_error=1e-6), "Eq. 2-3").verdict == "disagree"
    assert row(quick, "θ2 = 0").verdict == "agree"
    moved = dataclasses.replace(quick, theta2=quick.theta2 + 1e-3)
    assert row(moved, "θ2 = 0").verdict == "disagree"


def test_the_value_rows_follow_the_printed_precision(quick):
    """A value agrees within half its printed digit or the printed timing's share (3 % for
    speeds, 6 % for accelerations and loads), and disagrees past it: no looser band."""
    import dataclasses

    assert row(quick, "V_KX").verdict == "agree"  # 600 against 611 mm/s: 1.8 %
    for scale, verdict in ((0.611 / 0.6 * 1.02, "agree"), (0.611 / 0.6 * 1.05, "disagree")):
        kv = quick.knee_v * np.array([scale, 1.0, 1.0])
        assert row(dataclasses.replace(quick, knee_v=kv), "V_KX").verdict == verdict
    # the reactions (one part per joint) are judged on the split with the cables taut at
    # their least tension (hips A and B off by more than 0.5 N, the knee within): the
    # minimum-norm split is reported, so scaling it decides nothing
    assert row(quick, "reactions").verdict == "partly"

    def reactions(peak):  # each joint's minimum-norm reaction scaled to peak at ``peak`` N
        return {k: peak * v / np.linalg.norm(v, axis=1).max() for k, v in quick.reactions.items()}

    for peak in (5.4, 6.0, 6.6):
        got = row(dataclasses.replace(quick, reactions=reactions(peak)), "reactions").verdict
        assert got == "partly", peak
    assert row(quick, "Δθ1").verdict == "disagree"  # 45.6° against 42°


def test_the_reaction_range_holds_the_minimum_norm_split(quick):
    """pinleg's split is admissible (no cable pushes): its peaks are in the ranges."""
    rr = quick.reaction_ranges
    assert rr.modes == 2  # four cables, two redundant rows (rank 10 of 12)
    assert len(rr.index) == len(quick.t)  # every sample of the cycle
    assert rr.split_tension.min() >= seed001.TAUT
    for name, v in quick.reactions.items():
        lo, hi = rr.peak_range(name)
        peak = float(np.linalg.norm(v, axis=1).max())
        assert 0.5 < lo < peak - 0.5 and hi == np.inf, name  # a real range: 4.75-inf N...
        # the cables just taut: the minimum-norm split, whose cables carry no tension
        assert rr.at_least_tension[name].max() == pytest.approx(peak, abs=1e-6)
    # hip A minus hip B: the hip's cross (12 g) at most, whatever the tensions
    assert rr.least["hip A"] - rr.least["hip B"] == pytest.approx(0.0, abs=0.2)
    assert np.all(rr.least["hip A"] >= rr.least["hip B"] - 1e-9)


def test_the_reconstructed_split_satisfies_the_dynamics(quick):
    """At the sample of hip A's largest least reaction, the split that gives it is taut and
    produces the same actuator forces and accelerations as pinleg's split."""
    import pinocchio as pin

    from pinleg import dynamics, kinematics
    from pinleg.model.loader import load

    leg = load(seed001.ROBOT)
    rr, res = quick.reaction_ranges, quick.cycle
    i = int(rr.index[np.argmax(rr.least["hip A"])])
    q, v, a = res.q[i], res.v[i], res.a[i]
    sp = seed001.cable_splits(leg, q, v, a)
    r0, d = sp.reactions["hip A"], sp.reaction_modes["hip A"]
    least, alpha = seed001.least_reaction(r0, d, sp.tension, sp.tension_modes)
    assert least == pytest.approx(rr.least["hip A"].max(), abs=1e-9)
    assert least < np.linalg.norm(r0) - 1.0  # a different split: the cables pre-tensioned
    lam = sp.loop_forces + sp.modes @ alpha
    tension = sp.tension + sp.tension_modes @ alpha
    assert tension.min() >= 1.5 * seed001.TAUT and tension.max() > 0.1  # taut, pulling
    # the tensions from the forces directly: the knee's pull along each cable
    data = leg.model.createData()
    pin.forwardKinematics(leg.model, data, q)
    for k, loop in enumerate(leg.closures):
        end = (data.oMi[loop.joint1] * loop.placement1).translation
        axis = end - data.oMi[loop.joint1].translation
        assert lam[3 * k : 3 * k + 3] @ axis / np.linalg.norm(axis) == pytest.approx(tension[k])
    # the same generalized forces: M a + h = S τ_act + Jᵀ λ with pinleg's τ_act
    idy = dynamics.inverse_dynamics(leg, q, v, a, joint_forces=True)
    jac = kinematics.loop_jacobian(leg, q)
    tau = np.zeros(leg.nv)
    tau[leg.actuated_v] = idy.tau_act
    m = pin.crba(leg.model, data, q)
    m = np.triu(m) + np.triu(m, 1).T
    h = pin.nonLinearEffects(leg.model, data, q, v)
    assert np.abs(jac.T @ lam - jac.T @ sp.loop_forces).max() < 1e-9
    a_rec = np.linalg.solve(m, tau + jac.T @ lam - h)
    assert np.abs(a_rec - a).max() < 1e-6 * max(1.0, np.abs(a).max())
    # the reactions of the new split, by RNEA with its loop forces
    tree = seed001._tree_reactions(leg, data, q, v, a, lam)
    jid = leg.model.getJointId("theta1")
    assert np.linalg.norm(tree[jid - 1]) == pytest.approx(least, abs=1e-9)
    # ... which for pinleg's split are inverse_dynamics's joint forces
    tree0 = seed001._tree_reactions(leg, data, q, v, a, sp.loop_forces)
    pin.forwardKinematics(leg.model, data, q)
    for j in range(1, leg.model.njoints):
        jf = data.oMi[j].rotation @ idy.joint_forces[j - 1][:3]
        assert np.allclose(tree0[j - 1], jf, atol=1e-9)


def test_the_reaction_extremes_on_a_known_polytope():
    """Bounded and unbounded admissible tensions, by hand: one mode, |r| = |1 + α|."""
    r0, d = np.array([1.0, 0.0, 0.0]), np.array([[1.0], [0.0], [0.0]])
    t0, c = np.array([0.0, 1.0]), np.array([[1.0], [-1.0]])  # 0 ≤ α ≤ 1
    least, alpha = seed001.least_reaction(r0, d, t0, c)
    assert least == pytest.approx(1.0, abs=1e-6) and alpha[0] == pytest.approx(0.0, abs=1e-6)
    assert seed001.largest_reaction(r0, d, t0, c) == pytest.approx(2.0, abs=1e-6)
    assert seed001.least_tension(t0, c)[0] == pytest.approx(0.0, abs=1e-9)  # sum: constant
    assert seed001.largest_reaction(r0, d, t0[:1], c[:1]) == np.inf  # α ≥ 0 only
    t_bad = np.array([-1.0, -1.0])  # α ≥ 1 and α ≤ -1: no cable taut split
    assert seed001.least_tension(t_bad, c) is None
    assert np.isnan(seed001.least_reaction(r0, d, t_bad, c)[0])
    # with r0 = -2: the least |r| is inside the range, at α = 1 (the bound)
    least, alpha = seed001.least_reaction(-2 * r0, d, t0, c)
    assert least == pytest.approx(1.0, abs=1e-6) and alpha[0] == pytest.approx(1.0, abs=1e-6)


def test_the_reaction_row_moves_with_the_taut_split(quick, monkeypatch):
    """Each joint agrees while its peak with the cables taut at their least tension is
    within 0.5 N of the paper's 6 N, disagrees past it; the admissible range (no upper end)
    is context: a paper value far above every taut peak disagrees though it is in it."""
    rr = quick.reaction_ranges
    slack = {name: float(rr.at_least_tension[name].max()) for name in seed001.JOINTS}
    assert slack["hip A"] - 6.0 > 0.5 and slack["hip B"] - 6.0 > 0.5
    assert abs(slack["knee U1"] - 6.0) <= 0.5
    r = row(quick, "reactions")
    assert {c.part: c.holds for c in r.checks} == {"hip A": False, "hip B": False, "knee U1": True}
    assert "Context, not the criterion" in r.measured and "to unbounded" in r.measured

    def scaled(peaks):  # each joint's taut-split reaction scaled to peak at peaks[joint] N
        at = {k: peaks[k] * v / v.max() for k, v in rr.at_least_tension.items()}
        return dataclasses.replace(
            quick, reaction_ranges=dataclasses.replace(rr, at_least_tension=at)
        )

    every = dict.fromkeys(seed001.JOINTS, 6.0)
    assert row(scaled(every), "reactions").verdict == "agree"
    assert row(scaled({**every, "hip A": 6.45}), "reactions").verdict == "agree"
    assert row(scaled({**every, "hip A": 6.55}), "reactions").verdict == "partly"
    assert row(scaled(dict.fromkeys(seed001.JOINTS, 7.0)), "reactions").verdict == "disagree"
    nan = {**every, "knee U1": float("nan")}  # no taut split: that part fails
    assert row(scaled(nan), "reactions").verdict == "partly"
    monkeypatch.setitem(seed001.PAPER, "reaction_N", 50.0)  # in every range, far off
    assert row(quick, "reactions").verdict == "disagree"
    monkeypatch.setitem(seed001.PAPER, "reaction_N", 6.0)
    none = dataclasses.replace(quick, reaction_ranges=None)
    assert row(none, "reactions").verdict == "n/a"


def test_cli_study_seed001(tmp_path, capsys):
    assert cli.main(["study", "seed001", "--quick", "--out", str(tmp_path)]) == 0
    for name in ("actuators.png", "reactions_velocities.png", "findings.md", "seed001.npz"):
        assert (tmp_path / name).stat().st_size > 0
    assert "V_KX" in capsys.readouterr().out


def test_the_lift_bounds_are_reached_and_decide_their_rows():
    """2 h/T and 8 h/T²: a parabolic lift reaches the acceleration bound and no lift beats
    either; a printed value under its bound disagrees, one over it agrees."""
    h, T = 0.05, 1 / 3
    v_min, a_min = seed001.lift_bounds(h, T)
    assert (v_min, a_min) == pytest.approx((0.3, 3.6))
    t = np.linspace(0, T, 2001)
    z = 4 * h * (t / T) * (1 - t / T)  # the parabola: constant acceleration 8 h / T²
    assert np.abs(np.gradient(np.gradient(z, t), t)[5:-5]).max() == pytest.approx(a_min, rel=1e-6)
    zc = h * np.sin(np.pi * t / T)  # a half sine, another lift: above both bounds
    assert np.abs(np.gradient(zc, t)).max() >= v_min
    assert np.abs(np.gradient(np.gradient(zc, t), t)).max() >= a_min
    assert seed001._bound_row("x", 204.0, 300.0, "mm/s", "how").verdict == "disagree"
    assert seed001._bound_row("x", 400.0, 300.0, "mm/s", "how").verdict == "agree"


def test_the_rows_are_judged_on_the_sharp_cycle_and_the_blends_are_a_variant(quick):
    """Issue 14, then the sharp-cycle rule: the blended (C²) cycles' peaks are reported in
    the notes with their step and lift, and decide no verdict; the sharp cycle's finite
    values do."""
    import dataclasses

    bl = quick.blended
    assert sorted(bl) == list(quick.settings.blends)
    # 2 Δv / blend: the x-speed jumps from −S_L/(2/3 s) to S_L/(1/3 s) at B
    s = quick.settings
    dv = s.step_length / (s.t_D - s.t_B) + s.step_length / (1 - (s.t_D - s.t_B))
    for b, peaks in bl.items():
        assert peaks["a_FX"] == pytest.approx(2 * dv / b, rel=1e-3)
    # the blend rounds the corners: it shortens the step and the lift
    steps = [bl[b]["step"] for b in sorted(bl)]
    assert all(x > y for x, y in zip(steps, steps[1:], strict=False))
    assert steps[0] < s.step_length and max(bl[b]["lift"] for b in bl) < s.step_height
    # the sharp cycle: the x-velocity jumps by Δv at B and D, its finite x-acceleration is 0
    jumps = seed001.velocity_jumps(quick, quick.foot_v)
    assert np.abs(jumps[:, 0]) == pytest.approx([dv, dv])
    a_fx = row(quick, "a_FX =")
    assert a_fx.verdict == "disagree"
    assert "not agreement" in a_fx.why and "step shrinks to" in a_fx.why  # the variant
    # the sharp cycle's vertical values are judged on it, as every value row is; the
    # trajectory-free bounds judge them again with no chosen curve
    for key in ("a_FZ =", "a_KZ =", "V_FZ ="):
        assert row(quick, key).verdict == "disagree" and row(quick, key).checks
        assert "possible on the paper's cycle" in row(quick, key).why
    fa = quick.foot_a.copy()
    fa[:, 2] = np.clip(fa[:, 2], -2.044, 2.044)  # the paper's a_FZ as the finite peak
    assert row(dataclasses.replace(quick, foot_a=fa), "a_FZ =").verdict == "agree"
    assert row(quick, "a_FZ = 2044 mm/s² is possible").verdict == "disagree"
    # a finite peak at the paper's value on the sharp cycle agrees, within 6 %
    for factor, verdict in ((1.03, "agree"), (1.10, "disagree")):
        fa = quick.foot_a.copy()
        fa[0, 0] = factor * 6.669
        assert row(dataclasses.replace(quick, foot_a=fa), "a_FX =").verdict == verdict
    # the blends decide nothing: any blended peaks leave the verdicts as they are
    scaled = {b: {k: 10 * v for k, v in p.items()} for b, p in bl.items()}
    replaced = dataclasses.replace(quick, blended=scaled)
    for key in ("a_KX =", "a_FX =", "τ1,max", "F_L,max"):
        assert row(replaced, key).verdict == row(quick, key).verdict
    # τ1: the static load at the stroke ends is the issue's 0.431 N·m (Table 3's masses); the
    # sharp cycle's 0.607 N·m disagrees with 0.271 N·m; a τ1 peaking at 0.271 agrees
    assert np.abs(quick.static_tau1).max() == pytest.approx(0.431, abs=0.005)
    assert row(quick, "τ1,max").verdict == "disagree"
    # the static load is no lower bound: the blended cycles peak below it
    assert "no lower bound" in row(quick, "τ1,max").why
    assert min(p["tau1"] for p in bl.values()) < np.abs(quick.static_tau1).max()
    tau1 = quick.tau1 * 0.271 / np.abs(quick.tau1).max()
    assert row(dataclasses.replace(quick, tau1=tau1), "τ1,max").verdict == "agree"
    assert seed001.STUDY.animation(quick).robot == "demirel_leg"


def test_the_phase_change_row_is_judged_on_every_swept_blend(quick):
    """Two parts, each required at every swept blend: τ1 and F_L peak within the blend
    window of B or D (both hold); one blend with a peak elsewhere fails its part."""
    import dataclasses

    key = "actuator torque and force are largest"
    assert row(quick, key).verdict == "agree"
    b0 = sorted(quick.blended)[0]

    def moved(name):  # one blend's peak of ``name`` moved away from B and D
        bl = {b: dict(p) for b, p in quick.blended.items()}
        bl[b0][name + "_rest"] = 2 * bl[b0][name + "_BD"]
        return dataclasses.replace(quick, blended=bl)

    assert row(moved("F_L"), key).verdict == "partly"
    assert row(moved("tau1"), key).verdict == "partly"
    both = moved("tau1")
    both.blended[b0]["F_L_rest"] = 2 * both.blended[b0]["F_L_BD"]
    assert row(both, key).verdict == "disagree"
    # the sharp cycle decides nothing here: its F_L plateau leaves the verdict as it is
    assert row(dataclasses.replace(quick, F_L=0 * quick.F_L + 1.0), key).verdict == "agree"


def test_the_blend_fitted_to_a_kx_is_a_variant_not_judged(quick):
    """The blend fitted to the printed a_KX (2 Δv / b) is pinleg's construct, and it
    shrinks the cycle: not judged, its numbers in the measured text, from the results."""
    import dataclasses

    fit = quick.fitted
    assert 1e3 * fit["a_KX"] == pytest.approx(seed001.PAPER["a_KX"], rel=1e-3)
    assert fit["blend"] == pytest.approx(0.27, abs=0.005)
    key = "One rounded cycle fitted"
    r = row(quick, key)
    assert r.verdict == "n/a" and r.why.startswith("Not judged") and not r.checks
    assert "pinleg's variant" in r.claim and "pinleg's variant" in r.measured
    assert "step shrinks to 167 mm" in r.measured and "167 × 45 mm" in r.why
    assert "τ1,max 0.2" in r.measured
    high = dataclasses.replace(quick, fitted={**fit, "tau1": 1.1 * 0.271})
    moved = row(high, key)
    assert moved.verdict == "n/a" and f"τ1,max {1.1 * 0.271:.4g} N·m" in moved.measured
    assert row(dataclasses.replace(quick, fitted={}), key).verdict == "n/a"


def test_the_geometry_rows_can_fail(quick):
    """Pure translation, V_KX = V_FX / a_KX = a_FX, the timing and H = l1 + l2."""
    import dataclasses

    assert quick.foot_rotation <= 1e-10
    key = "pure translational motion"
    assert row(quick, key).verdict == "agree"
    assert row(dataclasses.replace(quick, foot_rotation=1e-3), key).verdict == "disagree"
    key = "V_KX = V_FX and a_KX = a_FX"
    assert row(quick, key).verdict == "agree"
    kv = quick.knee_v.copy()
    kv[3, 0] += 1e-3
    assert row(dataclasses.replace(quick, knee_v=kv), key).verdict == "partly"
    # the phase times are pinleg's input: reported (the construction checked), not judged
    key = "Points A (t = 0 s)"
    assert row(quick, key).verdict == "n/a" and "each within one printed digit" in row(
        quick, key
    ).measured.replace("\n", " ")
    assert row(quick, key).measured.endswith("yes")
    late = dataclasses.replace(quick, t=(quick.t + 0.05) % 1.0)
    assert row(late, key).verdict == "n/a" and not row(late, key).measured.endswith("yes")
    key = "H = 351 mm"
    assert row(quick, key).verdict == "agree"
    low = dataclasses.replace(quick, foot=quick.foot - np.array([0.0, 0.0, 0.002]))
    assert row(low, key).verdict == "partly"
    # d_UH = d_UK is Table 2's single d_u: the paper's data, not judged; the numbers are
    # the model's construction (an l1 the cables do not match shows in them)
    anchor = row(quick, "d_UH = d_UK")
    assert anchor.verdict == "n/a" and "pure translation row" in anchor.why
    p = dict(parameters(seed001.ROBOT))
    p["dml_l1"] += 0.001
    assert "to 0.001 m)" in seed001._anchor_row(p).measured


def test_the_quick_verdicts_are_the_recorded_ones(quick):
    """No verdict changed with the speed work (tests/data/quick_verdicts.json)."""
    from helpers import assert_recorded_verdicts

    assert_recorded_verdicts("seed001", quick)


def test_the_acceleration_phase_row_says_why_it_is_not_judged(quick):
    """On the sharp cycle every velocity jumps at B and D, so the accelerations' peaks are
    impulses there by construction: reported, not judged; a smooth velocity is read at its
    finite peak."""
    import dataclasses

    key = "accelerations are largest at the step phase changes"
    r = row(quick, key)
    assert r.verdict == "n/a" and "cannot test the claim" in r.why
    assert r.measured.count("impulses at B and D") == 4
    smooth = dataclasses.replace(quick, foot_v=np.zeros_like(quick.foot_v))
    moved = row(smooth, key)
    assert "a_FZ: finite, its peak at t = " in moved.measured and "a_KX, a_KZ" in moved.why
