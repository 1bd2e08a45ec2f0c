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

from .jit import inlined as _inlined
from .jit import kernel as _kernel

__all__ = ["morton_order"]

#: Bits per axis of the curve's grid (2^16 cells a side: far finer than a triangle at any
#: size the search handles, and the interleaved key still fits 32 bits).
_BITS = 16


@_inlined
def _spread(v: int) -> int:
    """Insert a zero bit after each of the low 16 bits of ``v``."""
    v = (v | (v << 8)) & 0x00FF00FF
    v = (v | (v << 4)) & 0x0F0F0F0F
    v = (v | (v << 2)) & 0x33333333
    return (v | (v << 1)) & 0x55555555


@_kernel
def _keys(points: np.ndarray, lo: np.ndarray, factor: np.ndarray, top: int,
          keys: np.ndarray) -> None:
    for i in range(len(points)):
        # The cell along each axis, clipped to the grid and truncated as an unsigned cast.
        cx = int(min(max((points[i, 0] - lo[0]) * factor[0], 0.0), float(top)))
        cy = int(min(max((points[i, 1] - lo[1]) * factor[1], 0.0), float(top)))
        keys[i] = _spread(cx) | (_spread(cy) << 1)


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
    points = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 2)
    if len(points) == 0:
        return np.empty(0, dtype=np.intp)
    lo = points.min(axis=0)
    span = points.max(axis=0) - lo
    span[span <= 0] = 1.0
    top = (1 << _BITS) - 1
    # 32-bit keys and NumPy's default (introsort) argsort: ~4x faster than 64-bit keys and a
    # stable sort at 1.3 M triangles, which matters at 100,000 obstacles (prepare bar 20 s).
    keys = np.empty(len(points), dtype=np.uint32)
    _keys(points, lo, top / span, top, keys)
    return np.argsort(keys)
