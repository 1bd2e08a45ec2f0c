"""3-D end points in a clearance margin: led out by the shortest way, the rest fully checked."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from igpath import Environment3D, InvalidInputError, ObstacleModel, Prism
from igpath.threed import check_path_3d
from igpath.threed.ends import resolve_end

from ._oracle import assert_valid_3d

ZONE = Prism(shapely.box(0, 0, 10, 10), bottom=20, top=40)   # a zone with a floor
STACK = [Prism(shapely.box(0, 0, 10, 10), bottom=0, top=10),
         Prism(shapely.box(0, 0, 10, 10), bottom=12, top=30)]  # 2 m between, β = 2
BAND = (0.0, 60.0)


def env(prisms=(ZONE,), alpha=1.0, beta=2.0):
    return Environment3D(list(prisms), band=BAND, clearance=alpha, vertical_clearance=beta)


@pytest.mark.parametrize("model", ["hull", "polygon"])
@pytest.mark.parametrize("start, direction, free", [
    ((5, 5, 19), "down", (5, 5, 18)),          # 1 m under the floor, β = 2: down to 18
    ((5, 5, 41.5), "up", (5, 5, 42)),          # above the top: up to 42
    ((10.4, 5, 30), "horizontal", None),       # beside the footprint, α = 1
    ((10.2, 5, 18.5), "down", (10.2, 5, 18)),  # under the floor and beside: down is shorter
    ((10.8, 5, 19.5), "horizontal", None),     # ... and sideways is shorter
])
def test_the_way_out_is_the_shortest_of_sideways_down_and_up(start, direction, free, model):
    chosen = ObstacleModel(model)
    end = resolve_end(env().model, start, "start", chosen)
    assert end.in_margin and end.direction == direction
    assert np.array_equal(end.way[0], start)
    if free is not None:
        assert end.free.tolist() == list(free)
    else:
        assert end.free[2] == start[2] and 1.0 <= end.free[0] - 10 <= 1.1
    res = env().plan(start, (30, 5, 30), model=model)
    assert res.success, res.message
    assert np.array_equal(res.path[: len(end.way)], end.way)
    assert "start lay within the clearance of prism 0; left by the shortest way" in res.message
    horizontal, vertical = res.stats["reduced_clearance_start"]
    gap = 20 - start[2] if start[2] < 20 else start[2] - 40 if start[2] > 40 else math.inf
    assert vertical == pytest.approx(gap)
    beside = 20 <= start[2] <= 40
    assert horizontal == (pytest.approx(start[0] - 10) if beside else math.inf)
    # Beyond the way the route keeps the full clearance: the checker without relaxation.
    body = res.path[len(end.way) - 1:]
    assert check_path_3d(body, body[0], body[-1], env().model, chosen).ok


def test_a_goal_in_a_margin_is_reached_by_the_way_in():
    res = env().plan((30, 5, 19), (5, 5, 19))
    assert res.success, res.message
    assert res.path[-2].tolist() == [5, 5, 18] and res.path[-1].tolist() == [5, 5, 19]
    assert "goal lay within the clearance of prism 0; reached by the shortest way (1, from " \
           "below)" in res.message
    assert res.stats["reduced_clearance_goal"] == (math.inf, pytest.approx(1.0))


def test_inside_a_prism_is_an_error_naming_it():
    with pytest.raises(InvalidInputError, match=r"^start: \[5.0, 5.0, 25.0\] lies inside prism 0$"):
        env().plan((5, 5, 25), (30, 5, 30))
    with pytest.raises(InvalidInputError, match=r"^goal: .* lies inside prism 1$"):
        env(STACK).plan((30, 5, 5), (5, 5, 20))


def test_a_margin_closed_above_and_below_is_an_error():
    # Between two stacked prisms 2 m apart with β = 2: within both margins, and every way
    # out passes through one of them.
    with pytest.raises(InvalidInputError, match=r"^start: .* within the clearance .* and every "
                                                r"way out of it enters a prism"):
        env(STACK).plan((5, 5, 11), (30, 5, 5))


def test_the_checker_holds_the_way_to_its_letter():
    e = env()
    res = e.plan((5, 5, 19), (30, 5, 30))
    way = res.path[:2]
    ok = check_path_3d(res.path, res.path[0], res.path[-1], e.model, start_way=way)
    assert ok.ok
    # Without the way the first leg is too close to the zone's floor... no: it is vertical
    # under the footprint, which the plain checker refuses.
    assert not check_path_3d(res.path, res.path[0], res.path[-1], e.model).ok
    # A way the path does not follow, or one that enters the zone, is refused.
    other = np.array([[5, 5, 19], [5, 5, 17]], float)
    assert "does not follow" in check_path_3d(res.path, res.path[0], res.path[-1], e.model,
                                              start_way=other).reason
    up = np.array([[5, 5, 19], [5, 5, 45]], float)
    path = np.vstack([up, [[30, 5, 45], [30, 5, 30]]])
    verdict = check_path_3d(path, path[0], path[-1], e.model, start_way=up)
    assert not verdict.ok and "passes through a prism" in verdict.reason


@settings(max_examples=30)
@given(st.floats(-2.0, 12.0), st.floats(-2.0, 12.0), st.floats(15.0, 45.0),
       st.sampled_from(["hull", "polygon"]))
def test_any_start_near_the_zone_plans_or_is_refused_for_being_inside(x, y, z, model):
    e = env()
    inside = 0 < x < 10 and 0 < y < 10 and 20 < z < 40
    if inside:
        with pytest.raises(InvalidInputError, match="lies inside prism 0"):
            e.plan((x, y, z), (30, 5, 30), model=model)
        return
    res = e.plan((x, y, z), (30, 5, 30), model=model)
    assert res.success, res.message
    assert np.array_equal(res.path[0], (x, y, z))
    end = resolve_end(e.model, (x, y, z), "start", ObstacleModel(model))
    # The way is no longer than leaving straight down or up to the margin's edge.
    if 0 <= x <= 10 and 0 <= y <= 10:
        assert end.way_length <= max(0.0, min(z - 18, 42 - z)) + 1e-9
    # Beyond the way, the route keeps the full clearance (checked with Shapely alone).
    body = res.path[len(end.way) - 1:]
    legs = np.diff(body, axis=0)
    climb = float(np.clip(legs[:, 2], 0, None).sum())
    descent = float(np.clip(-legs[:, 2], 0, None).sum())
    length = float(np.hypot(legs[:, 0], legs[:, 1]).sum()) + climb + descent
    rest = dataclasses.replace(res, path=body, length=length, climb=climb, descent=descent)
    assert_valid_3d(rest, body[0], body[-1], [ZONE], BAND, 1.0, 2.0, exact=model == "polygon")


# A zone grown beyond its core (a geographic zone with its own larger clearance): routes keep
# α = 1 from the 16 x 16 footprint, an end point may lie anywhere outside the 10 x 10 core.
CORED = Prism(shapely.box(-3, -3, 13, 13), bottom=20, top=40, core=shapely.box(0, 0, 10, 10))


@settings(max_examples=30)
@given(st.floats(-5.0, 15.0), st.floats(-5.0, 15.0), st.floats(15.0, 45.0),
       st.sampled_from(["hull", "polygon"]))
def test_an_end_outside_the_core_is_led_out_of_the_footprint_and_its_margin(x, y, z, model):
    e, chosen = env([CORED]), ObstacleModel(model)
    if 0 < x < 10 and 0 < y < 10 and 20 < z < 40:
        with pytest.raises(InvalidInputError, match="lies inside prism 0"):
            e.plan((x, y, z), (30, 5, 30), model=model)
        return
    res = e.plan((x, y, z), (30, 5, 30), model=model)
    assert res.success, res.message
    end = resolve_end(e.model, (x, y, z), "start", chosen)
    core = shapely.box(0, 0, 10, 10)
    for a, b in zip(end.way[:-1], end.way[1:], strict=True):  # the way enters no core
        if a[2] == b[2]:
            leg = shapely.LineString([a[:2], b[:2]]) if np.any(a != b) else shapely.Point(a[:2])
            assert not (20 < a[2] < 40 and leg.relate_pattern(core, "T********"))
        else:
            inside = core.contains_properly(shapely.Point(a[:2]))
            assert not (inside and min(a[2], b[2]) < 40 and max(a[2], b[2]) > 20)
    # Beyond the way the route keeps α from the footprint: the checker without relaxation.
    body = res.path[len(end.way) - 1:]
    assert check_path_3d(body, body[0], body[-1], e.model, chosen).ok
    if end.direction == "horizontal" and 20 <= z <= 40:
        # Measured to the core when the way comes within α of the footprint; a way that
        # keeps α from it (a start on the margin's edge) loses nothing.
        horizontal, _ = res.stats["reduced_clearance_start"]
        way = shapely.LineString(end.way[:, :2])
        if way.distance(CORED.footprint) < 1.0:
            assert horizontal == pytest.approx(way.distance(core))
        else:
            assert horizontal == math.inf


def test_a_way_into_the_core_is_refused_by_the_checker():
    e = env([CORED])
    res = e.plan((-1, 5, 30), (30, 5, 30))  # in the footprint, 1 outside the core: led west
    assert res.success, res.message
    assert res.path[1][0] <= -4 and res.path[1][1] == 5
    into = np.array([[-1, 5, 30], [5, 5, 30], [5, 20, 30]], float)
    path = np.vstack([into, [[30, 20, 30], [30, 5, 30]]])
    verdict = check_path_3d(path, path[0], path[-1], e.model, start_way=into)
    assert not verdict.ok and "enters prism 0" in verdict.reason
