"""Checks of planner answers that do not use igpath's own checker (contract suite and soak).

``check_path`` re-derives every promise of a SUCCESS path with plain Shapely on the *raw*
obstacles (their convex hulls for the hull model): the path starts at the start, ends at the
goal, no leg enters an obstacle's interior and every leg keeps the clearance. A small
tolerance scaled to the coordinates absorbs the rounding of the local→world frame shift.
Only the leg/obstacle pairs an STRtree finds within reach are measured.

``shortest_free_length`` and :class:`VisibilityOracle` (:mod:`igpath.bench.visibility`,
re-exported here) are a brute-force visibility-graph oracle: the length of the shortest path
around a set of disjoint polygons, or ``inf`` when none exists, and whether a path exists at
all, so a planner's FAILED can be counted against queries that were solvable.
``path_exists`` answers the same question for the ``polygon`` model (concave obstacles,
holes, enclosed goals) from the free space's connected components, in plain Shapely on the
raw polygons.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import shapely

from .visibility import VisibilityOracle, shortest_free_length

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

    The paths are stacked and judged together (end points, tolerances, the legs' distances
    and core tests in one call each); only a breach is described path by path.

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
    arrays = [np.asarray(p, dtype=np.float64) for p in paths]
    starts = [np.asarray(a) for a in starts]
    goals = [np.asarray(b) for b in goals]
    if not len(arrays) == len(starts) == len(goals):
        raise ValueError("check_paths: paths, starts and goals differ in number")
    out: list[str | None] = [None] * len(arrays)
    todo = _ends_all_right(arrays, starts, goals, out)
    if not todo or not len(reference.polys):
        return out
    chosen = [arrays[i] for i in todo]
    points = np.vstack(chosen)
    lengths = np.array([len(p) for p in chosen])
    sizes = lengths - 1
    first = np.cumsum(sizes) - sizes
    owner = np.repeat(np.arange(len(todo)), sizes)
    legs = _legs(points, lengths)
    # tolerance(path, start, goal) for every path at once (the same maxima, so the same).
    row_max = np.maximum.reduceat(np.abs(points).max(axis=1), np.cumsum(lengths) - lengths)
    ends_max = np.maximum(np.abs(np.array([starts[i] for i in todo], dtype=np.float64)),
                          np.abs(np.array([goals[i] for i in todo], dtype=np.float64))).max(1)
    tol = np.maximum(reference.tol, 1e3 * _EPS * np.maximum(np.maximum(row_max, ends_max), 1.0))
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
    path_of = owner[leg_of]
    leg_in = leg_of - first[path_of]
    # The first leg below the clearance, path by path.
    short = np.flatnonzero((leg_in >= excused[0]) & (leg_in < sizes[path_of] - excused[1])
                           & (dist < limit[path_of]))
    taken = np.zeros(len(todo), dtype=bool)
    for q in short.tolist():
        t = int(path_of[q])
        if not taken[t]:
            taken[t] = True
            leg, path = int(leg_in[q]), chosen[t]
            out[todo[t]] = (f"leg {leg} {path[leg].tolist()} -> {path[leg + 1].tolist()} is "
                            f"{dist[q]!r} from obstacle {int(poly_of[q])}, below the "
                            f"clearance {clearance!r}")
    # Else the first leg touching an obstacle that enters its core (an empty core meets
    # nothing).
    touch = np.flatnonzero((dist == 0.0) & ~taken[path_of])
    enters = touch[shapely.intersects(legs[leg_of[touch]], reference.cores[poly_of[touch]])]
    for q in enters.tolist():
        t = int(path_of[q])
        if not taken[t]:
            taken[t] = True
            leg, k, path = int(leg_in[q]), int(poly_of[q]), chosen[t]
            depth = shapely.intersection(legs[leg_of[q]], reference.polys[k]).length
            out[todo[t]] = (f"leg {leg} {path[leg].tolist()} -> {path[leg + 1].tolist()} "
                            f"enters obstacle {k} (length {depth!r} inside)")
    return out


def _ends_all_right(paths: list[np.ndarray], starts: list[np.ndarray],
                    goals: list[np.ndarray], out: list[str | None]) -> list[int]:
    """Return the paths whose shape, values and end points are right; describe the others.

    The usual paths (N x 2, N >= 2, end points of shape (2,)) are judged together; a path
    found wrong, or unusual, is described by :func:`_ends_breach` into ``out``.
    """
    usual = [i for i, (p, a, b) in enumerate(zip(paths, starts, goals, strict=True))
             if p.ndim == 2 and p.shape[1] == 2 and len(p) >= 2 and a.shape == b.shape == (2,)]
    fine = np.zeros(len(paths), dtype=bool)
    if usual:
        stacked = np.vstack([paths[i] for i in usual])
        lengths = np.array([len(paths[i]) for i in usual])
        heads = np.cumsum(lengths) - lengths
        finite = np.logical_and.reduceat(np.isfinite(stacked).all(axis=1), heads)
        begin = np.all(stacked[heads] == np.array([starts[i] for i in usual]), axis=1)
        end = np.all(stacked[heads + lengths - 1] == np.array([goals[i] for i in usual]),
                     axis=1)
        fine[np.array(usual)[finite & begin & end]] = True
    for i in np.flatnonzero(~fine).tolist():
        out[i] = _ends_breach(paths[i], starts[i], goals[i])
        fine[i] = out[i] is None
    return np.flatnonzero(fine).tolist()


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
