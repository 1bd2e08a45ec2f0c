"""Polyanya: the exact Euclidean shortest path over a navigation mesh's edges.

After Cui, Harabor & Grastien, *Compromise-free Pathfinding on a Navigation Mesh* (IJCAI
2017). A search node is an *interval* ``[lo, hi]`` on a mesh edge, seen from a *root* (the
start, or the last vertex where the path bends), entering the triangle behind the edge.
Expanding it projects the two rays root→lo and root→hi through that triangle:

* the part of the far edges between the rays is *observable* from the root: new intervals
  with the same root;
* the parts outside the rays are *non-observable*; they are reachable only by bending at an
  interval end that is a mesh corner (and only where the bend wraps the obstacle there: a
  taut bend), so only then do they become intervals rooted there.

When the root is itself an end of the entry edge (just after bending), the whole triangle is
visible from it and the search fans around that vertex. ``f = g + h`` where ``g`` is the
length to the root and ``h`` the shortest distance from the root through the interval to the
goal, found by reflecting the goal across the interval's line when both lie on the same
side. Nodes whose root was already reached more cheaply are pruned. In A* order the first
goal node popped is the shortest path; its legs are checked with the exact predicate before
it is accepted (floating-point projections decide near-degenerate visibility generously;
the exact check has the last word, and a rejected goal node just lets the search go on).

The kernel (:mod:`igpath.navmesh.kernel`) works on flat NumPy arrays (struct-of-arrays node
and root pools, an array binary heap), so the same code runs compiled by numba when it is
installed and as plain Python otherwise, with identical results (numba keeps IEEE semantics:
no fast-math). The kernel's arrays hold the free triangles only, numbered with the vertices
along a Z-order curve (:mod:`igpath.navmesh.order`: neighbours lie near in memory), with
32-bit triangle arrays. A mesh keeps its last query's pools for the next one. A single successor
interval that would be popped next, or within 0.2 % of it, is expanded at once (intermediate
pruning).
``IGPATH_NO_NUMBA=1`` forces the plain-Python path.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..errors import PlanningError
from .derive import renumbered
from .kernel import (
    _EXHAUSTED,
    _FOUND_ROOT,
    _FULL,
    _GENERATED,
    _NEXT,
    _NODES,
    _PAUSED,
    _POPPED,
    _POPS_PER_CALL,
    _PRUNED,
    _QID,
    _ROOTS,
    JIT,
    _expand_from_point,
    _queue,
    _run,
)
from .mesh import NavMesh
from .order import morton_order

__all__ = ["SearchMesh", "SearchResult", "polyanya", "JIT"]

#: A mesh keeps its node pools for the next query up to this many nodes (~72 bytes a node
#: with its heap slot), or :data:`_KEEP_PER_TRIANGLE` a free triangle if that is more.
_KEEP_NODES = 1 << 22
#: A cross-map query at 100,000 obstacles generates ~4.5 nodes a free triangle: its pools
#: (8.4 M nodes after doubling, ~600 MB) are kept; regrowing them cost ~10 % of a query.
_KEEP_PER_TRIANGLE = 8
#: Meshes with fewer free triangles keep the triangulation's order: their arrays fit in the
#: cache, so the curve order saves nothing a query (3,000 buildings, 39,000 free triangles:
#: the same query times side by side) and costs ~0.3 ms a prepare (a tenth at 200).
CURVE_ORDER_MIN = 100_000


@dataclass
class SearchMesh:
    """The mesh as the kernel's arrays, with the per-vertex scratch of the queries."""

    mesh: tuple
    scale: float
    margin: int
    best: np.ndarray
    stamp: np.ndarray
    ties: np.ndarray
    queries: int = 0
    #: The node and root pools of the last query, kept for the next one (the same size or
    #: larger is needed again: reusing them saves the doubling copies and fresh pages).
    pools: tuple | None = field(default=None, repr=False)

    #: Old -> kernel triangle ids (-1 for triangles the search never enters) and old ->
    #: kernel vertex ids: the kernel's arrays are in a space-filling-curve order.
    tri_rank: np.ndarray | None = field(default=None, repr=False)
    vertex_rank: np.ndarray | None = field(default=None, repr=False)
    #: The largest node pools kept for the next query.
    keep_nodes: int = _KEEP_NODES

    @classmethod
    def from_mesh(cls, mesh: NavMesh, *, curve_order: bool | None = None) -> SearchMesh:
        """Convert a :class:`NavMesh` (once per mesh).

        Parameters
        ----------
        mesh : NavMesh
            The mesh.
        curve_order : bool, optional
            Number the free triangles and the vertices along a Z-order curve
            (:mod:`igpath.navmesh.order`: the same paths, fewer cache misses); False keeps
            the mesh's order; None (default) orders meshes of at least
            :data:`CURVE_ORDER_MIN` free triangles. Either way the kernel holds the free
            triangles only.
        """
        n = len(mesh.vertices)
        if curve_order is None:
            curve_order = mesh.free_count >= CURVE_ORDER_MIN
        v_rank, t_rank, xy, corners, adjacent, adjacent_edge, corner, wedge = renumbered(
            mesh.vertices, mesh.triangles, mesh.free, mesh.adjacent, mesh.adjacent_edge,
            mesh.corner, mesh.wedge, morton_order(mesh.vertices) if curve_order else None)
        pinch = np.full(n, -1, dtype=np.int64)
        fan_ptr, fan_tri_ptr, fan_tris = [0], [0], []
        for p, (vertex, fans) in enumerate(sorted(mesh.fans.items())):
            pinch[v_rank[vertex]] = p
            for fan in fans:
                fan_tris.extend(fan)
                fan_tri_ptr.append(len(fan_tris))
            fan_ptr.append(len(fan_tri_ptr) - 1)
        # The per-triangle arrays the search reads at every step are 32-bit: half the cache
        # lines (ids stay far below 2^31: memory runs out first).
        arrays = (
            xy,
            corners,
            adjacent,
            adjacent_edge,
            corner,
            wedge,
            pinch,
            np.asarray(fan_ptr, dtype=np.int64),
            np.asarray(fan_tri_ptr, dtype=np.int64),
            t_rank[np.asarray(fan_tris, dtype=np.int64)].astype(np.int64),
            np.full((n, 0), np.inf),  # the landmark distances (see landmarks.py): none yet
        )
        # The most nodes (and roots) one expansion can queue: a triangle's goal, edges and
        # bends, where each bend at a pinch queues one node per other fan; a fan queues that
        # for each of its triangles.
        fan_len = max((len(f) for fans in mesh.fans.values() for f in fans), default=1)
        fan_count = max((len(fans) for fans in mesh.fans.values()), default=0)
        scale = float(np.abs(mesh.vertices[3:]).max()) if n > 3 else 1.0
        return cls(arrays, scale, 64 + fan_len * (8 + 3 * fan_count),
                   np.zeros(n), np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64),
                   tri_rank=t_rank[:-1], vertex_rank=v_rank[:-1],
                   keep_nodes=max(_KEEP_NODES, _KEEP_PER_TRIANGLE * len(corners)))


@dataclass
class SearchResult:
    """The search's answer: waypoints (None when the goal was not reached) and counters."""

    path: list | None
    stats: dict = field(default_factory=dict)


# -- the driver --------------------------------------------------------------------------------
def _new_pools(nodes: int, roots: int) -> tuple:
    # Ids are 32-bit: fewer cache lines per node (the pools hold far fewer than 2^31). A
    # root holds x, y, g and g plus its landmark bound.
    return (np.empty(nodes), np.empty((nodes, 5), dtype=np.int32), np.empty((nodes, 4)),
            np.empty(nodes, dtype=np.int32), np.empty((roots, 4)),
            np.empty((roots, 2), dtype=np.int32), np.empty(nodes))


def _new_state(sm: SearchMesh, nodes: int, roots: int) -> tuple:
    sm.queries += 1
    cnt = np.zeros(9, dtype=np.int64)
    cnt[_QID], cnt[_NEXT] = sm.queries, -1
    kept = sm.pools
    if kept is not None and len(kept[0]) >= nodes and len(kept[4]) >= roots:
        pools = kept
    else:
        pools = _new_pools(nodes, roots)
    return (*pools[:6], sm.best, sm.stamp, sm.ties, cnt, pools[6])


def _keep_pools(sm: SearchMesh, st: tuple) -> None:
    # Pools up to a size linear in the mesh stay held between queries; larger ones are let go.
    sm.pools = (*st[:6], st[10]) if len(st[0]) <= sm.keep_nodes else None


def _grown(st: tuple, margin: int) -> tuple:
    """Double the node pools, the root pools or both: those the kernel found short."""
    cnt = st[9]
    nodes = cnt[_NODES] + margin > len(st[0])
    roots = cnt[_ROOTS] + margin > len(st[4])

    def bigger(a: np.ndarray, short: bool) -> np.ndarray:
        if not short:
            return a
        out = np.empty((2 * len(a),) + a.shape[1:], dtype=a.dtype)
        out[:len(a)] = a
        return out

    return (bigger(st[0], nodes), bigger(st[1], nodes), bigger(st[2], nodes),
            bigger(st[3], nodes), bigger(st[4], roots), bigger(st[5], roots), *st[6:10],
            bigger(st[10], nodes))


def goal_bounds(sm: SearchMesh, goal: tuple, goal_tris: np.ndarray) -> np.ndarray:
    """Return ``U`` then ``Lo`` per landmark: bounds on the goal's landmark distances.

    The goal's triangles are free and convex, so ``d(L, goal) <= d(L, v) + |v goal|`` and
    ``d(L, goal) >= d(L, v) - |v goal|`` for each of their vertices ``v`` with a known
    ``d(L, v)``; ``U`` is the least of the first, ``Lo`` the largest of the second (``inf``
    and ``-inf`` when no vertex is known).
    """
    table = sm.mesh[10]
    if table.shape[1] == 0:
        return np.empty(0)
    verts = np.unique(sm.mesh[1][np.asarray(goal_tris, dtype=np.int64)])
    d = table[verts]  # (vertices, landmarks)
    near = np.hypot(sm.mesh[0][verts, 0] - goal[0], sm.mesh[0][verts, 1] - goal[1])[:, None]
    known = np.isfinite(d)
    upper = np.where(known, d + near, np.inf).min(axis=0)
    lower = np.where(known, d - near, -np.inf).max(axis=0)
    return np.concatenate((upper, lower))


def _path_of(st: tuple, root: int, goal: tuple) -> list:
    roots_f, roots_i = st[4], st[5]
    chain = []
    while root >= 0:
        chain.append((float(roots_f[root, 0]), float(roots_f[root, 1])))
        root = int(roots_i[root, 1])
    chain.reverse()
    chain.append(goal)
    return chain


def polyanya(sm: SearchMesh, start: tuple, goal: tuple, start_tris: list, goal_tris: list,
             start_vertex: int, legs_free: Callable[[np.ndarray, np.ndarray], np.ndarray],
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
    legs_free : callable
        ``legs_free(a, b)``: the exact test, for the segments ``a[i]``–``b[i]`` (arrays of
        shape (K, 2)), that each enters no obstacle (bool array of shape (K,)).
    deadline_check : callable
        Called every few thousand pops; raises to stop the search.

    Returns
    -------
    SearchResult
        ``path`` is None when no path exists in the mesh.
    """
    # The kernel's own numbering (see SearchMesh.from_mesh).
    start_tris = sm.tri_rank[np.asarray(start_tris, dtype=np.int64)]
    goal_tris = sm.tri_rank[np.asarray(goal_tris, dtype=np.int64)]
    start_vertex = int(sm.vertex_rank[start_vertex]) if start_vertex >= 0 else -1
    room = 1024 + len(start_tris) * sm.margin + sm.margin  # the start is a fan of its own
    st = _new_state(sm, room, room)
    cnt = st[9]
    tol = 1e-12 * max(sm.scale, abs(goal[0]), abs(goal[1]), abs(start[0]), abs(start[1]),
                      1e-300)
    q = np.concatenate(([goal[0], goal[1], tol, -1.0], goal_bounds(sm, goal, goal_tris)))
    g_tris = np.asarray(goal_tris, dtype=np.int64)
    roots_f, roots_i = st[4], st[5]
    roots_f[0] = (start[0], start[1], 0.0, -np.inf)  # the start: Euclidean bounds only
    roots_i[0] = (start_vertex, -1)
    cnt[_ROOTS] = 1
    if start_vertex >= 0:
        sm.best[start_vertex], sm.stamp[start_vertex] = 0.0, cnt[_QID]
        sm.ties[start_vertex] = 0
    _expand_from_point(0, np.asarray(start_tris, dtype=np.int64), start_vertex, sm.mesh, st,
                       q, g_tris)
    _queue(st, 0)
    checked: dict[int, bool] = {0: True}
    rejected = 0
    while True:
        try:
            deadline_check()
        except PlanningError as exc:  # carry the counters so far
            raise exc.with_stats(_stats(st, rejected)) from None
        status = _run(sm.mesh, st, q, g_tris, _POPS_PER_CALL, sm.margin)
        if status == _FULL:
            st = _grown(st, sm.margin)
            continue
        if status == _PAUSED:
            continue
        if status == _EXHAUSTED:
            _keep_pools(sm, st)
            return SearchResult(None, _stats(st, rejected))
        root = int(st[9][_FOUND_ROOT])
        if _legs_free(st, root, goal, legs_free, checked):
            _keep_pools(sm, st)
            return SearchResult(_path_of(st, root, goal), _stats(st, rejected))
        rejected += 1


def _legs_free(st: tuple, root: int, goal: tuple, legs_free: Callable, checked: dict) -> bool:
    """Whether every leg through ``root`` to the goal passes the exact check (memoised).

    The legs not checked before go to ``legs_free`` in one batch: a cross-map path has
    hundreds of legs, and one call per leg cost more than the search at 10,000 obstacles.
    """
    roots_f, roots_i = st[4], st[5]
    pending = []
    node = root
    while node not in checked:
        pending.append(node)
        node = int(roots_i[node, 1])
    ends = np.array([root, *pending], dtype=np.int64)
    froms = np.array([root, *(int(roots_i[r, 1]) for r in pending)], dtype=np.int64)
    a = roots_f[froms, :2]
    b = roots_f[ends, :2].copy()
    b[0] = goal
    free = np.asarray(legs_free(a, b), dtype=bool)
    ok = checked[node]
    for r, leg_ok in zip(reversed(pending), free[:0:-1], strict=True):
        ok = ok and bool(leg_ok)
        checked[r] = ok
    return ok and bool(free[0])


def _stats(st: tuple, rejected: int) -> dict:
    cnt = st[9]
    return {"expanded": int(cnt[_POPPED]), "generated": int(cnt[_GENERATED]),
            "roots": int(cnt[_ROOTS]), "pruned": int(cnt[_PRUNED]), "rejected_goals": rejected,
            "jit": JIT}
