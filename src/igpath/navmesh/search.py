"""Polyanya: the exact Euclidean shortest path over a navigation mesh's edges.

After Cui, Harabor & Grastien, *Compromise-free Pathfinding on a Navigation Mesh* (IJCAI
2017). A search node is an *interval* ``[lo, hi]`` on a mesh edge, seen from a *root* (the
start, or the last vertex where the path bends), entering the triangle behind the edge.
Expanding it projects the two rays root→lo and root→hi through that triangle:

* the part of the far edges between the rays is *observable* from the root: new intervals
  with the same root;
* the parts outside the rays are *non-observable*; they are reachable only by bending at an
  interval end that is a mesh corner, so only then do they become intervals rooted there.

When the root is itself an end of the entry edge (just after bending), the whole triangle is
visible from it and the search fans around that vertex. ``f = g + h`` where ``g`` is the
length to the root and ``h`` the shortest distance from the root through the interval to the
goal, found by reflecting the goal across the interval's line when both lie on the same
side. Nodes whose root was already reached more cheaply are pruned. A* order makes the first
goal node popped the shortest path; its legs are checked with the exact predicate before it
is accepted (floating-point projections decide near-degenerate visibility generously, the
exact check has the last word).

Everything here works on plain lists built once per mesh (:class:`SearchMesh`), in the
mesh's coordinates.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .mesh import NavMesh

__all__ = ["SearchMesh", "SearchResult", "polyanya"]

#: Relative tolerance of the root pruning: a root reached this much worse than its best is
#: dropped; within it both are kept (rounding must not discard the only valid one).
_PRUNE_SLACK = 1e-12
#: At most this many roots per vertex within the pruning tolerance of its best g.
_TIES = 3
#: Pops between deadline checks.
_CHECK_EVERY = 512


@dataclass
class SearchMesh:
    """The mesh as Python lists, for the search's scalar inner loop."""

    xy: list
    tri: list
    adj: list
    adj_edge: list
    corner: list
    fans: dict
    scale: float
    wedge: list

    @classmethod
    def from_mesh(cls, mesh: NavMesh) -> SearchMesh:
        """Convert a :class:`NavMesh` (once per mesh)."""
        return cls(mesh.vertices.tolist(), mesh.triangles.tolist(), mesh.adjacent.tolist(),
                   mesh.adjacent_edge.tolist(), mesh.corner.tolist(), mesh.fans,
                   float(np.abs(mesh.vertices[3:]).max()) if len(mesh.vertices) > 3 else 1.0,
                   mesh.wedge.tolist())


@dataclass
class SearchResult:
    """The search's answer: waypoints (None when the goal was not reached) and counters."""

    path: list | None
    stats: dict = field(default_factory=dict)


def _orient(ax: float, ay: float, bx: float, by: float, px: float, py: float) -> float:
    return (bx - ax) * (py - ay) - (by - ay) * (px - ax)


class _Search:
    """One query's state: the open list, the roots and their best lengths."""

    def __init__(self, sm: SearchMesh, start: tuple, goal: tuple, goal_tris: set,
                 leg_free: Callable[[tuple, tuple], bool]) -> None:
        self.sm = sm
        self.goal = goal
        self.goal_tris = goal_tris
        self.leg_free = leg_free
        self.heap: list = []
        self.seq = 0
        # Roots: (x, y, vertex or -1, parent root, g).
        self.roots: list[tuple] = [(start[0], start[1], -1, -1, 0.0)]
        self.best: dict[int, float] = {}
        self.ties: dict[int, int] = {}
        self.generated = 0
        self.tol = 1e-12 * max(sm.scale, abs(goal[0]), abs(goal[1]), abs(start[0]),
                               abs(start[1]), 1e-300)
        self.leg_ok: dict[int, bool] = {0: True}

    # -- roots ------------------------------------------------------------------------------
    def new_root(self, parent: int, vertex: int) -> int:
        """Return a root at ``vertex`` reached from root ``parent``, or -1 if pruned."""
        rx, ry, _, _, g = self.roots[parent]
        vx, vy = self.sm.xy[vertex]
        g2 = g + math.hypot(vx - rx, vy - ry)
        best = self.best.get(vertex, math.inf)
        if g2 > best * (1 + _PRUNE_SLACK):
            return -1
        if g2 >= best:
            ties = self.ties.get(vertex, 0)
            if ties >= _TIES:
                return -1
            self.ties[vertex] = ties + 1
        else:
            self.best[vertex] = g2
            self.ties[vertex] = 0
        self.roots.append((vx, vy, vertex, parent, g2))
        return len(self.roots) - 1

    # -- pushing ----------------------------------------------------------------------------
    def push_goal(self, root: int) -> None:
        """Queue the goal, reached straight from ``root``."""
        rx, ry, _, _, g = self.roots[root]
        f = g + math.hypot(self.goal[0] - rx, self.goal[1] - ry)
        self.seq += 1
        heapq.heappush(self.heap, (f, self.seq, root, 0.0, 0.0, 0.0, 0.0, -1, -1, -1, -1))

    def push(self, root: int, t: int, e: int, lo: tuple, hi: tuple, lo_v: int, hi_v: int
             ) -> None:
        """Queue the interval on edge ``e`` of triangle ``t`` (``lo`` nearer its end vertex).

        The node enters the free triangle across the edge; nothing is queued at an obstacle.
        """
        n = self.sm.adj[t][e]
        if n < 0:
            return
        k = self.sm.adj_edge[t][e]
        rx, ry, rv, _, g = self.roots[root]
        gx, gy = self.goal
        h = self.heuristic(rx, ry, rv, n, k, lo, hi, gx, gy)
        self.seq += 1
        self.generated += 1
        heapq.heappush(self.heap, (g + h, self.seq, root, lo[0], lo[1], hi[0], hi[1],
                                   lo_v, hi_v, n, k))

    def heuristic(self, rx: float, ry: float, rv: int, n: int, k: int, lo: tuple, hi: tuple,
                  gx: float, gy: float) -> float:
        """Shortest distance root → interval → goal (the goal reflected when on the root's side)."""
        tri = self.sm.tri[n]
        p0, p1 = tri[k], tri[(k + 1) % 3]
        if rv == p0 or rv == p1:
            return math.hypot(gx - rx, gy - ry)
        ax, ay = self.sm.xy[p0]
        bx, by = self.sm.xy[p1]
        side_r = _orient(ax, ay, bx, by, rx, ry)
        side_g = _orient(ax, ay, bx, by, gx, gy)
        if (side_r < 0) == (side_g < 0) and side_g != 0:
            dx, dy = bx - ax, by - ay
            s = ((gx - ax) * dx + (gy - ay) * dy) / (dx * dx + dy * dy)
            fx, fy = ax + s * dx, ay + s * dy
            gx, gy = 2 * fx - gx, 2 * fy - gy
        if _orient(rx, ry, lo[0], lo[1], gx, gy) > 0:
            return math.hypot(lo[0] - rx, lo[1] - ry) + math.hypot(gx - lo[0], gy - lo[1])
        if _orient(rx, ry, hi[0], hi[1], gx, gy) < 0:
            return math.hypot(hi[0] - rx, hi[1] - ry) + math.hypot(gx - hi[0], gy - hi[1])
        return math.hypot(gx - rx, gy - ry)

    # -- expanding --------------------------------------------------------------------------
    def expand_from_point(self, root: int, triangles: list, skip_vertex: int) -> None:
        """Queue every edge of ``triangles`` seen whole from the root (a start or a pinch)."""
        rx, ry = self.roots[root][0], self.roots[root][1]
        xy = self.sm.xy
        for t in triangles:
            if t in self.goal_tris:
                self.push_goal(root)
            tri = self.sm.tri[t]
            for e in range(3):
                a, b = tri[e], tri[(e + 1) % 3]
                if skip_vertex in (a, b):
                    continue
                (ax, ay), (bx, by) = xy[a], xy[b]
                if abs(_orient(ax, ay, bx, by, rx, ry)) <= self.tol * math.hypot(
                        bx - ax, by - ay):
                    continue  # the root lies on this edge: the triangle beyond is in the list
                self.push(root, t, e, (bx, by), (ax, ay), b, a)

    def taut(self, rx: float, ry: float, vertex: int, side: int) -> bool:
        """Whether a path from (rx, ry) can bend taut at ``vertex``: round the obstacle there.

        ``side`` 1 is a left (counter-clockwise) bend, 0 a right one. The bend is taut when
        the free wedge's boundary on that side lies within a straight angle of the ray's
        continuation; otherwise the path would bend away from the obstacle, and the region
        behind is seen straight from the root. Unknown wedges (pinches) allow every bend.
        """
        w = self.sm.wedge[vertex][side]
        if w < 0:
            return True
        vx, vy = self.sm.xy[vertex]
        wx, wy = self.sm.xy[w]
        o = _orient(rx, ry, vx, vy, wx, wy)
        return o >= 0 if side == 1 else o <= 0

    def _grazes(self, rx: float, ry: float, p: list, v: list, side: int) -> bool:
        """Whether the ray root→p runs along p→v (within rounding), ``side`` as in taut."""
        o = _orient(rx, ry, p[0], p[1], v[0], v[1])
        tol = self.tol * (math.hypot(p[0] - rx, p[1] - ry) + math.hypot(v[0] - rx, v[1] - ry))
        return o >= -tol if side == 1 else o <= tol

    def bend(self, root: int, vertex: int, t: int) -> int:
        """Return a root at corner ``vertex`` (or -1); jump across it where it is a pinch."""
        new = self.new_root(root, vertex)
        if new >= 0 and vertex in self.sm.fans:
            for fan in self.sm.fans[vertex]:
                if t not in fan:
                    self.expand_from_point(new, fan, vertex)
        return new

    def expand(self, root: int, lo: tuple, hi: tuple, lo_v: int, hi_v: int, t: int, k: int
               ) -> None:
        """Queue the successors of the interval [lo, hi] entering triangle ``t`` by edge ``k``."""
        sm = self.sm
        tri = sm.tri[t]
        i0, i1, iv = tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]
        e_left, e_right = (k + 2) % 3, (k + 1) % 3  # edges v→p0 and p1→v
        p0, p1, v = sm.xy[i0], sm.xy[i1], sm.xy[iv]
        rx, ry, rv = self.roots[root][0], self.roots[root][1], self.roots[root][2]
        if rv == i0 or rv == i1:  # fanning around the root: the whole triangle is visible
            if t in self.goal_tris:
                self.push_goal(root)
            if rv == i0:
                self.push(root, t, e_right, v, p1, iv, i1)
                self.push(root, t, e_left, p0, v, i0, iv)
            else:
                self.push(root, t, e_left, p0, v, i0, iv)
                self.push(root, t, e_right, v, p1, iv, i1)
            return
        ca = self._chain(rx, ry, lo, lo_v == i0, p0, p1, v)
        cb = self._chain(rx, ry, hi, False, p0, p1, v)
        if hi_v == i1 and cb > 1.0 and _orient(rx, ry, p1[0], p1[1], v[0], v[1]) >= 0:
            cb = 2.0  # the ray through p1 leaves by p1 itself
        cb = max(ca, cb)
        bends: dict[int, int] = {}

        def bend_at(vertex: int) -> int:
            if vertex not in bends:
                bends[vertex] = self.bend(root, vertex, t)
            return bends[vertex]

        lo_bend = lo_v == i0 and sm.corner[i0] and self.taut(rx, ry, i0, 1)
        hi_bend = hi_v == i1 and sm.corner[i1] and self.taut(rx, ry, i1, 0)
        # A ray along the edge p0–v (or v–p1) leaves nothing of this triangle behind it, but
        # the triangle across that edge is: bend there too (within rounding of collinear).
        if lo_bend and ca == 0.0:
            lo_bend = self._grazes(rx, ry, p0, v, 1)
        if hi_bend and cb == 2.0:
            hi_bend = self._grazes(rx, ry, p1, v, 0)
        if t in self.goal_tris:
            self._goal_in_triangle(root, lo, hi, i0 if lo_bend else -1,
                                   i1 if hi_bend else -1, bend_at)
        # Observable: the far chain p0 → v → p1 between the rays.
        if ca < 1.0 or ca == cb == 1.0:
            end = min(cb, 1.0)
            self.push(root, t, e_left, self._at(ca, p0, p1, v), self._at(end, p0, p1, v),
                      i0 if ca == 0.0 else -1, iv if end == 1.0 else -1)
        if cb > 1.0 and (ca < cb or ca == cb):
            first = max(ca, 1.0)
            if first < cb or ca == cb:
                self.push(root, t, e_right, self._at(first, p0, p1, v),
                          self._at(cb, p0, p1, v), iv if first == 1.0 else -1,
                          i1 if cb == 2.0 else -1)
        # Non-observable: bend at an interval end that is a corner.
        if lo_bend:
            new = bend_at(i0)
            if new >= 0:
                self.push(new, t, e_left, p0, v, i0, iv)  # collinear with the new root: a fan
                if ca > 1.0:
                    self.push(new, t, e_right, v, self._at(ca, p0, p1, v), iv, -1)
        if hi_bend:
            new = bend_at(i1)
            if new >= 0:
                if cb < 1.0:
                    self.push(new, t, e_left, self._at(cb, p0, p1, v), v, -1, iv)
                self.push(new, t, e_right, v, p1, iv, i1)  # collinear with the new root

    def _goal_in_triangle(self, root: int, lo: tuple, hi: tuple, lo_corner: int,
                          hi_corner: int, bend_at: Callable[[int], int]) -> None:
        """Queue the goal in this triangle: straight from the root, or bending at an end."""
        rx, ry = self.roots[root][0], self.roots[root][1]
        gx, gy = self.goal
        tol = self.tol * (math.hypot(gx - rx, gy - ry) + self.tol)
        o_lo = _orient(rx, ry, lo[0], lo[1], gx, gy)
        o_hi = _orient(rx, ry, hi[0], hi[1], gx, gy)
        if o_lo <= tol and o_hi >= -tol:
            self.push_goal(root)
        for vertex, beyond in ((lo_corner, o_lo >= -tol), (hi_corner, o_hi <= tol)):
            if vertex >= 0 and beyond:
                new = bend_at(vertex)
                if new >= 0:
                    self.push_goal(new)

    @staticmethod
    def _chain(rx: float, ry: float, x: tuple, at_p0: bool, p0: list, p1: list, v: list
               ) -> float:
        """Where the ray root→x leaves the triangle, as a position on the chain p0→v→p1.

        0 is p0, 1 is v, 2 is p1; [0, 1] is the edge p0–v and [1, 2] the edge v–p1.
        """
        o = _orient(rx, ry, x[0], x[1], v[0], v[1])
        if at_p0 and o <= 0:
            return 0.0
        if o == 0:
            return 1.0
        dx, dy = x[0] - rx, x[1] - ry
        if o < 0:  # v lies right of the ray: it leaves by the edge p0–v
            ax, ay, bx, by, base = p0[0], p0[1], v[0], v[1], 0.0
        else:
            ax, ay, bx, by, base = v[0], v[1], p1[0], p1[1], 1.0
        den = dx * (by - ay) - dy * (bx - ax)
        if den == 0:
            return base
        s = (dx * (ry - ay) - dy * (rx - ax)) / den
        return base + min(1.0, max(0.0, s))

    @staticmethod
    def _at(c: float, p0: list, p1: list, v: list) -> tuple:
        """The point at chain position ``c`` (exact at the vertices)."""
        if c <= 0.0:
            return (p0[0], p0[1])
        if c == 1.0:
            return (v[0], v[1])
        if c >= 2.0:
            return (p1[0], p1[1])
        if c < 1.0:
            return (p0[0] + c * (v[0] - p0[0]), p0[1] + c * (v[1] - p0[1]))
        s = c - 1.0
        return (v[0] + s * (p1[0] - v[0]), v[1] + s * (p1[1] - v[1]))

    # -- the goal ---------------------------------------------------------------------------
    def path_of(self, root: int) -> list:
        """The waypoints from the start to the goal through the chain of roots."""
        chain = []
        while root >= 0:
            r = self.roots[root]
            chain.append((r[0], r[1]))
            root = r[3]
        chain.reverse()
        chain.append(self.goal)
        return chain

    def legs_free(self, root: int) -> bool:
        """Whether every leg of the path through ``root`` to the goal passes the exact check."""
        r = self.roots[root]
        if not self.leg_free((r[0], r[1]), self.goal):
            return False
        pending = []
        while root not in self.leg_ok:
            pending.append(root)
            root = self.roots[root][3]
        ok = self.leg_ok[root]
        for node in reversed(pending):
            if ok:
                x, y, _, parent, _ = self.roots[node]
                px, py = self.roots[parent][0], self.roots[parent][1]
                ok = self.leg_free((px, py), (x, y))
            self.leg_ok[node] = ok
        return ok

    def run(self, deadline_check: Callable[[], None]) -> SearchResult:
        """Pop nodes until the goal comes out of the open list with a checked path."""
        popped = rejected = 0
        best, roots = self.best, self.roots
        while self.heap:
            node = heapq.heappop(self.heap)
            popped += 1
            if popped % _CHECK_EVERY == 1:
                deadline_check()
            _, _, root, lox, loy, hix, hiy, lo_v, hi_v, t, k = node
            rv, g = roots[root][2], roots[root][4]
            if rv >= 0 and g > best[rv] * (1 + _PRUNE_SLACK):
                continue
            if t < 0:
                if self.legs_free(root):
                    return SearchResult(self.path_of(root), self._stats(popped, rejected))
                rejected += 1
                continue
            self.expand(root, (lox, loy), (hix, hiy), lo_v, hi_v, t, k)
        return SearchResult(None, self._stats(popped, rejected))

    def _stats(self, popped: int, rejected: int) -> dict:
        return {"expanded": popped, "generated": self.generated, "roots": len(self.roots),
                "rejected_goals": rejected}


def polyanya(sm: SearchMesh, start: tuple, goal: tuple, start_tris: list, goal_tris: list,
             start_vertex: int, leg_free: Callable[[tuple, tuple], bool],
             deadline_check: Callable[[], None] = lambda: None) -> SearchResult:
    """Return the shortest path from ``start`` to ``goal`` over the mesh.

    Parameters
    ----------
    sm : SearchMesh
        The mesh.
    start, goal : tuple of float
        The end points (mesh coordinates).
    start_tris, goal_tris : list of int
        The free triangles holding each end point (see :class:`PointLocator`).
    start_vertex : int
        The mesh vertex the start lies on, or -1.
    leg_free : callable
        ``leg_free(a, b)``: the exact test that segment a–b enters no obstacle.
    deadline_check : callable
        Called every few hundred pops; raises to stop the search.

    Returns
    -------
    SearchResult
        ``path`` is None when no path exists in the mesh.
    """
    search = _Search(sm, start, goal, set(goal_tris), leg_free)
    if start_vertex >= 0:
        search.roots[0] = (start[0], start[1], start_vertex, -1, 0.0)
        search.best[start_vertex] = 0.0
    search.expand_from_point(0, list(start_tris), start_vertex)
    return search.run(deadline_check)
