"""The Z-order curve: a permutation, the same as interleaving the cells' bits by hand."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from igpath.navmesh.order import morton_order


def _interleaved(cx: int, cy: int) -> int:
    """The Morton key by the definition: bit i of x at 2i, bit i of y at 2i + 1."""
    return sum(((cx >> i) & 1) << (2 * i) | ((cy >> i) & 1) << (2 * i + 1) for i in range(16))


def test_the_four_quadrants_come_in_z_order():
    pts = np.array([[1.0, 1.0], [0.0, 1.0], [1.0, 0.0], [0.0, 0.0]])
    assert morton_order(pts).tolist() == [3, 2, 1, 0]  # (0,0), (1,0), (0,1), (1,1)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 65535), st.integers(0, 65535)), min_size=2,
                max_size=40, unique=True))
def test_order_sorts_by_the_interleaved_bits(cells):
    # Cells spanning the whole grid: the points' own bounding box maps onto 0..65535.
    pts = np.array(cells + [(0, 0), (65535, 65535)], dtype=np.float64)
    order = morton_order(pts)
    assert sorted(order.tolist()) == list(range(len(pts)))
    keys = [_interleaved(int(x), int(y)) for x, y in pts[order]]
    assert keys == sorted(keys)


def test_degenerate_inputs():
    assert morton_order(np.empty((0, 2))).tolist() == []
    line = np.column_stack([np.full(5, 3.0), [4.0, 0.0, 2.0, 1.0, 3.0]])  # one x only
    assert morton_order(line).tolist() == [1, 3, 2, 4, 0]
    same = np.ones((3, 2))
    assert sorted(morton_order(same).tolist()) == [0, 1, 2]
