"""The visibility-graph query compiled: link the end points to the graph, then A*.

The same search as :meth:`igpath.planning.visgraph.VisibilityGraphPlanner.query` (its
Python loop is the reference and the fallback): the start and goal are linked to the nodes
where the line from them is tangent (:func:`igpath.planning.visibility.tangent_mask`, the
same float operations), each link is checked when A* pops it, and heap entries are ordered
as Python orders the tuples ``(f, g, node, parent, lazy)``. A strict total order pops the
same entries in the same order whatever the heap's layout, so the path, its length and the
statuses are those of the Python loop. A link check the certified kernel cannot decide
(:func:`igpath.kernels.segments.segment_verdict` says UNSURE) stops the search with
:data:`UNDECIDED`, and the caller runs the Python loop, which asks GEOS.

The search state lives in caller-owned arrays (:class:`SearchState`), so a search can pause
(every ``chunk`` expansions, for the caller's deadline) or ask for a bigger heap, and then
resume where it stopped.

numba's cache keys on this file only: after changing the kernels of ``segments.py`` that
this module calls, touch this file too (or clear the cache), or stale code is loaded.
"""

from __future__ import annotations

import math

import numpy as np

from .compile import kernel, leaf_kernel
from .segments import BLOCKED, FREE, UNSURE, segment_verdict

__all__ = ["FOUND", "NO_PATH", "PAUSED", "GROW", "UNDECIDED", "STRAIGHT", "SearchState",
           "search", "search_path", "walk_path"]

FOUND = 0
NO_PATH = 1
#: ``chunk`` expansions done: check the deadline, then call again.
PAUSED = 2
#: The heap may overflow on the next expansion: enlarge it (:meth:`SearchState.grow`).
GROW = 3
#: A link check was too close to call for the certified kernel: use the exact loop.
UNDECIDED = 4
#: start–goal is free: the path is the straight leg.
STRAIGHT = 5

# counters[]: heap size, nodes expanded, link checks, node before the goal, started,
# pending start links
_SIZE, _EXPANDED, _CHECKS, _LAST, _STARTED, _PENDING = range(6)
_COUNTERS = 6
# Same relative tolerance as visibility.tangent_mask (kept in step by the tests), and the
# bounds of its tolerance 1e-9 hypot(dx, dy) from max(|dx|, |dy|), with a wide margin.
_TANGENT_TOL = 1e-9
_TOL_BELOW = 0.999e-9
_TOL_ABOVE = 1.415e-9
# Relative margin making the sqrt estimate of a start link's f a certain lower bound of the
# exact f (np.hypot and the additions each round by an ulp or so).
_LOWER = 1.0 - 1e-12


class SearchState:
    """The arrays one search runs in: the heap, per-node best/parent/closed, counters.

    Parameters
    ----------
    n : int
        Graph nodes.
    capacity : int
        Heap entries allocated at first (:meth:`grow` doubles it).
    """

    __slots__ = ("hf", "hg", "hn", "hp", "hl", "best", "parent", "closed", "heuristic",
                 "plo", "pnode", "counters", "_arrays")

    def __init__(self, n: int, capacity: int) -> None:
        # Three blocks cut into the arrays: one allocation per dtype, not twelve (a query's
        # set-up costs microseconds, and these were a good part of them).
        c = capacity
        floats = np.empty(2 * c + 3 * n)
        ints = np.empty(2 * c + 2 * n + _COUNTERS, dtype=np.int64)
        flags = np.empty(c + n, dtype=np.bool_)
        self.hf, self.hg = floats[:c], floats[c:2 * c]
        self.best = floats[2 * c:2 * c + n]
        self.heuristic = floats[2 * c + n:2 * c + 2 * n]  # distance to the goal, -1 until needed
        self.plo = floats[2 * c + 2 * n:]  # the start's links not yet on the heap: f's bound
        self.hn, self.hp = ints[:c], ints[c:2 * c]
        self.parent = ints[2 * c:2 * c + n]
        self.pnode = ints[2 * c + n:2 * c + 2 * n]
        self.counters = ints[2 * c + 2 * n:]
        self.hl, self.closed = flags[:c], flags[c:]
        self.counters.fill(0)  # not started: search() fills the per-node arrays first
        self._arrays = self._collect()

    def reset(self) -> None:
        """Make the state a fresh one again, for the next query (the heap keeps its size)."""
        self.counters.fill(0)

    def grow(self) -> None:
        """Double the heap's capacity, keeping its entries."""
        for name in ("hf", "hg", "hn", "hp", "hl"):
            old = getattr(self, name)
            new = np.empty(2 * len(old), dtype=old.dtype)
            new[:len(old)] = old
            setattr(self, name, new)
        self._arrays = self._collect()

    def arrays(self) -> tuple[np.ndarray, ...]:
        """Return the arrays in the order :func:`search` takes them."""
        return self._arrays

    def _collect(self) -> tuple[np.ndarray, ...]:
        return (self.hf, self.hg, self.hn, self.hp, self.hl, self.best, self.parent,
                self.closed, self.heuristic, self.plo, self.pnode, self.counters)


@leaf_kernel
def _less(hf, hg, hn, hp, hl, i, j):  # pragma: no cover - compiled
    # Python's tuple order on (f, g, node, parent, lazy).
    if hf[i] != hf[j]:
        return hf[i] < hf[j]
    if hg[i] != hg[j]:
        return hg[i] < hg[j]
    if hn[i] != hn[j]:
        return hn[i] < hn[j]
    if hp[i] != hp[j]:
        return hp[i] < hp[j]
    return (not hl[i]) and hl[j]


@leaf_kernel
def _swap(hf, hg, hn, hp, hl, i, j):  # pragma: no cover - compiled
    hf[i], hf[j] = hf[j], hf[i]
    hg[i], hg[j] = hg[j], hg[i]
    hn[i], hn[j] = hn[j], hn[i]
    hp[i], hp[j] = hp[j], hp[i]
    hl[i], hl[j] = hl[j], hl[i]


@leaf_kernel
def _push(hf, hg, hn, hp, hl, counters, f, g, node, parent, lazy):  # pragma: no cover
    i = counters[_SIZE]
    hf[i], hg[i], hn[i], hp[i], hl[i] = f, g, node, parent, lazy
    counters[_SIZE] = i + 1
    while i > 0:
        up = (i - 1) >> 1
        if not _less(hf, hg, hn, hp, hl, i, up):
            break
        _swap(hf, hg, hn, hp, hl, i, up)
        i = up


@leaf_kernel
def _pop(hf, hg, hn, hp, hl, counters):  # pragma: no cover - compiled
    # Move the least entry to the slot just past the heap, and return that slot.
    last = counters[_SIZE] - 1
    _swap(hf, hg, hn, hp, hl, 0, last)
    counters[_SIZE] = last
    i = 0
    while True:
        child = 2 * i + 1
        if child >= last:
            break
        if child + 1 < last and _less(hf, hg, hn, hp, hl, child + 1, child):
            child += 1
        if not _less(hf, hg, hn, hp, hl, child, i):
            break
        _swap(hf, hg, hn, hp, hl, i, child)
        i = child
    return last


@leaf_kernel
def _tangent(px, py, nodes, to_prev, to_next, i):  # pragma: no cover - compiled
    # visibility.tangent_mask for one node: the same decision, with np.hypot (slow) only
    # where the cheap bounds of its tolerance cannot settle it.
    dx = nodes[i, 0] - px
    dy = nodes[i, 1] - py
    a = dx * to_prev[i, 1] - dy * to_prev[i, 0]
    b = dx * to_next[i, 1] - dy * to_next[i, 0]
    if not ((a > 0.0 and b < 0.0) or (a < 0.0 and b > 0.0)):
        return True  # the neighbours on one closed side: no tolerance can make it a cut
    m = min(abs(a), abs(b))
    big = max(abs(dx), abs(dy))
    if m > _TOL_ABOVE * big:
        return False
    if m <= _TOL_BELOW * big:
        return True
    tol = _TANGENT_TOL * np.hypot(dx, dy)
    return not ((a > tol and b < -tol) or (a < -tol and b > tol))


@leaf_kernel
def _h(i, nodes, gx, gy, heuristic):  # pragma: no cover - compiled
    # The distance from node i to the goal, computed once per query when first needed.
    v = heuristic[i]
    if v < 0.0:
        v = np.hypot(nodes[i, 0] - gx, nodes[i, 1] - gy)
        heuristic[i] = v
    return v


@leaf_kernel
def _pending_push(plo, pnode, counters, lo, node):  # pragma: no cover - compiled
    i = counters[_PENDING]
    plo[i], pnode[i] = lo, node
    counters[_PENDING] = i + 1
    while i > 0:
        up = (i - 1) >> 1
        if plo[up] <= plo[i]:
            break
        plo[i], plo[up] = plo[up], plo[i]
        pnode[i], pnode[up] = pnode[up], pnode[i]
        i = up


@leaf_kernel
def _pending_pop(plo, pnode, counters):  # pragma: no cover - compiled
    last = counters[_PENDING] - 1
    node = pnode[0]
    plo[0], pnode[0] = plo[last], pnode[last]
    counters[_PENDING] = last
    i = 0
    while True:
        child = 2 * i + 1
        if child >= last:
            break
        if child + 1 < last and plo[child + 1] < plo[child]:
            child += 1
        if plo[i] <= plo[child]:
            break
        plo[i], plo[child] = plo[child], plo[i]
        pnode[i], pnode[child] = pnode[child], pnode[i]
        i = child
    return node


@leaf_kernel
def _link_start(sx, sy, gx, gy, nodes, to_prev, to_next, plo, pnode, counters
                ):  # pragma: no cover - compiled
    # The start's tangent nodes, keyed by a certain lower bound of their f (sqrt, not
    # np.hypot): their exact entries go on the heap only when one could be the least.
    for i in range(len(nodes)):
        if _tangent(sx, sy, nodes, to_prev, to_next, i):
            ax, ay = nodes[i, 0] - sx, nodes[i, 1] - sy
            bx, by = nodes[i, 0] - gx, nodes[i, 1] - gy
            lo = (math.sqrt(ax * ax + ay * ay) + math.sqrt(bx * bx + by * by)) * _LOWER
            _pending_push(plo, pnode, counters, lo if math.isfinite(lo) else 0.0, i)


@leaf_kernel
def _release(sx, sy, gx, gy, nodes, hf, hg, hn, hp, hl, heuristic, plo, pnode, counters
             ):  # pragma: no cover - compiled
    # Put the start's links on the heap while one may precede the heap's least entry: every
    # link left pending then has f >= its bound > that entry's f, so it cannot come first.
    while counters[_PENDING] > 0 and (counters[_SIZE] == 0 or plo[0] <= hf[0]):
        i = _pending_pop(plo, pnode, counters)
        g0 = np.hypot(nodes[i, 0] - sx, nodes[i, 1] - sy)
        _push(hf, hg, hn, hp, hl, counters, g0 + _h(i, nodes, gx, gy, heuristic), g0, i, -1,
              True)


@leaf_kernel
def _expand(node, g, gx, gy, nodes, to_prev, to_next, heuristic, ptr, dst, weight,
            hf, hg, hn, hp, hl, best, closed, counters):  # pragma: no cover - compiled
    goal_node = len(nodes)
    if _tangent(gx, gy, nodes, to_prev, to_next, node):  # the node sees the goal tangentially
        total = g + _h(node, nodes, gx, gy, heuristic)
        _push(hf, hg, hn, hp, hl, counters, total, total, goal_node, node, True)
    for e in range(ptr[node], ptr[node + 1]):
        nb = dst[e]
        if closed[nb]:
            continue
        ng = g + weight[e]
        if ng < best[nb]:
            best[nb] = ng
            _push(hf, hg, hn, hp, hl, counters, ng + _h(nb, nodes, gx, gy, heuristic), ng, nb,
                  node, False)


@leaf_kernel
def search(sx, sy, gx, gy, nodes, to_prev, to_next, ptr, dst, weight,
           xs, ys, offsets, boxes, certified, grid, cell_start, cell_items,
           hf, hg, hn, hp, hl, best, parent, closed, heuristic, plo, pnode, counters,
           chunk, room):  # pragma: no cover - compiled
    """Run (or resume) the A* of the visibility-graph query; return a status code.

    ``room``: pushes one expansion may need (the largest degree + 1).
    """
    pack = (xs, ys, offsets, boxes, certified, grid, cell_start, cell_items)
    if counters[_STARTED] == 0:
        counters[_STARTED] = 1
        for i in range(len(best)):  # a fresh (or reset) state: nothing reached yet
            best[i] = np.inf
            heuristic[i] = -1.0
            parent[i] = -1
            closed[i] = False
        counters[_CHECKS] = 1
        verdict = segment_verdict(sx, sy, gx, gy, *pack)
        if verdict != BLOCKED:
            return STRAIGHT if verdict == FREE else UNDECIDED
        _link_start(sx, sy, gx, gy, nodes, to_prev, to_next, plo, pnode, counters)
    stop = counters[_EXPANDED] + chunk
    while counters[_SIZE] + counters[_PENDING] > 0:
        # Room for this expansion and for every pending start link (no bounds checks).
        if len(hf) - counters[_SIZE] < room + counters[_PENDING]:
            return GROW
        if counters[_EXPANDED] >= stop:
            return PAUSED
        _release(sx, sy, gx, gy, nodes, hf, hg, hn, hp, hl, heuristic, plo, pnode, counters)
        top = _pop(hf, hg, hn, hp, hl, counters)
        g, node, via = hg[top], hn[top], hp[top]
        goal = node == len(nodes)
        if not goal and closed[node]:
            continue
        if hl[top]:  # an unchecked link: start -> node, or via -> goal
            counters[_CHECKS] += 1
            if via < 0:
                verdict = segment_verdict(sx, sy, nodes[node, 0], nodes[node, 1], *pack)
            else:
                verdict = segment_verdict(nodes[via, 0], nodes[via, 1], gx, gy, *pack)
            if verdict != FREE:
                if verdict == UNSURE:
                    return UNDECIDED
                continue
        if goal:
            counters[_LAST] = via
            return FOUND
        closed[node] = True
        parent[node] = via
        counters[_EXPANDED] += 1
        _expand(node, g, gx, gy, nodes, to_prev, to_next, heuristic, ptr, dst, weight,
                hf, hg, hn, hp, hl, best, closed, counters)
    return NO_PATH


@kernel
def walk_path(sx, sy, gx, gy, nodes, parent, last):  # pragma: no cover - compiled
    """Return the path the search found: start, the nodes back from ``last`` reversed, goal."""
    count = 0
    node = last
    while node >= 0:
        count += 1
        node = parent[node]
    path = np.empty((count + 2, 2))
    path[0, 0], path[0, 1] = sx, sy
    node = last
    for k in range(count, 0, -1):
        path[k, 0], path[k, 1] = nodes[node, 0], nodes[node, 1]
        node = parent[node]
    path[count + 1, 0], path[count + 1, 1] = gx, gy
    return path


@kernel
def search_path(sx, sy, gx, gy, nodes, to_prev, to_next, ptr, dst, weight,
                xs, ys, offsets, boxes, certified, grid, cell_start, cell_items,
                hf, hg, hn, hp, hl, best, parent, closed, heuristic, plo, pnode, counters,
                chunk, room):  # pragma: no cover - compiled
    """Return :func:`search`'s code and, when it ends with a path, the path: one call.

    The path is the straight leg (STRAIGHT) or :func:`walk_path`'s (FOUND); empty else.
    """
    code = search(sx, sy, gx, gy, nodes, to_prev, to_next, ptr, dst, weight, xs, ys,
                  offsets, boxes, certified, grid, cell_start, cell_items, hf, hg, hn, hp,
                  hl, best, parent, closed, heuristic, plo, pnode, counters, chunk, room)
    if code == FOUND:
        return code, walk_path(sx, sy, gx, gy, nodes, parent, counters[_LAST])
    path = np.empty((2 if code == STRAIGHT else 0, 2))
    if code == STRAIGHT:
        path[0, 0], path[0, 1], path[1, 0], path[1, 1] = sx, sy, gx, gy
    return code, path


def capacity_for(n: int) -> int:
    """Return a first heap capacity for a graph of ``n`` nodes (it grows when needed)."""
    return max(64, 4 * n)

