"""Which triangles of the CDT are free space: the parity of the rings around each one.

A triangle is free when it lies inside an odd number of rings (the box's, an obstacle's
hole's, ...); crossing a constraint edge changes that number by one. ``pythoncdt`` counts
the crossings itself (``calculate_triangle_depths``), but hands them back as a Python list:
at 100,000 obstacles (2.6 M triangles) that call took 1.75 s, more than a third of the
triangulation. A breadth-first walk over the triangles' neighbours, flipping the parity at
every constraint edge, gives the same flags compiled (measured under load: 35 vs 86 ms at
10,000 buildings, 64 vs 597 ms at 30,000, 0.39 vs 2.6 s at 100,000).

The walk checks itself: every constraint edge must be an edge of the triangulation (the CDT
splits one where a vertex lies on it), and every triangle must be reached with one parity
from all its neighbours. When either fails, or numba is not there (the walk in plain Python
would be slower than the list), the caller uses the CDT's own depths: the flags are the same
either way.
"""

from __future__ import annotations

import numpy as np

from .jit import JIT
from .jit import inlined as _inlined
from .jit import kernel as _kernel

__all__ = ["free_by_parity"]


@_kernel
def _mark_fixed(tri: np.ndarray, nb: np.ndarray, edges: np.ndarray, ptr: np.ndarray,
                other: np.ndarray, fixed: np.ndarray) -> int:
    """Flag the triangle edges that are constraints; count the flagged sides with a neighbour.

    Each constraint edge inside the super-triangle has two such sides. ``ptr`` (zeros, one
    more than the vertices) and ``other`` (twice the edges) receive each vertex's constraint
    neighbours (a ring vertex has about two).
    """
    n_vertices = len(ptr) - 1
    for i in range(len(edges)):
        ptr[edges[i, 0] + 1] += 1
        ptr[edges[i, 1] + 1] += 1
    for v in range(n_vertices):
        ptr[v + 1] += ptr[v]
    for i in range(len(edges)):  # fill each vertex's slots from its end: ptr[v + 1] -> start
        for a, b in ((edges[i, 0], edges[i, 1]), (edges[i, 1], edges[i, 0])):
            ptr[a + 1] -= 1
            other[ptr[a + 1]] = b
    for v in range(n_vertices):  # shift back: ptr[v] is v's start again
        ptr[v] = ptr[v + 1]
    ptr[n_vertices] = len(other)
    found = 0
    for t in range(len(tri)):
        for k in range(3):
            a, b = tri[t, k], tri[t, (k + 1) % 3]
            for j in range(ptr[a], ptr[a + 1]):
                if other[j] == b:
                    fixed[t, k] = True
                    found += nb[t, k] >= 0
                    break
    return found


@_inlined
def touches_outside(tri: np.ndarray, t: int, outside_vertices: int) -> bool:
    """Return whether triangle t has one of the vertices 0 .. outside_vertices - 1."""
    return min(tri[t, 0], tri[t, 1], tri[t, 2]) < outside_vertices


@_kernel
def _walk(tri: np.ndarray, nb: np.ndarray, fixed: np.ndarray, outside_vertices: int,
          parity: np.ndarray, queue: np.ndarray) -> bool:
    """Fill ``parity`` (0/1 per triangle) from the outside ones (touching an outside vertex).

    False if there is no outside triangle, if two routes to a triangle disagree, or if some
    triangle is never reached.
    """
    parity[:] = -1
    tail = 0
    for t in range(len(tri)):
        if touches_outside(tri, t, outside_vertices):
            parity[t] = 0
            queue[tail] = t
            tail += 1
    if tail == 0:
        return False
    head = 0
    while head < tail:
        t = queue[head]
        head += 1
        for k in range(3):
            n = nb[t, k]
            if n < 0:
                continue
            p = parity[t] ^ (1 if fixed[t, k] else 0)
            if parity[n] < 0:
                parity[n] = p
                queue[tail] = n
                tail += 1
            elif parity[n] != p:
                return False
    return tail == len(nb)


def free_by_parity(tri: np.ndarray, nb: np.ndarray, n_vertices: int, edges: np.ndarray,
                   outside_vertices: int) -> np.ndarray | None:
    """Return whether each triangle is free (odd parity), or None where the walk can't tell.

    Parameters
    ----------
    tri, nb : numpy.ndarray
        The triangulation's vertices and neighbours per triangle (-1: none), shape (T, 3).
    n_vertices : int
        How many vertices the triangulation has.
    edges : numpy.ndarray
        The constraint edges in the triangulation's vertex numbering, shape (E, 2), distinct
        (either direction; a repeated edge makes the count check fail: None).
    outside_vertices : int
        Vertices ``0 .. outside_vertices - 1`` lie outside every ring (the CDT's
        super-triangle): the triangles touching them are the walk's parity-0 start.

    Returns
    -------
    numpy.ndarray of bool or None
        None without numba, without triangles, or when a constraint edge is not a
        triangulation edge, or the parities disagree: then ask the CDT for its depths.
    """
    if not JIT or len(tri) == 0:
        return None
    tri = np.ascontiguousarray(tri, dtype=np.int64)
    nb = np.ascontiguousarray(nb, dtype=np.int64)
    # The kernels allocate nothing (see jit.py): their scratch is made here.
    fixed = np.zeros(tri.shape, dtype=np.bool_)
    found = _mark_fixed(tri, nb, np.ascontiguousarray(edges, dtype=np.int64),
                        np.zeros(n_vertices + 1, dtype=np.int64),
                        np.empty(2 * len(edges), dtype=np.int64), fixed)
    # Every constraint edge lies inside the super-triangle: two triangles hold it.
    if found != 2 * len(edges):
        return None
    parity = np.empty(len(tri), dtype=np.int8)
    if not _walk(tri, nb, fixed, outside_vertices, parity, np.empty(len(tri), dtype=np.int64)):
        return None
    return parity == 1
