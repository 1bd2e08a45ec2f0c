"""The 3-D front: checked inputs, the dispatch from igpath.plan and Environment, the results."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

import igpath
from igpath import Environment3D, InvalidInputError, PlanStatus, Prism

TOWER = Prism(shapely.box(4, -1, 6, 1), bottom=0, top=10)
RING = Prism(shapely.box(-30, -30, 30, 30), bottom=50, top=120)  # a zone a drone flies under
ENV = Environment3D([TOWER], band=(0, 40), clearance=0.5)


@pytest.mark.parametrize("start, goal, reason", [
    ((5, 0, 5), (20, 0, 5), r"^start: \[5.0, 0.0, 5.0\] lies inside prism 0$"),
    ((0, 0, 41), (20, 0, 5), r"^start: altitude 41 lies outside the band \[0, 40\]"),
    ((0, 0, 5), (20, 0, -1), r"^goal: altitude -1 lies outside the band"),
    ((0, math.nan, 5), (20, 0, 5), r"^start: coordinates must be finite"),
    ((0, 0, math.nan), (20, 0, 5), r"^start: coordinates must be finite"),
    ((0, 0), (20, 0, 5), r"^goal: shape \(3,\), a 3-D point, but the start is a 2-D point"),
    ((0, 0, 5), (20, 0), r"^start: shape \(3,\), a 3-D point, but the goal is a 2-D point"),
    ((0, 0, 5), (20, 0, 5, 1), r"^goal: expected a 3-D point \(x, y, z\)"),
    ("abc", (20, 0, 5), r"^start: "),
])
def test_bad_ends(start, goal, reason):
    with pytest.raises(InvalidInputError, match=reason):
        ENV.plan(start, goal)


@pytest.mark.parametrize("kwargs, reason", [
    ({"climb_cost": -1}, "climb_cost: must be >= 0"),
    ({"descent_cost": math.inf}, "descent_cost: must be finite"),
    ({"climb_cost": "1"}, "climb_cost: expected a number"),
    # (the registry lists methods in the order their modules were first imported)
    ({"method": "nope"}, "method: 'nope' is not valid; choose one of 'layered', .*'igp'"),
    ({"method": "layered", "shortcut": False}, "method 'layered': unknown option 'shortcut'"),
    ({"method": "igp", "resolution": 1.0}, "method 'igp': unknown option 'resolution'"),
    ({"time_limit": 0}, "time_limit: must be > 0"),
])
def test_bad_options(kwargs, reason):
    with pytest.raises(InvalidInputError, match=reason):
        ENV.plan((0, 0, 5), (20, 0, 5), **kwargs)


def test_plan_takes_prisms_and_the_3d_options():
    wide = Prism(shapely.box(4, -50, 6, 50), bottom=0, top=10)
    res = igpath.plan((0, 0, 5), (20, 0, 5), [wide], band=(0, 40), clearance=0.5,
                      vertical_clearance=1.0, climb_cost=0.5, descent_cost=0.5, method="layered")
    assert res.success and res.path.shape[1] == 3
    assert res.path[:, 2].max() == pytest.approx(11.0)  # over the tower: top + β
    assert res.cost == pytest.approx(20 + 0.5 * 6 + 0.5 * 6)
    assert res.climb == pytest.approx(6) and res.descent == pytest.approx(6)
    assert res.length == pytest.approx(32)
    with pytest.raises(InvalidInputError, match=r"band: lo \(9\) must not be above hi \(1\)"):
        igpath.plan((0, 0, 5), (20, 0, 5), [TOWER], band=(9, 1))
    with pytest.raises(InvalidInputError, match=r"prism: bottom \(5\) must be below top \(5\)"):
        igpath.plan((0, 0, 5), (20, 0, 5), [Prism(shapely.box(0, 0, 1, 1), 5, 5)])
    with pytest.raises(InvalidInputError, match="safety: 3-D planning .* only 'inflate'"):
        igpath.plan((0, 0, 5), (20, 0, 5), [TOWER], safety="paper")


def test_a_drone_at_40_flies_under_a_ring_from_50_to_120():
    res = igpath.plan((-40, 0, 40), (0, 0, 40), [RING, TOWER], band=(0, 150), clearance=5,
                      vertical_clearance=5, method="layered")
    assert res.success and np.all(res.path[:, 2] == 40)  # under the ring, 10 below its floor


def test_environment_plans_3d_queries_among_its_obstacles_as_full_height_prisms():
    obstacles = [shapely.box(4, -1, 6, 1), shapely.box(8, 2, 9, 5)]
    env = igpath.Environment(obstacles, clearance=0.5)
    flat = env.plan((0, 0), (12, 3), "visgraph")
    res = env.plan((0, 0, 7), (12, 3, 7), "layered", band=(0, 100))
    assert res.success and res.length == pytest.approx(flat.length, rel=1e-12)
    assert res.path.shape[1] == 3 and np.all(res.path[:, 2] == 7)
    again = env.plan((0, 0, 7), (12, 3, 9), "layered", band=(0, 100))
    assert again.cost == pytest.approx(flat.length + 2)
    with pytest.raises(InvalidInputError, match="compare: not supported"):
        env.plan((0, 0, 7), (12, 3, 7), "layered", compare=True)
    exact = env.plan((0, 0, 7), (12, 3, 7), "layered", band=(0, 100), model="polygon")
    flat_exact = env.plan((0, 0), (12, 3), "visgraph", model="polygon")
    assert exact.success and exact.length == pytest.approx(flat_exact.length, rel=1e-12)
    with pytest.warns(DeprecationWarning):
        old = env.plan((0, 0, 7), (12, 3, 7), "layered", band=(0, 100), obstacles="polygon")
    assert old.length == exact.length
    with pytest.raises(InvalidInputError, match="model: method 'igp' supports only 'hull'"):
        env.plan((0, 0, 7), (12, 3, 7), "igp", band=(0, 100), model="polygon")
    with pytest.raises(InvalidInputError, match="model: 'cone' is not valid"):
        env.plan((0, 0, 7), (12, 3, 7), "layered", band=(0, 100), model="cone")


def test_2d_calls_are_unchanged():
    res = igpath.plan((0, 0), (10, 0), [[(4, -1), (6, -1), (6, 1), (4, 1)]], clearance=0)
    assert res.path.shape == (4, 2)
    assert res.cost == res.length and res.climb == 0 and res.descent == 0
    failed = igpath.Environment([shapely.box(4, -1, 6, 1)]).plan((0, 0), (10, 0), "traditional")
    assert failed.cost == failed.length


def test_start_equal_to_goal_and_failures_have_no_path():
    same = ENV.plan((0, 0, 5), (0, 0, 5))
    assert same.success and same.path.shape == (2, 3) and same.cost == 0
    res = ENV.plan((0, 0, 5), (20, 0, 5), "layered", memory_limit_mb=1e-9)
    assert res.status is PlanStatus.FAILED and "memory_limit_mb" in res.message
    assert res.path.shape == (0, 3) and res.cost == math.inf


def test_climbing_at_the_start_straight_up():
    res = ENV.plan((0, 0, 0), (0, 0, 30))
    assert res.path.tolist() == [[0, 0, 0], [0, 0, 30]]
    assert res.climb == 30 and res.cost == 30


def test_igpath_plan_takes_the_polygon_model_in_3d():
    u = Prism(shapely.Polygon([(0, 0), (9, 0), (9, 9), (6, 9), (6, 3), (3, 3), (3, 9), (0, 9)]),
              top=20)
    res = igpath.plan((4.5, 7, 10), (4.5, -5, 10), [u], band=(0, 40), clearance=0.5,
                      method="layered", model="polygon")
    assert res.success and res.path.shape[1] == 3
    with pytest.raises(InvalidInputError, match="lies inside prism 0"):
        igpath.plan((4.5, 7, 10), (4.5, -5, 10), [u], band=(0, 40), clearance=0.5,
                    method="layered")
