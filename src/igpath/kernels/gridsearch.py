"""The grid A* of ``astar`` compiled: the same search as the Python loop, step for step.

:func:`igpath.planning.astar._search` is the reference and the fallback. This kernel runs
the same A* over the same padded flat grid (a blocked border one cell wide, so no bounds
checks): the same costs (``res`` straight, ``res·√2`` diagonal, no corner cutting), the same
octile heuristic with the same float operations, the same virtual goal node, and heap
entries ordered as Python orders the tuples ``(f, −g, cell)`` (the virtual goal is cell −1).
Every entry is pushed at most once (a push needs a strictly smaller cost), so the order is
strict and total: the entries are popped in the same order whatever the heap's layout, and
the path, its cells, its length and the ``expanded`` count are those of the Python loop.

The heap is 4-ary, each entry three adjacent float64 (f, −g, and the cell, exact below
2**53), which measured ~1.4x faster than three separate arrays in a binary heap. Stale
entries stay on it, as in Python: a cell reached again at a lower cost whose f rounds to
the same value pops its *older* entry first (the −g tie-break), and is expanded with that
entry's cost, so a decrease-key heap would not give the same search. The state lives in
caller-owned arrays (:class:`GridState`, kept by the planner between queries and cleared
cell by cell after each one, so a query costs what it expands, not the grid's area). A
search pauses every ``chunk`` expansions, for the caller's deadline, or asks for a bigger
heap, and resumes where it stopped.
"""

from __future__ import annotations

import numpy as np

from .compile import kernel

__all__ = ["FOUND", "NO_PATH", "PAUSED", "GROW", "GridState", "search", "clear"]

FOUND = 0
NO_PATH = 1
#: ``chunk`` expansions done: check the deadline, then call again.
PAUSED = 2
#: The heap may overflow on the next expansion: enlarge it (:meth:`GridState.grow`).
GROW = 3

# counters[]: heap size, cells expanded, cells touched, started, the goal's cell
_SIZE, _EXPANDED, _TOUCHED, _STARTED, _GOAL_PARENT = range(5)
_COUNTERS = 5
# Pushes one expansion may make: eight neighbours and the virtual goal.
_ROOM = 9


class GridState:
    """The arrays one grid search runs in, reused by every query of a planner.

    Per cell: the cost (float64), the parent (int32) and the closed mark; the heap and the
    list of cells given a cost grow as needed.

    Parameters
    ----------
    cells : int
        Cells of the padded flat grid.
    capacity : int
        Heap entries (and touched cells) allocated at first (:meth:`grow` doubles them).
    """

    __slots__ = ("heap", "g", "parent", "closed", "touched", "counters", "goal_cost")

    def __init__(self, cells: int, capacity: int = 1024) -> None:
        # Heap entries (f, −g, cell) side by side, as the Python heap's tuples: the cell as a
        # float64 is exact (cells < 2**53) and orders as the int does.
        self.heap = np.empty((capacity, 3))
        self.g = np.full(cells, np.inf)
        self.parent = np.full(cells, -1, dtype=np.int32)
        self.closed = np.zeros(cells, dtype=np.uint8)
        # Cells given a cost (each once): what to clear after the query.
        self.touched = np.empty(capacity, dtype=np.int64)
        self.counters = np.zeros(_COUNTERS, dtype=np.int64)
        self.goal_cost = np.full(1, np.inf)

    def grow(self) -> None:
        """Double the heap's and the touched list's capacity, keeping their entries."""
        for name in ("heap", "touched"):
            old = getattr(self, name)
            new = np.empty((2 * len(old), *old.shape[1:]), dtype=old.dtype)
            new[:len(old)] = old
            setattr(self, name, new)

    def arrays(self) -> tuple[np.ndarray, ...]:
        """Return the arrays in the order :func:`search` and :func:`clear` take them."""
        return (self.heap, self.g, self.parent, self.closed, self.touched, self.counters,
                self.goal_cost)

    @property
    def expanded(self) -> int:
        """Cells expanded so far in this query."""
        return int(self.counters[_EXPANDED])

    def route(self) -> np.ndarray:
        """Return the cells from a source to the goal's cell, after :data:`FOUND`."""
        return _route(self.parent, int(self.counters[_GOAL_PARENT]))


@kernel
def _before(f1, g1, c1, f2, g2, c2):  # pragma: no cover - compiled
    # Python's tuple order on (f, −g, cell).
    if f1 != f2:
        return f1 < f2
    if g1 != g2:
        return g1 < g2
    return c1 < c2


@kernel
def _push(hp, counters, f, neg_g, cell):  # pragma: no cover - compiled
    # Sift up with a hole (a 4-ary heap): parents move down until the entry's place is found.
    i = counters[_SIZE]
    counters[_SIZE] = i + 1
    while i > 0:
        up = (i - 1) >> 2
        if not _before(f, neg_g, cell, hp[up, 0], hp[up, 1], hp[up, 2]):
            break
        hp[i, 0], hp[i, 1], hp[i, 2] = hp[up, 0], hp[up, 1], hp[up, 2]
        i = up
    hp[i, 0], hp[i, 1], hp[i, 2] = f, neg_g, cell


@kernel
def _pop(hp, counters):  # pragma: no cover - compiled
    # Remove the least entry and return it; the last entry sifts down from the root.
    top_f, top_g, top_c = hp[0, 0], hp[0, 1], hp[0, 2]
    last = counters[_SIZE] - 1
    counters[_SIZE] = last
    f, neg_g, cell = hp[last, 0], hp[last, 1], hp[last, 2]
    i = 0
    while True:
        first = 4 * i + 1
        if first >= last:
            break
        best = first
        for child in range(first + 1, min(first + 4, last)):
            if _before(hp[child, 0], hp[child, 1], hp[child, 2],
                       hp[best, 0], hp[best, 1], hp[best, 2]):
                best = child
        if not _before(hp[best, 0], hp[best, 1], hp[best, 2], f, neg_g, cell):
            break
        hp[i, 0], hp[i, 1], hp[i, 2] = hp[best, 0], hp[best, 1], hp[best, 2]
        i = best
    if last > 0:
        hp[i, 0], hp[i, 1], hp[i, 2] = f, neg_g, cell
    return top_f, top_g, int(top_c)


@kernel
def _h(i, width, goal_r, goal_c, res, k):  # pragma: no cover - compiled
    # astar._octile_heuristic: res·(dr + dc) + k·min(dr, dc) to the nearest target cell.
    r = np.int64(np.uint64(i) // np.uint64(width))
    c = i - r * width
    best = np.inf
    for t in range(len(goal_r)):
        gr, gc = goal_r[t], goal_c[t]
        dr = r - gr if r > gr else gr - r
        dc = c - gc if c > gc else gc - c
        v = res * (dr + dc) + k * (dr if dr < dc else dc)
        if v < best:
            best = v
    return best


@kernel
def _relax(j, gj, i, g, parent, touched, counters, hp, width, goal_r, goal_c, res,
           k):  # pragma: no cover - compiled
    if gj < g[j]:
        if g[j] == np.inf:
            touched[counters[_TOUCHED]] = j
            counters[_TOUCHED] += 1
        g[j] = gj
        parent[j] = i
        _push(hp, counters, gj + _h(j, width, goal_r, goal_c, res, k), -gj, j)


@kernel
def _seed(flat_sources, source_cost, g, parent, touched, counters, hp, width,
          goal_r, goal_c, res, k):  # pragma: no cover - compiled
    for s in range(len(flat_sources)):
        _relax(flat_sources[s], source_cost[s], -1, g, parent, touched, counters, hp,
               width, goal_r, goal_c, res, k)


@kernel
def _route(parent, last):  # pragma: no cover - compiled
    n = 0
    cell = last
    while cell >= 0:
        n += 1
        cell = parent[cell]
    out = np.empty(n, dtype=np.int64)
    cell = last
    for m in range(n - 1, -1, -1):
        out[m] = cell
        cell = parent[cell]
    return out


@kernel
def search(flat, width, sources, source_cost, targets, target_extra, res, diag, k,
           hp, g, parent, closed, touched, counters, goal_cost, chunk
           ):  # pragma: no cover - compiled
    """Run (or resume) the grid A* of ``astar``; return a status code.

    ``flat``: the padded grid (nonzero = blocked); ``targets``/``target_extra``: the goal's
    cells and their distance to the goal point; ``k = (√2 − 2)·res``.
    """
    goal_r = targets // width
    goal_c = targets - goal_r * width
    if counters[_STARTED] == 0:
        counters[_STARTED] = 1
        counters[_GOAL_PARENT] = -1
        goal_cost[0] = np.inf
        _seed(sources, source_cost, g, parent, touched, counters, hp, width,
              goal_r, goal_c, res, k)
    stop = counters[_EXPANDED] + chunk
    while counters[_SIZE] > 0:
        if len(hp) - counters[_SIZE] < _ROOM or len(touched) - counters[_TOUCHED] < _ROOM:
            return GROW
        if counters[_EXPANDED] >= stop:
            return PAUSED
        _, neg_g, i = _pop(hp, counters)
        if i < 0:  # the virtual goal
            return FOUND
        if closed[i]:
            continue
        closed[i] = 1
        gi = -neg_g
        counters[_EXPANDED] += 1
        for t in range(len(targets)):
            if targets[t] == i:
                total = gi + target_extra[t]
                if total < goal_cost[0]:
                    goal_cost[0] = total
                    counters[_GOAL_PARENT] = i
                    _push(hp, counters, total, -total, -1)
                break
        for d in (1, -1, width, -width):
            j = i + d
            if flat[j] or closed[j]:
                continue
            _relax(j, gi + res, i, g, parent, touched, counters, hp, width,
                   goal_r, goal_c, res, k)
        for d, a, b in ((width + 1, 1, width), (width - 1, -1, width),
                        (-width + 1, 1, -width), (-width - 1, -1, -width)):
            j = i + d
            if flat[j] or closed[j] or flat[i + a] or flat[i + b]:
                continue
            _relax(j, gi + diag, i, g, parent, touched, counters, hp, width,
                   goal_r, goal_c, res, k)
    return NO_PATH if counters[_GOAL_PARENT] < 0 else FOUND


@kernel
def clear(hp, g, parent, closed, touched, counters, goal_cost
          ):  # pragma: no cover - compiled
    """Reset the state for the next query: only the cells this one touched."""
    for n in range(counters[_TOUCHED]):
        cell = touched[n]
        g[cell] = np.inf
        parent[cell] = -1
        closed[cell] = 0
    counters[:] = 0
    goal_cost[0] = np.inf
