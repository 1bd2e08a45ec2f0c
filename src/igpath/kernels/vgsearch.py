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

import numpy as np

from .compile import kernel
from .segments import BLOCKED, FREE, UNSURE, segment_verdict

__all__ = ["FOUND", "NO_PATH", "PAUSED", "GROW", "UNDECIDED", "STRAIGHT", "SearchState",
           "search"]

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

# counters[]: heap size, nodes expanded, link checks, node before the goal, started
_SIZE, _EXPANDED, _CHECKS, _LAST, _STARTED = range(5)
# Same relative tolerance as visibility.tangent_mask (kept in step by the tests).
_TANGENT_TOL = 1e-9


class SearchState:
    """The arrays one search runs in: the heap, per-node best/parent/closed, counters.

    Parameters
    ----------
    n : int
        Graph nodes.
    capacity : int
        Heap entries allocated at first (:meth:`grow` doubles it).
    """

    __slots__ = ("hf", "hg", "hn", "hp", "hl", "best", "parent", "closed", "counters")

    def __init__(self, n: int, capacity: int) -> None:
        self.hf = np.empty(capacity)
        self.hg = np.empty(capacity)
        self.hn = np.empty(capacity, dtype=np.int64)
        self.hp = np.empty(capacity, dtype=np.int64)
        self.hl = np.empty(capacity, dtype=np.bool_)
        self.best = np.full(n, np.inf)
        self.parent = np.full(n, -1, dtype=np.int64)
        self.closed = np.zeros(n, dtype=np.bool_)
        self.counters = np.zeros(5, dtype=np.int64)

    def grow(self) -> None:
        """Double the heap's capacity, keeping its entries."""
        for name in ("hf", "hg", "hn", "hp", "hl"):
            old = getattr(self, name)
            new = np.empty(2 * len(old), dtype=old.dtype)
            new[:len(old)] = old
            setattr(self, name, new)

    def arrays(self) -> tuple[np.ndarray, ...]:
        """Return the arrays in the order :func:`search` takes them."""
        return (self.hf, self.hg, self.hn, self.hp, self.hl, self.best, self.parent,
                self.closed, self.counters)


@kernel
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


@kernel
def _swap(hf, hg, hn, hp, hl, i, j):  # pragma: no cover - compiled
    hf[i], hf[j] = hf[j], hf[i]
    hg[i], hg[j] = hg[j], hg[i]
    hn[i], hn[j] = hn[j], hn[i]
    hp[i], hp[j] = hp[j], hp[i]
    hl[i], hl[j] = hl[j], hl[i]


@kernel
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


@kernel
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


@kernel
def _tangent(px, py, nodes, to_prev, to_next, i):  # pragma: no cover - compiled
    # visibility.tangent_mask for one node, in its operations.
    dx = nodes[i, 0] - px
    dy = nodes[i, 1] - py
    tol = _TANGENT_TOL * np.hypot(dx, dy)
    a = dx * to_prev[i, 1] - dy * to_prev[i, 0]
    b = dx * to_next[i, 1] - dy * to_next[i, 0]
    return not ((a > tol and b < -tol) or (a < -tol and b > tol))


@kernel
def _link_ends(sx, sy, gx, gy, nodes, to_prev, to_next, heuristic, to_goal,
               hf, hg, hn, hp, hl, counters):  # pragma: no cover - compiled
    # The goal's distances and tangent nodes; the start's links, unchecked, on the heap.
    for i in range(len(nodes)):
        heuristic[i] = np.hypot(nodes[i, 0] - gx, nodes[i, 1] - gy)
        to_goal[i] = _tangent(gx, gy, nodes, to_prev, to_next, i)
    for i in range(len(nodes)):
        if _tangent(sx, sy, nodes, to_prev, to_next, i):
            g0 = np.hypot(nodes[i, 0] - sx, nodes[i, 1] - sy)
            _push(hf, hg, hn, hp, hl, counters, g0 + heuristic[i], g0, i, -1, True)


@kernel
def _expand(node, g, heuristic, to_goal, ptr, dst, weight, hf, hg, hn, hp, hl, best, closed,
            counters):  # pragma: no cover - compiled
    goal_node = len(heuristic)
    if to_goal[node]:
        total = g + heuristic[node]
        _push(hf, hg, hn, hp, hl, counters, total, total, goal_node, node, True)
    for e in range(ptr[node], ptr[node + 1]):
        nb = dst[e]
        if closed[nb]:
            continue
        ng = g + weight[e]
        if ng < best[nb]:
            best[nb] = ng
            _push(hf, hg, hn, hp, hl, counters, ng + heuristic[nb], ng, nb, node, False)


@kernel
def search(sx, sy, gx, gy, nodes, to_prev, to_next, heuristic, to_goal, ptr, dst, weight,
           xs, ys, offsets, boxes, certified, grid, cell_start, cell_items,
           hf, hg, hn, hp, hl, best, parent, closed, counters, chunk, room
           ):  # pragma: no cover - compiled
    """Run (or resume) the A* of the visibility-graph query; return a status code.

    ``heuristic`` and ``to_goal`` are filled on the first call (distance to the goal, the
    goal's tangent nodes). ``room``: pushes one expansion may need (the largest degree + 1).
    """
    pack = (xs, ys, offsets, boxes, certified, grid, cell_start, cell_items)
    if counters[_STARTED] == 0:
        if len(hf) < len(nodes) + room:  # the start's links must fit (no bounds checks)
            return GROW
        counters[_STARTED] = 1
        counters[_CHECKS] = 1
        verdict = segment_verdict(sx, sy, gx, gy, *pack)
        if verdict != BLOCKED:
            return STRAIGHT if verdict == FREE else UNDECIDED
        _link_ends(sx, sy, gx, gy, nodes, to_prev, to_next, heuristic, to_goal,
                   hf, hg, hn, hp, hl, counters)
    stop = counters[_EXPANDED] + chunk
    while counters[_SIZE] > 0:
        if len(hf) - counters[_SIZE] < room:
            return GROW
        if counters[_EXPANDED] >= stop:
            return PAUSED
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
        _expand(node, g, heuristic, to_goal, ptr, dst, weight, hf, hg, hn, hp, hl, best,
                closed, counters)
    return NO_PATH


def capacity_for(n: int) -> int:
    """Return a first heap capacity for a graph of ``n`` nodes (it grows when needed)."""
    return max(64, 4 * n)

