"""Geometry optimization over params.xacro (pinleg.analysis.design), locally and on Dask."""

from __future__ import annotations

import numpy as np
import pytest

from pinleg import gait
from pinleg.analysis import sweep
from pinleg.analysis.design import (
    DesignSpace,
    Evaluator,
    GaitObjectives,
    Variable,
    evaluate,
    optimize,
)
from pinleg.app.cli import main
from pinleg.exceptions import InvalidInput, UnknownName
from pinleg.model import registry

SPACE = DesignSpace(
    "hybrid_quadruped_leg", (Variable("hq_a", 0.05, 0.12), Variable("hq_MP", 0.06, 0.14))
)
GAITS = GaitObjectives(
    (
        gait.straight_walk(0.1, 0.06, height=-0.43).leg,
        gait.lateral_walk(0.1, 0.06, height=-0.43).leg,
    ),
    (0.0, 0.0, 1200.0),
    30,
)


def test_a_candidate_is_the_robot_rendered_with_its_values():
    params = registry.bundled("hybrid_quadruped_leg").params
    before = params.read_text()
    base = SPACE.mechanism(SPACE.baseline())
    assert SPACE.baseline() == pytest.approx([0.08, 0.10])
    from conftest import mech

    def pivots(m):
        return np.array([p.translation for p in m.model.jointPlacements])

    bundled = mech("hybrid_quadruped_leg")
    assert np.abs(pivots(base) - pivots(bundled)).max() < 1e-12  # the baseline: the bundled
    other = SPACE.mechanism([0.1, 0.12])
    assert np.abs(pivots(other) - pivots(bundled)).max() > 1e-3  # the levers moved pivots
    assert params.read_text() == before  # the sources are not touched
    assert "0.12" in other.source and "hq_MP" in other.source


def test_stronger_levers_lower_the_peak_force_and_infeasible_designs_are_reported():
    base = evaluate(SPACE, GAITS, SPACE.baseline())
    longer = evaluate(SPACE, GAITS, [0.12, 0.10])
    assert base.feasible and longer.feasible
    assert longer.objectives["peak_force"] < base.objectives["peak_force"]
    tiny = DesignSpace("hybrid_quadruped_leg", (Variable("hq_l", 0.05, 0.3),))
    bad = evaluate(tiny, GAITS, [0.05])  # a rhombus too short to reach the stance height
    assert not bad.feasible and bad.objectives == {} and "TargetOutOfWorkspace" in bad.reason


def _actuators(mech):
    return {"actuators": float(mech.n_act)}


def test_a_candidate_with_a_short_stroke_records_it_instead_of_printing_it():
    """A geometry search meets hundreds of them (design 000's region: about 100 lines of
    warnings in the demo's output); each evaluation keeps its own."""
    import warnings

    from pinleg.exceptions import ShortStroke

    region = DesignSpace(
        "hybrid_quadruped_leg", (Variable("hq_MP", 0.01, 0.1), Variable("hq_R_dy", 0.1, 0.3))
    )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        short = evaluate(region, _actuators, [0.0189343, 0.3])
        base = evaluate(region, _actuators, region.baseline())
    assert not [w for w in caught if issubclass(w.category, ShortStroke)]
    assert short.feasible and short.objectives == {"actuators": 3.0}
    assert (
        len(short.short_strokes) == 1
        and "actuator 'cyl8' is declared over" in (short.short_strokes[0])
    )
    assert base.short_strokes == ()
    with pytest.warns(ShortStroke, match="cyl8"):  # outside a search it is still warned
        region.mechanism([0.0189343, 0.3])


def test_other_warnings_of_a_candidate_go_on_once():
    """Only ShortStroke is recorded; any other warning of building a candidate is warned as
    it would have been, once (re-warned inside the recording, it looped for ever)."""
    import warnings

    class Warns:
        def mechanism(self, x):
            warnings.warn("another warning", UserWarning, stacklevel=1)
            return "a mechanism"

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        e = evaluate(Warns(), lambda m: {"one": 1.0}, [0.0])
    assert e.feasible and e.objectives == {"one": 1.0} and e.short_strokes == ()
    assert [str(w.message) for w in caught] == ["another warning"]


def test_the_search_reproduces_with_its_seed_and_finds_a_front():
    one = optimize(
        SPACE, GAITS, ("peak_force", "positive_work"), population=6, generations=2, seed=3
    )
    two = optimize(
        SPACE, GAITS, ("peak_force", "positive_work"), population=6, generations=2, seed=3
    )
    assert [e.x.tolist() for e in one.evaluations] == [e.x.tolist() for e in two.evaluations]
    assert one.best and all(e.feasible for e in one.best)
    worse = [e for e in one.evaluations if e.feasible]
    for b in one.best:  # nothing evaluated dominates a member of the front
        for e in worse:
            assert not all(e.objectives[k] <= b.objectives[k] for k in one.minimized) or all(
                e.objectives[k] == b.objectives[k] for k in one.minimized
            )
    single = optimize(SPACE, GAITS, ("peak_force",), population=6, generations=2, seed=3)
    assert single.best[0].objectives["peak_force"] == min(
        e.objectives["peak_force"] for e in single.evaluations if e.feasible
    )
    assert single.best[0].objectives["peak_force"] < single.baseline.objectives["peak_force"]


def test_the_search_is_the_same_on_a_dask_cluster():
    """On two worker processes (dask pickles the evaluator as a spawned pool would: one
    executor suffices, test_sweep covers the local pools)."""
    local = optimize(SPACE, GAITS, ("peak_force",), population=4, generations=1, seed=5)
    distributed = pytest.importorskip("dask.distributed")
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        on_dask = optimize(
            SPACE,
            GAITS,
            ("peak_force",),
            population=4,
            generations=1,
            seed=5,
            executor=client.get_executor(),
        )
        points = [np.array([0.06, 0.08]), np.array([0.1, 0.12]), np.array([0.11, 0.07])]
        swept = sweep(Evaluator(SPACE, GAITS), points, executor=client.get_executor())
    here = sweep(Evaluator(SPACE, GAITS), points, processes=1)
    assert [e.objectives for e in swept] == [e.objectives for e in here]
    assert [e.x.tolist() for e in on_dask.evaluations] == [e.x.tolist() for e in local.evaluations]
    assert [e.objectives for e in on_dask.evaluations] == [e.objectives for e in local.evaluations]


def test_bad_spaces_and_requests_are_named():
    with pytest.raises(UnknownName, match="hq_nope"):
        DesignSpace("hybrid_quadruped_leg", (Variable("hq_nope", 0, 1),))
    with pytest.raises(InvalidInput, match="low < high"):
        DesignSpace("hybrid_quadruped_leg", (Variable("hq_a", 0.1, 0.05),))
    with pytest.raises(InvalidInput, match="outside their bounds"):
        SPACE.mechanism([0.2, 0.1])
    with pytest.raises(UnknownName, match="speed"):
        optimize(SPACE, GAITS, ("speed",), population=4, generations=1)


def test_cli_design_writes_the_designs_and_their_urdf(tmp_path, capsys):
    out = tmp_path / "best"
    args = [
        "design",
        "hybrid_quadruped_leg",
        "--vars",
        "hq_a=0.06:0.12",
        "--minimize",
        "peak_force",
        "--population",
        "4",
        "--generations",
        "1",
        "--samples",
        "20",
        "--processes",
        "1",
        "--out",
        str(out),
    ]
    assert main(args) == 0
    said = capsys.readouterr().out
    assert "baseline" in said and "candidates evaluated" in said
    assert (out / "designs.csv").exists() and (out / "best_0.urdf").exists()
    from pinleg.model.formats.urdf import load_urdf_text

    load_urdf_text((out / "best_0.urdf").read_text(), "best design")  # a URDF pinleg reads
    assert main(args) == 2 and "--force" in capsys.readouterr().err


def test_the_ostrich_five_bar_is_a_design_space_too():
    """A planar leg's links as variables, walked straight at its robot.toml defaults."""
    defaults = registry.bundled("ostrich_leg").gait
    walk = GaitObjectives(
        (gait.straight_walk(0.1, 0.03, height=defaults["stance_height"]).leg,),
        tuple(defaults["stance_force"]),
        30,
    )
    space = DesignSpace(
        "ostrich_leg", (Variable("ost_L3", 0.12, 0.2), Variable("ost_L4", 0.12, 0.2))
    )
    base = evaluate(space, walk, space.baseline())
    assert base.feasible and base.objectives["peak_force"] > 0
    assert "supply_energy" not in base.objectives  # no cylinders: no hydraulic objectives
    short = evaluate(space, walk, [0.12, 0.12])  # too short to reach the stance height
    assert not short.feasible and short.reason
