"""The traditional geometric baseline: local side choice, no re-planning, invalid paths reported."""

import numpy as np
import pytest
import shapely
from _pathcheck import assert_valid_path

import igpath
from igpath import PlanStatus
from igpath.generate import random_scenario
from igpath.planning.single_obstacle import side_detours
from igpath.planning.traditional import nearest_first_vertex

MAPS = {"dense-40": (40, 30), "sparse-100": (100, 15)}


@pytest.mark.parametrize("name", sorted(MAPS))
def test_every_success_is_valid_and_failures_say_why(name):
    area, count = MAPS[name]
    ok = total = 0
    for seed in range(4):
        sc = random_scenario(area, count, seed, goals=15)
        env = igpath.Environment(sc.obstacles, clearance=0.5, bounds=sc.bounds)
        for goal in sc.goals:
            res = env.plan(sc.start, goal, "traditional")
            total += 1
            if res.success:
                ok += 1
                assert_valid_path(res, sc.start, goal, sc.obstacles, 0.5)
            else:
                assert res.status is PlanStatus.FAILED
                assert res.message and res.path.shape == (0, 2) and res.length == float("inf")
    print(f"traditional SUCCESS on {name}: {ok}/{total} = {ok / total:.1%}")
    assert 0 < ok <= total


def test_fig3_local_side_choice_is_worse():
    """Paper Fig. 3: the side whose first vertex is nearest S–T is the longer way round."""
    tri = [(2, -1), (8, -1), (5, 1.2)]
    s, t = (0.0, 0.0), (10.0, 0.0)
    env = igpath.Environment([tri], clearance=0)
    trad = env.plan(s, t, "traditional")
    igp = env.plan(s, t, "igp", shortcut=False)
    assert trad.success and igp.success
    assert trad.path.tolist() == [[0, 0], [2, -1], [8, -1], [10, 0]]
    assert igp.path.tolist() == [[0, 0], [5, 1.2], [10, 0]]
    assert igp.length < trad.length
    assert trad.length == pytest.approx(2 * np.hypot(2, 1) + 6)


def test_nearest_first_vertex_picks_by_offset_from_the_line():
    ring = np.array([[2, -1], [8, -1], [5, 1.2]], float)
    s, t = np.array([0.0, 0.0]), np.array([10.0, 0.0])
    right, left = side_detours(s, t, ring)
    assert nearest_first_vertex(s, t, right, left) is right
    assert nearest_first_vertex(s, t, None, left) is left
    assert nearest_first_vertex(s, t, None, None) is None


@pytest.mark.parametrize("clearance", [0.0, 0.5])
def test_fig5_invalid_path_is_failed_with_the_reason(clearance):
    """Paper Fig. 5: the first detour point is hidden behind smaller obstacles."""
    big = shapely.box(10, -5, 14, 5)
    upper, lower = shapely.box(4.5, 2, 5.5, 3), shapely.box(4.5, -3, 5.5, -2)
    env = igpath.Environment([big, upper, lower], clearance=clearance)
    res = env.plan((0, 0), (20, 0), "traditional")
    assert res.status is PlanStatus.FAILED
    assert res.message.startswith("invalid path rejected: leg 0")
    assert "obstacle 1" in res.message or "obstacle 2" in res.message
    assert res.path.shape == (0, 2)
    assert env.plan((0, 0), (20, 0), "igp").success  # the improved planner gets through


def test_work_bound():
    env = igpath.Environment([shapely.box(2, -1, 3, 1), shapely.box(5, -1, 6, 1)], clearance=0)
    res = env.plan((0, 0), (10, 0), "traditional", work_limit=1)
    assert res.status is PlanStatus.FAILED and "work bound" in res.message
    assert env.plan((0, 0), (10, 0), "traditional").success
