"""Segment against general polygon (concave, with holes): does it enter the interior? Certified.

The polygons of the polygon model — unions of the inputs, grown by the clearance — are
concave and may have holes, so :mod:`igpath.kernels.segments`' convex test does not apply.
They are packed once (:func:`pack_rings`): every ring's vertices in two flat arrays, oriented
with the interior on the left (shells counter-clockwise, holes clockwise), the rings of each
polygon, its bounding box, and the box grid of :mod:`igpath.kernels.segments`.

A polygon is *certified* when it is valid, its rings are pairwise disjoint and none repeats a
vertex: then its boundary is disjoint simple closed curves, and near any boundary point that
is not a vertex it is one edge with the interior on one side. The open segment a–b meets the
interior of such a polygon iff

* it crosses an edge properly (the four orientation signs strictly opposite), or
* cut at the polygon vertices that lie on it (exactly: orientation 0, strictly between a and
  b), one of the pieces leaves its first point into the interior: at a vertex, the wedge test
  of the corner there; at a point inside an edge, that edge's side; at a point off the
  boundary, a crossing-number test of that point.

Between those cuts a piece meets the boundary nowhere, or lies along an edge, so its first
point decides it. Every sign is :func:`igpath.kernels.segments.orient_sign`'s certified
sign, so a verdict is exact; where a sign is undecided the answer is ``UNSURE`` and the
caller asks GEOS (``relate_pattern(segment, polygon, "T********")``, what the answers equal:
the tests in ``tests/kernels/test_rings.py`` compare them).

numba's cache keys on this file only: touch it after changing ``segments.py`` or
``pathcheck.py`` (its path_ends).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import shapely

from .compile import kernel, leaf_kernel
from .pathcheck import PATH_LEG_BLOCKED, PATH_OK, PATH_UNSURE, path_ends
from .segments import (
    BLOCKED,
    FREE,
    UNSURE,
    _box_index,
    _cell_range,
    _piece_box,
    _pieces,
    orient_sign,
)

__all__ = ["RingPack", "pack_rings", "ring_polygon_state", "ring_segment_verdict",
           "ring_blocked_states", "ring_path_verdict"]


class RingPack(NamedTuple):
    """General polygons packed for the kernels (see :func:`pack_rings`), with their queries."""

    xs: np.ndarray         # (V,) vertex x, ring after ring, interior on the left, not closed
    ys: np.ndarray         # (V,) vertex y
    ring_off: np.ndarray   # (R + 1,) ring r is vertices ring_off[r] : ring_off[r + 1]
    poly_ring: np.ndarray  # (N + 1,) polygon k is rings poly_ring[k] : poly_ring[k + 1]
    boxes: np.ndarray      # (N, 4) xmin, ymin, xmax, ymax of each polygon
    certified: np.ndarray  # (N,) bool: valid, rings disjoint, no repeated vertex
    grid: np.ndarray       # the box index of segments._box_index (cell 0: none)
    cell_start: np.ndarray
    cell_items: np.ndarray
    vert_off: np.ndarray   # (N + 1,) polygon k is vertices vert_off[k] : vert_off[k + 1]
    scale: float           # the largest |box coordinate| (distance allowances); nan if any is
    gxs: np.ndarray        # (V,) the vertices as GEOS has them (rings in their own order and
    gys: np.ndarray        # direction): what the clearance kernel walks, GEOS's way

    def leg_arguments(self) -> tuple:
        """Return the arguments the leg kernels take after the segment (or path)."""
        return self[:9]

    def blocked(self, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per segment a[i]–b[i]: certainly blocked, and too close to call (bool masks)."""
        states = ring_blocked_states(np.ascontiguousarray(a, dtype=np.float64),
                                     np.ascontiguousarray(b, dtype=np.float64),
                                     *self.leg_arguments())
        return states == BLOCKED, states == UNSURE

    def free(self, a: np.ndarray, b: np.ndarray) -> bool | None:
        """Return whether a–b enters no polygon, or None when one is too close to call."""
        state = ring_segment_verdict(float(a[0]), float(a[1]), float(b[0]), float(b[1]),
                                     *self.leg_arguments())
        return None if state == UNSURE else state == FREE


def pack_rings(geoms: np.ndarray) -> RingPack:
    """Pack Shapely polygons (with holes, concave) for the kernels.

    Parameters
    ----------
    geoms : numpy.ndarray of shapely.Polygon
        Non-empty polygons.

    Returns
    -------
    RingPack
    """
    n = len(geoms)
    geoms = np.asarray(geoms, dtype=object)
    rings, owner = shapely.get_rings(geoms, return_index=True)
    coords, ring_of = shapely.get_coordinates(rings, return_index=True)
    sizes = np.bincount(ring_of, minlength=len(rings)).astype(np.int64)
    closing = np.zeros(len(coords), dtype=bool)
    closing[np.cumsum(sizes) - 1] = True  # each ring's last coordinate repeats its first
    as_given = coords[~closing]
    ring_off = np.zeros(len(rings) + 1, dtype=np.int64)
    np.cumsum(sizes - 1, out=ring_off[1:])
    poly_ring = np.searchsorted(owner, np.arange(n + 1)).astype(np.int64)
    # Shells counter-clockwise, holes clockwise (GEOS's robust is_ccw): reverse the others.
    shell = np.zeros(len(rings), dtype=bool)
    shell[poly_ring[:-1][np.diff(poly_ring) > 0]] = True
    flip = np.asarray(shapely.is_ccw(rings), dtype=bool) != shell
    per_vertex = np.repeat(flip, sizes - 1)
    index = np.arange(len(as_given))
    first = np.repeat(ring_off[:-1], sizes - 1)
    last = np.repeat(ring_off[1:] - 1, sizes - 1)
    index[per_vertex] = (first + last - index)[per_vertex]
    flat = as_given[index]
    vert_off = ring_off[poly_ring]
    boxes = np.asarray(shapely.bounds(geoms), dtype=np.float64).reshape(n, 4)
    xs, ys = np.ascontiguousarray(flat[:, 0]), np.ascontiguousarray(flat[:, 1])
    certified = _certified(geoms, xs, ys, ring_off, poly_ring, sizes)
    grid, cell_start, cell_items = _box_index(boxes)
    finite = bool(np.isfinite(boxes).all())
    scale = (float(np.abs(boxes).max()) if n else 0.0) if finite else math.nan
    return RingPack(xs, ys, ring_off, poly_ring, boxes, certified, grid, cell_start,
                    cell_items, vert_off, scale, np.ascontiguousarray(as_given[:, 0]),
                    np.ascontiguousarray(as_given[:, 1]))


def _certified(geoms: np.ndarray, xs: np.ndarray, ys: np.ndarray, ring_off: np.ndarray,
               poly_ring: np.ndarray, sizes: np.ndarray) -> np.ndarray:
    """Which polygons the kernels may decide: valid, rings disjoint, no repeated vertex."""
    n = len(geoms)
    ok = (np.asarray(shapely.is_valid(geoms), dtype=bool) & (shapely.get_type_id(geoms) == 3)
          & ~np.asarray(shapely.is_empty(geoms), dtype=bool))
    ok &= bool(np.isfinite(xs).all() and np.isfinite(ys).all())
    # A ring of fewer than 3 distinct vertices, or a vertex equal to the next: not certified.
    short = np.bincount(np.searchsorted(poly_ring, np.flatnonzero(sizes < 4), side="right") - 1,
                        minlength=n)[:n] > 0
    nxt = np.arange(len(xs)) + 1
    ends = ring_off[1:] - 1
    nxt[ends] = ring_off[:-1]
    repeat = np.flatnonzero((xs == xs[nxt]) & (ys == ys[nxt]))
    owner_of_vertex = np.searchsorted(ring_off, repeat, side="right") - 1
    bad = np.zeros(n, dtype=bool)
    bad[np.searchsorted(poly_ring, owner_of_vertex, side="right") - 1] = True
    ok &= ~short & ~bad
    holed = np.flatnonzero(ok & (np.diff(poly_ring) > 1))
    if len(holed):  # rings that touch each other (a hole on the shell, two holes meeting)
        ok[holed] = np.asarray(shapely.is_simple(shapely.boundary(geoms[holed])), dtype=bool)
    return np.ascontiguousarray(ok, dtype=np.bool_)


# -- the certified test of one segment against one polygon -----------------------------------


@leaf_kernel
def _along(vx, vy, wx, wy, ax, ay, bx, by):  # pragma: no cover - compiled
    # w lies exactly on the line through v along a–b: is it ahead of v (direction b - a)?
    if ax != bx:
        return wx != vx and (wx > vx) == (bx > ax)
    return wy != vy and (wy > vy) == (by > ay)


@leaf_kernel
def _inside_open(vx, vy, ax, ay, bx, by):  # pragma: no cover - compiled
    # v lies exactly on the line a–b: is it strictly between a and b?
    if ax != bx:
        return min(ax, bx) < vx < max(ax, bx)
    return min(ay, by) < vy < max(ay, by)


#: A point this close to a line (relative to the largest coordinate) is "on it" as far as
#: GEOS's relate can tell: GEOS computes the intersection points in floating point (rounded
#: to ~1e-16 of the coordinates), so a vertex 1e-11 past a leg's line at 4e6 can be a touch
#: to GEOS while the exact sign says the leg cuts a sliver of the interior. There the kernel
#: says UNSURE and GEOS decides, so the verdicts stay GEOS's (found by the review).
_THIN = 1e-13


@leaf_kernel
def _side(px, py, qx, qy, rx, ry):  # pragma: no cover - compiled
    """:func:`orient_sign` of r against the line p–q, UNSURE where r is within GEOS's rounding."""
    s = orient_sign(px, py, qx, qy, rx, ry)
    if s == 0 or s == UNSURE:
        return s
    det = (qx - px) * (ry - py) - (qy - py) * (rx - px)
    scale = max(abs(px), abs(py), abs(qx), abs(qy), abs(rx), abs(ry))
    if abs(det) <= _THIN * scale * math.hypot(qx - px, qy - py):
        return UNSURE
    return s


@leaf_kernel
def _enters_at(j, lo, hi, xs, ys, ax, ay, bx, by):  # pragma: no cover - compiled
    """Whether a–b, leaving vertex j (a, or a vertex on it) toward b, enters the interior.

    1 / 0, or UNSURE. The corner u–v–w has the interior on the left of both edges: a convex
    corner's interior is left of both, a reflex corner's left of either. Orientations with b
    stand in for the direction b - a (v is a or on a–b before b, so b - v points along it).
    """
    u = j - 1 if j > lo else hi - 1
    w = j + 1 if j + 1 < hi else lo
    vx, vy = xs[j], ys[j]
    lw = _side(vx, vy, xs[w], ys[w], bx, by)
    lu = _side(xs[u], ys[u], vx, vy, bx, by)
    turn = orient_sign(xs[u], ys[u], vx, vy, xs[w], ys[w])
    if lw == UNSURE or lu == UNSURE or turn == UNSURE:
        return UNSURE
    if lw == 0 and _along(vx, vy, xs[w], ys[w], ax, ay, bx, by):
        return 0  # along the edge to w: on the boundary
    if lu == 0 and _along(vx, vy, xs[u], ys[u], ax, ay, bx, by):
        return 0  # back along the edge from u
    if turn == 1:
        return 1 if (lu == 1 and lw == 1) else 0
    if turn == -1:
        return 1 if (lu == 1 or lw == 1) else 0
    return 1 if lu == 1 else 0  # a straight corner: the edges' common side


@leaf_kernel
def _point_inside(ax, ay, xs, ys, ring_off, r0, r1):  # pragma: no cover - compiled
    """Crossing number of a (known off the boundary) over the rings r0:r1: 1, 0 or UNSURE."""
    inside = 0
    for r in range(r0, r1):
        lo, hi = ring_off[r], ring_off[r + 1]
        for k in range(lo, hi):
            k1 = k + 1 if k + 1 < hi else lo
            py, qy = ys[k], ys[k1]
            if (py > ay) == (qy > ay):
                continue
            s = _side(xs[k], py, xs[k1], qy, ax, ay)
            if s == UNSURE or s == 0:
                return UNSURE
            if (qy > py) == (s == 1):  # the edge crosses the ray from a to +x
                inside ^= 1
    return inside


# _edge_say's answers beyond FREE / BLOCKED / UNSURE: a corner's wedge test was undecided
# (keep looking for a certain BLOCKED), or a lies on this edge (the first piece is decided).
_DOUBT = 3
_A_ON = 4


@leaf_kernel
def _edge_say(k, lo, hi, xs, ys, ax, ay, bx, by):  # pragma: no cover - compiled
    """Return what edge k (of the ring lo:hi) says about the segment a–b, a ≠ b (see above)."""
    k1 = k + 1 if k + 1 < hi else lo
    px, py, qx, qy = xs[k], ys[k], xs[k1], ys[k1]
    if (max(px, qx) < min(ax, bx) or min(px, qx) > max(ax, bx) or max(py, qy) < min(ay, by)
            or min(py, qy) > max(ay, by)):
        return FREE  # the closed boxes are apart: no contact
    sa = _side(px, py, qx, qy, ax, ay)
    sb = _side(px, py, qx, qy, bx, by)
    if sa == UNSURE or sb == UNSURE:
        return UNSURE
    if sa == sb and sa != 0:
        return FREE
    sp = _side(ax, ay, bx, by, px, py)
    sq = _side(ax, ay, bx, by, qx, qy)
    if sp == UNSURE or sq == UNSURE:
        return UNSURE
    if sp == sq and sp != 0:
        return FREE
    if sa * sb == -1 and sp * sq == -1:
        return BLOCKED  # a proper crossing: the interior is on one side of the edge
    start = px == ax and py == ay
    say = FREE
    if (sa == 0 and not start and not (qx == ax and qy == ay)
            and min(px, qx) <= ax <= max(px, qx) and min(py, qy) <= ay <= max(py, qy)):
        if sb == 1:
            return BLOCKED  # a inside this edge, b on its interior side
        say = _A_ON
    if start or (sp == 0 and _inside_open(px, py, ax, ay, bx, by)):
        e = _enters_at(k, lo, hi, xs, ys, ax, ay, bx, by)
        if e == 1:
            return BLOCKED
        if e == UNSURE:  # at a, whose piece nothing else decides: the polygon is unsure
            return UNSURE if start else _DOUBT
        if start:
            say = _A_ON
    return say


@leaf_kernel
def _point_state(ax, ay, xs, ys, ring_off, r0, r1):  # pragma: no cover - compiled
    # A point enters the interior iff it is off the boundary and inside.
    for r in range(r0, r1):
        lo, hi = ring_off[r], ring_off[r + 1]
        for k in range(lo, hi):
            k1 = k + 1 if k + 1 < hi else lo
            px, py, qx, qy = xs[k], ys[k], xs[k1], ys[k1]
            if not (min(px, qx) <= ax <= max(px, qx) and min(py, qy) <= ay <= max(py, qy)):
                continue
            sa = _side(px, py, qx, qy, ax, ay)
            if sa == UNSURE:
                return UNSURE
            if sa == 0:
                return FREE  # on the boundary: a point there is in no interior
    inside = _point_inside(ax, ay, xs, ys, ring_off, r0, r1)
    return UNSURE if inside == UNSURE else (BLOCKED if inside == 1 else FREE)


@leaf_kernel
def ring_polygon_state(ax, ay, bx, by, xs, ys, ring_off, r0, r1):  # pragma: no cover
    """Return FREE, BLOCKED or UNSURE: does a–b enter the certified polygon of rings r0:r1."""
    if ax == bx and ay == by:
        return _point_state(ax, ay, xs, ys, ring_off, r0, r1)
    doubt = False
    a_on_boundary = False
    for r in range(r0, r1):
        lo, hi = ring_off[r], ring_off[r + 1]
        for k in range(lo, hi):
            say = _edge_say(k, lo, hi, xs, ys, ax, ay, bx, by)
            if say == BLOCKED or say == UNSURE:
                return say
            doubt = doubt or say == _DOUBT
            a_on_boundary = a_on_boundary or say == _A_ON
    if not a_on_boundary:  # the first piece starts off the boundary: in or out, as a is
        inside = _point_inside(ax, ay, xs, ys, ring_off, r0, r1)
        if inside == UNSURE:
            return UNSURE
        if inside == 1:
            return BLOCKED
    return UNSURE if doubt else FREE


@leaf_kernel
def _state(ax, ay, bx, by, xs, ys, ring_off, poly_ring, boxes, certified, k
           ):  # pragma: no cover - compiled
    # A segment whose box does not overlap the polygon's open box cannot reach its interior.
    if (max(ax, bx) <= boxes[k, 0] or min(ax, bx) >= boxes[k, 2]
            or max(ay, by) <= boxes[k, 1] or min(ay, by) >= boxes[k, 3]):
        return FREE
    if not certified[k]:
        return UNSURE
    return ring_polygon_state(ax, ay, bx, by, xs, ys, ring_off, poly_ring[k], poly_ring[k + 1])


@leaf_kernel
def ring_segment_verdict(ax, ay, bx, by, xs, ys, ring_off, poly_ring, boxes, certified, grid,
                         cell_start, cell_items):  # pragma: no cover - compiled
    """Return BLOCKED if some polygon certainly blocks a–b, FREE if none does, else UNSURE.

    The polygons are found in the box grid's cells along a–b, piece by piece, as
    :func:`igpath.kernels.segments.segment_verdict` walks them.
    """
    cell = grid[2]
    verdict = FREE
    if cell <= 0.0:
        for k in range(len(boxes)):
            s = _state(ax, ay, bx, by, xs, ys, ring_off, poly_ring, boxes, certified, k)
            if s == BLOCKED:
                return BLOCKED
            if s == UNSURE:
                verdict = UNSURE
        return verdict
    nx, ny = int(grid[3]), int(grid[4])
    pieces, pad = _pieces(ax, ay, bx, by, cell)
    for p in range(pieces):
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
                        continue  # tested in the piece where a–b can enter it
                    s = _state(ax, ay, bx, by, xs, ys, ring_off, poly_ring, boxes, certified, k)
                    if s == BLOCKED:
                        return BLOCKED
                    if s == UNSURE:
                        verdict = UNSURE
    return verdict


@kernel
def ring_blocked_states(a, b, xs, ys, ring_off, poly_ring, boxes, certified, grid, cell_start,
                        cell_items):  # pragma: no cover - compiled
    """Return, per segment a[i]–b[i], BLOCKED, FREE or UNSURE, shape (K,) int8."""
    out = np.empty(len(a), dtype=np.int8)
    for i in range(len(a)):
        out[i] = ring_segment_verdict(a[i, 0], a[i, 1], b[i, 0], b[i, 1], xs, ys, ring_off,
                                      poly_ring, boxes, certified, grid, cell_start, cell_items)
    return out


@leaf_kernel
def ring_path_verdict(path, start, goal, xs, ys, ring_off, poly_ring, boxes, certified, grid,
                      cell_start, cell_items):  # pragma: no cover - compiled
    """:func:`igpath.kernels.pathcheck.path_verdict` against packed general polygons.

    Returns ``(code, leg, moving)`` with the same codes, in the same order of checks.
    """
    code, moving = path_ends(path, start, goal)
    if code != PATH_OK:
        return code, -1, moving
    unsure = False
    for i in range(len(path) - 1):
        verdict = ring_segment_verdict(path[i, 0], path[i, 1], path[i + 1, 0], path[i + 1, 1],
                                       xs, ys, ring_off, poly_ring, boxes, certified, grid,
                                       cell_start, cell_items)
        if verdict == BLOCKED:  # after an unsure leg GEOS must say which leg enters first
            return (PATH_UNSURE if unsure else PATH_LEG_BLOCKED), (-1 if unsure else i), moving
        if verdict == UNSURE:
            unsure = True
    return (PATH_UNSURE if unsure else PATH_OK), -1, moving
