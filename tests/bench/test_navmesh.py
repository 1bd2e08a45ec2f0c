"""bench navmesh: bars, table and one small size measured in this process."""

from __future__ import annotations

import math

from igpath.bench.navmesh import (
    RATIO_REPEATS,
    _prepares_in_turns,
    check_bars,
    measure_size,
    summary_table,
)
from igpath.generate import building_obstacles
from igpath.navmesh import parity
from igpath.options import ObstacleModel


def row(n, prepare, query, peak, **extra):
    return {"obstacles": n, "prepare_s": prepare, "query_ms": query, "peak_mb": peak,
            "mesh_s": prepare, "queries": 3, "solved": 3, **extra}


def test_bars_pass_and_fail_by_the_numbers():
    good = [row(10_000, 2.0, 10.0, 500.0), row(100_000, 10.0, 100.0, 2000.0),
            row(200, 0.01, 1.0, 100.0, visgraph_prepare_s=5.0, visgraph_max_rel_diff=0.0,
                ratio_mesh_s=0.02, ratio_visgraph_s=4.0)]
    assert all(v.startswith("ok") for v in check_bars(good))
    assert len(check_bars(good)) == 7
    # The bar judges the medians; the first of each is only reported (here 500x).
    bad = [row(10_000, 4.0, 10.0, 500.0), row(200, 0.01, 1.0, 100.0, visgraph_prepare_s=5.0,
                                              visgraph_max_rel_diff=1e-6, ratio_mesh_s=0.1,
                                              ratio_visgraph_s=5.0)]
    verdicts = check_bars(bad)
    assert any(v.startswith("MISSED") and "prepare" in v for v in verdicts)
    ratio = [v for v in verdicts if "x (bar" in v]
    assert len(ratio) == 1 and ratio[0].startswith("MISSED") and "= 50x" in ratio[0]
    assert "the first of each: 500x" in ratio[0]
    assert any(v.startswith("MISSED") and "differs from visgraph" in v for v in verdicts)
    changed = check_bars([row(1000, 1.0, 1.0, 1.0, landmark_max_rel_diff=1e-6)])
    assert any(v.startswith("MISSED") and "landmarks changed" in v for v in changed)


def test_the_ratio_prepares_are_fresh_builds_of_both_in_turns(monkeypatch):
    from igpath.environment import Environment

    built, planner = [], Environment.planner

    def recording(env, name, **kw):
        built.append((name, env))  # held: distinct environments keep distinct ids
        return planner(env, name, **kw)

    monkeypatch.setattr(Environment, "planner", recording)
    obstacles, width, height = building_obstacles(12, 0, shape="lshape")
    polyanya, visgraph = _prepares_in_turns(obstacles, width, height, ObstacleModel.POLYGON)
    assert 0 < polyanya < 10 and 0 < visgraph < 10
    assert [name for name, _ in built] == ["polyanya", "visgraph"] * RATIO_REPEATS
    assert len({id(env) for _, env in built}) == len(built)  # a fresh environment each


def test_a_small_size_is_measured_and_agrees_with_visgraph():
    r = measure_size(30, 0, 2, True, visgraph_sizes=(30,), epf_max=0)
    assert r["solved"] == r["queries"] == 2
    assert r["prepare_s"] > 0 and r["query_ms"] > 0 and r["peak_mb"] > 0 and r["pack_s"] >= 0
    assert r["visgraph_max_rel_diff"] <= 1e-9
    assert not math.isnan(r["visgraph_prepare_s"])
    assert "| 30 |" in summary_table([r])
    assert r["random_query_ms"] > 0 and r["random_expanded_median"] >= 0
    # A small map: no landmarks by default; the same queries with 4 are measured beside.
    assert r["landmarks"] == 0 and r["flood_s"] == 0
    if not parity.JIT:  # without numba the 4-landmark side is not run (plain-Python floods)
        assert "query_on_ms" not in r
        return
    assert r["landmark_max_rel_diff"] <= 1e-9
    assert r["expanded_off_median"] == r["expanded_median"]
    assert r["query_off_ms"] == r["query_ms"] and r["query_on_ms"] > 0
    assert r["mesh_on_s"] > 0 and r["flood_on_s"] > 0 and r["expanded_on_median"] >= 0
