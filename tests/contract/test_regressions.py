"""Named regression cases: the failures users report of other planners, and ones found here.

Every case runs on every registered method (hull model). A SUCCESS path is always checked by
the independent oracle; methods that must solve these simple cases (``igp``, and
``visgraph`` when registered) must answer SUCCESS, and where the shortest length is known
from the brute-force visibility graph, igp must match it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

import igpath
from igpath import Environment, InvalidInputError
from igpath.geometry.hull import convex_hull, signed_area

from .oracle import Reference, VisibilityOracle, check_path

METHODS = igpath.available_methods()
MUST_SOLVE = {"igp", "visgraph"}
SQUARE = np.array([[2.0, -1.0], [4.0, -1.0], [4.0, 1.0], [2.0, 1.0]])
UTM = np.array([5.0e5, 4.0e6])


def _checked(env: Environment, obstacles: list, start, goal, method: str, clearance: float
             ) -> igpath.PlanResult:
    """Plan, check any SUCCESS independently, and demand SUCCESS from the exact methods."""
    start, goal = np.asarray(start, float), np.asarray(goal, float)
    res = env.plan(start, goal, method, time_limit=10.0)
    if res.success:
        breach = check_path(res.path, start, goal, Reference(obstacles), clearance)
        assert breach is None, breach
    elif method in MUST_SOLVE:
        pytest.fail(f"{method}: {res.status.value}: {res.message}")
    else:
        assert res.message
    return res


def _optimal(env: Environment, start, goal) -> float:
    covers = env.planning_obstacles().vertices
    return VisibilityOracle(covers).shortest(env.to_local(np.asarray(start, float)),
                                             env.to_local(np.asarray(goal, float)))


@pytest.mark.parametrize("method", METHODS)
def test_goal_inside_an_obstacle_is_rejected(method: str) -> None:
    env = Environment([SQUARE], clearance=0.0)
    with pytest.raises(InvalidInputError, match=r"goal: \[3\.0, 0\.0\] lies inside obstacle 0"):
        env.plan((0, 0), (3, 0), method)


@pytest.mark.parametrize("method", METHODS)
def test_goal_in_the_clearance_zone_is_reached_by_the_shortest_way(method: str) -> None:
    env = Environment([SQUARE], clearance=0.5)
    res = env.plan((0, 0), (3, 1.25), method, time_limit=10.0)
    if not res.success:
        assert method not in MUST_SOLVE and res.message
        return
    # The last leg comes straight down from the cover's top edge (y = 1.5); only it is
    # excused from the clearance, which is measured: 0.25.
    assert res.stats["margin_legs_goal"] == 1
    assert res.path[-2][0] == 3.0 and res.path[-2][1] == pytest.approx(1.5, abs=1e-9)
    assert res.min_clearance == pytest.approx(0.25)
    assert "goal lay within the clearance 0.5 of obstacle 0 (0.25 from obstacle 0)" in res.message
    breach = check_path(res.path, np.zeros(2), np.array([3, 1.25]), Reference([SQUARE]), 0.5,
                        (0, 1))
    assert breach is None, breach


@pytest.mark.parametrize("method", METHODS)
def test_goal_on_an_edge(method: str) -> None:
    env = Environment([SQUARE], clearance=0.0)
    res = _checked(env, [SQUARE], (0, 0), (3, 1), method, 0.0)
    if method == "igp":
        assert res.length == pytest.approx(_optimal(env, (0, 0), (3, 1)))


@pytest.mark.parametrize("method", METHODS)
def test_start_on_a_vertex(method: str) -> None:
    env = Environment([SQUARE], clearance=0.0)
    res = _checked(env, [SQUARE], (2, -1), (6, 0), method, 0.0)
    if method == "igp":
        assert res.length == pytest.approx(2 + math.hypot(2, 1))


@pytest.mark.parametrize("method", METHODS)
def test_start_and_goal_on_opposite_edges(method: str) -> None:
    env = Environment([SQUARE], clearance=0.0)
    res = _checked(env, [SQUARE], (3, -1), (3, 1), method, 0.0)
    if method == "igp":
        assert res.length == pytest.approx(4.0)


@pytest.mark.parametrize("method", METHODS)
def test_start_equals_goal(method: str) -> None:
    env = Environment([SQUARE], clearance=0.5)
    res = _checked(env, [SQUARE], (0, 0), (0, 0), method, 0.5)
    assert res.success and res.length == 0.0


@pytest.mark.parametrize("method", METHODS)
def test_sliding_along_an_edge(method: str) -> None:
    env = Environment([SQUARE], clearance=0.0)
    res = _checked(env, [SQUARE], (0, -1), (6, -1), method, 0.0)
    if method == "igp":
        assert res.path.tolist() == [[0.0, -1.0], [6.0, -1.0]]


@pytest.mark.parametrize("method", METHODS)
def test_grazing_one_vertex(method: str) -> None:
    diamond = np.array([[3.0, 0.0], [4.0, 1.0], [3.0, 2.0], [2.0, 1.0]])
    env = Environment([diamond], clearance=0.0)
    res = _checked(env, [diamond], (0, 0), (6, 0), method, 0.0)
    if method == "igp":
        assert res.path.tolist() == [[0.0, 0.0], [6.0, 0.0]]


@pytest.mark.parametrize("method", METHODS)
def test_a_gap_narrower_than_the_clearance_is_closed(method: str) -> None:
    a = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 4.0], [0.0, 4.0]])
    b = a + [2.6, 0.0]  # a gap of 0.6 < 2 × 0.5: no path keeps 0.5 from both walls
    env = Environment([a, b], clearance=0.5)
    assert env.merged == [(0, 1)]
    res = _checked(env, [a, b], (2.3, -2.0), (2.3, 6.0), method, 0.5)
    if res.success:
        assert res.min_clearance >= 0.5 * (1 - 1e-7)
        assert res.length > 8.0  # it went round, not through the gap


@pytest.mark.parametrize("method", METHODS)
def test_collinear_vertices(method: str) -> None:
    rect = np.array([[2.0, -1.0], [2.5, -1.0], [3.0, -1.0], [3.5, -1.0], [4.0, -1.0],
                     [4.0, 1.0], [3.0, 1.0], [2.0, 1.0]])
    env = Environment([rect], clearance=0.0)
    assert len(env.obstacles[0]) == 4
    res = _checked(env, [rect], (0, -1), (3, -1), method, 0.0)  # goal on a collinear vertex
    if method == "igp":
        assert res.length == pytest.approx(3.0)
    _checked(env, [rect], (0, 0), (6, 0), method, 0.0)


@pytest.mark.parametrize("method", METHODS)
def test_a_tie_around_a_wall(method: str) -> None:
    wall = np.array([[4.0, -3.0], [5.0, -3.0], [5.0, 3.0], [4.0, 3.0]])
    env = Environment([wall], clearance=0.5)
    first = _checked(env, [wall], (0, 0), (9, 0), method, 0.5)
    again = env.plan((0, 0), (9, 0), method)
    assert again.path.tolist() == first.path.tolist()  # deterministic on a tie
    if method == "igp":
        assert first.length == pytest.approx(_optimal(env, (0, 0), (9, 0)), rel=1e-9)


def test_goal_enclosed_by_a_ring_of_obstacles_in_the_convex_model() -> None:
    # Eight boxes in a ring around (0, 0): their gaps are below 2α, so they merge into one
    # convex cover and the goal in the middle lies inside it: not a free point, but outside
    # every obstacle, so a plan reaches it by the shortest way in, through a gap, bending at
    # the boxes' corners (clearance 0, reported). The polygon model has it in a closed pocket.
    ring = []
    for k in range(8):
        c = 4.0 * np.array([math.cos(k * math.pi / 4), math.sin(k * math.pi / 4)])
        ring.append(c + np.array([[-1.2, -1.2], [1.2, -1.2], [1.2, 1.2], [-1.2, 1.2]]))
    env = Environment(ring, clearance=0.5)
    assert env.merged == [tuple(range(8))]
    for method in METHODS:
        with pytest.raises(InvalidInputError, match=r"goal: \[0\.0, 0\.0\] lies within the "
                           r"clearance 0\.5 of obstacles 0\+1\+2\+3\+4\+5\+6\+7 \(merged\)"):
            env.check_endpoint((0, 0), "goal")
        # The planner reaches it through a gap narrower than 2α, and says so.
        res = env.plan((10, 10), (0, 0), method, time_limit=10.0)
        if not res.success:
            assert method not in MUST_SOLVE and res.message
            continue
        legs = res.stats["margin_legs_goal"]
        breach = check_path(res.path, np.array([10.0, 10.0]), np.zeros(2), Reference(ring), 0.5,
                            (0, legs))
        assert breach is None, breach
        gap_clearance = Reference(ring).clearance_of(res.path[-1 - legs:])
        assert res.min_clearance == pytest.approx(gap_clearance) and gap_clearance < 0.5
        assert "reached by the shortest way in" in res.message


@pytest.mark.parametrize("method", METHODS)
def test_a_star_shaped_concave_zone(method: str) -> None:
    k = np.arange(10)
    radii = np.where(k % 2 == 0, 3.0, 1.0)
    star = np.column_stack([radii * np.cos(k * math.pi / 5), radii * np.sin(k * math.pi / 5)])
    star += [6.0, 0.0]
    env = Environment([star], clearance=0.5)
    assert len(env.obstacles[0]) == 5  # the convex cover is the pentagon of the tips
    notch = (6.0 + 2.0 * math.cos(math.pi / 5), 2.0 * math.sin(math.pi / 5))
    with pytest.raises(InvalidInputError, match="goal: .* lies inside obstacle 0"):
        env.plan((0, 0), notch, method)
    res = _checked(env, [star], (0.0, 0.5), (12.0, -0.5), method, 0.5)
    if method == "igp":
        assert res.length == pytest.approx(_optimal(env, (0.0, 0.5), (12.0, -0.5)), rel=1e-9)


@pytest.mark.parametrize("method", METHODS)
def test_no_obstacles(method: str) -> None:
    env = Environment([], clearance=0.5, bounds=(-1, -1, 11, 11))
    res = _checked(env, [], (0, 0), (10, 10), method, 0.5)
    if method == "igp":
        assert res.path.tolist() == [[0.0, 0.0], [10.0, 10.0]]
        assert res.min_clearance == math.inf


@pytest.mark.parametrize("method", METHODS)
def test_fence_grazing_keeps_the_clearance(method: str) -> None:
    # A 40 m fence, 10 cm thick; the straight line passes 2 cm from its end post.
    fence = UTM + np.array([[0.0, 0.0], [40.0, 0.0], [40.0, 0.1], [0.0, 0.1]])
    start, goal = UTM + [20.0, -30.0], UTM + [20.0 + 20.02 * 50 / 30, 20.0]
    straight = shapely.LineString([start, goal]).distance(shapely.Polygon(fence))
    assert 0.0 < straight < 0.02
    clearance = 2.0
    env = Environment([fence], clearance=clearance)
    res = _checked(env, [fence], start, goal, method, clearance)
    if res.success:
        measured = shapely.LineString(res.path).distance(shapely.Polygon(fence))
        assert measured >= clearance * (1 - 1e-9)
        assert res.min_clearance == pytest.approx(measured, rel=1e-6)


def test_hull_of_a_small_obstacle_at_utm_coordinates() -> None:
    # Found by the contract suite: the shoelace sum on raw UTM coordinates cancelled, so a
    # 3 mm obstacle at (5e5, 4e6) was refused as "zero area" (and orientation could flip).
    star = np.array([[3.0, 2.0], [2.25, 2.43301], [1.5, 2.86603], [1.5, 2.0], [1.5, 1.13397],
                     [2.25, 1.56699]]) * 1e-3
    at_origin = convex_hull(star)
    at_utm = convex_hull(star + UTM)
    np.testing.assert_allclose(at_utm - UTM, at_origin, atol=1e-9)
    assert signed_area(at_utm) == pytest.approx(signed_area(at_origin), rel=1e-6)
    env = Environment([star + UTM], clearance=0.0)
    res = env.plan(UTM, UTM + [0.004, 0.002])
    assert res.success


def test_points_on_an_edge_are_judged_as_in_world_coordinates() -> None:
    # Found by the contract suite (start "on" the edge of obstacle 6, clearance 0): the local
    # frame shifted an axis that straddles small numbers, rounding the obstacle by an ulp, so
    # a point Shapely puts on the boundary was refused as "inside". The origin now shifts an
    # axis only where subtracting it is exact.
    tri = np.array([[6.734621322598249, 5.234621322598249],
                    [3.5737170047214804, 1.641231811701081],
                    [6.734621322598249, 1.7653786774017501]])
    others = [np.array([[1.0, 2.0], [3.0, 2.0], [3.0, 3.0], [1.0, 3.0]]),
              np.array([[3.0, 5.0], [1.5, 5.866025403784438], [1.5, 4.133974596215562]])]
    env = Environment([*others, tri], clearance=0.0)
    poly = shapely.Polygon(tri)
    a, b = tri[1], tri[2]
    for t in [0.2508963, 0.25, 0.5, 1 / 3, 0.7, 0.9]:
        p = a + t * (b - a)
        inside = poly.contains(shapely.Point(p))
        try:
            env.check_endpoint(p, "start")
            refused = False
        except InvalidInputError:
            refused = True
        assert refused == inside, (t, p.tolist())
    res = env.plan((4.363943084190673, 1.6722685281262482), (0.6190198289538609, 2.45714099),
                   "igp")
    assert res.success
