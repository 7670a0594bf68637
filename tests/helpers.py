"""Sampling helpers for the tests."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin

import pinleg
from pinleg import kinematics as kin


def sample_actuators(
    m: pinleg.Mechanism, rng: np.random.Generator, n: int, spread: float
) -> list[np.ndarray]:
    """``n`` assembled configurations with actuators moved randomly around ``q0``.

    Each sample moves every actuator by up to ``spread`` times its half-range (capped), starting
    the assembly from the previous sample so the solver stays on the reference branch.
    """
    lo, hi = m.actuator_limits
    q0a = m.q0[m.actuated_q]
    half = np.minimum(np.minimum(hi - q0a, q0a - lo), 1.0)
    out = []
    for _ in range(n):
        qa = q0a + spread * half * rng.uniform(-1, 1, m.n_act)
        out.append(kin.assemble(m, q_act=qa, q_guess=m.q0))
    return out


def random_independent(m: pinleg.Mechanism, q: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """A random velocity of the independent coordinates, shape ``(len(independent_v),)``."""
    return rng.normal(size=len(m.independent_v))


def integrate(m: pinleg.Mechanism, q: np.ndarray, v: np.ndarray, dt: float) -> np.ndarray:
    return pin.integrate(m.model, q, v * dt)


def swap_legs(m):
    """The three-link biped's stance/swing relabelling, as its robot.toml states it."""
    from pinleg import dynamics as dyn
    from pinleg.model import registry

    spec = registry.bundled("three_link_biped").relabel
    return dyn.linear_relabel(m, spec["joints"], spec["matrix"])


#: Each quick study's (claim, verdict) rows, so that work on speed cannot move a verdict
#: unseen. A deliberate change of a study's findings rewrites the file (``python
#: tests/helpers.py --record [study ...]``) in the same commit and says why in the CHANGELOG.
RECORDED_VERDICTS = Path(__file__).resolve().parent / "data" / "quick_verdicts.json"


def lagrangian_hessian(p, x: np.ndarray, lam: np.ndarray, factor: float):
    """A problem's Lagrangian Hessian, dense and symmetric, and a function giving its
    gradient ``factor ∇f + Jᵀλ`` (to difference against)."""
    rows, cols = p.hessian_structure()
    hess = np.zeros((p.n, p.n))
    np.add.at(hess, (rows, cols), p.hessian_values(x, lam, factor))
    hess += np.tril(hess, -1).T

    def gradient(z):
        return factor * p.gradient(z) + p.jacobian(z).T @ lam

    return hess, gradient


def assert_directional_derivatives(p, x, rng, directions=3):
    """Jacobian, gradient and Lagrangian Hessian along random directions against central
    differences (every column at once: cheap on a large problem)."""
    jac = p.jacobian(x)
    hess, lagrangian_gradient = lagrangian_hessian(p, x, rng.normal(size=p.m), 0.7)
    h = 1e-6
    for _ in range(directions):
        e = rng.normal(size=p.n)
        ref = (p.constraint_values(x + h * e) - p.constraint_values(x - h * e)) / (2 * h)
        assert np.abs(jac @ e - ref).max() <= 1e-6 * max(1.0, np.abs(ref).max())
        gref = (p.objective(x + h * e) - p.objective(x - h * e)) / (2 * h)
        assert abs(p.gradient(x) @ e - gref) <= 1e-6 * max(1.0, abs(gref))
        href = (lagrangian_gradient(x + 1e-5 * e) - lagrangian_gradient(x - 1e-5 * e)) / 2e-5
        assert np.abs(hess @ e - href).max() <= 1e-4 * max(1.0, np.abs(href).max())


def assert_recorded_verdicts(name: str, results) -> None:
    """The quick study ``name``'s findings rows are the recorded ones, row by row."""
    import json

    from pinleg.studies import STUDIES

    recorded = json.loads(RECORDED_VERDICTS.read_text())[name]
    rows = STUDIES[name].findings(results)
    assert_rows_follow_the_rule(name, rows)
    assert [(r.claim, r.verdict) for r in rows] == [tuple(x) for x in recorded]


def assert_rows_follow_the_rule(name: str, rows) -> None:
    """Every row carries the verdict its criterion's conditions give, and says why if none.

    Run on each study's quick results by its own test module (through
    :func:`assert_recorded_verdicts`), so no study is computed twice in one test session.
    """
    from pinleg.studies.findings import VERDICTS, criterion_text, verdict_of

    assert rows, name
    placeholder = re.compile(r"\{[A-Za-z_][A-Za-z0-9_.]*(:[^{}]*)?\}")
    for r in rows:
        assert r.verdict in VERDICTS
        for text in (r.claim, r.measured, r.why):
            # an f-string's prefix forgotten: the name printed instead of its value
            assert not placeholder.search(text), (name, r.claim, placeholder.search(text))
        assert r.verdict == verdict_of(r.checks), (name, r.claim)
        if r.checks:
            # the criterion text shows each condition with its computed outcome
            assert r.why.startswith("Criterion: " + criterion_text(r.checks)), (name, r.claim)
        else:
            # not judged: the row says why (and never only "Not measured.")
            assert len(r.why.split()) >= 5, (name, r.claim, r.why)
            assert r.measured.strip() != "Not measured.", (name, r.claim)


def build_wheel(dest: Path) -> Path:
    """Build this checkout's wheel into ``dest`` (pip and hatchling, no network) and return it."""
    root = Path(__file__).resolve().parent.parent
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "-q",
            "--no-deps",
            "--no-build-isolation",
            "-w",
            str(dest),
            str(root),
        ],
        check=True,
        capture_output=True,
    )
    (wheel,) = dest.glob("pinleg-*.whl")
    return wheel


def record_verdicts(names: list[str] | None = None) -> None:
    """Rewrite :data:`RECORDED_VERDICTS` from the current code's quick studies (``names``:
    only those studies', the others' kept)."""
    import json

    from pinleg import studies
    from pinleg.studies import STUDIES

    out = json.loads(RECORDED_VERDICTS.read_text()) if names else {}
    for name in sorted(names or STUDIES):
        rows = STUDIES[name].findings(studies.results(name, quick=True))
        out[name] = [[r.claim, r.verdict] for r in rows]
    RECORDED_VERDICTS.write_text(
        json.dumps(dict(sorted(out.items())), indent=1, ensure_ascii=False) + "\n"
    )


if __name__ == "__main__" and sys.argv[1:2] == ["--record"]:
    record_verdicts(sys.argv[2:] or None)
