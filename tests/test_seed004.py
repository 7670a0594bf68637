"""Seed 004: the study's numbers come from optimized, re-simulated hops; its verdicts can
disagree."""

from __future__ import annotations

import dataclasses
import functools
import pickle

import numpy as np
import pytest

from pinleg import studies
from pinleg.exceptions import InvalidInput, OptimizationFailed
from pinleg.studies import seed004


@functools.cache
def results():
    return studies.results("seed004", quick=True, processes=1)


def verdicts(r):
    return {f.claim: f.verdict for f in seed004.findings(r)}


def row(r, start):
    return next(f for f in seed004.findings(r) if f.claim.startswith(start))


def test_every_cost_gives_a_hop_of_the_hybrid_dynamics():
    """Each optimum, re-simulated from its apex under its own motor motion, is periodic and
    its cost is the optimizer's: c_F2 and c_loss (smooth integrands) closely, c_mech, c_el
    (positive parts) and c_peak (a maximum over samples) as far as the coarse grid resolves
    them."""
    r = results()
    assert not r.failures and list(r.gaits) == list(seed004.COSTS)
    for c, g in r.gaits.items():
        assert g.status == 0 and g.violation <= 1e-8
        for x in ("q", "v"):  # the optimized cycle closes: apex to apex
            gap = g.values[f"rise[{r.settings.nodes}].{x}"] - g.values[f"fall[0].{x}"]
            assert np.abs(gap).max() <= 1e-6, (c, x, gap)
        # c_peak rides its limits at several samples: the coarse grid resolves it worst
        assert g.periodicity <= (5e-2 if c == "peak" else 5e-3), (c, g.periodicity)
        assert g.event_error <= (1e-2 if c == "peak" else 1e-3), (c, g.event_error)
        tol = {"F2": 2e-3, "loss": 1e-3}.get(c, 0.15)  # dt = 2e-3 (full study: 1e-4)
        assert abs(g.objective / g.costs[c] - 1) <= tol, (c, g.objective, g.costs[c])
        apex = g.sim.q[0, 0] + seed004.FOOT_RADIUS + 1.05  # the hip over the ground
        assert abs(apex - r.settings.apex) <= 1e-9
    # the transmission the optimizer chose is the fixed motion's exact optimum (closed form)
    loss = r.gaits["loss"]
    assert abs(loss.speeds["loss"]["leg"] / loss.max_speed - 1) <= 1e-3


def test_the_cross_evaluation_is_the_gaits_own_costs():
    """Fig. 7: under each cost the gait optimized for it is the cheapest (each solve found its
    own optimum), and every entry is finite except where no motor of the range fits. The
    row judges the claim, how far c_el's motor motion is from each other cost's, against
    c_el's own change over the height sweep: each other cost a part."""
    r = results()
    for c in seed004.COSTS:
        best = min(r.gaits, key=lambda a: r.gaits[a].costs[c])
        assert r.gaits[c].costs[c] <= 1.001 * r.gaits[best].costs[c], c
    f = row(r, "Fig. 7")
    assert "its own optimum is the cheapest gait within 0.1 %." in f.measured
    own, h = seed004.height_change(r)
    assert h != r.settings.apex and own > 0
    for check in f.checks:
        c = next(x for x in r.gaits if check.part == f"c_el against {seed004.LABELS[x]}")
        assert check.holds == (seed004.motion_difference(r.gaits["el"], r.gaits[c]) > own)

    def with_el_at(height: float, gait) -> str:
        sweep = {**r.sweep, height: {**r.sweep[height], "el": gait}}
        return seed004._cross_evaluation_row(dataclasses.replace(r, sweep=sweep)).verdict

    # c_el's motion the same at every height: every other cost's differs more
    assert with_el_at(h, r.gaits["el"]) == "agree"
    # c_el's motion at another height as far off as c_F2's: no cost differs more
    assert with_el_at(h, dataclasses.replace(r.gaits["F2"], cost="el")) == "disagree"
    # a twin of c_el fails its part
    twins = {**r.gaits, "peak": dataclasses.replace(r.gaits["el"], cost="peak")}
    alike = seed004._cross_evaluation_row(dataclasses.replace(r, gaits=twins))
    assert "c_el's and c_peak's motions differ by more than" in alike.why
    assert "by more than c_el's own over the height sweep: 0.00 against" in alike.why
    # no other height: no threshold, not judged
    lone = dataclasses.replace(r, sweep={r.settings.apex: r.sweep[r.settings.apex]})
    f = seed004._cross_evaluation_row(lone)
    assert f.verdict == "n/a" and f.why.startswith("Not judged")


def test_a_number_agrees_where_it_rounds_to_the_seeds():
    """The seed's figures are read to their printed step; nothing looser makes a row partly."""
    assert seed004.rounds_to(17.4, 15.0, 5.0) and not seed004.rounds_to(17.6, 15.0, 5.0)
    assert seed004.rounds_to(83.4, 83.0, 1.0) and not seed004.rounds_to(82.4, 83.0, 1.0)
    assert not seed004.rounds_to(float("nan"), 15.0, 5.0)
    assert not hasattr(seed004, "relative_verdict")


def test_c_f2_is_the_best_of_its_starts_on_the_seeds_problem():
    """c_F2 without the bounds pinleg adds elsewhere (extension 0.1 l0, phases ≥ 0.05), from the
    drop and from every other cost's optimum: the lowest optimum is kept, every start's
    recorded, and the momentum row reports the start its share comes from."""
    r = results()
    f2 = r.gaits["F2"]
    starts = [x.start for x in f2.restarts]
    others = [f"c_{c} optimum" for c in ("loss", "mech", "el", "peak")]
    assert starts == ["drop", *others, seed004.FREE_START]
    solved = [x.objective for x in f2.restarts if np.isfinite(x.objective)]
    low = min(solved) * (1 + seed004.SAME_OPTIMUM)  # a start within it: the same optimum
    assert len(solved) >= 2 and f2.objective <= low
    assert f2.start == next(x.start for x in f2.restarts if x.objective <= low)
    assert not f2.at_bounds  # the paper's problem: no bound left decides the optimum
    paper = seed004.paper_problem(r.settings)
    assert (paper.extension, paper.shortest) == (seed004.FREE_EXTENSION, seed004.PAPER_SHORTEST)
    f = row(r, "c_F2 transfers")
    assert f"reached from {seed004._start(f2)}" in f.measured
    assert f"{100 * f2.momentum_share:.1f} % on the best of 6 starts" in f.measured
    assert "distinct local optima" in f.measured and "pinleg's bounds" in f.measured
    assert f"from {seed004._start(f2)})" in f.why  # the judged share names its start
    # the second round restarts c_F2 on the paper's problem from each other cost's optimum
    jobs = seed004._second_round(r.settings, r.gaits, r.variants)
    f2_jobs = [j for j in jobs if j[0] != "chain" and j[1] == "F2"]
    assert [j[5] for j in f2_jobs] == starts[1:]
    assert all(j[0] == paper for j in f2_jobs)
    assert [j[4] for j in jobs if j[0] == "chain"] == [1.3]  # the top height: also the drop


def test_keep_best_keeps_the_lowest_optimum_and_records_every_start():
    """The selection of the restarts, on stand-in gaits: the lowest objective wins, the
    first start of a tie (the same optimum) is kept, failures are recorded as NaN."""
    g = results().gaits["loss"]

    def fake(objective: float, start: str):
        return dataclasses.replace(g, objective=objective, start=start)

    fail = ("loss", 1.2, "OptimizationFailed: no convergence")
    best = seed004.keep_best([("drop", fake(2.0, "drop")), ("a", fake(1.0, "a")), ("b", fail)])
    assert best is not None and best.start == "a" and best.objective == 1.0
    assert [x.start for x in best.restarts] == ["drop", "a", "b"]
    assert np.isnan(best.restarts[2].objective)
    tie = seed004.keep_best([("drop", fake(1.0 + 1e-7, "drop")), ("a", fake(1.0, "a"))])
    assert tie is not None and tie.start == "drop"  # the same optimum: the first start
    apart = seed004.keep_best([("drop", fake(1.001, "drop")), ("a", fake(1.0, "a"))])
    assert apart is not None and apart.start == "a"
    assert len(seed004.local_optima(apart)) == 2 and len(seed004.local_optima(tie)) == 1
    assert seed004.keep_best([("drop", fail)]) is None
    assert seed004.keep_best([("drop", fake(1.0, "drop"))]).restarts == ()


def test_the_top_height_is_restarted_from_the_drop(monkeypatch):
    """The sweep's highest point starts from the neighbouring height's optimum, the same
    height's c_loss optimum and the drop (only there); the height row reports whether
    continuation's optimum was the best, from the quick study's 1.3 and on stand-ins."""
    r = results()
    top = max(r.settings.heights)
    for c, g in r.sweep[top].items():
        starts = [x.start for x in g.restarts]
        assert starts == ["the 1.2 optimum", *(["c_loss optimum"] if c != "loss" else []), "drop"]
        low = min(x.objective for x in g.restarts if np.isfinite(x.objective))
        assert g.objective <= low * (1 + seed004.SAME_OPTIMUM)
        x = seed004.restarted(g)
        assert x is not None and x.continuation_best == (g.start != "drop")
    f = row(r, "The ratio of electrical")
    assert f"At {top:g}, restarted from the drop: c_loss continuation" in f.why
    # stand-ins: the drop lower for c_el (another local optimum), continuation best elsewhere
    here = {}
    for c, g in r.sweep[top].items():
        cont = seed004.Start("the 1.25 optimum", 1.0)
        drop = seed004.Start("drop", 0.9 if c == "el" else 1.0)
        here[c] = dataclasses.replace(
            g, restarts=(cont, drop), start="drop" if c == "el" else cont.start
        )
    note, done = seed004._restart_note({1.25: r.sweep[r.settings.apex], top: here})
    assert done == [top] and "the drop's optimum is lower for c_el (by 10.00 %)" in note
    assert "c_mech continuation 1 (from the 1.25 optimum), the drop 1 (the same optimum)" in note
    g12 = r.sweep[r.settings.apex]
    jump = {h: g12 for h in (1.1, 1.15, 1.2, 1.25)}
    jump[top] = {**here, "el": dataclasses.replace(here["el"], objective=2 * g12["el"].objective)}
    f = seed004._height_ratio_row(jump)
    assert "jumps from 1.25 to 1.3" in f.why and "that point is the best of its restarts" in f.why
    assert "restarts from other guesses are not run" not in f.why
    # _continue's starts: the drop only at the top height
    calls = []

    def attempt(job):
        calls.append((job[2], job[1], job[5]))
        return dataclasses.replace(r.gaits[job[1]], apex=job[2], start=job[5])

    monkeypatch.setattr(seed004, "_attempt", attempt)
    out = seed004._continue(r.settings, [1.25, 1.3], dict(r.sweep[r.settings.apex]), top=1.3)
    assert len(out) == 6 and all(isinstance(x, seed004.Gait) for x in out)
    assert {(h, c) for h, c, s in calls if s == "drop"} == {(1.3, c) for c in seed004.SWEEP_COSTS}


def periodic(g, periodicity: float):
    """A gait and each of its recorded starts closing to ``periodicity``, each start's
    re-simulation meeting touchdown and lift-off only."""
    starts = tuple(
        dataclasses.replace(x, periodicity=periodicity, events=("touchdown", "liftoff"))
        for x in g.restarts
    )
    return dataclasses.replace(g, periodicity=periodicity, restarts=starts)


def test_the_collocation_row_judges_each_solve_from_the_drop():
    """Each cost's part is its solve from the seed's guess: the kept gait where the drop's
    optimum was kept, else the drop's start as recorded (its re-simulation, or only its
    convergence in results that did not record it); the optimizer's cost against the
    re-simulation's is the mesh's resolution, in the note, and moves no verdict; the rule is
    named as pinleg's variant of the seed's trapezoidal law."""
    r = results()
    exact = {c: periodic(x, 1e-4) for c, x in r.gaits.items()}
    f = seed004._collocation_row(dataclasses.replace(r, gaits=exact))
    assert f.verdict == "agree"
    # the optimizer's cost far from the re-simulation's: reported, the verdict unchanged
    off = {c: dataclasses.replace(x, objective=2 * x.costs[c]) for c, x in exact.items()}
    off_row = seed004._collocation_row(dataclasses.replace(r, gaits=off))
    assert off_row.verdict == "agree" and "1.0e+00" in off_row.why
    # c_F2 kept from another start; the drop's start recorded, closing badly: its part fails
    f2 = exact["F2"]
    drop = seed004.Start("drop", 2.0, 0.8, (), ("touchdown", "liftoff"), 1e-2)
    other = seed004.Start(seed004.FREE_START, 1.0, 0.83, (), ("touchdown", "liftoff"), 1e-4)
    kept = dataclasses.replace(f2, start=seed004.FREE_START, restarts=(drop, other))

    def with_f2(g):
        return seed004._collocation_row(dataclasses.replace(r, gaits={**exact, "F2": g}))

    bad = with_f2(kept)
    assert bad.verdict == "partly"
    assert "c_F2's drop solve is judged on what its start records" in bad.measured
    assert "the c_F2 gait kept and re-simulated here is the free-stroke optimum's" in bad.measured
    ok = with_f2(
        dataclasses.replace(kept, restarts=(dataclasses.replace(drop, periodicity=1e-4), other))
    )
    assert ok.verdict == "agree"
    # results computed before the start recorded its re-simulation: its convergence only
    old = with_f2(dataclasses.replace(kept, restarts=(seed004.Start("drop", 2.0, 0.8), other)))
    assert old.verdict == "agree" and "its convergence only" in old.measured
    checks = [c for c in old.checks if c.part == "c_F2"]
    assert len(checks) == 1 and checks[0].text.startswith("IPOPT converged from the drop (c_F2 2")
    # the drop did not converge: the part fails whatever the kept gait
    nan = seed004.Start("drop", float("nan"))
    assert with_f2(dataclasses.replace(kept, restarts=(nan, other))).verdict == "partly"


def test_the_momentum_row_shows_its_dependence_on_the_start():
    """The row judges the best optimum found (the paper reports the optimum); its measured
    text states the drop's share and which starts reach which optimum, and the kept
    optimum's phases against the shortest phase; the note says the verdict depends on the
    start where the drop's optimum is not the one judged."""
    r = results()
    f2 = r.gaits["F2"]
    drop = seed004.Start("drop", 1.547, 0.845)
    starts = (
        drop,
        *(seed004.Start(f"c_{c} optimum", 1.547, 0.845) for c in ("loss", "mech", "el", "peak")),
        seed004.Start(seed004.FREE_START, 1.492, 0.829),
    )
    moved = dataclasses.replace(
        f2,
        objective=1.492,
        momentum_share=0.829,
        at_bounds=(),
        start=seed004.FREE_START,
        restarts=starts,
        durations=np.array([0.32, 0.0318, 0.0645]),
    )
    f = seed004._momentum_row(dataclasses.replace(r, gaits={**r.gaits, "F2": moved}))
    assert f.verdict == "agree"
    assert (
        "The drop's optimum (the seed's own procedure; and 4 other starts) gives 84.5 %, which "
        "fails" in f.measured
    )
    assert "only the free-stroke optimum reached the lower optimum, with 82.9 %" in f.measured
    assert "fall 0.3200, stance 0.0318, rise 0.0645 √(l0/g)" in f.measured
    assert "its stance 31.8× the 0.001 phase minimum, on no duration bound" in f.measured
    assert "The verdict depends on the start" in f.why and "would fail (84.5 %)" in f.why
    # the drop's optimum the best: no dependence to report
    same = dataclasses.replace(moved, start="drop", objective=1.547, momentum_share=0.83)
    f = seed004._momentum_row(dataclasses.replace(r, gaits={**r.gaits, "F2": same}))
    assert "The drop's optimum is the one judged" in f.why and "the lower optimum" not in f.measured


def test_the_size_row_is_not_judged_and_the_transmission_row_reads_each_reading():
    """The losses' independence of the motor size is Eq. 10's identity (the slope is the
    exponents' difference whatever the gait): reported, not judged. The factor of two's
    readings (the 1-D leg with and without c_peak, the 2-D hip) are each reported."""
    r = results()
    f = row(r, "The electrical (thermal)")
    sc = seed004.scaling()
    assert f.verdict == "n/a" and "cannot fail" in f.why
    assert f"ρ_mot^{sc.inertia[1] - sc.power[1]:.3f} (P_max" in f.measured
    speeds = {"loss": 0.25, "el": 0.26, "peak": 0.06}
    t = seed004._transmission_row(speeds, {"loss": 2.0, "el": 4.0})
    assert t.verdict == "n/a" and "leaves c_peak out" not in t.why
    assert "the 1-D leg, c_loss, c_el and c_peak 4.33× (does not round" in t.measured
    assert "the 1-D leg without c_peak 1.04× (does not round" in t.measured
    assert "the 2-D hip, c_el over c_loss 2.00× (rounds to the seed's 2)" in t.measured
    assert "2-D hip not available" in seed004._transmission_row(speeds, {}).measured


def test_the_energy_rows_report_every_reading():
    """The c_el thermal share's three readings, each with its outcome (judged on the share of
    c_el); the 2-D strides' readings of the 15 % and 55 % claims in the 1-D rows' notes,
    moving no verdict."""
    r = results()
    f = row(r, "Under c_el the contribution")
    for what in ("of c_el (", "of the c_mech optimum (", "own positive mechanical work ("):
        assert what in f.measured, what
    assert "The verdict depends on the reading" in f.why
    el = r.gaits["el"]
    loss, _ = seed004.el_thermal_share(el, r.settings.rho)
    at15 = dataclasses.replace(el, costs={**el.costs, "mech": loss / 0.15})
    g = dataclasses.replace(r, gaits={**r.gaits, "el": at15})
    moved = seed004._el_thermal_row(g)
    assert "positive mechanical work" in moved.measured and moved.verdict == f.verdict
    assert "own positive mechanical work (" in moved.measured
    assert "15.0 % (rounds to 15)" in moved.measured
    # the 2-D readings: stand-in strides, c_loss 15 % and c_el +55 % of c_mech
    mech = r.gaits["mech"]
    run = {
        "mech": mech,
        "loss": dataclasses.replace(r.gaits["loss"], objective=0.15 * mech.objective),
        "el": dataclasses.replace(r.gaits["el"], objective=1.7 * mech.objective),
    }
    s = dataclasses.replace(r.settings, running=True)
    ran = dataclasses.replace(r, running=run, settings=s)
    thermal, excess = seed004._thermal_row(ran), seed004._el_excess_row(ran)
    assert "The 2-D runner's reading" in thermal.why and "15.0 %, which rounds" in thermal.why
    assert "70.0 %, which does not round to the seed's 55" in excess.why
    assert thermal.verdict == row(r, "Thermal losses").verdict
    assert excess.verdict == row(r, "c_el exceeds").verdict
    assert "quick settings leave it out" in row(r, "Thermal losses").why


def test_the_verdicts_follow_the_measurements(monkeypatch):
    """Rows decided by their criteria: moved data moves the verdict, both ways."""
    r = results()
    base = verdicts(r)
    # c_F2: judged on the best of its starts on the seed's problem, where it presses on none
    # of the bounds left; pinleg's bounded variant is reported beside it
    claim = row(r, "c_F2 transfers").claim
    f2 = r.gaits["F2"]

    def with_f2(**changes) -> str:
        moved = {**r.gaits, "F2": dataclasses.replace(f2, **changes)}
        return verdicts(dataclasses.replace(r, gaits=moved))[claim]

    assert base[claim] == ("n/a" if f2.at_bounds else "disagree")  # quick: 74 %, no bound
    assert with_f2(momentum_share=0.83, at_bounds=()) == "agree"
    assert with_f2(momentum_share=0.84, at_bounds=()) == "disagree"
    assert with_f2(momentum_share=0.83, at_bounds=("stance duration ≥ 0.001",)) == "n/a"
    bounded = r.variants[seed004.PINLEG_BOUNDS]["F2"]
    assert any(b.startswith("leg stroke") for b in bounded.at_bounds)  # the 0.1 l0 limit
    assert "under pinleg's bounds on leg stroke" in row(r, "c_F2 transfers").why
    # thermal losses: about 15 %, within half the 5-point step widened by Eq. 10's rounding
    # (the edge itself: test_the_thermal_share_is_read_on_both_constants)
    claim = row(r, "Thermal losses").claim

    def thermal(ratio: float) -> str:
        mech = dataclasses.replace(r.gaits["mech"], objective=r.gaits["loss"].objective / ratio)
        return verdicts(dataclasses.replace(r, gaits={**r.gaits, "mech": mech}))[claim]

    assert thermal(0.15) == "agree" and thermal(0.174) == "agree"
    assert thermal(0.19) == "disagree" and thermal(0.2) == "disagree"
    # the height sweep: the ratio's log moves by at most a tenth of the costs' own
    flat = {
        h: {**x, "el": dataclasses.replace(x["el"], objective=1.55 * x["mech"].objective)}
        for h, x in r.sweep.items()
    }
    claim = row(r, "The ratio of electrical").claim
    assert verdicts(dataclasses.replace(r, sweep=flat))[claim] == "agree"
    steep = {
        h: {
            **x,
            "el": dataclasses.replace(x["el"], objective=(1 + 5 * (h - 1)) * x["mech"].objective),
        }
        for h, x in r.sweep.items()
    }
    assert verdicts(dataclasses.replace(r, sweep=steep))[claim] == "disagree"
    g12 = r.sweep[r.settings.apex]
    jump = {
        h: {**g12, "el": dataclasses.replace(g12["el"], objective=v * g12["mech"].objective)}
        for h, v in {1.1: 1.50, 1.15: 1.51, 1.2: 1.52, 1.25: 1.53, 1.3: 1.60}.items()
    }
    f = seed004._height_ratio_row(jump)
    assert f.verdict == "disagree" and "jumps from 1.25 to 1.3" in f.why
    hs = sorted(r.sweep)
    span = np.log(r.sweep[hs[-1]]["mech"].objective / r.sweep[hs[0]]["mech"].objective)
    assert span > 0

    def drift(share: float) -> str:
        moved = {
            h: {
                **x,
                "el": dataclasses.replace(
                    x["el"],
                    objective=1.5
                    * np.exp(share * span * (h - hs[0]) / (hs[-1] - hs[0]))
                    * x["mech"].objective,
                ),
            }
            for h, x in r.sweep.items()
        }
        return seed004._height_ratio_row(moved).verdict

    assert drift(0.09) == "agree" and drift(0.11) == "disagree"
    # collocation: each cost a part; it can agree, be partly and disagree
    claim = seed004._collocation_row(r).claim  # pinleg's Hermite–Simpson row
    exact = {c: periodic(x, 1e-4) for c, x in r.gaits.items()}
    good = dataclasses.replace(r, gaits=exact)
    assert verdicts(good)[claim] == "agree"
    failed = dataclasses.replace(good, failures=[("el", r.settings.apex, "no convergence")])
    assert verdicts(failed)[claim] == "partly"
    drift = {c: periodic(x, 1e-2) for c, x in exact.items()}
    assert verdicts(dataclasses.replace(r, gaits=drift))[claim] == "disagree"
    # the motors: the seed's 0.145, 0.681 and 4.7 (Eq. 10's rounding moving nothing here)
    monkeypatch.setattr(seed004, "smallest_motor_printed", lambda g: g.costs["peak"])
    peak = dataclasses.replace(r.gaits["peak"], objective=0.145)
    el = dataclasses.replace(r.gaits["el"], costs={**r.gaits["el"].costs, "peak": 0.681})
    at_seed = verdicts(dataclasses.replace(r, gaits={**r.gaits, "peak": peak, "el": el}))
    assert at_seed[row(r, "c_peak reduces").claim] == "agree"
    assert at_seed[row(r, "The c_el gait needs").claim] == "agree"
    half = verdicts(dataclasses.replace(r, gaits={**r.gaits, "el": el}))
    assert half[row(r, "The c_el gait needs").claim] == "partly"  # 0.681, but not 4.7×
    assert base[row(r, "c_peak reduces").claim] == "disagree"


def test_the_energy_rows_follow_their_criteria(monkeypatch):
    """The thermal share of c_el, negative work (in stance) and the motor's rest or spread:
    moved data moves the verdict, both ways."""
    r = results()
    base = verdicts(r)
    # thermal losses of the c_el optimum: about 15 % of c_el, and less than half of it
    claim = row(r, "Under c_el the contribution").claim
    loss, share = seed004.el_thermal_share(r.gaits["el"], r.settings.rho)
    assert 0 < share < 1

    def el_thermal(share: float) -> str:
        el = r.gaits["el"]
        el = dataclasses.replace(el, costs={**el.costs, "el": loss / share})
        return verdicts(dataclasses.replace(r, gaits={**r.gaits, "el": el}))[claim]

    assert el_thermal(0.15) == "agree" and el_thermal(0.3) == "partly"
    assert el_thermal(0.6) == "disagree"
    # negative work: none within half the 5-point step (2.5 %); c_mech's over the stride
    # (its Fig. 5's span), c_el's in stance
    claim = row(r, "Negative actuator power is fully avoided").claim
    claim_el = row(r, "Under c_el negative").claim
    for stance, flight, verdict, el in (
        (0.024, 0.0, "agree", "partly"),
        (0.014, 0.01, "agree", "partly"),
        (0.024, 0.3, "disagree", "partly"),
        (0.026, 0.0, "disagree", "disagree"),
    ):
        monkeypatch.setattr(seed004, "negative_split", lambda g, x=(stance, flight): x)
        monkeypatch.setattr(seed004, "negative_share", lambda g, x=stance + flight: x)
        assert verdicts(r)[claim] == verdict, (stance, flight)
        assert verdicts(r)[claim_el] == el
    monkeypatch.setattr(seed004, "retraction_in_stance", lambda g: -0.09)
    assert verdicts(r)[claim_el] == "partly"  # 2.6 % in stance, retracting slowly
    monkeypatch.setattr(seed004, "negative_split", lambda g: (0.024, 0.3))
    assert verdicts(r)[claim_el] == "agree"
    monkeypatch.setattr(seed004, "retraction_in_stance", lambda g: -0.11)
    assert verdicts(r)[claim_el] == "partly"
    monkeypatch.undo()
    # c_mech motionless, c_loss spread over the stride (motionless for at most a tenth of it)
    claim = row(r, "Under c_mech the actuator").claim
    assert base[claim] == "agree"
    still = seed004.motionless_share
    monkeypatch.setattr(
        seed004, "motionless_share", lambda g: 0.2 if g.cost == "loss" else still(g)
    )
    assert verdicts(r)[claim] == "partly"
    monkeypatch.undo()


def test_the_seeds_integration_law_row_judges_its_own_solves():
    """The quick settings leave the seed's law out and say so; given its solves, each cost
    is a part judged on convergence, events and the re-simulation's periodicity."""
    r = results()
    claim = row(r, "Direct collocation with a second-order integration law finds").claim
    assert "the seed's law (trapezoidal)" in claim
    assert verdicts(r)[claim] == "n/a" and "quick settings" in row(r, claim).why
    full = dataclasses.replace(r.settings, paper_rule=True)
    closed = {c: dataclasses.replace(g, periodicity=1e-4, status=0) for c, g in r.gaits.items()}
    solved = dataclasses.replace(
        r, settings=full, variants={**r.variants, seed004.PAPER_RULE: closed}
    )
    assert verdicts(solved)[claim] == "agree"
    assert {c.part for c in row(solved, claim).checks} == {seed004.LABELS[c] for c in seed004.COSTS}
    drift = dataclasses.replace(closed["mech"], periodicity=0.05)
    one_off = dataclasses.replace(
        solved, variants={**r.variants, seed004.PAPER_RULE: {**closed, "mech": drift}}
    )
    assert verdicts(one_off)[claim] == "partly"
    none = dataclasses.replace(solved, variants={**r.variants, seed004.PAPER_RULE: {}})
    assert verdicts(none)[claim] == "disagree"


def test_the_thermal_share_is_read_on_both_constants():
    """c_loss moves with Eq. 10's constants exactly as j_unsc/P_max (the transmission free),
    and the 15 % row's tolerance widens by that move, as the motor rows' do."""
    r = results()
    here, printed = seed004.loss_on_printed(r.gaits["loss"], r.settings.rho)
    s = seed004.scaling()
    p = seed004.PRINTED_EQ10
    ratio = (p.inertia[0] / p.power[0]) / (s.inertia[0] / s.power[0])
    assert printed / here == pytest.approx(ratio, rel=1e-9)
    claim = row(r, "Thermal losses are about 15 %").claim
    mech = r.gaits["mech"].objective
    move = abs(ratio - 1)

    def share(x: float) -> str:
        loss = dataclasses.replace(r.gaits["loss"], objective=x * mech)
        return verdicts(dataclasses.replace(r, gaits={**r.gaits, "loss": loss}))[claim]

    assert share(0.15) == "agree" and share(0.11) == "disagree"
    edge = 0.175 / (1 - move)  # |v − 15 %| ≤ half the 5-point step + the move × v
    assert share(edge - 1e-4) == "agree" and share(edge + 1e-4) == "disagree"


def test_the_motor_rows_read_both_transmissions():
    """The smallest motor on a fixed transmission is the re-optimized one's at its optimum
    and larger elsewhere; the c_el row reports both readings."""
    r = results()
    for c in ("peak", "el"):
        d = r.gaits[c].duty()
        rho, motor = d.smallest_motor(seed004.scaling())
        assert seed004.smallest_motor_at(d, motor.max_speed) == pytest.approx(rho, rel=1e-6)
        assert seed004.smallest_motor_at(d, 2 * motor.max_speed) > rho
    f = row(r, "The c_el gait needs")
    assert "re-optimized" in f.measured and "fixed" in f.measured
    assert "Judged on the re-optimized transmission" in f.why


def test_rows_not_judged_say_why():
    """Quick mode leaves the 2-D runner out: its rows say so and what the full study measures;
    the conventions the numbers hinge on are listed with their values."""
    r = results()
    rows = seed004.findings(r)
    for f in rows:
        assert "Not measured" not in f.measured
        if f.verdict == "n/a":
            assert f.why.startswith("Not judged")
    running = [f for f in rows if f.claim in seed004._RUNNING_CLAIMS]
    assert len(running) == len(seed004._RUNNING_CLAIMS)
    assert all("quick settings leave the 2-D runner out" in f.why for f in running)
    conv = row(r, "pinleg's conventions")
    assert conv.verdict == "n/a"
    texts = ("without a constant term", "on the hip", "10 m0 g", "0.05 (c_F2's 0.001) and 3")
    for text in (*texts, "24.27"):
        assert text in conv.measured, text
    assert row(r, "Eq. 10").verdict == "agree"


def test_the_analytical_c_loss_optimum_is_computed_from_the_gait():
    """Eq. 16-18 on the c_loss optimum: the stride-mean motor force is the weight on the
    spring (the impulse balance the derivation rests on), and Eq. 18 is Eq. 17's cost."""
    r = results()
    mech = seed004.load("sea_hopper_1d")
    a = seed004.loss_analysis(r.gaits["loss"], r.settings.rho, mech)
    assert abs(a.mean_force - a.weight) <= 2e-3 * a.weight
    motor = seed004.scaling().motor(r.settings.rho, a.max_speed)
    assert a.loss == pytest.approx(
        2 * r.gaits["loss"].period * a.weight * a.sigma * motor.inertia / motor.peak_power
    )


def test_the_running_rows_follow_their_criteria(monkeypatch):
    """The 2-D rows on stand-in strides (the 1-D gaits, scaled; the 2-D-only measures
    patched): each cost a part where the claim names the costs, so some holding makes a
    row partly and all holding makes it agree."""
    r = results()
    hip = {"loss": 0.5, "el": 1.0, "mech": 1.0}
    run = {}
    for c in seed004.RUNNING_COSTS:
        g = r.gaits[c]
        run[c] = dataclasses.replace(
            g,
            objective=(2.5 if c != "el" else 4.0) * g.objective,
            speeds={k: {**v, "hip": hip[c]} for k, v in g.speeds.items()},
            costs={k: 2 * v for k, v in g.costs.items()},  # the leg 80 % of the rise
            actuator_costs={"leg": {k: 1.8 * v for k, v in g.costs.items()}},
        )
    monkeypatch.setattr(seed004, "touchdown_angle", lambda g: 30.0)
    monkeypatch.setattr(seed004, "spring_energy", lambda g, a: np.ones(3))
    monkeypatch.setattr(
        seed004, "stance_energy", lambda g, a="hip": 1.0 if g.cost == "loss" else 0.1
    )
    monkeypatch.setattr(seed004, "pitch_amplitude", lambda g: 0.2 if g.cost == "loss" else 0.01)
    s = dataclasses.replace(r.settings, running=True)
    rows = {
        f.claim: f
        for f in seed004.running_findings(dataclasses.replace(r, running=run, settings=s))
    }
    claims = seed004._RUNNING_CLAIMS
    assert rows[claims[0]].verdict == "partly"  # c_el 4×, the others 2.5×
    hop1 = {c: r.gaits[c] for c in seed004.RUNNING_COSTS}

    def rises(**ratio: float) -> str:
        moved = {
            c: dataclasses.replace(run[c], objective=v * hop1[c].objective)
            for c, v in ratio.items()
        }
        return seed004._running_cost_row(moved, hop1, list(ratio)).verdict

    assert rises(loss=2.5, mech=2.54, el=2.46) == "agree"  # 2.5 read to 0.1
    assert rises(loss=2.5, mech=2.56, el=2.5) == "partly"
    assert rises(loss=3.2, mech=3.2, el=3.2) == "partly"  # equally, but not 2.5-fold
    assert rises(loss=3.7, mech=3.2, el=3.0) == "disagree"
    assert rows[claims[1]].verdict == "agree"
    assert rows[claims[4]].verdict == "agree"  # 30° for every cost
    assert rows[claims[5]].verdict == "agree"  # only c_loss stores, and pitches 0.2 rad
    assert rows[claims[6]].verdict == "agree"  # c_el's hip twice as fast as c_loss's
    # a stand-in stride is its own hopping motion: the same shape, the same range (1×)
    amplitude = rows[claims[2]]
    assert (
        amplitude.verdict == "disagree"
        and "correlation at least 0.9: 1.00 (holds)" in amplitude.why
    )
    assert all(f.verdict in ("agree", "partly", "disagree") for f in rows.values())


def test_the_study_writes_its_figures_and_table(tmp_path):
    files = seed004.write(results(), tmp_path)
    names = {f.name for f in files}
    assert {"hop_profiles.png", "cross_evaluation.png", "heights.png", "findings.md"} <= names
    assert "| claim (paper) |" in (tmp_path / "findings.md").read_text()
    anim = seed004.animation(results())
    assert anim.robot == "sea_hopper_1d" and anim.q.shape[1] == 2


def test_bad_input_and_errors_across_processes():
    with pytest.raises(InvalidInput, match="cost"):
        seed004.hop(seed004.Settings.quick(), "watts")
    err = OptimizationFailed(2, "infeasible", 10, 0.5, None)
    back = pickle.loads(pickle.dumps(err))  # a sweep's worker hands its error back intact
    assert type(back) is OptimizationFailed and back.status == 2 and str(back) == str(err)


@pytest.mark.slow
def test_a_running_stride_is_a_gait_of_the_rolling_hybrid_dynamics():
    """The 2-D runner under c_loss (coarse), built on the 1-D optimum: re-simulated on its
    rolling foot it is periodic but for x, advances at the asked speed, its costs are the
    optimizer's, and the foot's centre rolls at its radius over the ground in stance."""
    from pinleg import kinematics as kin

    s = seed004.Settings.quick()
    g1 = seed004.optimize(s, "loss")
    g2 = seed004.optimize(s, "loss", dims=2, base=g1)
    assert g2.status == 0 and [e.name for e in g2.sim.events] == ["touchdown", "liftoff"]
    assert g2.periodicity <= 2e-2 and g2.event_error <= 5e-3
    assert abs(g2.costs["loss"] / g2.objective - 1) <= 5e-3
    m = seed004.load("sea_hopper")
    i_x = m.model.joints[m.model.getJointId("base_x")].idx_q
    assert abs((g2.sim.q[-1, i_x] - g2.sim.q[0, i_x]) / g2.period - s.speed) <= 2e-2
    stance = g2.sim.mode == "stance"
    centre = np.array([kin.foot_position(m, q, "foot") for q in g2.sim.q[stance]])
    assert np.abs(centre[:, 2] - seed004.FOOT_RADIUS).max() <= 1e-6
    r = dataclasses.replace(
        results(), running={"loss": g2}, settings=dataclasses.replace(s, running=True)
    )
    rows = seed004.running_findings(r)
    # the rows that compare costs are n/a with c_loss's stride alone; the others are judged
    assert rows and any(f.verdict in ("agree", "partly", "disagree") for f in rows)
    assert all(f.verdict != "n/a" or "not both found" in f.measured for f in rows)


def test_a_neighbouring_height_starts_from_its_primal_and_dual_point():
    """The height sweep's continuation (issue 29: warm starts across a sweep's neighbours):
    the same optimum as from the neighbour's values alone, in fewer iterations; another
    cost's optimum (another layout) is a primal start."""
    r = results()
    base = r.gaits["loss"]
    assert base.x is not None and base.multipliers is not None
    s = r.settings
    warm = seed004.optimize(s, "loss", 1.25, base, "", "the 1.2 optimum")
    cold = seed004.optimize(s, "loss", 1.25, base.values, "", "the 1.2 optimum")
    assert abs(warm.objective / cold.objective - 1) <= 1e-6
    assert warm.iterations < cold.iterations, (warm.iterations, cold.iterations)
    other = seed004.hop(s, "mech", 1.25).transcription.problem
    assert not seed004._same_layout(base, "mech", 1, other)
    assert seed004._same_layout(base, "loss", 1, seed004.hop(s, "loss", 1.25).transcription.problem)


def test_the_compression_speed_is_the_legs_shortening_rate_only():
    """Its extension later in stance is not a compression speed (the cold read of issue 34:
    the running row read max |l̇|)."""
    g = results().gaits["loss"]
    v = g.sim.v[g.sim.mode == "stance", g.joints[seed004.LEG]]
    assert v.min() < 0 < v.max()  # the leg compresses, then extends
    assert seed004.compression_speed(g) == -v.min()


def test_the_running_guess_is_continuous_and_consistent():
    """The 2-D stride's guess from a 1-D hop: the hip swings at a constant rate within each
    phase and its angle joins across the phases (+half at touchdown, −half at lift-off), the
    velocities are the motion's (the base at the asked speed, the rest the hop's), so the
    guess violates the stride's rows by a few units, not by 6e4 as when the velocities came
    from differences across the located touchdown (a 1e-13 s step)."""
    s = seed004.Settings.quick()
    g = results().gaits["mech"]
    m = seed004.load("sea_hopper")
    i_x, i_hip = (m.model.joints[m.model.getJointId(j)].idx_q for j in ("base_x", "hip"))
    phases = seed004.running_guess(m, g, s.speed)
    for t, q, v in phases:
        assert np.allclose(v[:, i_x], s.speed) and np.ptp(v[:, i_hip]) == 0.0
        assert np.allclose(np.diff(q[:, i_hip]), v[0, i_hip] * np.diff(t), atol=1e-12)
    (_, fall, vf), (_, stance, vs), (_, rise, _) = phases
    # the phases join where the re-simulation's events fall, which are the optimizer's phase
    # ends to its event error
    gap = 2 * max(abs(vf[0, i_hip]), abs(vs[0, i_hip])) * g.event_error + 1e-9
    assert abs(fall[-1, i_hip] - stance[0, i_hip]) <= gap
    assert abs(stance[-1, i_hip] - rise[0, i_hip]) <= gap
    assert abs(stance[0, i_hip] + stance[-1, i_hip]) <= gap  # ±half
    p = seed004.hop(s, "mech", dims=2, base=g).transcription.problem
    assert p.violation(p.guess) <= 20.0


def test_the_quick_verdicts_are_the_recorded_ones():
    """No verdict changed with the speed work (tests/data/quick_verdicts.json)."""
    from helpers import assert_recorded_verdicts

    assert_recorded_verdicts("seed004", results())


def test_the_damping_row_reads_the_second_half_of_stance(monkeypatch):
    """'Especially in the second half of stance': c_mech's reduction larger there than over
    the stride; a gait whose late-stance damping is c_mech's own share fails that part."""
    r = results()
    claim = row(r, "Damping losses are smallest").claim
    assert {c.part for c in row(r, claim).checks} == {
        "c_mech smallest",
        "especially late in stance",
        "c_el between",
    }
    late = {c: seed004.late_stance_damping(g) for c, g in r.gaits.items()}
    assert all(0 < late[c] < g.damping_loss for c, g in r.gaits.items())
    base = verdicts(r)[claim]
    # late-stance losses proportional to the stride's, c_mech's a little above: no extra
    # reduction there (exactly proportional would leave the comparison to rounding)
    monkeypatch.setattr(
        seed004,
        "late_stance_damping",
        lambda g: 0.4 * g.damping_loss * (1.01 if g.cost == "mech" else 1.0),
    )
    assert verdicts(r)[claim] == "partly" and base == "agree"


def test_the_convergence_row_compares_the_solves_from_the_drop():
    """c_loss fewest iterations of the motor-model costs, c_peak most of all: each a part;
    a cost kept from another start is not counted, and without c_loss or c_peak from the
    drop the row says why it is not judged."""
    r = results()
    claim = row(r, "With an actuator model c_loss").claim

    def with_iterations(**its):
        gaits = {
            c: dataclasses.replace(g, start="drop", status=0, iterations=its.get(c, 50))
            for c, g in r.gaits.items()
        }
        return verdicts(dataclasses.replace(r, gaits=gaits))[claim]

    assert with_iterations(loss=20, peak=300) == "agree"
    assert with_iterations(loss=20, peak=40, mech=100) == "partly"
    assert with_iterations(loss=60, peak=40, mech=100) == "disagree"
    other = {**r.gaits, "peak": dataclasses.replace(r.gaits["peak"], start="c_loss optimum")}
    assert verdicts(dataclasses.replace(r, gaits=other))[claim] == "n/a"
