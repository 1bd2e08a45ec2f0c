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
def _first_ids(pairs: np.ndarray, table: np.ndarray, ids: np.ndarray, first: np.ndarray) -> int:
    mask = len(table) - 1
    count = 0
    for i in range(len(pairs)):
        a, b = pairs[i, 0], pairs[i, 1]
        # 32 bits of each (high folded onto low) times an odd constant: below 2^63, so no
        # overflow compiled or not; the products' high bits folded down again.
        ha = ((a ^ (a >> 32)) & 0xFFFFFFFF) * 0x7FEB352D
        hb = ((b ^ (b >> 32)) & 0xFFFFFFFF) * 0x1B873593
        h = (ha ^ hb ^ (ha >> 31) ^ (hb >> 29)) & mask
        while table[h] >= 0:
            j = first[table[h]]
            if pairs[j, 0] == a and pairs[j, 1] == b:
                break
            h = (h + 1) & mask
        if table[h] < 0:
            table[h] = count
            first[count] = i
            count += 1
        ids[i] = table[h]
    return count


def first_ids(pairs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return a number per distinct pair (row of ``pairs``), in order of first occurrence.

    Parameters
    ----------
    pairs : numpy.ndarray
        Integers, shape (N, 2).

    Returns
    -------
    ids : numpy.ndarray
        Each row's number, shape (N,).
    first : numpy.ndarray
        The index of each distinct row's first occurrence, ascending, shape (K,).
    """
    pairs = np.ascontiguousarray(pairs, dtype=np.int64).reshape(-1, 2)
    size = 1 << max(4, (2 * len(pairs)).bit_length())  # at most half full: short probes
    table = np.full(size, -1, dtype=np.int64)
    ids = np.empty(len(pairs), dtype=np.int64)
    first = np.empty(len(pairs), dtype=np.int64)
    count = _first_ids(pairs, table, ids, first)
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
    index, first = first_ids(bits)
    return xy[first], index
