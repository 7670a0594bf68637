"""The quick studies' verdicts are those recorded in tests/data/quick_verdicts.json.

The speed work (issue 29) must not change a finding: the file was written from the quick
studies before it (commit a53464a) and is compared row by row. A deliberate change of a
study's findings updates the file in the same commit, and says why in the CHANGELOG.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pinleg import studies

RECORDED = Path(__file__).resolve().parent / "data" / "quick_verdicts.json"


@pytest.mark.parametrize("name", list(studies.STUDIES))
def test_quick_verdicts_are_the_recorded_ones(name):
    recorded = json.loads(RECORDED.read_text())[name]
    rows = studies.STUDIES[name].findings(studies.results(name, quick=True, processes=1))
    assert [(r.claim, r.verdict) for r in rows] == [tuple(x) for x in recorded]
