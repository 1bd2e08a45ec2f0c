"""Does a segment enter a convex polygon's interior? Certain answers in NumPy, else none.

The brute-force oracles (:mod:`igpath.bench.oracle`) ask this of thousands of segments per
scene. GEOS's exact DE-9IM answer (``relate_pattern(..., "T********")``) costs microseconds a
pair; almost every pair is far from a tie, and a sign decided past a wide margin needs no
exact arithmetic. :class:`ConvexInteriors` answers those pairs in bulk and leaves the rest,
and every polygon it cannot certify as strictly convex, to GEOS. It uses nothing of igpath's
planners or kernels: the oracle stays independent of what it checks.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import shapely

__all__ = ["ConvexInteriors"]


class ConvexInteriors:
    """Certain answers, in NumPy, to "does the open segment meet the open polygon?".

    For each convex polygon (counter-clockwise here whatever its input order) a segment is
    certainly *free* of it when one of the polygon's edge lines has both end points on its
    closed outer side, or when the polygon lies on one closed side of the segment's line
    (the tangent legs of a visibility graph); it is certainly *blocked* when a point of the
    open segment is strictly inside every edge. Each sign is decided only past a margin of
    1e-10·M² (M: the largest coordinate), many orders above the rounding of the cross
    products (~30 ulp·M²), or where the product is exactly zero because the point *is* a
    vertex of the polygon. Pairs decided neither way, and polygons that are not certainly
    strictly convex, are left to GEOS's exact predicate.

    Parameters
    ----------
    polygons : sequence of numpy.ndarray
        The polygons' vertices.
    """

    def __init__(self, polygons: Sequence[np.ndarray]) -> None:
        k = max((len(p) for p in polygons), default=1)
        verts = np.zeros((len(polygons), k, 2))
        ends = np.zeros((len(polygons), k, 2))  # each edge's end: the vertices rolled by one
        self.convex = np.zeros(len(polygons), dtype=bool)
        self.boxes = np.zeros((len(polygons), 4))
        self.centres = np.zeros((len(polygons), 2))
        self.radii = np.zeros(len(polygons))
        big = max((float(np.abs(p).max()) for p in polygons if len(p)), default=1.0)
        self.margin_scale = big
        for i, p in enumerate(polygons):
            p = np.asarray(p, dtype=np.float64)
            if len(p) and np.array_equal(p[0], p[-1]):
                p = p[:-1]
            if len(p) < 3:
                continue
            x, y = p[:, 0], p[:, 1]
            if float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)) < 0:
                p = p[::-1]
            e = np.roll(p, -1, axis=0) - p
            turn = e[:, 0] * np.roll(e, -1, axis=0)[:, 1] - e[:, 1] * np.roll(e, -1, axis=0)[:, 0]
            # Strict left turns everywhere on a valid (simple) ring: strictly convex.
            self.convex[i] = bool(np.all(turn > 1e-10 * big * big)
                                  and shapely.is_valid(shapely.Polygon(p)))
            # Pad by repeating the first edge: a repeated edge or vertex adds no constraint.
            verts[i, :len(p)] = p
            verts[i, len(p):] = p[0]
            ends[i, :len(p)] = np.roll(p, -1, axis=0)
            ends[i, len(p):] = p[1]
            self.boxes[i] = (*p.min(axis=0), *p.max(axis=0))
            centre = 0.5 * (self.boxes[i, :2] + self.boxes[i, 2:])
            self.centres[i] = centre
            # Every vertex (so the polygon) lies in this disc, widened past all rounding.
            self.radii[i] = float(np.hypot(*(p - centre).T).max()) * (1 + 1e-9) + 1e-9 * big
        # Coordinates apart, so that gathering a pair's polygon is one contiguous row each.
        self.vx, self.vy = verts[..., 0].copy(), verts[..., 1].copy()
        self.wx, self.wy = ends[..., 0].copy(), ends[..., 1].copy()

    def candidates(self, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Return the (segment, polygon) index pairs that may meet (the others cannot).

        A pair may meet when the closed bounding boxes meet and the segment comes within
        the polygon's disc (its distance to the disc's centre, computed to ~10 ulp of the
        coordinates, not past the radius widened by 1e-9 of them).
        """
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        box = self.boxes
        meet = ((lo[:, None, 0] <= box[None, :, 2]) & (hi[:, None, 0] >= box[None, :, 0])
                & (lo[:, None, 1] <= box[None, :, 3]) & (hi[:, None, 1] >= box[None, :, 1]))
        seg, poly = np.nonzero(meet)
        sa, d = a[seg], b[seg] - a[seg]
        c = self.centres[poly] - sa
        dd = np.einsum("ij,ij->i", d, d)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.clip(np.einsum("ij,ij->i", c, d) / dd, 0.0, 1.0)
        t = np.where(dd > 0, t, 0.0)
        gap = c - t[:, None] * d
        # Widened once more by the segments' own scale, should they reach far beyond.
        scale = max(float(np.abs(a).max(initial=0.0)), float(np.abs(b).max(initial=0.0)))
        near = np.einsum("ij,ij->i", gap, gap) <= (self.radii[poly] + 1e-9 * scale) ** 2
        return seg[near], poly[near]

    def verdict(self, a: np.ndarray, b: np.ndarray, poly: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
        """Return ``(free, blocked)``: which pairs are certainly free, certainly blocked.

        Parameters
        ----------
        a, b : numpy.ndarray
            Segment end points, shape (P, 2), ``a != b``.
        poly : numpy.ndarray
            The polygon of each pair, shape (P,).
        """
        big = max(self.margin_scale, float(np.abs(a).max(initial=0.0)),
                  float(np.abs(b).max(initial=0.0)))
        m = 1e-10 * big * big
        free = np.zeros(len(a), dtype=bool)
        blocked = np.zeros(len(a), dtype=bool)
        # 1. The polygon on one closed side of the segment's line (a vertex that *is* an
        # end point is on the line exactly).
        rest = np.flatnonzero(self.convex[poly])
        vx, vy = self.vx[poly[rest]], self.vy[poly[rest]]  # (R, K)
        ax, ay, bx, by = (c[rest][:, None] for c in (a[:, 0], a[:, 1], b[:, 0], b[:, 1]))
        lc = (bx - ax) * (vy - ay) - (by - ay) * (vx - ax)
        on = _exact_zero(lc, ((vx, vy), (vx, vy)), ((ax, ay), (bx, by)))
        done = np.all((lc > m) | on, axis=1) | np.all((lc < -m) | on, axis=1)
        free[rest[done]] = True
        keep = ~done
        rest, vx, vy = rest[keep], vx[keep], vy[keep]
        ax, ay, bx, by = ax[keep], ay[keep], bx[keep], by[keep]
        # 2. Both end points on the closed outer side of one edge line (an end point that
        # is an end of the edge has a cross product of exactly zero, computed and true).
        wx, wy = self.wx[poly[rest]], self.wy[poly[rest]]
        ex, ey = wx - vx, wy - vy
        ca = ex * (ay - vy) - ey * (ax - vx)
        cb = ex * (by - vy) - ey * (bx - vx)
        on_a = _exact_zero(ca, ((vx, vy), (wx, wy)), ((ax, ay), (ax, ay)))
        on_b = _exact_zero(cb, ((vx, vy), (wx, wy)), ((bx, by), (bx, by)))
        done = np.any(((ca < -m) | on_a) & ((cb < -m) | on_b), axis=1)
        free[rest[done]] = True
        keep = ~done
        rest, vx, vy, ex, ey = rest[keep], vx[keep], vy[keep], ex[keep], ey[keep]
        ax, ay, bx, by, ca, cb = ax[keep], ay[keep], bx[keep], by[keep], ca[keep], cb[keep]
        # 3. A point of the open segment strictly inside every edge: the middle of the
        # t-interval where each edge's affine c(t) = ca + t (cb − ca) is positive, checked.
        beta = cb - ca
        with np.errstate(divide="ignore", invalid="ignore"):
            root = -ca / beta
        lo = np.max(np.where(beta > 0, root, 0.0), axis=1, initial=0.0)
        hi = np.min(np.where(beta < 0, root, 1.0), axis=1, initial=1.0)
        t = 0.5 * (np.maximum(lo, 0.0) + np.minimum(hi, 1.0))
        t = np.where((t > 0.0) & (t < 1.0), t, 0.5)[:, None]
        mx, my = ax + t * (bx - ax), ay + t * (by - ay)
        inside = np.all(ex * (my - vy) - ey * (mx - vx) > m, axis=1)
        blocked[rest[inside]] = True
        return free, blocked


def _exact_zero(c: np.ndarray, corners: tuple, points: tuple) -> np.ndarray:
    """Where ``c`` is zero because a polygon corner *is* the point: zero, computed and true.

    ``corners`` and ``points`` are two (x, y) pairs each: entry (i, k) is marked where
    ``c[i, k] == 0`` and corner k of row i equals the point of row i, for either pair. Only
    the (few) exact zeros are compared.
    """
    out = np.zeros(c.shape, dtype=bool)
    rows, cols = np.nonzero(c == 0.0)
    if len(rows):
        hit = np.zeros(len(rows), dtype=bool)
        for (cx, cy), (px, py) in zip(corners, points, strict=True):
            hit |= ((cx[rows, cols] == px[rows, 0]) & (cy[rows, cols] == py[rows, 0]))
        out[rows[hit], cols[hit]] = True
    return out
