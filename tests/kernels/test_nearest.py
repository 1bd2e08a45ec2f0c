"""The clearance through the grid: bit for bit what GEOS gives over every obstacle."""

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely import Polygon

from igpath import kernels
from igpath.kernels.nearest import geos_distance_among, geos_rings_distance, grid_candidates
from igpath.obstacles import ObstacleSet
from igpath.planning import validation
from igpath.planning.validation import check_path

_L = Polygon([(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)])
_HOLED = Polygon([(0, 0), (4, 0), (4, 4), (0, 4)], [[(1, 1), (1, 3), (3, 3), (3, 2), (2, 1)]])


def _city(rng, count, offset=(0.0, 0.0), grow=0.0):
    """``count`` L-shapes and holed squares on a jittered lattice (no two overlap)."""
    side = int(np.ceil(np.sqrt(count)))
    polys = []
    for k in range(count):
        base = _HOLED if k % 4 == 0 else _L
        angle = float(rng.uniform(0, 360))
        poly = shapely.affinity.rotate(base, angle, origin=(2, 2))
        poly = shapely.buffer(poly, grow, quad_segs=3) if grow else poly
        cx, cy = 8.0 * (k % side), 8.0 * (k // side)
        polys.append(shapely.affinity.translate(poly, cx + offset[0], cy + offset[1]))
    return ObstacleSet(np.array(polys, dtype=object), [(k,) for k in range(count)])


def _free_path(rng, obs, legs):
    """A random polyline of 1 to ``legs`` legs that enters no obstacle."""
    path = _try_free_path(rng, obs, legs)
    while len(path) < 2:
        path = _try_free_path(rng, obs, legs)
    return path


def _try_free_path(rng, obs, legs):
    x0, y0, x1, y1 = shapely.total_bounds(obs.geoms)
    pts = [rng.uniform([x0, y0], [x1, y1])]
    while obs.containing(pts[0]).size:
        pts = [rng.uniform([x0, y0], [x1, y1])]
    coords = shapely.get_coordinates(obs.geoms)
    for _ in range(40 * legs):
        nxt = coords[rng.integers(len(coords))] if rng.random() < 0.5 else \
            rng.uniform([x0, y0], [x1, y1])
        if len(obs.exact_blocking(pts[-1], nxt)) == 0:
            pts.append(nxt)
            if len(pts) > legs:
                break
    return np.array(pts)


def _geos_clearance(path, obs):
    return float(shapely.distance(shapely.linestrings(path), obs.geoms).min())


@settings(max_examples=25)
@given(st.integers(0, 2**32 - 1), st.sampled_from([(0.0, 0.0), (5.0e5, 4.0e6)]),
       st.sampled_from([0.0, 0.5]), st.sampled_from([30, 120]))
def test_the_grid_clearance_is_geos_over_all_obstacles(seed, offset, grow, count):
    obs = _city(np.random.default_rng(seed), count, offset)
    # Paths among the obstacles grown by 0.5 (positive clearances, ties between obstacles)
    # or among the obstacles themselves (touching them at times: clearance 0).
    rng = np.random.default_rng(seed)
    around = _city(rng, count, offset, grow) if grow else obs
    path = _free_path(rng, around, int(rng.integers(1, 12)))
    pack = obs.ring_pack()
    near, reach, legs = grid_candidates(path, pack.xs, pack.ys, pack.ring_off, pack.poly_ring,
                                  pack.boxes, pack.grid, pack.cell_start, pack.cell_items,
                                  pack.scale)
    want = _geos_clearance(path, obs)
    exact = shapely.distance(shapely.linestrings(path), obs.geoms)
    assert int(np.argmin(exact)) in near.tolist()
    got = geos_distance_among(path, pack.gxs, pack.gys, pack.ring_off, pack.poly_ring,
                              pack.boxes, near, reach, legs)
    assert got == want or got == -1.0
    assert validation._clearance(path, obs) == want


def test_each_polygons_geos_distance_is_bit_equal():
    rng = np.random.default_rng(11)
    obs = _city(rng, 40, (5.0e5, 4.0e6), 0.5)
    pack = obs.ring_pack()
    for _ in range(60):
        path = _free_path(rng, obs, 6)
        exact = shapely.distance(shapely.linestrings(path), obs.geoms)
        for k in range(len(obs)):
            got = geos_rings_distance(path, pack.gxs, pack.gys, pack.ring_off,
                                      pack.poly_ring[k], pack.poly_ring[k + 1], pack.boxes[k],
                                      np.inf, 0, len(path) - 2)
            assert got == exact[k] or got == -1.0


def test_a_path_far_from_every_obstacle_still_finds_the_nearest():
    rng = np.random.default_rng(2)
    obs = _city(rng, 100)
    path = np.array([[-500.0, -500.0], [-400.0, -520.0], [-450.0, -300.0]])
    assert obs.ring_pack() is not None  # packed now (else on the set's second query)
    assert validation._clearance(path, obs) == _geos_clearance(path, obs)


@pytest.mark.parametrize("grow", [0.0, 0.5])
def test_check_path_is_identical_with_and_without_kernels(grow):
    rng = np.random.default_rng(7)
    ref = _city(rng, 150, grow=0.0)
    grown = _city(np.random.default_rng(7), 150, grow=grow) if grow else ref
    assert grown.ring_pack() is not None and ref.ring_pack() is not None
    for _ in range(30):
        path = _free_path(rng, grown, int(rng.integers(1, 20)))
        if rng.random() < 0.3:  # some paths that enter an obstacle
            path = np.vstack([path, shapely.get_coordinates(grown.geoms[5].centroid)])
        got = check_path(path, path[0], path[-1], grown, ref, grow)
        with kernels.use(False):
            want = check_path(path, path[0], path[-1], grown, ref, grow)
        assert (got.ok, got.reason) == (want.ok, want.reason)
        assert got.min_clearance == want.min_clearance or (
            np.isnan(got.min_clearance) and np.isnan(want.min_clearance))


def test_many_convex_obstacles_measure_through_the_grid(monkeypatch):
    """Above _KERNEL_DISTANCE_UP_TO the convex sets' clearance takes the grid too."""
    rng = np.random.default_rng(4)
    squares = [np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]]) + 3 * rng.integers(0, 30, 2)
               for _ in range(300)]
    obs = ObstacleSet.from_convex(squares, [(k,) for k in range(len(squares))])
    monkeypatch.setattr(validation, "_KERNEL_DISTANCE_UP_TO", 10)
    assert obs.ring_pack() is not None
    for _ in range(20):
        path = _free_path(rng, obs, 5)
        if not obs.blocked_segments(path[:-1], path[1:]).any():
            assert validation._clearance(path, obs) == _geos_clearance(path, obs)
