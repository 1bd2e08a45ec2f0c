"""The kernel's pieces on their own."""

from __future__ import annotations

import numpy as np

from igpath.navmesh import kernel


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
