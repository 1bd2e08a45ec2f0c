"""The kernel's pieces on their own: the heap pops in (f, node id) order, flags."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from igpath.navmesh import kernel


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
        kernel._heap_push(heap, heap_f, cnt, node, f)
        pending.append((f, node))
        if node < len(pops_between) and pops_between[node]:
            pending.sort()
            expected.append(pending.pop(0)[1])
            out.append(int(kernel._heap_pop(heap, heap_f, cnt)))
    while cnt[1]:
        out.append(int(kernel._heap_pop(heap, heap_f, cnt)))
    expected.extend(node for _, node in sorted(pending))
    assert out == expected


def test_queue_puts_every_new_node_on_the_heap():
    nodes = 5
    st_ = (np.array([3.0, 1.0, 2.0, 0.5, 4.0]), None, None, np.empty(nodes, np.int64), None,
           None, None, None, None, np.array([nodes, 0, 0, 0, 0, 0, 0, 0], np.int64),
           np.empty(nodes))
    kernel._queue(st_, 1)  # nodes 1..4 are new
    cnt = st_[9]
    assert cnt[1] == 4
    popped = [int(kernel._heap_pop(st_[3], st_[10], cnt)) for _ in range(4)]
    assert popped == [3, 1, 2, 4]


def test_compiled_kernel_counts_no_references_where_numba_can():
    """The kernel allocates nothing, so numba builds it without reference counting."""
    if not kernel.JIT:
        pytest.skip("numba is not installed (or IGPATH_NO_NUMBA): no compiled kernel")
    from numba.core.cpu import CPUTargetOptions

    assert kernel._FLAGS.get("_nrt", True) is (not hasattr(CPUTargetOptions, "_nrt"))
    assert kernel._FLAGS["cache"] is True
