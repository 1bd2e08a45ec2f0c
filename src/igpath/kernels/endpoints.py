"""A query's two end points checked in one compiled call: inside the bounds, certainly free.

:func:`igpath.endpoints.resolve_endpoints` asks this first. It answers only the usual case:
both points inside the bounds and certified outside every obstacle (and every grown cover),
by the same tests :func:`igpath.endpoints.resolve_endpoint` makes (the bounds' comparisons,
``point - origin``, and :func:`igpath.kernels.segments.segment_verdict` on the point). Any
other answer (a point outside the bounds, in an obstacle, in a margin, too close to call)
sends both points through ``resolve_endpoint``, which says why.

numba's cache keys on this file only: touch it after changing ``segments.py``.
"""

from __future__ import annotations

import numpy as np

from .compile import kernel, leaf_kernel
from .segments import FREE, segment_verdict

__all__ = ["free_pair", "free_pair_grown"]


@leaf_kernel
def _inside(x, y, has_bounds, xmin, ymin, xmax, ymax):  # pragma: no cover - compiled
    # The comparisons of resolve_endpoint (False for NaN, as there).
    return not has_bounds or (xmin <= x <= xmax and ymin <= y <= ymax)


@leaf_kernel
def _free(x, y, xs, ys, offsets, boxes, certified, grid, cell_start, cell_items
          ):  # pragma: no cover - compiled
    return segment_verdict(x, y, x, y, xs, ys, offsets, boxes, certified, grid, cell_start,
                           cell_items) == FREE


@kernel
def free_pair(sx, sy, gx, gy, ox, oy, has_bounds, xmin, ymin, xmax, ymax, xs, ys, offsets,
              boxes, certified, grid, cell_start, cell_items):  # pragma: no cover - compiled
    """Return the two points in the local frame, shape (2, 2), when both are certainly free.

    Free: inside the bounds (when ``has_bounds``) and outside every packed polygon. Shape
    (0, 2) when either is not certified so (the caller then checks each in full).
    """
    out = np.empty((2, 2))
    out[0, 0], out[0, 1] = sx - ox, sy - oy
    out[1, 0], out[1, 1] = gx - ox, gy - oy
    for i in range(2):
        x, y = (sx, sy) if i == 0 else (gx, gy)
        if not (_inside(x, y, has_bounds, xmin, ymin, xmax, ymax)
                and _free(out[i, 0], out[i, 1], xs, ys, offsets, boxes, certified, grid,
                          cell_start, cell_items)):
            return out[:0]
    return out


@kernel
def free_pair_grown(sx, sy, gx, gy, ox, oy, has_bounds, xmin, ymin, xmax, ymax, xs, ys,
                    offsets, boxes, certified, grid, cell_start, cell_items, gxs, gys,
                    goffsets, gboxes, gcertified, ggrid, gcell_start, gcell_items
                    ):  # pragma: no cover - compiled
    """:func:`free_pair` for two packs: the obstacles, then the grown covers (clearance > 0)."""
    out = free_pair(sx, sy, gx, gy, ox, oy, has_bounds, xmin, ymin, xmax, ymax, xs, ys,
                    offsets, boxes, certified, grid, cell_start, cell_items)
    if len(out) == 0:
        return out
    for i in range(2):
        if not _free(out[i, 0], out[i, 1], gxs, gys, goffsets, gboxes, gcertified, ggrid,
                     gcell_start, gcell_items):
            return out[:0]
    return out
