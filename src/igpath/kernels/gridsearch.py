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
2**53). Stale entries stay on the heap, as in Python: a cell reached again at a lower cost
whose f rounds to the same value pops its *older* entry first (the −g tie-break), and is
expanded with that entry's cost, so a decrease-key heap would not give the same search.
The loop lives in one function: numba counts the references to every array handed to a
helper with an atomic operation, and with a helper per step those took over half the time
(the helpers left take scalars, or few arrays). The state lives in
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
def _before(f1, g1, c1, f2, g2, c2):  # pragma: no cover - compiled
    # Python's tuple order on (f, −g, cell). Scalars only: no array, no reference count.
    return f1 < f2 or (f1 == f2 and (g1 < g2 or (g1 == g2 and c1 < c2)))


@kernel
def _octile(r, c, goal_r, goal_c, res, k):  # pragma: no cover - compiled
    # astar._octile_heuristic: res·(dr + dc) + k·min(dr, dc) from cell (r, c) of the padded
    # grid to the nearest target cell.
    h = np.inf
    for t in range(len(goal_r)):
        dr, dc = abs(r - goal_r[t]), abs(c - goal_c[t])
        v = res * (dr + dc) + k * (dr if dr < dc else dc)
        if v < h:
            h = v
    return h


@kernel
def _seed(sources, source_cost, width, goal_r, goal_c, res, k, g, parent, touched, counters,
          pend):  # pragma: no cover - compiled
    # The sources' entries into ``pend``; returns how many.
    n = 0
    for s in range(len(sources)):
        j, gj = sources[s], source_cost[s]
        if gj < g[j]:
            if g[j] == np.inf:
                touched[counters[_TOUCHED]] = j
                counters[_TOUCHED] += 1
            g[j] = gj
            parent[j] = -1
            pend[n, 0] = gj + _octile(j // width, j % width, goal_r, goal_c, res, k)
            pend[n, 1], pend[n, 2] = -gj, j
            n += 1
    return n


@kernel
def _heap_push(hp, size, f, ng, cell):  # pragma: no cover - compiled
    # A 4-ary heap, sift up with a hole; returns the new size.
    i = size
    while i > 0:
        up = (i - 1) >> 2
        uf, ug, uc = hp[up, 0], hp[up, 1], hp[up, 2]
        if not _before(f, ng, cell, uf, ug, uc):
            break
        hp[i, 0], hp[i, 1], hp[i, 2] = uf, ug, uc
        i = up
    hp[i, 0], hp[i, 1], hp[i, 2] = f, ng, cell
    return size + 1


@kernel
def _heap_pop(hp, size):  # pragma: no cover - compiled
    # The least entry's −g and cell; the last entry sifts down from the root.
    neg_g, top = hp[0, 1], hp[0, 2]
    size -= 1
    f, ng, cell = hp[size, 0], hp[size, 1], hp[size, 2]
    i = 0
    while True:
        first = 4 * i + 1
        if first >= size:
            break
        best = first
        bf, bg, bc = hp[first, 0], hp[first, 1], hp[first, 2]
        for child in range(first + 1, min(first + 4, size)):
            cf, cg, cc = hp[child, 0], hp[child, 1], hp[child, 2]
            if _before(cf, cg, cc, bf, bg, bc):
                best, bf, bg, bc = child, cf, cg, cc
        if not _before(bf, bg, bc, f, ng, cell):
            break
        hp[i, 0], hp[i, 1], hp[i, 2] = bf, bg, bc
        i = best
    if size > 0:
        hp[i, 0], hp[i, 1], hp[i, 2] = f, ng, cell
    return neg_g, int(top), size


@kernel
def _at_target(i, gi, targets, target_extra, goal_cost, counters, pend
               ):  # pragma: no cover - compiled
    # Cell i is a target: the virtual goal's entry, if it is cheaper; returns entries made.
    for t in range(len(targets)):
        if targets[t] == i:
            total = gi + target_extra[t]
            if total < goal_cost[0]:
                goal_cost[0] = total
                counters[_GOAL_PARENT] = i
                pend[0, 0], pend[0, 1], pend[0, 2] = total, -total, -1
                return 1
            return 0
    return 0


@kernel
def search(flat, width, sources, source_cost, targets, target_extra, res, diag, k,
           hp, g, parent, closed, touched, counters, goal_cost, chunk
           ):  # pragma: no cover - compiled
    """Run (or resume) the grid A* of ``astar``; return a status code.

    ``flat``: the padded grid (nonzero = blocked); ``targets``/``target_extra``: the goal's
    cells and their distance to the goal point; ``k = (√2 − 2)·res``.

    The expansion is written out here, not in a helper: see the module's notes.
    """
    goal_r = targets // width
    goal_c = targets - goal_r * width
    # Entries made by one expansion (eight neighbours and the virtual goal), or the seeds,
    # pushed together at the top of the loop: the heap's order is strict, so pushing them in
    # any order pops them in the same order.
    pend = np.empty((max(_ROOM, len(sources)), 3))
    n_pend = 0
    if counters[_STARTED] == 0:
        counters[_STARTED] = 1
        counters[_GOAL_PARENT] = -1
        goal_cost[0] = np.inf
        n_pend = _seed(sources, source_cost, width, goal_r, goal_c, res, k, g, parent,
                       touched, counters, pend)
    size, expanded, n_touched = counters[_SIZE], counters[_EXPANDED], counters[_TOUCHED]
    stop = expanded + chunk
    code = NO_PATH
    while True:
        for q in range(n_pend):
            size = _heap_push(hp, size, pend[q, 0], pend[q, 1], pend[q, 2])
        n_pend = 0
        if size == 0:
            code = NO_PATH if counters[_GOAL_PARENT] < 0 else FOUND
            break
        if len(hp) - size < _ROOM or len(touched) - n_touched < _ROOM:
            code = GROW
            break
        if expanded >= stop:
            code = PAUSED
            break
        neg_g, i, size = _heap_pop(hp, size)
        if i < 0:  # the virtual goal
            code = FOUND
            break
        if closed[i]:
            continue
        closed[i] = 1
        gi = -neg_g
        expanded += 1
        n_pend = _at_target(i, gi, targets, target_extra, goal_cost, counters, pend)
        # The neighbours reached more cheaply: straight moves, then diagonals, which need
        # both cells they pass between free (no corner cutting).
        r0, c0 = i // width, i % width
        for m in range(8):
            dr = (0, 0, 1, -1, 1, 1, -1, -1)[m]
            dc = (1, -1, 0, 0, 1, -1, 1, -1)[m]
            j = i + dr * width + dc
            if flat[j] or closed[j] or (m >= 4 and (flat[i + dc] or flat[i + dr * width])):
                continue
            gj = gi + (diag if m >= 4 else res)
            if gj < g[j]:
                if g[j] == np.inf:
                    touched[n_touched] = j
                    n_touched += 1
                g[j] = gj
                parent[j] = i
                h = _octile(r0 + dr, c0 + dc, goal_r, goal_c, res, k)
                pend[n_pend, 0], pend[n_pend, 1], pend[n_pend, 2] = gj + h, -gj, j
                n_pend += 1
    counters[_SIZE], counters[_EXPANDED], counters[_TOUCHED] = size, expanded, n_touched
    return code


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
