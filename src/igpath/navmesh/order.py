"""A space-filling-curve order of the mesh, so that what lies near in the plane lies near in memory.

The search walks from a triangle to its neighbours and reads their vertices. In the order
the triangulation returns them, neighbours can lie megabytes apart: at 100,000 obstacles
(1.3 M free triangles) nearly every step is a cache miss. Numbering triangles (by their
centroids) and vertices along a Z-order (Morton) curve keeps most of a search's neighbours
within a few cache lines. Renumbering changes no decision of the search (its ties are broken
by node ids, not by triangle or vertex ids), so the paths stay bit for bit the same.
"""

from __future__ import annotations

import numpy as np

__all__ = ["morton_order"]

#: Bits per axis of the curve's grid (2^16 cells a side: far finer than a triangle at any
#: size the search handles, and the interleaved key still fits 32 bits).
_BITS = 16


def _spread(v: np.ndarray) -> np.ndarray:
    """Insert a zero bit after each of the low 16 bits of ``v`` (uint32)."""
    v = (v | (v << 8)) & 0x00FF00FF
    v = (v | (v << 4)) & 0x0F0F0F0F
    v = (v | (v << 2)) & 0x33333333
    return (v | (v << 1)) & 0x55555555


def morton_order(points: np.ndarray) -> np.ndarray:
    """Return the indices that sort ``points`` along a Z-order curve over their bounding box.

    Parameters
    ----------
    points : numpy.ndarray
        Shape (N, 2), finite.

    Returns
    -------
    numpy.ndarray
        A permutation of ``range(N)`` (the same for the same points: NumPy's default sort
        is deterministic).
    """
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if len(points) == 0:
        return np.empty(0, dtype=np.intp)
    lo = points.min(axis=0)
    span = points.max(axis=0) - lo
    span[span <= 0] = 1.0
    top = (1 << _BITS) - 1
    # 32-bit keys and NumPy's default (introsort) argsort: ~4x faster than 64-bit keys and a
    # stable sort at 1.3 M triangles, which matters at 100,000 obstacles (prepare bar 20 s).
    cells = np.clip((points - lo) * (top / span), 0, top).astype(np.uint32)
    return np.argsort(_spread(cells[:, 0]) | (_spread(cells[:, 1]) << 1))
