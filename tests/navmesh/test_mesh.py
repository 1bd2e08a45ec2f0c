"""The navigation mesh: free triangles tile exactly the free space, adjacency is consistent."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from igpath.navmesh.mesh import build_navmesh, constraints, free_box, obstacle_rings

BOX = (0.0, 0.0, 20.0, 20.0)


def free_area(mesh):
    p = mesh.vertices[mesh.triangles[mesh.free]]
    a = (p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) - (
        p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0])
    return 0.5 * a


@st.composite
def disjoint_polygons(draw):
    """Random boxes and triangles, unioned (the planners' obstacles never overlap)."""
    n = draw(st.integers(0, 6))
    polys = []
    for _ in range(n):
        x, y = draw(st.floats(1, 15)), draw(st.floats(1, 15))
        w, h = draw(st.floats(0.2, 4)), draw(st.floats(0.2, 4))
        polys.append(shapely.box(x, y, x + w, y + h) if draw(st.booleans())
                     else shapely.Polygon([(x, y), (x + w, y), (x, y + h)]))
    if draw(st.booleans()) and n:
        polys[0] = polys[0].difference(polys[0].centroid.buffer(0.05, quad_segs=1))
    union = shapely.union_all(polys) if polys else shapely.Polygon()
    parts = shapely.get_parts(union)
    return parts[shapely.get_type_id(parts) == 3]


@settings(deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(disjoint_polygons())
def test_free_triangles_tile_the_free_space(geoms):
    mesh = build_navmesh(geoms, BOX)
    areas = free_area(mesh)
    assert (areas > 0).all()  # counter-clockwise, none degenerate
    expected = shapely.box(*BOX).area - (shapely.area(geoms).sum() if len(geoms) else 0.0)
    assert areas.sum() == pytest.approx(expected, rel=1e-9)
    # Adjacency is symmetric and names the shared edge, reversed.
    t, k = np.nonzero(mesh.adjacent >= 0)
    n, j = mesh.adjacent[t, k], mesh.adjacent_edge[t, k]
    assert np.array_equal(mesh.adjacent[n, j], t)
    assert np.array_equal(mesh.triangles[n, j], mesh.triangles[t, (k + 1) % 3])
    assert np.array_equal(mesh.triangles[n, (j + 1) % 3], mesh.triangles[t, k])
    # A free triangle's edge without a free neighbour lies on an obstacle or on the box.
    boundary = shapely.union_all([shapely.box(*BOX).exterior,
                                  *[shapely.boundary(g) for g in geoms]])
    tb, kb = np.nonzero((mesh.adjacent < 0) & mesh.free[:, None])
    a = mesh.vertices[mesh.triangles[tb, kb]]
    b = mesh.vertices[mesh.triangles[tb, (kb + 1) % 3]]
    mids = shapely.points((a + b) / 2)
    assert shapely.dwithin(mids, boundary, 1e-9).all()


def test_corners_are_the_convex_obstacle_vertices():
    notch = shapely.Polygon([(2, 2), (8, 2), (8, 8), (6, 8), (6, 4), (4, 4), (4, 8), (2, 8)])
    mesh = build_navmesh(np.array([notch], dtype=object), BOX)
    corners = {tuple(p) for p in mesh.vertices[mesh.corner].tolist()}
    assert corners == {(2.0, 2.0), (8.0, 2.0), (8.0, 8.0), (6.0, 8.0), (4.0, 8.0), (2.0, 8.0)}


def test_a_hole_is_its_own_component_and_a_pinch_is_found():
    ring = shapely.box(2, 2, 10, 10).difference(shapely.box(4, 4, 8, 8))
    touching = np.array([shapely.box(12, 12, 14, 14), shapely.box(14, 14, 16, 16)], dtype=object)
    mesh = build_navmesh(np.array([ring, *touching], dtype=object), BOX)
    labels = set(mesh.component[mesh.free].tolist())
    assert len(labels) == 2  # outside, and inside the ring's hole
    (vertex,) = mesh.fans
    assert mesh.vertices[vertex].tolist() == [14.0, 14.0]
    assert len(mesh.fans[vertex]) == 2
    assert mesh.wedge[vertex].tolist() == [-1, -1]


def test_rings_drop_closing_and_repeated_points():
    square = shapely.Polygon([(0, 0), (1, 0), (1, 0), (1, 1), (0, 1)])
    coords, ring = obstacle_rings(np.array([square, shapely.Polygon()], dtype=object))
    assert coords.tolist() == [[0, 0], [1, 0], [1, 1], [0, 1]]
    assert ring.tolist() == [0, 0, 0, 0]


def test_free_box_holds_its_points_strictly():
    lo, hi = np.array([5e5, 4e6]), np.array([5e5 + 1, 4e6 + 1])
    xmin, ymin, xmax, ymax = free_box(lo, hi)
    assert xmin < lo[0] and ymin < lo[1] and xmax > hi[0] and ymax > hi[1]
    assert math.isfinite(xmax - xmin)


def _constraints_oracle(geoms, box):
    """The box's corners then every ring's points, deduplicated by ==, first kept; each
    ring's sides (closing one included) as sorted id pairs, distinct, in ring order."""
    xmin, ymin, xmax, ymax = box
    rings = [[(xmin, ymin), (xmax, ymin), (xmax, ymax), (xmin, ymax)]]
    for g in geoms:
        for r in [g.exterior, *g.interiors]:
            pts = [tuple(p) for p in np.asarray(r.coords)[:-1].tolist()]
            rings.append([p for i, p in enumerate(pts) if i == 0 or p != pts[i - 1]])
    ids: dict[tuple[float, float], int] = {}
    points, edges = [], []
    for ring in rings:
        for p in ring:
            if p not in ids:
                ids[p] = len(points)
                points.append(p)
    for ring in rings:
        for i, p in enumerate(ring):
            a, b = ids[p], ids[ring[(i + 1) % len(ring)]]
            if a != b and (min(a, b), max(a, b)) not in edges:
                edges.append((min(a, b), max(a, b)))
    return points, edges


@settings(deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(disjoint_polygons())
def test_constraints_are_the_rings_in_first_occurrence_order(geoms):
    points, edges = constraints(geoms, BOX)
    want_points, want_edges = _constraints_oracle(geoms, BOX)
    assert points.tolist() == [list(p) for p in want_points]
    assert edges.tolist() == [list(e) for e in want_edges]


def test_constraints_share_touching_points_and_a_negative_zero():
    box = (-10.0, -10.0, 20.0, 20.0)
    touching = np.array([shapely.box(-3, 2, 0.0, 5),  # touches the next one at (0, 5) ...
                         shapely.Polygon([(-0.0, 5), (3, 5), (3, 8), (-0.0, 8)]),  # ... as -0.0
                         shapely.Polygon([(2, 12), (12, 12), (12, 18), (2, 18)],
                                         [[(2, 12), (7, 14), (5, 16)]])], dtype=object)
    points, edges = constraints(touching, box)
    want_points, want_edges = _constraints_oracle(touching, box)
    assert points.tolist() == [list(p) for p in want_points]
    assert edges.tolist() == [list(e) for e in want_edges]
    assert len(points) == 4 + 4 + 3 + 4 + 2  # (0, 5) and (2, 12) each once
    (at,) = np.flatnonzero((points == [0.0, 5.0]).all(axis=1))
    assert not np.signbit(points[at, 0])  # the first one, (0.0, 5.0), is kept
