"""The seed 000 study: findings generated from results, covering the seed's claims."""

from __future__ import annotations

import re

import numpy as np
import pytest

from pinleg import analysis, gait, studies
from pinleg.app import cli
from pinleg.studies import seed000

#: The parts of the per-cylinder rows: both gaits the seed names, every loaded cylinder.
PARTS = ["lateral cyl2", "lateral cyl4", "lateral cyl8", "straight cyl2", "straight cyl4"]


@pytest.fixture(scope="module")
def quick():
    return studies.results("seed000", quick=True, processes=1)


def test_findings_cover_the_claims(quick):
    claims = " ".join(f.claim for f in quick.findings)
    for key in (
        "1200 N",
        "touchdown",
        "τ2 and τ4",
        "τ8",
        "η decreases with step length",
        "optimum",
    ):
        assert key in claims
    assert all(f.verdict in ("agree", "disagree", "partly", "n/a") for f in quick.findings)


def test_findings_numbers_come_from_the_results(quick):
    """Change the results and the table changes: nothing in 'measured' is typed in."""
    import dataclasses

    row = next(f for f in quick.findings if "τ8 increases" in f.claim)
    t8 = np.abs(quick.peaks_lateral[:, quick.settings.lifts.index(0.06), 2])
    assert f"{t8[0]:.0f} → {t8[-1]:.0f} N" in row.measured
    doubled = dataclasses.replace(quick, peaks_lateral=2 * quick.peaks_lateral)
    row2 = next(f for f in seed000.findings(doubled) if "τ8 increases" in f.claim)
    assert f"{2 * t8[0]:.0f} → {2 * t8[-1]:.0f} N" in row2.measured


def test_peaks_are_in_stance_and_do_not_depend_on_lift(quick):
    """The 1200 N stance load sets the peaks: they are in stance, the same for every lift."""
    planar = quick.peaks_straight[:, :, :2]
    assert np.allclose(planar, planar[:, :1, :], rtol=1e-6)
    assert np.all(quick.peak_phase_straight[:, :, :2] >= quick.touchdown_phase - 1e-9)


def test_net_work_of_a_periodic_cycle_is_zero():
    """A rigid leg with a fixed hip is conservative: over a cycle the actuators' net work
    (smooth parts and join impulses) is zero, so η_net = 0; η_positive is positive."""
    leg = seed000.load(seed000.ROBOT)
    res = analysis.run_gait(
        leg,
        gait.LegGait(1.0, 0.5, (0.15, 0.05), 0.05, (0, 0, -0.43)),
        stance_force=(0.0, 0.0, 1200.0),
        samples=120,
    )
    w = res.work()
    assert abs(w.net.sum()) <= 1e-6 * w.absolute.sum()
    assert analysis.energy_index(res, mass=220.0, variant="positive") > 0
    assert res.join_impulses.shape == (2, 3) and np.abs(res.join_impulses).max() > 0


def test_cli_writes_figures_and_table(tmp_path, capsys):
    assert cli.main(["study", "seed000", "--quick", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "| claim (paper) |" in out
    for name in (
        "forces_cycle.png",
        "peaks_vs_step.png",
        "eta.png",
        "findings.md",
        "findings.json",
        "seed000.npz",
        "straight_cycle.csv",
    ):
        assert (tmp_path / name).stat().st_size > 0
    assert re.search(r"\| (agree|partly|disagree|n/a) \|", (tmp_path / "findings.md").read_text())


def test_unknown_study_is_one_line(capsys):
    assert cli.main(["study", "seed999"]) == 2
    assert "unknown study 'seed999'" in capsys.readouterr().err


def test_rerunning_gives_the_same_numbers(quick):
    again = seed000.run(seed000.Settings.quick(), processes=1)
    assert again.findings == quick.findings
    assert np.array_equal(again.eta_straight, quick.eta_straight)


def test_the_hydraulics_row_is_the_sizing_of_the_two_cycles(quick):
    """The pressure rating row: each cylinder's pressure is its force over the loaded area."""
    row = next(f for f in quick.findings if "pressure rating" in f.claim)
    for cycle, sz in zip((quick.straight, quick.lateral), quick.sizing, strict=True):
        for k, name in enumerate(cycle.actuators):
            c = sz.cylinders[name]
            f = cycle.tau_act[:, k]
            area = np.where(f >= 0, c.cylinder.cap_area, c.cylinder.annulus_area)
            assert c.pressure == pytest.approx(np.abs(f) / area)
        top = max(sz.cylinders.values(), key=lambda c: c.peak_pressure)
        assert f"{top.peak_pressure / 1e6:.3g} MPa" in row.measured


def _verdict(results, key):
    return next(f for f in seed000.findings(results) if key in f.claim).verdict


def test_every_row_is_judged_by_its_checks(quick):
    """Each row's verdict is the shared rule applied to its checks; n/a rows say why."""
    from pinleg.studies.findings import verdict_of

    for f in quick.findings:
        assert f.verdict == verdict_of(f.checks)
        assert f.checks or f.why.startswith("Not judged")
        for c in f.checks:
            assert f"{c.text} ({'holds' if c.holds else 'fails'})" in f.why


def test_the_touchdown_peak_row_is_judged_on_the_seeds_simulated_gait(quick):
    """The seed's observation comes from its simulation, lateral walking: lateral cyl2, cyl4
    and cyl8 are the parts, each holding iff its peaks sit at touchdown in every gait of
    the sweep; straight walking (pinleg's extension) is reported, not judged."""
    import dataclasses

    key = "occurs at foot touchdown"
    row = next(f for f in quick.findings if key in f.claim)
    assert sorted({c.part for c in row.checks}) == [p for p in PARTS if p.startswith("lateral")]
    assert "Straight walking, pinleg's extension (not judged): cyl2:" in row.why
    td = quick.touchdown_phase
    at = dataclasses.replace(quick, peak_phase_lateral=np.full_like(quick.peak_phase_lateral, td))
    assert _verdict(at, key) == "agree"
    off = dataclasses.replace(
        at,
        peak_phase_straight=np.full_like(quick.peak_phase_straight, td),
        peak_phase_lateral=np.full_like(quick.peak_phase_lateral, 0.9),
    )
    assert _verdict(off, key) == "disagree"
    # one gait of the sweep off touchdown is enough to fail a part
    ph = at.peak_phase_lateral.copy()
    ph[0, 0, 2] = 0.9
    assert _verdict(dataclasses.replace(at, peak_phase_lateral=ph), key) == "partly"


def test_the_lift_and_linear_rows_follow_their_tolerances(quick):
    """The lift row: every cylinder's peak within the seed's 2 N over the lifts (a swing
    force overtaking the stance peak fails it); increasing with R² ≥ 0.95: a single
    tolerance, no band."""
    import dataclasses

    row = next(f for f in quick.findings if "independent of the swing height" in f.claim)
    assert row.verdict == "agree" and "lands at rest" in row.why
    # its numbers come from the results: a lateral cyl8 peak 10 % higher at one lift
    p = quick.peaks_lateral.copy()
    p[:, 0, 2] *= 1.1
    moved = next(
        f
        for f in seed000.findings(dataclasses.replace(quick, peaks_lateral=p))
        if "swing height" in f.claim
    )
    assert moved.verdict == "partly" and moved.measured != row.measured
    assert "(9.1 %)" in moved.measured
    # within 2 N: still independent
    p = quick.peaks_lateral.copy()
    p[:, 0, :] += 1.5 * np.sign(p[:, 0, :])
    assert _verdict(dataclasses.replace(quick, peaks_lateral=p), "swing height") == "agree"
    p[:, 0, :] += 1.0 * np.sign(p[:, 0, :])
    assert _verdict(dataclasses.replace(quick, peaks_lateral=p), "swing height") == "partly"
    q = quick.peaks_straight.copy()
    q[:, 0, :] *= 1.1
    both = dataclasses.replace(quick, peaks_lateral=p, peaks_straight=q)
    assert _verdict(both, "swing height") == "disagree"

    key = "τ8 increases about linearly"
    assert _verdict(quick, key) == "agree"
    k = quick.settings.lifts.index(quick.settings.lift)
    steps = np.array(quick.settings.lateral_steps)
    p = quick.peaks_lateral.copy()
    p[:, k, 2] = 1e3 * (steps / steps[-1]) ** 8  # increasing, far from a line
    r2 = seed000._r2(steps, p[:, k, 2])
    assert r2 < seed000.LINEAR_R2
    assert _verdict(dataclasses.replace(quick, peaks_lateral=p), key) == "disagree"
    p[:, k, 2] = 1e3 * (steps / steps[-1]) ** 1.5  # convex but close to a line
    assert seed000._r2(steps, p[:, k, 2]) >= seed000.LINEAR_R2
    assert _verdict(dataclasses.replace(quick, peaks_lateral=p), key) == "agree"
    p[:, k, 2] = p[::-1, k, 2]  # a line, falling
    assert _verdict(dataclasses.replace(quick, peaks_lateral=p), key) == "disagree"


def test_the_optimum_rows_judge_existence_and_leave_the_location(quick):
    """An interior minimum at every lift is judged; its location (the seed's geometry) is
    not, but the row states it against 'around 100' (50-150 mm)."""
    import dataclasses

    steps = seed000.Settings().lateral_steps  # the full settings' grid, from 5 mm
    assert steps[0] <= 0.005
    s = dataclasses.replace(quick.settings, lateral_steps=steps)
    x = np.array(steps)

    def rows(minimum):
        eta = np.zeros((3, len(x), len(s.lifts)))
        eta[1] = ((x - minimum) ** 2)[:, None] + 1.0
        res = dataclasses.replace(quick, settings=s, eta_lateral=eta)
        return seed000._lateral_optimum_row(res), seed000._lateral_optimum_location_row(res)

    assert rows(0.1)[0].verdict == "agree"
    assert rows(0.05)[0].verdict == "agree"  # interior, wherever it lies
    assert rows(0.0)[0].verdict == "disagree"  # the minimum on the grid's edge
    assert rows(0.3)[0].verdict == "disagree"
    # the location is judged on the location: a minimum at 100 mm agrees, at 200 mm not
    assert rows(0.1)[1].verdict == "agree"
    assert "within 50-150 mm" in rows(0.1)[1].why
    assert f"{len(s.lifts)} of {len(s.lifts)}" in rows(0.1)[1].why
    assert rows(0.2)[1].verdict == "disagree" and f"0 of {len(s.lifts)}" in rows(0.2)[1].why
    assert rows(0.0)[1].verdict == "disagree"  # an edge is no optimum, wherever it lies
    # one lift with its minimum at the edge fails the existence
    eta = np.zeros((3, len(x), len(s.lifts)))
    eta[1] = ((x - 0.1) ** 2)[:, None] + 1.0
    eta[1, :, 0] = x
    one = dataclasses.replace(quick, settings=s, eta_lateral=eta)
    assert seed000._lateral_optimum_row(one).verdict == "disagree"
    assert _verdict(quick, "around 100 mm") in ("agree", "disagree")


def _row_why(results, key):
    return next(f for f in results.findings if key in f.claim).why


def test_the_rows_follow_their_rules(quick):
    """Move the results across a criterion and the row's verdict moves with it."""
    import dataclasses

    k = quick.settings.lifts.index(quick.settings.lift)
    peaks = quick.peaks_lateral.copy()
    peaks[:, k, 2] = 10 * np.abs(peaks[:, k, :2]).max()  # τ8 now the largest everywhere
    mixed = quick.peaks_mixed.copy()
    assert len(mixed) == len(quick.settings.mixed)
    mixed[:, 2] = 10 * np.abs(mixed[:, :2]).max()
    assert (
        _verdict(dataclasses.replace(quick, peaks_lateral=peaks, peaks_mixed=mixed), "carries ")
        == "agree"
    )
    # τ8 largest when stepping sideways but not in one mixed gait: not 'consistently'
    mixed[0, 2] = 0.0
    assert (
        _verdict(dataclasses.replace(quick, peaks_lateral=peaks, peaks_mixed=mixed), "carries ")
        == "disagree"
    )
    peaks[:, k, 2] = 0.0
    assert _verdict(dataclasses.replace(quick, peaks_lateral=peaks), "carries ") == "disagree"


def test_the_model_rows_check_the_seed_relations(quick):
    """Foot point, J_v and τ = J_v⁻ᵀ F at every pose of the two cycles, to numerical
    precision; a residual above the tolerance turns the row to disagree."""
    import dataclasses

    m = quick.model
    assert m.poses == len(quick.straight.q) + len(quick.lateral.q)
    assert m.stance_samples == int(quick.straight.stance.sum() + quick.lateral.stance.sum())
    assert m.fk_residual <= 1e-12 and m.jv_residual <= 1e-8
    assert m.tau_residual <= 1e-9 * m.tau_scale
    keys = ("4 l cosθ", "J_v maps", "τ = J_v⁻ᵀ F")
    assert [_verdict(quick, key) for key in keys] == ["agree"] * 3
    for field, value, key in (
        ("fk_residual", 1e-3, keys[0]),
        ("jv_residual", 0.1, keys[1]),
        ("tau_residual", 1e-3 * m.tau_scale, keys[2]),
    ):
        bad = dataclasses.replace(quick, model=dataclasses.replace(m, **{field: value}))
        assert _verdict(bad, key) == "disagree"
    none = dataclasses.replace(quick, model=None)
    assert [_verdict(none, key) for key in keys] == ["n/a"] * 3
    # the row cites the tests that check the relation on random postures
    assert "test_pantograph_foot_matches_seed000_closed_form" in _row_why(quick, keys[0])
    assert "test_actuator_jacobian_matches_fd" in _row_why(quick, keys[1])
    assert "test_statics_is_virtual_work" in _row_why(quick, keys[2])
    # the leg's own share is judged against the energy route, not called circular
    assert "Lagrangian row" in _row_why(quick, keys[2])
    assert "same relation" not in _row_why(quick, keys[2])


def test_the_lagrangian_row_is_the_energy_route(quick):
    """M, C v, G and τ by the seed's energy route against pinleg's, at poses of both
    cycles; one term above the tolerance makes the row partly, all of them disagree."""
    import dataclasses

    m = quick.model
    key = "Lagrangian dynamics in foot coordinates"
    assert m.energy_poses == 2 * seed000.ENERGY_POSES
    terms = ("energy_m", "energy_cv", "energy_gravity", "energy_tau_cycle")
    assert all(getattr(m, t) <= 1e-7 for t in terms)
    assert m.energy_m <= 1e-12 and m.energy_gravity <= 1e-12
    assert _verdict(quick, key) == "agree"
    assert "tests/test_energy_method.py" in _row_why(quick, key)
    # one τ part, judged against the cycle's forces (no duplicate from the same terms)
    row = next(f for f in quick.findings if key in f.claim)
    assert [c.part for c in row.checks] == ["M", "C v", "G", "τ"]
    assert "cycle's forces" in row.checks[-1].text
    assert "independent of pinleg's dynamics solver" in row.why
    for t in terms:
        bad = dataclasses.replace(quick, model=dataclasses.replace(m, **{t: 1e-4}))
        assert _verdict(bad, key) == "partly"
    worse = dataclasses.replace(m, **dict.fromkeys(terms, 1e-4))
    assert _verdict(dataclasses.replace(quick, model=worse), key) == "disagree"
    assert _verdict(dataclasses.replace(quick, model=None), key) == "n/a"


def test_the_amplification_row_is_the_straight_cycle(quick):
    """Foot travel over the planar strokes: ≈ 4.9 here; cylinders that stroke as far as the
    foot travels would not amplify."""
    import dataclasses

    key = "amplifies"
    row = next(f for f in quick.findings if key in f.claim)
    strokes = np.ptp(quick.straight.q_act[:, :2], axis=0)
    assert f"{1e3 * strokes[0]:.1f}" in row.measured
    assert row.verdict == "agree"
    long = dataclasses.replace(quick.straight, q_act=10 * quick.straight.q_act)
    assert _verdict(dataclasses.replace(quick, straight=long), key) == "disagree"


def test_the_landing_sweep_spans_the_speeds_the_gait_implies(quick):
    """From no speed to the cycloidal swing's fastest descent, 4 h / T_swing; each landing
    is the buffer curve at that speed."""
    from pinleg.analysis.touchdown import buffer_curve

    s = quick.settings
    fastest = 4 * s.lift / ((1 - s.duty) * s.period)
    assert quick.landing_speeds.shape == (2, s.landing_speeds)
    assert np.allclose(quick.landing_speeds[:, 0], 0.0)
    assert np.allclose(quick.landing_speeds[:, -1], fastest, rtol=1e-4)
    leg = seed000.load(seed000.ROBOT)
    q = quick.lateral.q[int(np.argmax(quick.lateral.stance))]
    v = float(quick.landing_speeds[1, 2])
    c = buffer_curve(
        leg, q, quick.touchdown[1].carried_mass, v, s.buffer_stiffness, s.buffer_damping
    )
    assert np.allclose(quick.landing_peaks[1, 2], c.peak_actuator, rtol=1e-9)


def test_the_touchdown_rows_follow_the_buffer_curve(quick):
    """The impact and buffer rows (issue 14): computed from the curves, and they can flip."""
    import dataclasses

    lateral = quick.touchdown[1]
    assert lateral.stiffness.tolist() == list(quick.settings.buffer_stiffness)
    row = next(f for f in quick.findings if "foot impact" in f.claim)
    assert f"{abs(lateral.impulse[0]):.3g} N·s" in row.measured
    # the seed's wording as the claim; the scenario said to be pinleg's
    assert "decelerate the leg's mass" in row.claim
    assert "pinleg's landing model (a variant" in row.measured
    assert sorted({c.part for c in row.checks}) == PARTS
    # judged at the nonzero speeds only: speed 0 is the nominal touchdown, not an impact
    assert _verdict(quick, "foot impact") == "agree"
    assert all("nonzero" in c.text for c in row.checks)
    soft = quick.landing_peaks.copy()
    soft[:, 0] = 0.0  # the speed-0 landing plays no part
    assert _verdict(dataclasses.replace(quick, landing_peaks=soft), "foot impact") == "agree"
    # the slowest moving landing of straight cyl2 below its cycle peak: that part fails
    low = quick.landing_peaks.copy()
    low[0, 1, -1, 0] = 0.5 * abs(quick.straight.peaks()["cyl2"].value)
    assert _verdict(dataclasses.replace(quick, landing_peaks=low), "foot impact") == "partly"
    # landings far gentler than the cycle: the impact no longer sets any peak
    gentle = dataclasses.replace(quick, landing_peaks=1e-3 * quick.landing_peaks)
    assert _verdict(gentle, "foot impact") == "disagree"
    # and far harder ones set every peak
    hard = dataclasses.replace(quick, landing_peaks=10 * quick.landing_peaks)
    assert _verdict(hard, "foot impact") == "agree"
    # no sweep: not judged, and it says why
    none = dataclasses.replace(quick, landing_peaks=np.zeros((2, 0, 0, 3)))
    assert _verdict(none, "foot impact") == "n/a"

    # the buffer insight, judged on pinleg's landing variant: mitigate and protect
    buf = next(f for f in quick.findings if "foot-mounted spring system" in f.claim)
    assert {c.part for c in buf.checks} == {"mitigate", "protect"}
    assert "pinleg's landing model (a variant" in buf.measured
    assert f"{lateral.stiffness[0]:.0e}" in buf.measured
    assert buf.verdict == "agree"
    flat = dataclasses.replace(
        lateral, peak_actuator=np.repeat(lateral.peak_actuator[:1], len(lateral.stiffness), 0)
    )
    no_relief = dataclasses.replace(quick, touchdown=(quick.touchdown[0], flat))
    assert _verdict(no_relief, "foot-mounted spring system") == "partly"
    over = dataclasses.replace(lateral, peak_actuator=1e3 * lateral.peak_actuator)
    no_buffer = dataclasses.replace(quick, touchdown=(quick.touchdown[0], over))
    assert _verdict(no_buffer, "foot-mounted spring system") == "partly"


def test_every_split_row_can_flip(quick):
    """τ8 zero, τ2/τ4 growth and the straight η trends are separate rows with rules."""
    import dataclasses

    assert _verdict(quick, "lateral actuator force is zero") == "agree"
    # 'zero' at the seed's ±2 N: 1.5 N is zero, 3 N is not
    p = quick.peaks_straight.copy()
    p[:, :, 2] = 1.5
    assert (
        _verdict(dataclasses.replace(quick, peaks_straight=p), "lateral actuator force is zero")
        == "agree"
    )
    p[0, 0, 2] = 3.0
    assert (
        _verdict(dataclasses.replace(quick, peaks_straight=p), "lateral actuator force is zero")
        == "disagree"
    )
    p = quick.peaks_straight.copy()
    p[:, :, 2] = 0.5 * np.abs(p[:, :, 0])
    assert (
        _verdict(dataclasses.replace(quick, peaks_straight=p), "lateral actuator force is zero")
        == "disagree"
    )
    p = quick.peaks_straight.copy()
    p[:, :, 1] = p[::-1, :, 1]  # τ4 now falls with the step: one of the two parts
    assert _verdict(dataclasses.replace(quick, peaks_straight=p), "τ2 and τ4") == "partly"
    p[:, :, 0] = p[::-1, :, 0]
    assert _verdict(dataclasses.replace(quick, peaks_straight=p), "τ2 and τ4") == "disagree"
    # each η trend reversed (every series, or one series: the trend must hold at every step
    # and every lift) fails its row; index 1 is η_positive, axes (step, lift)
    reversals = [
        ("eta_straight", (1, slice(None, None, -1), slice(None)), "η decreases with step length"),
        ("eta_straight", (1, slice(None), slice(None, None, -1)), "η increases with lift height"),
        ("eta_straight", (1, 0, slice(None, None, -1)), "η increases with lift height"),
        ("eta_straight", (1, slice(None, None, -1), 0), "η decreases with step length"),
        ("eta_lateral", (1, 0, slice(None, None, -1)), "Lateral walking: η increases"),
        ("eta_lateral", (1, slice(None), slice(None, None, -1)), "Lateral walking: η increases"),
    ]
    for field, reversed_part, key in reversals:
        eta = getattr(quick, field).copy()
        forward = tuple(slice(None) if isinstance(i, slice) else i for i in reversed_part)
        eta[forward] = eta[reversed_part]
        changed = dataclasses.replace(quick, **{field: eta})
        assert _verdict(changed, key) == "disagree", (field, reversed_part, key)


def test_the_quick_verdicts_are_the_recorded_ones(quick):
    """No verdict changed with the speed work (tests/data/quick_verdicts.json)."""
    from helpers import assert_recorded_verdicts

    assert_recorded_verdicts("seed000", quick)


def test_the_energy_index_row_states_the_literal_formula_and_the_reading(quick):
    """The seed's P_E taken literally is the cycle's net work, zero to rounding on every
    gait (a rigid, conservative leg); the row reports it from the results, not judged."""
    import dataclasses

    key = "The energy consumption index η = P_E"
    row = next(f for f in quick.findings if key in f.claim)
    assert row.verdict == "n/a" and row.why.startswith("Not judged: a definition")
    net, pos = seed000.VARIANTS.index("net"), seed000.VARIANTS.index("positive")
    top = max(quick.eta_straight[pos].max(), quick.eta_lateral[pos].max())
    assert np.abs(quick.eta_straight[net]).max() < 1e-5 * top
    assert np.abs(quick.eta_lateral[net]).max() < 1e-5 * top
    eta = quick.eta_lateral.copy()
    eta[net, 0, 0] = 0.25
    moved = next(
        f for f in seed000.findings(dataclasses.replace(quick, eta_lateral=eta)) if key in f.claim
    )
    assert "|η| ≤ 2.5e-01" in moved.measured
