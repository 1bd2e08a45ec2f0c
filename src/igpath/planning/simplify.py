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
    points = np.asarray(path, dtype=np.float64).reshape(-1, 2)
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
