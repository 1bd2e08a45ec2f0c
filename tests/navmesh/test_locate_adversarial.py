"""Point location: a point on a mesh edge, found by the review of the strips (review8)."""

from __future__ import annotations

import numpy as np
import shapely

from igpath.navmesh.locate import PointLocator
from igpath.navmesh.mesh import build_navmesh


def test_a_point_on_an_edge_from_the_box_corner_is_located():
    # Found by the review (the mesh in one piece, one obstacle): the point lies on the edge
    # from the box's corner to the obstacle's corner (up to rounding); the orientation test
    # gave "outside" across that edge from both of its triangles (each computes it from a
    # different end), so the walk bounced between them until its limit, and the scan's
    # fallback, with the same exact test, found no triangle: polyanya failed ("the start
    # lies in no free triangle") where visgraph found the path. The walk now never steps
    # straight back, and the scan has locate's on-edge tolerance.
    geoms = np.array([shapely.box(0.4375, 0, 1.4375, 1)], dtype=object)
    box = (-2.4185984375, -2.8560984375000005, 16.6551609375, 10.3669890625)
    mesh = build_navmesh(geoms, box)
    point = np.array([-0.03437500000000002, -0.47187500000000004])
    locator = PointLocator(mesh)
    tris, _ = locator.locate(point)
    assert tris and all(mesh.free[t] for t in tris)
    held = locator._scan(*point)  # the fallback alone finds a triangle too
    assert held >= 0
    corners = mesh.vertices[mesh.triangles[held]]
    assert shapely.Polygon(corners).distance(shapely.Point(point)) < 1e-12
