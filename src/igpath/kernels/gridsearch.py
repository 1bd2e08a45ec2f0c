"""The grid A* of ``astar`` compiled: the same search as the Python loop, step for step.

:func:`igpath.planning.astar._search` is the reference and the fallback. This kernel runs
the same A* over the same padded flat grid (a blocked border one cell wide, so no bounds
checks): the same costs (``res`` straight, ``res·√2`` diagonal, no corner cutting), the same
octile heuristic with the same float operations, the same virtual goal node, and heap
entries ordered as Python orders the tuples ``(f, −g, cell)`` (the virtual goal is cell −1).
Every entry is pushed at most once (a push needs a strictly smaller cost), so the order is
strict and total: the entries are popped in the same order whatever the heap's layout, and
the path, its cells, its length and the ``expanded`` count are those of the Python loop.

The state lives in caller-owned arrays (:class:`GridState`, kept by the planner between
queries and cleared cell by cell after each one, so a query costs what it expands, not the
grid's area). A search pauses every ``chunk`` expansions, for the caller's deadline, or
asks for a bigger heap, and resumes where it stopped.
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

    __slots__ = ("hf", "hg", "hc", "g", "parent", "closed", "touched", "counters",
                 "goal_cost")

    def __init__(self, cells: int, capacity: int = 1024) -> None:
        self.hf = np.empty(capacity)
        self.hg = np.empty(capacity)  # −g, as the Python heap stores it
        self.hc = np.empty(capacity, dtype=np.int64)
        self.g = np.full(cells, np.inf)
        self.parent = np.full(cells, -1, dtype=np.int32)
        self.closed = np.zeros(cells, dtype=np.uint8)
        # Cells given a cost (each once): what to clear after the query.
        self.touched = np.empty(capacity, dtype=np.int64)
        self.counters = np.zeros(_COUNTERS, dtype=np.int64)
        self.goal_cost = np.full(1, np.inf)

    def grow(self) -> None:
        """Double the heap's and the touched list's capacity, keeping their entries."""
        for name in ("hf", "hg", "hc", "touched"):
            old = getattr(self, name)
            new = np.empty(2 * len(old), dtype=old.dtype)
            new[:len(old)] = old
            setattr(self, name, new)

    def arrays(self) -> tuple[np.ndarray, ...]:
        """Return the arrays in the order :func:`search` and :func:`clear` take them."""
        return (self.hf, self.hg, self.hc, self.g, self.parent, self.closed, self.touched,
                self.counters, self.goal_cost)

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
def _push(hf, hg, hc, counters, f, neg_g, cell):  # pragma: no cover - compiled
    # Sift up with a hole: parents move down until the new entry's place is found.
    i = counters[_SIZE]
    counters[_SIZE] = i + 1
    while i > 0:
        up = (i - 1) >> 1
        if not _before(f, neg_g, cell, hf[up], hg[up], hc[up]):
            break
        hf[i], hg[i], hc[i] = hf[up], hg[up], hc[up]
        i = up
    hf[i], hg[i], hc[i] = f, neg_g, cell


@kernel
def _pop(hf, hg, hc, counters):  # pragma: no cover - compiled
    # Remove the least entry and return it; the last entry sifts down from the root.
    top_f, top_g, top_c = hf[0], hg[0], hc[0]
    last = counters[_SIZE] - 1
    counters[_SIZE] = last
    f, neg_g, cell = hf[last], hg[last], hc[last]
    i = 0
    while True:
        child = 2 * i + 1
        if child >= last:
            break
        if child + 1 < last and _before(hf[child + 1], hg[child + 1], hc[child + 1],
                                        hf[child], hg[child], hc[child]):
            child += 1
        if not _before(hf[child], hg[child], hc[child], f, neg_g, cell):
            break
        hf[i], hg[i], hc[i] = hf[child], hg[child], hc[child]
        i = child
    if last > 0:
        hf[i], hg[i], hc[i] = f, neg_g, cell
    return top_f, top_g, top_c


@kernel
def _h(i, width, goal_r, goal_c, res, k):  # pragma: no cover - compiled
    # astar._octile_heuristic: res·(dr + dc) + k·min(dr, dc) to the nearest target cell.
    r = i // width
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
def _relax(j, gj, i, g, parent, touched, counters, hf, hg, hc, width, goal_r, goal_c, res,
           k):  # pragma: no cover - compiled
    if gj < g[j]:
        if g[j] == np.inf:
            touched[counters[_TOUCHED]] = j
            counters[_TOUCHED] += 1
        g[j] = gj
        parent[j] = i
        _push(hf, hg, hc, counters, gj + _h(j, width, goal_r, goal_c, res, k), -gj, j)


@kernel
def _seed(flat_sources, source_cost, g, parent, touched, counters, hf, hg, hc, width,
          goal_r, goal_c, res, k):  # pragma: no cover - compiled
    for s in range(len(flat_sources)):
        _relax(flat_sources[s], source_cost[s], -1, g, parent, touched, counters, hf, hg, hc,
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
           hf, hg, hc, g, parent, closed, touched, counters, goal_cost, chunk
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
        _seed(sources, source_cost, g, parent, touched, counters, hf, hg, hc, width,
              goal_r, goal_c, res, k)
    stop = counters[_EXPANDED] + chunk
    while counters[_SIZE] > 0:
        if len(hf) - counters[_SIZE] < _ROOM or len(touched) - counters[_TOUCHED] < _ROOM:
            return GROW
        if counters[_EXPANDED] >= stop:
            return PAUSED
        _, neg_g, i = _pop(hf, hg, hc, counters)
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
                    _push(hf, hg, hc, counters, total, -total, -1)
                break
        for d in (1, -1, width, -width):
            j = i + d
            if flat[j] or closed[j]:
                continue
            _relax(j, gi + res, i, g, parent, touched, counters, hf, hg, hc, width,
                   goal_r, goal_c, res, k)
        for d, a, b in ((width + 1, 1, width), (width - 1, -1, width),
                        (-width + 1, 1, -width), (-width - 1, -1, -width)):
            j = i + d
            if flat[j] or closed[j] or flat[i + a] or flat[i + b]:
                continue
            _relax(j, gi + diag, i, g, parent, touched, counters, hf, hg, hc, width,
                   goal_r, goal_c, res, k)
    return NO_PATH if counters[_GOAL_PARENT] < 0 else FOUND


@kernel
def clear(hf, hg, hc, g, parent, closed, touched, counters, goal_cost
          ):  # pragma: no cover - compiled
    """Reset the state for the next query: only the cells this one touched."""
    for n in range(counters[_TOUCHED]):
        cell = touched[n]
        g[cell] = np.inf
        parent[cell] = -1
        closed[cell] = 0
    counters[:] = 0
    goal_cost[0] = np.inf
