"""Findings tables: each claim of a paper, what pinleg measured, agree or not, and why."""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

if TYPE_CHECKING:
    from matplotlib.figure import Figure


#: The verdicts a row can carry.
Verdict = Literal["agree", "partly", "disagree", "n/a"]
VERDICTS: tuple[Verdict, ...] = ("agree", "partly", "disagree", "n/a")


@dataclass(frozen=True)
class Check:
    """One condition of a row's criterion, stated so that it can fail, and its outcome.

    Attributes:
        text: What must hold, with the numbers it was judged on (e.g. "the peak within
            10 % of the paper's 1200 N: 1130 N").
        holds: Whether it held, computed from the study's results.
        part: The part of the claim the condition belongs to. A claim of several parts
            (several actuators, gaits, quantities) names them; the conditions of one part
            must all hold for the part to hold. ``""``: the claim has one part.
    """

    text: str
    holds: bool
    part: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "holds", bool(self.holds))  # numpy's bool_ is not JSON


def parts_of(checks: Sequence[Check]) -> dict[str, bool]:
    """Each part of a claim and whether it holds (all of its conditions hold)."""
    out: dict[str, bool] = {}
    for c in checks:
        out[c.part] = out.get(c.part, True) and bool(c.holds)
    return out


def verdict_of(checks: Sequence[Check]) -> Verdict:
    """The one verdict rule every findings row follows.

    No conditions: ``"n/a"`` (not judged; the row says why). Every part holds: ``"agree"``;
    none: ``"disagree"``; some parts of a claim of several parts: ``"partly"``. A claim of
    one part is never ``"partly"``: a condition that fails makes it ``"disagree"``.
    """
    if not checks:
        return "n/a"
    held = list(parts_of(checks).values())
    if all(held):
        return "agree"
    return "partly" if any(held) else "disagree"


def criterion_text(checks: Sequence[Check]) -> str:
    """The criterion as rendered in a row: each condition with its outcome."""
    out, seen = [], []
    for c in checks:
        label = ""
        if c.part and c.part not in seen:
            seen.append(c.part)
            label = f"{c.part}: "
        out.append(f"{label}{c.text} ({'holds' if c.holds else 'fails'})")
    return "; ".join(out)


@dataclass(frozen=True)
class Finding:
    """One row of a findings table.

    Build rows with :meth:`judge` (a verdict computed from the criterion's conditions by
    :func:`verdict_of`) or :meth:`not_judged` (``"n/a"`` with its reason); a row whose verdict
    differs from what its conditions give is refused when it is made.

    Attributes:
        claim: What the paper says.
        measured: What pinleg measured (text built from computed numbers).
        verdict: ``"agree"``, ``"disagree"``, ``"partly"`` or ``"n/a"``.
        why: The criterion, each condition with its outcome, and any remark.
        checks: The criterion's conditions with their outcomes (empty: not judged).
    """

    claim: str
    measured: str
    verdict: str
    why: str
    checks: tuple[Check, ...] = ()

    def __post_init__(self) -> None:
        expected = verdict_of(self.checks)
        if self.verdict != expected:
            raise ValueError(
                f"findings row {self.claim!r}: verdict {self.verdict!r} but its conditions "
                f"give {expected!r}; build rows with Finding.judge"
            )
        if not self.checks and not self.why.strip():
            raise ValueError(f"findings row {self.claim!r}: not judged, and no reason why")

    @classmethod
    def judge(cls, claim: str, measured: str, checks: Sequence[Check], note: str = "") -> Finding:
        """A row judged by its criterion: the verdict is :func:`verdict_of` ``checks``.

        ``why`` reads "Criterion: " and every condition with "(holds)" or "(fails)", then
        ``note`` (a remark on the criterion: why this tolerance, what a variant shows).
        """
        if not checks:
            raise ValueError(f"findings row {claim!r}: judged without conditions")
        why = "Criterion: " + criterion_text(checks) + "."
        if note:
            why += " " + note
        return cls(claim, measured, verdict_of(checks), why, tuple(checks))

    @classmethod
    def not_judged(cls, claim: str, measured: str, reason: str) -> Finding:
        """A row with verdict ``"n/a"``.

        ``reason`` says why it is not judged, and what the full study (or a model pinleg
        lacks) would measure.
        """
        return cls(claim, measured, "n/a", reason)


def largest_of(values: Sequence[float] | Any, names: Sequence[str], rel: float = 1e-6) -> str:
    """The name of the largest of ``values`` (by magnitude), or the tied ones as ``"a = b"``.

    Values within ``rel`` (relative) of the largest tie with it: a symmetric leg's two
    planar cylinders peak together, and naming the first as "the largest" would say more
    than was measured.
    """
    import numpy as np

    mag = np.abs(np.asarray(values, dtype=float))
    top = float(mag.max())
    return " = ".join(n for n, x in zip(names, mag, strict=True) if x >= top * (1 - rel))


def within(value: float, target: float, rel: float) -> bool:
    """``|value − target| ≤ rel·|target|`` (False for a non-finite value)."""
    import math

    return math.isfinite(value) and abs(value - target) <= rel * abs(target)


def to_markdown(rows: list[Finding]) -> str:
    """The table as GitHub-flavoured Markdown."""

    def cell(text: str) -> str:
        return text.replace("|", "\\|").replace("\n", " ")

    out = ["| claim (paper) | pinleg measures | verdict | why |", "|---|---|---|---|"]
    out += [f"| {cell(r.claim)} | {cell(r.measured)} | {r.verdict} | {cell(r.why)} |" for r in rows]
    return "\n".join(out) + "\n"


def save(rows: list[Finding], path: Path) -> None:
    """Write ``findings.md`` and ``findings.json`` next to each other."""
    path.with_suffix(".md").write_text(to_markdown(rows))
    path.with_suffix(".json").write_text(json.dumps([asdict(r) for r in rows], indent=2))


def save_figure(fig: Figure, path: Path, files: list[Path]) -> None:
    """Lay out, save (PNG, 110 dpi) and close a matplotlib figure; append its path."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    files.append(path)


def save_results(
    out: Path, stem: str, arrays: dict, rows: list[Finding], files: list[Path]
) -> list[Path]:
    """Write a study's data (``stem.npz``) and findings (``findings.md``, ``.json``).

    Appends both paths to ``files`` and returns it.
    """
    import numpy as np

    np.savez(out / f"{stem}.npz", **arrays)
    save(rows, out / "findings")
    files += [out / f"{stem}.npz", out / "findings.md"]
    return files
