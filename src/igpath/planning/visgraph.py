"""The exact Euclidean shortest path: A* on the reduced visibility graph.

A shortest path among polygon obstacles is a polyline that bends only at obstacle vertices
that are convex towards free space, and at each bend it leaves along a line that does not
cut into the obstacle it wraps (it is *tangent* there). So the graph needs only

* nodes: the convex vertices of every obstacle ring (outer rings and hole rings alike), and
* edges: segments between two nodes that are tangent at both ends (bitangent) and enter no
  obstacle's interior.

The graph is built once per environment (the planner's constructor): tangency is tested for
all vertex pairs at once with cross products in NumPy, and only the few bitangent candidates
are checked against the obstacles, in one batch through the obstacle set's STRtree and GEOS's
exact ``relate``. A query links the start and the goal to the nodes they see tangentially
and runs A* with the Euclidean heuristic. Those links are checked *lazily*, only when A*
pops them, so a query checks a handful of segments instead of hundreds.

Every test of "does this segment enter an obstacle" is GEOS's exact predicate; the NumPy
tangency tests are only a filter and err on the side of keeping a candidate (a kept
non-tangent edge is still a real free segment, so it cannot make a path wrong or shorter
than the optimum). Coordinates are in the environment's local frame, so tolerances are
relative to the size of the map, not to UTM-sized world coordinates.
"""

from __future__ import annotations

import heapq
import math
from typing import TYPE_CHECKING

import numpy as np
import shapely

from ..geometry.predicates import INTERIORS_MEET
from ..options import ObstacleModel
from .base import Deadline, Planner, PlannerOutput, PlanStatus
from .registry import register

if TYPE_CHECKING:
    from ..environment import Environment
    from ..obstacles import ObstacleSet

__all__ = ["VisibilityGraphPlanner", "ring_vertices", "tangent_mask"]

# Relative tolerance of the NumPy filters (cross products of unit vectors). Generous on
# purpose: a filter that keeps too much only costs an exact check.
_TANGENT_TOL = 1e-9
# Pairs whose tangency is tested per NumPy chunk (bounds the memory of prepare).
_CHUNK_PAIRS = 1 << 21
# Segments checked per batch against the obstacles.
_CHECK_BATCH = 1 << 16
# A* iterations between deadline checks.
_DEADLINE_EVERY = 256


def ring_vertices(geoms: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return the vertices of every ring that can bend a shortest path, with their neighbours.

    Rings are oriented so the obstacle lies on the left (outer rings counter-clockwise, hole
    rings clockwise); a vertex is kept when the ring turns left there (convex towards free
    space) or goes straight, within a relative tolerance.

    Parameters
    ----------
    geoms : numpy.ndarray of shapely.Polygon
        The obstacles (convex or not, with or without holes).

    Returns
    -------
    xy : numpy.ndarray
        Vertex coordinates, shape (N, 2).
    to_prev, to_next : numpy.ndarray
        Unit vectors from each vertex to its ring neighbours, shape (N, 2).
    """
    xys, prevs, nexts = [], [], []
    oriented = shapely.orient_polygons(geoms, exterior_cw=False)
    for poly in oriented:
        rings = [poly.exterior, *poly.interiors]
        for ring in rings:
            pts = np.asarray(ring.coords, dtype=np.float64)[:-1]
            keep = np.any(pts != np.roll(pts, 1, axis=0), axis=1)
            pts = pts[keep]
            if len(pts) < 3:
                continue
            to_prev = np.roll(pts, 1, axis=0) - pts
            to_next = np.roll(pts, -1, axis=0) - pts
            to_prev /= np.hypot(to_prev[:, 0], to_prev[:, 1])[:, None]
            to_next /= np.hypot(to_next[:, 0], to_next[:, 1])[:, None]
            # Left turn prev -> v -> next  <=>  cross(v - prev, next - v) > 0.
            turn = -to_prev[:, 0] * to_next[:, 1] + to_prev[:, 1] * to_next[:, 0]
            convex = turn >= -_TANGENT_TOL
            xys.append(pts[convex])
            prevs.append(to_prev[convex])
            nexts.append(to_next[convex])
    if not xys:
        empty = np.empty((0, 2))
        return empty, empty, empty
    return np.concatenate(xys), np.concatenate(prevs), np.concatenate(nexts)


def tangent_mask(
    dx: np.ndarray, dy: np.ndarray, to_prev: np.ndarray, to_next: np.ndarray
) -> np.ndarray:
    """Return where the line along direction (dx, dy) through a vertex is tangent there.

    The line is tangent when both ring neighbours of the vertex lie on the same closed side
    of it (it does not cut into the obstacle's corner). Near-zero cross products count as
    "on the line", so the test keeps borderline cases.

    Parameters
    ----------
    dx, dy : numpy.ndarray
        Directions, broadcastable against the vertex arrays' first axis.
    to_prev, to_next : numpy.ndarray
        Unit vectors to the ring neighbours (``[..., 0]`` x, ``[..., 1]`` y), same shape
        as ``dx`` after broadcasting.

    Returns
    -------
    numpy.ndarray of bool
    """
    tol = _TANGENT_TOL * np.hypot(dx, dy)
    a = dx * to_prev[..., 1] - dy * to_prev[..., 0]
    b = dx * to_next[..., 1] - dy * to_next[..., 0]
    return ~(((a > tol) & (b < -tol)) | ((a < -tol) & (b > tol)))


def _blocked(obstacles: ObstacleSet, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """For each segment a[k]–b[k], whether it enters some obstacle's interior (exact)."""
    blocked = np.zeros(len(a), dtype=bool)
    if len(obstacles) == 0 or len(a) == 0:
        return blocked
    for lo in range(0, len(a), _CHECK_BATCH):
        hi = min(lo + _CHECK_BATCH, len(a))
        segs = shapely.linestrings(np.stack([a[lo:hi], b[lo:hi]], axis=1))
        seg_idx, obs_idx = obstacles.tree.query(segs, predicate="intersects")
        if len(seg_idx) == 0:
            continue
        hit = shapely.relate_pattern(segs[seg_idx], obstacles.geoms[obs_idx], INTERIORS_MEET)
        blocked[lo + seg_idx[hit]] = True
    return blocked


@register
class VisibilityGraphPlanner(Planner):
    """The exact shortest path among the obstacles (reduced visibility graph + A*).

    Prepared once per environment and obstacle model: the constructor builds the graph.
    Supports both obstacle models: ``hull`` (the convex covers every planner sees) and
    ``polygon`` (the original polygons, concave parts and holes included).

    Parameters
    ----------
    env : Environment
        The environment.
    obstacle_model : ObstacleModel
        ``hull`` or ``polygon``.

    Attributes
    ----------
    nodes : numpy.ndarray
        The graph's vertices (local frame), shape (N, 2).
    edge_count : int
        Undirected edges of the graph.

    Examples
    --------
    >>> import igpath
    >>> env = igpath.Environment([[(4, -1), (6, -1), (6, 1), (4, 1)]], clearance=0)
    >>> res = env.plan((0, 0), (10, 0), "visgraph")
    >>> res.path.tolist(), round(res.length, 6)
    ([[0.0, 0.0], [4.0, -1.0], [6.0, -1.0], [10.0, 0.0]], 10.246211)
    """

    name = "visgraph"
    obstacle_models = (ObstacleModel.HULL, ObstacleModel.POLYGON)

    def __init__(self, env: Environment, obstacle_model: ObstacleModel) -> None:
        super().__init__(env, obstacle_model)
        obstacles = self.obstacles
        self.nodes, self._to_prev, self._to_next = ring_vertices(obstacles.geoms)
        left, right = self._bitangent_candidates()
        free = ~_blocked(obstacles, self.nodes[left], self.nodes[right])
        left, right = left[free], right[free]
        self.edge_count = len(left)
        self._adjacency = self._build_adjacency(left, right)

    # -- prepare -------------------------------------------------------------------------------
    def _bitangent_candidates(self) -> tuple[np.ndarray, np.ndarray]:
        """All node pairs (i < j) whose segment is tangent at both ends."""
        xy, to_prev, to_next = self.nodes, self._to_prev, self._to_next
        n = len(xy)
        rows = max(1, _CHUNK_PAIRS // max(n, 1))
        lefts, rights = [], []
        for lo in range(0, n, rows):
            hi = min(lo + rows, n)
            dx = xy[None, :, 0] - xy[lo:hi, None, 0]
            dy = xy[None, :, 1] - xy[lo:hi, None, 1]
            ok = tangent_mask(dx, dy, to_prev[lo:hi, None, :], to_next[lo:hi, None, :])
            ok &= tangent_mask(dx, dy, to_prev[None, :, :], to_next[None, :, :])
            # Upper triangle only: each pair once, no self pairs.
            ok &= np.arange(n)[None, :] > np.arange(lo, hi)[:, None]
            i, j = np.nonzero(ok)
            lefts.append(i + lo)
            rights.append(j)
        if not lefts:
            return np.empty(0, dtype=np.intp), np.empty(0, dtype=np.intp)
        return np.concatenate(lefts), np.concatenate(rights)

    def _build_adjacency(self, left: np.ndarray, right: np.ndarray) -> list[list[tuple]]:
        """Neighbour lists ``[(node, length), ...]`` of the undirected graph."""
        n = len(self.nodes)
        src = np.concatenate([left, right])
        dst = np.concatenate([right, left])
        d = self.nodes[dst] - self.nodes[src]
        weight = np.hypot(d[:, 0], d[:, 1])
        order = np.argsort(src, kind="stable")
        src, dst, weight = src[order], dst[order], weight[order]
        bounds = np.searchsorted(src, np.arange(n + 1)).tolist()
        pairs = list(zip(dst.tolist(), weight.tolist(), strict=True))
        return [pairs[bounds[k]:bounds[k + 1]] for k in range(n)]

    # -- query ---------------------------------------------------------------------------------
    def _tangent_from(self, p: np.ndarray) -> np.ndarray:
        """Indices of the nodes where the line from ``p`` is tangent (or that coincide with it)."""
        d = self.nodes - p
        return np.flatnonzero(tangent_mask(d[:, 0], d[:, 1], self._to_prev, self._to_next))

    def query(self, start: np.ndarray, goal: np.ndarray, deadline: Deadline) -> PlannerOutput:
        """Return the shortest path from ``start`` to ``goal`` (local frame)."""
        obstacles = self.obstacles
        checks = 1
        if obstacles.is_free(start, goal):
            return PlannerOutput(PlanStatus.SUCCESS, np.vstack([start, goal]), "",
                                 {"expanded": 0, "checks": checks})
        xy = self.nodes
        n = len(xy)
        goal_node = n  # index of the goal in the search
        starting = self._tangent_from(start)
        to_goal = np.zeros(n, dtype=bool)
        to_goal[self._tangent_from(goal)] = True
        to_goal_list = to_goal.tolist()
        hd = xy - goal
        h = np.hypot(hd[:, 0], hd[:, 1])
        sd = xy[starting] - start
        g0 = np.hypot(sd[:, 0], sd[:, 1])
        h_list = h.tolist()
        # Heap entries: (f, g, node, parent, lazy). A lazy entry's last leg (start -> node or
        # parent -> goal) has not been checked yet; it is checked when popped.
        heap = [(gs + h_list[w], gs, w, -1, True)
                for w, gs in zip(starting.tolist(), g0.tolist(), strict=True)]
        heapq.heapify(heap)
        best = [math.inf] * n
        parent = [-1] * n
        closed = bytearray(n)
        adjacency = self._adjacency
        expanded = 0
        while heap:
            f, g, node, via, lazy = heapq.heappop(heap)
            if node != goal_node and closed[node]:
                continue
            if lazy:
                a, b = (start, xy[node]) if via < 0 else (xy[via], goal)
                checks += 1
                if not obstacles.is_free(a, b):
                    continue
            if node == goal_node:
                return PlannerOutput(PlanStatus.SUCCESS, self._path(start, goal, parent, via),
                                     "", {"expanded": expanded, "checks": checks})
            closed[node] = 1
            parent[node] = via
            expanded += 1
            if expanded % _DEADLINE_EVERY == 0:
                deadline.check()
            if to_goal_list[node]:
                total = g + h_list[node]
                heapq.heappush(heap, (total, total, goal_node, node, True))
            for nb, w in adjacency[node]:
                if closed[nb]:
                    continue
                ng = g + w
                if ng < best[nb]:
                    best[nb] = ng
                    heapq.heappush(heap, (ng + h_list[nb], ng, nb, node, False))
        return PlannerOutput(
            PlanStatus.NO_PATH, None,
            "no path: the goal is not reachable from the start (enclosed by obstacles)",
            {"expanded": expanded, "checks": checks},
        )

    def _path(self, start: np.ndarray, goal: np.ndarray, parent: list[int], last: int
              ) -> np.ndarray:
        """Walk the parents back from the node before the goal."""
        chain = []
        node = last
        while node >= 0:
            chain.append(node)
            node = parent[node]
        return np.vstack([start, self.nodes[chain[::-1]], goal])
