"""The 3-D path checker on hand-made paths, and the front's refusal of a sloppy planner."""

from __future__ import annotations

import re

import numpy as np
import pytest
import shapely

import igpath
from igpath import Environment3D, PlanStatus, Prism
from igpath.threed import check_path_3d
from igpath.threed.layered import LayeredPlanner

# A tower from the ground to 10 at x 4..6, a slab from 20 up at x 14..16; α = β = 0.5.
TOWER = Prism(shapely.box(4, -1, 6, 1), top=10)
SLAB = Prism(shapely.box(14, -1, 16, 1), bottom=20)
ENV = Environment3D([TOWER, SLAB], band=(0, 40), clearance=0.5)


def check(points):
    path = np.array(points, dtype=float)
    return check_path_3d(path, path[0], path[-1], ENV.model)


def test_a_valid_path_over_the_tower_and_under_the_slab():
    verdict = check([(0, 0, 5), (0, 0, 10.5), (20, 0, 10.5), (20, 0, 5)])
    assert verdict.ok, verdict.reason
    assert verdict.min_clearance == pytest.approx(4.0)  # the vertical legs, 4 from the tower


@pytest.mark.parametrize("points, reason", [
    ([(0, 0, 5), (20, 0, 5)], r"horizontal legs 0\.\.0 at altitude 5: .*enters obstacle 0"),
    ([(0, 0, 5), (0, 0, 10.4), (20, 0, 10.4), (20, 0, 5)], r"altitude 10.4: .*obstacle 0"),
    ([(0, 0, 5), (0, 0, 19.6), (20, 0, 19.6), (20, 0, 5)], r"altitude 19.6: .*obstacle 1"),
    ([(0, 0, 5), (20, 0, 12)], "leg 0 is neither horizontal nor vertical"),
    ([(0, 0, 5), (0, 0, 45), (20, 0, 45), (20, 0, 5)], "outside the band"),
    ([(5, 1.2, 0), (5, 1.2, 12)], "vertical leg 0 at .* passes prism 0"),
    ([(15, 1.4, 30), (15, 1.4, 19)], "vertical leg 0 at .* passes prism 1"),
    ([(0, 0, 5), (0, 0, 11), (np.nan, 0, 11)], "non-finite"),
    ([(0, 0, 5)], "shape"),
])
def test_sloppy_paths_are_rejected(points, reason):
    verdict = check(points)
    assert not verdict.ok
    assert re.search(reason, verdict.reason), verdict.reason


def test_clearance_is_measured_to_the_footprint():
    # 0.5 from the tower's side: allowed (on the grown footprint's boundary), 0.49 is not.
    assert check([(0, 1.5, 5), (10, 1.5, 5)]).ok
    assert not check([(0, 1.49, 5), (10, 1.49, 5)]).ok
    # Vertical legs beside it: the same rule; above top + β the tower is not met at all.
    assert check([(5, 1.5, 0), (5, 1.5, 12)]).ok
    assert check([(5, 0, 10.5), (5, 0, 30)]).ok
    assert not check([(5, 0, 10.4), (5, 0, 30)]).ok


def test_the_ends_must_be_the_start_and_the_goal():
    path = np.array([(0, 0, 5), (0, 0, 11), (20, 0, 11), (20, 0, 5)], dtype=float)
    assert "begin" in check_path_3d(path, np.array([0, 0, 6.0]), path[-1], ENV.model).reason
    assert "end" in check_path_3d(path, path[0], np.array([20, 0, 6.0]), ENV.model).reason


def test_a_sloppy_planner_is_refused_with_the_reason(monkeypatch):
    def straight(self, start, goal, climb_cost, descent_cost, deadline):
        return np.vstack([start, goal]), {}

    monkeypatch.setattr(LayeredPlanner, "query", straight)
    env = Environment3D([TOWER], band=(0, 40), clearance=0.5)
    res = env.plan((0, 0, 5), (20, 0, 5))
    assert res.status is PlanStatus.FAILED
    assert res.message.startswith("invalid path rejected: horizontal legs")
    assert res.path.shape == (0, 3)


def test_every_returned_path_passes_the_checker():
    env = Environment3D([TOWER, SLAB], band=(0, 40), clearance=0.5)
    for method in ("layered", "igp", "visgraph", "traditional"):
        res = env.plan((0, 0, 5), (20, 0, 5), method)
        if res.success:
            assert check_path_3d(res.path, res.path[0], res.path[-1], env.model).ok
        else:
            assert res.status is PlanStatus.FAILED and res.message
    assert igpath.plan((0, 0, 5), (20, 0, 5), [TOWER, SLAB], band=(0, 40)).success


# A U from the ground to 10, open to +y (its notch x 3..6, y 3..9), and a ring from 5 to 20
# with a hole (x 23..27, y 3..7); α = β = 0.5.
U = Prism(shapely.Polygon([(0, 0), (9, 0), (9, 9), (6, 9), (6, 3), (3, 3), (3, 9), (0, 9)]),
          top=10)
RING = Prism(shapely.Polygon([(20, 0), (30, 0), (30, 10), (20, 10)],
                             [[(23, 3), (23, 7), (27, 7), (27, 3)]]), bottom=5, top=20)
SHAPES = Environment3D([U, RING], band=(0, 40), clearance=0.5)


@pytest.mark.parametrize("points, hull_ok, polygon_ok", [
    # Into the U's notch and out again at 5 m: free among the real shapes only.
    ([(4.5, 12, 5), (4.5, 5, 5), (4.5, 12, 5)], False, True),
    # Through the U's arm: never.
    ([(1.5, 12, 5), (1.5, -3, 5)], False, False),
    # Down inside the ring's hole to below its floor (4.5 = 5 - β), then out under it.
    ([(25, 5, 12), (25, 5, 4.5), (35, 5, 4.5)], False, True),
    # Down the hole too close to its rim (0.3 from the hole's edge, α = 0.5).
    ([(23.3, 5, 12), (23.3, 5, 4.5), (35, 5, 4.5)], False, False),
    # Along the hole at 12 m, 0.6 from its edges: clear of the real ring.
    ([(23.6, 3.6, 12), (26.4, 3.6, 12)], False, True),
])
def test_the_polygon_model_checks_against_the_real_footprints(points, hull_ok, polygon_ok):
    path = np.array(points, dtype=float)
    hull = check_path_3d(path, path[0], path[-1], SHAPES.model)
    exact = check_path_3d(path, path[0], path[-1], SHAPES.model, igpath.ObstacleModel.POLYGON)
    assert hull.ok == hull_ok, hull.reason
    assert exact.ok == polygon_ok, exact.reason
    if exact.ok:
        assert exact.min_clearance >= 0.5
