"""Checks of planner answers that do not use igpath's own checker (contract suite and soak).

``check_path`` re-derives every promise of a SUCCESS path with plain Shapely on the *raw*
obstacles (their convex hulls for the hull model): the path starts at the start, ends at the
goal, no leg enters an obstacle's interior and every leg keeps the clearance. A small
tolerance scaled to the coordinates absorbs the rounding of the local→world frame shift.
Only the leg/obstacle pairs an STRtree finds within reach are measured.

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

from .interiors import ConvexInteriors

__all__ = ["tolerance", "Reference", "check_path", "check_paths", "shortest_free_length",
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
        self.tree = shapely.STRtree(self.polys)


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
    return check_paths([path], [start], [goal], reference, clearance, excused)[0]


def check_paths(paths: Sequence[np.ndarray], starts: Sequence[np.ndarray],
                goals: Sequence[np.ndarray], reference: Reference, clearance: float,
                excused: tuple[int, int] = (0, 0)) -> list[str | None]:
    """:func:`check_path` for many paths at once: the same verdicts, fewer GEOS calls.

    Parameters
    ----------
    paths, starts, goals : sequences of numpy.ndarray
        One path and its query each.
    reference, clearance, excused
        As for :func:`check_path`, shared by every path.

    Returns
    -------
    list of str or None
        Per path, what :func:`check_path` returns.
    """
    out: list[str | None] = []
    todo = []
    for i, (path, start, goal) in enumerate(zip(paths, starts, goals, strict=True)):
        path = np.asarray(path, dtype=np.float64)
        out.append(_ends_breach(path, np.asarray(start), np.asarray(goal)))
        if out[-1] is None and len(reference.polys):
            todo.append((i, path, tolerance(path, start, goal)))
    if not todo:
        return out
    legs = _legs(np.vstack([p for _, p, _ in todo]), [len(p) for _, p, _ in todo])
    sizes = np.array([len(p) - 1 for _, p, _ in todo])
    first = np.cumsum(sizes) - sizes
    owner = np.repeat(np.arange(len(todo)), sizes)
    tol = np.maximum(reference.tol, np.array([t for _, _, t in todo]))
    limit = np.maximum(clearance - tol - 1e-9 * clearance, 0.0)
    # Only the pairs within reach can be short or touch: the rest are farther than the
    # limit by a margin far above any rounding of GEOS's distance test.
    # A leg of length ~1e-167 makes GEOS divide by an underflowed zero; the distance is
    # still right, so the floating-point flag is not an error here.
    with np.errstate(divide="ignore", invalid="ignore"):
        leg_of, poly_of = reference.tree.query(legs, predicate="dwithin",
                                               distance=(limit * (1 + 1e-9) + tol)[owner])
        order = np.lexsort((poly_of, leg_of))  # leg by leg, obstacle by obstacle
        leg_of, poly_of = leg_of[order], poly_of[order]
        dist = shapely.distance(legs[leg_of], reference.polys[poly_of])
    cut = np.searchsorted(owner[leg_of], np.arange(len(todo) + 1))
    for t, (i, path, _) in enumerate(todo):
        span = slice(cut[t], cut[t + 1])
        out[i] = _first_breach(path, leg_of[span] - first[t], poly_of[span], dist[span],
                               legs[first[t]:first[t] + sizes[t]], float(limit[t]), reference,
                               clearance, excused)
    return out


def _ends_breach(path: np.ndarray, start: np.ndarray, goal: np.ndarray) -> str | None:
    """Return what is wrong with the path's shape, values or end points, or None."""
    if path.ndim != 2 or path.shape[1] != 2 or len(path) < 2:
        return f"path has shape {path.shape}"
    if not np.all(np.isfinite(path)):
        return "path has non-finite waypoints"
    if not np.array_equal(path[0], start):
        return f"path begins at {path[0].tolist()}, not at the start {start.tolist()}"
    if not np.array_equal(path[-1], goal):
        return f"path ends at {path[-1].tolist()}, not at the goal {goal.tolist()}"
    return None


def _first_breach(path: np.ndarray, leg_of: np.ndarray, poly_of: np.ndarray,
                  dist: np.ndarray, legs: np.ndarray, limit: float, reference: Reference,
                  clearance: float, excused: tuple[int, int]) -> str | None:
    """Return the first leg below the clearance, else the first entering an obstacle."""
    judged = (leg_of >= excused[0]) & (leg_of < len(legs) - excused[1]) & (dist < limit)
    for leg, k, d in zip(leg_of[judged].tolist(), poly_of[judged].tolist(),
                         dist[judged].tolist(), strict=True):
        a, b = path[leg], path[leg + 1]
        return (f"leg {leg} {a.tolist()} -> {b.tolist()} is {d!r} from obstacle "
                f"{k}, below the clearance {clearance!r}")
    for leg, k in zip(leg_of[dist == 0.0].tolist(), poly_of[dist == 0.0].tolist(),
                      strict=True):
        core = reference.cores[k]
        if not core.is_empty and shapely.intersects(legs[leg], core):
            a, b = path[leg], path[leg + 1]
            depth = shapely.intersection(legs[leg], reference.polys[k]).length
            return (f"leg {leg} {a.tolist()} -> {b.tolist()} enters obstacle {k} "
                    f"(length {depth!r} inside)")
    return None


def _legs(points: np.ndarray, lengths: Sequence[int]) -> np.ndarray:
    """Return the legs of paths stacked in ``points`` (``lengths`` waypoints each).

    A leg of length zero is a point.
    """
    stop = np.cumsum(lengths)
    last = np.zeros(len(points), dtype=bool)
    last[stop - 1] = True  # no leg from a path's last waypoint to the next path's first
    a, b = points[:-1][~last[:-1]], points[1:][~last[:-1]]
    same = np.all(a == b, axis=1)
    legs = np.empty(len(a), dtype=object)
    if (~same).any():
        legs[~same] = shapely.linestrings(np.stack([a[~same], b[~same]], axis=1))
    if same.any():
        legs[same] = shapely.points(a[same])
    return legs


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
    Every candidate is then tested for meeting a polygon's interior: in NumPy where a margin
    far above the rounding decides it (:class:`~igpath.bench.interiors.ConvexInteriors`),
    else with Shapely's exact DE-9IM predicate. A query adds the start and the goal and
    runs A* (straight-line heuristic); :meth:`shortest_many` decides many queries' legs in
    one batch.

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
        self._interiors = ConvexInteriors(polygons)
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
        """Whether each segment ``a[i]``–``b[i]`` enters no polygon's interior.

        Pairs that may meet are decided by :class:`~igpath.bench.interiors.ConvexInteriors`
        where it is certain, the rest by Shapely's exact DE-9IM (interiors meet:
        ``T********``).
        """
        free = np.ones(len(a), dtype=bool)
        if self.tree is None or len(a) == 0:
            return free
        seg, poly = self._interiors.candidates(a, b)
        if len(seg) == 0:
            return free
        same = np.all(a[seg] == b[seg], axis=1)
        known_free = np.zeros(len(seg), dtype=bool)
        known_blocked = np.zeros(len(seg), dtype=bool)
        real = ~same
        if real.any():
            known_free[real], known_blocked[real] = self._interiors.verdict(
                a[seg[real]], b[seg[real]], poly[real])
        ask = ~(known_free | known_blocked)
        blocked = known_blocked
        if ask.any():
            sa, sb, sp = a[seg[ask]], b[seg[ask]], poly[ask]
            lines = np.empty(len(sa), dtype=object)
            pts = np.all(sa == sb, axis=1)
            if (~pts).any():
                lines[~pts] = shapely.linestrings(np.stack([sa[~pts], sb[~pts]], axis=1))
            if pts.any():
                lines[pts] = shapely.points(sa[pts])
            blocked = blocked.copy()
            blocked[ask] = shapely.relate_pattern(self.geoms[sp], lines, "T********")
        free[np.unique(seg[blocked])] = False
        return free

    def _visible_from(self, points: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
        """For each point, the vertices it sees along a tangent, and their distances.

        All points' candidate legs are decided in one :meth:`_free` call.
        """
        n = len(self.nodes)
        if n == 0:
            return [(np.empty(0, dtype=np.intp), np.empty(0)) for _ in points]
        idx = np.arange(n)
        owner = np.repeat(np.arange(len(points)), n)
        node = np.tile(idx, len(points))
        src = points[owner]
        keep = self._tangent(node, src)
        owner, node, src = owner[keep], node[keep], src[keep]
        keep = self._free(src, self.nodes[node])
        owner, node, src = owner[keep], node[keep], src[keep]
        dist = np.hypot(*(self.nodes[node] - src).T)
        cut = np.searchsorted(owner, np.arange(len(points) + 1))
        return [(node[cut[k]:cut[k + 1]], dist[cut[k]:cut[k + 1]]) for k in range(len(points))]

    def shortest(self, start: np.ndarray, goal: np.ndarray) -> float:
        """Length of the shortest start→goal path entering no polygon (inf if none)."""
        return float(self.shortest_many(np.asarray(start, float)[None, :],
                                        np.asarray(goal, float)[None, :])[0])

    def shortest_many(self, starts: np.ndarray, goals: np.ndarray) -> np.ndarray:
        """:meth:`shortest` for many queries, their legs decided in two batched calls.

        Parameters
        ----------
        starts, goals : numpy.ndarray
            Shape (Q, 2).

        Returns
        -------
        numpy.ndarray
            Shape (Q,): each query's shortest length (inf where none).
        """
        starts = np.asarray(starts, np.float64).reshape(-1, 2)
        goals = np.asarray(goals, np.float64).reshape(-1, 2)
        out = np.full(len(starts), math.inf)
        same = np.all(starts == goals, axis=1)
        out[same] = 0.0
        todo = np.flatnonzero(~same)
        direct = self._free(starts[todo], goals[todo])
        out[todo[direct]] = np.hypot(*(goals[todo[direct]] - starts[todo[direct]]).T)
        todo = todo[~direct]
        if len(todo) == 0:
            return out
        seen = self._visible_from(np.vstack([starts[todo], goals[todo]]))
        for k, q in enumerate(todo.tolist()):
            out[q] = self._search(seen[k], seen[len(todo) + k], goals[q])
        return out

    def _search(self, from_start: tuple[np.ndarray, np.ndarray],
                to_goal: tuple[np.ndarray, np.ndarray], goal: np.ndarray) -> float:
        """Shortest start → vertices → goal length, given the start's and goal's legs.

        A* with the straight-line distance to the goal (every leg is a straight segment, so
        it never overestimates): the search stops once no open entry can beat the best.
        """
        last = dict(zip(to_goal[0].tolist(), to_goal[1].tolist(), strict=True))
        h = np.hypot(*(self.nodes - goal).T).tolist()
        dist: dict[int, float] = {}
        heap = [(d + h[v], d, v) for v, d in zip(from_start[0].tolist(),
                                                 from_start[1].tolist(), strict=True)]
        heapq.heapify(heap)
        best = math.inf
        adjacency = self.adjacency
        while heap:
            f, d, u = heapq.heappop(heap)
            if f >= best:
                break
            if u in dist:
                continue
            dist[u] = d
            if u in last and d + last[u] < best:
                best = d + last[u]
            for v, w in adjacency[u]:
                if v not in dist:
                    heapq.heappush(heap, (d + w + h[v], d + w, v))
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
