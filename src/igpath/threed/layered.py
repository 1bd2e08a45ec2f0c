"""The layered planner: the exact 2-D visibility graph of every level, joined by vertical edges.

On each level (see :mod:`igpath.threed.model`) the 2-D problem is the footprints of the
prisms that block it, grown by α: a 2-D :class:`~igpath.Environment`, whose reduced visibility
graph in the chosen obstacle model (``hull``: :func:`igpath.planning.visibility.convex_graph`
on the grown convex covers; ``polygon``: :func:`igpath.planning.visibility.general_graph` on
the grown real footprints, holes free — the graphs of the exact ``visgraph`` planner) gives
the level's nodes — the grown obstacles' convex vertices, where a shortest 2-D path turns —
and its horizontal edges. The start's and the goal's (x, y) are nodes on every
level where they are free, linked to the nodes they see (tangent and unobstructed, as
``visgraph`` links them). Vertical edges join the same (x, y) on adjacent levels where the
vertical leg between them is clear. Edge costs: horizontal length, ``climb_cost`` per unit
climbed, ``descent_cost`` per unit descended; A* (heuristic: straight-line distance plus the
cost of the net climb or descent still needed) finds the cheapest route.

Optimality: with the exact 2-D graph on every level, the route is the cheapest **within this
model** — routes that change altitude only at the start's, the goal's or a level's turning
points, and only at the levels. It is not the exact 3-D shortest path among the prisms,
which is NP-hard to compute (Canny and Reif, 1987).

Levels' graphs are built on first use and kept (they depend only on the set of blocking
prisms), so a prepared :class:`~igpath.threed.front.Environment3D` answers many queries.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely

from ..errors import PlanningFailure
from ..options import ObstacleModel
from ..planning.base import Deadline
from ..planning.visibility import convex_graph, general_graph, tangent_mask
from .model import PrismModel

# planning.visgraph is imported where used: importing it registers the planner, and the
# registry lists methods in the order their modules are first imported.

__all__ = ["LevelGraph", "LayeredPlanner"]

# A* iterations between deadline checks.
_DEADLINE_EVERY = 512
# Two levels' copies of one point, computed in their own local frames, agree to a few ulps;
# points further apart than this (relative to the map's coordinates) are not the same (x, y).
_SAME_POINT = 1e-9


@dataclass
class LevelGraph:
    """The visibility graph of one set of blocking prisms, in its environment's local frame.

    Attributes
    ----------
    env : Environment
        The level's 2-D environment.
    nodes : numpy.ndarray
        Cover vertices (local frame), shape (n, 2); ``world`` is the same in world coordinates.
    to_prev, to_next : numpy.ndarray
        Unit vectors to each node's ring neighbours (for tangency of start and goal links).
    indptr, neighbours, weights : numpy.ndarray
        The undirected edges as compressed rows: node k's neighbours are
        ``neighbours[indptr[k]:indptr[k + 1]]``.
    """

    env: object
    nodes: np.ndarray
    world: np.ndarray
    to_prev: np.ndarray
    to_next: np.ndarray
    indptr: np.ndarray
    neighbours: list[list[tuple[int, float]]]


def build_level_graph(model: PrismModel, blocking: tuple[int, ...],
                      memory_limit_mb: float,
                      obstacle_model: ObstacleModel = ObstacleModel.HULL) -> LevelGraph:
    """Build the visibility graph of the level whose blocking prisms are ``blocking``.

    Raises
    ------
    PlanningFailure
        When the estimated memory of the graph exceeds ``memory_limit_mb``.
    """
    from ..planning.visgraph import estimated_prepare_mb

    env = model.level_environment(blocking)
    obstacles = env.planning_obstacles(obstacle_model)
    estimate = estimated_prepare_mb(obstacles)
    if estimate > memory_limit_mb:
        raise PlanningFailure(
            f"layered: the level graph of {len(blocking)} prisms needs about {estimate:,.0f} MB, "
            f"over memory_limit_mb={memory_limit_mb:g}; use a 2-D method at one cruise level "
            "(e.g. method='igp'), or raise the limit")
    graph = convex_graph(obstacles) if obstacles.vertices is not None else \
        general_graph(obstacles)
    n = len(graph.nodes)
    src = np.concatenate([graph.left, graph.right])
    dst = np.concatenate([graph.right, graph.left])
    d = graph.nodes[dst] - graph.nodes[src]
    weight = np.hypot(d[:, 0], d[:, 1])
    order = np.argsort(src, kind="stable")
    src, dst, weight = src[order], dst[order], weight[order]
    indptr = np.searchsorted(src, np.arange(n + 1))
    pairs = list(zip(dst.tolist(), weight.tolist(), strict=True))
    bounds = indptr.tolist()
    neighbours = [pairs[bounds[k]:bounds[k + 1]] for k in range(n)]
    return LevelGraph(env, graph.nodes, env.to_world(graph.nodes), graph.to_prev, graph.to_next,
                      indptr, neighbours)


class LayeredPlanner:
    """Cheapest 3-D routes in the layered model; level graphs are built once and kept.

    Parameters
    ----------
    model : PrismModel
        The prisms, band and clearances.
    options : VisibilityGraphPlanner.Options, optional
        ``visgraph``'s options, which the layered planner shares: ``memory_limit_mb``
        refuses to build a level graph whose estimated memory exceeds it (the query is then
        FAILED with the reason).
    obstacle_model : ObstacleModel
        The footprints' model: ``hull`` (convex covers) or ``polygon`` (real shapes).
    """

    def __init__(self, model: PrismModel, options: Any = None,
                 obstacle_model: ObstacleModel = ObstacleModel.HULL) -> None:
        from ..planning.visgraph import VisibilityGraphPlanner

        self.model = model
        self.obstacle_model = obstacle_model
        self.options = options if options is not None else VisibilityGraphPlanner.Options()
        self.memory_limit_mb = self.options.memory_limit_mb
        self._graphs: dict[tuple[int, ...], LevelGraph] = {}
        self._vertical: dict[tuple[float, float], tuple[np.ndarray, np.ndarray]] = {}

    def graph(self, blocking: tuple[int, ...]) -> LevelGraph:
        """Return the level graph of ``blocking`` prisms (built on first use)."""
        g = self._graphs.get(blocking)
        if g is None:
            g = build_level_graph(self.model, blocking, self.memory_limit_mb,
                                  self.obstacle_model)
            self._graphs[blocking] = g
        return g

    def _vertex_climbs(self, z_lo: float, z_hi: float, lower: LevelGraph, upper: LevelGraph
                       ) -> tuple[dict[int, int], dict[int, int]]:
        """Cover vertices at the same (x, y) on both levels whose vertical leg is clear.

        Returns
        -------
        up, down : dict
            ``lower node -> upper node`` and back.
        """
        cached = self._vertical.get((z_lo, z_hi))
        if cached is not None:
            return cached
        a = b = np.empty(0, dtype=np.intp)
        if len(lower.world) and len(upper.world):
            # Each level computes in its own local frame, so one point's two copies may
            # differ by a few ulps: "the same (x, y)" is a match within _SAME_POINT.
            scale = 1.0 + float(max(np.abs(lower.world).max(), np.abs(upper.world).max()))
            tree = shapely.STRtree(shapely.points(upper.world))
            a, b = tree.query(shapely.points(lower.world), predicate="dwithin",
                              distance=_SAME_POINT * scale)
            clear = ~self.model.vertical_blocked(lower.world[a], z_lo, z_hi,
                                                 self.obstacle_model)
            a, b = a[clear], b[clear]
        up = dict(zip(a.tolist(), b.tolist(), strict=True))
        down = dict(zip(b.tolist(), a.tolist(), strict=True))
        self._vertical[(z_lo, z_hi)] = (up, down)
        return up, down

    def query(self, start: np.ndarray, goal: np.ndarray, climb_cost: float,
              descent_cost: float, deadline: Deadline) -> tuple[np.ndarray | None, dict]:
        """Return the cheapest path (world coordinates, (N, 3)) or None, and counters.

        Parameters
        ----------
        start, goal : numpy.ndarray
            Checked end points, shape (3,).
        climb_cost, descent_cost : float
            Cost per unit of climb and of descent.
        deadline : Deadline
            Checked during the search.

        Returns
        -------
        path : numpy.ndarray or None
            None when no route exists in the model.
        stats : dict
            ``levels``, ``nodes``, ``expanded``.
        """
        search = _Search(self, start, goal, climb_cost, descent_cost, deadline)
        return search.run(deadline)


class _Search:
    """One query's graph over all levels: node ids are ``offset[level] + local index``.

    A level's local indices are its graph's nodes, then ``n`` for the start's (x, y) and
    ``n + 1`` for the goal's (x, y) on that level. The ends' links to a level's nodes are
    checked lazily, when A* pops them (as ``visgraph`` does on small maps): a long link
    costs a full segment test, and A* pops few of them.
    """

    def __init__(self, planner: LayeredPlanner, start: np.ndarray, goal: np.ndarray,
                 climb_cost: float, descent_cost: float, deadline: Deadline) -> None:
        model = planner.model
        self.obstacle_model = planner.obstacle_model
        self.start, self.goal = start, goal
        self.climb_cost, self.descent_cost = climb_cost, descent_cost
        self.levels = model.levels(float(start[2]), float(goal[2])).tolist()
        self.graphs = []
        for z in self.levels:  # a level graph can take seconds to build the first time
            deadline.check()
            self.graphs.append(planner.graph(model.blocking(z)))
        sizes = [len(g.nodes) + 2 for g in self.graphs]
        self.offset = np.concatenate([[0], np.cumsum(sizes)]).tolist()
        self.level_of = np.repeat(np.arange(len(sizes)), sizes).tolist()
        # Per level: each end's candidate nodes, and which ends each candidate may reach.
        self.present: list[tuple[bool, bool]] = []
        self.end_links: list[tuple[list[int], list[int]]] = []
        self.ends_of: list[dict[int, list[int]]] = []
        self.direct: list[bool] = []
        for g in self.graphs:
            self._link_ends(g)
        self.climbs = []
        self.end_climbs: list[tuple[bool, bool]] = []
        for i in range(len(self.levels) - 1):
            z_lo, z_hi = self.levels[i], self.levels[i + 1]
            self.climbs.append(planner._vertex_climbs(z_lo, z_hi, self.graphs[i],
                                                      self.graphs[i + 1]))
            ends = []
            for which, xy in enumerate((start[:2], goal[:2])):
                ok = self.present[i][which] and self.present[i + 1][which]
                ends.append(ok and not model.vertical_blocked(xy[None, :], z_lo, z_hi,
                                                              self.obstacle_model)[0])
            self.end_climbs.append((ends[0], ends[1]))
        self.h = self._heuristic()
        self.checks = 0

    def _link_ends(self, g: LevelGraph) -> None:
        """Find the nodes the start's and goal's (x, y) may link to on one level (tangent)."""
        obstacles = g.env.planning_obstacles(self.obstacle_model)
        ends = [g.env.to_local(self.start[:2]), g.env.to_local(self.goal[:2])]
        free = [len(obstacles.containing(p)) == 0 for p in ends]
        self.present.append((free[0], free[1]))
        links: list[list[int]] = [[], []]
        ends_of: dict[int, list[int]] = {}
        n = len(g.nodes)
        for which, p in enumerate(ends):
            if not free[which] or n == 0:
                continue
            d = g.nodes - p
            links[which] = np.flatnonzero(
                tangent_mask(d[:, 0], d[:, 1], g.to_prev, g.to_next)).tolist()
            for k in links[which]:
                ends_of.setdefault(k, []).append(n + which)
        self.end_links.append((links[0], links[1]))
        self.ends_of.append(ends_of)
        self.direct.append(all(free))

    def _heuristic(self) -> list[float]:
        """Straight-line distance to the goal's (x, y) plus the net climb or descent left."""
        parts = []
        zg = float(self.goal[2])
        for z, g in zip(self.levels, self.graphs, strict=True):
            xy = np.vstack([g.world, self.start[None, :2], self.goal[None, :2]])
            dist = np.hypot(xy[:, 0] - self.goal[0], xy[:, 1] - self.goal[1])
            vertical = self.climb_cost * max(0.0, zg - z) + self.descent_cost * max(0.0, z - zg)
            parts.append(dist + vertical)
        return np.concatenate(parts).tolist()

    # -- the search ------------------------------------------------------------------------
    def _local(self, i: int, k: int) -> np.ndarray:
        """Node ``k`` of level ``i`` in that level's local frame."""
        g = self.graphs[i]
        n = len(g.nodes)
        if k < n:
            return g.nodes[k]
        return g.env.to_local(self.start[:2] if k == n else self.goal[:2])

    def node_xyz(self, u: int) -> np.ndarray:
        """World coordinates of node ``u``."""
        i = self.level_of[u]
        k = u - self.offset[i]
        g = self.graphs[i]
        n = len(g.nodes)
        xy = g.world[k] if k < n else (self.start[:2] if k == n else self.goal[:2])
        return np.array([xy[0], xy[1], self.levels[i]])

    def _edges(self, u: int) -> list[tuple[int, float, bool]]:
        """Edges out of ``u``: ``(node, cost, checked later)``."""
        i = self.level_of[u]
        base = self.offset[i]
        k = u - base
        g = self.graphs[i]
        n = len(g.nodes)
        out: list[tuple[int, float, bool]] = []
        here = self._local(i, k)
        if k < n:
            out.extend((base + nb, w, False) for nb, w in g.neighbours[k])
            for e in self.ends_of[i].get(k, ()):
                out.append((base + e, float(np.hypot(*(self._local(i, e) - here))), True))
        else:
            for nb in self.end_links[i][k - n]:
                out.append((base + nb, float(np.hypot(*(g.nodes[nb] - here))), True))
            if self.direct[i]:
                other = 2 * n + 1 - k
                w = float(np.hypot(*(self.goal[:2] - self.start[:2])))
                out.append((base + other, w, True))
        if i + 1 < len(self.levels):
            rise = self.levels[i + 1] - self.levels[i]
            v = self.climbs[i][0].get(k) if k < n else (
                len(self.graphs[i + 1].nodes) + k - n if self.end_climbs[i][k - n] else None)
            if v is not None:
                out.append((self.offset[i + 1] + v, self.climb_cost * rise, False))
        if i > 0:
            drop = self.levels[i] - self.levels[i - 1]
            v = self.climbs[i - 1][1].get(k) if k < n else (
                len(self.graphs[i - 1].nodes) + k - n if self.end_climbs[i - 1][k - n] else None)
            if v is not None:
                out.append((self.offset[i - 1] + v, self.descent_cost * drop, False))
        return out

    def _link_free(self, u: int, v: int) -> bool:
        """Check a lazy link between two nodes of one level."""
        i = self.level_of[u]
        base = self.offset[i]
        a, b = self._local(i, u - base), self._local(i, v - base)
        self.checks += 1
        if np.array_equal(a, b):
            return True
        return self.graphs[i].env.planning_obstacles(self.obstacle_model).is_free(a, b)

    def run(self, deadline: Deadline) -> tuple[np.ndarray | None, dict]:
        """Run A* from the start node to the goal node."""
        i_s = self.levels.index(float(self.start[2]))
        i_g = self.levels.index(float(self.goal[2]))
        source = self.offset[i_s] + len(self.graphs[i_s].nodes)
        target = self.offset[i_g] + len(self.graphs[i_g].nodes) + 1
        total = self.offset[-1]
        stats = {"levels": len(self.levels), "nodes": total, "expanded": 0}
        best = [math.inf] * total
        parent = [-1] * total
        closed = bytearray(total)
        h = self.h
        best[source] = 0.0
        # Entries: (f, g, node, parent, lazy). A lazy entry's last edge is checked when popped;
        # it does not lower best[], so a blocked link never hides a dearer free one.
        heap: list[tuple[float, float, int, int, bool]] = [(h[source], 0.0, source, -1, False)]
        expanded = 0
        while heap:
            _, g_u, u, via, lazy = heapq.heappop(heap)
            if closed[u] or (lazy and not self._link_free(via, u)):
                continue
            closed[u] = 1
            parent[u] = via
            if u == target:
                stats.update(expanded=expanded, checks=self.checks)
                return self._path(parent, target), stats
            expanded += 1
            if expanded % _DEADLINE_EVERY == 0:
                deadline.check()
            for v, w, check in self._edges(u):
                ng = g_u + w
                if closed[v] or ng >= best[v]:
                    continue
                if not check:
                    best[v] = ng
                heapq.heappush(heap, (ng + h[v], ng, v, u, check))
        stats.update(expanded=expanded, checks=self.checks)
        return None, stats

    def _path(self, parent: list[int], target: int) -> np.ndarray:
        chain = [target]
        while parent[chain[-1]] >= 0:
            chain.append(parent[chain[-1]])
        points = [self.node_xyz(u) for u in reversed(chain)]
        points[0], points[-1] = self.start.copy(), self.goal.copy()
        return vertical_exact(np.array(points))


def vertical_exact(path: np.ndarray) -> np.ndarray:
    """Make every altitude change exactly vertical and merge runs of one climb or descent.

    Two levels' copies of a cover vertex may differ by an ulp (each level computes in its own
    local frame), so each run of altitude changes takes one (x, y): the start's or the goal's
    (exact) when it begins or ends there, else that of the waypoint where it begins.
    """
    path = path.copy()
    last = len(path) - 1
    k = 0
    while k < last:
        if path[k + 1, 2] == path[k, 2]:
            k += 1
            continue
        end = k + 1
        while end < last and path[end + 1, 2] != path[end, 2]:
            end += 1
        path[k:end + 1, :2] = path[last, :2] if end == last else path[k, :2]
        k = end
    # The start's or goal's (x, y) may also be a cover vertex, or the two may share an
    # (x, y): a node may repeat the waypoint before it.
    keep = np.ones(len(path), dtype=bool)
    keep[1:] = np.any(path[1:] != path[:-1], axis=1)
    keep[-1] = True
    path = path[keep] if keep.sum() >= 2 else path[[0, -1]]
    last = len(path) - 1
    keep = np.ones(len(path), dtype=bool)
    for k in range(1, last):
        before, after = path[k, 2] - path[k - 1, 2], path[k + 1, 2] - path[k, 2]
        if before * after > 0:  # the same climb or descent continues
            keep[k] = False
    return path[keep]
