"""Segment against convex polygon: does the segment enter the interior? Certified, batched.

The polygons are packed once (:func:`pack_convex`): all vertices in two flat arrays, an
offset per polygon, its bounding box, and whether it is *certified convex* (every corner a
certified left turn, so every other vertex lies strictly left of each edge's line).

A closed segment a–b and a closed convex polygon P have disjoint interiors exactly when a
line weakly separates them, and in 2-D such a line can be taken along an edge of P or along
a–b (their Minkowski difference has only those edge directions). So the segment enters P's
interior iff no such axis separates them: that is decided with :func:`orient_sign` only, and
``UNSURE`` is returned when a sign it needs is undecided. A degenerate segment (a point)
enters P iff it lies strictly left of every edge. The answer agrees with GEOS's
``relate_pattern(segment, polygon, "T********")`` wherever it is not ``UNSURE`` (the tests
in ``tests/kernels`` check that against Shapely).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from .compile import kernel, leaf_kernel

__all__ = ["FREE", "BLOCKED", "UNSURE", "orient_sign", "ConvexPack", "pack_convex",
           "segment_polygon_state", "segment_states", "blocked_states", "segment_verdict",
           "segment_hits", "first_entry"]

FREE = 0
BLOCKED = 1
#: The answer (or an orientation's sign) could not be certified.
UNSURE = 2


# -- certified orientation: the sign of a 2-D cross product, or "undecided" ---------------
# ``orient(p, q, r)`` is the z-component of (q - p) × (r - p), computed in float64 as
# ``(qx - px)(ry - py) - (qy - py)(rx - px)``. Shewchuk's bound (*Adaptive Precision
# Floating-Point Arithmetic and Fast Robust Geometric Predicates*, 1997, the first filter of
# orient2d) says the computed value differs from the exact one by at most
# ``(3 + 16ε)ε (|l| + |r|)`` with ``l, r`` the two computed products and ``ε = 2⁻⁵³``. A value
# beyond that bound has the exact sign. A product with an exactly zero factor is exactly zero
# (a float difference is 0 only when its operands are equal), so an orientation whose two
# products both have a zero factor is exactly 0, and so is one with ``r == q``. Anything
# else near zero is ``UNSURE``: the caller must ask an exact predicate. Tiny products (where
# underflow could break the bound) are ``UNSURE`` too.
#
# (In this module, not its own: numba's cache notices changes to a kernel's own file only.)
_EPS = 2.0 ** -53
_ERR = (3.0 + 16.0 * _EPS) * _EPS
# Below this, products may have lost bits to underflow: the bound no longer holds.
_TINY = 1e-280


@leaf_kernel
def orient_sign(px: float, py: float, qx: float, qy: float, rx: float, ry: float) -> int:
    """Return +1 / -1 / 0, the certified sign of orient(p, q, r), or UNSURE (2)."""
    ux = qx - px
    uy = qy - py
    vx = rx - px
    vy = ry - py
    if (ux == 0.0 or vy == 0.0) and (uy == 0.0 or vx == 0.0):
        return 0
    if rx == qx and ry == qy:  # r is q: the two products are equal, so exactly 0
        return 0
    left = ux * vy
    right = uy * vx
    det = left - right
    size = abs(left) + abs(right)
    if size < _TINY:
        return UNSURE
    bound = _ERR * size
    if det > bound:
        return 1
    if -det > bound:
        return -1
    return UNSURE


class ConvexPack(NamedTuple):
    """Convex polygons packed for the kernels (see :func:`pack_convex`), with their queries."""

    xs: np.ndarray        # (V,) vertex x, polygon after polygon, counter-clockwise
    ys: np.ndarray        # (V,) vertex y
    offsets: np.ndarray   # (N + 1,) polygon k is vertices offsets[k] : offsets[k + 1]
    boxes: np.ndarray     # (N, 4) xmin, ymin, xmax, ymax (exact: min/max of the vertices)
    certified: np.ndarray  # (N,) bool: certified strictly convex and counter-clockwise
    grid: np.ndarray      # (5,) x0, y0, cell size, nx, ny of the box index; cell 0: no index
    cell_start: np.ndarray  # (nx ny + 1,) polygons of cell c: cell_items[cell_start[c]:...]
    cell_items: np.ndarray  # polygon indices, cell after cell (a polygon in every cell of its box)

    def blocking(self, a: np.ndarray, b: np.ndarray) -> np.ndarray | None:
        """Return the polygons a–b enters (ascending), or None when one is too close to call."""
        hits, unsure = segment_hits(float(a[0]), float(a[1]), float(b[0]), float(b[1]), *self)
        return None if unsure else hits

    def blocked(self, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per segment a[i]–b[i]: certainly blocked, and too close to call (bool masks)."""
        states = blocked_states(np.ascontiguousarray(a, dtype=np.float64),
                                np.ascontiguousarray(b, dtype=np.float64), *self)
        return states == BLOCKED, states == UNSURE

    def free(self, a: np.ndarray, b: np.ndarray) -> bool | None:
        """Return whether a–b enters no polygon, or None when one is too close to call."""
        state = segment_verdict(float(a[0]), float(a[1]), float(b[0]), float(b[1]), *self)
        return None if state == UNSURE else state == FREE

    def first(self, a: np.ndarray, b: np.ndarray) -> int:
        """Return the polygon a–b enters first, -1 if none, -2 if unsure (:func:`first_entry`)."""
        return int(first_entry(float(a[0]), float(a[1]), float(b[0]), float(b[1]), *self))


def pack_convex(vertices: Sequence[np.ndarray]) -> ConvexPack:
    """Pack counter-clockwise convex vertex arrays for the kernels.

    Parameters
    ----------
    vertices : sequence of numpy.ndarray
        Polygons, shape (M, 2) each, counter-clockwise, no closing vertex.

    Returns
    -------
    ConvexPack
    """
    n = len(vertices)
    sizes = np.array([len(v) for v in vertices], dtype=np.int64)
    offsets = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(sizes, out=offsets[1:])
    flat = (np.concatenate(vertices).astype(np.float64) if n else np.empty((0, 2)))
    xs, ys = np.ascontiguousarray(flat[:, 0]), np.ascontiguousarray(flat[:, 1])
    boxes = np.empty((n, 4))
    certified = np.zeros(n, dtype=np.bool_)
    if n:
        starts = offsets[:-1]
        boxes[:, 0], boxes[:, 1] = np.minimum.reduceat(xs, starts), np.minimum.reduceat(ys, starts)
        boxes[:, 2], boxes[:, 3] = np.maximum.reduceat(xs, starts), np.maximum.reduceat(ys, starts)
        _certify(xs, ys, offsets, certified)
    grid, cell_start, cell_items = _box_index(boxes)
    # Left writeable, though no kernel writes them: numba's dispatcher types a writeable
    # array in C but a read-only one in Python, ~0.15 µs more per array and call (a query
    # makes a dozen calls with these 8). The pack is private to the ObstacleSet (its
    # ``vertices`` stay read-only); nothing outside the kernels receives these arrays.
    return ConvexPack(xs, ys, offsets, boxes, certified, grid, cell_start, cell_items)


#: From this many polygons on, segments find their candidates in a grid of boxes.
INDEX_FROM = 48
_MAX_CELLS = 1 << 22


def _box_index(boxes: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return a uniform grid over the polygons' boxes (cells about one polygon wide)."""
    n = len(boxes)
    none = (np.zeros(5), np.zeros(1, dtype=np.int64), np.zeros(0, dtype=np.int64))
    if n < INDEX_FROM or not np.isfinite(boxes).all():
        return none
    lo = boxes[:, :2].min(axis=0)
    extent = float((boxes[:, 2:].max(axis=0) - lo).max())
    typical = float(np.median(np.maximum(boxes[:, 2] - boxes[:, 0], boxes[:, 3] - boxes[:, 1])))
    cell = max(typical, extent / math.sqrt(_MAX_CELLS), 1e-300)
    nx = int((boxes[:, 2].max() - lo[0]) / cell) + 1
    ny = int((boxes[:, 3].max() - lo[1]) / cell) + 1
    grid = np.array([lo[0], lo[1], cell, nx, ny], dtype=np.float64)
    cell_start, cell_items = _fill_index(boxes, grid, nx, ny)
    return grid, cell_start, cell_items


@leaf_kernel
def _cell_range(lo, hi, origin, cell, count):  # pragma: no cover - compiled
    # Cells [i0, i1] that the interval [lo, hi] meets (floor is monotone: no cell is missed).
    i0 = int(math.floor((lo - origin) / cell))
    i1 = int(math.floor((hi - origin) / cell))
    return max(0, min(i0, count - 1)), max(0, min(i1, count - 1))


@leaf_kernel
def _pieces(ax, ay, bx, by, cell):  # pragma: no cover - compiled
    """Return how many pieces a–b is walked in over the box grid, and the boxes' pad."""
    pieces = min(int(math.hypot(bx - ax, by - ay) / cell) + 1, 1 << 20)
    return pieces, 1e-12 * (abs(ax) + abs(ay) + abs(bx) + abs(by) + cell)


@leaf_kernel
def _piece_box(p, pieces, ax, ay, bx, by, pad):  # pragma: no cover - compiled
    """Return the padded box (lox, hix, loy, hiy) of piece ``p`` of a–b (the last ends at b)."""
    dx, dy = bx - ax, by - ay
    t0, t1 = p / pieces, (p + 1) / pieces
    x0, y0 = ax + t0 * dx, ay + t0 * dy
    x1 = bx if p == pieces - 1 else ax + t1 * dx
    y1 = by if p == pieces - 1 else ay + t1 * dy
    return min(x0, x1) - pad, max(x0, x1) + pad, min(y0, y1) - pad, max(y0, y1) + pad


@kernel
def _fill_index(boxes, grid, nx, ny):  # pragma: no cover - compiled
    counts = np.zeros(nx * ny + 1, dtype=np.int64)
    for k in range(len(boxes)):
        i0, i1 = _cell_range(boxes[k, 0], boxes[k, 2], grid[0], grid[2], nx)
        j0, j1 = _cell_range(boxes[k, 1], boxes[k, 3], grid[1], grid[2], ny)
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                counts[i * ny + j + 1] += 1
    start = np.cumsum(counts)
    fill = start[:-1].copy()
    items = np.empty(start[-1], dtype=np.int64)
    for k in range(len(boxes)):
        i0, i1 = _cell_range(boxes[k, 0], boxes[k, 2], grid[0], grid[2], nx)
        j0, j1 = _cell_range(boxes[k, 1], boxes[k, 3], grid[1], grid[2], ny)
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                items[fill[i * ny + j]] = k
                fill[i * ny + j] += 1
    return start, items


@kernel
def _candidates(ax, ay, bx, by, boxes, grid, cell_start, cell_items):  # pragma: no cover
    """Polygons whose cells a piece of a–b meets, in order along a–b (all, without a grid).

    The segment is cut into pieces at most one cell long; each piece's box, grown by far
    more than the rounding of its ends, gives a range of cells. A polygon entered by a–b
    contains a point of a piece, so it is in one of that piece's cells.
    """
    n = len(boxes)
    cell = grid[2]
    if cell <= 0.0:
        return np.arange(n)
    nx, ny = int(grid[3]), int(grid[4])
    pieces, pad = _pieces(ax, ay, bx, by, cell)
    seen = np.zeros(n, dtype=np.bool_)
    out = np.empty(n, dtype=np.int64)
    found = 0
    for p in range(pieces):
        lox, hix, loy, hiy = _piece_box(p, pieces, ax, ay, bx, by, pad)
        i0, i1 = _cell_range(lox, hix, grid[0], cell, nx)
        j0, j1 = _cell_range(loy, hiy, grid[1], cell, ny)
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                c = i * ny + j
                for q in range(cell_start[c], cell_start[c + 1]):
                    k = cell_items[q]
                    if not seen[k]:
                        seen[k] = True
                        out[found] = k
                        found += 1
    return out[:found]


@leaf_kernel
def _certify(xs, ys, offsets, out):  # pragma: no cover - compiled
    # Every corner a certified left turn and one full circle of turning: a strictly convex,
    # counter-clockwise polygon (a star with left turns only winds twice or more).
    for k in range(len(offsets) - 1):
        lo, hi = offsets[k], offsets[k + 1]
        m = hi - lo
        ok = m >= 3
        for i in range(m):
            p, q, r = lo + (i - 1) % m, lo + i, lo + (i + 1) % m
            if orient_sign(xs[p], ys[p], xs[q], ys[q], xs[r], ys[r]) != 1:
                ok = False
        out[k] = ok and _winds_once(xs, ys, lo, hi)


@leaf_kernel
def _winds_once(xs, ys, lo, hi):  # pragma: no cover - compiled
    # The turning angles of a polygon with left turns only sum to 2π times its winding.
    m = hi - lo
    total = 0.0
    for i in range(m):
        p, q, r = lo + (i - 1) % m, lo + i, lo + (i + 1) % m
        ax, ay = xs[q] - xs[p], ys[q] - ys[p]
        bx, by = xs[r] - xs[q], ys[r] - ys[q]
        total += np.arctan2(ax * by - ay * bx, ax * bx + ay * by)
    return abs(total - 2.0 * np.pi) < 1.0


@leaf_kernel
def segment_polygon_state(ax, ay, bx, by, xs, ys, lo, hi):  # pragma: no cover - compiled
    """Return FREE, BLOCKED or UNSURE: does a–b enter the convex polygon xs/ys[lo:hi]."""
    point = ax == bx and ay == by
    edges_cross = True  # every edge axis certainly fails to separate
    for k in range(lo, hi):
        k1 = k + 1 if k + 1 < hi else lo
        sa = orient_sign(xs[k], ys[k], xs[k1], ys[k1], ax, ay)
        sb = sa if point else orient_sign(xs[k], ys[k], xs[k1], ys[k1], bx, by)
        if sa <= 0 and sb <= 0:  # both certainly on or right of the edge's line
            return FREE
        if sa != 1 and sb != 1:
            edges_cross = False
    if point:
        return BLOCKED if edges_cross else UNSURE
    pos = False
    neg = False
    doubt = False
    for k in range(lo, hi):
        s = orient_sign(ax, ay, bx, by, xs[k], ys[k])
        if s == 1:
            pos = True
        elif s == -1:
            neg = True
        elif s == UNSURE:
            doubt = True
    if not (pos and neg):
        return UNSURE if doubt else FREE  # the polygon on one closed side of a–b's line
    return BLOCKED if edges_cross else UNSURE


@leaf_kernel
def _state(ax, ay, bx, by, xs, ys, offsets, boxes, certified, k):  # pragma: no cover
    # The bounding boxes first: a segment whose box does not overlap the polygon's open box
    # cannot reach its interior.
    if (max(ax, bx) <= boxes[k, 0] or min(ax, bx) >= boxes[k, 2]
            or max(ay, by) <= boxes[k, 1] or min(ay, by) >= boxes[k, 3]):
        return FREE
    if not certified[k]:
        return UNSURE
    return segment_polygon_state(ax, ay, bx, by, xs, ys, offsets[k], offsets[k + 1])


@kernel
def segment_states(ax, ay, bx, by, xs, ys, offsets, boxes, certified, grid, cell_start,
                   cell_items):  # pragma: no cover - compiled
    """Return the state of segment a–b against every polygon, shape (N,) int8."""
    out = np.zeros(len(boxes), dtype=np.int8)  # FREE unless a candidate says otherwise
    for k in _candidates(ax, ay, bx, by, boxes, grid, cell_start, cell_items):
        out[k] = _state(ax, ay, bx, by, xs, ys, offsets, boxes, certified, k)
    return out


@kernel
def blocked_states(a, b, xs, ys, offsets, boxes, certified, grid, cell_start,
                   cell_items):  # pragma: no cover - compiled
    """Return, per segment a[i]–b[i], BLOCKED, FREE or UNSURE, shape (K,) int8.

    BLOCKED if some polygon certainly blocks it, FREE if every polygon certainly does not.
    """
    out = np.empty(len(a), dtype=np.int8)
    for i in range(len(a)):
        out[i] = segment_verdict(a[i, 0], a[i, 1], b[i, 0], b[i, 1], xs, ys, offsets, boxes,
                                 certified, grid, cell_start, cell_items)
    return out


@leaf_kernel
def segment_verdict(ax, ay, bx, by, xs, ys, offsets, boxes, certified, grid, cell_start,
                    cell_items):  # pragma: no cover - compiled
    """Return BLOCKED if some polygon certainly blocks a–b, FREE if none does, else UNSURE.

    The cells of :func:`_candidates`, walked without collecting them: a polygon met in
    several cells is tested again (its box test rejects it at once, or it gives the same
    state), which costs less than allocating the candidate list on every call.
    """
    cell = grid[2]
    if cell <= 0.0:
        verdict = FREE
        for k in range(len(boxes)):
            s = _state(ax, ay, bx, by, xs, ys, offsets, boxes, certified, k)
            if s == BLOCKED:
                return BLOCKED
            if s == UNSURE:
                verdict = UNSURE
        return verdict
    nx, ny = int(grid[3]), int(grid[4])
    pieces, pad = _pieces(ax, ay, bx, by, cell)
    verdict = FREE
    for p in range(pieces):
        lox, hix, loy, hiy = _piece_box(p, pieces, ax, ay, bx, by, pad)
        i0, i1 = _cell_range(lox, hix, grid[0], cell, nx)
        j0, j1 = _cell_range(loy, hiy, grid[1], cell, ny)
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                c = i * ny + j
                for q in range(cell_start[c], cell_start[c + 1]):
                    k = cell_items[q]
                    # Only where this piece can reach the polygon's open box (a polygon
                    # entered by a–b is entered by one of its pieces, tested there).
                    if (hix <= boxes[k, 0] or lox >= boxes[k, 2] or hiy <= boxes[k, 1]
                            or loy >= boxes[k, 3]):
                        continue
                    s = _state(ax, ay, bx, by, xs, ys, offsets, boxes, certified, k)
                    if s == BLOCKED:
                        return BLOCKED
                    if s == UNSURE:
                        verdict = UNSURE
    return verdict


@kernel
def segment_hits(ax, ay, bx, by, xs, ys, offsets, boxes, certified, grid, cell_start,
                 cell_items):  # pragma: no cover - compiled
    """Return the polygons a–b enters (ascending) and whether one was too close to call."""
    found = np.empty(len(boxes), dtype=np.int64)
    count = 0
    for k in _candidates(ax, ay, bx, by, boxes, grid, cell_start, cell_items):
        s = _state(ax, ay, bx, by, xs, ys, offsets, boxes, certified, k)
        if s == UNSURE:
            return found[:0], True
        if s == BLOCKED:
            # Insertion in ascending order (a handful of hits; np.sort costs seconds to compile)
            j = count
            while j > 0 and found[j - 1] > k:
                found[j] = found[j - 1]
                j -= 1
            found[j] = k
            count += 1
    return found[:count].copy(), False


@leaf_kernel
def _entry(ax, ay, bx, by, xs, ys, lo, hi):  # pragma: no cover - compiled
    # Cyrus–Beck: the parameter t where a + t (b - a) enters the edges' half-planes, in the
    # same operations as ObstacleSet._entries (so the ordering is the same).
    dx = bx - ax
    dy = by - ay
    t = -np.inf
    facing = False
    for k in range(lo, hi):
        k1 = k + 1 if k + 1 < hi else lo
        ex = xs[k1] - xs[k]
        ey = ys[k1] - ys[k]
        ndd = dx * ey - dy * ex
        if ndd < 0:
            off = (xs[k] - ax) * ey - (ys[k] - ay) * ex
            t = max(t, off / ndd)
            facing = True
    if not facing:
        t = 0.0
    return max(t, 0.0)


@leaf_kernel
def first_entry(ax, ay, bx, by, xs, ys, offsets, boxes, certified, grid, cell_start,
                cell_items):  # pragma: no cover - compiled
    """Return the polygon a–b enters first (least Cyrus–Beck entry), -1 if free, -2 if unsure.

    Unsure means a polygon's state was UNSURE: the caller decides with GEOS. With a grid the
    cells are walked piece by piece from a, and the walk stops a piece past the best entry
    found: a polygon entered earlier has its entry point in a piece already walked.
    """
    best = -1
    best_t = np.inf
    cell = grid[2]
    if cell <= 0.0:
        for k in range(len(boxes)):
            s = _state(ax, ay, bx, by, xs, ys, offsets, boxes, certified, k)
            if s == UNSURE:
                return -2
            if s == BLOCKED:
                t = _entry(ax, ay, bx, by, xs, ys, offsets[k], offsets[k + 1])
                if t < best_t or (t == best_t and k < best):
                    best, best_t = k, t
        return best
    nx, ny = int(grid[3]), int(grid[4])
    pieces, pad = _pieces(ax, ay, bx, by, cell)
    for p in range(pieces):
        if best >= 0 and p > math.floor(best_t * pieces) + 1:
            break
        lox, hix, loy, hiy = _piece_box(p, pieces, ax, ay, bx, by, pad)
        i0, i1 = _cell_range(lox, hix, grid[0], cell, nx)
        j0, j1 = _cell_range(loy, hiy, grid[1], cell, ny)
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                c = i * ny + j
                for q in range(cell_start[c], cell_start[c + 1]):
                    k = cell_items[q]
                    if (hix <= boxes[k, 0] or lox >= boxes[k, 2] or hiy <= boxes[k, 1]
                            or loy >= boxes[k, 3]):
                        continue  # not here (tested in the piece where a–b can enter it)
                    s = _state(ax, ay, bx, by, xs, ys, offsets, boxes, certified, k)
                    if s == UNSURE:
                        return -2
                    if s == BLOCKED:
                        t = _entry(ax, ay, bx, by, xs, ys, offsets[k], offsets[k + 1])
                        if t < best_t or (t == best_t and k < best):
                            best, best_t = k, t
    return best
