"""Geometry optimization of a bundled leg over its ``params.xacro`` values.

A :class:`DesignSpace` names some of a bundled robot's ``params.xacro`` properties (link
lengths, pivot positions, lever arms, bores) with bounds. Each candidate is rendered from the
robot's own xacro sources with those values (a copy of the sources in a temporary folder:
the user's files are never touched), built into a :class:`~pinleg.model.mechanism.Mechanism`
and evaluated by an objective function, :class:`GaitObjectives` for legs that walk: every
gait of a set run with :func:`~pinleg.analysis.run_gait`, the peak actuator force and the
positive actuator work per cycle. A candidate whose loops do not close, whose gait leaves the
strokes or the workspace or crosses a singularity is infeasible: an :class:`Evaluation` with
a violation and its reason, not a crash.

:func:`optimize` searches the space with a derivative-free global optimizer from a kept
library, seeded so that a run reproduces: SciPy's differential evolution for one objective,
pymoo's NSGA-II for several (the Pareto front). Evaluations go through any
``concurrent.futures.Executor`` (local processes, or a Dask cluster's
``Client.get_executor()``); each evaluation is deterministic, so the result does not depend
on the executor.
"""

from __future__ import annotations

import re
import shutil
import tempfile
import warnings
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import differential_evolution

from pinleg._optional import missing
from pinleg._parallel import progress_bar
from pinleg.analysis.run import run_gait
from pinleg.analysis.sizing import size_actuators
from pinleg.exceptions import InvalidInput, PinlegError, ShortStroke, UnknownName
from pinleg.gait.schedule import LegGait
from pinleg.model import registry
from pinleg.model.formats.urdf import load_urdf_text, xacro_to_urdf
from pinleg.model.mechanism import Mechanism

try:
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.problem import Problem
    from pymoo.optimize import minimize as pymoo_minimize
    from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting
except ImportError as err:
    raise missing(err, "Geometry optimization (pinleg.analysis.design)") from err

#: The objective value an infeasible candidate gets in the search (its violation added).
INFEASIBLE = 1e12


@dataclass(frozen=True)
class Variable:
    """A ``params.xacro`` property and its bounds (in the file's units)."""

    name: str
    low: float
    high: float


@dataclass(frozen=True)
class DesignSpace:
    """Some of a bundled robot's ``params.xacro`` properties, each within bounds.

    Raises:
        UnknownName: A variable the robot's ``params.xacro`` does not define.
        InvalidInput: Bounds that are not finite or not ``low < high``.
    """

    robot: str
    variables: tuple[Variable, ...]

    def __post_init__(self) -> None:
        known = registry.parameters(self.robot)
        for v in self.variables:
            if v.name not in known:
                raise UnknownName(
                    "parameter", v.name, sorted(known), f"params.xacro of {self.robot}"
                )
            if not (np.isfinite(v.low) and np.isfinite(v.high) and v.low < v.high):
                raise InvalidInput(v.name, f"bounds ({v.low}, {v.high}): finite, low < high")
        if not self.variables:
            raise InvalidInput("variables", "name at least one parameter")

    @property
    def names(self) -> tuple[str, ...]:
        """The variables' names."""
        return tuple(v.name for v in self.variables)

    @property
    def bounds(self) -> np.ndarray:
        """``(n, 2)`` lower and upper bounds."""
        return np.array([(v.low, v.high) for v in self.variables])

    def baseline(self) -> np.ndarray:
        """The bundled design's values."""
        known = registry.parameters(self.robot)
        return np.array([known[n] for n in self.names])

    def values(self, x: ArrayLike) -> dict[str, float]:
        """``{name: value}`` of a candidate.

        Raises:
            InvalidInput: The wrong number of values, NaN, or a value out of bounds.
        """
        x = np.asarray(x, dtype=float)
        if x.shape != (len(self.variables),) or not np.all(np.isfinite(x)):
            raise InvalidInput(
                "x", f"{len(self.variables)} finite values for {self.names}, got {x}"
            )
        lo, hi = self.bounds.T
        out = [
            n
            for n, xi, a, b in zip(self.names, x, lo, hi, strict=True)
            if not a - 1e-12 <= xi <= b + 1e-12
        ]
        if out:
            raise InvalidInput("x", f"{out} outside their bounds")
        return dict(zip(self.names, (float(v) for v in x), strict=True))

    def urdf(self, x: ArrayLike) -> str:
        """The candidate's URDF: the robot's xacro rendered with the candidate's values."""
        robot = registry.bundled(self.robot)
        root = robot.xacro.parent.parent  # robots/: the sources include ../common
        with tempfile.TemporaryDirectory(prefix="pinleg-design-") as tmp:
            copy = Path(tmp) / "robots"
            shutil.copytree(root, copy)
            params = copy / robot.params.relative_to(root)
            params.write_text(_replaced(params.read_text(), self.values(x), str(robot.params)))
            text = xacro_to_urdf(copy / robot.xacro.relative_to(root), dict(robot.mappings))
        return text.replace(str(copy) + "/", "")

    def mechanism(self, x: ArrayLike) -> Mechanism:
        """The candidate built and assembled (its reference posture closed).

        Raises:
            PinlegError: The candidate cannot be built (its loops do not close, ...).
        """
        values = ", ".join(f"{n}={v:.6g}" for n, v in self.values(x).items())
        return load_urdf_text(self.urdf(x), f"{self.robot} design ({values})", self.robot)


def _replaced(text: str, values: Mapping[str, float], source: str) -> str:
    """``params.xacro`` text with each named property's value replaced."""
    for name, value in values.items():
        pattern = re.compile(
            r'(<xacro:property\s+name="' + re.escape(name) + r'"\s+value=")[^"]*(")'
        )
        text, n = pattern.subn(rf"\g<1>{float(value)!r}\g<2>", text)
        if n != 1:
            raise InvalidInput(
                name,
                f"{source} defines it {n} times as a plain property; a "
                "design variable must be defined once",
            )
    return text


@dataclass(frozen=True)
class GaitObjectives:
    """A leg's objectives over a set of gaits (one cycle of each).

    Attributes:
        gaits: The leg gaits (:class:`~pinleg.gait.curves.LegGait`, foot paths in the hip
            frame).
        stance_force: Ground force on the foot in stance [N], world axes.
        samples: Samples per cycle.
    """

    gaits: tuple[LegGait, ...]
    stance_force: tuple[float, float, float]
    samples: int = 100

    def __call__(self, mech: Mechanism) -> dict[str, float]:
        """The objectives of one mechanism.

        ``peak_force`` (the largest actuator force over the gaits [N or N·m]),
        ``peak_force_use`` (the same over each actuator's force limit), ``positive_work``
        (the actuators' positive work, summed over the gaits [J]), and for a hydraulic leg
        ``supply_energy`` (a constant-pressure supply's energy, summed over the gaits [J])
        and ``supply_pressure`` (the largest pressure the supply must give [Pa]),
        :func:`~pinleg.analysis.sizing.size_actuators`.
        """
        peak = use = work = supply = pressure = 0.0
        limits = mech.actuator_effort_limits
        hydraulic = any(d.cylinder is not None for d in mech.drives.values())
        for g in self.gaits:
            res = run_gait(mech, g, stance_force=self.stance_force, samples=self.samples)
            forces = np.abs(res.tau_act).max(axis=0)
            peak = max(peak, float(forces.max()))
            use = max(use, float((forces / limits).max()))
            work += float(res.work().positive.sum())
            if hydraulic:
                sizing = size_actuators(mech, res)
                supply += sizing.supply_energy
                pressure = max(pressure, sizing.supply_pressure)
        out = {"peak_force": peak, "peak_force_use": use, "positive_work": work}
        if hydraulic:
            out.update(supply_energy=supply, supply_pressure=pressure)
        return out


@dataclass(frozen=True)
class Evaluation:
    """One candidate's outcome.

    Attributes:
        x: The variables' values.
        objectives: The objective values, empty when infeasible.
        violation: 0 for a feasible candidate, else 1.
        reason: Why it is infeasible ("" when feasible).
        short_strokes: The :class:`~pinleg.exceptions.ShortStroke` warnings of building the
            candidate (an actuator's declared stroke wider than its loops allow), kept here
            instead of printed: a search meets hundreds of them.
    """

    x: np.ndarray
    objectives: dict[str, float] = field(default_factory=dict)
    violation: float = 0.0
    reason: str = ""
    short_strokes: tuple[str, ...] = ()

    @property
    def feasible(self) -> bool:
        """Whether the candidate was built and evaluated."""
        return self.violation == 0


Objectives = Callable[[Mechanism], Mapping[str, float]]


def evaluate(space: DesignSpace, objectives: Objectives, x: ArrayLike) -> Evaluation:
    """Build and evaluate one candidate; an infeasible one is reported, not raised.

    The :class:`~pinleg.exceptions.ShortStroke` warnings of building it are recorded on the
    evaluation (``short_strokes``), not printed.
    """
    x = np.asarray(x, dtype=float)
    failed: PinlegError | None = None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ShortStroke)
        try:
            mech = space.mechanism(x)
        except PinlegError as err:
            failed = err
    strokes = tuple(str(w.message) for w in caught if issubclass(w.category, ShortStroke))
    for w in caught:  # every other warning goes on as it would have (outside the recording)
        if not issubclass(w.category, ShortStroke):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    if failed is not None:
        return Evaluation(x, {}, 1.0, f"{type(failed).__name__}: {failed}", strokes)
    try:
        values = dict(objectives(mech))
    except PinlegError as err:
        return Evaluation(x, {}, 1.0, f"{type(err).__name__}: {err}", strokes)
    return Evaluation(x, {k: float(v) for k, v in values.items()}, short_strokes=strokes)


@dataclass(frozen=True)
class Evaluator:
    """:func:`evaluate` of a space and objectives, picklable (what an executor's workers run)."""

    space: DesignSpace
    objectives: Objectives

    def __call__(self, x: np.ndarray) -> Evaluation:
        """Evaluate candidate ``x``."""
        return evaluate(self.space, self.objectives, x)


@dataclass(frozen=True)
class DesignResult:
    """What a search found.

    Attributes:
        space: The design space.
        minimized: The objectives minimized, in order.
        evaluations: Every candidate evaluated, in order.
        best: The best feasible candidates: the minimum (one objective) or the Pareto front
            (several), sorted by the first objective.
        baseline: The bundled design's evaluation.
    """

    space: DesignSpace
    minimized: tuple[str, ...]
    evaluations: tuple[Evaluation, ...]
    best: tuple[Evaluation, ...]
    baseline: Evaluation

    def table(self) -> str:
        """The best designs and the baseline, one line each."""
        head = " ".join(f"{n:>14}" for n in (*self.space.names, *self.minimized))
        lines = [f"{'':>10} {head}"]
        for label, ev in (("baseline", self.baseline), *(("best", e) for e in self.best)):
            cells = [*ev.x, *(ev.objectives.get(k, np.nan) for k in self.minimized)]
            lines.append(
                f"{label:>10} "
                + " ".join(f"{c:14.6g}" for c in cells)
                + ("" if ev.feasible else f"  infeasible: {ev.reason}")
            )
        n_bad = sum(not e.feasible for e in self.evaluations)
        lines.append(f"{len(self.evaluations)} candidates evaluated, {n_bad} infeasible")
        return "\n".join(lines)

    def save(self, folder: str | Path, overwrite: bool = False) -> list[Path]:
        """``designs.csv`` (every candidate) and ``best_<k>.urdf`` (each best design).

        Raises:
            FileExistsError: A file would be overwritten and ``overwrite`` is False.
        """
        folder = Path(folder)
        paths = [folder / "designs.csv"] + [
            folder / f"best_{k}.urdf" for k in range(len(self.best))
        ]
        there = [str(p) for p in paths if p.exists()]
        if there and not overwrite:
            raise FileExistsError(f"{', '.join(there)} exist")
        folder.mkdir(parents=True, exist_ok=True)
        cols = [*self.space.names, *self.minimized, "feasible", "reason"]
        rows = [
            ",".join(
                [
                    *(f"{v:.9g}" for v in e.x),
                    *(f"{e.objectives.get(k, np.nan):.9g}" for k in self.minimized),
                    str(int(e.feasible)),
                    '"' + e.reason.replace('"', "'") + '"',
                ]
            )
            for e in self.evaluations
        ]
        paths[0].write_text(",".join(cols) + "\n" + "\n".join(rows) + "\n")
        for path, ev in zip(paths[1:], self.best, strict=True):
            path.write_text(self.space.urdf(ev.x))
        return paths


def _scores(evaluations: Sequence[Evaluation], minimized: tuple[str, ...]) -> np.ndarray:
    """Objective matrix, infeasible candidates at :data:`INFEASIBLE`."""
    return np.array(
        [[e.objectives[k] if e.feasible else INFEASIBLE for k in minimized] for e in evaluations]
    )


def optimize(
    space: DesignSpace,
    objectives: Objectives,
    minimize: Sequence[str],
    population: int = 16,
    generations: int = 10,
    seed: int = 0,
    executor: Executor | None = None,
) -> DesignResult:
    """Search the space for the designs that minimize the named objectives.

    Args:
        space: The design space.
        objectives: ``mech -> {name: value}`` (e.g. :class:`GaitObjectives`).
        minimize: The objectives to minimize: one (differential evolution) or several
            (NSGA-II, the Pareto front).
        population: Candidates per generation.
        generations: Generations.
        seed: The random seed (the same seed reproduces the search).
        executor: Where the evaluations run (default: this process, one after another).

    Raises:
        InvalidInput: No objective, a population under 4 or no generation.
        UnknownName: An objective the function does not return (on the baseline).
    """
    minimized = tuple(minimize)
    if not minimized:
        raise InvalidInput("minimize", "name at least one objective")
    if population < 4 or generations < 1:
        raise InvalidInput(
            "population",
            f"need population >= 4 and generations >= 1, got {population} and {generations}",
        )
    task = Evaluator(space, objectives)
    baseline = task(space.baseline())
    if baseline.feasible:
        for k in minimized:
            if k not in baseline.objectives:
                raise UnknownName("objective", k, sorted(baseline.objectives), "objectives")
    evaluations: list[Evaluation] = []
    bar = progress_bar(desc=f"design {space.robot}", unit="design")

    def run(xs: np.ndarray) -> list[Evaluation]:
        xs = np.clip(np.atleast_2d(xs), *space.bounds.T)
        out = list(executor.map(task, list(xs))) if executor is not None else [task(x) for x in xs]
        evaluations.extend(out)
        bar.update(len(out))
        return out

    rng_seed = int(seed)
    if len(minimized) == 1:

        def scalar(xs: np.ndarray) -> np.ndarray:  # vectorized: xs is (n, popsize)
            return _scores(run(xs.T), minimized)[:, 0]

        differential_evolution(
            scalar,
            space.bounds,
            popsize=max(1, population // len(space.variables)),
            maxiter=generations,
            seed=rng_seed,
            polish=False,
            vectorized=True,
            updating="deferred",
            init="latinhypercube",
        )
        feasible = [e for e in evaluations if e.feasible]
        best: tuple[Evaluation, ...] = (
            (min(feasible, key=lambda e: e.objectives[minimized[0]]),) if feasible else ()
        )
    else:

        class _Problem(Problem):
            def __init__(self) -> None:
                super().__init__(
                    n_var=len(space.variables),
                    n_obj=len(minimized),
                    n_ieq_constr=1,
                    xl=space.bounds[:, 0],
                    xu=space.bounds[:, 1],
                )

            def _evaluate(self, xs, out, *args, **kwargs):  # noqa: ANN001, ANN002, ANN003
                found = run(xs)
                out["F"] = _scores(found, minimized)
                out["G"] = np.array([[e.violation - 0.5] for e in found])

        pymoo_minimize(
            _Problem(),
            NSGA2(pop_size=population),
            ("n_gen", generations),
            seed=rng_seed,
            verbose=False,
        )
        feasible = [e for e in evaluations if e.feasible]
        if feasible:
            scores = _scores(feasible, minimized)
            _, unique = np.unique(scores, axis=0, return_index=True)
            front = NonDominatedSorting().do(scores[unique], only_non_dominated_front=True)
            best = tuple(
                sorted(
                    (feasible[int(unique[i])] for i in front),
                    key=lambda e: e.objectives[minimized[0]],
                )
            )
        else:
            best = ()
    bar.close()
    return DesignResult(space, minimized, tuple(evaluations), best, baseline)
