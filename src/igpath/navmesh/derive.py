"""What the search needs per triangle and per vertex, derived from the CDT by compiled loops.

Each kernel is one pass (or a few) over the triangles or the vertices. As NumPy array
expressions the same derivations took ~40 whole-array steps: at 200 buildings (4,400
triangles) ~5.5 ms of an 11 ms prepare, more than the triangulation itself (3.7 ms), where
``igpath bench navmesh`` compares the prepare with visgraph's. The kernels allocate nothing
(see :mod:`.jit`): the callers pass their output arrays. Without numba they run as plain
Python with the same results (slowly at scale; numba is a dependency of the search anyway).
"""

from __future__ import annotations

import math

import numpy as np

from .jit import inlined as _inlined
from .jit import kernel as _kernel

__all__ = ["derive_mesh", "components", "seed_cells", "cell_index", "cell_size", "renumbered"]


# The kernels read a triangle's vertices into local names first: the output arrays have the
# triangles' dtype, so after each store a compiled loop must assume ``tri`` changed and read
# it again (2x slower, measured).


@_inlined
def _across(tri: np.ndarray, free: np.ndarray, n: int, v: int) -> tuple[int, int]:
    # The free triangle n across an edge that ends at v, and that edge's index in n (which
    # runs it the other way: its edge j ends at tri[n, j + 1] == v); -1, -1 for none.
    if n < 0 or not free[n]:
        return -1, -1
    return n, (0 if tri[n, 1] == v else (1 if tri[n, 2] == v else 2))


@_inlined
def _fan_and_wedge(v: int, nxt: int, prev: int, out: int, into: int, t: int, fans: np.ndarray,
                   wedge: np.ndarray) -> None:
    # At vertex v of free triangle t: the edge out of v (to nxt) has the free neighbour out,
    # the edge into v (from prev) the free neighbour into. Fans: free triangles minus the
    # free edges between them, each inner edge once at both ends. Free space lies left of
    # both edges: a boundary edge out ends at v's clockwise boundary neighbour, one into v
    # starts at the counter-clockwise one (written once at a vertex with one fan; a
    # pinch's are cleared by the caller).
    fans[v] += 1
    if out > t:
        fans[v] -= 1
        fans[nxt] -= 1
    if out < 0:
        wedge[v, 0] = nxt
    if into < 0:
        wedge[v, 1] = prev


@_kernel
def _per_triangle(tri: np.ndarray, nb: np.ndarray, free: np.ndarray, adjacent: np.ndarray,
                  adjacent_edge: np.ndarray, start: np.ndarray, fans: np.ndarray,
                  wedge: np.ndarray, label: np.ndarray) -> None:
    # One pass (the triangles' arrays are read once): free adjacency, the incidence counts,
    # the fan counts, the boundary wedges and the components' joins.
    for t in range(len(tri)):
        a, b, c = tri[t, 0], tri[t, 1], tri[t, 2]
        start[a + 1] += 1
        start[b + 1] += 1
        start[c + 1] += 1
        n0, e0, n1, e1, n2, e2 = -1, -1, -1, -1, -1, -1
        if free[t]:  # edge 0 runs a -> b, 1 b -> c, 2 c -> a
            n0, e0 = _across(tri, free, nb[t, 0], a)
            n1, e1 = _across(tri, free, nb[t, 1], b)
            n2, e2 = _across(tri, free, nb[t, 2], c)
        adjacent[t, 0], adjacent[t, 1], adjacent[t, 2] = n0, n1, n2
        adjacent_edge[t, 0], adjacent_edge[t, 1], adjacent_edge[t, 2] = e0, e1, e2
        if not free[t]:
            continue
        _fan_and_wedge(a, b, c, n0, n2, t, fans, wedge)
        _fan_and_wedge(b, c, a, n1, n0, t, fans, wedge)
        _fan_and_wedge(c, a, b, n2, n1, t, fans, wedge)
        _join(label, a, b)
        _join(label, b, c)


@_inlined
def _place(v: int, slot: int, start: np.ndarray, order: np.ndarray) -> None:
    start[v + 1] -= 1
    order[start[v + 1]] = slot


@_kernel
def _incidence(tri: np.ndarray, start: np.ndarray, order: np.ndarray) -> None:
    # start[v + 1] holds v's count: prefix sums, then each vertex's slots in order (placed
    # from the last slot back, each at its vertex's end).
    n_vertices = len(start) - 1
    for v in range(n_vertices):
        start[v + 1] += start[v]
    for t in range(len(tri) - 1, -1, -1):
        a, b, c = tri[t, 0], tri[t, 1], tri[t, 2]
        _place(c, 3 * t + 2, start, order)
        _place(b, 3 * t + 1, start, order)
        _place(a, 3 * t, start, order)
    for v in range(n_vertices):  # start[v + 1] held v's start: shift back
        start[v] = start[v + 1]
    start[n_vertices] = 3 * len(tri)


#: Where the two boundary edges at a vertex are this close to one line (the sine of the
#: angle between them), the corner test sums the free triangles' angles instead.
_UNCLEAR = 1e-6


@_kernel
def _angle_at(v: int, xy: np.ndarray, tri: np.ndarray, free: np.ndarray, start: np.ndarray,
              order: np.ndarray) -> float:
    total = 0.0
    for i in range(3):  # the corner-0 angles first, then 1, then 2: one fixed order of sum
        for j in range(start[v], start[v + 1]):
            t = order[j] // 3
            if order[j] % 3 != i or not free[t]:
                continue
            a, b = tri[t, (i + 1) % 3], tri[t, (i + 2) % 3]
            ax, ay = xy[a, 0] - xy[v, 0], xy[a, 1] - xy[v, 1]
            bx, by = xy[b, 0] - xy[v, 0], xy[b, 1] - xy[v, 1]
            total += math.atan2(abs(ax * by - ay * bx), ax * bx + ay * by)
    return total


@_kernel
def _corners(xy: np.ndarray, tri: np.ndarray, free: np.ndarray, start: np.ndarray,
             order: np.ndarray, fans: np.ndarray, wedge: np.ndarray, straight: float,
             corner: np.ndarray) -> None:
    for v in range(len(corner)):
        w0, w1 = wedge[v, 0], wedge[v, 1]
        if fans[v] == 1 and w0 >= 0 and w1 >= 0:
            # One fan, swept counter-clockwise from the edge to w0 to the edge to w1: the
            # side of the turn decides, unless the edges are nearly in line.
            ax, ay = xy[w0, 0] - xy[v, 0], xy[w0, 1] - xy[v, 1]
            bx, by = xy[w1, 0] - xy[v, 0], xy[w1, 1] - xy[v, 1]
            cross = ax * by - ay * bx
            size = math.sqrt((ax * ax + ay * ay) * (bx * bx + by * by))
            if abs(cross) > _UNCLEAR * size:
                corner[v] = cross < 0  # a sweep of more than a straight angle
                continue
        corner[v] = _angle_at(v, xy, tri, free, start, order) > straight


@_inlined
def _root(label: np.ndarray, x: int) -> int:
    while label[x] != x:
        label[x] = label[label[x]]  # path halving
        x = label[x]
    return x


@_inlined
def _join(label: np.ndarray, u: int, v: int) -> None:
    a, b = _root(label, u), _root(label, v)
    if a < b:  # the smaller root wins: a component is labelled by its least node
        label[b] = a
    elif b < a:
        label[a] = b


@_kernel
def _flatten(label: np.ndarray) -> None:
    for x in range(len(label)):
        label[x] = _root(label, x)


@_kernel
def _union(label: np.ndarray, u: np.ndarray, v: np.ndarray) -> None:
    for i in range(len(u)):
        _join(label, u[i], v[i])
    _flatten(label)


@_kernel
def _derive(xy: np.ndarray, tri: np.ndarray, nb: np.ndarray, free: np.ndarray,
            adjacent: np.ndarray, adjacent_edge: np.ndarray, start: np.ndarray,
            order: np.ndarray, straight: float, corner: np.ndarray, fans: np.ndarray,
            wedge: np.ndarray, label: np.ndarray, component: np.ndarray) -> None:
    _per_triangle(tri, nb, free, adjacent, adjacent_edge, start, fans, wedge, label)
    _incidence(tri, start, order)
    _corners(xy, tri, free, start, order, fans, wedge, straight, corner)
    _flatten(label)
    for t in range(len(tri)):
        component[t] = label[tri[t, 0]] if free[t] else -1


def derive_mesh(xy: np.ndarray, tri: np.ndarray, nb: np.ndarray, free: np.ndarray,
                straight: float) -> dict[str, np.ndarray]:
    """Return the arrays the search needs, derived from a triangulation and its free flags.

    Parameters
    ----------
    xy : numpy.ndarray
        Vertex coordinates, shape (V, 2).
    tri, nb : numpy.ndarray
        Counter-clockwise vertices and neighbours (-1: none) per triangle, shape (T, 3),
        int64.
    free : numpy.ndarray of bool
        Whether each triangle is free, shape (T,).
    straight : float
        The free angle (radians) above which a vertex is a corner: just below pi (a vertex
        whose two boundary edges are clearly not in line is judged by the side its free
        space turns to; the angles are summed only for the others).

    Returns
    -------
    dict of numpy.ndarray
        - ``adjacent``, ``adjacent_edge`` (T, 3): the free neighbour across each edge of a
          free triangle and the edge's index there (-1 where either side is not free or
          there is none);
        - ``start`` (V + 1), ``order`` (3 T): the vertex -> triangle incidence as CSR over
          the corner slots ``3 t + k`` (ascending within a vertex);
        - ``corner`` (V): whether the free-space angle at a vertex (the sum over its free
          triangles) is above ``straight``;
        - ``fans`` (V): how many fans of free triangles meet at a vertex (free triangles
          minus the free edges between them: 2 or more at a pinch; 0 without free space
          or all around);
        - ``wedge`` (V, 2): the boundary neighbours of free space, clockwise then
          counter-clockwise (-1 where there is no boundary edge; at a pinch, the last one
          found);
        - ``component`` (T): the least vertex of each free triangle's component (triangles
          joined through edges or vertices), -1 for the others.
    """
    n = len(xy)
    out = {"adjacent": np.empty_like(tri), "adjacent_edge": np.empty_like(tri),
           "start": np.zeros(n + 1, dtype=np.int64),
           "order": np.empty(3 * len(tri), dtype=np.int64),
           "corner": np.empty(n, dtype=np.bool_),
           "fans": np.zeros(n, dtype=np.int64), "wedge": np.full((n, 2), -1, dtype=np.int64),
           "component": np.empty(len(tri), dtype=np.int64)}
    _derive(xy, tri, nb, free, out["adjacent"], out["adjacent_edge"], out["start"],
            out["order"], straight, out["corner"], out["fans"], out["wedge"],
            np.arange(n, dtype=np.int64), out["component"])
    return out


def components(n: int, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Return a component label per node of the graph with edges ``u``–``v``.

    Parameters
    ----------
    n : int
        The number of nodes.
    u, v : numpy.ndarray
        The edges' ends, node indices.

    Returns
    -------
    numpy.ndarray
        Shape (n,): each node's label is the least node of its component.
    """
    label = np.arange(n, dtype=np.int64)
    _union(label, np.ascontiguousarray(u, dtype=np.int64),
           np.ascontiguousarray(v, dtype=np.int64))
    return label


@_inlined
def _centroid_in(xy: np.ndarray, tri: np.ndarray, t: int, box: np.ndarray
                 ) -> tuple[bool, float, float]:
    # Whether triangle t's centroid lies in the box (closed), and the centroid.
    a, b, c = tri[t, 0], tri[t, 1], tri[t, 2]
    x = (xy[a, 0] + xy[b, 0] + xy[c, 0]) / 3.0
    y = (xy[a, 1] + xy[b, 1] + xy[c, 1]) / 3.0
    return box[0] <= x <= box[2] and box[1] <= y <= box[3], x, y


@_inlined
def cell_index(x: float, y: float, box: np.ndarray, cell: np.ndarray, side: int) -> int:
    """Return the row-major index of the grid cell (clipped to the grid) holding (x, y)."""
    cx = min(max(int(math.floor((x - box[0]) / cell[0])), 0), side - 1)
    cy = min(max(int(math.floor((y - box[1]) / cell[1])), 0), side - 1)
    return cy * side + cx


def cell_size(box: tuple[float, float, float, float], side: int) -> np.ndarray:
    """Return the width and height of a cell of a ``side`` × ``side`` grid over ``box``."""
    xmin, ymin, xmax, ymax = box
    return np.array([(xmax - xmin) / side, (ymax - ymin) / side])


@_kernel
def _count_in_box(xy: np.ndarray, tri: np.ndarray, box: np.ndarray) -> int:
    count = 0
    for t in range(len(tri)):
        count += _centroid_in(xy, tri, t, box)[0]
    return count


@_kernel
def _seed_cells(xy: np.ndarray, tri: np.ndarray, box: np.ndarray, cell: np.ndarray,
                side: int, seeds: np.ndarray) -> None:
    for t in range(len(tri)):
        inside, x, y = _centroid_in(xy, tri, t, box)
        if inside:
            seeds[cell_index(x, y, box, cell, side)] = t
    after = -1  # an empty cell borrows the next filled cell's seed (the last one's at the end)
    for i in range(len(seeds) - 1, -1, -1):
        if seeds[i] >= 0:
            after = seeds[i]
            break
    for i in range(len(seeds) - 1, -1, -1):
        if seeds[i] >= 0:
            after = seeds[i]
        else:
            seeds[i] = after


def seed_cells(xy: np.ndarray, tri: np.ndarray, box: tuple[float, float, float, float]
               ) -> tuple[int, np.ndarray]:
    """Return a square grid over ``box`` with one triangle per cell.

    The grid has about two triangles a cell, counting those whose centroid lies in the box.
    A cell's triangle is the last one whose centroid falls in it; an empty cell takes the
    next filled cell's (in row-major order; the last filled one's at the end).

    Returns
    -------
    side : int
        The cells along each side.
    seeds : numpy.ndarray
        Shape (side * side,), triangle indices (-1 only when no centroid lies in the box).
    """
    bounds = np.array(box, dtype=np.float64)
    side = max(1, int(math.sqrt(max(_count_in_box(xy, tri, bounds), 1) / 2)))
    seeds = np.full(side * side, -1, dtype=np.int64)
    _seed_cells(xy, tri, bounds, cell_size(box, side), side, seeds)
    return side, seeds


@_kernel
def _first_corners(tri: np.ndarray, ids: np.ndarray, v_rank: np.ndarray,
                   first: np.ndarray) -> None:
    for i in range(len(ids)):
        t = ids[i]
        first[i] = min(v_rank[tri[t, 0]], v_rank[tri[t, 1]], v_rank[tri[t, 2]])


@_kernel
def _gather(t_perm: np.ndarray, v_perm: np.ndarray, v_rank: np.ndarray, t_rank: np.ndarray,
            xy: np.ndarray, tri: np.ndarray, adjacent: np.ndarray, adjacent_edge: np.ndarray,
            corner: np.ndarray, wedge: np.ndarray, out_xy: np.ndarray, out_tri: np.ndarray,
            out_adjacent: np.ndarray, out_edge: np.ndarray, out_corner: np.ndarray,
            out_wedge: np.ndarray) -> None:
    for i in range(len(t_perm)):
        t_rank[t_perm[i]] = i
    for i in range(len(t_perm)):
        t = t_perm[i]
        for k in range(3):
            out_tri[i, k] = v_rank[tri[t, k]]
            out_adjacent[i, k] = t_rank[adjacent[t, k]]  # t_rank[-1] is -1: "none" stays
            out_edge[i, k] = adjacent_edge[t, k]
    for i in range(len(v_perm)):
        v = v_perm[i]
        out_xy[i, 0], out_xy[i, 1] = xy[v, 0], xy[v, 1]
        out_corner[i] = corner[v]
        out_wedge[i, 0], out_wedge[i, 1] = v_rank[wedge[v, 0]], v_rank[wedge[v, 1]]


def renumbered(xy: np.ndarray, tri: np.ndarray, free: np.ndarray, adjacent: np.ndarray,
               adjacent_edge: np.ndarray, corner: np.ndarray, wedge: np.ndarray,
               v_perm: np.ndarray | None) -> tuple:
    """Return the free triangles and all vertices renumbered (see ``SearchMesh.from_mesh``).

    Parameters
    ----------
    xy, tri, free, adjacent, adjacent_edge, corner, wedge : numpy.ndarray
        The mesh's arrays (see :class:`~igpath.navmesh.mesh.NavMesh`).
    v_perm : numpy.ndarray or None
        The vertices in their new order; then a free triangle goes where its first vertex
        in that order is (ties in NumPy's sort order). None keeps both orders.

    Returns
    -------
    tuple
        ``(v_rank, t_rank, xy, tri, adjacent, adjacent_edge, corner, wedge)``: the old ->
        new vertex and triangle ids, each with one -1 appended (mapping "none" gives -1;
        triangles the search never enters are -1), then the arrays in the new numbering
        (the triangle arrays 32-bit, the free triangles only).
    """
    n = len(xy)
    free_ids = np.flatnonzero(free)
    # Old -> new ids, with a -1 after the last: mapping the mesh's -1 ("none") gives -1.
    v_rank = np.full(n + 1, -1, dtype=np.int32)
    if v_perm is None:
        v_perm, t_perm = np.arange(n), free_ids
        v_rank[v_perm] = np.arange(n, dtype=np.int32)
    else:
        v_rank[v_perm] = np.arange(n, dtype=np.int32)
        first = np.empty(len(free_ids), dtype=np.int32)
        _first_corners(tri, free_ids, v_rank, first)
        t_perm = free_ids[np.argsort(first)]
    t_rank = np.full(len(tri) + 1, -1, dtype=np.int32)
    m = len(t_perm)
    out = (np.empty((n, 2)), np.empty((m, 3), dtype=np.int32), np.empty((m, 3), dtype=np.int32),
           np.empty((m, 3), dtype=np.int32), np.empty(n, dtype=np.bool_),
           np.empty((n, 2), dtype=np.int64))
    _gather(t_perm, v_perm, v_rank, t_rank, xy, tri, adjacent, adjacent_edge, corner, wedge,
            *out)
    return (v_rank, t_rank, *out)
