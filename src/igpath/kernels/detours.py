"""Algorithm 2's tangent chains around one convex obstacle, compiled.

The same floating-point operations, in the same order, as
:func:`igpath.planning.single_obstacle.side_detours` (NumPy), so the same detours and the
same lengths, bit for bit: the sides of S–T from one cross product per vertex, visibility
from the two edge cross products at each vertex, the chains walked from the S end, and each
detour's length as NumPy sums it (pairwise summation, :func:`numpy_sum`).

:func:`detour_loop` runs Algorithm 3's loop over those chains in one call. numba's cache
keys on this file only: touch it after changing ``segments.py``.
"""

from __future__ import annotations

import math

import numpy as np

from .compile import kernel, leaf_kernel
from .segments import FREE, UNSURE, first_entry, segment_verdict

__all__ = ["side_detour_indices", "numpy_sum", "polyline_length", "world_path",
           "shortcut_passes",
           "detour_loop", "LOOP_DONE",
           "LOOP_ASK_PYTHON", "LOOP_MAX", "igp_query", "IGP_PATH", "IGP_JOIN",
           "IGP_SHORTCUT", "IGP_ASK"]


@kernel
def numpy_sum(a):  # pragma: no cover - compiled
    """Sum a 1-D float64 array in NumPy's order (``np.add.reduce``: pairwise, 8 lanes)."""
    n = len(a)
    if n <= 128:
        return _block(a, 0, n)
    # NumPy halves blocks over 128 (at a multiple of 8) and adds the halves' sums; done here
    # with an explicit stack (numba cannot cache a recursive function).
    los = np.empty(256, dtype=np.int64)
    ns = np.empty(256, dtype=np.int64)
    split = np.zeros(256, dtype=np.bool_)
    sums = np.empty(256)
    top, done = 0, 0
    los[0], ns[0] = 0, n
    while top >= 0:
        lo, m = los[top], ns[top]
        if m <= 128:
            sums[done] = _block(a, lo, m)
            done += 1
            top -= 1
        elif not split[top]:
            split[top] = True
            half = m // 2
            half -= half % 8
            los[top + 1], ns[top + 1], split[top + 1] = lo + half, m - half, False
            los[top + 2], ns[top + 2], split[top + 2] = lo, half, False
            top += 2
        else:
            sums[done - 2] = sums[done - 2] + sums[done - 1]
            done -= 1
            top -= 1
    return sums[0]


@leaf_kernel
def _block(a, lo, n):  # pragma: no cover - compiled
    # One block of NumPy's pairwise sum: sequential below 8, else 8 lanes combined pairwise.
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[lo + i]
        return res
    r0, r1, r2, r3 = a[lo], a[lo + 1], a[lo + 2], a[lo + 3]
    r4, r5, r6, r7 = a[lo + 4], a[lo + 5], a[lo + 6], a[lo + 7]
    i = 8
    while i < n - (n % 8):
        r0 += a[lo + i]
        r1 += a[lo + i + 1]
        r2 += a[lo + i + 2]
        r3 += a[lo + i + 3]
        r4 += a[lo + i + 4]
        r5 += a[lo + i + 5]
        r6 += a[lo + i + 6]
        r7 += a[lo + i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[lo + i]
        i += 1
    return res


@leaf_kernel
def _sees(px, py, v, i, n):  # pragma: no cover - compiled
    f, p = (i + 1) % n, (i - 1) % n
    ahead_x, ahead_y = v[f, 0] - v[i, 0], v[f, 1] - v[i, 1]
    behind_x, behind_y = v[i, 0] - v[p, 0], v[i, 1] - v[p, 1]
    dx, dy = px - v[i, 0], py - v[i, 1]
    return not ((ahead_x * dy - ahead_y * dx > 0) and (behind_x * dy - behind_y * dx > 0))


@kernel
def _chain(sides, side):  # pragma: no cover - compiled
    n = len(sides)
    count = 0
    start = -1
    for i in range(n):
        if sides[i] == side:
            count += 1
            # Right (-1): counter-clockwise from where the previous vertex is not on the side;
            # left (+1): clockwise from where the next vertex is not.
            other = (i - 1) % n if side == -1 else (i + 1) % n
            if start < 0 and sides[other] != side:
                start = i
    out = np.empty(count if start >= 0 else 0, dtype=np.int64)
    step = 1 if side == -1 else -1
    for j in range(len(out)):
        out[j] = (start + step * j) % n
    return out


@kernel
def _detour(sx, sy, tx, ty, v, chain, seen, sees_t):  # pragma: no cover - compiled
    m = len(chain)
    if m == 0 or not seen[chain[0]]:
        return np.empty(0, dtype=np.int64), math.inf
    first = m - 1
    for j in range(m):
        if not seen[chain[j]]:
            first = j - 1
            break
    last = -1
    for j in range(first, m):
        if sees_t[chain[j]]:
            last = j
            break
    if last < 0:
        return np.empty(0, dtype=np.int64), math.inf
    idx = chain[first:last + 1].copy()
    legs = np.empty(len(idx) + 1)
    px, py = sx, sy
    for j in range(len(idx)):
        qx, qy = v[idx[j], 0], v[idx[j], 1]
        legs[j] = np.hypot(qx - px, qy - py)
        px, py = qx, qy
    legs[len(idx)] = np.hypot(tx - px, ty - py)
    return idx, numpy_sum(legs)


@kernel
def side_detour_indices(sx, sy, tx, ty, v):  # pragma: no cover - compiled
    """Return the right and left detours' vertex indices and lengths (empty, inf: none)."""
    n = len(v)
    dx, dy = tx - sx, ty - sy
    sides = np.empty(n, dtype=np.int8)
    seen = np.empty(n, dtype=np.bool_)
    sees_t = np.empty(n, dtype=np.bool_)
    for i in range(n):
        cr = dx * (v[i, 1] - sy) - dy * (v[i, 0] - sx)
        sides[i] = 1 if cr > 0 else (-1 if cr < 0 else 0)
        seen[i] = _sees(sx, sy, v, i, n)
        sees_t[i] = _sees(tx, ty, v, i, n)
    right, right_len = _detour(sx, sy, tx, ty, v, _chain(sides, -1), seen, sees_t)
    left, left_len = _detour(sx, sy, tx, ty, v, _chain(sides, 1), seen, sees_t)
    return right, right_len, left, left_len


#: detour_loop's answers.
LOOP_DONE = 0
#: Anything else: a first-blocking query too close to call, a revisited state, the work
#: bound, no feasible side, or more detours than the loop keeps: the caller runs the Python
#: loop, which decides (with GEOS) or raises the error that says why.
LOOP_ASK_PYTHON = 1
#: Detours one compiled loop keeps (its cycle check scans them).
LOOP_MAX = 256


@kernel
def _polygon(xs, ys, lo, hi):  # pragma: no cover - compiled
    v = np.empty((hi - lo, 2))
    for j in range(hi - lo):
        v[j, 0], v[j, 1] = xs[lo + j], ys[lo + j]
    return v


@kernel
def detour_loop(sx, sy, tx, ty, budget, xs, ys, offsets, boxes, certified, grid, cell_start,
                cell_items):  # pragma: no cover - compiled
    """Algorithm 3's detour loop from S to T, passing each obstacle on its shorter side.

    The loop of :func:`igpath.planning.detour_loop.detours_between` with the chooser
    ``shorter_side`` and no shift, on the packed polygons: the first blocking obstacle by
    :func:`igpath.kernels.segments.first_entry`, its two detours by
    :func:`side_detour_indices`, the shorter taken (the right one on a tie, as ``min``
    does). ``budget``: detours still allowed.

    Returns ``(code, points, ends, spent, links)``: the detours' waypoints one after
    another, where each detour ends in ``points``, the detours counted, and (when done with
    at least one detour) the certified state of each link the re-planning pass tests: S to
    the first detour, each detour's last point to the next one's first, the last to T.
    """
    points = np.empty((0, 2))
    ends = np.empty(LOOP_MAX, dtype=np.int64)
    states = np.empty((LOOP_MAX, 3))
    none = np.empty(0, dtype=np.int8)
    cx, cy = sx, sy
    found = 0
    while True:
        k = first_entry(cx, cy, tx, ty, xs, ys, offsets, boxes, certified, grid, cell_start,
                        cell_items)
        if k == -1:
            links = _link_states(sx, sy, tx, ty, points, ends, found, xs, ys, offsets, boxes,
                                 certified, grid, cell_start, cell_items)
            return LOOP_DONE, points, ends[:found], found, links
        if k < 0 or found == LOOP_MAX or found >= budget:
            return LOOP_ASK_PYTHON, points, ends[:found], found, none
        for j in range(found):
            if states[j, 0] == k and states[j, 1] == cx and states[j, 2] == cy:
                return LOOP_ASK_PYTHON, points, ends[:found], found, none
        states[found, 0], states[found, 1], states[found, 2] = k, cx, cy
        v = _polygon(xs, ys, offsets[k], offsets[k + 1])
        right, right_len, left, left_len = side_detour_indices(cx, cy, tx, ty, v)
        if len(right) == 0 and len(left) == 0:
            return LOOP_ASK_PYTHON, points, ends[:found], found, none
        chosen = right if len(right) and (len(left) == 0 or right_len <= left_len) else left
        grown = np.empty((len(points) + len(chosen), 2))
        for j in range(len(points)):  # loops, not slice assignment: it compiles much faster
            grown[j, 0], grown[j, 1] = points[j, 0], points[j, 1]
        for j in range(len(chosen)):
            grown[len(points) + j, 0] = v[chosen[j], 0]
            grown[len(points) + j, 1] = v[chosen[j], 1]
        points = grown
        ends[found] = len(points)
        found += 1
        cx, cy = points[len(points) - 1, 0], points[len(points) - 1, 1]


@kernel
def _link_states(sx, sy, tx, ty, points, ends, found, xs, ys, offsets, boxes, certified, grid,
                 cell_start, cell_items):  # pragma: no cover - compiled
    # The links between S, the detours and T, each by segment_verdict (none without detours).
    links = np.empty(found + 1 if found else 0, dtype=np.int8)
    px, py = sx, sy
    for j in range(len(links)):
        if j < found:
            first = ends[j - 1] if j > 0 else 0
            qx, qy = points[first, 0], points[first, 1]
        else:
            qx, qy = tx, ty
        links[j] = segment_verdict(px, py, qx, qy, xs, ys, offsets, boxes, certified, grid,
                                   cell_start, cell_items)
        if j < found:
            px, py = points[ends[j] - 1, 0], points[ends[j] - 1, 1]
    return links


@kernel
def polyline_length(path):  # pragma: no cover - compiled
    """Return a polyline's length as NumPy gives it: ``np.hypot(*np.diff(path).T).sum()``."""
    legs = np.empty(len(path) - 1)
    for i in range(len(path) - 1):
        legs[i] = np.hypot(path[i + 1, 0] - path[i, 0], path[i + 1, 1] - path[i, 1])
    return numpy_sum(legs)


@kernel
def world_path(local, origin, first, last):  # pragma: no cover - compiled
    """Return ``local + origin`` with its ends set to ``first``, ``last``, and the length.

    The length is :func:`polyline_length` of ``local``: the front's result in one call.
    """
    world = np.empty_like(local)
    for i in range(len(local)):
        world[i, 0] = local[i, 0] + origin[0]
        world[i, 1] = local[i, 1] + origin[1]
    n = len(local) - 1
    world[0, 0], world[0, 1] = first[0], first[1]
    world[n, 0], world[n, 1] = last[0], last[1]
    return world, polyline_length(local)


@kernel
def shortcut_passes(path, xs, ys, offsets, boxes, certified, grid, cell_start, cell_items
                    ):  # pragma: no cover - compiled
    """:func:`igpath.planning.simplify.shortcut`'s passes, all in one call.

    Each pass tests every waypoint's two neighbours with the certified segment test and
    drops, in ascending order, each droppable waypoint not next to one dropped in the pass.
    Returns ``(points, ok)``; ``ok`` is False (and the points unusable) when a test was too
    close to call: the caller then runs the Python passes, which ask GEOS.
    """
    points = path.copy()
    n = len(points)
    drop = np.zeros(n, dtype=np.bool_)
    while n > 2:
        any_drop = False
        for i in range(n):
            drop[i] = False
        for i in range(1, n - 1):
            verdict = segment_verdict(points[i - 1, 0], points[i - 1, 1], points[i + 1, 0],
                                      points[i + 1, 1], xs, ys, offsets, boxes, certified,
                                      grid, cell_start, cell_items)
            if verdict == UNSURE:
                return points[:n], False
            if verdict == FREE and not drop[i - 1]:
                drop[i] = True
                any_drop = True
        if not any_drop:
            break
        kept = 0
        for i in range(n):
            if not drop[i]:
                points[kept, 0], points[kept, 1] = points[i, 0], points[i, 1]
                kept += 1
        n = kept
    return points[:n].copy(), True


#: igp_query's answers: the path (planned, shortcut when asked);
IGP_PATH = 0
#: the loop's detours and link states, a link blocked or too close to call (Python joins);
IGP_JOIN = 1
#: the path before shortcutting, a shortcut test too close to call (Python shortcuts it);
IGP_SHORTCUT = 2
#: the loop's LOOP_ASK_PYTHON (Python runs the whole query).
IGP_ASK = 3


@kernel
def igp_query(sx, sy, tx, ty, budget, replan, shortcut, xs, ys, offsets, boxes, certified,
              grid, cell_start, cell_items):  # pragma: no cover - compiled
    """Answer an IGP query (:meth:`igpath.planning.igp.IGPPlanner.query`) where no Python is needed.

    :func:`detour_loop`; then, when no link between the detours is blocked (or unsure) or
    ``replan`` is off, the path S, the detours, T (what the join gives then), and with
    ``shortcut`` :func:`shortcut_passes` of it. Returns ``(code, path, ends, spent, links,
    before)``: ``path`` is the path (IGP_PATH, IGP_SHORTCUT) or the loop's points (IGP_JOIN,
    IGP_ASK), ``ends``, ``spent`` and ``links`` the loop's, ``before`` the waypoints before
    shortcutting.
    """
    code, points, ends, spent, links = detour_loop(sx, sy, tx, ty, budget, xs, ys, offsets,
                                                   boxes, certified, grid, cell_start,
                                                   cell_items)
    if code != LOOP_DONE:
        return IGP_ASK, points, ends, spent, links, 0
    if replan:
        for j in range(len(links)):
            if links[j] != FREE:
                return IGP_JOIN, points, ends, spent, links, 0
    m = len(points)
    path = np.empty((m + 2, 2))
    path[0, 0], path[0, 1] = sx, sy
    for j in range(m):
        path[j + 1, 0], path[j + 1, 1] = points[j, 0], points[j, 1]
    path[m + 1, 0], path[m + 1, 1] = tx, ty
    if shortcut and m > 0:
        short, ok = shortcut_passes(path, xs, ys, offsets, boxes, certified, grid, cell_start,
                                    cell_items)
        if not ok:
            return IGP_SHORTCUT, path, ends, spent, links, m + 2
        path = short
    return IGP_PATH, path, ends, spent, links, m + 2
