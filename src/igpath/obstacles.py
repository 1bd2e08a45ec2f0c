"""The obstacle model (paper §II): convex covers, merged when they touch, behind a spatial index.

Raw obstacles — point sequences, (N, 2) arrays, Shapely Polygons or MultiPolygons, in any
winding, concave, self-intersecting or with duplicate vertices — are normalised once into
counter-clockwise convex polygons (Algorithm 1). Obstacles whose covers overlap or touch are
replaced by the hull of their union, repeatedly, because no path passes between touching
obstacles. The result is an :class:`ObstacleSet`: the polygons, which inputs each came from,
and an STRtree that answers the segment queries the planners ask.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely
from shapely import STRtree

from .geometry.covers import convex_covers, merge_touching, polygon_array, split_raw_obstacles
from .geometry.inflation import inflate_all  # noqa: F401  (kept importable from here)
from .geometry.predicates import INTERIORS_MEET, segment_geometry, vector_cross
from .kernels import switch as kernel_switch  # light: numba is imported only when used

__all__ = [
    "ObstacleSet",
    "convex_covers",
    "merge_touching",
    "inflate_all",
    "split_raw_obstacles",
]


# Segments sent to the tree per batch (bounds the memory of one query).
_CHECK_BATCH = 1 << 16


def _read_only(arr: np.ndarray) -> np.ndarray:
    arr = np.asarray(arr, dtype=np.float64)
    if arr.flags.writeable:
        arr = arr.copy()
        arr.flags.writeable = False
    return arr


#: Kept importable from here (the name before the covers moved to geometry.covers).
_polygon_array = polygon_array


def _pack(vertices: Sequence[np.ndarray] | None) -> Any:
    """Pack convex polygons for the compiled kernels; None without vertices or numba."""
    if vertices is None or not kernel_switch.available():
        return None
    from .kernels.segments import pack_convex  # imports numba: only when it is there

    return pack_convex(vertices)


@dataclass(eq=False, frozen=True)
class ObstacleSet:
    """Pairwise disjoint polygon obstacles with a spatial index: the validity checker.

    Read-only once built (vertex arrays included), so one set can be shared by every
    planner of a workspace.

    Parameters
    ----------
    geoms : numpy.ndarray of shapely.Polygon
        The obstacles.
    sources : list of tuple of int
        The input indices behind each obstacle (several when obstacles were merged).
    vertices : sequence of numpy.ndarray, optional
        Counter-clockwise vertex arrays when every obstacle is convex (the planners of the
        paper need them); ``None`` for general polygons.
    """

    geoms: np.ndarray
    sources: tuple[tuple[int, ...], ...]
    vertices: tuple[np.ndarray, ...] | None = None
    tree: STRtree = field(init=False, repr=False)
    #: Segments longer than this are looked up in the tree piece by piece (see _candidates).
    piece_length: float = field(init=False, repr=False)
    #: ``(xmin, ymin, xmax, ymax)`` around every non-empty obstacle; None without one.
    extent: tuple[float, float, float, float] | None = field(init=False, repr=False)
    #: The convex polygons packed for the compiled kernels, on first use (None before, and
    #: for general polygons or without numba); see :mod:`igpath.kernels.segments`.
    pack: Any = field(init=False, repr=False)
    #: The last point :meth:`containing` answered with the kernels, and its answer.
    last_inside: Any = field(init=False, repr=False)
    #: Whether every polygon's ring is its vertex array closed (see :meth:`rings_are_vertices`).
    rings_match: Any = field(init=False, repr=False)
    #: The polygons' rings packed for the compiled kernels, on first use (see :meth:`ring_pack`).
    rings: Any = field(init=False, repr=False)
    #: How often each use of the rings asked for them before they were packed.
    ring_asks: Any = field(init=False, repr=False)

    def __post_init__(self) -> None:
        init = object.__setattr__  # frozen: the fields are set once, here
        init(self, "sources", tuple(tuple(s) for s in self.sources))
        if self.vertices is not None:
            init(self, "vertices", tuple(_read_only(v) for v in self.vertices))
        init(self, "tree", STRtree(self.geoms))
        shapely.prepare(self.geoms)
        self.geoms.flags.writeable = False
        piece_length, extent = np.inf, None
        if len(self.geoms):
            box = shapely.bounds(self.geoms)
            diagonal = np.hypot(box[:, 2] - box[:, 0], box[:, 3] - box[:, 1])
            length = 2.0 * float(np.nanmedian(diagonal)) if np.isfinite(diagonal).any() else 0.0
            piece_length = length if length > 0 else np.inf
            box = box[np.isfinite(box).all(axis=1)]  # an empty polygon has NaN bounds
            if len(box):
                lo, hi = box[:, :2].min(axis=0), box[:, 2:].max(axis=0)
                extent = (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))
        init(self, "piece_length", piece_length)
        init(self, "extent", extent)
        init(self, "pack", None)  # packed on the first query with the kernels on
        init(self, "last_inside", None)
        init(self, "rings_match", None)
        init(self, "rings", None)
        init(self, "ring_asks", {})

    def kernel_pack(self) -> Any:
        """Return the packed polygons when the kernels are on, else None (GEOS decides)."""
        if self.vertices is None or not kernel_switch.enabled():
            return None
        if self.pack is None:  # a cache: the set stays logically immutable
            object.__setattr__(self, "pack", _pack(self.vertices))
        return self.pack

    def ring_pack(self) -> Any:
        """Return the polygons' rings packed for the kernels when they are on, else None.

        Any polygons (concave, with holes; :mod:`igpath.kernels.rings`): the legs of the
        polygon model and the checker's clearance at every size use it. None without
        obstacles or with the kernels off (a polygon it cannot certify is left to GEOS).
        """
        if len(self.geoms) == 0 or not kernel_switch.enabled():
            return None
        if self.rings is None:  # a cache: the set stays logically immutable
            from .kernels.rings import pack_rings  # imports numba: only when it is used

            object.__setattr__(self, "rings", pack_rings(self.geoms))
        return self.rings

    def reused_ring_pack(self, use: str, segments: int) -> Any:
        """Return :meth:`ring_pack` once ``use`` has asked about enough segments (else None).

        Packing costs a few µs a polygon, GEOS ~15 µs a leg (more for a clearance): the
        rings are packed once ``use`` (``"legs"``, ``"clearance"``) has asked about
        ``8 + N / 8`` segments in all, what GEOS would have spent on them by then, so a set
        asked once or twice — the 3-D checker's per-run footprints, a one-off query at
        100,000 obstacles — is left to GEOS, and a workspace's set is packed after its
        first queries. The answers are the same either way.
        """
        if self.rings is None and kernel_switch.enabled():
            asks = self.ring_asks
            asks[use] = asks.get(use, 0) + segments
            if asks[use] < 8 + len(self.geoms) / 8:
                return None
        return self.ring_pack()

    def leg_pack(self, segments: int = 1) -> Any:
        """Return the pack that decides legs, None for GEOS: the convex one, else rings.

        ``segments``: how many legs the caller asks about (see :meth:`reused_ring_pack`).
        """
        pack = self.kernel_pack()
        if pack is not None or self.vertices is not None:
            return pack
        return self.reused_ring_pack("legs", segments)

    def rings_are_vertices(self) -> bool:
        """Return True if each polygon is exactly its vertex array, closed, and has no hole.

        Then a kernel that walks the packed vertices walks the rings GEOS walks, in the same
        order (the checker's clearance kernel relies on it). Found out once.
        """
        if self.rings_match is None:
            match = self.vertices is not None and not shapely.get_num_interior_rings(
                self.geoms).any()
            if match and len(self.geoms):
                rings = [np.vstack([v, v[:1]]) for v in self.vertices]
                coords = shapely.get_coordinates(self.geoms)
                match = len(coords) == sum(len(r) for r in rings) and bool(
                    np.array_equal(coords, np.concatenate(rings)))
            object.__setattr__(self, "rings_match", bool(match))  # a cache
        return self.rings_match

    def _piece_boxes(self, a: np.ndarray, b: np.ndarray) -> np.ndarray | None:
        """Boxes around pieces of a long segment a–b, in order from a; None for a short one.

        A long segment's own bounding box covers a large part of the map, so the tree
        would offer most obstacles. Boxes around pieces about two obstacles long cover the
        segment with an area proportional to its length instead. They are grown by a few
        ulps, so the rounding of the piece ends never uncovers the segment; exact tests then
        run on the whole segment, so answers are unchanged.
        """
        d = b - a
        ratio = math.hypot(d[0], d[1]) / self.piece_length
        if not ratio > 4:  # also for NaN (an empty set's piece length is inf or nan)
            return None
        pieces = min(math.ceil(ratio), 4096)
        t = np.linspace(0.0, 1.0, pieces + 1)[:, None]
        pts = a + t * d
        pts[0], pts[-1] = a, b
        pad = 16 * np.finfo(np.float64).eps * float(np.abs(pts).max())
        lo = np.minimum(pts[:-1], pts[1:]) - pad
        hi = np.maximum(pts[:-1], pts[1:]) + pad
        return shapely.box(lo[:, 0], lo[:, 1], hi[:, 0], hi[:, 1])

    def _candidates(self, a: np.ndarray, b: np.ndarray) -> np.ndarray | None:
        """Obstacles whose bounding boxes meet a long segment a–b; None for a short one."""
        boxes = self._piece_boxes(a, b)
        return None if boxes is None else np.unique(self.tree.query(boxes)[1])

    @classmethod
    def from_convex(
        cls, vertices: Sequence[np.ndarray], sources: Sequence[tuple[int, ...]]
    ) -> ObstacleSet:
        """Build a set of convex obstacles from counter-clockwise vertex arrays.

        Parameters
        ----------
        vertices : sequence of numpy.ndarray
            Convex polygons, counter-clockwise.
        sources : sequence of tuple of int
            Input indices behind each polygon.

        Returns
        -------
        ObstacleSet
        """
        return cls(polygon_array(vertices), tuple(sources), tuple(vertices))

    def __len__(self) -> int:
        return len(self.geoms)

    def name(self, index: int) -> str:
        """Describe obstacle ``index`` by the input obstacles behind it, for messages."""
        src = self.sources[index]
        if len(src) == 1:
            return f"obstacle {src[0]}"
        return "obstacles " + "+".join(str(s) for s in src) + " (merged)"

    def blocking(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Return the indices of the obstacles whose interior the segment a–b meets.

        Parameters
        ----------
        a, b : numpy.ndarray
            End points, shape (2,).

        Returns
        -------
        numpy.ndarray of int
        """
        if len(self.geoms) == 0:
            return np.empty(0, dtype=np.intp)
        pack = self.kernel_pack()
        hits = None if pack is None else pack.blocking(a, b)
        return self.exact_blocking(a, b) if hits is None else hits

    def exact_blocking(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """:meth:`blocking` by GEOS's exact predicate alone (indices in ascending order)."""
        seg = segment_geometry(a, b)
        # The tree's bounding-box query is the paper's Formula 1; the exact test follows.
        hits = self._candidates(a, b)
        if hits is None:
            hits = self.tree.query(seg, predicate="intersects")
        if len(hits) == 0:
            return hits
        return np.sort(hits[shapely.relate_pattern(seg, self.geoms[hits], INTERIORS_MEET)])

    def blocked_segments(self, a: np.ndarray, b: np.ndarray, *, split_long: bool = True,
                         kernels: bool = True) -> np.ndarray:
        """Return, for many segments at once, whether each meets an obstacle's interior.

        The same answers as :meth:`blocking` segment by segment, with one tree query and
        one exact predicate call per batch of segments.

        Parameters
        ----------
        a, b : numpy.ndarray
            End points, shape (K, 2) each.
        split_long : bool
            Look long segments up piece by piece (see :meth:`blocking`), which pays when
            a few long segments cross a large map; False sends every segment to the tree
            in batches (many long segments, as a visibility graph has). The answers are
            the same either way.
        kernels : bool
            False: GEOS alone (for a caller that found no pack, so it is not asked twice).

        Returns
        -------
        numpy.ndarray of bool
            Shape (K,).
        """
        a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
        out = np.zeros(len(a), dtype=bool)
        if len(a) == 0 or len(self.geoms) == 0:
            return out
        pack = self.leg_pack(len(a)) if kernels else None
        if pack is None:
            batch = np.arange(len(a))
        else:  # the kernel decides what it can; GEOS the segments it cannot
            out, unsure = pack.blocked(a, b)
            if not unsure.any():
                return out
            batch = np.flatnonzero(unsure)
        if split_long:
            d = b[batch] - a[batch]
            long = np.hypot(d[:, 0], d[:, 1]) > 4 * self.piece_length
            for i in batch[long]:
                out[i] = len(self.exact_blocking(a[i], b[i])) > 0
            batch = batch[~long]
        for lo in range(0, len(batch), _CHECK_BATCH):
            short = batch[lo:lo + _CHECK_BATCH]
            segs = shapely.linestrings(np.stack([a[short], b[short]], axis=1))
            degenerate = np.all(a[short] == b[short], axis=1)
            if degenerate.any():
                segs[degenerate] = shapely.points(a[short][degenerate])
            seg_of, geom_of = self.tree.query(segs, predicate="intersects")
            if len(seg_of):
                hit = shapely.relate_pattern(segs[seg_of], self.geoms[geom_of], INTERIORS_MEET)
                out[short[seg_of[hit]]] = True
        return out

    def is_free(self, a: np.ndarray, b: np.ndarray) -> bool:
        """Return True if the segment a–b meets no obstacle's interior."""
        pack = self.leg_pack() if len(self.geoms) else None
        free = None if pack is None else pack.free(a, b)
        return len(self.exact_blocking(a, b)) == 0 if free is None else free

    def first_blocking(self, a: np.ndarray, b: np.ndarray) -> int | None:
        """Return the obstacle that blocks a–b nearest to ``a``, or None if a–b is free.

        Parameters
        ----------
        a, b : numpy.ndarray
            End points, shape (2,).

        Returns
        -------
        int or None
            Index of the blocking obstacle whose crossing with a–b starts nearest to ``a``.
        """
        pack = self.kernel_pack()
        found = -2 if pack is None or len(self.geoms) == 0 else pack.first(a, b)
        if found != -2:  # -2: some obstacle is too close to call; GEOS decides below
            return None if found < 0 else found
        boxes = self._piece_boxes(a, b) if len(self.geoms) else None
        if boxes is None:
            hits = self.exact_blocking(a, b)
            if len(hits) == 0:
                return None
            if len(hits) == 1:
                return int(hits[0])
            return int(hits[int(np.argmin(self._entries(a, b, hits)))])
        # A long segment: test obstacles piece by piece from a, and stop once every piece up
        # to the best entry found so far has been tested — an obstacle entered earlier meets
        # one of those pieces' boxes, so it cannot have been missed.
        seg = segment_geometry(a, b)
        piece_of, geom_of = self.tree.query(boxes)
        order = np.argsort(piece_of, kind="stable")
        piece_of, geom_of = piece_of[order], geom_of[order]
        n = len(boxes)
        length = math.hypot(b[0] - a[0], b[1] - a[1])
        tested = np.zeros(len(self.geoms), dtype=bool)
        best, best_entry = None, math.inf
        done, limit = 0, n
        while done < limit:
            upto = min(limit, done + 4)
            lo, hi = np.searchsorted(piece_of, [done, upto])
            cand = np.unique(geom_of[lo:hi])
            cand = cand[~tested[cand]]
            tested[cand] = True
            if len(cand):
                # The prepared-geometry test is far cheaper than relate; most candidates
                # from the boxes do not meet the segment at all.
                cand = cand[shapely.intersects(seg, self.geoms[cand])]
            if len(cand):
                hits = cand[shapely.relate_pattern(seg, self.geoms[cand], INTERIORS_MEET)]
                if len(hits):
                    entry = self._entries(a, b, hits)
                    k = int(np.argmin(entry))
                    if entry[k] < best_entry:
                        best, best_entry = int(hits[k]), float(entry[k])
                        limit = min(limit, int(best_entry / length * n) + 2)
            done = upto
        return best

    def _entries(self, a: np.ndarray, b: np.ndarray, hits: np.ndarray) -> np.ndarray:
        """Distance from ``a`` to where a–b enters each of the obstacles ``hits``."""
        if self.vertices is None:
            crossings = shapely.intersection(segment_geometry(a, b), self.geoms[hits])
            return shapely.distance(shapely.points(a), crossings)
        # Convex obstacles: where a + t (b - a) enters the intersection of the edges'
        # half-planes (Cyrus–Beck); only used to order obstacles the segment is known to enter.
        d = b - a
        entries = np.empty(len(hits))
        for k, index in enumerate(hits.tolist()):
            v = self.vertices[index]
            e = np.roll(v, -1, axis=0) - v
            normal_dot_d = vector_cross(d, e)
            offset = vector_cross(v - a, e)
            facing = normal_dot_d < 0
            t = (offset[facing] / normal_dot_d[facing]).max() if facing.any() else 0.0
            entries[k] = max(float(t), 0.0)
        return entries * math.hypot(d[0], d[1])

    def surely_outside(self, point: np.ndarray) -> bool:
        """Return True if the kernels certify that no obstacle has ``point`` in its interior.

        False means "ask :meth:`containing`": the point may be inside, on a boundary too
        close to call, or the kernels are off. Where True, :meth:`containing` is empty.
        """
        if len(self.geoms) == 0:
            return True
        pack = self.kernel_pack()
        return pack is not None and pack.free(point, point) is True

    def containing(self, point: np.ndarray) -> np.ndarray:
        """Return the indices of obstacles that have ``point`` in their interior."""
        if len(self.geoms) == 0:
            return np.empty(0, dtype=np.intp)
        pack = self.kernel_pack()
        if pack is not None:
            # A query asks about its start (goal) twice when the grown covers are the covers
            # (clearance 0): the last answer is kept, read-only, for the same point.
            key = (float(point[0]), float(point[1]))
            last = self.last_inside
            if last is not None and last[0] == key:
                return last[1]
            inside = pack.blocking(point, point)  # a point "segment"
            if inside is not None:
                inside.flags.writeable = False
                object.__setattr__(self, "last_inside", (key, inside))
                return inside
        return np.sort(self.tree.query(shapely.points(point), predicate="within"))

    def distance(self, geometry: shapely.Geometry) -> float:
        """Return the smallest distance from ``geometry`` to any obstacle (inf if none)."""
        if len(self.geoms) == 0:
            return float("inf")
        xmin, ymin, xmax, ymax = shapely.bounds(geometry)
        if math.hypot(xmax - xmin, ymax - ymin) > 4 * self.piece_length:  # False for NaN
            # A long path: the obstacle nearest to the whole path is nearest to one of its
            # pieces, so the nearest obstacle of every piece is a complete candidate set.
            coords = shapely.get_coordinates(shapely.segmentize(geometry, self.piece_length))
            pieces = shapely.linestrings(np.stack([coords[:-1], coords[1:]], axis=1))
            nearest = np.unique(self.tree.query_nearest(pieces, all_matches=False)[1])
            return float(shapely.distance(geometry, self.geoms[nearest]).min())
        _, dist = self.tree.query_nearest(geometry, return_distance=True, all_matches=False)
        return float(dist.min()) if len(dist) else float("inf")

