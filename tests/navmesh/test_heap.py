"""The open list pops by (f, node id), whatever the order of pushes and pops."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from igpath.navmesh.heap import heap_pop, heap_push


@settings(max_examples=60, deadline=None)
@given(st.lists(st.sampled_from([0.0, 1.0, 1.5, 2.0, 1e-300, 7.25, np.inf]), min_size=1,
                max_size=60),
       st.lists(st.booleans(), max_size=60))
def test_heap_pops_by_f_then_node_id(fs, pops_between):
    """Pushes and pops interleaved (ties included) come out as a sorted list would give them."""
    n = len(fs)
    heap, heap_f, cnt = np.empty(n, np.int64), np.empty(n), np.zeros(8, np.int64)
    pending: list[tuple[float, int]] = []
    out, expected = [], []
    for node, f in enumerate(fs):
        heap_push(heap, heap_f, cnt, node, f)
        pending.append((f, node))
        if node < len(pops_between) and pops_between[node]:
            pending.sort()
            expected.append(pending.pop(0)[1])
            out.append(int(heap_pop(heap, heap_f, cnt)))
    assert cnt[1] == len(pending)
    while cnt[1]:
        out.append(int(heap_pop(heap, heap_f, cnt)))
    expected.extend(node for _, node in sorted(pending))
    assert out == expected
