"""The path checker every planner's output passes before it reaches a user."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

from ..obstacles import ObstacleSet

__all__ = ["PathCheck", "check_path", "CLEARANCE_TOLERANCE"]

#: Relative slack on the promised clearance, for the rounding of distances.
CLEARANCE_TOLERANCE = 1e-7
# Up to this many obstacles the clearance kernel (which looks at every box) is the faster.
_KERNEL_DISTANCE_UP_TO = 2000


@dataclass(frozen=True)
class PathCheck:
    """The verdict on one path: ``ok``, the reason if not, and the clearance measured."""

    ok: bool
    reason: str
    min_clearance: float


def check_path(
    path: np.ndarray,
    start: np.ndarray,
    goal: np.ndarray,
    obstacles: ObstacleSet,
    reference: ObstacleSet,
    required_clearance: float,
    origin: np.ndarray | None = None,
) -> PathCheck:
    """Check a path: its end points, every leg against the obstacles, and its clearance.

    Parameters
    ----------
    path : numpy.ndarray
        Waypoints, shape (N, 2).
    start, goal : numpy.ndarray
        Where the path must start and end.
    obstacles : ObstacleSet
        What no leg may enter (the planning obstacles: grown by the clearance when inflating).
    reference : ObstacleSet
        What the clearance is measured to (the obstacles before growing).
    required_clearance : float
        The clearance promised; 0 promises only that no leg enters an obstacle.
    origin : numpy.ndarray, optional
        Added to coordinates in messages, so they are named in world coordinates when the
        path is in a local frame.

    Returns
    -------
    PathCheck
    """
    path = np.asarray(path, dtype=np.float64)
    if path.ndim != 2 or path.shape[1] != 2 or len(path) < 2:
        return PathCheck(False, f"path has shape {path.shape}, expected (N >= 2, 2)", math.nan)
    if not np.all(np.isfinite(path)):
        return PathCheck(False, "path has non-finite waypoints", math.nan)
    if not np.array_equal(path[0], start):
        return PathCheck(False, "path does not begin at the start", math.nan)
    if not np.array_equal(path[-1], goal):
        return PathCheck(False, "path does not end at the goal", math.nan)
    flagged = np.flatnonzero(obstacles.blocked_segments(path[:-1], path[1:]))
    if len(flagged):  # the batched test decides; blocking() only names the obstacle
        leg = int(flagged[0])
        a, b = path[leg], path[leg + 1]
        blockers = obstacles.exact_blocking(a, b)  # the failure path: GEOS names it
        what = obstacles.name(int(blockers[0])) if len(blockers) else "an obstacle"
        if origin is not None:
            a, b = a + origin, b + origin
        return PathCheck(
            False,
            f"leg {leg} ({a[0]:.6g}, {a[1]:.6g}) -> ({b[0]:.6g}, {b[1]:.6g}) enters {what}",
            math.nan,
        )
    moving = bool(np.any(path != path[0]))
    line = shapely.linestrings(path) if moving else shapely.points(start)
    clearance = _clearance(path, line, reference) if moving else reference.distance(line)
    if required_clearance > 0 and clearance < required_clearance * (1 - CLEARANCE_TOLERANCE):
        return PathCheck(
            False,
            f"clearance {clearance:.6g} is below the promised {required_clearance:.6g}",
            clearance,
        )
    return PathCheck(True, "", clearance)


def _clearance(path: np.ndarray, line: shapely.Geometry, reference: ObstacleSet) -> float:
    """GEOS's distance from ``line`` (the path) to the nearest obstacle of ``reference``.

    With the kernels on, a float64 pass picks the few obstacles that can be nearest
    (:mod:`igpath.kernels.pathcheck`) and GEOS measures only those: the same value as
    asking GEOS about every obstacle.
    """
    pack = reference.kernel_pack()
    if pack is None or not 0 < len(reference) <= _KERNEL_DISTANCE_UP_TO:
        return reference.distance(line)  # many obstacles: the tree's nearest search pays
    from ..kernels.pathcheck import nearest_candidates

    near = nearest_candidates(np.ascontiguousarray(path), pack.xs, pack.ys, pack.offsets,
                              pack.boxes)
    return float(shapely.distance(line, reference.geoms[near]).min())
