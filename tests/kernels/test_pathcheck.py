"""The clearance kernel: the checker's verdict and clearance are GEOS's, with or without it."""

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

import igpath
from igpath import kernels
from igpath.generate import random_scenario
from igpath.geometry.hull import convex_hull
from igpath.kernels.pathcheck import nearest_candidates
from igpath.obstacles import ObstacleSet
from igpath.planning.validation import check_path


def _set(polys):
    return ObstacleSet.from_convex(polys, [(k,) for k in range(len(polys))])


@given(st.integers(0, 10_000), st.sampled_from([(0.0, 0.0), (5.0e5, 4.0e6)]),
       st.sampled_from([1e-3, 1.0, 1e3]), st.booleans())
def test_check_path_is_identical_with_and_without_kernels(seed, offset, scale, repeated):
    rng = np.random.default_rng(seed)
    polys = [offset + scale * convex_hull(rng.integers(0, 6, (6, 2)) + 7 * np.array([k, 0]))
             for k in range(4) if len(np.unique(rng.integers(0, 6, (6, 2)), axis=0)) >= 3]
    polys = [p for p in polys if len(p) >= 3]
    obs = _set(polys)
    verts = np.concatenate(polys)
    # Paths through obstacle vertices (touching: clearance 0) and free points.
    pool = np.vstack([verts, offset + scale * rng.uniform(-3, 30, (10, 2))])
    path = pool[rng.integers(0, len(pool), rng.integers(2, 7))]
    if repeated:  # zero-length legs: a direct call may pass them (the front drops them)
        path = np.repeat(path, rng.integers(1, 4, len(path)), axis=0)
    with kernels.use(False):
        want = check_path(path, path[0], path[-1], obs, obs, 0.0)
    got = check_path(path, path[0], path[-1], obs, obs, 0.0)
    assert got.ok == want.ok and got.reason == want.reason
    assert got.min_clearance == want.min_clearance or (np.isnan(got.min_clearance)
                                                       and np.isnan(want.min_clearance))


def test_candidates_hold_the_nearest_obstacle():
    rng = np.random.default_rng(3)
    polys = [convex_hull(c + rng.uniform(-1, 1, (6, 2))) for c in rng.uniform(0, 50, (30, 2))]
    obs = _set(polys)
    for _ in range(50):
        path = rng.uniform(-5, 55, (4, 2))
        pack = obs.kernel_pack()
        near = nearest_candidates(path, pack.xs, pack.ys, pack.offsets, pack.boxes)
        exact = shapely.distance(shapely.LineString(path), obs.geoms)
        assert int(np.argmin(exact)) in near.tolist()
        assert len(near) < len(polys)


@pytest.mark.parametrize("clearance", [0.0, 0.5])
def test_planned_paths_report_the_same_clearance(clearance):
    sc = random_scenario(40, 30, 2, goals=6, clearance=clearance)
    env = igpath.Environment(sc.obstacles, clearance=clearance, bounds=sc.bounds)
    for g in sc.goals:
        for method in ("igp", "visgraph"):
            got = env.plan(sc.start, g, method)
            with kernels.use(False):
                want = env.plan(sc.start, g, method)
            assert got.status == want.status and got.min_clearance == want.min_clearance
            np.testing.assert_array_equal(got.path, want.path)


@pytest.mark.parametrize("case", ["nan", "start", "goal", "blocked", "free", "still"])
def test_every_verdict_is_identical_with_and_without_kernels(case):
    obs = _set([convex_hull(np.array([[2.0, -1], [4, -1], [4, 1], [2, 1]])),
                convex_hull(np.array([[6.0, 3], [8, 3], [7, 5]]))])
    path = np.array([[0.0, 0.0], [2.0, 1.0], [4.0, 1.0], [10.0, 0.0]])
    start, goal = path[0].copy(), path[-1].copy()
    if case == "nan":
        path[1, 1] = np.nan
    elif case == "start":
        start = start + 1e-9
    elif case == "goal":
        goal = goal - 1e-9
    elif case == "blocked":
        path = np.array([[0.0, 0.0], [5.0, 0.0], [10.0, 0.0]])
    elif case == "still":
        path = np.array([[0.0, 0.0], [0.0, 0.0]])
        start = goal = path[0]
    with kernels.use(False):
        want = check_path(path, start, goal, obs, obs, 0.5)
    got = check_path(path, start, goal, obs, obs, 0.5)
    assert (got.ok, got.reason) == (want.ok, want.reason)
    assert got.min_clearance == want.min_clearance or (np.isnan(got.min_clearance)
                                                       and np.isnan(want.min_clearance))


def test_a_path_through_a_vertex_has_clearance_zero_as_geos_says():
    square = convex_hull(np.array([[2.0, -1], [4, -1], [4, 1], [2, 1]]))
    obs = _set([square])
    path = np.array([[0.0, 0.0], [2.0, 1.0], [4.0, 1.0], [10.0, 0.0]])
    assert check_path(path, path[0], path[-1], obs, obs, 0.0).min_clearance == 0.0
    assert shapely.distance(shapely.LineString(path), obs.geoms[0]) == 0.0


def test_shares_vertex_finds_vertices_through_the_box_index():
    from igpath.kernels.pathcheck import shares_vertex

    rng = np.random.default_rng(11)
    centres = [(10.0 * i, 10.0 * j) for i in range(8) for j in range(8)]  # 64: indexed
    polys = [convex_hull(np.array(c) + rng.uniform(-3, 3, (6, 2))) for c in centres]
    obs = _set(polys)
    pack = obs.kernel_pack()
    assert pack.grid[2] > 0  # the grid is in use
    args = (pack.xs, pack.ys, pack.offsets, pack.boxes, pack.grid, pack.cell_start,
            pack.cell_items)
    for k in rng.integers(0, len(polys), 20):
        v = polys[k][rng.integers(len(polys[k]))]
        assert shares_vertex(np.array([[-50.0, -50.0], v, [200.0, 3.0]]), *args)
        assert not shares_vertex(np.array([[-50.0, -50.0], v + 1e-9, [200.0, 3.0]]), *args)


@given(st.integers(0, 10_000))
def test_the_fused_verdict_is_the_verdict_and_the_vertex_test(seed):
    from igpath.kernels import pathcheck as pc

    rng = np.random.default_rng(seed)
    polys = [convex_hull(c + rng.uniform(-2, 2, (6, 2))) for c in rng.uniform(0, 30, (8, 2))]
    obs = _set([p for p in polys if len(p) >= 3])
    pack = obs.kernel_pack()
    pool = np.vstack([np.concatenate(polys), rng.uniform(-3, 33, (6, 2))])
    path = np.ascontiguousarray(pool[rng.integers(0, len(pool), rng.integers(2, 6))])
    start, goal = path[0].copy(), (path[-1] if rng.random() < 0.9 else pool[0]).copy()
    code, leg, moving, shares = pc.path_verdict_vertex(path, start, goal, *pack)
    assert (code, leg, moving) == pc.path_verdict(path, start, goal, *pack)
    assert shares == (code == pc.PATH_OK and moving and pc.shares_vertex(
        path, pack.xs, pack.ys, pack.offsets, pack.boxes, pack.grid, pack.cell_start,
        pack.cell_items))


def _ring_pool(rng, poly, offset, scale, extra):
    """Points on and near a polygon: its vertices, points on its edges, random points."""
    m = len(poly)
    t = rng.uniform(0, 1, (m, 1))
    on_edges = poly + t * (np.roll(poly, -1, axis=0) - poly)
    return np.vstack([poly, on_edges, offset + scale * rng.uniform(-3, 9, (extra, 2))])


@given(st.integers(0, 10_000), st.sampled_from([(0.0, 0.0), (5.0e5, 4.0e6), (-3.7e4, 1e3)]),
       st.sampled_from([1e-3, 1.0, 1e3]))
def test_geos_polygon_distance_is_shapelys_bit_for_bit(seed, offset, scale):
    from igpath.kernels.pathcheck import geos_polygon_distance

    rng = np.random.default_rng(seed)
    poly = offset + scale * convex_hull(rng.uniform(0, 6, (7, 2)))
    obs = _set([poly])
    assert obs.rings_are_vertices()
    pack = obs.kernel_pack()
    pool = _ring_pool(rng, poly, offset, scale, 8)
    for _ in range(10):
        path = pool[rng.integers(0, len(pool), rng.integers(2, 6))]
        if not shapely.disjoint(shapely.Point(path[0]), obs.geoms[0]):
            continue  # the kernel's precondition: the first point outside
        got = geos_polygon_distance(np.ascontiguousarray(path), pack.xs, pack.ys, 0,
                                    len(poly), pack.boxes[0])
        assert got == shapely.distance(shapely.LineString(path), obs.geoms[0])


@given(st.integers(0, 10_000), st.sampled_from([(0.0, 0.0), (5.0e5, 4.0e6)]),
       st.sampled_from([1e-3, 1.0, 1e3]))
def test_geos_clearance_is_geos_on_every_obstacle(seed, offset, scale):
    from igpath.kernels.pathcheck import geos_clearance

    rng = np.random.default_rng(seed)
    polys = [offset + scale * convex_hull(rng.uniform(0, 5, (6, 2)) + 7 * np.array([k, k % 2]))
             for k in range(4)]
    obs = _set(polys)
    pack = obs.kernel_pack()
    pool = np.vstack([_ring_pool(rng, p, offset, scale, 0) for p in polys]
                     + [offset + scale * rng.uniform(-3, 30, (10, 2))])
    for _ in range(10):
        path = np.ascontiguousarray(pool[rng.integers(0, len(pool), rng.integers(2, 6))])
        got = geos_clearance(path, pack.xs, pack.ys, pack.offsets, pack.boxes, pack.certified)
        want = float(shapely.distance(shapely.LineString(path), obs.geoms).min())
        assert got == want or got == -1.0
        if got == -1.0:  # only where the first point is not certified outside an obstacle
            first = shapely.Point(path[0])
            assert any(shapely.distance(first, g) < 1e-6 * scale for g in obs.geoms)


def test_rings_are_vertices_only_when_they_are():
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    assert _set([square]).rings_are_vertices()
    turned = ObstacleSet(np.array([shapely.Polygon(np.roll(square, 1, axis=0))]), ((0,),),
                         (square,))
    assert not turned.rings_are_vertices()  # the same polygon, its ring starting elsewhere
    general = ObstacleSet(np.array([shapely.Polygon(square)]), ((0,),))
    assert not general.rings_are_vertices()
