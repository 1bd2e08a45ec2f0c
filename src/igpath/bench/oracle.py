"""Checks of planner answers that do not use igpath's own checker (contract suite and soak).

``check_path`` re-derives every promise of a SUCCESS path with plain Shapely on the *raw*
obstacles (their convex hulls for the hull model): the path starts at the start, ends at the
goal, no leg enters an obstacle's interior and every leg keeps the clearance. A small
tolerance scaled to the coordinates absorbs the rounding of the local→world frame shift.

``shortest_free_length`` is a brute-force visibility-graph oracle (all vertex pairs,
Dijkstra): the length of the shortest path around a set of disjoint polygons, or ``inf``
when none exists. It tells whether a path exists, so a planner's FAILED can be counted
against queries that were solvable. ``path_exists`` answers the same question for the
``polygon`` model (concave obstacles, holes, enclosed goals) from the free space's connected
components, in plain Shapely on the raw polygons.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence

import numpy as np
import shapely

__all__ = ["tolerance", "Reference", "check_path", "shortest_free_length",
           "rejection_is_justified", "VisibilityOracle", "path_exists"]

_EPS = float(np.finfo(np.float64).eps)


def tolerance(*arrays: np.ndarray | Sequence[np.ndarray]) -> float:
    """Return a distance slack of ~1000 ulp of the largest coordinate involved (at least 1.0)."""
    biggest = 1.0
    for a in arrays:
        if isinstance(a, np.ndarray):
            parts = [a]
        else:
            parts = [np.asarray(p) for p in a]
        for p in parts:
            if p.size:
                biggest = max(biggest, float(np.abs(p).max()))
    return 1e3 * _EPS * biggest


class Reference:
    """The shapes a path must avoid, prepared once per scene.

    Parameters
    ----------
    obstacles : sequence of numpy.ndarray
        The raw obstacle rings, world coordinates.
    model : {"hull", "polygon"}
        ``hull``: each obstacle's convex hull (computed here with Shapely, not by igpath);
        ``polygon``: the polygon itself (made valid).
    """

    def __init__(self, obstacles: Sequence[np.ndarray], model: str = "hull") -> None:
        self.rings = [np.asarray(o, dtype=np.float64) for o in obstacles]
        self.model = model
        polys = []
        for ring in self.rings:
            poly = shapely.Polygon(ring)
            polys.append(shapely.convex_hull(poly) if model == "hull" else shapely.make_valid(poly))
        self.polys = np.array(polys, dtype=object)
        self.tol = tolerance(self.rings)
        self.cores = np.array([p.buffer(-self.tol) for p in polys], dtype=object)
        shapely.prepare(self.polys)
        shapely.prepare(self.cores)


    def clearance_of(self, path: np.ndarray) -> float:
        """Smallest distance from the polyline ``path`` to any obstacle (inf if none)."""
        if len(self.polys) == 0:
            return math.inf
        path = np.asarray(path, dtype=np.float64)
        line = (shapely.LineString(path) if len(np.unique(path, axis=0)) > 1
                else shapely.Point(path[0]))
        with np.errstate(divide="ignore", invalid="ignore"):  # see check_path
            return float(shapely.distance(line, self.polys).min())


def check_path(path: np.ndarray, start: np.ndarray, goal: np.ndarray, reference: Reference,
               clearance: float, excused: tuple[int, int] = (0, 0)) -> str | None:
    """Return None if ``path`` keeps every promise, else a description of the first breach.

    Parameters
    ----------
    path : numpy.ndarray
        Waypoints in world coordinates, shape (N, 2).
    start, goal : numpy.ndarray
        The query.
    reference : Reference
        What the path must avoid.
    clearance : float
        The clearance promised (0 for none).
    excused : (int, int)
        How many legs at the start and at the goal lead out of a clearance margin (the
        front's ``margin_legs_start``/``_goal``): they must enter no obstacle but need not
        keep the clearance.
    """
    path = np.asarray(path, dtype=np.float64)
    if path.ndim != 2 or path.shape[1] != 2 or len(path) < 2:
        return f"path has shape {path.shape}"
    if not np.all(np.isfinite(path)):
        return "path has non-finite waypoints"
    if not np.array_equal(path[0], start):
        return f"path begins at {path[0].tolist()}, not at the start {start.tolist()}"
    if not np.array_equal(path[-1], goal):
        return f"path ends at {path[-1].tolist()}, not at the goal {goal.tolist()}"
    if len(reference.polys) == 0:
        return None
    tol = max(reference.tol, tolerance(path, start, goal))
    legs = np.array([shapely.LineString([a, b]) if not np.array_equal(a, b) else shapely.Point(a)
                     for a, b in zip(path[:-1], path[1:], strict=True)], dtype=object)
    # A leg of length ~1e-167 makes GEOS divide by an underflowed zero; the distance is
    # still right, so the floating-point flag is not an error here.
    with np.errstate(divide="ignore", invalid="ignore"):
        dist = shapely.distance(legs[:, None], reference.polys[None, :])
    short = dist < max(clearance - tol - 1e-9 * clearance, 0.0)
    short[:excused[0]] = False
    short[len(short) - excused[1]:] = False
    for leg, k in zip(*np.nonzero(short), strict=True):
        a, b = path[leg], path[leg + 1]
        return (f"leg {leg} {a.tolist()} -> {b.tolist()} is {dist[leg, k]!r} from obstacle "
                f"{k}, below the clearance {clearance!r}")
    for leg, k in zip(*np.nonzero(dist == 0.0), strict=True):
        core = reference.cores[k]
        if not core.is_empty and shapely.intersects(legs[leg], core):
            a, b = path[leg], path[leg + 1]
            depth = shapely.intersection(legs[leg], reference.polys[k]).length
            return (f"leg {leg} {a.tolist()} -> {b.tolist()} enters obstacle {k} "
                    f"(length {depth!r} inside)")
    return None


def rejection_is_justified(point: np.ndarray, reference: Reference, clearance: float,
                           merged_covers: Sequence[np.ndarray]) -> bool:
    """Tell whether a start/goal rejection is fair: the point is in an obstacle or its zone.

    The clearance zone is allowed to reach 1.09 α from an obstacle (a polygon tangent to the
    disc offset bulges at the corners by at most 1/cos(π/8) with two segments per quarter
    circle) and to fill a merged cover.
    """
    p = shapely.Point(point)
    tol = max(reference.tol, tolerance(point))
    for poly in reference.polys:
        if poly.contains(p) or shapely.distance(poly.boundary, p) <= tol:
            return True  # inside, or on the boundary to within rounding: either verdict fair
        if clearance > 0 and poly.distance(p) < 1.09 * clearance + tol:
            return True
    return any(shapely.Polygon(c).buffer(tol).contains(p) for c in merged_covers)


class VisibilityOracle:
    """Brute-force visibility graph around disjoint convex polygons, built once, queried often.

    Candidate edges are all vertex pairs that are tangent to their polygons at both ends
    (a shortest path only ever leaves a convex polygon along a tangent); a near-degenerate
    tangent test keeps the pair, so the filter can only add candidates, never lose one.
    Every candidate is then tested with Shapely's exact DE-9IM predicate, and a query adds
    the start and the goal and runs Dijkstra.

    Parameters
    ----------
    polygons : sequence of numpy.ndarray
        Pairwise disjoint convex polygons, counter-clockwise.
    """

    def __init__(self, polygons: Sequence[np.ndarray]) -> None:
        polygons = [np.asarray(p, dtype=np.float64) for p in polygons]
        self.nodes = np.vstack(polygons) if polygons else np.empty((0, 2))
        sizes = np.array([len(p) for p in polygons], dtype=np.intp)
        first = np.repeat(np.cumsum(sizes) - sizes, sizes)
        local = np.arange(len(self.nodes)) - first
        size = np.repeat(sizes, sizes)
        self._prev = first + (local - 1) % np.maximum(size, 1)
        self._next = first + (local + 1) % np.maximum(size, 1)
        self.geoms = np.array([shapely.Polygon(p) for p in polygons], dtype=object)
        self.tree = shapely.STRtree(self.geoms) if len(self.geoms) else None
        if len(self.geoms):
            shapely.prepare(self.geoms)
        n = len(self.nodes)
        ii, jj = np.triu_indices(n, k=1)
        keep = self._tangent(ii, self.nodes[jj]) & self._tangent(jj, self.nodes[ii])
        ii, jj = ii[keep], jj[keep]
        free = self._free(self.nodes[ii], self.nodes[jj])
        ii, jj = ii[free], jj[free]
        w = np.hypot(*(self.nodes[jj] - self.nodes[ii]).T)
        self.adjacency: list[list[tuple[int, float]]] = [[] for _ in range(n)]
        for a, b, d in zip(ii.tolist(), jj.tolist(), w.tolist(), strict=True):
            self.adjacency[a].append((b, d))
            self.adjacency[b].append((a, d))

    def _tangent(self, at: np.ndarray, other: np.ndarray) -> np.ndarray:
        """Whether the line from vertex ``at`` to ``other`` has both neighbours on one side."""
        u = self.nodes[at]
        w = other - u
        p, q = self.nodes[self._prev[at]] - u, self.nodes[self._next[at]] - u
        s1 = w[:, 0] * p[:, 1] - w[:, 1] * p[:, 0]
        s2 = w[:, 0] * q[:, 1] - w[:, 1] * q[:, 0]
        scale = np.hypot(*w.T) * np.maximum(np.hypot(*p.T), np.hypot(*q.T))
        slack = 1e-9 * scale * scale
        return s1 * s2 >= -slack

    def _free(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        free = np.ones(len(a), dtype=bool)
        if self.tree is None or len(a) == 0:
            return free
        same = np.all(a == b, axis=1)
        lines = np.empty(len(a), dtype=object)
        if (~same).any():
            lines[~same] = shapely.linestrings(np.stack([a[~same], b[~same]], axis=1))
        if same.any():
            lines[same] = shapely.points(a[same])
        seg_idx, poly_idx = self.tree.query(lines, predicate="intersects")
        if len(seg_idx):
            blocked = shapely.relate_pattern(lines[seg_idx], self.geoms[poly_idx], "T********")
            free[np.unique(seg_idx[blocked])] = False
        return free

    def _visible_from(self, point: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Vertices visible from ``point`` along a tangent, and their distances."""
        n = len(self.nodes)
        if n == 0:
            return np.empty(0, dtype=np.intp), np.empty(0)
        idx = np.arange(n)
        idx = idx[self._tangent(idx, np.broadcast_to(point, (n, 2)))]
        idx = idx[self._free(np.broadcast_to(point, (len(idx), 2)), self.nodes[idx])]
        return idx, np.hypot(*(self.nodes[idx] - point).T)

    def shortest(self, start: np.ndarray, goal: np.ndarray) -> float:
        """Length of the shortest start→goal path entering no polygon (inf if none)."""
        start, goal = np.asarray(start, float), np.asarray(goal, float)
        if np.array_equal(start, goal):
            return 0.0
        if self._free(start[None, :], goal[None, :])[0]:
            return float(math.hypot(*(goal - start)))
        s_idx, s_dist = self._visible_from(start)
        g_idx, g_dist = self._visible_from(goal)
        to_goal = dict(zip(g_idx.tolist(), g_dist.tolist(), strict=True))
        dist: dict[int, float] = {}
        heap = [(d, v) for v, d in zip(s_idx.tolist(), s_dist.tolist(), strict=True)]
        heapq.heapify(heap)
        best = math.inf
        while heap:
            d, u = heapq.heappop(heap)
            if d >= best:
                break
            if u in dist:
                continue
            dist[u] = d
            if u in to_goal:
                best = min(best, d + to_goal[u])
            for v, w in self.adjacency[u]:
                if v not in dist:
                    heapq.heappush(heap, (d + w, v))
        return best


def shortest_free_length(start: np.ndarray, goal: np.ndarray,
                         polygons: Sequence[np.ndarray]) -> float:
    """Length of the shortest start→goal path that enters no polygon's interior (inf if none).

    A one-off :class:`VisibilityOracle` query.

    Parameters
    ----------
    start, goal : numpy.ndarray
        Shape (2,), outside every polygon's interior.
    polygons : sequence of numpy.ndarray
        Pairwise disjoint polygons.
    """
    return VisibilityOracle(polygons).shortest(start, goal)


def path_exists(start: np.ndarray, goal: np.ndarray, obstacles: Sequence[np.ndarray],
                clearance: float) -> bool:
    """Whether a path from ``start`` to ``goal`` keeps ``clearance`` from the raw polygons.

    The polygons themselves (made valid, unioned: the ``polygon`` model), not their hulls.
    The free space is a box around everything minus the union grown by the clearance; a
    path exists when the start and the goal lie in one connected piece of it. Pieces that
    touch (at clearance 0 two obstacles may meet at a single point, which a path may pass)
    count as one. GEOS places a buffer's vertices on the offset arc, so the grown union is
    slightly *smaller* than the exact offset and the free space slightly larger: the answer
    errs towards "a path exists", never towards "no path".

    Parameters
    ----------
    start, goal : numpy.ndarray
        Shape (2,), outside every obstacle's clearance zone (as igpath requires).
    obstacles : sequence of numpy.ndarray
        The raw obstacle rings, world coordinates.
    clearance : float
        The clearance a path must keep (0 for none).

    Returns
    -------
    bool
    """
    start, goal = np.asarray(start, np.float64), np.asarray(goal, np.float64)
    if not len(obstacles) or np.array_equal(start, goal):
        return True
    tol = tolerance(list(obstacles), start, goal)
    union = shapely.union_all([shapely.make_valid(shapely.Polygon(o)) for o in obstacles])
    grown = union.buffer(clearance - 2 * tol, quad_segs=32) if clearance > 2 * tol else union
    lo = np.minimum(np.min([np.min(o, axis=0) for o in obstacles], axis=0),
                    np.minimum(start, goal))
    hi = np.maximum(np.max([np.max(o, axis=0) for o in obstacles], axis=0),
                    np.maximum(start, goal))
    pad = 4.0 * clearance + 0.1 * float(np.max(hi - lo)) + 1.0
    free = shapely.difference(shapely.box(*(lo - pad), *(hi + pad)), grown)
    pieces = [p for p in shapely.get_parts(free) if isinstance(p, shapely.Polygon)]
    group = list(range(len(pieces)))

    def root(i: int) -> int:
        while group[i] != i:
            group[i] = group[group[i]]
            i = group[i]
        return i

    for i in range(len(pieces)):
        for j in range(i + 1, len(pieces)):
            if shapely.distance(pieces[i], pieces[j]) <= tol:
                group[root(i)] = root(j)
    near_start = {root(i) for i, p in enumerate(pieces)
                  if shapely.distance(p, shapely.Point(start)) <= tol}
    near_goal = {root(i) for i, p in enumerate(pieces)
                 if shapely.distance(p, shapely.Point(goal)) <= tol}
    return bool(near_start & near_goal)
