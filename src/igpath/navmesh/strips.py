"""Free space triangulated as two strips at once, stitched along the line between them.

The CDT is most of a mesh's build (3.7 ms of ~5.5 at 200 buildings, ~3.5 s of ~8 at
100,000), and ``pythoncdt`` releases the GIL while it triangulates. When a vertical line
crosses the box between the obstacles near the middle (a street, on a city map), the two
sides are triangulated separately, one in a worker thread, each with the line as its box's
side. The line is one constraint edge in each: exactly one triangle on either side holds it,
and those two become neighbours. Each strip's triangles outside its box (those touching its
super-triangle) are dropped; the first strip's super-triangle vertices stay as vertices 0–2
of the mesh, with no triangles.

The result triangulates the same free space (not Delaunay across the line: the search needs
only a triangulation), and does not depend on how many cores run it: the split is decided by
the obstacles alone, and on one core the strips are simply triangulated one after the other.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import shapely

from .jit import kernel as _kernel

__all__ = ["SPLIT_MIN_POINTS", "find_cut", "stitch", "in_two_strips"]

#: Maps with fewer ring points are triangulated in one piece (a strip's thread and the
#: stitch cost ~0.1 ms; the CDT takes ~1 us a point).
SPLIT_MIN_POINTS = 1_000
#: Each strip holds at least this share of the obstacles.
_BALANCE = 0.25
#: A gap narrower than this share of the box's width is not used as a cut.
_MIN_GAP = 1e-6

_POOL: tuple[int, ThreadPoolExecutor] | None = None


def _worker() -> ThreadPoolExecutor:
    """Return this process's worker thread (a fresh one after a fork: threads don't survive)."""
    global _POOL
    if _POOL is None or _POOL[0] != os.getpid():
        _POOL = (os.getpid(), ThreadPoolExecutor(max_workers=1, thread_name_prefix="igpath-cdt"))
    return _POOL[1]


def find_cut(bounds: np.ndarray, box: tuple[float, float, float, float]) -> float | None:
    """Return an x between the obstacles that splits them near their middle, or None.

    Parameters
    ----------
    bounds : numpy.ndarray
        The obstacles' ``(xmin, ymin, xmax, ymax)``, shape (N, 4), finite.
    box : tuple of float
        The free space's box, strictly around the obstacles.

    Returns
    -------
    float or None
        The middle of the gap (between the obstacles' x-extents, no obstacle touches it)
        nearest the obstacles' median centre, with at least a quarter of them on either
        side; None when there is none.
    """
    n = len(bounds)
    if n < 2:
        return None
    order = np.argsort(bounds[:, 0], kind="stable")
    lo, hi = bounds[order, 0], np.maximum.accumulate(bounds[order, 2])
    # Between obstacle i and i + 1 (in xmin order) lies a gap when every obstacle up to i
    # ends before i + 1 starts; i + 1 obstacles lie left of it.
    gap = np.flatnonzero(hi[:-1] + _MIN_GAP * (box[2] - box[0]) < lo[1:])
    left = gap + 1
    gap = gap[(left >= _BALANCE * n) & (n - left >= _BALANCE * n)]
    if len(gap) == 0:
        return None
    mid = (hi[gap] + lo[gap + 1]) / 2
    centre = float(np.median((bounds[:, 0] + bounds[:, 2]) / 2))
    return float(mid[np.argmin(np.abs(mid - centre))])


@_kernel
def _vertex_at(xy: np.ndarray, x: float, y: float) -> int:
    found = -1
    for v in range(len(xy)):
        if xy[v, 0] == x and xy[v, 1] == y:
            if found >= 0:
                return -2
            found = v
    return found


@_kernel
def _inside(tri: np.ndarray, rank: np.ndarray, first: int) -> int:
    # Number the triangles without a super-triangle vertex from ``first``; -1 the others.
    count = 0
    for t in range(len(tri)):
        if min(tri[t, 0], tri[t, 1], tri[t, 2]) < 3:
            rank[t] = -1
        else:
            rank[t] = first + count
            count += 1
    return count


@_kernel
def _copy_strip(tri: np.ndarray, nb: np.ndarray, free: np.ndarray, rank: np.ndarray,
                vmap: np.ndarray, a: int, b: int, out_tri: np.ndarray, out_nb: np.ndarray,
                out_free: np.ndarray) -> int:
    # Copy the inside triangles (vertices through vmap, neighbours through rank); return
    # the slot 3 t + k of the one edge running from vertex a to b (-1 if not exactly one).
    side = -1
    for t in range(len(tri)):
        r = rank[t]
        if r < 0:
            continue
        out_free[r] = free[t]
        for k in range(3):
            out_tri[r, k] = vmap[tri[t, k]]
            out_nb[r, k] = rank[nb[t, k]] if nb[t, k] >= 0 else -1
            if out_tri[r, k] == a and vmap[tri[t, (k + 1) % 3]] == b:
                side = 3 * r + k if side == -1 else -2
    return side


def stitch(left: tuple, right: tuple, bottom: np.ndarray, top: np.ndarray) -> tuple:
    """Join two strips' triangulations along their shared side from ``bottom`` to ``top``.

    Parameters
    ----------
    left, right : tuple of numpy.ndarray
        Each strip's ``(xy, tri, nb, free)`` (super-triangle vertices 0–2 first).
    bottom, top : numpy.ndarray
        The shared side's ends, shape (2,); the left strip lies west of it.

    Returns
    -------
    tuple of numpy.ndarray
        ``(xy, tri, nb, free)`` of the whole: the left strip's vertices, then the right
        one's but its super-triangle and the two shared ones; the triangles inside either
        box, the two at the side joined.

    Raises
    ------
    ValueError
        When the side's ends are not vertices of both strips, or the side is not exactly
        one edge of one triangle in each.
    """
    (xl, tl, nl, fl), (xr, tr, nr, fr) = left, right
    ends = [_vertex_at(xy, float(p[0]), float(p[1])) for xy in (xl, xr) for p in (bottom, top)]
    if min(ends) < 3:
        raise ValueError("the cut's ends are not vertices of both strips")
    lb, lt, rb, rt = ends
    ranks = [np.empty(len(tl), dtype=np.int64), np.empty(len(tr), dtype=np.int64)]
    n_left = _inside(tl, ranks[0], 0)
    n_all = n_left + _inside(tr, ranks[1], n_left)
    # The right strip's own vertices follow the left's; its two shared ones are the left's.
    vmap = np.full(len(xr), -1, dtype=np.int64)
    own = np.ones(len(xr), dtype=np.bool_)
    own[[0, 1, 2, rb, rt]] = False
    vmap[own] = len(xl) + np.arange(int(own.sum()))
    vmap[rb], vmap[rt] = lb, lt
    xy = np.concatenate([xl, xr[own]])
    tri = np.empty((n_all, 3), dtype=np.int64)
    nb = np.empty((n_all, 3), dtype=np.int64)
    free = np.empty(n_all, dtype=np.bool_)
    sides = (_copy_strip(tl, nl, fl, ranks[0], np.arange(len(xl)), lb, lt, tri, nb, free),
             _copy_strip(tr, nr, fr, ranks[1], vmap, lt, lb, tri, nb, free))
    if min(sides) < 0:  # west of the side it runs north, east of it south
        raise ValueError("the cut is not one edge of one triangle in each strip")
    (t0, k0), (t1, k1) = divmod(sides[0], 3), divmod(sides[1], 3)
    nb[t0, k0], nb[t1, k1] = t1, t0
    return xy, tri, nb, free


def in_two_strips(geoms: np.ndarray, box: tuple[float, float, float, float],
                  triangulate: Callable[[np.ndarray, tuple], tuple]) -> tuple | None:
    """Triangulate the box minus ``geoms`` in two strips when a cut is found, else None.

    Parameters
    ----------
    geoms : numpy.ndarray of shapely.Polygon
        The obstacles (pairwise interior-disjoint, inside ``box``).
    box : tuple of float
        ``(xmin, ymin, xmax, ymax)``.
    triangulate : callable
        ``triangulate(geoms, box) -> (xy, tri, nb, free)`` for one strip.

    Returns
    -------
    tuple or None
        ``(xy, tri, nb, free)`` stitched (see :func:`stitch`); None when the map is small
        or no vertical line splits it (then triangulate it in one piece).
    """
    if len(geoms) < 2 or shapely.get_num_coordinates(geoms).sum() < SPLIT_MIN_POINTS:
        return None
    bounds = shapely.bounds(geoms)
    if not np.isfinite(bounds).all():
        return None
    cut = find_cut(bounds, box)
    if cut is None:
        return None
    xmin, ymin, xmax, ymax = box
    west = bounds[:, 2] < cut
    future = _worker().submit(triangulate, geoms[~west], (cut, ymin, xmax, ymax))
    left = triangulate(geoms[west], (xmin, ymin, cut, ymax))
    right = future.result()
    try:
        return stitch(left, right, np.array([cut, ymin]), np.array([cut, ymax]))
    except ValueError:  # pragma: no cover - the CDT split the side: one piece instead
        return None
