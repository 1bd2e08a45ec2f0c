"""End points in a clearance margin: left by the shortest way, the reduced clearance reported.

The oracles are plain Shapely: the distance from the point to the outside of the union of the
grown covers that contain it (the length of the shortest way out when it is straight), and
the distances from the path to the raw obstacles (their hulls in the hull model).
"""

import math

import numpy as np
import pytest
import shapely
from hypothesis import assume, given
from hypothesis import strategies as st

import igpath
from igpath import InvalidInputError, ObstacleModel
from igpath.endpoints import Endpoint, way_out
from igpath.generate import random_convex_polygon
from igpath.planning.registry import planner_class

FAR = np.array([8.0, 7.0])
BOUNDS = (-10.0, -10.0, 10.0, 10.0)
# Methods that must answer SUCCESS on one obstacle; the others are checked when they do.
MUST = {"igp", "visgraph"}


def _star(rng, radius):
    k = np.arange(10)
    angles = 2 * math.pi * k / 10 + rng.uniform(-0.1, 0.1, 10)
    radii = np.where(k % 2 == 0, radius, radius * rng.uniform(0.3, 0.6))
    return np.column_stack([np.cos(angles), np.sin(angles)]) * radii[:, None]


@st.composite
def margin_scenes(draw):
    """One convex or star-shaped obstacle, a model, α, and a point in the obstacle's margin."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    kind = draw(st.sampled_from(["convex", "star"]))
    model = draw(st.sampled_from(["hull", "polygon"]))
    alpha = draw(st.sampled_from([0.3, 0.5, 1.0]))
    poly = random_convex_polygon(rng, (0.0, 0.0), 3.0) if kind == "convex" else _star(rng, 3.0)
    shape = shapely.Polygon(poly)
    reference = shape.convex_hull if model == "hull" else shape
    # A point on the model's boundary, pushed out along the edge's outward normal.
    ring = np.asarray(reference.exterior.coords)
    if shapely.Polygon(ring).exterior.is_ccw is False:
        ring = ring[::-1]
    edge = draw(st.integers(0, len(ring) - 2))
    t = draw(st.floats(0.05, 0.95))
    a, b = ring[edge], ring[edge + 1]
    normal = np.array([b[1] - a[1], a[0] - b[0]]) / math.hypot(*(b - a))
    point = a + t * (b - a) + draw(st.floats(0.05, 0.95)) * alpha * normal
    return poly, model, alpha, point, reference, kind


def _methods(model):
    return [m for m in igpath.available_methods()
            if ObstacleModel(model) in planner_class(m).capabilities.obstacle_models]


def _options(method):
    return {"resolution": 0.05} if "resolution" in planner_class(method).option_names() else {}


def _line(points):
    return shapely.LineString(points) if len(np.unique(points, axis=0)) > 1 \
        else shapely.Point(points[0])


def _brute_force_exit_distance(env, model, point):
    """Distance from ``point`` to the outside of the union of the grown covers holding it."""
    grown = env.workspace.grown_covers(ObstacleModel(model)).geoms
    holding = [g for g in grown if g.contains(shapely.Point(point))]
    return shapely.union_all(holding).boundary.distance(shapely.Point(point))


@given(margin_scenes(), st.sampled_from(["start", "goal"]))
def test_a_point_in_the_margin_is_left_by_the_shortest_way(scene, role):
    poly, model, alpha, point, reference, kind = scene
    env = igpath.Environment([poly], clearance=alpha, bounds=BOUNDS)
    p = shapely.Point(point)
    assume(not reference.intersects(p))
    assume(any(g.contains(p) for g in env.workspace.grown_covers(ObstacleModel(model)).geoms))
    exit_distance = _brute_force_exit_distance(env, model, point)
    depth = reference.distance(p)
    assert depth < alpha * 1.09
    for method in _methods(model):
        args = (point, FAR) if role == "start" else (FAR, point)
        res = env.plan(*args, method, model=model, **_options(method))
        if not res.success:
            assert method not in MUST, f"{method}: {res.status.value}: {res.message}"
            continue
        path = res.path if role == "start" else res.path[::-1]
        legs = res.stats[f"margin_legs_{role}"]
        way, rest = path[:legs + 1], path[legs:]
        length = float(np.hypot(*np.diff(way, axis=0).T).sum())
        # The shortest way out: straight to the nearest point outside, a few ulps past it.
        assert length >= exit_distance * (1 - 1e-9)
        if legs == 1:
            assert length == pytest.approx(exit_distance, rel=1e-9, abs=1e-12)
        if kind == "convex" or model == "hull":
            assert legs == 1
        # The reported clearance is the measured one, no more than the point's own; the
        # rest of the path keeps the full clearance.
        assert res.min_clearance == pytest.approx(reference.distance(_line(path)), abs=1e-12)
        assert res.min_clearance <= depth + 1e-12
        if kind == "convex" or model == "hull":
            assert res.min_clearance == pytest.approx(depth, abs=1e-12)
        assert res.stats[f"reduced_clearance_{role}"] == pytest.approx(
            reference.distance(_line(way)), abs=1e-12)
        assert reference.distance(_line(rest)) >= alpha * (1 - 1e-6)
        assert not reference.buffer(-1e-9).intersects(_line(way))
        assert f"{role} lay within the clearance {alpha:g} of obstacle 0" in res.message


@given(margin_scenes())
def test_a_point_inside_the_obstacle_is_refused_by_name(scene):
    poly, model, alpha, point, reference, _ = scene
    env = igpath.Environment([[(20, 20), (21, 20), (21, 21)], poly], clearance=alpha)
    inside = np.asarray(reference.representative_point().coords[0])
    with pytest.raises(InvalidInputError, match=r"^goal: .* lies inside obstacle 1$"):
        env.plan(FAR, inside, "visgraph", model=model)


@pytest.mark.parametrize("model", ["hull", "polygon"])
def test_a_point_in_two_margins_leaves_both(model):
    # Two boxes 0.6 apart with α = 0.5: a point between them lies in both margins.
    boxes = [shapely.box(-2, -1, -0.3, 1), shapely.box(0.3, -1, 2, 1)]
    env = igpath.Environment(boxes, clearance=0.5)
    point = np.array([0.1, 0.4])
    assert all(b.buffer(0.5).contains(shapely.Point(point)) for b in boxes)
    res = env.plan(point, FAR, model=model, method="visgraph")
    assert res.success, res.message
    legs = res.stats["margin_legs_start"]
    exit_point = res.path[legs]
    assert all(b.distance(shapely.Point(exit_point)) >= 0.5 * (1 - 1e-9) for b in boxes)
    assert legs == 1
    if model == "hull":  # straight up: the merged cover's top edge is at y = 1.5
        assert exit_point[0] == pytest.approx(0.1) and exit_point[1] == pytest.approx(1.5)
    else:  # to the cusp where the two grown boxes' rounded corners meet, (0, 1.4)
        assert exit_point == pytest.approx([0.0, 1.4], abs=0.05)
    length = math.hypot(*(exit_point - point))
    assert length == pytest.approx(_brute_force_exit_distance(env, model, point), rel=1e-9)
    assert res.min_clearance == pytest.approx(0.2)  # the point's own distance to the right box


def test_start_equal_to_goal_in_a_margin():
    env = igpath.Environment([shapely.box(4, -1, 6, 1)], clearance=0.5)
    res = env.plan((6.3, 0.0), (6.3, 0.0))
    assert res.success and res.length == 0.0 and res.path.tolist() == [[6.3, 0.0]] * 2
    assert res.min_clearance == pytest.approx(0.3)
    assert res.message.startswith("start and goal (one point) lay within the clearance 0.5")
    assert res.stats["reduced_clearance_start"] == res.stats["reduced_clearance_goal"]
    # The one (zero-length) leg is both ways: out of the start's margin and into the goal's.
    assert res.stats["margin_legs_start"] == res.stats["margin_legs_goal"] == 1


def test_both_end_points_in_margins():
    env = igpath.Environment([shapely.box(4, -1, 6, 1)], clearance=0.5)
    res = env.plan((3.8, 0.0), (6.3, 0.5), "visgraph")
    assert res.success
    assert res.stats["margin_legs_start"] == 1 and res.stats["margin_legs_goal"] == 1
    assert res.min_clearance == pytest.approx(0.2)
    assert "start lay within" in res.message and "goal lay within" in res.message


def test_paper_mode_has_no_margins():
    env = igpath.Environment([shapely.box(4, -1, 6, 1)], clearance=0.5, safety="paper")
    res = env.plan((6.3, 0.0), FAR)
    assert res.success and res.message == "" and "margin_legs_start" not in res.stats


def test_an_enclosed_margin_has_no_way_out():
    # A courtyard narrower than 2α inside a building (polygon model): the grown building
    # fills it, and every way out crosses a wall.
    building = shapely.box(-3, -3, 3, 3).difference(shapely.box(-0.4, -0.4, 0.4, 0.4))
    env = igpath.Environment([building], clearance=0.5)
    with pytest.raises(InvalidInputError, match=r"^start: \[0\.0, 0\.0\] lies within the "
                       r"clearance 0\.5 of obstacle 0, and every way out of it enters an "
                       r"obstacle$"):
        env.plan((0, 0), FAR, "visgraph", model="polygon")
    # In the hull model the courtyard is part of the obstacle.
    with pytest.raises(InvalidInputError, match=r"^start: .* lies inside obstacle 0$"):
        env.plan((0, 0), FAR)


def test_the_way_bends_around_an_obstacle_in_the_way():
    # Hull model: a small box just outside a big one merges with it (their clearances touch);
    # a point behind the small box leaves the merged cover around it, not through it.
    big, small = shapely.box(-3, -3, 3, 3), shapely.box(3.4, -0.2, 3.6, 0.2)
    env = igpath.Environment([big, small], clearance=0.5)
    assert env.merged == [(0, 1)]
    point = np.array([3.2, 0.0])
    res = env.plan(point, FAR)
    assert res.success, res.message
    legs = res.stats["margin_legs_start"]
    way = res.path[:legs + 1]
    line = shapely.LineString(way)
    assert not small.buffer(-1e-12).intersects(line) and not big.buffer(-1e-12).intersects(line)
    assert legs >= 2  # bent at a corner of the small box
    assert res.min_clearance == pytest.approx(min(big.distance(line), small.distance(line)))


def test_far_from_zero_the_exit_point_is_free_after_the_round_trip():
    shift = np.array([500_000.0, 4_100_000.0])
    box = np.array([[4.0, -1.0], [6.0, -1.0], [6.0, 1.0], [4.0, 1.0]]) + shift
    env = igpath.Environment([box], clearance=0.5)
    assert not np.array_equal(env.origin, [0, 0])
    point = shift + [6.4999999, 0.3]
    res = env.plan(point, shift + FAR)
    assert res.success
    exit_point = res.path[1]
    env.check_endpoint(exit_point, "start")  # free: no error
    assert res.min_clearance == pytest.approx(0.4999999, abs=1e-6)


def test_way_out_directly():
    env = igpath.Environment([shapely.box(4, -1, 6, 1)], clearance=0.5)
    ws = env.workspace
    local = ws.to_local(np.array([5.0, 1.2]))
    way = way_out(local, ws.grown_covers(), ws.covers())
    assert way.shape == (2, 2) and way[1][0] == local[0] and way[1][1] == pytest.approx(1.5)
    assert not len(ws.grown_covers().containing(way[1]))
    # A free point needs no way out.
    assert way_out(way[1], ws.grown_covers(), ws.covers()).tolist() == [way[1].tolist()]


@pytest.mark.parametrize("point", [(3.2, 0.0), (3.25, 0.1), (3.3, -0.15), (3.2, 0.3)])
def test_a_bent_way_is_the_shortest_against_brute_force(point):
    # Brute force: the shortest obstacle-avoiding path (visibility graph) from the point to
    # each of many points on the merged cover's boundary; the way out must match the best.
    from contract.oracle import VisibilityOracle

    big, small = shapely.box(-3, -3, 3, 3), shapely.box(3.4, -0.2, 3.6, 0.2)
    env = igpath.Environment([big, small], clearance=0.5)
    point = np.array(point)
    res = env.plan(point, FAR)
    assert res.success, res.message
    way = res.path[:res.stats["margin_legs_start"] + 1]
    length = float(np.hypot(*np.diff(way, axis=0).T).sum())
    oracle = VisibilityOracle([np.asarray(b.exterior.coords)[:-1] for b in (big, small)])
    boundary = env.workspace.grown_covers().geoms[0].exterior  # local = world here
    assert np.array_equal(env.origin, [0, 0])
    samples = shapely.get_coordinates(shapely.segmentize(boundary, 0.005))
    near = samples[np.hypot(*(samples - point).T) < 1.2]
    brute = min(oracle.shortest(point, q) for q in near)
    assert brute - 0.005 <= length <= brute + 1e-6


@given(st.floats(-1e6, 1e6), st.floats(-1e6, 1e6), st.sampled_from(["start", "goal"]))
def test_free_endpoint_builds_what_the_constructor_builds(x, y, role):
    import dataclasses

    from igpath.endpoints import free_endpoint

    point = np.array([x, y])
    local = point - np.array([3.0, -2.0])
    fast = free_endpoint(role, point, local.copy())
    slow = Endpoint(role, point, local[None, :].copy())
    assert type(fast) is Endpoint
    assert list(vars(fast)) == [f.name for f in dataclasses.fields(Endpoint)]
    for f in dataclasses.fields(Endpoint):
        a, b = getattr(fast, f.name), getattr(slow, f.name)
        if isinstance(a, np.ndarray):
            assert a.shape == b.shape and a.dtype == b.dtype and np.array_equal(a, b)
        else:
            assert a is b or a == b, f.name
    assert not fast.in_margin and np.array_equal(fast.free, slow.free)
    with pytest.raises(dataclasses.FrozenInstanceError):
        fast.role = "x"  # type: ignore[misc]


def _endpoint_or_error(ws, point, role, model):
    from igpath.endpoints import resolve_endpoint

    try:
        end = resolve_endpoint(ws, point, role, model)
    except InvalidInputError as exc:
        return str(exc)
    return (end.role, end.point.tolist(), end.way.tolist(), end.cover, end.nearest,
            None if math.isnan(end.distance) else end.distance)


@given(st.integers(0, 10_000), st.sampled_from([0.0, 0.5]),
       st.sampled_from(["uniform", "vertex", "edge"]),
       st.sampled_from([ObstacleModel.HULL, ObstacleModel.POLYGON]))
def test_the_certified_free_end_point_is_the_looked_up_one(seed, clearance, where, model):
    # The kernels' shortcut for a free end point gives what the lookups (GEOS) give: the
    # same end point, or the same error for a point inside or near an obstacle.
    from igpath import kernels

    rng = np.random.default_rng(seed)
    polys = [random_convex_polygon(rng, rng.uniform(0, 30, 2), 3.0, 6) for _ in range(6)]
    env = igpath.Environment(polys, clearance=clearance, bounds=(-5, -5, 35, 35))
    ws = env.workspace
    verts = np.concatenate([np.asarray(p) for p in polys])
    for _ in range(8):
        if where == "uniform":
            p = rng.uniform(-6, 36, 2)
        elif where == "vertex":
            p = verts[rng.integers(len(verts))].copy()
        else:
            i = rng.integers(len(verts) - 1)
            p = verts[i] + rng.random() * (verts[i + 1] - verts[i])
        with kernels.use(False):
            want = _endpoint_or_error(ws, p, "start", model)
        assert _endpoint_or_error(ws, p, "start", model) == want

