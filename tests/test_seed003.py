"""Seed 003: the study's numbers come from the zero dynamics, and its verdicts can disagree."""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from pinleg import studies
from pinleg.studies import seed003


@functools.cache
def results():
    return studies.results("seed003", quick=True, processes=1)


def verdicts(r):
    return [f.verdict for f in seed003.findings(r)]


def row(r, key):
    return next(f for f in seed003.findings(r) if key in f.claim)


def test_the_papers_problem_comes_first_and_keeps_its_box():
    """Degree 4, the box on all eight parameters, nothing pinleg adds; listed first."""
    r = results()
    assert seed003.findings(r)[0].claim.startswith("Optimization in the zero dynamics (fmincon")
    p = r.paper
    assert p.form == seed003.PAPER and p.form.degree == 4 and p.form.mu is None
    assert p.form.clearance is None and p.form.box
    g = p.gait
    assert g.alpha.shape == (5, 2)
    z, (eps, eps_v) = seed003.SEED_GUESS, seed003.SEED_EPS
    tol = 1e-7
    assert z["z"][0] - eps - tol <= g.theta_minus <= z["z"][0] + eps + tol
    assert z["z"][1] - eps_v - tol <= g.rate_minus <= 0
    guess = seed003._guess_coefficients()
    assert np.all(np.abs(g.alpha[2:5] - guess) <= eps + tol)
    # the fixed point of its curves is the transcription's own q̇1⁻ (the orbit is exact)
    assert p.converged and np.isfinite(g.rate_minus) and g.min_normal > 0
    # the active bounds are reported in the paper's names, and they are at the box
    for text in p.active:
        assert text.startswith(("q1⁻", "q̇1⁻", "α3", "α4", "α5"))


def test_each_variant_changes_one_thing():
    r = results()
    paper = seed003.PAPER
    fields = ("degree", "box", "min_rate", "clearance", "mu")
    for name, d in r.variants.items():
        changed = [f for f in fields if getattr(d.form, f) != getattr(paper, f)]
        assert len(changed) == 1, (name, changed)
        assert d.form.why
        assert row(r, f"variant of the paper's problem: {name}").verdict == "n/a"
    friction = next(d for d in r.variants.values() if d.form.mu is not None)
    assert friction.gait.max_friction <= friction.form.mu + 1e-2  # between the nodes


def test_the_manual_f_is_read_as_the_paper_states_it():
    """Degree 4: its q2 ends at 0.3940, not at −2 q1⁻, so the swing foot is off the ground
    where the step ends; the criterion fails on computed numbers and flips with them."""
    r = results()
    assert r.seed_manual.alpha.shape == (5, 2)
    assert abs(r.seed_manual.alpha[-1, 0] - seed003.SEED_F[4]) <= 1e-12
    assert abs(r.seed_touchdown) > seed003.TOUCHDOWN_TOL
    assert row(r, "manually tuned").verdict == "disagree"
    good = dataclasses.replace(r.seed_manual, rate_minus=seed003.SEED_F[1], min_normal=1.0)
    flipped = dataclasses.replace(r, seed_manual=good, seed_touchdown=0.0)
    assert row(flipped, "manually tuned").verdict == "agree"
    # the paper's problem's row turns with its data too: its swing foot dips through the
    # ground after mid-step (nothing in the paper's problem keeps it up)
    g = r.paper.gait
    assert g.ahead_height < -seed003.TOUCHDOWN_TOL
    assert g.impulse_normal > 0 and g.trailing_lift >= 0
    assert row(r, "(fmincon").verdict == "disagree"
    clear = r.paper._replace(gait=dataclasses.replace(g, ahead_height=0.0))
    assert row(dataclasses.replace(r, paper=clear), "(fmincon").verdict == "agree"
    for change in ({"min_normal": -1.0}, {"impulse_normal": -1.0}, {"trailing_lift": -0.1}):
        broken = clear._replace(gait=dataclasses.replace(clear.gait, **change))
        assert row(dataclasses.replace(r, paper=broken), "(fmincon").verdict == "disagree"
    failed = clear._replace(converged=False)
    assert row(dataclasses.replace(r, paper=failed), "(fmincon").verdict == "disagree"


def test_the_degree_5_reading_of_the_seed_f_is_a_named_variant():
    """The unstated torso coefficient that makes the seed's q̇1⁻ periodic is found, and the
    gait it gives is measured in the manual f's row, as pinleg's variant."""
    r = results()
    assert r.seed_periodic is not None
    assert abs(r.seed_periodic.rate_minus - seed003.SEED_F[1]) <= 1e-6
    assert abs(r.seed_periodic.theta_minus - seed003.SEED_F[0]) <= 1e-12
    assert "pinleg's variant, degree 5" in row(r, "manually tuned").measured


def test_the_optima_are_feasible_orbits_and_each_is_cheapest_under_its_own_cost():
    r = results()
    for key, g in r.optima.items():
        assert np.isfinite(g.rate_minus) and 0 < g.eigenvalue < 1
        assert g.min_normal > 0 and g.max_friction <= r.settings.mu + 1e-6
        assert g.costs[key] <= min(o.costs[key] for o in r.optima.values()) * 1.001
        assert r.solver[key][-1][3] <= 1e-8  # the last solve's violation
        assert [what for what, *_ in r.solver[key]][0].startswith("smooth start (")
        assert all(it > 0 and wall > 0 for _, it, wall, _ in r.solver[key])
    # holding the foot above the ground where the kneeless legs cross costs more
    key = next(iter(seed003.COSTS))
    assert r.other_clearance.costs[key] > r.optima[key].costs[key]


def test_the_walks_converge_and_the_full_order_map_has_the_restricted_slope():
    """The perturbed and the torque-clipped walks converge at the restricted map's pace;
    the full-order return map's dominant eigenvalue is that slope, the rest near zero."""
    r = results()
    slope = r.optima[next(iter(seed003.COSTS))].eigenvalue
    for walk in (r.walk, r.saturated):
        assert walk.distance[-1] <= walk.distance[0] * (slope + 0.03) ** (len(walk.distance) - 1)
        assert np.abs(walk.friction_ratio).max() <= r.settings.mu
    assert r.saturated.saturated > 0  # the limit was reached
    # the walks start off the curves, and the controller brings them onto them
    for walk in (r.walk, r.saturated):
        assert abs(walk.output_error[0] - r.settings.offset) <= 1e-6
        assert walk.output_error[walk.t > walk.first_impact].max() <= seed003.OUTPUT_TOL
    stuck = dataclasses.replace(r.walk, output_error=np.full_like(r.walk.output_error, 0.05))
    assert row(dataclasses.replace(r, walk=stuck), "Feedback").verdict == "disagree"
    assert abs(abs(r.eigenvalues[0]) - slope) <= 0.01
    assert np.abs(r.eigenvalues[1:]).max() <= 1e-3


def test_the_verdict_rules_turn_with_their_data():
    r = results()
    walk, full, cycles = "Feedback linearization", "constraint surface", "Different cost"
    assert [row(r, k).verdict for k in (full, walk)] == ["agree", "agree"]
    slow = dataclasses.replace(r.walk, distance=r.walk.distance[0] * 1.1 ** np.arange(8))
    assert row(dataclasses.replace(r, walk=slow), walk).verdict == "disagree"
    off = dataclasses.replace(r.full_order, objective=1.2 * r.full_order.zd_objective)
    assert row(dataclasses.replace(r, full_order=off), full).verdict == "disagree"
    same = dict.fromkeys(r.optima, next(iter(r.optima.values())))
    assert row(dataclasses.replace(r, optima=same), cycles).verdict == "disagree"


def test_the_study_writes_its_figures_and_table(tmp_path):
    files = seed003.write(results(), tmp_path)
    names = {f.name for f in files}
    assert {
        "phase_portrait.png",
        "gait.png",
        "walk_convergence.png",
        "walk.png",
        "findings.md",
    } <= names
    assert "| claim (paper) |" in (tmp_path / "findings.md").read_text()


def test_the_quick_verdicts_are_the_recorded_ones():
    """No verdict changed with the speed work (tests/data/quick_verdicts.json)."""
    from helpers import assert_recorded_verdicts

    assert_recorded_verdicts("seed003", results())


def test_every_solve_reports_its_own_iterations_and_time():
    """The other clearance's re-solve (from pinleg's optimum) too, in pinleg's row."""
    r = results()
    what, iterations, wall, violation = r.other_solve
    assert iterations > 0 and wall > 0 and violation <= 1e-8
    text = row(r, "pinleg's formulation (all five variants at once)").measured
    assert f"IPOPT {iterations} iterations in {wall:.1f} s" in text
