"""The path checker's compiled steps: the legs in one call, and which obstacles can be nearest.

:func:`path_verdict` checks the waypoints, the ends and every leg in one call, with the
certified segment test (:func:`igpath.kernels.segments.segment_verdict`); where it cannot
decide a leg, the checker asks GEOS. It uses the obstacles only, never a planner's state.

The checker reports the path's clearance as GEOS measures it (the smallest
``shapely.distance`` from the path to an obstacle). Asking GEOS for every obstacle, or its
tree's nearest-neighbour search, costs more than the rest of the check. This kernel computes
every obstacle's distance to the path in float64, with a bound on its error, and returns the
obstacles that can be nearest within that bound; GEOS then measures only those, so the
clearance reported is exactly the one GEOS gives.

numba's cache keys on this file only: touch it after changing ``segments.py`` or
``detours.py`` (and touch ``nearest.py``, ``rings.py`` and ``onecall.py``, which import kernels
from here, after changing this one).
"""

from __future__ import annotations

import math

import numpy as np

from .compile import kernel, leaf_kernel
from .detours import polyline_length
from .segments import BLOCKED, UNSURE, orient_sign, segment_verdict

__all__ = ["nearest_candidates", "candidate_tolerance", "shares_vertex", "path_verdict",
           "geos_clearance", "geos_polygon_distance", "finish_path", "finish_path_two",
           "path_verdict_vertex", "PATH_OK", "PATH_NOT_FINITE", "PATH_BAD_START",
           "PATH_BAD_GOAL", "PATH_LEG_BLOCKED", "PATH_UNSURE"]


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


@leaf_kernel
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


@leaf_kernel
def _crosses(ax, ay, bx, by, cx, cy, dx, dy):  # pragma: no cover - compiled
    # Approximate proper-or-touching crossing; a wrong answer near a touch changes the
    # distance by about the rounding only (both are ~0 there), which the tolerance covers.
    # The boxes must meet too: collinear segments (or zero-length ones, or nearly so far from
    # the origin) give all four orientations 0 (or rounding noise) however far apart they lie.
    if (max(min(ax, bx), min(cx, dx)) > min(max(ax, bx), max(cx, dx))
            or max(min(ay, by), min(cy, dy)) > min(max(ay, by), max(cy, dy))):
        return False
    d1 = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    d2 = (bx - ax) * (dy - ay) - (by - ay) * (dx - ax)
    d3 = (dx - cx) * (ay - cy) - (dy - cy) * (ax - cx)
    d4 = (dx - cx) * (by - cy) - (dy - cy) * (bx - cx)
    return d1 * d2 <= 0.0 and d3 * d4 <= 0.0


@leaf_kernel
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


@leaf_kernel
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



@leaf_kernel
def shares_vertex(path, xs, ys, offsets, boxes, grid, cell_start, cell_items
                  ):  # pragma: no cover - compiled
    """Return True if a waypoint of ``path`` is exactly a vertex of some polygon.

    GEOS's distance between geometries that share a point is exactly 0 (a point-to-point
    distance of equal coordinates), so the checker needs no GEOS call then. The polygons
    are looked up in the waypoint's cell of the box index (all of them without one).
    """
    cell = grid[2]
    n = len(offsets) - 1
    for i in range(len(path)):
        px, py = path[i, 0], path[i, 1]
        lo, hi = 0, n
        if cell > 0.0:
            ci = int(math.floor((px - grid[0]) / cell))
            cj = int(math.floor((py - grid[1]) / cell))
            if ci < 0 or cj < 0 or ci >= int(grid[3]) or cj >= int(grid[4]):
                continue  # outside the index: in no polygon's box
            c = ci * int(grid[4]) + cj
            lo, hi = cell_start[c], cell_start[c + 1]
        for q in range(lo, hi):
            k = cell_items[q] if cell > 0.0 else q
            if px < boxes[k, 0] or px > boxes[k, 2] or py < boxes[k, 1] or py > boxes[k, 3]:
                continue
            for j in range(offsets[k], offsets[k + 1]):
                if xs[j] == px and ys[j] == py:
                    return True
    return False


# -- GEOS's distance, operation for operation ------------------------------------------------
# shapely.distance(line, polygon) is GEOS's DistanceOp: 0 when the line's first point is not
# in the polygon's exterior, else the least segmentToSegment distance over (path leg, ring
# edge) pairs, legs outer, edges inner, skipping pairs whose boxes are farther than the least
# so far. The kernels below make the same float64 operations in the same order (numba
# contracts no multiply-add), so they return the same double; the tests compare them with
# Shapely bit for bit. Where the first point's side of a ring is not certified, the caller
# asks GEOS.


@leaf_kernel
def _geos_point_point(px, py, ax, ay):  # pragma: no cover - compiled
    dx = px - ax
    dy = py - ay
    return math.sqrt(dx * dx + dy * dy)


@leaf_kernel
def _geos_point_segment(px, py, ax, ay, bx, by):  # pragma: no cover - compiled
    if ax == bx and ay == by:
        return _geos_point_point(px, py, ax, ay)
    len2 = (bx - ax) * (bx - ax) + (by - ay) * (by - ay)
    if len2 == 0.0:  # underflow (subnormal differences): GEOS divides by 0; the caller asks it
        return -1.0
    r = ((px - ax) * (bx - ax) + (py - ay) * (by - ay)) / len2
    if r <= 0.0:
        return _geos_point_point(px, py, ax, ay)
    if r >= 1.0:
        return _geos_point_point(px, py, bx, by)
    s = ((ay - py) * (bx - ax) - (ax - px) * (by - ay)) / len2
    return abs(s) * math.sqrt(len2)


@leaf_kernel
def _geos_segment_segment(ax, ay, bx, by, cx, cy, dx, dy):  # pragma: no cover - compiled
    if ax == bx and ay == by:
        return _geos_point_segment(ax, ay, cx, cy, dx, dy)
    if cx == dx and cy == dy:
        return _geos_point_segment(dx, dy, ax, ay, bx, by)
    apart = (min(ax, bx) > max(cx, dx) or max(ax, bx) < min(cx, dx)
             or min(ay, by) > max(cy, dy) or max(ay, by) < min(cy, dy))
    if not apart:
        denom = (bx - ax) * (dy - cy) - (by - ay) * (dx - cx)
        if denom == 0.0:
            apart = True
        else:
            r = ((ay - cy) * (dx - cx) - (ax - cx) * (dy - cy)) / denom
            s = ((ay - cy) * (bx - ax) - (ax - cx) * (by - ay)) / denom
            apart = r < 0.0 or r > 1.0 or s < 0.0 or s > 1.0
    if not apart:
        return 0.0
    # (A -1.0, "ask GEOS", is less than any distance: it reaches the caller.)
    return min(_geos_point_segment(ax, ay, cx, cy, dx, dy),
               min(_geos_point_segment(bx, by, cx, cy, dx, dy),
                   min(_geos_point_segment(cx, cy, ax, ay, bx, by),
                       _geos_point_segment(dx, dy, ax, ay, bx, by))))


@leaf_kernel
def _geos_box_gap2(minx, miny, maxx, maxy, ominx, ominy, omaxx, omaxy
                   ):  # pragma: no cover - compiled
    # GEOS's Envelope::distanceSquared, in its order of operations.
    gx = max(0.0, max(maxx, omaxx) - min(minx, ominx) - (maxx - minx) - (omaxx - ominx))
    gy = max(0.0, max(maxy, omaxy) - min(miny, ominy) - (maxy - miny) - (omaxy - ominy))
    return gx * gx + gy * gy


@leaf_kernel
def _surely_exterior(px, py, xs, ys, lo, hi):  # pragma: no cover - compiled
    # Certainly right of some edge of a certified convex counter-clockwise ring: outside.
    for k in range(lo, hi):
        k1 = k + 1 if k + 1 < hi else lo
        if orient_sign(xs[k], ys[k], xs[k1], ys[k1], px, py) == -1:
            return True
    return False


@leaf_kernel
def geos_polygon_distance(path, xs, ys, lo, hi, box):  # pragma: no cover - compiled
    """Return ``shapely.distance(LineString(path), polygon)`` for the ring xs/ys[lo:hi].

    The polygon is the one Shapely builds from that ring (closed by its first vertex),
    ``box`` its bounding box. The caller has certified the path's first point outside it.
    -1.0 where GEOS would divide by an underflowed zero (the caller asks GEOS).
    """
    least = np.inf
    for i in range(len(path) - 1):
        least = leg_ring_least(path[i, 0], path[i, 1], path[i + 1, 0], path[i + 1, 1],
                               box[0], box[1], box[2], box[3], xs, ys, lo, hi, least)
        if least <= 0.0:
            return least
    return least


@leaf_kernel
def leg_ring_least(ax, ay, bx, by, rminx, rminy, rmaxx, rmaxy, xs, ys, lo, hi, least
                   ):  # pragma: no cover - compiled
    """Return ``least`` lowered to GEOS's distance from leg a–b to the ring xs/ys[lo:hi].

    GEOS's steps for one leg against one ring (its envelope rmin/rmax): the pair is skipped
    when the envelopes are farther apart than the running ``least``, then every ring edge
    whose envelope is near enough, in ring order; at 0 it stops (the caller stops too).
    """
    sminx, smaxx, sminy, smaxy = min(ax, bx), max(ax, bx), min(ay, by), max(ay, by)
    if _geos_box_gap2(sminx, sminy, smaxx, smaxy, rminx, rminy, rmaxx, rmaxy
                      ) > least * least:
        return least
    for k in range(lo, hi):
        k1 = k + 1 if k + 1 < hi else lo
        cx, cy, dx, dy = xs[k], ys[k], xs[k1], ys[k1]
        if _geos_box_gap2(sminx, sminy, smaxx, smaxy, min(cx, dx), min(cy, dy),
                          max(cx, dx), max(cy, dy)) > least * least:
            continue
        d = _geos_segment_segment(ax, ay, bx, by, cx, cy, dx, dy)
        if d < least:
            least = d
        if least <= 0.0:
            return least
    return least


@leaf_kernel
def _tolerance(path, boxes):  # pragma: no cover - compiled
    # candidate_tolerance's value, by loops (ravel copies a sliced path: no allocation here).
    scale = 0.0
    for i in range(len(path)):
        scale = max(scale, abs(path[i, 0]), abs(path[i, 1]))
    big = 0.0
    for k in range(len(boxes)):
        for j in range(4):
            big = max(big, abs(boxes[k, j]))
    return 1e-9 * (scale + big + 1.0)


@leaf_kernel
def _path_box_gap(path, box):  # pragma: no cover - compiled
    gap = np.inf
    for i in range(len(path) - 1):
        gap = min(gap, _box_gap(path[i, 0], path[i, 1], path[i + 1, 0], path[i + 1, 1], box))
    return gap


@leaf_kernel
def geos_clearance(path, xs, ys, offsets, boxes, certified):  # pragma: no cover - compiled
    """Return GEOS's distance from the polyline ``path`` to the nearest packed polygon.

    The least of :func:`geos_polygon_distance` over the polygons, what asking GEOS about
    each of them gives: the polygon with the nearest box first, then every other whose box
    is nearer than the least so far (with :func:`candidate_tolerance`'s allowance twice: a
    farther one cannot be nearer by GEOS's arithmetic). -1.0 when the path's first point is
    not certified outside one of those (GEOS then says 0 or not: the caller asks it).
    """
    tol = _tolerance(path, boxes)
    n = len(offsets) - 1
    first = -1
    first_gap = np.inf
    for k in range(n):
        gap = _path_box_gap(path, boxes[k])
        if gap < first_gap or first < 0:
            first, first_gap = k, gap
    least = np.inf
    px, py = path[0, 0], path[0, 1]
    for step in range(n + 1):
        k = first if step == 0 else step - 1
        if k < 0 or (step > 0 and (k == first
                                   or _path_box_gap(path, boxes[k]) > least + 2.0 * tol)):
            continue
        lo, hi = offsets[k], offsets[k + 1]
        if not (certified[k] and _surely_exterior(px, py, xs, ys, lo, hi)):
            return -1.0
        d = geos_polygon_distance(path, xs, ys, lo, hi, boxes[k])
        if d < 0.0:
            return -1.0
        least = min(least, d)
    return least


# path_verdict's answers (the leg it names is returned with it).
PATH_OK = 0
PATH_NOT_FINITE = 1
PATH_BAD_START = 2
PATH_BAD_GOAL = 3
PATH_LEG_BLOCKED = 4
#: Some leg is too close to call for the certified kernel: GEOS must check the legs.
PATH_UNSURE = 5


@leaf_kernel
def path_ends(path, start, goal):  # pragma: no cover - compiled
    """Return ``(code, moving)``: the waypoints' and ends' checks of a path verdict.

    ``PATH_NOT_FINITE``, ``PATH_BAD_START``, ``PATH_BAD_GOAL`` in that order, else
    ``PATH_OK``; ``moving``: whether the path leaves its first point.
    """
    n = len(path)
    moving = False
    for i in range(n):
        if not (math.isfinite(path[i, 0]) and math.isfinite(path[i, 1])):
            return PATH_NOT_FINITE, False
        if path[i, 0] != path[0, 0] or path[i, 1] != path[0, 1]:
            moving = True
    if path[0, 0] != start[0] or path[0, 1] != start[1]:
        return PATH_BAD_START, moving
    if path[n - 1, 0] != goal[0] or path[n - 1, 1] != goal[1]:
        return PATH_BAD_GOAL, moving
    return PATH_OK, moving


@leaf_kernel
def path_verdict(path, start, goal, xs, ys, offsets, boxes, certified, grid, cell_start,
                 cell_items):  # pragma: no cover - compiled
    """Check a polyline's waypoints, its ends and every leg against the packed polygons.

    Returns ``(code, leg, moving)``: the first failure in the order the checker reports
    them (non-finite waypoints, the start, the goal, then the first blocked leg), and
    whether the path leaves its first point. ``PATH_UNSURE`` when no leg is certainly
    blocked but one is too close to call.
    """
    code, moving = path_ends(path, start, goal)
    if code != PATH_OK:
        return code, -1, moving
    unsure = False
    for i in range(len(path) - 1):
        verdict = segment_verdict(path[i, 0], path[i, 1], path[i + 1, 0], path[i + 1, 1],
                                  xs, ys, offsets, boxes, certified, grid, cell_start,
                                  cell_items)
        if verdict == BLOCKED:  # after an unsure leg GEOS must say which leg enters first
            return (PATH_UNSURE if unsure else PATH_LEG_BLOCKED), (-1 if unsure else i), moving
        if verdict == UNSURE:
            unsure = True
    return (PATH_UNSURE if unsure else PATH_OK), -1, moving


@leaf_kernel
def path_verdict_vertex(path, start, goal, xs, ys, offsets, boxes, certified, grid,
                        cell_start, cell_items):  # pragma: no cover - compiled
    """:func:`path_verdict` and, for a moving path found free, :func:`shares_vertex`.

    For a checker whose clearance is measured to the same polygons the legs are checked
    against (clearance 0, or the paper's mode): one call instead of two. Returns
    ``(code, leg, moving, shares)``; ``shares`` is False unless the code is ``PATH_OK``.
    """
    code, leg, moving = path_verdict(path, start, goal, xs, ys, offsets, boxes, certified,
                                     grid, cell_start, cell_items)
    shares = False
    if code == PATH_OK and moving:
        shares = shares_vertex(path, xs, ys, offsets, boxes, grid, cell_start, cell_items)
    return code, leg, moving, shares


@kernel
def finish_path(path, sx, sy, gx, gy, fx, fy, lx, ly, ox, oy, measure, xs, ys, offsets, boxes,
                certified, grid, cell_start, cell_items):  # pragma: no cover - compiled
    """:func:`finish_path_two` with one pack for both (clearance 0, or the paper's mode)."""
    return finish_path_two(path, sx, sy, gx, gy, fx, fy, lx, ly, ox, oy, measure, xs, ys,
                           offsets, boxes, certified, grid, cell_start, cell_items, xs, ys,
                           offsets, boxes, certified, grid, cell_start, cell_items)


@kernel
def finish_path_two(path, sx, sy, gx, gy, fx, fy, lx, ly, ox, oy, measure, xs, ys, offsets,
                    boxes, certified, grid, cell_start, cell_items, rxs, rys, roffsets, rboxes,
                    rcertified, rgrid, rcell_start, rcell_items):  # pragma: no cover
    """Clean, check, measure and place a planned path: the front's steps, in one call.

    ``path``: a planner's waypoints (local frame), from ``(sx, sy)`` to ``(gx, gy)``; the
    first pack is what no leg may enter, the second (``r…``) what the clearance is measured
    to. In order:

    1. waypoints equal to the one before dropped, both end points kept (what
       :func:`igpath.planning.simplify.drop_repeated` returns);
    2. :func:`path_verdict` of that path;
    3. when it is ``PATH_OK`` and moving, the clearance: 0 if a waypoint is a vertex of the
       second pack (:func:`shares_vertex`), else with ``measure`` :func:`geos_clearance`
       (-1.0 when it cannot tell, and without ``measure``: the caller asks GEOS);
    4. the path in world coordinates, its ends set to ``(fx, fy)``, ``(lx, ly)``, and its
       length (:func:`igpath.kernels.detours.world_path`'s).

    Returns ``(code, leg, moving, clearance, kept, world, length)``; the clearance is nan,
    the world path empty and the length 0 unless the code is ``PATH_OK``.
    """
    n = len(path)
    kept = np.empty((n, 2))
    m = 0
    for i in range(n):
        if i == 0 or i == n - 1 or path[i, 0] != path[i - 1, 0] or path[i, 1] != path[i - 1, 1]:
            kept[m, 0], kept[m, 1] = path[i, 0], path[i, 1]
            m += 1
    kept = kept[:m]
    code, leg, moving = path_verdict(kept, (sx, sy), (gx, gy), xs, ys, offsets, boxes,
                                     certified, grid, cell_start, cell_items)
    if code != PATH_OK:
        return code, leg, moving, np.nan, kept, kept[:0], 0.0
    clearance = -1.0
    if moving:
        if shares_vertex(kept, rxs, rys, roffsets, rboxes, rgrid, rcell_start, rcell_items):
            clearance = 0.0
        elif measure:
            clearance = geos_clearance(kept, rxs, rys, roffsets, rboxes, rcertified)
    world = np.empty_like(kept)
    for i in range(m):
        world[i, 0] = kept[i, 0] + ox
        world[i, 1] = kept[i, 1] + oy
    world[0, 0], world[0, 1] = fx, fy
    world[m - 1, 0], world[m - 1, 1] = lx, ly
    return code, leg, moving, clearance, kept, world, polyline_length(kept)
