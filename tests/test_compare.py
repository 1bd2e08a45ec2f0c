"""Ratios to the optimum: env.plan(compare=True), igpath.compare, the CLI's --compare."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

import igpath
from igpath.cli import main
from igpath.compare import ratio_summary
from igpath.generate import random_obstacles, random_scenario
from igpath.io.scenario_json import write_scenario

SQUARE = [(4, -1), (6, -1), (6, 1), (4, 1)]


def test_plan_with_compare_fills_optimal_length():
    env = igpath.Environment(random_obstacles(40, 25, 11), clearance=0.5)
    res = env.plan((1, 1), (38, 37), "igp", compare=True)
    best = env.plan((1, 1), (38, 37), "visgraph")
    assert res.success and best.success
    assert res.optimal_length == pytest.approx(best.length, rel=1e-12)
    assert res.ratio_to_optimal >= 1 - 1e-9


def test_plan_without_compare_leaves_it_unset():
    res = igpath.Environment([SQUARE], clearance=0).plan((0, 0), (10, 0))
    assert res.optimal_length is None and res.ratio_to_optimal is None


def test_visgraph_compared_with_itself_is_one():
    res = igpath.Environment([SQUARE], clearance=0).plan((0, 0), (10, 0), "visgraph",
                                                         compare=True)
    assert res.ratio_to_optimal == 1.0


def test_compare_helper_reports_every_method():
    out = igpath.compare((0, 0), (10, 0.5), [SQUARE], clearance=0)
    assert list(out) == ["igp", "traditional", "visgraph"]
    optimum = 2 + math.hypot(4, 1) + math.hypot(4, 0.5)
    for res in out.values():
        assert res.optimal_length == pytest.approx(optimum, rel=1e-12)
        assert res.ratio_to_optimal >= 1 - 1e-12
    assert out["visgraph"].ratio_to_optimal == pytest.approx(1.0)


def test_compare_takes_a_prepared_environment():
    sc = random_scenario(40, 25, 4, goals=3)
    env = igpath.Environment(sc.obstacles, clearance=0.5)
    for goal in sc.goals:
        out = igpath.compare(sc.start, goal, env, methods=("igp",))
        assert out["igp"].optimal_length == out["visgraph"].length


def test_compare_with_no_path_reports_infinite_optimum():
    ring = shapely.Polygon([(0, 0), (10, 0), (10, 10), (0, 10)],
                           [[(2, 2), (8, 2), (8, 8), (2, 8)]])
    out = igpath.compare((-3, -3), (5, 5), [ring], methods=(), model="polygon")
    assert out["visgraph"].status is igpath.PlanStatus.NO_PATH
    assert out["visgraph"].optimal_length == math.inf


def test_ratio_summary():
    summary = ratio_summary([1.0, 1.02, 1.1, float("inf"), None, 1.0])
    assert summary["n"] == 4
    assert summary["median"] == pytest.approx(1.01)
    assert summary["max"] == pytest.approx(1.1)
    assert summary["p95"] == pytest.approx(np.percentile([1.0, 1.02, 1.1, 1.0], 95))
    assert math.isnan(ratio_summary([])["median"])


def test_cli_compare_prints_the_ratio(tmp_path, capsys):
    path = tmp_path / "scenario.json"
    write_scenario(random_scenario(40, 25, 2, goals=2), path)
    assert main(["plan", str(path), "--compare"]) == 0
    out = capsys.readouterr().out
    assert out.count("ratio to optimum:") == 2


def test_cli_visgraph_polygon_mode(tmp_path, capsys):
    path = tmp_path / "scenario.json"
    write_scenario(random_scenario(40, 25, 2, goals=1), path)
    assert main(["plan", str(path), "--method", "visgraph", "--obstacles", "polygon",
                 "--compare"]) == 0
    assert "ratio to optimum: 1.000000" in capsys.readouterr().out
