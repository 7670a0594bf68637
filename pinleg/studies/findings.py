"""Findings tables: each claim of a paper, what pinleg measured, agree or not, and why."""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from matplotlib.figure import Figure


@dataclass(frozen=True)
class Finding:
    """One row of a findings table.

    Attributes:
        claim: What the paper says.
        measured: What pinleg measured (text built from computed numbers).
        verdict: ``"agree"``, ``"disagree"``, ``"partly"`` or ``"n/a"``.
        why: The reason, in particular for a disagreement.
    """

    claim: str
    measured: str
    verdict: str
    why: str


def share_verdict(share: float, agree: float = 0.9, partly: float = 0.5) -> str:
    """A claim about every case, by the share of cases where it holds."""
    return "agree" if share >= agree else "partly" if share >= partly else "disagree"


def spread_verdict(spread: float, agree: float = 0.05, partly: float = 0.15) -> str:
    """'Largely independent': the relative spread within ``agree`` (or ``partly``)."""
    return "agree" if spread <= agree else "partly" if spread <= partly else "disagree"


def count_verdict(holds: list[bool]) -> str:
    """A claim made of several parts (or cases): all hold, some (partly) or none."""
    return "agree" if all(holds) else "partly" if any(holds) else "disagree"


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
