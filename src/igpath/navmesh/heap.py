"""The search's open list: an array binary heap of node ids ordered by (f, node id).

The ids live in ``heap`` and their f-values beside them in ``heap_f`` (sifting reads no node
pool); ``cnt[1]`` is the heap's size. Ties in f pop the older node first, so the order is
deterministic and the same compiled or not.
"""

from __future__ import annotations

import numpy as np

from .jit import kernel as _kernel

__all__ = ["heap_push", "heap_pop"]


@_kernel
def _less(fa: float, a: int, fb: float, b: int) -> bool:
    return fa < fb or (fa == fb and a < b)


@_kernel
def heap_push(heap: np.ndarray, heap_f: np.ndarray, cnt: np.ndarray, node: int,
              f: float) -> None:
    """Add ``node`` with value ``f``."""
    i = cnt[1]
    cnt[1] = i + 1
    while i > 0:
        parent = (i - 1) // 2
        if _less(f, node, heap_f[parent], heap[parent]):
            heap[i], heap_f[i] = heap[parent], heap_f[parent]
            i = parent
        else:
            break
    heap[i], heap_f[i] = node, f


@_kernel
def heap_pop(heap: np.ndarray, heap_f: np.ndarray, cnt: np.ndarray) -> int:
    """Remove and return the node with the lowest (f, id); the heap must not be empty."""
    top = heap[0]
    size = cnt[1] - 1
    cnt[1] = size
    if size > 0:
        node, f = heap[size], heap_f[size]
        i = 0
        while True:
            child = 2 * i + 1
            if child >= size:
                break
            if child + 1 < size and _less(heap_f[child + 1], heap[child + 1], heap_f[child],
                                          heap[child]):
                child += 1
            if _less(heap_f[child], heap[child], f, node):
                heap[i], heap_f[i] = heap[child], heap_f[child]
                i = child
            else:
                break
        heap[i], heap_f[i] = node, f
    return top
