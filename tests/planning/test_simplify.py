"""shortcut: drop every waypoint whose neighbours see each other; never longer, never invalid."""

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from igpath.generate import random_obstacles
from igpath.obstacles import ObstacleSet, convex_covers
from igpath.planning.base import Deadline, PlanningTimeout
from igpath.planning.simplify import shortcut


def _obstacles(raw):
    hulls, sources = convex_covers(raw)
    return ObstacleSet.from_convex(hulls, sources)


def _length(path):
    return float(np.hypot(*np.diff(path, axis=0).T).sum())


def test_free_zigzag_becomes_a_line():
    path = np.array([[0, 0], [1, 3], [2, -3], [3, 3], [10, 0]], float)
    out = shortcut(path, _obstacles([]))
    assert out.tolist() == [[0, 0], [10, 0]]


def test_needed_waypoints_stay():
    obs = _obstacles([shapely.box(4, -1, 6, 1)])
    path = np.array([[0, 0], [2, -1], [4, -1], [6, -1], [8, -1], [10, 0]], float)
    out = shortcut(path, obs)
    # (2, -1) goes (S sees the corner), then (6, -1) (sliding along the edge is free);
    # (4, -1) and (8, -1) stay: their neighbours' segments cut the box.
    assert out.tolist() == [[0, 0], [4, -1], [8, -1], [10, 0]]


def test_end_points_and_short_paths_kept():
    obs = _obstacles([])
    for path in (np.array([[0.0, 0.0], [1.0, 1.0]]), np.array([[2.0, 2.0], [2.0, 2.0]])):
        assert np.array_equal(shortcut(path, obs), path)


def test_deadline_is_checked():
    path = np.array([[0, 0], [1, 3], [10, 0]], float)
    with pytest.raises(PlanningTimeout):
        shortcut(path, _obstacles([]), Deadline(-1.0))


@settings(max_examples=60)
@given(st.integers(0, 2**31), st.integers(3, 12))
def test_random_valid_paths(seed, n):
    raw = random_obstacles(30, 12, seed)
    obs = _obstacles(raw)
    rng = np.random.default_rng(seed)
    # A valid random path: waypoints in free space, each leg free (redrawn until it is).
    union = shapely.union_all([shapely.Polygon(o) for o in raw])
    points = [np.array([0.2, 0.2])]
    for _ in range(50 * n):
        if len(points) == n:
            break
        p = rng.uniform(0, 30, 2)
        if not union.contains(shapely.Point(p)) and obs.is_free(points[-1], p):
            points.append(p)
    path = np.array(points)
    out = shortcut(path, obs)
    assert np.array_equal(out[0], path[0]) and np.array_equal(out[-1], path[-1])
    assert _length(out) <= _length(path) * (1 + 1e-12)
    assert all(obs.is_free(a, b) for a, b in zip(out, out[1:], strict=False))
    # nothing more can be dropped, and the kept waypoints are the original's, in order
    for i in range(1, len(out) - 1):
        assert not obs.is_free(out[i - 1], out[i + 1])
    positions = [next(k for k in range(len(path)) if np.array_equal(path[k], p)) for p in out]
    assert positions == sorted(positions)
    assert np.array_equal(shortcut(out, obs), out)  # idempotent


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**31), st.integers(3, 14), st.sampled_from([12, 70]))
def test_compiled_passes_are_the_python_passes(seed, n, count):
    from igpath import kernels

    raw = random_obstacles(60, count, seed)  # 70: the kernels' box index is in use
    obs = _obstacles(raw)
    rng = np.random.default_rng(seed)
    verts = np.concatenate(obs.vertices)
    # Any waypoints (valid or not: the passes do not care), many of them obstacle vertices.
    pool = np.vstack([rng.uniform(0, 60, (n, 2)), verts[rng.integers(0, len(verts), n)]])
    path = pool[rng.permutation(len(pool))[:n]]
    with kernels.use(False):
        want = shortcut(path, obs)
    assert np.array_equal(shortcut(path, obs), want)
    assert np.array_equal(shortcut(path, obs, Deadline(1e6)), want)
