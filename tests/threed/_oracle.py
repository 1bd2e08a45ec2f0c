"""A brute-force layered model for the 3-D tests: all node pairs, plain Shapely, Dijkstra.

Independent of igpath's planner: only the 2-D grown covers of each level come from
``igpath.Environment`` (the 2-D model, tested on its own), everything else — levels,
blocking, visibility, vertical legs, the search — is written here from the issue's text.
``exact=True`` is the polygon model: each footprint as it is (concave, holes free), the
level's grown obstacles the 2-D polygon model's, the nodes their convex vertices.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import shapely

import igpath

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "planning"))
from _dijkstra import dijkstra  # noqa: E402

#: The rounding slack on α the library allows (its CLEARANCE_TOLERANCE).
SLACK = 1e-7


def footprint_hull(footprint, exact=False) -> shapely.Geometry:
    geom = footprint if isinstance(footprint, shapely.Geometry) else shapely.Polygon(footprint)
    return geom if exact else geom.convex_hull


def oracle_levels(prisms, band, beta, zs, zg):
    values = {zs, zg}
    for p in prisms:
        for v in (p.bottom - beta, p.top + beta):
            if math.isfinite(v) and band[0] <= v <= band[1]:
                values.add(v)
    return sorted(values)


def blocks(p, h, beta):
    return p.bottom - beta < h < p.top + beta


def vertical_clear(xy, z1, z2, prisms, alpha, beta, exact=False):
    lo, hi = min(z1, z2), max(z1, z2)
    point = shapely.Point(xy)
    for p in prisms:
        if p.bottom - beta < hi and p.top + beta > lo:
            hull = footprint_hull(p.footprint, exact)
            if alpha > 0 and hull.distance(point) < alpha * (1 - SLACK):
                return False
            if alpha == 0 and hull.contains_properly(point):
                return False
    return True


def tangent(a, v, prev, nxt, tol=1e-9):
    """True if the line through ``a`` and vertex ``v`` does not cut into v's corner."""
    d = v - a
    reach = max(float(np.hypot(*(prev - v))), float(np.hypot(*(nxt - v))))
    scale = tol * float(np.hypot(*d)) * reach
    s1 = d[0] * (prev - v)[1] - d[1] * (prev - v)[0]
    s2 = d[0] * (nxt - v)[1] - d[1] * (nxt - v)[0]
    return not ((s1 > scale and s2 < -scale) or (s1 < -scale and s2 > scale))


def layered_oracle(start, goal, prisms, band, alpha, beta, climb_cost=1.0, descent_cost=1.0,
                   exact=False):
    """Return the cheapest cost in the layered model (inf if no route)."""
    nodes, adjacency, source, target = oracle_graph(start, goal, prisms, band, alpha, beta,
                                                    climb_cost, descent_cost, exact)
    return dijkstra(len(nodes), lambda u: adjacency[u], source, target)


def oracle_graph(start, goal, prisms, band, alpha, beta, climb_cost=1.0, descent_cost=1.0,
                 exact=False):
    """Return the layered model's graph: nodes (level, xy, kind, ring), adjacency, ends."""
    start, goal = np.asarray(start, float), np.asarray(goal, float)
    levels = oracle_levels(prisms, band, beta, start[2], goal[2])
    nodes: list[tuple[int, np.ndarray, str, tuple | None]] = []
    covers_of = []
    for li, z in enumerate(levels):
        covers_of.append(_level_nodes(li, z, start, goal, prisms, alpha, beta, nodes, exact))
    adjacency: list[list[tuple[int, float]]] = [[] for _ in nodes]
    by_level: dict[int, list[int]] = {}
    for k, (li, _, _, _) in enumerate(nodes):
        by_level.setdefault(li, []).append(k)
    for li, members in by_level.items():
        _horizontal_edges(members, nodes, covers_of[li], adjacency)
    for li in range(len(levels) - 1):
        _vertical_edges(levels[li], levels[li + 1], by_level.get(li, []),
                        by_level.get(li + 1, []), nodes, prisms, alpha, beta,
                        (climb_cost, descent_cost), adjacency, exact)
    ls, lg = levels.index(start[2]), levels.index(goal[2])
    source = next(k for k, (li, _, kind, _) in enumerate(nodes) if li == ls and kind == "S")
    target = next(k for k, (li, _, kind, _) in enumerate(nodes) if li == lg and kind == "G")
    return nodes, adjacency, source, target


def _level_nodes(li, z, start, goal, prisms, alpha, beta, nodes, exact=False):
    """Append level ``li``'s nodes (free ends, cover vertices); return its covers."""
    blocking = [p for p in prisms if blocks(p, z, beta)]
    env = igpath.Environment([p.footprint for p in blocking], clearance=alpha)
    if exact:  # the grown polygon model, in world coordinates
        polygons = env.planning_obstacles(igpath.ObstacleModel.POLYGON).geoms
        covers = [shapely.transform(g, lambda xy: xy + env.origin) for g in polygons]
        rings = [ring for c in covers for ring in _convex_corners(c)]
    else:
        covers = [shapely.Polygon(c) for c in env.covers]
        rings = [[(v, ring[j - 1], ring[(j + 1) % len(ring)]) for j, v in enumerate(ring)]
                 for ring in (np.asarray(c, float) for c in env.covers)]
    for xy, kind in ((start[:2], "S"), (goal[:2], "G")):
        if not any(c.contains_properly(shapely.Point(xy)) for c in covers):
            nodes.append((li, xy, kind, None))
    for ring in rings:
        for v, prev, nxt in ring:
            nodes.append((li, v, "V", (prev, nxt)))
    return covers


def _convex_corners(polygon):
    """Per ring, the vertices where free space turns around the obstacle (convex corners)."""
    out = []
    oriented = shapely.orient_polygons(polygon)  # exterior CCW, holes CW: obstacle on the left
    for ring in [oriented.exterior, *oriented.interiors]:
        pts = np.asarray(ring.coords, float)[:-1]
        corners = []
        for j, v in enumerate(pts):
            prev, nxt = pts[j - 1], pts[(j + 1) % len(pts)]
            turn = (v - prev)[0] * (nxt - v)[1] - (v - prev)[1] * (nxt - v)[0]
            if turn >= 0:
                corners.append((v, prev, nxt))
        out.append(corners)
    return out


def _horizontal_edges(members, nodes, covers, adjacency):
    """All pairs of one level: the reduced visibility graph (tangent at cover vertices)."""
    for x in range(len(members)):
        for y in range(x + 1, len(members)):
            (_, a, _, ra), (_, b, _, rb) = nodes[members[x]], nodes[members[y]]
            if ra is not None and not tangent(b, a, *ra):
                continue
            if rb is not None and not tangent(a, b, *rb):
                continue
            if not np.array_equal(a, b):
                seg = shapely.LineString([a, b])
                if any(seg.relate_pattern(c, "T********") for c in covers):
                    continue
            w = float(np.hypot(*(b - a)))
            adjacency[members[x]].append((members[y], w))
            adjacency[members[y]].append((members[x], w))


def _vertical_edges(z1, z2, lower, upper, nodes, prisms, alpha, beta, costs, adjacency,
                    exact=False):
    """The same (x, y) and kind on adjacent levels, where the vertical leg is clear."""
    for u in lower:
        for v in upper:
            (_, a, ka, _), (_, b, kb, _) = nodes[u], nodes[v]
            if ka != kb or not np.allclose(a, b, rtol=1e-9, atol=1e-9):
                continue
            if vertical_clear(a, z1, z2, prisms, alpha, beta, exact):
                adjacency[u].append((v, costs[0] * (z2 - z1)))
                adjacency[v].append((u, costs[1] * (z2 - z1)))


def assert_valid_3d(res, start, goal, prisms, band, alpha, beta, exact=False):
    """Check a SUCCESS 3-D result with Shapely alone: ends, band, legs, prisms, totals."""
    path = res.path
    assert path.ndim == 2 and path.shape[1] == 3 and len(path) >= 2
    assert np.array_equal(path[0], np.asarray(start, float))
    assert np.array_equal(path[-1], np.asarray(goal, float))
    assert np.all((path[:, 2] >= band[0]) & (path[:, 2] <= band[1]))
    climb = descent = horizontal = 0.0
    for a, b in zip(path[:-1], path[1:], strict=True):
        if a[2] == b[2]:
            horizontal += float(np.hypot(*(b[:2] - a[:2])))
            if np.array_equal(a, b):
                continue
            seg = shapely.LineString([a[:2], b[:2]])
            for k, p in enumerate(prisms):
                if not blocks(p, a[2], beta):
                    continue
                hull = footprint_hull(p.footprint, exact)
                assert not hull.buffer(-1e-9 * 100).intersects(seg), f"leg enters prism {k}"
                if alpha > 0:
                    assert hull.distance(seg) >= alpha * (1 - SLACK), f"too close to prism {k}"
        else:
            assert np.array_equal(a[:2], b[:2]), "a leg is neither horizontal nor vertical"
            assert vertical_clear(a[:2], a[2], b[2], prisms, alpha, beta, exact)
            climb += max(0.0, b[2] - a[2])
            descent += max(0.0, a[2] - b[2])
    assert math.isclose(res.climb, climb, rel_tol=1e-12, abs_tol=1e-12)
    assert math.isclose(res.descent, descent, rel_tol=1e-12, abs_tol=1e-12)
    assert math.isclose(res.length, horizontal + climb + descent, rel_tol=1e-12)
