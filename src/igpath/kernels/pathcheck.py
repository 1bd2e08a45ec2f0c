"""The path checker's clearance step: which obstacles can be nearest to a path.

The checker reports the path's clearance as GEOS measures it (the smallest
``shapely.distance`` from the path to an obstacle). Asking GEOS for every obstacle, or its
tree's nearest-neighbour search, costs more than the rest of the check. This kernel computes
every obstacle's distance to the path in float64, with a bound on its error, and returns the
obstacles that can be nearest within that bound; GEOS then measures only those, so the
clearance reported is exactly the one GEOS gives.
"""

from __future__ import annotations

import math

import numpy as np

from .compile import kernel

__all__ = ["nearest_candidates", "candidate_tolerance"]


@kernel
def candidate_tolerance(path, boxes):  # pragma: no cover - compiled
    """Return the error allowance of :func:`nearest_candidates`'s distances (absolute).

    Distances between float64 points of magnitude ``s`` are computed to within a few ulps of
    ``s``; the allowance is ``1e-9 s``, millions of ulps, so a polygon that GEOS finds
    nearest is never left out.
    """
    scale = 0.0
    for v in path.ravel():
        scale = max(scale, abs(v))
    big = 0.0
    for v in boxes.ravel():
        big = max(big, abs(v))
    return 1e-9 * (scale + big + 1.0)


@kernel
def _point_segment(px, py, ax, ay, bx, by):  # pragma: no cover - compiled
    dx = bx - ax
    dy = by - ay
    wx = px - ax
    wy = py - ay
    dd = dx * dx + dy * dy
    t = 0.0
    if dd > 0.0:
        t = min(1.0, max(0.0, (wx * dx + wy * dy) / dd))
    return math.hypot(wx - t * dx, wy - t * dy)


@kernel
def _crosses(ax, ay, bx, by, cx, cy, dx, dy):  # pragma: no cover - compiled
    # Approximate proper-or-touching crossing; a wrong answer near a touch changes the
    # distance by about the rounding only (both are ~0 there), which the tolerance covers.
    d1 = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    d2 = (bx - ax) * (dy - ay) - (by - ay) * (dx - ax)
    d3 = (dx - cx) * (ay - cy) - (dy - cy) * (ax - cx)
    d4 = (dx - cx) * (by - cy) - (dy - cy) * (bx - cx)
    return d1 * d2 <= 0.0 and d3 * d4 <= 0.0


@kernel
def _segment_polygon(ax, ay, bx, by, xs, ys, lo, hi):  # pragma: no cover - compiled
    best = np.inf
    for k in range(lo, hi):
        k1 = k + 1 if k + 1 < hi else lo
        cx, cy, dx, dy = xs[k], ys[k], xs[k1], ys[k1]
        if _crosses(ax, ay, bx, by, cx, cy, dx, dy):
            return 0.0
        best = min(best, _point_segment(ax, ay, cx, cy, dx, dy),
                   _point_segment(bx, by, cx, cy, dx, dy),
                   _point_segment(cx, cy, ax, ay, bx, by),
                   _point_segment(dx, dy, ax, ay, bx, by))
    return best


@kernel
def _box_gap(ax, ay, bx, by, box):  # pragma: no cover - compiled
    gx = max(0.0, max(box[0] - max(ax, bx), min(ax, bx) - box[2]))
    gy = max(0.0, max(box[1] - max(ay, by), min(ay, by) - box[3]))
    return math.hypot(gx, gy)


@kernel
def nearest_candidates(path, xs, ys, offsets, boxes):  # pragma: no cover - compiled
    """Return the polygons whose distance to the polyline ``path`` may be the least.

    Those within ``2 tol`` (:func:`candidate_tolerance`) of the least computed one. A leg
    lying inside a polygon is not looked for (the checker has shown that no leg enters
    one); a leg touching or crossing an edge gives distance 0.
    """
    tol = candidate_tolerance(path, boxes)
    n = len(offsets) - 1
    dist = np.full(n, np.inf)
    best = np.inf
    for i in range(len(path) - 1):
        ax, ay, bx, by = path[i, 0], path[i, 1], path[i + 1, 0], path[i + 1, 1]
        for k in range(n):
            # A box farther than the best so far (with the margin) cannot hold the nearest.
            if _box_gap(ax, ay, bx, by, boxes[k]) > min(best, dist[k]) + 2.0 * tol:
                continue
            d = _segment_polygon(ax, ay, bx, by, xs, ys, offsets[k], offsets[k + 1])
            if d < dist[k]:
                dist[k] = d
                best = min(best, d)
    return np.flatnonzero(dist <= best + 2.0 * tol)
