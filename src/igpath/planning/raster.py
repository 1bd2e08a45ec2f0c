"""The blocked mask of ``astar``'s grid: the cells whose closed square meets an obstacle.

For a convex obstacle most cells are decided in NumPy, with no GEOS call: a cell is free
when the obstacle's bounding box misses it (exact comparisons) or when all four corners lie
outside one edge line, and blocked when no axis of the separating-axis test (x, y and the
edge normals) separates them. An edge's sign counts only past a margin of 1e-10·M² (M: the
largest coordinate), orders of magnitude above the rounding of the cross products. The
cells left, near a tie, and every cell of an obstacle that is not certainly strictly convex
(or has holes), are decided by GEOS's exact ``intersects``, as before: the mask is the same.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import shapely

if TYPE_CHECKING:
    from ..obstacles import ObstacleSet

__all__ = ["rasterize"]


def rasterize(obstacles: ObstacleSet, origin: np.ndarray, resolution: float,
              shape: tuple[int, int]) -> np.ndarray:
    """Mark every cell whose closed square meets an obstacle.

    Only the cells inside an obstacle's bounding box (and one cell around) are tested
    against it.

    Parameters
    ----------
    obstacles : ObstacleSet
        The planning obstacles.
    origin : numpy.ndarray
        Lower-left corner of cell (0, 0).
    resolution : float
        Cell side.
    shape : (int, int)
        ``(rows, cols)``.

    Returns
    -------
    numpy.ndarray of bool
        Shape ``shape``; True where blocked.
    """
    rows, cols = shape
    blocked = np.zeros(shape, dtype=bool)
    if len(obstacles) == 0:
        return blocked
    geoms = obstacles.geoms
    bbox = shapely.bounds(geoms)  # (n, 4): xmin, ymin, xmax, ymax
    lo = np.floor((bbox[:, :2] - origin) / resolution).astype(np.int64) - 1
    hi = np.floor((bbox[:, 2:] - origin) / resolution).astype(np.int64) + 1
    lo = np.clip(lo, 0, [cols - 1, rows - 1])
    hi = np.clip(hi, 0, [cols - 1, rows - 1])
    big = max(1.0, float(np.abs(bbox).max()), float(np.abs(origin).max()),
              float(np.abs(origin).max()) + resolution * max(rows, cols))
    margin = 1e-10 * big * big
    for i, ((c0, r0), (c1, r1)) in enumerate(zip(lo.tolist(), hi.tolist(), strict=True)):
        # The cells' sides exactly as their boxes would be built: x per column, y per row.
        x0 = origin[0] + np.arange(c0, c1 + 1) * resolution
        y0 = origin[1] + np.arange(r0, r1 + 1) * resolution
        x1, y1 = x0 + resolution, y0 + resolution
        ring = _strictly_convex_ring(geoms[i], margin)
        if ring is None:
            meets = _geos_meets(geoms[i], x0, y0, x1, y1)
        else:
            meets, sure = _convex_meets(ring, bbox[i], x0, y0, x1, y1, margin)
            if not sure.all():
                ask = np.nonzero(~sure)
                meets[ask] = _geos_meets(geoms[i], x0[ask[1]], y0[ask[0]], x1[ask[1]],
                                         y1[ask[0]], grid=False)
        blocked[r0:r1 + 1, c0:c1 + 1] |= meets
    return blocked


def _geos_meets(geom: shapely.Geometry, x0: np.ndarray, y0: np.ndarray, x1: np.ndarray,
                y1: np.ndarray, grid: bool = True) -> np.ndarray:
    """GEOS's exact answer: which closed boxes meet ``geom``.

    With ``grid`` the boxes are every row (``y0``, ``y1``) by every column (``x0``, ``x1``),
    shape (rows, cols); else box k is ``x0[k], y0[k], x1[k], y1[k]``.
    """
    if grid:
        rows, cols = len(y0), len(x0)
        x0, x1 = np.tile(x0, rows), np.tile(x1, rows)
        y0, y1 = np.repeat(y0, cols), np.repeat(y1, cols)
        return shapely.intersects(geom, shapely.box(x0, y0, x1, y1)).reshape(rows, cols)
    return shapely.intersects(geom, shapely.box(x0, y0, x1, y1))


def _strictly_convex_ring(geom: shapely.Geometry, margin: float) -> np.ndarray | None:
    """Return the vertices, counter-clockwise, if the polygon is certainly strictly convex."""
    if not isinstance(geom, shapely.Polygon) or len(geom.interiors) or not geom.is_valid:
        return None
    ring = np.asarray(geom.exterior.coords)[:-1]
    if len(ring) < 3:
        return None
    if not geom.exterior.is_ccw:
        ring = ring[::-1]
    e = np.roll(ring, -1, axis=0) - ring
    nxt = np.roll(e, -1, axis=0)
    turn = e[:, 0] * nxt[:, 1] - e[:, 1] * nxt[:, 0]
    return ring if bool(np.all(turn > margin)) else None


def _convex_meets(ring: np.ndarray, box: np.ndarray, x0: np.ndarray, y0: np.ndarray,
                  x1: np.ndarray, y1: np.ndarray, margin: float
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Return ``(meets, sure)`` per cell (rows by columns) for a strictly convex ccw ring.

    Each edge's cross product with a corner, ``ex·(y − vy) − ey·(x − vx)``, is a term of
    the corner's row minus a term of its column; subtraction rounds monotonically, so the
    largest over a cell's four corners is the largest row term minus the least column term,
    the same float as the largest of the four products.
    """
    # The x and y axes: exact comparisons of the boxes.
    apart = (((x1 < box[0]) | (x0 > box[2]))[None, :]
             | ((y1 < box[1]) | (y0 > box[3]))[:, None])
    vx, vy = ring[:, 0], ring[:, 1]
    ex, ey = np.roll(vx, -1) - vx, np.roll(vy, -1) - vy
    # The obstacle lies on the positive side of every edge.
    row = np.maximum(ex[:, None] * (y0[None, :] - vy[:, None]),
                     ex[:, None] * (y1[None, :] - vy[:, None]))          # (edges, rows)
    col = np.minimum(ey[:, None] * (x0[None, :] - vx[:, None]),
                     ey[:, None] * (x1[None, :] - vx[:, None]))          # (edges, cols)
    most = row[:, :, None] - col[:, None, :]                             # (edges, rows, cols)
    outside = np.any(most < -margin, axis=0)       # all four corners beyond one edge line
    overlap = np.all(most > margin, axis=0)        # no edge separates, past the margin
    meets = ~apart & overlap
    sure = apart | outside | meets
    return meets, sure
