import math

import pytest

from igpath import Environment
from igpath.bench import exact
from igpath.bench.exact import agreement

from ._judged import check_record, impossible_bar_fails, run

LOOSE_TIME = ("--bar", "anchor_query_ms=1000")


def test_exact_quick_end_to_end(tmp_path):
    # The other planners are left out here (extremitypathfinder alone takes seconds to
    # import); test_other_planners_agree_on_a_small_map runs one of them.
    code, record, summary = run("exact", tmp_path, "--quick", "--no-others", *LOOSE_TIME)
    check_record(code, record, summary, "exact")
    rows = record["results"]
    assert [r["map"] for r in rows] == ["40x40/25", "n=10"]
    for r in rows:
        v = r["visgraph"]
        assert v["success"] == r["goals"] > 0
        assert v["nodes"] > 0 and v["prepare_ms"] > 0 and r["peak_mb"] > 0
    assert code == 0, summary
    assert all(r["others"] == {} for r in rows)


def test_other_planners_agree_on_a_small_map(monkeypatch):
    pytest.importorskip("pyvisgraph")
    monkeypatch.setattr(exact, "_installed", lambda name: "x" if name == "pyvisgraph" else None)
    obstacles = exact.random_obstacles(20.0, 4, exact.SEED)
    goals = exact.target_sweep(Environment(obstacles, clearance=0.5), 20.0, 3)
    env, ours = exact._ours(obstacles, goals, 1)
    others = exact._others(env, goals, 4, ours)
    assert set(others) == {"pyvisgraph"}
    agree = others["pyvisgraph"]["agreement"]
    assert agree["valid"] == len(goals) > 0
    assert agree["max_rel_diff"] <= 1e-9 and agree["shorter_than_ours"] == 0
    bars = exact._bars([{"map": "m", "goals": len(goals), "visgraph": ours,
                         "others": others}], exact.BARS)
    assert {b.key for b in bars} == {"success_pct", "anchor_query_ms", "agreement_rel",
                                     "shorter_than_ours"}


def test_exact_impossible_bar_exits_1(tmp_path):
    impossible_bar_fails("exact", tmp_path, "success_pct", "101", "--quick", "--no-others")


def test_agreement_counts_valid_paths_and_shorter_ones():
    a = agreement([2.0, 3.0, math.inf, 1.0], [2.0, None, 5.0, 0.5])
    assert a == {"valid": 2, "invalid": 1, "max_rel_diff": 0.5, "shorter_than_ours": 1}
