"""The waypoints of a grid route, compiled: ``astar``'s cell centres, then ``drop_collinear``.

After :func:`igpath.kernels.gridsearch.search` finds a route, ``astar`` turns its cells
into centres between the start and the goal and drops repeated and collinear waypoints
(:func:`igpath.planning.simplify.drop_collinear`). With a few dozen waypoints NumPy's call
overhead was most of that; this kernel does it in one call with the same float operations in
the same order (the centres as ``OccupancyGrid.centres``, the cross product as
``geometry.predicates.cross_xy``, the lengths with ``hypot``), so the path is the same to
the last bit.
"""

from __future__ import annotations

import numpy as np

from .compile import kernel

__all__ = ["grid_path"]


@kernel
def grid_path(parent, last, width, ox, oy, res, start, goal):  # pragma: no cover - compiled
    """Return ``(path, cells)``: the route to cell ``last`` as waypoints, and its cell count.

    ``parent`` links each cell of the padded flat grid (``width`` cells a row, origin
    ``(ox, oy)`` of the unpadded grid) to the one before it (−1 at a source). The path is
    the start, the route's cell centres and the goal, without repeated waypoints (the goal
    kept) and without interior waypoints where it goes straight on.
    """
    n = 0
    cell = last
    while cell >= 0:
        n += 1
        cell = parent[cell]
    pts = np.empty((n + 2, 2))
    pts[0, 0], pts[0, 1] = start[0], start[1]
    pts[n + 1, 0], pts[n + 1, 1] = goal[0], goal[1]
    half = 0.5 * res
    cell = last
    for m in range(n, 0, -1):
        r, c = cell // width, cell % width
        pts[m, 0] = ox + (c - 1) * res + half
        pts[m, 1] = oy + (r - 1) * res + half
        cell = parent[cell]
    return _drop_collinear(pts), n


@kernel
def _drop_collinear(path):  # pragma: no cover - compiled
    # simplify.drop_collinear, step for step.
    total = len(path)
    repeat = np.zeros(total, dtype=np.bool_)
    for i in range(1, total):
        repeat[i] = path[i, 0] == path[i - 1, 0] and path[i, 1] == path[i - 1, 1]
    repeat[total - 1] = False  # keep the goal itself; drop the centre equal to it instead
    if total >= 2 and path[total - 1, 0] == path[total - 2, 0] and \
            path[total - 1, 1] == path[total - 2, 1]:
        repeat[total - 2] = True
    kept = np.empty((total, 2))
    n = 0
    for i in range(total):
        if not repeat[i]:
            kept[n, 0], kept[n, 1] = path[i, 0], path[i, 1]
            n += 1
    if n < 3:
        return kept[:n].copy()
    keep = np.ones(n, dtype=np.bool_)
    for i in range(1, n - 1):
        ax, ay = kept[i, 0] - kept[i - 1, 0], kept[i, 1] - kept[i - 1, 1]
        bx, by = kept[i + 1, 0] - kept[i, 0], kept[i + 1, 1] - kept[i, 1]
        cross = ax * by - ay * bx
        dot = ax * bx + ay * by
        scale = np.hypot(ax, ay) * np.hypot(bx, by)
        keep[i] = not (abs(cross) <= 1e-12 * scale and dot > 0)
    out = np.empty((keep.sum(), 2))
    m = 0
    for i in range(n):
        if keep[i]:
            out[m, 0], out[m, 1] = kept[i, 0], kept[i, 1]
            m += 1
    return out
