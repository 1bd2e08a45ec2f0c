"""Path post-processing that works on any valid path: waypoint shortcutting."""

from __future__ import annotations

import numpy as np

from ..obstacles import ObstacleSet
from .base import Deadline

__all__ = ["shortcut"]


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
    points = [p for p in path]
    changed = True
    while changed and len(points) > 2:
        if deadline is not None:
            deadline.check()
        changed = False
        i = 1
        while i < len(points) - 1:
            if obstacles.is_free(points[i - 1], points[i + 1]):
                del points[i]
                changed = True
            else:
                i += 1
    return np.array(points, dtype=np.float64).reshape(-1, 2)
