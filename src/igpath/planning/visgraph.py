"""The exact Euclidean shortest path: A* on the reduced visibility graph.

The graph (:mod:`.visibility`) is built once per workspace and obstacle model, in the
planner's constructor. A query links the start and the goal to the nodes they see
tangentially and runs A* with the Euclidean heuristic. On small maps those links are checked
lazily, only when A* pops them; on large ones they are decided up front in one vectorised
batch. Every link check is exact (GEOS), so the path is the exact shortest among the model's
obstacles.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely

from ..errors import PlanningFailure
from ..kernels.switch import kernel_module
from ..options import ObstacleModel, OptionsBase, option
from .base import Capabilities, Deadline, Planner, PlannerOutput, PlanStatus, success_output
from .registry import register
from .visibility import (  # noqa: F401  (re-exported)
    VisibilityGraph,
    convex_graph,
    general_graph,
    ring_vertices,
    tangent_mask,
)

if TYPE_CHECKING:
    from ..obstacles import ObstacleSet
    from ..workspace import Workspace

__all__ = [
    "VisibilityGraphPlanner",
    "VisibilityGraph",
    "convex_graph",
    "general_graph",
    "ring_vertices",
    "tangent_mask",
    "estimated_prepare_mb",
    "DEFAULT_MEMORY_LIMIT_MB",
]

# Nodes from which a query decides its start and goal links in one batch.
_BATCH_FROM = 1_500
# A* iterations between deadline checks.
_DEADLINE_EVERY = 256
_NO_PATH = "no path: the goal is not reachable from the start (enclosed by obstacles)"


#: Default cap on the estimated memory of preparing the graph, in MB.
DEFAULT_MEMORY_LIMIT_MB = 4096.0

# Peak bytes per (vertex pair) when preparing, measured by `igpath bench exact` (~5 at 5,000
# vertices, ~6 at 10,000), with a margin.
_BYTES_PER_PAIR = 8.0


def estimated_prepare_mb(obstacles: ObstacleSet) -> float:
    """Estimate the peak memory (MB) of preparing the visibility graph of ``obstacles``.

    Parameters
    ----------
    obstacles : ObstacleSet
        The obstacles.

    Returns
    -------
    float
        Megabytes, growing with the square of the vertex count.
    """
    if obstacles.vertices is not None:
        n = sum(len(v) for v in obstacles.vertices)
    else:
        n = int(shapely.get_num_coordinates(obstacles.geoms).sum())
    return _BYTES_PER_PAIR * float(n) * float(n) / 1e6


@register
class VisibilityGraphPlanner(Planner):
    """The exact shortest path among the obstacles (reduced visibility graph + A*).

    Prepared once per workspace and obstacle model: the constructor builds the graph.
    Supports both obstacle models: ``hull`` (the convex covers every planner sees) and
    ``polygon`` (the original polygons, concave parts and holes included).

    Parameters
    ----------
    workspace : Workspace
        The workspace.
    obstacle_model : ObstacleModel
        ``hull`` or ``polygon``.
    options : VisibilityGraphPlanner.Options
        ``memory_limit_mb``: refuse to prepare (every query then returns FAILED, saying
        why) when the estimated peak memory exceeds this; see :func:`estimated_prepare_mb`.

    Attributes
    ----------
    nodes : numpy.ndarray
        The graph's vertices (local frame), shape (N, 2).
    edge_count : int
        Undirected edges of the graph.
    prepare_stats : dict
        Candidate counts of the prepare step (for benchmarks).

    Examples
    --------
    >>> import igpath
    >>> env = igpath.Environment([[(4, -1), (6, -1), (6, 1), (4, 1)]], clearance=0)
    >>> res = env.plan((0, 0), (10, 0), "visgraph")
    >>> res.path.tolist(), round(res.length, 6)
    ([[0.0, 0.0], [4.0, -1.0], [6.0, -1.0], [10.0, 0.0]], 10.246211)
    """

    name = "visgraph"
    capabilities = Capabilities(exact=True,
                                obstacle_models=(ObstacleModel.HULL, ObstacleModel.POLYGON))

    @dataclass(frozen=True)
    class Options(OptionsBase):
        """The options of ``visgraph``."""

        memory_limit_mb: float = option(
            DEFAULT_MEMORY_LIMIT_MB, "number", minimum=0.0, exclusive_minimum=True,
            finite=False, doc="refuse to prepare a graph estimated to need more memory (MB)")

    def __init__(self, workspace: Workspace, obstacle_model: ObstacleModel,
                 options: VisibilityGraphPlanner.Options | None = None) -> None:
        super().__init__(workspace, obstacle_model, options)
        obstacles = self.obstacles
        limit = self.options.memory_limit_mb
        estimate = estimated_prepare_mb(obstacles)
        if estimate > limit:
            raise PlanningFailure(
                f"visgraph: preparing {len(obstacles)} obstacles needs about {estimate:,.0f} MB "
                f"(memory grows with the square of the vertex count), over memory_limit_mb="
                f"{limit:g}; use igp or astar, or raise the limit"
            )
        if obstacles.vertices is not None:
            graph = convex_graph(obstacles)
        else:
            graph = general_graph(obstacles)
        self.nodes, self._to_prev, self._to_next = graph.nodes, graph.to_prev, graph.to_next
        self.edge_count = len(graph.left)
        self.prepare_stats = graph.stats
        self._links = graph.links
        csr = self._build_csr(graph.left, graph.right)
        self._csr = tuple(_read_only_view(arr) for arr in csr)
        # Heap pushes one expansion may need: the largest degree, and the goal's link.
        self._room = int(np.diff(self._csr[0]).max(initial=0)) + 2
        self._lists: list[list[tuple]] | None = None
        # Search states of the compiled query, kept between queries (allocating one costs
        # more than a small map's search).
        self._states: list[Any] = []
        # The search's graph arguments with the pack they were made for (see _search):
        # writeable arrays, which numba's dispatcher types in C (a read-only one costs
        # ~0.15 µs more per call); the kernel writes none of them.
        self._graph_args: tuple[Any, tuple] | None = None
        self._graph_arrays = (_writeable(self.nodes), _writeable(self._to_prev),
                              _writeable(self._to_next), *csr)

    # -- prepare -------------------------------------------------------------------------------
    def _build_csr(self, left: np.ndarray, right: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return the graph as CSR arrays: node k's neighbours, lengths at ptr[k]:ptr[k+1]."""
        n = len(self.nodes)
        src = np.concatenate([left, right]).astype(np.int64)
        dst = np.concatenate([right, left]).astype(np.int64)
        d = self.nodes[dst] - self.nodes[src]
        weight = np.hypot(d[:, 0], d[:, 1])
        order = np.argsort(src, kind="stable")
        src, dst, weight = src[order], dst[order], weight[order]
        ptr = np.searchsorted(src, np.arange(n + 1)).astype(np.int64)
        return ptr, dst, weight

    @property
    def _adjacency(self) -> list[list[tuple]]:
        """Neighbour lists ``[(node, length), ...]`` for the Python search (built on first use)."""
        if self._lists is None:
            ptr, dst, weight = self._csr
            bounds = ptr.tolist()
            pairs = list(zip(dst.tolist(), weight.tolist(), strict=True))
            self._lists = [pairs[bounds[k]:bounds[k + 1]] for k in range(len(self.nodes))]
        return self._lists

    def compiled_graph(self) -> tuple[tuple[np.ndarray, ...], int]:
        """Return the graph as the compiled search takes it, and the heap room it needs.

        ``(nodes, to_prev, to_next, ptr, dst, weight)`` (writeable arrays the kernels only
        read) and the pushes one expansion may need; for :mod:`igpath.one_call`.
        """
        return self._graph_arrays, self._room

    # -- query ---------------------------------------------------------------------------------
    def _tangent_from(self, p: np.ndarray) -> np.ndarray:
        """Return the nodes where the line from ``p`` is tangent (or that coincide with it)."""
        d = self.nodes - p
        return np.flatnonzero(tangent_mask(d[:, 0], d[:, 1], self._to_prev, self._to_next))

    def query(self, start: np.ndarray, goal: np.ndarray, deadline: Deadline) -> PlannerOutput:
        """Return the shortest path from ``start`` to ``goal`` (local frame)."""
        pack = self.obstacles.kernel_pack()
        if pack is not None:
            out = self._compiled_query(start, goal, deadline, pack)
            if out is not None:
                return out
        return self._python_query(start, goal, deadline)

    def _compiled_query(self, start: np.ndarray, goal: np.ndarray, deadline: Deadline,
                        pack: Any) -> PlannerOutput | None:
        """Answer the query with one compiled search (:mod:`igpath.kernels.vgsearch`).

        None when a link check is too close to call for the certified kernel: the Python
        search (:meth:`_python_query`, which asks GEOS) answers then, identically.
        """
        vg = _vgsearch()
        n = len(self.nodes)
        try:  # a state left by an earlier query (each query takes its own: threads may share)
            state = self._states.pop()
            state.reset()
        except IndexError:
            state = vg.SearchState(n, vg.capacity_for(n))
        try:
            return self._search(vg, state, start, goal, deadline, pack)
        finally:
            self._states.append(state)

    def _search(self, vg: Any, state: Any, start: np.ndarray, goal: np.ndarray,
                deadline: Deadline, pack: Any) -> PlannerOutput | None:
        """Run the compiled search in ``state`` (see :meth:`_compiled_query`)."""
        graph = self._graph_args
        if graph is None or graph[0] is not pack:  # the graph's arrays and the pack, once
            graph = self._graph_args = (pack, (*self._graph_arrays, *pack))
        (sx, sy), (gx, gy) = _xy(start), _xy(goal)
        # No time limit: one call. Else a pause before the first expansion and then every
        # _DEADLINE_EVERY expansions, where the Python loop checks the deadline.
        chunk = 1 << 62 if deadline.limit is None else 0
        while True:
            code, path = vg.search_path(sx, sy, gx, gy, *graph[1], *state.arrays(), chunk,
                                        self._room)
            if code == vg.PAUSED:
                deadline.check()
                chunk = _DEADLINE_EVERY
            elif code == vg.GROW:
                state.grow()
            else:
                break
        counters = state.counters.tolist()
        stats = {"expanded": counters[1], "checks": counters[2]}
        if code == vg.STRAIGHT or code == vg.FOUND:  # FOUND: walked back, what _path gives
            return success_output(path, stats)
        if code == vg.NO_PATH:
            return PlannerOutput(PlanStatus.NO_PATH, None, _NO_PATH, stats)
        return None  # UNDECIDED

    def _python_query(self, start: np.ndarray, goal: np.ndarray, deadline: Deadline
                      ) -> PlannerOutput:
        """Answer the query in Python: the compiled search's reference, and its fallback."""
        obstacles = self.obstacles
        checks = 1
        if obstacles.is_free(start, goal):
            return PlannerOutput(PlanStatus.SUCCESS, np.vstack([start, goal]), "",
                                 {"expanded": 0, "checks": checks})
        xy = self.nodes
        n = len(xy)
        goal_node = n  # index of the goal in the search
        starting = self._tangent_from(start)
        ending = self._tangent_from(goal)
        # Small maps: check the start and goal links lazily, one by one, when A* pops them.
        # Large maps: decide them all up front in one vectorised batch.
        lazy = self._links is None or n < _BATCH_FROM
        if not lazy:
            starting = starting[self._links.visible(start, starting)]
            ending = ending[self._links.visible(goal, ending)]
            checks += len(starting) + len(ending)
        to_goal = np.zeros(n, dtype=bool)
        to_goal[ending] = True
        to_goal_list = to_goal.tolist()
        hd = xy - goal
        h = np.hypot(hd[:, 0], hd[:, 1])
        sd = xy[starting] - start
        g0 = np.hypot(sd[:, 0], sd[:, 1])
        h_list = h.tolist()
        # Heap entries: (f, g, node, parent, lazy). A lazy entry's last leg (start -> node or
        # parent -> goal) has not been checked yet; it is checked when popped.
        heap = [(gs + h_list[w], gs, w, -1, lazy)
                for w, gs in zip(starting.tolist(), g0.tolist(), strict=True)]
        heapq.heapify(heap)
        best = [math.inf] * n
        parent = [-1] * n
        closed = bytearray(n)
        adjacency = self._adjacency
        expanded = 0
        while heap:
            _, g, node, via, unchecked = heapq.heappop(heap)
            if node != goal_node and closed[node]:
                continue
            if unchecked:
                a, b = (start, xy[node]) if via < 0 else (xy[via], goal)
                checks += 1
                if not obstacles.is_free(a, b):
                    continue
            if node == goal_node:
                return PlannerOutput(PlanStatus.SUCCESS, self._path(start, goal, parent, via),
                                     "", {"expanded": expanded, "checks": checks})
            if expanded % _DEADLINE_EVERY == 0:
                deadline.check()
            closed[node] = 1
            parent[node] = via
            expanded += 1
            if to_goal_list[node]:
                total = g + h_list[node]
                heapq.heappush(heap, (total, total, goal_node, node, lazy))
            for nb, w in adjacency[node]:
                if closed[nb]:
                    continue
                ng = g + w
                if ng < best[nb]:
                    best[nb] = ng
                    heapq.heappush(heap, (ng + h_list[nb], ng, nb, node, False))
        return PlannerOutput(PlanStatus.NO_PATH, None, _NO_PATH,
                             {"expanded": expanded, "checks": checks})

    def _path(self, start: np.ndarray, goal: np.ndarray, parent: list[int] | np.ndarray,
              last: int) -> np.ndarray:
        """Walk the parents back from the node before the goal."""
        chain = []
        node = last
        while node >= 0:
            chain.append(node)
            node = int(parent[node])
        return np.concatenate([start[None, :], self.nodes[chain[::-1]], goal[None, :]])


def _xy(p: np.ndarray) -> tuple[float, float]:
    """Return a point's two coordinates as floats (``tolist`` for an array: one call)."""
    return tuple(p.tolist()) if type(p) is np.ndarray else (float(p[0]), float(p[1]))


def _read_only_view(arr: np.ndarray) -> np.ndarray:
    """Return a read-only view of ``arr`` (what the planner's attributes expose)."""
    view = arr.view()
    view.flags.writeable = False
    return view


def _writeable(arr: np.ndarray) -> np.ndarray:
    """Return ``arr`` itself when writeable, else a writeable copy (for the kernel's calls)."""
    return arr if arr.flags.writeable else arr.copy()


def _vgsearch() -> Any:
    """Return :mod:`igpath.kernels.vgsearch`, imported on first use (it imports numba)."""
    return kernel_module("vgsearch")
