"""One verdict rule for every findings row: the verdict is what the criterion's conditions give.

A row is built from its conditions (``Check``), each stated so that it can fail and judged on
the study's numbers; ``verdict_of`` turns them into the verdict, and a row whose verdict differs
from its conditions' is refused when it is made. Every study's rows are checked on the quick
settings by the study's own test module (helpers.assert_rows_follow_the_rule); the full report
builds the same rows, so the same refusal guards it.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from pinleg.studies import STUDIES
from pinleg.studies.findings import Check, Finding, verdict_of


def test_the_rule():
    yes, no = Check("a", True), Check("b", False)
    assert verdict_of([]) == "n/a"
    assert verdict_of([yes]) == "agree"
    assert verdict_of([no]) == "disagree"
    # conditions of one part: all must hold, else the one-part claim disagrees (never partly)
    assert verdict_of([yes, no]) == "disagree"
    # parts of a claim: some hold, partly
    assert verdict_of([Check("a", True, "cyl2"), Check("b", False, "cyl4")]) == "partly"
    assert verdict_of([Check("a", True, "x"), Check("b", False, "x"), Check("c", True, "y")]) == (
        "partly"
    )
    assert verdict_of([Check("a", False, "x"), Check("c", False, "y")]) == "disagree"


def test_a_row_cannot_contradict_its_conditions():
    with pytest.raises(ValueError, match="conditions give 'disagree'"):
        Finding("claim", "m", "partly", "why", (Check("the orbit keeps F_z > 0", False),))
    with pytest.raises(ValueError, match="no reason"):
        Finding.not_judged("claim", "m", " ")
    with pytest.raises(ValueError, match="without conditions"):
        Finding.judge("claim", "m", [])
    row = Finding.judge("claim", "m", [Check("x ≤ 1: 2", False)], "A remark.")
    assert row.verdict == "disagree"
    assert row.why == "Criterion: x ≤ 1: 2 (fails). A remark."


@pytest.mark.parametrize("name", sorted(STUDIES))
def test_every_study_checks_its_rows_by_the_rule(name):
    """Each study's own test module runs the rule on its quick results
    (helpers.assert_recorded_verdicts calls helpers.assert_rows_follow_the_rule), so the
    studies are computed once per session, not here again."""
    module = Path(__file__).resolve().parent / f"test_{name}.py"
    assert f'assert_recorded_verdicts("{name}"' in module.read_text(), module


def test_the_rule_check_refuses_a_row_without_a_reason():
    from helpers import assert_rows_follow_the_rule

    good = Finding.judge("claim", "m", [Check("x ≤ 1: 0.5", True)])
    assert_rows_follow_the_rule("toy", [good])
    terse = Finding.not_judged("claim", "Not measured.", "not run")
    with pytest.raises(AssertionError):
        assert_rows_follow_the_rule("toy", [good, terse])


def test_the_rule_check_refuses_an_unformatted_placeholder():
    """A row whose text prints a name in braces (an f-string's prefix forgotten) is refused."""
    from helpers import assert_rows_follow_the_rule

    good = Finding.judge("claim", "|θ̇| ≥ 0.05 rad/s", [Check("x ≤ 1: 0.5", True)])
    assert_rows_follow_the_rule("toy", [good])
    bad = Finding.judge("claim", "|θ̇| ≥ {PAPER_MIN_RATE} rad/s", [Check("x ≤ 1: 0.5", True)])
    with pytest.raises(AssertionError):
        assert_rows_follow_the_rule("toy", [bad])
