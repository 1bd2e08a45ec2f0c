"""Polyanya with near-duplicate obstacle vertices, found by the review of the strips (review8)."""

from __future__ import annotations

import pytest
import shapely

import igpath
from igpath.navmesh import strips

REL = 1e-9


@pytest.mark.parametrize("split_min", [0, 1 << 60])
def test_a_vertex_a_hair_off_a_corner_keeps_the_shortest_path(split_min, monkeypatch):
    # Found by the review, in both meshes: a square with extra points 1e-12 above its two
    # bottom corners (on its sides). Polyanya went over the top (17.07) where the shortest
    # path bends at (1, 0) below it (16.44, visgraph's): the search bends at (1, 1e-12),
    # the same point to its tolerances, and the exact check rejects that leg (it cuts the
    # corner). The planner now bends such a leg at the vertex a hair from its end.
    monkeypatch.setattr(strips, "SPLIT_MIN_POINTS", split_min)
    e = 1e-12
    obstacles = [shapely.Polygon([(1, e), (1, 0), (0, 0), (0, e), (0, 1), (1, 1)]),
                 shapely.box(11, 0, 12, 1)]
    env = igpath.Environment(obstacles, clearance=0.0, bounds=(-1, -1, 16, 6))
    res = env.plan((-0.5, -0.463), (15, 5), "polyanya", model="polygon", landmarks=0)
    vis = env.plan((-0.5, -0.463), (15, 5), "visgraph", model="polygon")
    assert res.length == pytest.approx(vis.length, rel=REL), res.path.tolist()
