"""The compiled grid-route waypoints against astar's NumPy ones (centres, drop_collinear)."""

import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st

from igpath.kernels.gridpath import grid_path
from igpath.planning.astar import OccupancyGrid, _waypoints

MOVES = [(0, 1), (0, -1), (1, 0), (-1, 0), (1, 1), (1, -1), (-1, 1), (-1, -1)]


def _route(rng, width, rows, length, turn):
    """A random 8-connected route inside the padded grid, as parent links."""
    r, c = int(rng.integers(1, rows + 1)), int(rng.integers(1, width - 1))
    cells = [r * width + c]
    move = MOVES[int(rng.integers(8))]
    for _ in range(length - 1):
        if rng.uniform() < turn:
            move = MOVES[int(rng.integers(8))]
        r = min(max(r + move[0], 1), rows)
        c = min(max(c + move[1], 1), width - 2)
        if r * width + c != cells[-1] and r * width + c not in cells:
            cells.append(r * width + c)
    parent = np.full(width * (rows + 2), -1, dtype=np.int32)
    for a, b in zip(cells[:-1], cells[1:], strict=True):
        parent[b] = a
    return cells, parent


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), length=st.integers(1, 60),
       turn=st.sampled_from([0.0, 0.1, 0.5]),
       frame=st.sampled_from([(0.25, (0.0, 0.0)), (1.0, (-3.5, 7.25)), (250.0, (-12.0, 3e4)),
                              (2.5e-4, (1e-3, -2e-3)), (0.3, (0.1, 0.7))]),
       ends=st.sampled_from(["random", "centres", "on the line"]))
@example(seed=1, length=1, turn=0.0, frame=(1.0, (0.0, 0.0)), ends="centres")
def test_grid_path_is_the_numpy_path_to_the_bit(seed, length, turn, frame, ends):
    res, origin = frame
    rng = np.random.default_rng(seed)
    rows, cols = 12, 15
    width = cols + 2
    cells, parent = _route(rng, width, rows, length, turn)
    grid = OccupancyGrid(np.array(origin), res, np.zeros((rows, cols), dtype=bool))
    r, c = np.divmod(np.array(cells), width)
    centres = grid.centres(r - 1, c - 1)
    if ends == "centres":  # start and goal on their cells' centres: repeated waypoints
        start, goal = centres[0].copy(), centres[-1].copy()
    elif ends == "on the line":  # collinear with the first and last legs
        start = centres[0] - (centres[1] - centres[0] if len(centres) > 1 else 0.5 * res)
        goal = centres[-1] + (centres[-1] - centres[-2] if len(centres) > 1 else 0.5 * res)
    else:
        start = centres[0] + rng.uniform(-0.5, 0.5, 2) * res
        goal = centres[-1] + rng.uniform(-0.5, 0.5, 2) * res
    path, n = grid_path(parent, cells[-1], width, float(origin[0]), float(origin[1]), res,
                        start, goal)
    expected, count = _waypoints(grid, cells, width, start, goal)
    assert n == count == len(cells)
    assert path.shape == expected.shape
    assert np.array_equal(path, expected)  # bit for bit: the same float operations
