"""The studies at full resolution (``make test-slow``; CI runs the quick versions)."""

from __future__ import annotations

import importlib

import pytest

from pinleg.studies import STUDIES


@pytest.mark.slow
@pytest.mark.parametrize("name", list(STUDIES))
def test_full_study_runs_and_writes(name, tmp_path):
    module = importlib.import_module(STUDIES[name])
    results = module.run(module.Settings())
    files = module.write(results, tmp_path)
    assert all(f.stat().st_size > 0 for f in files)
    assert results.findings and all(
        f.verdict in ("agree", "disagree", "partly", "n/a") for f in results.findings
    )
