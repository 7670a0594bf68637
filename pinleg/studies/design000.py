"""Design study of the seed 000 leg: its geometry's Pareto front and where cylinder 8 dominates.

On ``hybrid_quadruped_leg`` (pinleg's own geometry: the seed gives no dimensions), with
its ``params.xacro`` values as design variables (:mod:`pinleg.analysis.design`):

1. the lateral linkage's region where the seed's claim holds: over a grid of cylinder 8's
   rod pin on the rocker (``hq_MP``) and its barrel pin's inboard offset (``hq_R_dy``), the
   actuator with the largest peak force on the seed's validation gait (lateral walking,
   100 mm steps), and where pinleg's geometry sits;
2. the Pareto front of the peak actuator force against the energy a constant-pressure
   hydraulic supply spends (straight and lateral walking), found by NSGA-II (seeded) over
   the planar lever ``hq_a`` and the two lateral-linkage pins, and where pinleg's geometry
   sits against it;
3. a findings table: the seed's claim judged at pinleg's geometry, the region and the
   front reported as pinleg's own findings.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pinleg import analysis, gait
from pinleg._parallel import process_pool
from pinleg.analysis.design import (
    DesignResult,
    DesignSpace,
    Evaluation,
    Evaluator,
    GaitObjectives,
    Variable,
    optimize,
)
from pinleg.analysis.run import GaitResult, run_gait
from pinleg.model.loader import load
from pinleg.model.mechanism import Mechanism
from pinleg.model.registry import bundled
from pinleg.studies.base import Animation, Study, describe, gait_animation
from pinleg.studies.findings import Check, Finding, largest_of, save_figure, save_results

ROBOT = "hybrid_quadruped_leg"
#: The seed's lateral cylinder.
LATERAL = "cyl8"


@dataclass(frozen=True)
class Settings:
    """The study's parameters.

    Attributes:
        step: Step length of both gaits [m] (the seed validates lateral walking at 100 mm).
        lift: Swing height [m].
        samples: Samples per gait cycle.
        lever: Bounds of ``hq_a`` [m].
        pin: Bounds of ``hq_MP`` [m].
        barrel: Bounds of ``hq_R_dy`` [m].
        grid: Samples of ``hq_MP`` in the lateral-linkage region.
        barrel_grid: Samples of ``hq_R_dy`` there.
        population: NSGA-II's population.
        generations: NSGA-II's generations.
        seed: NSGA-II's random seed.
    """

    step: float = 0.1
    lift: float = 0.06
    samples: int = 60
    lever: tuple[float, float] = (0.05, 0.12)
    # the region grid holds pinleg's leg (hq_MP 0.10, hq_R_dy 0.20 m) at steps of 1 and 5 cm
    pin: tuple[float, float] = (0.01, 0.15)
    barrel: tuple[float, float] = (0.10, 0.30)
    grid: int = 15
    barrel_grid: int = 5
    population: int = 16
    generations: int = 8
    seed: int = 0

    @classmethod
    def quick(cls) -> Settings:
        """A coarse run (seconds)."""
        return cls(samples=30, grid=4, barrel_grid=2, population=6, generations=1)


@dataclass(frozen=True)
class LateralPeaks:
    """Each actuator's peak force on one gait (a design objective per actuator)."""

    gait: gait.LegGait
    stance_force: tuple[float, float, float]
    samples: int

    def __call__(self, mech: Mechanism) -> dict[str, float]:
        """``{actuator: peak |force|}`` [N]."""
        res = run_gait(mech, self.gait, stance_force=self.stance_force, samples=self.samples)
        return dict(zip(res.actuators, np.abs(res.tau_act).max(axis=0).tolist(), strict=True))


@dataclass(frozen=True)
class Design000Results:
    """What the study computed.

    Attributes:
        settings: The settings.
        actuators: The leg's actuators.
        pins: ``hq_MP`` values of the region grid [m].
        barrels: ``hq_R_dy`` values of the region grid [m].
        peaks: Peak force per actuator on the lateral gait, ``(grid, grid, n_act)`` [N]
            (NaN where the design is infeasible).
        baseline_peaks: Those of pinleg's geometry.
        baseline_pins: pinleg's ``(hq_MP, hq_R_dy)``.
        front: The NSGA-II search.
        walk: pinleg's geometry on the lateral gait (the motion the report animates).
        short_strokes: Region grid designs on which an actuator cannot move over its whole
            declared stroke (:class:`~pinleg.exceptions.ShortStroke`, recorded per design).
        findings: The findings table.
    """

    settings: Settings
    actuators: tuple[str, ...]
    pins: np.ndarray
    barrels: np.ndarray
    peaks: np.ndarray
    baseline_peaks: np.ndarray
    baseline_pins: np.ndarray
    front: DesignResult
    walk: GaitResult | None = None
    short_strokes: int = 0
    findings: list[Finding] = field(default_factory=list)

    @property
    def lateral_share(self) -> np.ndarray:
        """Cylinder 8's peak over the largest other peak per grid design.

        Above 1 where the seed's claim holds; NaN where the design is infeasible.
        """
        k8 = self.actuators.index(LATERAL)
        others = np.delete(self.peaks, k8, axis=-1)
        return self.peaks[..., k8] / others.max(axis=-1)

    def crossing(self) -> float | None:
        """The ``hq_MP`` below which cylinder 8 is the most loaded, or None.

        At the grid's barrel offset nearest pinleg's, linear in ``1 / share`` between the
        samples; None when the share does not cross 1 in the box.
        """
        j = int(np.argmin(np.abs(self.barrels - self.baseline_pins[1])))
        share = self.lateral_share[:, j]
        for i in range(len(self.pins) - 1):
            a, b = share[i], share[i + 1]
            if np.isfinite(a) and np.isfinite(b) and (a - 1) * (b - 1) <= 0 and a != b:
                f = (1 / a - 1) / (1 / a - 1 / b)
                return float(self.pins[i] + f * (self.pins[i + 1] - self.pins[i]))
        return None


def _gaits(s: Settings) -> tuple[gait.LegGait, gait.LegGait, tuple[float, float, float]]:
    defaults = bundled(ROBOT).gait
    h = defaults["stance_height"]
    force = tuple(float(f) for f in defaults["stance_force"])
    return (
        gait.straight_walk(s.step, s.lift, height=h).leg,
        gait.lateral_walk(s.step, s.lift, height=h).leg,
        force,
    )  # type: ignore[return-value]


def run(settings: Settings | None = None, processes: int | None = None) -> Design000Results:
    """Run the study on ``processes`` worker processes (default: two)."""
    s = settings or Settings()
    straight, lateral, force = _gaits(s)
    region = DesignSpace(ROBOT, (Variable("hq_MP", *s.pin), Variable("hq_R_dy", *s.barrel)))
    peaks_of = Evaluator(region, LateralPeaks(lateral, force, s.samples))
    pins, barrels = np.linspace(*s.pin, s.grid), np.linspace(*s.barrel, s.barrel_grid)
    points = [np.array([p, b]) for p in pins for b in barrels]
    done = analysis.sweep(peaks_of, points, processes=processes or 2, label="design 000 region")
    base = peaks_of(region.baseline())
    actuators = tuple(base.objectives)
    peaks = np.array(
        [[e.objectives[a] if e.feasible else np.nan for a in actuators] for e in done]
    ).reshape(s.grid, s.barrel_grid, len(actuators))
    space = DesignSpace(
        ROBOT,
        (Variable("hq_a", *s.lever), Variable("hq_MP", *s.pin), Variable("hq_R_dy", *s.barrel)),
    )
    objectives = GaitObjectives((straight, lateral), force, s.samples)
    workers = processes or 2
    with process_pool(workers) if workers > 1 else contextlib.nullcontext() as pool:
        front = optimize(
            space,
            objectives,
            ("peak_force", "supply_energy"),
            s.population,
            s.generations,
            s.seed,
            pool,
        )
    out = Design000Results(
        s,
        actuators,
        pins,
        barrels,
        peaks,
        np.array([base.objectives[a] for a in actuators]),
        region.baseline(),
        front,
        run_gait(load(ROBOT), lateral, stance_force=force, samples=s.samples),
        short_strokes=sum(bool(e.short_strokes) for e in done),
    )
    return Design000Results(**{**out.__dict__, "findings": findings(out)})


def _dominated_by(
    front: tuple[Evaluation, ...], base: Evaluation, keys: tuple[str, ...]
) -> list[Evaluation]:
    """The front's designs at least as good as ``base`` in every objective, better in one."""
    b = [base.objectives[k] for k in keys]
    return [
        e
        for e in front
        if all(e.objectives[k] <= v for k, v in zip(keys, b, strict=True))
        and any(e.objectives[k] < v for k, v in zip(keys, b, strict=True))
    ]


def _lateral_row(r: Design000Results) -> Finding:
    """The quadruped paper's claim, judged on the leg: cylinder 8 the most loaded.

    At pinleg's geometry, the stand-in for the paper's leg (the seed gives no dimensions).
    """
    k8 = r.actuators.index(LATERAL)
    others = np.delete(r.baseline_peaks, k8)
    names = [a for a in r.actuators if a != LATERAL]
    top = largest_of(others, names)
    base_share = float(r.baseline_peaks[k8] / others.max())
    return Finding.judge(
        "The lateral cylinder (8) is the most loaded actuator on lateral walking (seed 000).",
        f"At pinleg's geometry (hq_MP {r.baseline_pins[0]:.3g} m, hq_R_dy "
        f"{r.baseline_pins[1]:.3g} m), lateral walking with {1e3 * r.settings.step:.0f} mm "
        f"steps: cylinder 8 peaks at {r.baseline_peaks[k8]:.4g} N, the most loaded other, "
        f"{top}, at {others.max():.4g} N",
        [
            Check(
                f"cylinder 8's peak over the largest other ({top}) at pinleg's geometry, "
                f"{r.baseline_peaks[k8]:.4g} N / {others.max():.4g} N = {base_share:.2f}, "
                "needs to be above 1",
                bool(base_share > 1),
            )
        ],
        note="The seed gives no dimensions: pinleg's geometry stands in for the paper's leg. "
        "The seed claims it for every hybrid motion with lateral stepping; the study runs "
        "lateral walking (the seed's validation gait). "
        "Where in a box of lateral-linkage geometries the claim holds is pinleg's own "
        "finding (the next row), not a verdict on the claim.",
    )


def _region_row(r: Design000Results) -> Finding:
    """Pinleg's finding: where in the lateral-linkage box cylinder 8 is the most loaded."""
    s = r.settings
    share_map = r.lateral_share
    feasible = np.isfinite(share_map)
    share = float((share_map[feasible] > 1).mean()) if feasible.any() else 0.0
    cross = r.crossing()
    measured = (
        f"Over hq_MP {s.pin[0]:.3g}-{s.pin[1]:.3g} m x hq_R_dy {s.barrel[0]:.3g}-"
        f"{s.barrel[1]:.3g} m ({s.grid}x{s.barrel_grid} designs, {int(feasible.sum())} "
        f"feasible) cylinder 8 is the most loaded in {share:.0%} of the designs"
    )
    if r.short_strokes:
        measured += (
            f" (on {r.short_strokes} of them an actuator cannot move over its whole declared "
            "stroke: the loops stop it; recorded per design, Evaluation.short_strokes)"
        )
    if cross is not None:
        j = int(np.argmin(np.abs(r.barrels - r.baseline_pins[1])))
        at = r.barrels[j]
        offset = (
            "at pinleg's barrel offset"
            if abs(at - r.baseline_pins[1]) < 1e-9
            else f"at the grid's barrel offset nearest pinleg's {r.baseline_pins[1]:.3g} m, "
            f"hq_R_dy = {at:.3g} m,"
        )
        measured += (
            f"; {offset} it becomes the most loaded below hq_MP = "
            f"{cross:.3g} m, a rocker lever {r.baseline_pins[0] / cross:.2g} times shorter "
            "than pinleg's"
        )
    if feasible.any() and share > 0:
        held = np.argwhere(feasible & (np.nan_to_num(share_map, nan=0.0) > 1))
        lo_pin = float(r.pins[held[:, 0]].max())
        if held[:, 0].max() == 0:
            measured += (
                f"; every such design has hq_MP = {r.pins[0]:.3g} m, the box's lower bound "
                "(an edge of the chosen box)"
            )
        else:
            measured += f"; such designs reach up to hq_MP = {lo_pin:.3g} m"
    elif share == 0:
        measured += ": the planar cylinders carry the stance load through the pantograph everywhere"
    return Finding.not_judged(
        "(pinleg) Where in the lateral-linkage geometry box cylinder 8 is the most loaded on "
        "lateral walking (not a claim of the seed: it gives no dimensions).",
        measured,
        "Not judged: pinleg's finding, no paper claim. The share of designs depends on the "
        "box pinleg chose; the claim itself is judged on pinleg's geometry (the row above).",
    )


def _front_row(r: Design000Results) -> Finding:
    """A variant of pinleg's: the assumed geometry against the force / energy front."""
    s = r.settings
    fr = r.front
    keys = fr.minimized
    if fr.baseline.feasible and fr.best:
        better = _dominated_by(fr.best, fr.baseline, keys)
        low = min(e.objectives["peak_force"] for e in fr.best)
        measured = (
            f"{len(fr.evaluations)} designs searched (NSGA-II, seed {s.seed}), "
            f"{sum(not e.feasible for e in fr.evaluations)} infeasible; the front has "
            f"{len(fr.best)} designs, peak force {low:.4g} N at best against "
            f"pinleg's {fr.baseline.objectives['peak_force']:.4g} N, supply energy "
            f"{min(e.objectives['supply_energy'] for e in fr.best):.4g} J at best "
            f"against {fr.baseline.objectives['supply_energy']:.4g} J (a constant-pressure "
            "supply's energy, summed over one straight and one lateral cycle)"
        )
        if better:
            best = min(better, key=lambda e: e.objectives["peak_force"])
            bounds = [(v.low, v.high) for v in fr.space.variables]
            moved = ", ".join(
                f"{n} {a:.3g} -> {b:.3g} m"
                + (
                    f" (near its bound {lo if abs(b - lo) < abs(b - hi) else hi:.3g} m)"
                    if min(abs(b - lo), abs(b - hi)) <= 0.02 * (hi - lo)
                    else ""
                )
                for n, a, b, (lo, hi) in zip(
                    fr.space.names, fr.baseline.x, best.x, bounds, strict=True
                )
                if abs(b - a) > 1e-9
            )
            count = (
                "1 front design dominates"
                if len(better) == 1
                else f"{len(better)} front designs dominate"
            )
            why = f"{count} pinleg's geometry; the one with the lowest peak moves {moved}"
        else:
            why = "no design found dominates pinleg's geometry: it lies on the front"
    else:
        measured, why = "no feasible design found", "the search found no feasible design"
    return Finding.not_judged(
        "(pinleg) Where the assumed geometry sits against the peak-force / supply-energy front "
        "(not a claim of the seed: it gives no dimensions).",
        f"{measured}: {why}",
        "Not judged: pinleg's finding, no paper claim (the seed gives no dimensions to place "
        f"on the front). The search here: a population of {s.population} over "
        f"{s.generations} generation{'s' if s.generations != 1 else ''} (the full settings "
        f"{Settings().population} × {Settings().generations}, the quick ones "
        f"{Settings.quick().population} × {Settings.quick().generations}).",
    )


def findings(r: Design000Results) -> list[Finding]:
    """The findings table from the computed arrays, one row per claim."""
    return [_lateral_row(r), _region_row(r), _front_row(r)]


def write(r: Design000Results, out: Path) -> list[Path]:
    """Figures, data and the findings table into ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    fr = r.front
    ok = [e for e in fr.evaluations if e.feasible]
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    if ok:
        ax.scatter(
            [e.objectives["peak_force"] for e in ok],
            [e.objectives["supply_energy"] for e in ok],
            s=10,
            c="0.7",
            label="designs searched",
        )
    ax.plot(
        [e.objectives["peak_force"] for e in fr.best],
        [e.objectives["supply_energy"] for e in fr.best],
        "o-",
        c="tab:red",
        label="front",
    )
    if fr.baseline.feasible:
        ax.plot(
            fr.baseline.objectives["peak_force"],
            fr.baseline.objectives["supply_energy"],
            "*",
            ms=14,
            c="k",
            label="pinleg's geometry",
        )
    ax.set(
        xlabel="peak actuator force [N]",
        ylabel="supply energy per two cycles [J]",
        title="hybrid_quadruped_leg: peak force against hydraulic supply energy",
    )
    ax.legend()
    save_figure(fig, out / "front.png", files)
    fig, ax = plt.subplots(figsize=(6.5, 5))
    share = r.lateral_share
    art = ax.pcolormesh(
        r.barrels,
        r.pins,
        share,
        shading="nearest",
        cmap="coolwarm",
        norm=matplotlib.colors.LogNorm(
            vmin=min(0.1, np.nanmin(share)), vmax=max(10.0, np.nanmax(share))
        ),
    )
    fig.colorbar(art, ax=ax, label="cylinder 8's peak / the largest other (lateral walk)")
    if len(r.barrels) > 1 and np.nanmin(share) < 1 < np.nanmax(share):
        ax.contour(r.barrels, r.pins, share, levels=[1.0], colors="k", linewidths=1.2)
    names = fr.space.names
    i_mp, i_dy = names.index("hq_MP"), names.index("hq_R_dy")
    ax.plot(
        [e.x[i_dy] for e in fr.best],
        [e.x[i_mp] for e in fr.best],
        "o",
        c="tab:red",
        mfc="none",
        label="front designs",
    )
    ax.plot(
        r.baseline_pins[1],
        r.baseline_pins[0],
        "*",
        ms=14,
        c="w",
        mec="k",
        label="pinleg's geometry",
    )
    ax.set(
        xlabel="hq_R_dy: cylinder 8 barrel pin inboard [m]",
        ylabel="hq_MP: cylinder 8 rod pin on the rocker [m]",
        title="where the seed's claim (cylinder 8 most loaded) holds",
    )
    ax.legend(loc="best", fontsize=8)
    save_figure(fig, out / "region.png", files)
    files += fr.save(out / "designs", overwrite=True)
    arrays = {
        "pins": r.pins,
        "barrels": r.barrels,
        "peaks": r.peaks,
        "lateral_share": share,
        "baseline_peaks": r.baseline_peaks,
        "baseline_pins": r.baseline_pins,
        "actuators": np.array(r.actuators),
    }
    return save_results(out, "design000", arrays, r.findings, files)


def animation(r: Design000Results) -> Animation | None:
    """Pinleg's geometry on the lateral gait, with the stance force and cylinder forces."""
    return None if r.walk is None else gait_animation(ROBOT, r.walk)


STUDY = Study(
    "design000",
    "000",
    ROBOT,
    *describe(__doc__),
    settings=Settings,
    run=run,
    write=write,
    findings=lambda r: r.findings,
    animation=animation,
    typical=35,  # s, measured on the 2-core machine
)
