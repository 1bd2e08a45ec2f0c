"""Which polygons can be nearest to a path, found through the box grid: the checker's clearance.

The checker reports the clearance GEOS measures (the least ``shapely.distance`` from the
path to an obstacle). :func:`igpath.kernels.pathcheck.nearest_candidates` looks at every
polygon's box; at 10,000 obstacles and more that costs milliseconds, and so does GEOS's tree.
:func:`grid_candidates` finds the same kind of candidate set through the box grid of
:mod:`igpath.kernels.segments`: an upper bound on the clearance from the polygons in the
path's own cells, then every polygon whose box lies within that bound (plus the allowance)
of a leg, walking each leg's cells grown by it. Each candidate's distance is computed in
float64 over all its rings, holes included; those within twice the allowance
(:func:`igpath.kernels.pathcheck.candidate_tolerance`'s) of the least are returned, so GEOS,
measuring only them, gives the value it gives over all obstacles.

As in :func:`~igpath.kernels.pathcheck.nearest_candidates`, a leg inside a polygon is not
looked for: the checker has shown that no leg enters one.

numba's cache keys on this file only: touch it after changing ``segments.py`` or
``pathcheck.py``.
"""

from __future__ import annotations

import numpy as np

from .compile import kernel, leaf_kernel
from .pathcheck import _box_gap, _crosses, _point_segment
from .segments import _cell_range, _piece_box, _pieces

__all__ = ["grid_candidates", "ring_leg_distance"]


@leaf_kernel
def ring_leg_distance(ax, ay, bx, by, xs, ys, ring_off, r0, r1):  # pragma: no cover
    """Return the float64 distance from the segment a–b to the rings r0:r1 (0 on a crossing)."""
    best = np.inf
    for r in range(r0, r1):
        lo, hi = ring_off[r], ring_off[r + 1]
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
def _path_scale(path):  # pragma: no cover - compiled
    scale = 0.0
    for i in range(len(path)):
        scale = max(scale, abs(path[i, 0]), abs(path[i, 1]))
    return scale


@leaf_kernel
def _visit_leg(i, path, reach, xs, ys, ring_off, poly_ring, boxes, grid, cell_start,
               cell_items, dist, best, tol):  # pragma: no cover - compiled
    """Measure leg i to the polygons whose boxes may lie within ``reach`` of it; return best.

    ``reach`` < 0: the polygons of the leg's own cells only (for a first bound).
    """
    ax, ay, bx, by = path[i, 0], path[i, 1], path[i + 1, 0], path[i + 1, 1]
    cell = grid[2]
    nx, ny = int(grid[3]), int(grid[4])
    pieces, pad = _pieces(ax, ay, bx, by, cell)
    grow = pad + max(reach, 0.0)
    for p in range(pieces):
        lox, hix, loy, hiy = _piece_box(p, pieces, ax, ay, bx, by, grow)
        i0, i1 = _cell_range(lox, hix, grid[0], cell, nx)
        j0, j1 = _cell_range(loy, hiy, grid[1], cell, ny)
        for ci in range(i0, i1 + 1):
            for cj in range(j0, j1 + 1):
                c = ci * ny + cj
                for q in range(cell_start[c], cell_start[c + 1]):
                    k = cell_items[q]
                    if _box_gap(ax, ay, bx, by, boxes[k]) > min(best, dist[k]) + 2.0 * tol:
                        continue  # farther than the best so far, with the margin
                    d = ring_leg_distance(ax, ay, bx, by, xs, ys, ring_off, poly_ring[k],
                                          poly_ring[k + 1])
                    if d < dist[k]:
                        dist[k] = d
                        best = min(best, d)
    return best


@leaf_kernel
def _bound_near_start(path, xs, ys, ring_off, poly_ring, boxes, grid, cell_start, cell_items,
                      dist, tol):  # pragma: no cover - compiled
    """An upper bound on the clearance when no polygon shares a cell with the path.

    Squares of cells around the first waypoint, doubling, until one holds a polygon; that
    polygon's distance to the whole path bounds the least.
    """
    cell = grid[2]
    nx, ny = int(grid[3]), int(grid[4])
    px, py = path[0, 0], path[0, 1]
    reach = cell
    best = np.inf
    while best == np.inf:
        i0, i1 = _cell_range(px - reach, px + reach, grid[0], cell, nx)
        j0, j1 = _cell_range(py - reach, py + reach, grid[1], cell, ny)
        for ci in range(i0, i1 + 1):
            for cj in range(j0, j1 + 1):
                c = ci * ny + cj
                for q in range(cell_start[c], cell_start[c + 1]):
                    k = cell_items[q]
                    for i in range(len(path) - 1):
                        d = ring_leg_distance(path[i, 0], path[i, 1], path[i + 1, 0],
                                              path[i + 1, 1], xs, ys, ring_off, poly_ring[k],
                                              poly_ring[k + 1])
                        if d < dist[k]:
                            dist[k] = d
                    best = min(best, dist[k])
        if i0 == 0 and j0 == 0 and i1 == nx - 1 and j1 == ny - 1:
            break  # the whole grid seen
        reach *= 2.0
    return best


@kernel
def grid_candidates(path, xs, ys, ring_off, poly_ring, boxes, grid, cell_start, cell_items,
                    scale):  # pragma: no cover - compiled
    """Return the polygons whose distance to the polyline ``path`` may be the least.

    Those within ``2 tol`` of the least computed distance, with ``tol = 1e-9 (s + scale + 1)``
    (``s`` the path's largest |coordinate|, ``scale`` the boxes'), the allowance of
    :func:`igpath.kernels.pathcheck.candidate_tolerance`. Without a grid every polygon is
    measured.
    """
    n = len(boxes)
    tol = 1e-9 * (_path_scale(path) + scale + 1.0)
    dist = np.full(n, np.inf)
    best = np.inf
    legs = len(path) - 1
    if grid[2] <= 0.0:
        for i in range(legs):
            ax, ay, bx, by = path[i, 0], path[i, 1], path[i + 1, 0], path[i + 1, 1]
            for k in range(n):
                if _box_gap(ax, ay, bx, by, boxes[k]) > min(best, dist[k]) + 2.0 * tol:
                    continue
                d = ring_leg_distance(ax, ay, bx, by, xs, ys, ring_off, poly_ring[k],
                                      poly_ring[k + 1])
                if d < dist[k]:
                    dist[k] = d
                    best = min(best, d)
        return np.flatnonzero(dist <= best + 2.0 * tol)
    for i in range(legs):  # a first bound: the polygons sharing a cell with the path
        best = _visit_leg(i, path, -1.0, xs, ys, ring_off, poly_ring, boxes, grid, cell_start,
                          cell_items, dist, best, tol)
    if best == np.inf:
        best = _bound_near_start(path, xs, ys, ring_off, poly_ring, boxes, grid, cell_start,
                                 cell_items, dist, tol)
    reach = best + 4.0 * tol  # every polygon that can be within 2 tol of the least
    for i in range(legs):
        best = _visit_leg(i, path, reach, xs, ys, ring_off, poly_ring, boxes, grid, cell_start,
                          cell_items, dist, best, tol)
    return np.flatnonzero(dist <= best + 2.0 * tol)
