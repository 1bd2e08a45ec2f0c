"""Algorithm 2: around one convex obstacle (clearance 0) igp is exactly the shortest path.

The oracle is written here: a visibility graph over S, T and the polygon's vertices, edges
checked with Shapely against the polygon shrunk by a hair (so sliding along an edge or
touching a vertex is allowed), and Dijkstra.
"""

import math

import numpy as np
import pytest
import shapely
from _dijkstra import dijkstra
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import igpath
from igpath.geometry.hull import convex_hull
from igpath.planning.single_obstacle import Side, sees_vertices, shortest_detour, side_detours


def brute_force_shortest(s, t, ring):
    poly = shapely.Polygon(ring)
    scale = max(1.0, float(np.abs(ring).max()), float(np.abs(s).max()), float(np.abs(t).max()))
    core = poly.buffer(-1e-9 * scale)
    nodes = [np.asarray(s, float), np.asarray(t, float), *ring]

    def free(a, b):
        return not core.intersects(shapely.LineString([a, b]))

    def neighbours(u):
        for v in range(len(nodes)):
            if v != u and free(nodes[u], nodes[v]):
                yield v, float(np.hypot(*(nodes[v] - nodes[u])))

    return dijkstra(len(nodes), neighbours)


@st.composite
def scenes(draw):
    """A random convex polygon (round, long, or with many vertices) and S, T outside it."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    n = int(rng.integers(3, 14))
    stretch = draw(st.sampled_from([1.0, 0.3, 0.05]))
    pts = rng.normal(size=(n, 2)) * [1.0, stretch]
    theta = rng.uniform(0, 2 * math.pi)
    rot = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])
    scale = draw(st.sampled_from([0.5, 3.0, 40.0]))
    try:
        ring = convex_hull(pts @ rot.T * scale + rng.uniform(-20, 20, 2))
    except ValueError:
        assume(False)
    poly = shapely.Polygon(ring)
    lo, hi = np.array(poly.bounds[:2]), np.array(poly.bounds[2:])
    span = hi - lo
    s = lo - span + rng.uniform(size=2) * 3 * span
    if draw(st.booleans()):  # aim T through the obstacle, so most scenes need a detour
        centre = np.array(poly.centroid.coords[0])
        t = 2 * centre - s + rng.normal(size=2) * 0.2 * span
    else:
        t = lo - span + rng.uniform(size=2) * 3 * span
    assume(poly.distance(shapely.Point(s)) > 1e-6 * scale)
    assume(poly.distance(shapely.Point(t)) > 1e-6 * scale)
    return ring, s, t


@settings(max_examples=300)
@given(scenes())
def test_igp_is_the_shortest_path_around_one_obstacle(scene):
    ring, s, t = scene
    expected = brute_force_shortest(s, t, ring)
    env = igpath.Environment([ring], clearance=0)
    for shortcut in (False, True):
        res = env.plan(s, t, "igp", shortcut=shortcut)
        assert res.success, res.message
        assert res.length == pytest.approx(expected, rel=1e-9)


@settings(max_examples=150)
@given(scenes())
def test_shortest_detour_and_reversed_query(scene):
    ring, s, t = scene
    poly = shapely.Polygon(ring)
    expected = brute_force_shortest(s, t, ring)
    if not shapely.relate_pattern(shapely.LineString([s, t]), poly, "T********"):
        assert expected == pytest.approx(float(np.hypot(*(t - s))), rel=1e-12)
        return
    detour = shortest_detour(s, t, ring)
    assert detour is not None
    assert detour.length == pytest.approx(expected, rel=1e-9)
    # the detour's waypoints are vertices of the obstacle, on the side it claims
    d = t - s
    for p in detour.points:
        assert any(np.array_equal(p, v) for v in ring)
        side = np.sign(d[0] * (p[1] - s[1]) - d[1] * (p[0] - s[0]))
        assert side == int(detour.side)
    for side_detour, step in zip(side_detours(s, t, ring), (1, -1), strict=True):
        _check_chain_definition(s, t, ring, poly, side_detour, step)
    back = shortest_detour(t, s, ring)
    assert back.length == pytest.approx(detour.length, rel=1e-9)


def _sees(a, b, poly):
    return not shapely.relate_pattern(shapely.LineString([a, b]), poly, "T********")


def _check_chain_definition(s, t, ring, poly, detour, step):
    """The paper's rule: from the last vertex S sees to the first that sees T, along the chain
    (counter-clockwise on the right, clockwise on the left)."""
    assert detour is not None
    n = len(ring)
    index = [next(i for i in range(n) if np.array_equal(ring[i], p)) for p in detour.points]
    for a, b in zip(index, index[1:], strict=False):
        assert b == (a + step) % n  # consecutive chain vertices
    assert _sees(s, detour.points[0], poly)
    assert _sees(detour.points[-1], t, poly)
    for p in detour.points[:-1]:
        assert not _sees(p, t, poly)  # the first vertex that sees T ends the detour
    d = t - s
    after = ring[(index[0] + step) % n]
    if np.sign(d[0] * (after[1] - s[1]) - d[1] * (after[0] - s[0])) == int(detour.side):
        assert not _sees(s, after, poly)  # the last vertex S sees starts it


def test_paper_fig4_both_sides():
    # A heptagon crossed by S–T along +x: three vertices below (right), four above (left).
    ring = np.array([[3, -2], [6, -2.5], [8, -1], [8, 1], [6, 3], [4, 3.5], [2, 1]], float)
    s, t = np.array([0.0, 0.0]), np.array([10.0, 0.0])
    right, left = side_detours(s, t, ring)
    assert right.side is Side.RIGHT and left.side is Side.LEFT
    assert np.all(right.points[:, 1] < 0) and np.all(left.points[:, 1] > 0)
    # each side: the last vertex S sees, through the first vertex that sees T
    assert right.points.tolist() == [[3, -2], [6, -2.5]]
    assert left.points.tolist() == [[4, 3.5], [6, 3]]
    best = shortest_detour(s, t, ring)
    assert best.length == min(right.length, left.length)
    assert best.length == pytest.approx(brute_force_shortest(s, t, ring), rel=1e-12)


def test_paper_fig3_quadrilateral_shorter_side_is_taken():
    # The first right vertex is nearest the S–T line, but the left side is shorter.
    ring = np.array([[2, -1], [8, -1], [5, 1.2]], float)
    s, t = np.array([0.0, 0.0]), np.array([10.0, 0.0])
    right, left = side_detours(s, t, ring)
    assert right.points.tolist() == [[2, -1], [8, -1]]
    assert left.points.tolist() == [[5, 1.2]]
    assert left.length < right.length
    assert shortest_detour(s, t, ring).side is Side.LEFT


@settings(max_examples=200)
@given(st.lists(st.tuples(st.integers(-9, 9), st.integers(-9, 9)), min_size=3, max_size=9,
                unique=True),
       st.tuples(st.integers(-12, 12), st.integers(-12, 12)))
def test_sees_vertices_matches_the_exact_predicate(pts, p):
    """The cross-product visibility test agrees with the exact one (integers: no rounding)."""
    try:
        ring = convex_hull(np.array(pts, float))
    except ValueError:
        assume(False)
    point = np.array(p, float)
    poly = shapely.Polygon(ring)
    assume(not poly.contains(shapely.Point(point)))
    expected = [_sees(point, v, poly) for v in ring]
    assert sees_vertices(point, ring).tolist() == expected
