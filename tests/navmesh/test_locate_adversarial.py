"""Point location: a point on a mesh edge, found by the review of the strips (review8)."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from igpath.navmesh.locate import PointLocator
from igpath.navmesh.mesh import build_navmesh


@pytest.mark.xfail(strict=True, reason="open bug (locate.py): the walk cycles on a point "
                   "on an edge, the scan fallback finds nothing")
def test_a_point_on_an_edge_from_the_box_corner_is_located():
    # Found here, not caused by the strips (the mesh in one piece, one obstacle): the point
    # lies on the edge from the box's corner to the obstacle's corner (up to rounding); the
    # walk's orientation test gives "outside" across that edge from both of its triangles
    # (each computes it from a different end), so it cycles, and the scan's fallback uses
    # the same test and finds no triangle. Polyanya then fails with "the start lies in no
    # free triangle of the mesh" where visgraph finds the path.
    geoms = np.array([shapely.box(0.4375, 0, 1.4375, 1)], dtype=object)
    box = (-2.4185984375, -2.8560984375000005, 16.6551609375, 10.3669890625)
    mesh = build_navmesh(geoms, box)
    tris, _ = PointLocator(mesh).locate(np.array([-0.03437500000000002, -0.47187500000000004]))
    assert tris
