"""A plain query in one compiled call: the end points, the planner, the path check.

What :meth:`igpath.Environment.plan` does step by step for a ``visgraph`` or ``igp`` query,
for the usual case, with the kernels those steps call and in their order:

1. :func:`igpath.kernels.endpoints.free_pair` (``free_pair_grown`` with a clearance): both
   points inside the bounds and certified free, in the local frame;
2. the planner: :func:`igpath.kernels.vgsearch.search` and ``walk_path``
   (:func:`plan_visgraph`), or :func:`igpath.kernels.detours.igp_query` (:func:`plan_igp`);
   nothing when the two points coincide (the front's straight answer);
3. the path checker's :func:`igpath.kernels.pathcheck.finish_path_two`: called, not
   copied, so the checker stays its own module (it is the guarantee).

So the answer is theirs. Wherever a step would leave the compiled route (a point not
certified free, a link too close to call, a heap too small, a link igp re-plans in Python, a
path the checker rejects), the call returns :data:`FALLBACK` (or :data:`GROW`) and the
caller takes the steps one by one, which say why.

The fixed arguments (the graph, the two packs of polygons, the origin, the bounds, the
planner's settings) live in one float, one int and one flag array, cut into views here; the
search state in three more (:func:`state_arrays`). One dispatch then unboxes six arrays,
not the ~80 arguments of the three calls, which was a good part of a query's time once the
CPU caches are cold.

numba's cache keys on this file only: touch it after changing ``endpoints.py``,
``vgsearch.py``, ``detours.py``, ``segments.py`` or ``pathcheck.py`` (or clear the cache).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .compile import kernel
from .detours import IGP_PATH, igp_query
from .endpoints import free_pair, free_pair_grown
from .pathcheck import PATH_OK, finish_path_two
from .vgsearch import _CHECKS, _COUNTERS, _EXPANDED, _LAST, FOUND, STRAIGHT, search, walk_path
from .vgsearch import GROW as _SEARCH_GROW
from .vgsearch import NO_PATH as _SEARCH_NO_PATH

__all__ = ["DONE", "NO_PATH", "GROW", "FALLBACK", "query_constants", "state_arrays",
           "plan_visgraph", "plan_igp"]

#: A checked path: the world path, its length and clearance are the answer.
DONE = 0
#: The search proved there is no path.
NO_PATH = 1
#: The heap may overflow: call again with a bigger state (:func:`state_arrays`).
GROW = 3
#: A step cannot decide in the compiled route: take the steps one by one.
FALLBACK = 4

# The int array's header: counts and settings, then where each segment of the three arrays
# starts (segment k is [start k, start k+1)).
_N, _ROOM, _HAS_BOUNDS, _MEASURE, _TWO_PACKS, _BUDGET, _REPLAN, _SHORTCUT = range(8)
_FLOAT_SEGMENTS = 13  # scalars, nodes, to_prev, to_next, weight, 2 x (xs, ys, boxes, grid)
_INT_SEGMENTS = 8  # ptr, dst, 2 x (offsets, cell_start, cell_items)
_FLAG_SEGMENTS = 2  # 2 x certified
_FO = 8
_IO = _FO + _FLOAT_SEGMENTS + 1
_BO = _IO + _INT_SEGMENTS + 1
_HEAD = _BO + _FLAG_SEGMENTS + 1
_NO_LIMIT = 1 << 62


def query_constants(origin: Sequence[float], bounds: Sequence[float] | None, measure: bool,
                    reference: Sequence[np.ndarray], grown: Sequence[np.ndarray] | None, *,
                    graph: Sequence[np.ndarray] | None = None, room: int = 0,
                    budget: int = 0, replan: bool = False, shortcut: bool = False
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Pack the fixed arguments of :func:`plan_visgraph` / :func:`plan_igp` into three arrays.

    Parameters
    ----------
    origin : sequence of 2 floats
        The local frame's origin (world).
    bounds : sequence of 4 floats or None
        The flight area.
    measure : bool
        Whether the checker measures the clearance itself (``finish_path_two``'s flag).
    reference, grown : ConvexPack
        The packed obstacles, and the packed grown covers (None: the obstacles themselves).
    graph : sequence of arrays, optional
        visgraph's ``nodes, to_prev, to_next, ptr, dst, weight``; none for igp.
    room : int
        visgraph: heap pushes one expansion may need.
    budget, replan, shortcut
        igp: the detours allowed, and its two flags (as ``igp_query`` takes them).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray, numpy.ndarray)
        float64, int64 and bool arrays (fresh copies).
    """
    if graph is None:
        graph = (np.empty((0, 2)),) * 3 + (np.zeros(1, dtype=np.int64),
                                           np.empty(0, dtype=np.int64), np.empty(0))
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
    head[:_FO] = (len(nodes), room, bounds is not None, measure, grown is not None, budget,
                  replan, shortcut)
    for at, parts, first in ((_FO, floats, 0), (_IO, ints, _HEAD), (_BO, flags, 0)):
        head[at:at + len(parts) + 1] = first + np.cumsum([0] + [len(p) for p in parts])
    return (np.concatenate(floats).astype(np.float64),
            np.concatenate([head, *ints]).astype(np.int64),
            np.concatenate(flags).astype(np.bool_))


def state_arrays(n: int, capacity: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return a search state for :func:`plan_visgraph`: float, int and flag arrays.

    The blocks of :class:`igpath.kernels.vgsearch.SearchState` (heap of ``capacity``
    entries, ``n`` nodes); :func:`plan_visgraph` resets them itself.
    """
    return (np.empty(2 * capacity + 3 * n), np.empty(2 * capacity + 2 * n + _COUNTERS,
                                                     dtype=np.int64),
            np.empty(capacity + n, dtype=np.bool_))


@kernel
def _packs(cf, ci, cb):  # pragma: no cover - compiled
    # The two packs, as views: the obstacles (reference), then the grown covers.
    f = ci[_FO:_FO + _FLOAT_SEGMENTS + 1]
    i = ci[_IO:_IO + _INT_SEGMENTS + 1]
    b = ci[_BO:_BO + _FLAG_SEGMENTS + 1]
    rboxes = cf[f[7]:f[8]]
    gboxes = cf[f[11]:f[12]]
    return ((cf[f[5]:f[6]], cf[f[6]:f[7]], ci[i[2]:i[3]], rboxes.reshape((len(rboxes) // 4, 4)),
             cb[b[0]:b[1]], cf[f[8]:f[9]], ci[i[3]:i[4]], ci[i[4]:i[5]]),
            (cf[f[9]:f[10]], cf[f[10]:f[11]], ci[i[5]:i[6]],
             gboxes.reshape((len(gboxes) // 4, 4)), cb[b[1]:b[2]], cf[f[12]:f[13]],
             ci[i[6]:i[7]], ci[i[7]:i[8]]))


@kernel
def _ends(sx, sy, gx, gy, cf, ci, ref, grown):  # pragma: no cover - compiled
    # Step 1: the two points in the local frame, (2, 2); (0, 2) when not both certified free.
    bounded = ci[_HAS_BOUNDS] != 0
    if ci[_TWO_PACKS] != 0:
        return free_pair_grown(sx, sy, gx, gy, cf[0], cf[1], bounded, cf[2], cf[3], cf[4],
                               cf[5], *ref, *grown)
    return free_pair(sx, sy, gx, gy, cf[0], cf[1], bounded, cf[2], cf[3], cf[4], cf[5], *ref)


@kernel
def _check(path, local, sx, sy, gx, gy, cf, ci, ref, grown):  # pragma: no cover - compiled
    # Step 3: the checker; (passed, world path, length, clearance).
    verdict, _, _, clearance, _, world, length = finish_path_two(
        path, local[0, 0], local[0, 1], local[1, 0], local[1, 1], sx, sy, gx, gy, cf[0], cf[1],
        ci[_MEASURE] != 0, *grown, *ref)
    return verdict == PATH_OK, world, length, clearance


@kernel
def plan_visgraph(sx, sy, gx, gy, cf, ci, cb, sf, si, sb):  # pragma: no cover - compiled
    """Plan and check a visgraph query from ``(sx, sy)`` to ``(gx, gy)`` (world).

    Returns ``(code, world path, length, clearance, expanded, checks)``: the last two are -1
    when the end points coincide in the local frame (no search ran). The path is empty and
    the numbers 0 unless the code is :data:`DONE` (for :data:`NO_PATH`: the counters).
    """
    ref, grown = _packs(cf, ci, cb)
    empty = np.empty((0, 2))
    local = _ends(sx, sy, gx, gy, cf, ci, ref, grown)
    if len(local) != 2:
        return FALLBACK, empty, 0.0, 0.0, 0, 0
    ax, ay, bx, by = local[0, 0], local[0, 1], local[1, 0], local[1, 1]
    expanded, checks = -1, -1
    path = local
    if ax != bx or ay != by:
        f = ci[_FO:_FO + _FLOAT_SEGMENTS + 1]
        i = ci[_IO:_IO + _INT_SEGMENTS + 1]
        n = ci[_N]
        nodes = cf[f[1]:f[2]].reshape((n, 2))
        c = len(sb) - n  # the blocks of vgsearch.SearchState, cut the same way
        hf, hg, best = sf[:c], sf[c:2 * c], sf[2 * c:2 * c + n]
        heuristic, plo = sf[2 * c + n:2 * c + 2 * n], sf[2 * c + 2 * n:]
        hn, hp, parent = si[:c], si[c:2 * c], si[2 * c:2 * c + n]
        pnode, counters = si[2 * c + n:2 * c + 2 * n], si[2 * c + 2 * n:]
        hl, closed = sb[:c], sb[c:]
        counters[:] = 0  # a fresh search
        code = search(ax, ay, bx, by, nodes, cf[f[2]:f[3]].reshape((n, 2)),
                      cf[f[3]:f[4]].reshape((n, 2)), ci[i[0]:i[1]], ci[i[1]:i[2]],
                      cf[f[4]:f[5]], *grown, hf, hg, hn, hp, hl, best, parent, closed,
                      heuristic, plo, pnode, counters, _NO_LIMIT, ci[_ROOM])
        expanded, checks = counters[_EXPANDED], counters[_CHECKS]
        if code == _SEARCH_NO_PATH:
            return NO_PATH, empty, 0.0, 0.0, expanded, checks
        if code == FOUND:
            path = walk_path(ax, ay, bx, by, nodes, parent, counters[_LAST])
        elif code != STRAIGHT:  # GROW or UNDECIDED (no deadline: never PAUSED)
            return (GROW if code == _SEARCH_GROW else FALLBACK), empty, 0.0, 0.0, 0, 0
    ok, world, length, clearance = _check(path, local, sx, sy, gx, gy, cf, ci, ref, grown)
    if not ok:
        return FALLBACK, empty, 0.0, 0.0, 0, 0
    return DONE, world, length, clearance, expanded, checks


@kernel
def plan_igp(sx, sy, gx, gy, cf, ci, cb):  # pragma: no cover - compiled
    """Plan and check an igp query from ``(sx, sy)`` to ``(gx, gy)`` (world).

    Only the queries ``igp_query`` answers whole (IGP_PATH). Returns ``(code, world path,
    length, clearance, detours spent, waypoints before the shortcut)``: the last two -1 when
    the end points coincide in the local frame (no planning ran).
    """
    ref, grown = _packs(cf, ci, cb)
    empty = np.empty((0, 2))
    local = _ends(sx, sy, gx, gy, cf, ci, ref, grown)
    if len(local) != 2:
        return FALLBACK, empty, 0.0, 0.0, 0, 0
    ax, ay, bx, by = local[0, 0], local[0, 1], local[1, 0], local[1, 1]
    spent, before = -1, -1
    path = local
    if ax != bx or ay != by:
        code, path, _, spent, _, before = igp_query(ax, ay, bx, by, ci[_BUDGET],
                                                    ci[_REPLAN] != 0, ci[_SHORTCUT] != 0,
                                                    *grown)
        if code != IGP_PATH:
            return FALLBACK, empty, 0.0, 0.0, 0, 0
    ok, world, length, clearance = _check(path, local, sx, sy, gx, gy, cf, ci, ref, grown)
    if not ok:
        return FALLBACK, empty, 0.0, 0.0, 0, 0
    return DONE, world, length, clearance, spent, before
