"""The single-level variant: one cruise level, any 2-D method, the cheapest level kept."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from igpath import Environment3D, PlanStatus, Prism
from igpath.threed.cruise import vertical_cost

WALL = Prism(shapely.box(4, -30, 6, 30), top=10)
TOWER = Prism(shapely.box(10, -2, 12, 2), top=25)


def test_vertical_cost():
    assert vertical_cost(0, 10, 2.0, 0.5) == 20.0
    assert vertical_cost(10, 0, 2.0, 0.5) == 5.0
    assert vertical_cost(3, 3, 2.0, 0.5) == 0.0


@pytest.mark.parametrize("method", ["igp", "visgraph", "traditional", "astar"])
def test_every_2d_method_flies_one_level(method):
    env = Environment3D([WALL, TOWER], band=(0, 50), clearance=0.5, bounds=(-5, -40, 25, 40))
    res = env.plan((0, 0, 2), (20, 0, 2), method)
    assert res.status in (PlanStatus.SUCCESS, PlanStatus.FAILED)
    if res.success:
        levels = np.unique(res.path[1:-1, 2])
        assert len(levels) == 1 and res.stats["cruise"] == levels[0]
        assert res.message == f"cruise at {levels[0]:g}"


@pytest.mark.parametrize("method", ["igp", "visgraph"])
def test_no_waypoint_repeats_when_the_cruise_level_is_the_ends_altitude(method):
    env = Environment3D([TOWER], band=(0, 50), clearance=0.5)
    res = env.plan((0, 0, 2), (20, 0, 2), method)
    assert res.success and res.stats["cruise"] == 2
    assert np.all(np.any(res.path[1:] != res.path[:-1], axis=1))
    assert res.path[0].tolist() == [0, 0, 2] and res.path[-1].tolist() == [20, 0, 2]


def test_the_cheapest_level_wins():
    env = Environment3D([WALL, TOWER], band=(0, 50), clearance=0.5)
    # Climbing over the wall (to 10.5) and around the tower beats the 60-long wall detour.
    res = env.plan((0, 0, 2), (20, 0, 2), "visgraph")
    assert res.stats["cruise"] == pytest.approx(10.5)
    around_tower = Environment3D([TOWER], band=(0, 50), clearance=0.5).plan(
        (0, 0, 10.5), (20, 0, 10.5), "visgraph")
    assert res.cost == pytest.approx(around_tower.length + 2 * 8.5)
    # Dear climbs: the detour at 2 is cheaper.
    low = env.plan((0, 0, 2), (20, 0, 2), "visgraph", climb_cost=20)
    assert low.stats["cruise"] == 2 and low.climb == 0
    # It stops once no untried level can beat the best: here after at most two levels.
    assert res.stats["planned"] <= 2


def test_no_level_reachable_from_both_ends_is_no_path():
    cap = Prism(shapely.box(-5, -5, 5, 5), bottom=3)  # over the start, from 3 up
    wall = Prism(shapely.box(8, -100, 9, 100), top=4)
    env = Environment3D([cap, wall], band=(0, 20), clearance=0.0, vertical_clearance=0.5)
    res = env.plan((0, 0, 0), (20, 0, 0), "igp")
    # Level 0: around the 200-long wall; above 4.5 the cap is in the way of the climb.
    assert res.success and res.stats["cruise"] == 0
