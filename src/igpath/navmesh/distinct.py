"""Distinct pairs of integers, numbered in order of first occurrence, without a sort.

The CDT's input needs each point once (rings that touch share points) and each constraint
edge once. Sorting to find repeats (``np.lexsort``, ``np.unique``) cost ~0.5 ms at 200
buildings, a tenth of the whole mesh; an open-addressing hash table over the pairs, in one
compiled loop, is ~20x cheaper. The numbering does not depend on the hash: ids follow the
order of first occurrence, so numba's wrapping integers and plain Python's unbounded ones
give the same answer.
"""

from __future__ import annotations

import numpy as np

from .jit import kernel as _kernel

__all__ = ["first_ids", "distinct_points"]


@_kernel
def _first_ids(a: np.ndarray, b: np.ndarray, table: np.ndarray, ids: np.ndarray,
               first: np.ndarray) -> int:
    mask = len(table) - 1
    count = 0
    for i in range(len(a)):
        # 32 bits of each (high folded onto low) times an odd constant: below 2^63, so no
        # overflow compiled or not; the products' high bits folded down again.
        ha = ((a[i] ^ (a[i] >> 32)) & 0xFFFFFFFF) * 0x7FEB352D
        hb = ((b[i] ^ (b[i] >> 32)) & 0xFFFFFFFF) * 0x1B873593
        h = (ha ^ hb ^ (ha >> 31) ^ (hb >> 29)) & mask
        while table[h] >= 0:
            j = first[table[h]]
            if a[j] == a[i] and b[j] == b[i]:
                break
            h = (h + 1) & mask
        if table[h] < 0:
            table[h] = count
            first[count] = i
            count += 1
        ids[i] = table[h]
    return count


def first_ids(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return a number per distinct pair ``(a[i], b[i])``, in order of first occurrence.

    Parameters
    ----------
    a, b : numpy.ndarray
        int64, shape (N,).

    Returns
    -------
    ids : numpy.ndarray
        Each pair's number, shape (N,).
    first : numpy.ndarray
        The index of each distinct pair's first occurrence, ascending, shape (K,).
    """
    a = np.ascontiguousarray(a, dtype=np.int64)
    b = np.ascontiguousarray(b, dtype=np.int64)
    size = 1 << max(4, (2 * len(a)).bit_length())  # at most half full: short probes
    table = np.full(size, -1, dtype=np.int64)
    ids = np.empty(len(a), dtype=np.int64)
    first = np.empty(len(a), dtype=np.int64)
    count = _first_ids(a, b, table, ids, first)
    return ids, first[:count]


def distinct_points(xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return the distinct points of ``xy`` (exact equality) in order of first occurrence.

    Parameters
    ----------
    xy : numpy.ndarray
        Shape (N, 2), no NaN.

    Returns
    -------
    points : numpy.ndarray
        Shape (K, 2).
    index : numpy.ndarray
        Each input point's index in ``points``, shape (N,).
    """
    # Equal floats have equal bits once -0.0 is 0.0 (adding 0.0 makes it so).
    bits = np.ascontiguousarray(np.asarray(xy, dtype=np.float64) + 0.0).view(np.int64)
    index, first = first_ids(bits[:, 0], bits[:, 1])
    return xy[first], index
