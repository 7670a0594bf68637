"""The studies at full resolution (``make test-slow``; CI runs the quick versions)."""

from __future__ import annotations

import pytest

from pinleg.studies import STUDIES


@pytest.mark.slow
@pytest.mark.parametrize("name", list(STUDIES))
def test_full_study_runs_and_writes(name, tmp_path):
    study = STUDIES[name]
    results = study.run(study.make_settings())
    files = study.write(results, tmp_path)
    assert all(f.stat().st_size > 0 for f in files)
    rows = study.findings(results)
    assert rows and all(f.verdict in ("agree", "disagree", "partly", "n/a") for f in rows)
