"""Waypoint clean-up that works on any path: repeated and collinear waypoints, shortcutting.

Every planner and the front use these (one place for each job); none can make a valid path
invalid.
"""

from __future__ import annotations

import numpy as np

from ..geometry.predicates import vector_cross
from ..obstacles import ObstacleSet
from .base import Deadline

__all__ = ["drop_repeated", "drop_collinear", "shortcut"]


def drop_repeated(path: np.ndarray) -> np.ndarray:
    """Drop waypoints equal to the one before them, keeping both end points.

    Parameters
    ----------
    path : numpy.ndarray
        Waypoints, shape (N, 2), N >= 2.

    Returns
    -------
    numpy.ndarray
        At least the first and the last waypoint.

    Examples
    --------
    >>> drop_repeated(np.array([[0., 0.], [0., 0.], [1., 0.], [2., 0.]])).tolist()
    [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]
    """
    if 2 <= len(path) <= 32:  # short: compare rows in Python (NumPy's calls cost more here)
        rows = path.tolist()
        if all(rows[i] != rows[i - 1] for i in range(1, len(rows))):
            return path.copy()  # nothing repeated (as the masks below would find)
    keep = np.ones(len(path), dtype=bool)
    keep[1:] = np.any(path[1:] != path[:-1], axis=1)
    keep[-1] = True
    return path[keep] if keep.sum() >= 2 else path[[0, -1]]


def drop_collinear(path: np.ndarray) -> np.ndarray:
    """Drop repeated waypoints and interior ones where the path goes straight on.

    The goal itself is kept (a waypoint equal to it is dropped instead).

    Parameters
    ----------
    path : numpy.ndarray
        Waypoints, shape (N, 2).

    Returns
    -------
    numpy.ndarray

    Examples
    --------
    >>> drop_collinear(np.array([[0., 0.], [1., 0.], [2., 0.], [2., 1.]])).tolist()
    [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0]]
    """
    repeat = np.zeros(len(path), dtype=bool)
    repeat[1:] = np.all(path[1:] == path[:-1], axis=1)
    repeat[-1] = False  # keep the goal itself; drop the centre equal to it instead
    if len(path) >= 2 and np.array_equal(path[-1], path[-2]):
        repeat[-2] = True
    path = path[~repeat]
    if len(path) < 3:
        return path
    legs = np.diff(path, axis=0)
    cross = vector_cross(legs[:-1], legs[1:])
    dot = np.einsum("ij,ij->i", legs[:-1], legs[1:])
    scale = np.hypot(legs[:-1, 0], legs[:-1, 1]) * np.hypot(legs[1:, 0], legs[1:, 1])
    straight = (np.abs(cross) <= 1e-12 * scale) & (dot > 0)
    keep = np.ones(len(path), dtype=bool)
    keep[1:-1] = ~straight
    return path[keep]


def shortcut(path: np.ndarray, obstacles: ObstacleSet, deadline: Deadline | None = None
             ) -> np.ndarray:
    """Drop every interior waypoint whose neighbours see each other, until none can be dropped.

    Like OMPL's path simplifier, this can only shorten a valid path (triangle inequality)
    and never makes it invalid (a waypoint goes only when the segment replacing it is free).

    Parameters
    ----------
    path : numpy.ndarray
        Waypoints, shape (N, 2).
    obstacles : ObstacleSet
        The obstacles the path must avoid.
    deadline : Deadline, optional
        Checked once per pass.

    Returns
    -------
    numpy.ndarray
        The simplified path, shape (M, 2), M <= N, same end points.
    """
    points = np.asarray(path, dtype=np.float64).reshape(-1, 2)
    pack = obstacles.kernel_pack() if len(points) > 2 and len(obstacles) else None
    if pack is not None:  # every pass in one compiled call; Python where a test is unsure
        from ..kernels.detours import shortcut_passes

        if deadline is not None:
            deadline.check()
        short, ok = shortcut_passes(np.ascontiguousarray(points), *pack)
        if ok:
            if deadline is not None:
                deadline.check()
            return short
    while len(points) > 2:
        if deadline is not None:
            deadline.check()
        # One pass: test every waypoint's two neighbours at once, then drop droppable
        # waypoints that are not next to one dropped in this pass. Each drop replaces two
        # legs by a segment that was tested free, so the path stays valid.
        droppable = ~obstacles.blocked_segments(points[:-2], points[2:])
        drop = np.zeros(len(points), dtype=bool)
        for i in np.flatnonzero(droppable) + 1:
            if not drop[i - 1]:
                drop[i] = True
        if not drop.any():
            break
        points = points[~drop]
    return points
