"""The certified leg test for general polygons: GEOS's verdicts, wherever it decides."""

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely import Polygon

from igpath import kernels
from igpath.kernels.rings import pack_rings, ring_polygon_state
from igpath.kernels.segments import BLOCKED, UNSURE
from igpath.obstacles import ObstacleSet

# Concave corners, holes, collinear vertices, notches: the shapes the polygon model has.
_SHAPES = [
    [(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)],                      # L
    [(0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)],      # U
    [(0, 0), (1, 0), (2, 0), (2, 2), (1, 2), (0, 2), (0, 1)],              # collinear vertices
    [(0, 0), (4, 0), (4, 1), (1, 1), (1, 2), (4, 2), (4, 3), (0, 3)],      # E-ish notch
    [(0, 0), (2, 1), (4, 0), (3, 2), (4, 4), (2, 3), (0, 4), (1, 2)],      # star
]
_HOLES = [
    ([(0, 0), (4, 0), (4, 4), (0, 4)], [[(1, 1), (1, 3), (3, 3), (3, 1)]]),
    ([(0, 0), (6, 0), (6, 4), (0, 4)], [[(1, 1), (1, 3), (2, 3), (2, 1)],
                                         [(3, 1), (3, 2), (5, 2), (4, 1)]]),
    ([(0, 0), (4, 0), (4, 4), (0, 4)], [[(1, 1), (2, 3), (3, 1), (2, 2)]]),  # concave hole
]


@st.composite
def _polygon(draw):
    """A polygon of the kinds above, possibly buffered (arc vertices), moved and scaled."""
    kind = draw(st.integers(0, len(_SHAPES) + len(_HOLES) - 1))
    poly = (Polygon(_SHAPES[kind]) if kind < len(_SHAPES)
            else Polygon(*_HOLES[kind - len(_SHAPES)]))
    if draw(st.booleans()):
        poly = shapely.buffer(poly, draw(st.sampled_from([0.25, 0.5])), quad_segs=2)
    if draw(st.booleans()):
        poly = shapely.reverse(poly)  # either winding: the pack orients it
    scale = draw(st.sampled_from([1.0, 0.1, 7.0]))
    offset = draw(st.sampled_from([(0.0, 0.0), (5.0e5, 4.0e6)]))
    return shapely.affinity.translate(shapely.affinity.scale(poly, scale, scale, origin=(0, 0)),
                                      *offset)


def _points(poly, rng, count):
    """Vertices, edge midpoints, grid points and random points around ``poly``."""
    coords = shapely.get_coordinates(poly)
    x0, y0, x1, y1 = poly.bounds
    pad = 0.3 * max(x1 - x0, y1 - y0)
    grid = np.stack(np.meshgrid(np.linspace(x0 - pad, x1 + pad, 5),
                                np.linspace(y0 - pad, y1 + pad, 5)), -1).reshape(-1, 2)
    free = rng.uniform([x0 - pad, y0 - pad], [x1 + pad, y1 + pad], (count, 2))
    pool = np.vstack([coords, (coords[:-1] + coords[1:]) / 2, grid, free])
    return pool[rng.integers(0, len(pool), (count, 2))]


def _geos(a, b, poly):
    seg = shapely.points(a) if np.array_equal(a, b) else shapely.linestrings([a, b])
    return bool(shapely.relate_pattern(seg, poly, "T********"))


@settings(max_examples=60)
@given(_polygon(), st.integers(0, 2**32 - 1))
def test_decided_verdicts_are_geos(poly, seed):
    pack = pack_rings(np.array([poly], dtype=object))
    assert pack.certified[0]
    rng = np.random.default_rng(seed)
    decided = 0
    for a, b in _points(poly, rng, 80):
        state = ring_polygon_state(a[0], a[1], b[0], b[1], pack.xs, pack.ys, pack.ring_off,
                                   pack.poly_ring[0], pack.poly_ring[1])
        if state != UNSURE:
            decided += 1
            assert (state == BLOCKED) == _geos(a, b, poly), (a.tolist(), b.tolist())
    assert decided > 0


def test_legs_between_vertices_of_grown_buildings_are_decided():
    """The polygon model's legs run vertex to vertex of grown L-shapes: no GEOS needed."""
    rng = np.random.default_rng(5)
    poly = shapely.buffer(Polygon(_SHAPES[0]), 0.5)
    pack = pack_rings(np.array([poly], dtype=object))
    coords = shapely.get_coordinates(poly)[:-1]
    pairs = rng.integers(0, len(coords), (400, 2))
    states = np.array([ring_polygon_state(*coords[i], *coords[j], pack.xs, pack.ys,
                                          pack.ring_off, 0, 1) for i, j in pairs])
    assert (states != UNSURE).mean() > 0.99
    for (i, j), s in zip(pairs, states, strict=True):
        if s != UNSURE:
            assert (s == BLOCKED) == _geos(coords[i], coords[j], poly)


def test_uncertified_polygons_are_left_to_geos():
    touching_hole = Polygon([(0, 0), (4, 0), (4, 4), (0, 4)], [[(0, 2), (1, 1), (1, 3)]])
    repeated = Polygon([(0, 0), (2, 0), (2, 0), (2, 2), (0, 2)])
    multi = shapely.MultiPolygon([Polygon(_SHAPES[0])])
    pack = pack_rings(np.array([touching_hole, repeated, multi, Polygon(_SHAPES[1])],
                               dtype=object))
    assert pack.certified.tolist() == [False, False, False, True]


def _sets(polys):
    geoms = np.array(polys, dtype=object)
    return ObstacleSet(geoms, [(k,) for k in range(len(polys))])


@st.composite
def _scene(draw):
    """Several polygons, overlapping or touching at times, in one set."""
    polys = []
    for _ in range(draw(st.integers(1, 5))):
        poly = draw(_polygon())
        dx, dy = draw(st.integers(-2, 6)), draw(st.integers(-2, 6))
        x0, y0, x1, y1 = poly.bounds
        step = 0.5 * max(x1 - x0, y1 - y0)
        polys.append(shapely.affinity.translate(poly, dx * step, dy * step))
    return polys


@settings(max_examples=40)
@given(_scene(), st.integers(0, 2**32 - 1))
def test_blocked_segments_are_identical_with_and_without_kernels(polys, seed):
    obs = _sets(polys)
    rng = np.random.default_rng(seed)
    union = shapely.union_all(polys)
    pts = np.vstack([_points(p, rng, 20) for p in polys] + [_points(union, rng, 20)])
    a, b = pts[:, 0], pts[:, 1]
    assert obs.ring_pack() is not None  # packed now (else on the set's second query)
    got = obs.blocked_segments(a, b)
    with kernels.use(False):
        want = obs.blocked_segments(a, b)
    np.testing.assert_array_equal(got, want)
    for i in range(0, len(a), 7):
        assert obs.is_free(a[i], b[i]) == (not want[i])


@pytest.mark.parametrize("count", [10, 200])
def test_the_grid_finds_every_blocking_polygon(count):
    rng = np.random.default_rng(count)
    centres = rng.uniform(0, 10 * np.sqrt(count), (count, 2))
    polys = [shapely.affinity.translate(shapely.buffer(Polygon(_SHAPES[k % 5]), 0.3), *c)
             for k, c in enumerate(centres)]
    obs = _sets(polys)
    pts = np.vstack([shapely.get_coordinates(p)[:-1] for p in polys[:30]])
    a = pts[rng.integers(0, len(pts), 300)]
    b = np.vstack([pts[rng.integers(0, len(pts), 150)],
                   rng.uniform(0, 10 * np.sqrt(count), (150, 2))])
    blocked, unsure = obs.ring_pack().blocked(a, b)
    with kernels.use(False):
        want = obs.blocked_segments(a, b)
    assert unsure.mean() < 0.05
    np.testing.assert_array_equal(blocked, want & ~unsure)


def test_a_set_is_packed_once_it_has_been_asked_enough():
    obs = _sets([Polygon(_SHAPES[0]), shapely.affinity.translate(Polygon(_SHAPES[1]), 5, 0)])
    a, b = np.array([[-1.0, 0.5], [0.5, 0.5]]), np.array([[9.0, 0.5], [0.5, 3.0]])
    with kernels.use(False):
        want = obs.blocked_segments(a, b)
    asked = 0
    while obs.rings is None:  # GEOS answers until 8 + N / 8 segments were asked about
        np.testing.assert_array_equal(obs.blocked_segments(a, b), want)
        asked += len(a)
        assert asked < 20
    assert asked >= 8 + len(obs) / 8
    np.testing.assert_array_equal(obs.blocked_segments(a, b), want)  # now the kernel's
    assert obs.ring_pack() is obs.rings
