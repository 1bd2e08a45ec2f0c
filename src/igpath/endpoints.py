"""End points of a query: checked, and led out of a clearance margin by the shortest way.

A start or goal may lie inside an obstacle's grown cover — within the clearance α of the
obstacle — but outside the obstacle itself: a drone that drifted there must still get a
route. The front then plans from the nearest point outside every grown cover and joins the
*way out* to the planned path (at the goal, the way in: the same way, reversed). The way out
is the shortest polyline from the point to outside the covers that enters no obstacle;
usually one straight leg to the nearest boundary point, a few ulps beyond it so that the
rounding of coordinates cannot put it back inside. Its clearance is measured by the path
checker (``planning.validation.check_path`` with ``margin_legs``) and reported, never
assumed. A point inside an obstacle is an error that names the obstacle.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np
import shapely

from .errors import InvalidInputError
from .geometry.coercion import as_point
from .obstacles import ObstacleSet
from .options import ObstacleModel
from .planning.validation import MarginLegs, PathCheck
from .workspace import Workspace

__all__ = ["Endpoint", "free_endpoint", "resolve_endpoint", "way_out", "join_ways",
           "margin_note", "margin_notes"]

# Doublings of the outward step past the boundary (from a few ulps): plenty for any rounding.
_MAX_STEPS = 64
# Covers met one after another while stepping out (touching polygon-model parts).
_MAX_REGIONS = 16
# Nodes settled in the search around obstacles inside a cover before giving up.
_MAX_SETTLED = 1024


@dataclass(frozen=True)
class Endpoint:
    """A checked start or goal, with its way out of a clearance margin when it lies in one.

    Attributes
    ----------
    role : str
        ``"start"`` or ``"goal"``.
    point : numpy.ndarray
        The point as given (world coordinates), shape (2,).
    way : numpy.ndarray
        Local frame: the polyline from the point to the first point outside every grown
        cover, shape (K, 2); one row (the point itself) when it lies outside them.
    cover : str
        The grown cover it lay in (``""`` when free), e.g. ``"obstacle 3"``.
    nearest : str
        The obstacle nearest to it (``""`` when free).
    distance : float
        Its distance to that obstacle (``nan`` when free).
    """

    role: str
    point: np.ndarray
    way: np.ndarray
    cover: str = ""
    nearest: str = ""
    distance: float = math.nan

    @property
    def in_margin(self) -> bool:
        """True when the point lies inside a grown cover and needs the way out."""
        return len(self.way) > 1

    @property
    def local(self) -> np.ndarray:
        """The point itself, local frame."""
        return self.way[0]

    @property
    def free(self) -> np.ndarray:
        """Where planning starts (or ends): the way's last point, local frame."""
        return self.way[-1]

    @property
    def way_length(self) -> float:
        """Length of the way out (0 when free)."""
        d = np.diff(self.way, axis=0)
        return float(np.hypot(d[:, 0], d[:, 1]).sum())


def free_endpoint(role: str, point: np.ndarray, local: np.ndarray) -> Endpoint:
    """Return ``Endpoint(role, point, local[None, :])`` for a free point (no way out).

    The same object, built without the frozen dataclass's per-field ``__setattr__``
    calls (two per query); ``local`` (a fresh array) becomes the one-row way.
    """
    end = object.__new__(Endpoint)
    end.__dict__.update(role=role, point=point, way=local.reshape(1, 2), cover="", nearest="",
                        distance=math.nan)
    return end


def resolve_endpoint(ws: Workspace, point: object, role: str,
                     model: ObstacleModel = ObstacleModel.HULL, *, margin: bool = True
                     ) -> Endpoint:
    """Check a start or goal and find its way out of a clearance margin.

    Parameters
    ----------
    ws : Workspace
        The obstacles.
    point : array_like
        The point, world coordinates.
    role : str
        ``"start"`` or ``"goal"``, for messages.
    model : ObstacleModel
        The obstacle model.
    margin : bool
        Whether a point in a clearance margin is accepted (with its way out); False refuses
        it, for callers that want a free point.

    Returns
    -------
    Endpoint

    Raises
    ------
    InvalidInputError
        If it is not a finite 2-D point, lies outside the bounds, lies inside an obstacle
        (the message names it), or lies in a margin with no way out that enters no obstacle
        (or at all, with ``margin=False``).
    """
    p = as_point(point, role)
    if ws.bounds is not None:
        xmin, ymin, xmax, ymax = ws.bounds
        if not (xmin <= p[0] <= xmax and ymin <= p[1] <= ymax):
            raise InvalidInputError(f"{role}: {p.tolist()} lies outside the bounds "
                                    f"{list(ws.bounds)}")
    local = ws.to_local(p)
    reference = ws.covers(model)
    grown = ws.grown_covers(model)
    # The usual end point, certified free of both sets by the kernels: the answer the
    # lookups below give, without building their index arrays.
    if reference.surely_outside(local) and (grown is reference or grown.surely_outside(local)):
        return free_endpoint(role, p, local)
    inside = reference.containing(local)
    if len(inside):
        raise InvalidInputError(f"{role}: {p.tolist()} lies inside "
                                f"{reference.name(int(inside[0]))}")
    inside = grown.containing(local)
    if not len(inside):
        return Endpoint(role, p, local[None, :].copy())
    cover = grown.name(int(inside[0]))
    text = f"{role}: {p.tolist()} lies within the clearance {ws.clearance:g} of {cover}"
    if not margin:
        raise InvalidInputError(text)
    nearest, distance = nearest_obstacle(reference, local)
    way = way_out(local, grown, reference, origin=ws.origin, what=text)
    return Endpoint(role, p, way, cover, reference.name(nearest), distance)


def nearest_obstacle(obstacles: ObstacleSet, point: np.ndarray) -> tuple[int, float]:
    """Return the index of the obstacle nearest to ``point`` and its distance."""
    index, dist = obstacles.tree.query_nearest(shapely.points(point), return_distance=True,
                                               all_matches=False)
    return int(index[0]), float(dist[0])


def way_out(point: np.ndarray, covers: ObstacleSet, reference: ObstacleSet, *,
            origin: np.ndarray | None = None, what: str = "point") -> np.ndarray:
    """Return the shortest way from ``point`` to outside ``covers`` that enters no ``reference``.

    Parameters
    ----------
    point : numpy.ndarray
        A point inside one of ``covers`` and outside every ``reference`` obstacle.
    covers : ObstacleSet
        What the way must leave (the grown covers).
    reference : ObstacleSet
        What the way may not enter (the obstacles; touching their boundary is allowed).
    origin : numpy.ndarray, optional
        The frame's origin: the last point is chosen so that it is still outside the covers
        after a round trip to world coordinates and back.
    what : str
        The point, for the error message.

    Returns
    -------
    numpy.ndarray
        The polyline, shape (K, 2): ``point``, then obstacle vertices it bends around
        (usually none), then a point just outside the covers; only ``point`` (K = 1) when
        it lies outside them already.

    Raises
    ------
    InvalidInputError
        If no such way exists (the margin is enclosed by obstacles).
    """
    point = np.asarray(point, dtype=np.float64)
    members = {int(i) for i in covers.containing(point)}
    if not members:
        return point[None, :].copy()
    for _ in range(_MAX_REGIONS):
        region = shapely.union_all(covers.geoms[sorted(members)])
        way = _shortest_exit(point, region, covers, reference, origin)
        if way is None:
            raise InvalidInputError(f"{what}, and every way out of it enters an obstacle")
        met = {int(i) for i in covers.containing(way[-1])} - members
        if not met:
            return way
        members |= met  # stepped into a neighbouring cover: leave both
    raise InvalidInputError(f"{what}: no way out found past {_MAX_REGIONS} touching covers")


def _boundary_edges(region: shapely.Geometry) -> tuple[np.ndarray, np.ndarray]:
    """Return the edges (start points, end points) of every ring of ``region``."""
    starts, ends = [], []
    for ring in shapely.get_rings(shapely.get_parts(region)).tolist():
        xy = shapely.get_coordinates(ring)
        starts.append(xy[:-1])
        ends.append(xy[1:])
    return np.concatenate(starts), np.concatenate(ends)


def _exit_candidates(v: np.ndarray, a: np.ndarray, b: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return every boundary edge's nearest point to ``v``, nearest first, and edge normals.

    The shortest straight exit from ``v`` ends at a local minimum of the distance along the
    boundary, which is some edge's nearest point: trying these in order, the first free one
    is the best straight exit.
    """
    d = b - a
    dd = np.einsum("ij,ij->i", d, d)
    t = np.clip(np.einsum("ij,ij->i", v - a, d) / np.where(dd > 0, dd, 1.0), 0.0, 1.0)
    foot = a + t[:, None] * d
    dist = np.hypot(foot[:, 0] - v[0], foot[:, 1] - v[1])
    order = np.argsort(dist, kind="stable")
    normal = np.stack([d[:, 1], -d[:, 0]], axis=1)  # sign fixed by the caller
    return foot[order], dist[order], normal[order]


def _step_out(v: np.ndarray, q: np.ndarray, normal: np.ndarray, region: shapely.Geometry,
              origin: np.ndarray | None) -> np.ndarray | None:
    """Return a point just past ``q`` (on the region's boundary) seen from ``v``, outside it.

    Projected points round to either side of the boundary, so the point is moved outward by
    a few ulps of the coordinates, doubling until ``containing`` (after the round trip to
    world coordinates, when ``origin`` is given) says it is outside the region.
    """
    u = q - v
    norm = math.hypot(u[0], u[1])
    if norm == 0.0:
        norm = math.hypot(normal[0], normal[1])
        u = normal if shapely.contains_xy(region, *(q - 1e-9 * normal)) else -normal
    u = u / norm
    scale = max(1.0, float(np.abs(q).max()))
    if origin is not None:
        scale = max(scale, float(np.abs(q + origin).max()))
    step = 4 * np.finfo(np.float64).eps * scale
    for _ in range(_MAX_STEPS):
        e = q + step * u
        if origin is not None:
            e = (e + origin) - origin
        if not (shapely.contains_xy(region, e[0], e[1])
                or shapely.intersects_xy(region.boundary, e[0], e[1])):
            return e
        step *= 2.0
    return None  # pragma: no cover - 2**64 ulps is past any cover


def _straight_exit(v: np.ndarray, region: shapely.Geometry, edges: tuple,
                   covers: ObstacleSet, reference: ObstacleSet, origin: np.ndarray | None,
                   ) -> tuple[float, np.ndarray, bool] | None:
    """Return the best straight exit from ``v`` that enters no obstacle.

    Returns ``(length, exit point, nearest)``, ``nearest`` True when it leads to the nearest
    boundary point (then no way out is shorter); None when every straight exit is blocked.
    """
    foot, dist, normal = _exit_candidates(v, *edges)
    free = ~reference.blocked_segments(np.broadcast_to(v, foot.shape), foot)
    for k in np.flatnonzero(free).tolist():
        e = _step_out(v, foot[k], normal[k], region, origin)
        if e is not None and reference.is_free(v, e):
            return float(math.hypot(*(e - v))), e, bool(dist[k] <= dist[0])
    return None


def _shortest_exit(point: np.ndarray, region: shapely.Geometry, covers: ObstacleSet,
                   reference: ObstacleSet, origin: np.ndarray | None) -> np.ndarray | None:
    """Shortest way from ``point`` out of ``region``, bending only at obstacle vertices.

    The straight exit to the nearest boundary point is optimal whenever it is free (the
    distance to the boundary is 1-Lipschitz, so no detour is shorter). Otherwise an A*
    search over the obstacle vertices inside the region, each with its best straight exit
    and the distance to the boundary as the (admissible) estimate, finds the taut way around
    the obstacles in the way. None when there is none (the margin is enclosed).
    """
    edges = _boundary_edges(region)
    direct = _straight_exit(point, region, edges, covers, reference, origin)
    if direct is not None and direct[2]:
        return np.vstack([point, direct[1]])
    hits = reference.tree.query(region, predicate="intersects")
    corners = [shapely.get_coordinates(g) for g in reference.geoms[hits]]
    nodes = np.unique(np.concatenate(corners), axis=0) if corners else np.empty((0, 2))
    nodes = np.vstack([point, nodes])
    estimate = shapely.distance(shapely.points(nodes), region.boundary)
    best = (math.inf, -1, None) if direct is None else (direct[0], 0, direct[1])
    settled = np.zeros(len(nodes), dtype=bool)
    cost = np.full(len(nodes), math.inf)
    parent = np.full(len(nodes), -1)
    cost[0] = 0.0
    heap = [(float(estimate[0]), 0)]
    for _ in range(_MAX_SETTLED):
        i = _next_node(heap, settled, cost, estimate, best[0])
        if i is None:
            break
        settled[i] = True
        if i > 0:
            found = _straight_exit(nodes[i], region, edges, covers, reference, origin)
            if found is not None and cost[i] + found[0] < best[0]:
                best = (cost[i] + found[0], i, found[1])
        _relax(i, nodes, settled, cost, parent, estimate, best[0], reference, heap)
    else:
        raise InvalidInputError(f"no way out found within {_MAX_SETTLED} obstacle corners")
    if best[2] is None:
        return None
    chain, i = [best[2]], best[1]
    while i >= 0:
        chain.append(nodes[i])
        i = int(parent[i])
    return np.array(chain[::-1])


def _next_node(heap: list, settled: np.ndarray, cost: np.ndarray, estimate: np.ndarray,
               bound: float) -> int | None:
    """Pop the next node to settle, or None when none can beat ``bound``."""
    while heap:
        key, i = heapq.heappop(heap)
        if settled[i] or key > cost[i] + estimate[i]:
            continue  # settled, or a stale entry
        return i if key < bound else None
    return None


def _relax(i: int, nodes: np.ndarray, settled: np.ndarray, cost: np.ndarray,
           parent: np.ndarray, estimate: np.ndarray, bound: float, reference: ObstacleSet,
           heap: list) -> None:
    """Push the nodes visible from node ``i`` that it reaches more cheaply than before."""
    todo = np.flatnonzero(~settled)
    step = np.hypot(*(nodes[todo] - nodes[i]).T)
    reach = cost[i] + step
    useful = (reach < cost[todo]) & (reach + estimate[todo] < bound)
    todo, reach = todo[useful], reach[useful]
    if not len(todo):
        return
    visible = ~reference.blocked_segments(np.broadcast_to(nodes[i], nodes[todo].shape),
                                          nodes[todo])
    for j, c in zip(todo[visible].tolist(), reach[visible].tolist(), strict=True):
        cost[j], parent[j] = c, i
        heapq.heappush(heap, (c + float(estimate[j]), j))


def margin_note(end: Endpoint, clearance: float, measured: float, unit: str = "", *,
                same: bool = False) -> str:
    """Say how an end point in a clearance margin was left (or reached), for PlanResult.message.

    Parameters
    ----------
    end : Endpoint
        The end point, in a margin.
    clearance : float
        The clearance α it lay within.
    measured : float
        The clearance measured along its way out (the path checker's).
    unit : str
        Appended to lengths (``" m"`` for geographic input).
    same : bool
        Start and goal are this one point: nothing to leave.

    Returns
    -------
    str

    Examples
    --------
    >>> end = Endpoint("start", np.zeros(2), np.array([[0.0, 0.0], [0.2, 0.0]]), "obstacle 3",
    ...                "obstacle 3", 0.31)
    >>> margin_note(end, 0.5, 0.31, " m")  # doctest: +NORMALIZE_WHITESPACE
    'start lay within the clearance 0.5 m of obstacle 3 (0.31 m from obstacle 3); left by the
    shortest way (0.2 m); clearance reduced to 0.31 m'
    """
    where = (f"within the clearance {clearance:g}{unit} of {end.cover} "
             f"({end.distance:.3g}{unit} from {end.nearest})")
    if same:
        return f"start and goal (one point) lay {where}; no move; clearance {measured:.3g}{unit}"
    how = "left by the shortest way" if end.role == "start" else "reached by the shortest way in"
    return (f"{end.role} lay {where}; {how} ({end.way_length:.3g}{unit}); "
            f"clearance reduced to {measured:.3g}{unit}")


def margin_notes(start: Endpoint, goal: Endpoint, verdict: PathCheck, clearance: float,
                  notes: list[str], stats: dict) -> None:
    """Add the notes and stats :meth:`Environment.plan` reports on end points in a margin.

    ``verdict`` is the path check, with the clearances measured along their ways.
    """
    same = bool(start.local[0] == goal.local[0] and start.local[1] == goal.local[1])
    for end, measured in ((start, verdict.start_clearance), (goal, verdict.goal_clearance)):
        if end.in_margin:
            measured = verdict.start_clearance if same else measured
            if not (same and end is goal):
                notes.append(margin_note(end, clearance, measured, same=same))
            stats[f"reduced_clearance_{end.role}"] = measured
            stats[f"margin_legs_{end.role}"] = 1 if same else len(end.way) - 1


def join_ways(start: Endpoint, body: np.ndarray, goal: Endpoint
              ) -> tuple[np.ndarray, MarginLegs | None]:
    """Join the ways out of (into) the end points' margins to a planned path, local frame.

    Parameters
    ----------
    start, goal : Endpoint
        The end points.
    body : numpy.ndarray
        The planner's path, from ``start.free`` to ``goal.free``.

    Returns
    -------
    path : numpy.ndarray
        The whole path, from ``start.local`` to ``goal.local``.
    legs : MarginLegs or None
        The ways the checker is to excuse from the clearance (None when neither end point
        lies in a margin, or the body is malformed: the checker then names the fault).
    """
    if not (start.in_margin or goal.in_margin):
        return body, None
    if body.ndim != 2 or body.shape[1] != 2 or len(body) < 2:
        return body, None
    if np.array_equal(start.local, goal.local):  # no move: the point is its own way out
        path = np.vstack([start.local, goal.local])
        return path, MarginLegs(start=path)
    if len(body) == 2 and np.array_equal(body[0], body[1]):
        body = body[:1]  # both ways meet at one free point
    tail = goal.way[::-1]
    path = np.vstack([start.way[:-1], body, tail[1:]])
    return path, MarginLegs(start.way if start.in_margin else None,
                            tail if goal.in_margin else None)
