"""Bounded work: every method honours ``time_limit`` and answers TIMEOUT with what it did.

The limit bounds a *query*; preparing a planner (``env.planner``) is done once beforehand.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

import igpath
from igpath import Environment, InvalidInputError, PlanStatus

from .strategies import grid_obstacles

METHODS = igpath.available_methods()

#: Slack allowed past the limit: the last deadline check, then result checking.
SLACK = 1.0


@pytest.fixture(scope="module")
def big_map() -> Environment:
    # 400 obstacles: big for the paper's planners (a diagonal query passes ~40 of them) yet
    # small enough that preparing a visibility graph stays quick.
    obstacles = grid_obstacles(400, seed=3)
    return Environment(obstacles, clearance=0.5, bounds=(-10, -10, 210, 210))


@pytest.mark.parametrize("method", METHODS)
def test_a_tiny_time_limit_on_a_big_map_times_out(big_map: Environment, method: str) -> None:
    big_map.planner(method)  # preparation is not part of the query's budget
    t0 = time.perf_counter()
    res = big_map.plan((-5.0, -5.0), (205.0, 205.0), method, time_limit=1e-9)
    elapsed = time.perf_counter() - t0
    assert res.status is PlanStatus.TIMEOUT
    assert "time limit of 1e-09 s reached" in res.message
    assert res.path.shape == (0, 2) and math.isinf(res.length)
    assert res.stats["seconds"] >= 0.0
    assert elapsed < SLACK


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("limit", [1e-4, 5e-3])
def test_small_time_limits_bound_the_query(big_map: Environment, method: str,
                                           limit: float) -> None:
    big_map.planner(method)
    t0 = time.perf_counter()
    res = big_map.plan((-5.0, -5.0), (205.0, 205.0), method, time_limit=limit)
    elapsed = time.perf_counter() - t0
    assert elapsed < limit + SLACK
    if res.status is PlanStatus.TIMEOUT:
        assert res.message.startswith("time limit of")
    elif not res.success:
        assert res.message


@pytest.mark.parametrize("method", [m for m in METHODS if m in ("igp", "traditional")])
def test_a_timeout_reports_the_work_done(big_map: Environment, method: str) -> None:
    full = big_map.plan((-5.0, -5.0), (205.0, 205.0), method)
    assert full.stats["iterations"] > 1
    cut = big_map.plan((-5.0, -5.0), (205.0, 205.0), method,
                       time_limit=full.stats["seconds"] / 4)
    if cut.status is PlanStatus.TIMEOUT:  # on a very fast machine it may still finish
        assert 0 <= cut.stats["iterations"] <= full.stats["iterations"]


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("limit", [None, math.inf, 60, np.float64(30.0)])
def test_generous_or_no_time_limit_solves(method: str, limit: object) -> None:
    env = Environment([[(2, -1), (4, -1), (4, 1), (2, 1)]], clearance=0.5, bounds=(-2, -4, 8, 4))
    res = env.plan((0, 0), (6, 0), method, time_limit=limit)
    assert res.status is not PlanStatus.TIMEOUT


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize(("limit", "reason"), [
    (0, "must be > 0"), (-1.0, "must be > 0"), (math.nan, "must be > 0"),
    ("abc", "expected a number"), ("2.5", "expected a number"), ([1.0], "expected a number"),
    (True, "expected a number"),
])
def test_an_invalid_time_limit_is_an_input_error(method: str, limit: object,
                                                 reason: str) -> None:
    env = Environment([[(2, -1), (4, -1), (4, 1), (2, 1)]], clearance=0.5, bounds=(-2, -4, 8, 4))
    with pytest.raises(InvalidInputError, match=f"time_limit: {reason}"):
        env.plan((0, 0), (6, 0), method, time_limit=limit)
