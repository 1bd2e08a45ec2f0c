"""The grid A* of ``astar`` compiled: the same search as the Python loop, step for step.

:func:`igpath.planning.astar._search` is the reference and the fallback. This kernel runs
the same A* over the same padded flat grid (a blocked border one cell wide, so no bounds
checks): the same costs (``res`` straight, ``res·√2`` diagonal, no corner cutting), the same
octile heuristic with the same float operations, the same virtual goal node, and entries
ordered as Python orders the tuples ``(f, −g, cell)`` (the virtual goal is cell −1). Every
entry is pushed at most once (a push needs a strictly smaller cost), so the order is strict
and total: any priority queue pops the entries in the same order, and the path, its cells,
its length and the ``expanded`` count are those of the Python loop. Stale entries stay
queued, as in Python: a cell reached again at a lower cost whose f rounds to the same value
pops its *older* entry first (the −g tie-break), and is expanded with that entry's cost, so
a decrease-key queue would not give the same search.

The queue is a bucket queue on f. An entry goes to bucket ``floor(f / δ)`` (δ = res/64);
``f → floor(f/δ)`` never decreases as f grows, so every entry of a lower bucket comes first.
The buckets below and at the *cursor* are held in one array sorted by the tuple order, least
on top (the *stack*); the higher ones are unsorted lists. A* pops the top; an expansion's
entries go to the stack (sorted insertion: most are new least entries, deeper on the same
f, so they go on top at once) or to their bucket's list; when the stack is empty the cursor
moves to the next non-empty bucket, whose list is sorted onto the stack. With a consistent
heuristic every queued f lies within 2·res·√2 above the last one popped, so a circular
array of buckets spanning 4·res (:data:`WINDOW`) holds them all; an entry beyond it (which
cannot happen) makes the search answer :data:`WIDE`, and the caller runs the Python search.
The plain heap this replaces held thousands of entries: a pop sifted through all of them.

The loop lives in one function, its steps in helpers compiled without numba's reference
counting (:func:`~igpath.kernels.compile.leaf_kernel`: counting the references to every
array handed to a helper took over half the time). The state lives in caller-owned arrays
(:class:`GridState`, kept by the planner between queries and cleared cell by cell after
each one, so a query costs what it expands, not the grid's area). A search pauses every
``chunk`` expansions, for the caller's deadline, or asks for more room, and resumes where it
stopped.
"""

from __future__ import annotations

import numpy as np

from .compile import kernel, leaf_kernel

__all__ = ["FOUND", "NO_PATH", "PAUSED", "GROW", "WIDE", "WINDOW", "BUCKETS", "GridState",
           "search", "clear"]

FOUND = 0
NO_PATH = 1
#: ``chunk`` expansions done: check the deadline, then call again.
PAUSED = 2
#: The next expansion may not fit: enlarge the arrays (:meth:`GridState.grow`), call again.
GROW = 3
#: An entry's f lies beyond the buckets' window: run the Python search instead.
WIDE = 4
#: The span of f the buckets cover, in cells (the queued f lie within 2·√2 of each other).
WINDOW = 4.0
#: Buckets over the window (a power of two).
BUCKETS = 256

# counters[]: stack size, cells expanded, cells touched, started, the goal's cell, the
# cursor's bucket, entries in lists, pool slots used, pool slots freed, side heap size
(_SIZE, _EXPANDED, _TOUCHED, _STARTED, _GOAL_PARENT, _CURSOR, _LISTED, _TOP, _FREED,
 _SIDE) = range(10)
_COUNTERS = 10
# Entries one expansion may make: eight neighbours and the virtual goal.
_ROOM = 9


class GridState:
    """The arrays one grid search runs in, reused by every query of a planner.

    Per cell: the cost (float64), the parent (int32) and the closed mark; the queue's
    arrays and the list of cells given a cost grow as needed.

    Parameters
    ----------
    cells : int
        Cells of the padded flat grid.
    capacity : int
        Entries of each queue array (and touched cells) allocated at first (:meth:`grow`
        doubles them).
    """

    __slots__ = ("stack", "scratch", "pool", "link", "freed", "head", "count", "g", "parent",
                 "closed", "touched", "counters", "goal_cost")

    def __init__(self, cells: int, capacity: int = 1024) -> None:
        capacity = max(capacity, 2 * _ROOM)  # the seeds are queued before any room check
        # Entries (f, −g, cell) side by side, as the Python heap's tuples: the cell as a
        # float64 is exact (cells < 2**53) and orders as the int does.
        self.stack = np.empty((capacity, 3))
        self.scratch = np.empty((capacity, 3))  # a heap, to sort a bucket onto the stack
        self.pool = np.empty((capacity, 3))  # the lists' entries, linked by ``link``
        self.link = np.empty(capacity, dtype=np.int64)
        self.freed = np.empty(capacity, dtype=np.int64)  # pool slots free again
        self.head = np.full(BUCKETS, -1, dtype=np.int64)
        self.count = np.zeros(BUCKETS, dtype=np.int64)
        self.g = np.full(cells, np.inf)
        self.parent = np.full(cells, -1, dtype=np.int32)
        self.closed = np.zeros(cells, dtype=np.uint8)
        # Cells given a cost (each once): what to clear after the query.
        self.touched = np.empty(capacity, dtype=np.int64)
        self.counters = np.zeros(_COUNTERS, dtype=np.int64)
        self.goal_cost = np.full(1, np.inf)

    def grow(self) -> None:
        """Double the queue's arrays and the touched list, keeping their entries."""
        for name in ("stack", "scratch", "pool", "link", "freed", "touched"):
            old = getattr(self, name)
            new = np.empty((2 * len(old), *old.shape[1:]), dtype=old.dtype)
            new[:len(old)] = old
            setattr(self, name, new)

    def arrays(self) -> tuple[np.ndarray, ...]:
        """Return the arrays in the order :func:`search` and :func:`clear` take them."""
        return (self.stack, self.scratch, self.pool, self.link, self.freed, self.head,
                self.count, self.g, self.parent, self.closed, self.touched, self.counters,
                self.goal_cost)

    @property
    def expanded(self) -> int:
        """Cells expanded so far in this query."""
        return int(self.counters[_EXPANDED])

    @property
    def goal_cell(self) -> int:
        """The last cell of the route, after :data:`FOUND` (its ``parent`` links lead back)."""
        return int(self.counters[_GOAL_PARENT])

    def route(self) -> np.ndarray:
        """Return the cells from a source to the goal's cell, after :data:`FOUND`."""
        return _route(self.parent, self.goal_cell)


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


@leaf_kernel
def _before(f1, g1, c1, f2, g2, c2):  # pragma: no cover - compiled
    # Python's tuple order on (f, −g, cell). Scalars only.
    return f1 < f2 or (f1 == f2 and (g1 < g2 or (g1 == g2 and c1 < c2)))


@leaf_kernel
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


@leaf_kernel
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


@leaf_kernel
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


@leaf_kernel
def _heap_pop(hp, size):  # pragma: no cover - compiled
    # Drop the least entry (the caller has read it): the last one sifts down from the root.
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
    return size


@leaf_kernel
def _stack_push(stack, size, side, counters, f, ng, cell):  # pragma: no cover - compiled
    # An entry less than the stack's top goes on top (most do: deeper on the same f), any
    # other into the side heap; the least of the two tops is popped first.
    if size == 0 or _before(f, ng, cell, stack[size - 1, 0], stack[size - 1, 1],
                            stack[size - 1, 2]):
        stack[size, 0], stack[size, 1], stack[size, 2] = f, ng, cell
        return size + 1
    counters[_SIDE] = _heap_push(side, counters[_SIDE], f, ng, cell)
    return size


@leaf_kernel
def _queue(stack, size, side, pool, link, freed, head, count, counters, f, ng, cell,
           inv_delta):  # pragma: no cover - compiled
    # Queue one entry: with the cursor's bucket if its bucket is at or below it, else on
    # its bucket's list. Returns the stack's size, or −1 if the bucket is beyond the window.
    b = np.int64(np.floor(f * inv_delta))
    if b <= counters[_CURSOR]:
        return _stack_push(stack, size, side, counters, f, ng, cell)
    if b - counters[_CURSOR] >= len(head):
        return -1
    if counters[_FREED] > 0:
        counters[_FREED] -= 1
        e = freed[counters[_FREED]]
    else:
        e = counters[_TOP]
        counters[_TOP] += 1
    slot = b & (len(head) - 1)
    pool[e, 0], pool[e, 1], pool[e, 2] = f, ng, cell
    link[e] = head[slot]
    head[slot] = e
    count[slot] += 1
    counters[_LISTED] += 1
    return size


@leaf_kernel
def _next_bucket(head, counters):  # pragma: no cover - compiled
    # Move the cursor to the next bucket with a list (there is one); return its slot.
    cursor = counters[_CURSOR] + 1
    mask = len(head) - 1
    while head[cursor & mask] < 0:
        cursor += 1
    counters[_CURSOR] = cursor
    return cursor & mask


@leaf_kernel
def _load(stack, scratch, pool, link, freed, head, count, counters, slot
          ):  # pragma: no cover - compiled
    # Sort bucket ``slot``'s list onto the empty stack (heap sort); return the stack's size.
    n = 0
    e = head[slot]
    while e >= 0:
        n = _heap_push(scratch, n, pool[e, 0], pool[e, 1], pool[e, 2])
        freed[counters[_FREED]] = e
        counters[_FREED] += 1
        e = link[e]
    total = n
    for t in range(total - 1, -1, -1):  # the least goes on top
        stack[t, 0], stack[t, 1], stack[t, 2] = scratch[0, 0], scratch[0, 1], scratch[0, 2]
        n = _heap_pop(scratch, n)
    head[slot] = -1
    counters[_LISTED] -= count[slot]
    count[slot] = 0
    return total


@leaf_kernel
def _room(stack, size, pool, touched, head, count, counters):  # pragma: no cover - compiled
    # Whether the next step fits: one expansion's entries on the stack or the side heap
    # (as long), in the pool and in touched, after the next bucket is loaded if the
    # cursor's bucket is used up (into the scratch heap, then onto the stack).
    need = _ROOM
    if size == 0 and counters[_SIDE] == 0 and counters[_LISTED] > 0:
        cursor = counters[_CURSOR] + 1
        mask = len(head) - 1
        while head[cursor & mask] < 0:
            cursor += 1
        need += count[cursor & mask]
    spare = len(pool) - counters[_TOP] + counters[_FREED]
    return (len(stack) - max(size, counters[_SIDE]) >= need and spare >= _ROOM
            and len(touched) - counters[_TOUCHED] >= _ROOM)


@leaf_kernel
def _pop(stack, size, side, counters):  # pragma: no cover - compiled
    # The least entry's −g and cell, taken off the stack or the side heap; the stack's size.
    n = counters[_SIDE]
    if n > 0 and (size == 0 or _before(side[0, 0], side[0, 1], side[0, 2], stack[size - 1, 0],
                                       stack[size - 1, 1], stack[size - 1, 2])):
        neg_g, cell = side[0, 1], side[0, 2]
        counters[_SIDE] = _heap_pop(side, n)
        return neg_g, int(cell), size
    return stack[size - 1, 1], int(stack[size - 1, 2]), size - 1


@leaf_kernel
def _expand(flat, width, i, gi, res, diag, k, goal_r, goal_c, g, parent, closed, touched,
            counters, pend, n_pend):  # pragma: no cover - compiled
    # The neighbours of cell i reached more cheaply, into ``pend``: straight moves, then
    # diagonals, which need both cells they pass between free (no corner cutting).
    r0, c0 = i // width, i % width
    for m in range(8):
        if m < 4:
            dr = (0, 0, 1, -1)[m]
            dc = (1, -1, 0, 0)[m]
        else:
            dr = (1, 1, -1, -1)[m - 4]
            dc = (1, -1, 1, -1)[m - 4]
        j = i + dr * width + dc
        if flat[j] or closed[j] or (m >= 4 and (flat[i + dc] or flat[i + dr * width])):
            continue
        gj = gi + (diag if m >= 4 else res)
        if gj < g[j]:
            if g[j] == np.inf:
                touched[counters[_TOUCHED]] = j
                counters[_TOUCHED] += 1
            g[j] = gj
            parent[j] = i
            h = _octile(r0 + dr, c0 + dc, goal_r, goal_c, res, k)
            pend[n_pend, 0], pend[n_pend, 1], pend[n_pend, 2] = gj + h, -gj, j
            n_pend += 1
    return n_pend


@leaf_kernel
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


@leaf_kernel
def _start(sources, source_cost, width, goal_r, goal_c, res, k, g, parent, touched,
           counters, goal_cost, pend, inv_delta):  # pragma: no cover - compiled
    # The seeds into ``pend`` and the cursor at the least one's bucket; returns how many.
    counters[_STARTED] = 1
    counters[_GOAL_PARENT] = -1
    goal_cost[0] = np.inf
    n = _seed(sources, source_cost, width, goal_r, goal_c, res, k, g, parent, touched,
              counters, pend)
    cursor = np.int64(1) << 62
    for q in range(n):
        cursor = min(cursor, np.int64(np.floor(pend[q, 0] * inv_delta)))
    counters[_CURSOR] = cursor
    return n


@kernel
def search(flat, width, sources, source_cost, targets, target_extra, res, diag, k, inv_delta,
           stack, scratch, pool, link, freed, head, count, g, parent, closed, touched,
           counters, goal_cost, chunk):  # pragma: no cover - compiled
    """Run (or resume) the grid A* of ``astar``; return a status code.

    ``flat``: the padded grid (nonzero = blocked); ``targets``/``target_extra``: the goal's
    cells and their distance to the goal point; ``k = (√2 − 2)·res``; ``inv_delta``: buckets
    per unit of f (``BUCKETS / (WINDOW·res)``).
    """
    goal_r = targets // width
    goal_c = targets - goal_r * width
    # Entries made by one expansion (eight neighbours and the virtual goal), or the seeds,
    # queued together at the top of the loop: the order is strict, so queuing them in any
    # order pops them in the same order.
    pend = np.empty((max(_ROOM, len(sources)), 3))
    n_pend = 0
    if counters[_STARTED] == 0:
        n_pend = _start(sources, source_cost, width, goal_r, goal_c, res, k, g, parent,
                        touched, counters, goal_cost, pend, inv_delta)
    size = counters[_SIZE]
    stop = counters[_EXPANDED] + chunk
    code = NO_PATH
    while True:
        for q in range(n_pend):
            size = _queue(stack, size, scratch, pool, link, freed, head, count, counters,
                          pend[q, 0], pend[q, 1], pend[q, 2], inv_delta)
            if size < 0:
                return WIDE
        n_pend = 0
        if not _room(stack, size, pool, touched, head, count, counters):
            code = GROW
            break
        if size == 0 and counters[_SIDE] == 0:
            if counters[_LISTED] == 0:
                code = NO_PATH if counters[_GOAL_PARENT] < 0 else FOUND
                break
            slot = _next_bucket(head, counters)
            size = _load(stack, scratch, pool, link, freed, head, count, counters, slot)
        if counters[_EXPANDED] >= stop:
            code = PAUSED
            break
        neg_g, i, size = _pop(stack, size, scratch, counters)
        if i < 0:  # the virtual goal
            code = FOUND
            break
        if closed[i]:
            continue
        closed[i] = 1
        gi = -neg_g
        counters[_EXPANDED] += 1
        n_pend = _at_target(i, gi, targets, target_extra, goal_cost, counters, pend)
        n_pend = _expand(flat, width, i, gi, res, diag, k, goal_r, goal_c, g, parent, closed,
                         touched, counters, pend, n_pend)
    counters[_SIZE] = size
    return code


@kernel
def clear(stack, scratch, pool, link, freed, head, count, g, parent, closed, touched,
          counters, goal_cost):  # pragma: no cover - compiled
    """Reset the state for the next query: only the cells this one touched."""
    for n in range(counters[_TOUCHED]):
        cell = touched[n]
        g[cell] = np.inf
        parent[cell] = -1
        closed[cell] = 0
    head[:] = -1
    count[:] = 0
    counters[:] = 0
    goal_cost[0] = np.inf
