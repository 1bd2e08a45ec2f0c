"""A brute-force visibility-graph oracle around disjoint convex polygons (contract suite, soak).

:class:`VisibilityOracle` finds the shortest path that enters no polygon's interior, or
tells that none exists, from every tangent vertex pair, tested with NumPy where a wide
margin decides (:class:`~igpath.bench.interiors.ConvexInteriors`) and Shapely's exact
DE-9IM elsewhere. It uses nothing of igpath's planners or kernels: it checks them.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence

import numpy as np
import shapely

from .interiors import ConvexInteriors

__all__ = ["VisibilityOracle", "shortest_free_length"]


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
        self._polygon_of = np.repeat(np.arange(len(polygons)), sizes)
        self.geoms = np.array([shapely.Polygon(p) for p in polygons], dtype=object)
        self.tree = shapely.STRtree(self.geoms) if len(self.geoms) else None
        self._interiors = ConvexInteriors(polygons)
        if len(self.geoms):
            shapely.prepare(self.geoms)
        # Made when first needed: a search needs every edge, solvability far fewer.
        self._candidates: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self._adjacency: list[list[tuple[int, float]]] | None = None
        self._labels: np.ndarray | None = None

    @property
    def _pairs(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The candidate edges (vertex pairs tangent at both ends) and their lengths."""
        if self._candidates is None:
            ii, jj = np.triu_indices(len(self.nodes), k=1)
            keep = self._tangent(ii, self.nodes[jj]) & self._tangent(jj, self.nodes[ii])
            ii, jj = ii[keep], jj[keep]
            self._candidates = ii, jj, np.hypot(*(self.nodes[jj] - self.nodes[ii]).T)
        return self._candidates

    @property
    def adjacency(self) -> list[list[tuple[int, float]]]:
        """Per vertex, the vertices it sees along a tangent and their distances."""
        if self._adjacency is None:
            ii, jj, w = self._pairs
            free = self._free(self.nodes[ii], self.nodes[jj])
            self._adjacency = [[] for _ in range(len(self.nodes))]
            for a, b, d in zip(ii[free].tolist(), jj[free].tolist(), w[free].tolist(),
                               strict=True):
                self._adjacency[a].append((b, d))
                self._adjacency[b].append((a, d))
        return self._adjacency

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
        same, straight = self._straight(starts, goals)
        out = np.full(len(starts), math.inf)
        out[same] = 0.0
        direct = np.flatnonzero(straight & ~same)
        out[direct] = np.hypot(*(goals[direct] - starts[direct]).T)
        todo = np.flatnonzero(~straight)
        if len(todo) == 0:
            return out
        seen = self._visible_from(np.vstack([starts[todo], goals[todo]]))
        for k, q in enumerate(todo.tolist()):
            out[q] = self._search(seen[k], seen[len(todo) + k], goals[q])
        return out

    def _straight(self, starts: np.ndarray, goals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Return which queries are the same point, and which need no search (same or free)."""
        same = np.all(starts == goals, axis=1)
        straight = same.copy()
        todo = np.flatnonzero(~same)
        straight[todo] = self._free(starts[todo], goals[todo])
        return same, straight

    def solvable_many(self, starts: np.ndarray, goals: np.ndarray) -> np.ndarray:
        """Whether each query has a path: ``isfinite(shortest_many(...))``, found cheaper.

        A path exists when the start sees the goal, or when the start and the goal each see
        a vertex (along a tangent, as the first and last legs of a shortest path do) of one
        connected component of the visibility graph. When the graph is connected, one
        visible vertex per end point settles it, so the nearest candidates are tested first
        and the rest only for an end point that sees none of them.

        Parameters
        ----------
        starts, goals : numpy.ndarray
            Shape (Q, 2).

        Returns
        -------
        numpy.ndarray of bool
            Shape (Q,).
        """
        starts = np.asarray(starts, np.float64).reshape(-1, 2)
        goals = np.asarray(goals, np.float64).reshape(-1, 2)
        _, out = self._straight(starts, goals)
        todo = np.flatnonzero(~out)
        if len(todo) == 0 or len(self.nodes) == 0:
            return out
        ends = np.vstack([starts[todo], goals[todo]])
        labels = self._components()
        if np.all(labels == labels[0]):
            sees = self._sees_a_vertex(ends)
            out[todo] = sees[:len(todo)] & sees[len(todo):]
            return out
        seen = [set(labels[nodes].tolist()) for nodes, _ in self._visible_from(ends)]
        out[todo] = [bool(seen[k] & seen[len(todo) + k]) for k in range(len(todo))]
        return out

    def _components(self) -> np.ndarray:
        """Label each vertex with its connected component of the visibility graph.

        Any free segment joins its two vertices. The polygons' own edges and each vertex's
        three nearest vertices on other polygons are tried first; if they leave the graph
        in pieces, every candidate edge is tested, shortest first, in growing batches,
        until the graph is connected (more edges cannot split it) or none is left.
        """
        if self._labels is not None:
            return self._labels
        n = len(self.nodes)
        group = list(range(n))

        def root(i: int) -> int:
            while group[i] != i:
                group[i] = group[group[i]]
                i = group[i]
            return i

        def join(a: np.ndarray, b: np.ndarray) -> int:
            free = self._free(self.nodes[a], self.nodes[b])
            joined = 0
            for u, v in zip(a[free].tolist(), b[free].tolist(), strict=True):
                ru, rv = root(u), root(v)
                if ru != rv:
                    group[ru] = rv
                    joined += 1
            return joined

        near = min(3, n - 1)
        gap = np.hypot(*(self.nodes[:, None, :] - self.nodes[None, :, :]).transpose(2, 0, 1))
        gap[self._polygon_of[:, None] == self._polygon_of[None, :]] = np.inf
        nearest = np.argpartition(gap, near - 1, axis=1)[:, :near] if near > 0 else None
        first = [np.column_stack([np.arange(n), self._next])]
        if nearest is not None:
            first.append(np.column_stack([np.repeat(np.arange(n), near), nearest.ravel()]))
        tried = np.unique(np.sort(np.vstack(first), axis=1), axis=0)
        tried = tried[tried[:, 0] != tried[:, 1]]
        parts = n - join(tried[:, 0], tried[:, 1])
        ii, jj, w = self._pairs if parts > 1 else (None, None, np.empty(0))
        order = np.argsort(w, kind="stable")
        done, batch = 0, max(2 * n, 256)
        while parts > 1 and done < len(order):
            take = order[done:done + batch]
            done, batch = done + len(take), 2 * batch
            parts -= join(ii[take], jj[take])
        self._labels = np.array([root(i) for i in range(n)], dtype=np.intp)
        return self._labels

    def _sees_a_vertex(self, points: np.ndarray, first: int = 4) -> np.ndarray:
        """Whether each point sees some vertex (along a free segment).

        The ``first`` nearest vertices of every point are tested in one batch; a point that
        sees none of them has every tangent candidate tested (:meth:`_visible_from`), and
        a point with a path to anywhere sees a vertex along a tangent.
        """
        n = len(self.nodes)
        k = min(first, n)
        gap = np.hypot(*(points[:, None, :] - self.nodes[None, :, :]).transpose(2, 0, 1))
        nearest = np.argpartition(gap, k - 1, axis=1)[:, :k] if k < n else np.tile(
            np.arange(n), (len(points), 1))
        owner = np.repeat(np.arange(len(points)), nearest.shape[1])
        sees = np.zeros(len(points), dtype=bool)
        sees[owner[self._free(points[owner], self.nodes[nearest.ravel()])]] = True
        rest = np.flatnonzero(~sees)
        if len(rest):
            sees[rest] = [len(nodes) > 0 for nodes, _ in self._visible_from(points[rest])]
        return sees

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
