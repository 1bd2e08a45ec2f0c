"""A plain visibility-graph query in one compiled call: the end points, the search, the check.

What :meth:`igpath.Environment.plan` does step by step for a ``visgraph`` query, for the
usual case, with the kernels those steps call and in their order:

1. :func:`igpath.kernels.endpoints.free_pair` (``free_pair_grown`` with a clearance): both
   points inside the bounds and certified free, in the local frame;
2. :func:`igpath.kernels.vgsearch.search`, then ``walk_path`` (or the straight leg);
3. the path checker's :func:`igpath.kernels.pathcheck.finish_path_two`: called, not
   copied, so the checker stays its own module (it is the guarantee).

So the answer is theirs. Wherever a step would leave the compiled route (a point not
certified free, a link too close to call, a heap too small, a path the checker rejects or
cannot measure), the call returns :data:`FALLBACK` (or :data:`GROW`) and the caller takes the
steps one by one, which say why.

The fixed arguments (the graph, the two packs of polygons, the origin and the bounds) live in
one float, one int and one flag array, cut into views here; the search state in three more
(:func:`state_arrays`). One dispatch then unboxes six arrays, not the ~80 arguments of the
three calls, which was a good part of a query's time once the CPU caches are cold.

numba's cache keys on this file only: touch it after changing ``endpoints.py``,
``vgsearch.py``, ``segments.py`` or ``pathcheck.py`` (or clear the cache).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .compile import kernel
from .endpoints import free_pair, free_pair_grown
from .pathcheck import PATH_OK, finish_path_two
from .vgsearch import _CHECKS, _COUNTERS, _EXPANDED, _LAST, FOUND, STRAIGHT, search, walk_path
from .vgsearch import GROW as _SEARCH_GROW
from .vgsearch import NO_PATH as _SEARCH_NO_PATH

__all__ = ["DONE", "NO_PATH", "FALLBACK", "GROW", "query_constants", "state_arrays",
           "plan_query"]

#: A checked path: the world path, its length and clearance are the answer.
DONE = 0
#: The search proved there is no path.
NO_PATH = 1
#: The heap may overflow: call again with a bigger state (:func:`state_arrays`).
GROW = 3
#: A step cannot decide in the compiled route: take the steps one by one.
FALLBACK = 4

# The int array's header: counts and flags, then where each segment of the three arrays
# starts (segment k is [start k, start k+1)).
_N, _ROOM, _HAS_BOUNDS, _MEASURE, _TWO_PACKS = range(5)
_FLOAT_SEGMENTS = 13  # scalars, nodes, to_prev, to_next, weight, 2 x (xs, ys, boxes, grid)
_INT_SEGMENTS = 8  # ptr, dst, 2 x (offsets, cell_start, cell_items)
_FLAG_SEGMENTS = 2  # 2 x certified
_FO = 5
_IO = _FO + _FLOAT_SEGMENTS + 1
_BO = _IO + _INT_SEGMENTS + 1
_HEAD = _BO + _FLAG_SEGMENTS + 1
_NO_LIMIT = 1 << 62


def query_constants(origin: Sequence[float], bounds: Sequence[float] | None, measure: bool,
                    room: int, graph: Sequence[np.ndarray], reference: Sequence[np.ndarray],
                    grown: Sequence[np.ndarray] | None
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Pack :func:`plan_query`'s fixed arguments into a float, an int and a flag array.

    Parameters
    ----------
    origin : sequence of 2 floats
        The local frame's origin (world).
    bounds : sequence of 4 floats or None
        The flight area.
    measure : bool
        Whether the checker measures the clearance itself (``finish_path_two``'s flag).
    room : int
        Heap pushes one expansion may need (the planner's).
    graph : sequence of arrays
        ``nodes, to_prev, to_next, ptr, dst, weight`` of the visibility graph.
    reference, grown : ConvexPack
        The packed obstacles, and the packed grown covers (None: the obstacles themselves).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray, numpy.ndarray)
        float64, int64 and bool arrays (fresh copies).
    """
    nodes, to_prev, to_next, ptr, dst, weight = graph
    box = (0.0, 0.0, 0.0, 0.0) if bounds is None else tuple(bounds)
    floats = [np.array([*origin, *box], dtype=np.float64), nodes.ravel(), to_prev.ravel(),
              to_next.ravel(), weight]
    ints = [ptr, dst]
    flags = []
    for xs, ys, offsets, boxes, certified, grid, cell_start, cell_items in (
            reference, reference if grown is None else grown):
        floats += [xs, ys, boxes.ravel(), grid]
        ints += [offsets, cell_start, cell_items]
        flags.append(certified)
    head = np.zeros(_HEAD, dtype=np.int64)
    head[:_FO] = (len(nodes), room, bounds is not None, measure, grown is not None)
    for at, parts, first in ((_FO, floats, 0), (_IO, ints, _HEAD), (_BO, flags, 0)):
        head[at:at + len(parts) + 1] = first + np.cumsum([0] + [len(p) for p in parts])
    return (np.concatenate(floats).astype(np.float64),
            np.concatenate([head, *ints]).astype(np.int64),
            np.concatenate(flags).astype(np.bool_))


def state_arrays(n: int, capacity: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return a search state for :func:`plan_query`: float, int and flag arrays.

    The blocks of :class:`igpath.kernels.vgsearch.SearchState` (heap of ``capacity``
    entries, ``n`` nodes); :func:`plan_query` resets them itself.
    """
    return (np.empty(2 * capacity + 3 * n), np.empty(2 * capacity + 2 * n + _COUNTERS,
                                                     dtype=np.int64),
            np.empty(capacity + n, dtype=np.bool_))


@kernel
def plan_query(sx, sy, gx, gy, cf, ci, cb, sf, si, sb):  # pragma: no cover - compiled
    """Plan and check one query from ``(sx, sy)`` to ``(gx, gy)`` (world); see the module.

    Returns ``(code, world path, length, clearance, expanded, checks)``: the last two are -1
    when the end points coincide in the local frame (no search ran). The path is empty and
    the numbers 0 unless the code is :data:`DONE` (for :data:`NO_PATH`: the counters).
    """
    n = ci[_N]
    f = ci[_FO:_FO + _FLOAT_SEGMENTS + 1]
    i = ci[_IO:_IO + _INT_SEGMENTS + 1]
    b = ci[_BO:_BO + _FLAG_SEGMENTS + 1]
    ox, oy = cf[0], cf[1]
    nodes = cf[f[1]:f[2]].reshape((n, 2))
    to_prev = cf[f[2]:f[3]].reshape((n, 2))
    to_next = cf[f[3]:f[4]].reshape((n, 2))
    weight = cf[f[4]:f[5]]
    ptr, dst = ci[i[0]:i[1]], ci[i[1]:i[2]]
    rxs, rys, rgrid = cf[f[5]:f[6]], cf[f[6]:f[7]], cf[f[8]:f[9]]
    rboxes = cf[f[7]:f[8]].reshape((len(cf[f[7]:f[8]]) // 4, 4))
    roff, rstart, ritems = ci[i[2]:i[3]], ci[i[3]:i[4]], ci[i[4]:i[5]]
    rcert = cb[b[0]:b[1]]
    gxs, gys, ggrid = cf[f[9]:f[10]], cf[f[10]:f[11]], cf[f[12]:f[13]]
    gboxes = cf[f[11]:f[12]].reshape((len(cf[f[11]:f[12]]) // 4, 4))
    goff, gstart, gitems = ci[i[5]:i[6]], ci[i[6]:i[7]], ci[i[7]:i[8]]
    gcert = cb[b[1]:b[2]]
    empty = np.empty((0, 2))
    # 1. The end points.
    bounded = ci[_HAS_BOUNDS] != 0
    if ci[_TWO_PACKS] != 0:
        local = free_pair_grown(sx, sy, gx, gy, ox, oy, bounded, cf[2], cf[3], cf[4], cf[5],
                                rxs, rys, roff, rboxes, rcert, rgrid, rstart, ritems,
                                gxs, gys, goff, gboxes, gcert, ggrid, gstart, gitems)
    else:
        local = free_pair(sx, sy, gx, gy, ox, oy, bounded, cf[2], cf[3], cf[4], cf[5],
                          rxs, rys, roff, rboxes, rcert, rgrid, rstart, ritems)
    if len(local) != 2:
        return FALLBACK, empty, 0.0, 0.0, 0, 0
    ax, ay, bx, by = local[0, 0], local[0, 1], local[1, 0], local[1, 1]
    # 2. The search (the front's straight answer when the two coincide).
    expanded, checks = -1, -1
    if ax == bx and ay == by:
        path = local
    else:
        c = len(sb) - n  # the blocks of vgsearch.SearchState, cut the same way
        hf, hg, best = sf[:c], sf[c:2 * c], sf[2 * c:2 * c + n]
        heuristic, plo = sf[2 * c + n:2 * c + 2 * n], sf[2 * c + 2 * n:]
        hn, hp, parent = si[:c], si[c:2 * c], si[2 * c:2 * c + n]
        pnode, counters = si[2 * c + n:2 * c + 2 * n], si[2 * c + 2 * n:]
        hl, closed = sb[:c], sb[c:]
        counters[:] = 0  # a fresh search
        code = search(ax, ay, bx, by, nodes, to_prev, to_next, ptr, dst, weight,
                      gxs, gys, goff, gboxes, gcert, ggrid, gstart, gitems,
                      hf, hg, hn, hp, hl, best, parent, closed, heuristic, plo, pnode, counters,
                      _NO_LIMIT, ci[_ROOM])
        expanded, checks = counters[_EXPANDED], counters[_CHECKS]
        if code == _SEARCH_NO_PATH:
            return NO_PATH, empty, 0.0, 0.0, expanded, checks
        if code == FOUND:
            path = walk_path(ax, ay, bx, by, nodes, parent, counters[_LAST])
        elif code == STRAIGHT:
            path = local
        else:  # GROW or UNDECIDED (no deadline: never PAUSED)
            return (GROW if code == _SEARCH_GROW else FALLBACK), empty, 0.0, 0.0, expanded, checks
    # 3. The checker: no leg enters the grown covers, the clearance measured to the obstacles.
    verdict, _, _, clearance, _, world, length = finish_path_two(
        path, ax, ay, bx, by, sx, sy, gx, gy, ox, oy, ci[_MEASURE] != 0,
        gxs, gys, goff, gboxes, gcert, ggrid, gstart, gitems,
        rxs, rys, roff, rboxes, rcert, rgrid, rstart, ritems)
    if verdict != PATH_OK:
        return FALLBACK, empty, 0.0, 0.0, expanded, checks
    return DONE, world, length, clearance, expanded, checks
