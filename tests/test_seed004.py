"""Seed 004: the study's numbers come from optimised, re-simulated hops; its verdicts can
disagree."""

from __future__ import annotations

import dataclasses
import functools
import pickle

import pytest

from pinleg.exceptions import InvalidInput, OptimizationFailed
from pinleg.studies import seed004


@functools.cache
def results():
    return seed004.run(seed004.Settings.quick(), processes=2)


def verdicts(r):
    return {f.claim: f.verdict for f in seed004.findings(r)}


def row(r, start):
    return next(f for f in seed004.findings(r) if f.claim.startswith(start))


def test_every_cost_gives_a_hop_of_the_hybrid_dynamics():
    """Each optimum, re-simulated from its apex under its own motor motion, is periodic and
    its cost is the optimiser's: c_F2 and c_loss (smooth integrands) closely, c_mech, c_el
    (positive parts) and c_peak (a maximum over samples) as far as the coarse grid resolves
    them."""
    r = results()
    assert not r.failures and list(r.gaits) == list(seed004.COSTS)
    for c, g in r.gaits.items():
        assert g.status == 0 and g.violation <= 1e-8
        # c_peak rides its limits at several samples: the coarse grid resolves it worst
        assert g.periodicity <= (5e-2 if c == "peak" else 5e-3), (c, g.periodicity)
        assert g.event_error <= (1e-2 if c == "peak" else 1e-3), (c, g.event_error)
        tol = {"F2": 2e-3, "loss": 1e-3}.get(c, 0.15)  # dt = 2e-3 (full study: 1e-4)
        assert abs(g.objective / g.costs[c] - 1) <= tol, (c, g.objective, g.costs[c])
        apex = g.sim.q[0, 0] + seed004.FOOT_RADIUS + 1.05  # the hip over the ground
        assert abs(apex - r.settings.apex) <= 1e-9
    # the transmission the optimiser chose is the fixed motion's exact optimum (closed form)
    loss = r.gaits["loss"]
    assert abs(loss.speeds["loss"] / loss.max_speed - 1) <= 1e-3


def test_the_cross_evaluation_is_the_gaits_own_costs():
    """Fig. 7: under each cost the gait optimised for it is the cheapest (each solve found its
    own optimum), and every entry is finite except where no motor of the range fits."""
    r = results()
    for c in seed004.COSTS:
        best = min(r.gaits, key=lambda a: r.gaits[a].costs[c])
        assert r.gaits[c].costs[c] <= 1.001 * r.gaits[best].costs[c], c
    assert verdicts(r)[row(r, "Fig. 7").claim] == "agree"


def test_the_verdicts_follow_the_measurements():
    """Rows decided by their criteria: moved data moves the verdict."""
    r = results()
    base = verdicts(r)
    f2 = r.gaits["F2"]
    at_seed = dataclasses.replace(f2, momentum_share=0.84)
    moved = verdicts(dataclasses.replace(r, gaits={**r.gaits, "F2": at_seed}))
    claim = row(r, "c_F2 transfers").claim
    assert moved[claim] == "agree" and base[claim] != "agree"
    mech = r.gaits["mech"]
    cheap = dataclasses.replace(mech, objective=r.gaits["loss"].objective / 0.15)
    claim = row(r, "Thermal losses").claim
    assert verdicts(dataclasses.replace(r, gaits={**r.gaits, "mech": cheap}))[claim] == "agree"
    flat = {h: {**x, "el": dataclasses.replace(x["el"], objective=1.55 * x["mech"].objective)}
            for h, x in r.sweep.items()}
    claim = row(r, "The ratio of electrical").claim
    assert verdicts(dataclasses.replace(r, sweep=flat))[claim] == "agree"
    steep = {h: {**x, "el": dataclasses.replace(
        x["el"], objective=(1 + 5 * (h - 1)) * x["mech"].objective)} for h, x in r.sweep.items()}
    assert verdicts(dataclasses.replace(r, sweep=steep))[claim] != "agree"
    failed = dataclasses.replace(r, failures=[("el", 1.2, "no convergence")])
    assert verdicts(failed)[row(r, "Direct collocation").claim] != "agree"
    assert seed004.relative_verdict(1.1, 1.0, (0.05, 0.2)) == "partly"
    assert seed004.relative_verdict(2.0, 1.0, (0.05, 0.2)) == "disagree"


def test_the_analytical_c_loss_optimum_is_computed_from_the_gait():
    """Eq. 16-18 on the c_loss optimum: the stride-mean motor force is the weight on the
    spring (the impulse balance the derivation rests on), and Eq. 18 is Eq. 17's cost."""
    r = results()
    mech = seed004.load("sea_hopper_1d")
    a = seed004.loss_analysis(r.gaits["loss"], r.settings.rho, mech)
    assert abs(a.mean_force - a.weight) <= 2e-3 * a.weight
    motor = seed004.scaling().motor(r.settings.rho, a.max_speed)
    assert a.loss == pytest.approx(2 * r.gaits["loss"].period * a.weight * a.sigma
                                   * motor.inertia / motor.peak_power)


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
