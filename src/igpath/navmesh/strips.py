"""Free space triangulated as two strips at once, stitched along the line between them.

The CDT is most of a mesh's build (3.7 ms of ~5.5 at 200 buildings, ~3.5 s of ~8 at
100,000), and ``pythoncdt`` releases the GIL while it triangulates. When a vertical line
crosses the box between the obstacles near the middle (a street, on a city map), the two
sides are triangulated separately, each with the line as its box's side: a worker thread
inserts one strip's points and edges while the calling thread inserts the other's (then
makes both strips' arrays: Python in both threads would take turns on the GIL). The line
is one constraint edge in each: exactly one triangle on either side holds it, and those two
become neighbours. Each strip's triangles outside its box (those touching its
super-triangle) are dropped; the first strip's super-triangle vertices stay as vertices 0–2
of the mesh, with no triangles.

The result triangulates the same free space (not Delaunay across the line: the search needs
only a triangulation), and does not depend on how many cores run it: the split is decided by
the obstacles alone, and on one core the strips are simply triangulated one after the other.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import shapely

from .jit import kernel as _kernel
from .parity import touches_outside

__all__ = ["SPLIT_MIN_POINTS", "find_cut", "halves", "stitch", "in_two_strips"]

#: Maps with fewer ring points are triangulated in one piece (a strip's thread and the
#: stitch cost ~0.1 ms; the CDT takes ~1 us a point).
SPLIT_MIN_POINTS = 1_000
#: Each strip holds at least this share of the obstacles.
_BALANCE = 0.25
#: A gap narrower than this share of the box's width is not used as a cut.
_MIN_GAP = 1e-6

_POOL: tuple[int, ThreadPoolExecutor] | None = None
_POOL_LOCK = threading.Lock()


def _worker() -> ThreadPoolExecutor:
    """Return this process's worker thread (a fresh one after a fork: threads don't survive)."""
    global _POOL
    with _POOL_LOCK:
        if _POOL is None or _POOL[0] != os.getpid():
            _POOL = (os.getpid(),
                     ThreadPoolExecutor(max_workers=1, thread_name_prefix="igpath-cdt"))
        return _POOL[1]


@_kernel
def _best_gap(lo: np.ndarray, hi: np.ndarray, min_gap: float, balance: float) -> int:
    # Obstacles sorted by xmin: a gap lies after obstacle i when every obstacle up to i ends
    # before obstacle i + 1 starts (then i + 1 of them lie west of it). The gap whose west
    # count is nearest half, with at least ``balance`` of them on either side; -1 for none.
    n = len(lo)
    best, best_off, reach = -1, n, -np.inf
    for i in range(n - 1):
        reach = max(reach, hi[i])
        west = i + 1
        if reach + min_gap < lo[i + 1] and balance * n <= west <= (1 - balance) * n:
            off = abs(2 * west - n)
            if off < best_off:
                best, best_off = i, off
    return best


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
        The middle of a gap between the obstacles' x-extents (no obstacle touches it, and
        it is at least a millionth of the box wide) with as nearly half of them on either
        side as any, and at least a quarter; None when there is none.
    """
    if len(bounds) < 2:
        return None
    order = np.argsort(bounds[:, 0], kind="stable")
    lo, hi = bounds[order, 0], bounds[order, 2]
    i = _best_gap(lo, hi, _MIN_GAP * (box[2] - box[0]), _BALANCE)
    if i < 0:
        return None
    return float((np.max(hi[:i + 1]) + lo[i + 1]) / 2)


@_kernel
def _inside(tri: np.ndarray, rank: np.ndarray, first: int) -> int:
    # Number the triangles without a super-triangle vertex from ``first``; -1 the others.
    count = 0
    for t in range(len(tri)):
        if touches_outside(tri, t, 3):  # the super-triangle's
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
    # the slot 3 t + k of the one edge running from vertex a to b (-1 if none, -2 if more).
    side = -1
    for t in range(len(tri)):
        r = rank[t]
        if r < 0:
            continue
        out_free[r] = free[t]
        v0, v1, v2 = vmap[tri[t, 0]], vmap[tri[t, 1]], vmap[tri[t, 2]]
        n0, n1, n2 = nb[t, 0], nb[t, 1], nb[t, 2]
        out_tri[r, 0], out_tri[r, 1], out_tri[r, 2] = v0, v1, v2
        out_nb[r, 0] = rank[n0] if n0 >= 0 else -1
        out_nb[r, 1] = rank[n1] if n1 >= 0 else -1
        out_nb[r, 2] = rank[n2] if n2 >= 0 else -1
        for k, (p, q) in enumerate(((v0, v1), (v1, v2), (v2, v0))):
            if p == a and q == b:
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
    # Each strip's CDT numbers its super-triangle 0-2, then its box's corners: the cut's
    # ends are the west strip's corners 1 and 2, the east strip's 0 and 3.
    lb, lt, rb, rt = 4, 5, 3, 6
    if len(xl) < 7 or len(xr) < 7 or not (
            (xl[lb] == bottom).all() and (xl[lt] == top).all()
            and (xr[rb] == bottom).all() and (xr[rt] == top).all()):
        raise ValueError("the cut's ends are not vertices of both strips")
    ranks = [np.empty(len(tl), dtype=np.int64), np.empty(len(tr), dtype=np.int64)]
    n_left = _inside(tl, ranks[0], 0)
    n_all = n_left + _inside(tr, ranks[1], n_left)
    # The right strip's own vertices follow the left's; its two shared ones are the left's.
    vmap = np.full(len(xr), -1, dtype=np.int64)
    vmap[7:] = len(xl) + 2 + np.arange(len(xr) - 7)  # corners 1, 2 of the east strip first
    vmap[4], vmap[5] = len(xl), len(xl) + 1
    vmap[rb], vmap[rt] = lb, lt
    xy = np.concatenate([xl, xr[4:6], xr[7:]])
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


@_kernel
def _split(points: np.ndarray, edges: np.ndarray, cut: float, new: np.ndarray,
           pts: np.ndarray, out_edges: np.ndarray, counts: np.ndarray) -> None:
    # Ring points west of the cut go to strip 0, the others to strip 1, each after its four
    # box corners (written by the caller); each ring edge follows its first end.
    for side in range(2):
        counts[side] = 4
        counts[2 + side] = 4
    for i in range(4, len(points)):
        side = 0 if points[i, 0] < cut else 1
        new[i] = counts[side]
        pts[side, counts[side], 0], pts[side, counts[side], 1] = points[i, 0], points[i, 1]
        counts[side] += 1
    for i in range(4, len(edges)):
        u, v = edges[i, 0], edges[i, 1]
        side = 0 if points[u, 0] < cut else 1
        j = counts[2 + side]
        out_edges[side, j, 0], out_edges[side, j, 1] = new[u], new[v]
        counts[2 + side] += 1


def halves(points: np.ndarray, edges: np.ndarray, cut: float,
           box: tuple[float, float, float, float]) -> tuple[tuple, tuple]:
    """Split the CDT's input (see ``mesh.constraints``) at ``x = cut`` into two strips' input.

    Each strip's input is what ``constraints`` gives for its obstacles and its box (the
    same order: its box's corners, then its rings' points; its box's edges, then its
    rings'). No ring may cross or touch the cut.

    Returns
    -------
    tuple of tuple
        ``((points, edges), (points, edges))``, west then east.
    """
    xmin, ymin, xmax, ymax = box
    if not (edges[:4] < 4).all():  # pragma: no cover - constraints puts the box first
        raise ValueError("the box's edges do not come first")
    pts = np.empty((2, len(points), 2))
    pts[0, :4] = [[xmin, ymin], [cut, ymin], [cut, ymax], [xmin, ymax]]
    pts[1, :4] = [[cut, ymin], [xmax, ymin], [xmax, ymax], [cut, ymax]]
    out_edges = np.empty((2, len(edges), 2), dtype=np.int64)
    out_edges[:, :4] = edges[:4]
    counts = np.empty(4, dtype=np.int64)
    _split(points, edges, float(cut), np.empty(len(points), dtype=np.int64), pts, out_edges,
           counts)
    return ((pts[0, :counts[0]], out_edges[0, :counts[2]]),
            (pts[1, :counts[1]], out_edges[1, :counts[3]]))


def in_two_strips(geoms: np.ndarray, box: tuple[float, float, float, float],
                  points: np.ndarray, edges: np.ndarray, insert: Callable[..., object],
                  finish: Callable[..., tuple]) -> tuple | None:
    """Triangulate the box minus ``geoms`` in two strips when a cut is found, else None.

    Parameters
    ----------
    geoms : numpy.ndarray of shapely.Polygon
        The obstacles (pairwise interior-disjoint, inside ``box``).
    box : tuple of float
        ``(xmin, ymin, xmax, ymax)``.
    points, edges : numpy.ndarray
        The whole map's CDT input (``mesh.constraints(geoms, box)``).
    insert : callable
        ``insert(points, edges) -> triangulation``: the CDT itself, which lets go of the
        GIL (the worker thread runs only this).
    finish : callable
        ``finish(points, edges, triangulation) -> (xy, tri, nb, free)``: its arrays.

    Returns
    -------
    tuple or None
        ``(xy, tri, nb, free)`` stitched (see :func:`stitch`); None when the map is small
        or no vertical line splits it (then triangulate it in one piece).
    """
    if len(geoms) < 2 or len(points) < SPLIT_MIN_POINTS:
        return None
    bounds = shapely.bounds(geoms)
    if not np.isfinite(bounds).all():
        return None
    cut = find_cut(bounds, box)
    if cut is None:
        return None
    west, east = halves(points, edges, cut, box)
    # The worker only inserts (Python work in both threads would take turns on the GIL);
    # it takes the smaller strip, as it starts ~0.1 ms late (a thread woken on a VM).
    small_east = len(east[0]) <= len(west[0])
    theirs, mine = (east, west) if small_east else (west, east)
    future = _worker().submit(insert, *theirs)
    mine_done = finish(*mine, insert(*mine))
    theirs_done = finish(*theirs, future.result())
    left, right = (mine_done, theirs_done) if small_east else (theirs_done, mine_done)
    try:
        return stitch(left, right, np.array([cut, box[1]]), np.array([cut, box[3]]))
    except ValueError:  # pragma: no cover - the CDT split the side: one piece instead
        return None
