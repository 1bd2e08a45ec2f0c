import math

import numpy as np
import pytest
import shapely

import igpath
from igpath.bench.paper import (
    GAP,
    TARGET_MARGIN,
    TIGHT_GAP,
    EnvSpec,
    environment_specs,
    make_environment,
    run_environment,
    run_paper,
    summary_table,
)
from igpath.bench.records import path_from_text, read_csv
from igpath.io.scenario_json import read_scenario


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    csv_path = run_paper(out, quick=True, coverages=(0.2,), repeats=1, n_targets=3)
    return out, csv_path


def test_quick_run_writes_scenarios_csv_and_summary(quick_run):
    out, csv_path = quick_run
    header, rows = read_csv(csv_path)
    for key in ("igpath", "numpy", "shapely", "python", "host", "seed", "repeats"):
        assert header[key], key
    assert header["repeats"] == "1" and header["seed"] == "1"
    methods = header["methods"].split(",")
    assert {"traditional", "igp", "astar-1", "astar-0.25"} <= set(methods)
    envs = {r["environment"] for r in rows}
    # the paper's setup, and the tight gap as a named variant
    assert envs == {"40x40-c20", "100x100-c20", "40x40-c20-tight", "100x100-c20-tight"}
    assert header["gap"] == f"{GAP:g},{TIGHT_GAP:g}"
    assert {r["gap"] for r in rows} == {repr(GAP), repr(TIGHT_GAP)}
    assert len(rows) == len(envs) * 3 * len(methods)
    assert {r["status"] for r in rows} <= {s.value for s in igpath.PlanStatus}
    assert all(float(r["median_query_s"]) > 0 for r in rows)
    assert (out / "summary.md").read_text().startswith("| environment |")
    for name in envs:
        scenario = read_scenario(out / f"scenario-{name}.json")
        env_rows = [r for r in rows if r["environment"] == name]
        assert len(scenario.obstacles) == int(env_rows[0]["obstacles"])
        assert len(scenario.goals) == 3
        np.testing.assert_array_equal(scenario.start, [1.0, 1.0])


def test_visgraph_gives_the_ratio_or_is_noted(quick_run):
    _, csv_path = quick_run
    header, rows = read_csv(csv_path)
    if "visgraph" in igpath.available_methods():
        igp = [r for r in rows if r["label"] == "igp" and r["status"] == "success"]
        assert igp and all(float(r["ratio_to_optimum"]) >= 1 - 1e-9 for r in igp)
    else:
        assert "visgraph" in header["notes"]
        assert all(r["ratio_to_optimum"] == "" for r in rows)


def test_successful_paths_in_the_csv_are_collision_free(quick_run):
    out, csv_path = quick_run
    _, rows = read_csv(csv_path)
    checked = 0
    for r in rows:
        if r["status"] != "success":
            continue
        scenario = read_scenario(out / r["scenario"])
        env = igpath.Environment(scenario.obstacles, clearance=scenario.clearance)
        path = path_from_text(r["path"])
        np.testing.assert_array_equal(path[0], scenario.start)
        np.testing.assert_allclose(path[-1], [float(r["target_x"]), float(r["target_y"])])
        line = shapely.LineString(path)
        assert not any(shapely.relate_pattern(line, shapely.Polygon(c), "T********")
                       for c in env.covers)
        assert float(r["length"]) == pytest.approx(line.length)
        checked += 1
    assert checked >= 6  # igp and astar-0.25 at least, on every target


@pytest.mark.parametrize("gap", [GAP, TIGHT_GAP])
def test_environments_reach_their_coverage_and_targets_are_clear(gap):
    for spec in environment_specs((0.2,), gap):
        env, scenario, targets = make_environment(spec, seed=3, n_targets=4)
        if spec.area == 40 and gap == GAP:
            # wide channels fill the 40x40 area first: it reports the coverage it reached
            assert 0.1 < scenario.extra["coverage"] < 0.2
        else:
            assert scenario.extra["coverage"] == pytest.approx(0.2, abs=0.03)
        union = shapely.union_all([shapely.Polygon(c) for c in env.covers])
        dist = [float(np.hypot(*(t - scenario.start))) for t in targets]
        assert dist == sorted(dist) and len(targets) == 4
        for t in targets:
            assert union.distance(shapely.Point(t)) >= TARGET_MARGIN
            assert np.all((t >= 1) & (t <= spec.area - 1))


def test_environments_are_seeded():
    spec = EnvSpec("dense", 40.0, (1.5, 6.0), 0.2)
    a = make_environment(spec, seed=5, n_targets=2)[1]
    b = make_environment(spec, seed=5, n_targets=2)[1]
    c = make_environment(spec, seed=6, n_targets=2)[1]
    assert all(np.array_equal(x, y) for x, y in zip(a.obstacles, b.obstacles, strict=True))
    assert len(a.obstacles) != len(c.obstacles) or not all(
        np.array_equal(x, y) for x, y in zip(a.obstacles, c.obstacles, strict=True))


def test_dense_environment_has_more_smaller_obstacles_than_sparse():
    dense, sparse = environment_specs((0.2,))
    nd = len(make_environment(dense, 1, 1)[1].obstacles)
    ns = len(make_environment(sparse, 1, 1)[1].obstacles)
    assert nd / dense.area ** 2 > 3 * ns / sparse.area ** 2


def test_bad_coverage_and_repeats_are_invalid_input(tmp_path):
    with pytest.raises(igpath.InvalidInputError, match="coverage"):
        environment_specs((0.9,))
    with pytest.raises(igpath.InvalidInputError, match="repeats"):
        run_paper(tmp_path, quick=True, repeats=0)


def test_summary_table_reads_back_from_the_csv(quick_run):
    _, csv_path = quick_run
    _, rows = read_csv(csv_path)
    table = summary_table(rows)
    lines = table.splitlines()
    assert len(lines) == 2 + len({(r["environment"], r["label"]) for r in rows})
    igp_lines = [ln for ln in lines if "| igp |" in ln]
    assert all("| 1.0000 |" in ln for ln in igp_lines)  # igp's ratio to itself
    assert not any(math.isnan(float(r["median_query_s"])) for r in rows)


def test_default_gap_lets_the_unit_grid_astar_reach_every_40x40_target():
    # The paper's A* found paths in its 40x40 area; at the default gap ours does too, on
    # every target of both coverages (seeds 1-10 measured; two here). At the tight gap it
    # does not.
    def reached(gap, coverages, seeds):
        ok = total = 0
        for spec in environment_specs(coverages, gap):
            if spec.kind != "dense":
                continue
            for seed in seeds:
                env, scenario, targets = make_environment(spec, seed, 12)
                for t in targets:
                    ok += env.plan(scenario.start, t, "astar", resolution=1.0).success
                    total += 1
        return ok, total

    assert reached(GAP, (0.2, 0.3), (1, 2)) == (48, 48)
    ok, total = reached(TIGHT_GAP, (0.2,), (1,))
    assert ok < total / 2


def test_environment_names_say_the_variant():
    assert EnvSpec("dense", 40.0, (1.5, 6.0), 0.2).name == "40x40-c20"
    assert EnvSpec("dense", 40.0, (1.5, 6.0), 0.2, gap=TIGHT_GAP).name == "40x40-c20-tight"
    assert EnvSpec("dense", 40.0, (1.5, 6.0), 0.3, gap=2.5).name == "40x40-c30-gap2.5"


def _key(r):
    return (r["environment"], int(r["seed"]), int(r["target_index"]), r["label"])


@pytest.mark.parametrize("backend", [{"workers": 2}, {"scheduler": "local", "workers": 2}])
def test_seeds_run_on_the_batch_back_ends_and_summarise_over_seeds(tmp_path, backend):
    pytest.importorskip("distributed") if "scheduler" in backend else None
    out = tmp_path / "seeds"
    run_paper(out, quick=True, coverages=(0.2,), repeats=1, n_targets=1, gaps=(GAP,),
              seeds=2, seed=4, **backend)
    header, rows = read_csv(out / "seeds.csv")
    assert header["seeds"] == "2"
    assert {int(r["seed"]) for r in rows} == {4, 5}
    _, first = read_csv(out / "paper.csv")
    assert {r["seed"] for r in first} == {"4"}  # the figures' seed
    assert (out / "scenario-40x40-c20.json").exists()
    assert (out / "scenario-40x40-c20-s5.json").exists()
    # Same answers as planning the environment here, in this process.
    spec = next(s for s in environment_specs((0.2,), GAP) if s.kind == "dense")
    local = {(spec.name, 5, r["target_index"], r["label"]): r
             for r in run_environment(spec, 5, 1, 1)[3]}
    remote = {_key(r): r for r in rows if r["environment"] == spec.name and r["seed"] == "5"}
    assert remote.keys() == local.keys()
    for key, r in remote.items():
        assert r["status"] == local[key]["status"]
        assert r["length"] == ("" if math.isnan(local[key]["length"])
                               else repr(local[key]["length"]))
    summary = (out / "summary.md").read_text()
    assert "Over seeds 4..5" in summary and "[p25–p75 over seeds]" in summary
    igp = [ln for ln in summary.splitlines() if "| 40x40-c20 | igp | 2 |" in ln]
    assert len(igp) == 1 and "| 2/2 |" in igp[0]  # igp solves every target in every seed


def test_seeds_must_be_positive(tmp_path):
    with pytest.raises(igpath.InvalidInputError, match="seeds"):
        run_paper(tmp_path, quick=True, seeds=0)
