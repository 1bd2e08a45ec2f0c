"""Point location: interior points, points on edges and on vertices, points in obstacles."""

from __future__ import annotations

import numpy as np
import shapely
from hypothesis import given
from hypothesis import strategies as st

from igpath.navmesh.locate import PointLocator
from igpath.navmesh.mesh import build_navmesh

BOX = (0.0, 0.0, 20.0, 20.0)
OBSTACLES = np.array([shapely.box(2, 2, 6, 6), shapely.box(10, 3, 12, 15),
                      shapely.Polygon([(14, 14), (18, 14), (16, 18)])], dtype=object)
MESH = build_navmesh(OBSTACLES, BOX)
LOCATOR = PointLocator(MESH)


def holds(t: int, p: np.ndarray) -> bool:
    a, b, c = MESH.vertices[MESH.triangles[t]]
    return bool(shapely.Polygon([a, b, c]).buffer(1e-9).covers(shapely.Point(p)))


@given(st.floats(0.01, 19.99), st.floats(0.01, 19.99))
def test_every_free_point_is_located(x, y):
    p = np.array([x, y])
    tris, _ = LOCATOR.locate(p)
    inside = bool(shapely.contains_xy(shapely.union_all(OBSTACLES), x, y))
    if inside:
        assert tris == []
    else:
        assert tris and all(holds(t, p) for t in tris)
        assert all(MESH.free[t] for t in tris)


def test_a_point_on_an_edge_is_held_by_both_triangles():
    tris, vertex = LOCATOR.locate(np.array([4.0, 6.0]))  # on the top edge of the first box
    assert vertex == -1 and len(tris) >= 1
    assert all(holds(t, np.array([4.0, 6.0])) for t in tris)


def test_a_vertex_is_held_by_every_free_triangle_around_it():
    tris, vertex = LOCATOR.locate(np.array([6.0, 6.0]))
    assert vertex >= 0 and MESH.vertices[vertex].tolist() == [6.0, 6.0]
    around = [t for t in MESH.triangles_at(vertex).tolist() if MESH.free[t]]
    assert sorted(tris) == sorted(around) and len(around) >= 2
