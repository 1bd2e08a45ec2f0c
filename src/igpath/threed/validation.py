"""The 3-D path checker every 3-D planner's output passes before it reaches a user.

It knows nothing of levels or graphs: it takes the path, the end points and the prisms, and
checks each leg against each prism in 3-D. A horizontal leg at altitude z is a 2-D leg among
the footprints of the prisms that block z (the 2-D checker,
:func:`igpath.planning.validation.check_path`, decides it): in the ``hull`` model against
their convex covers grown by α, in the ``polygon`` model against the 2-D polygon model of
their real footprints (unioned, holes free, grown by α). A vertical leg at (x, y) is clear
when (x, y) keeps the clearance α from the footprint (convex cover, or real shape) of every
prism whose band meets the leg.

The one relaxation: the ways out of (into) a clearance margin at the start (goal)
(:mod:`igpath.threed.ends`), given explicitly, must begin (end) the path exactly and enter
no prism; their clearance is measured, not required.
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from ..obstacles import ObstacleSet
from ..options import ObstacleModel
from ..planning.validation import PathCheck, check_path
from .ends import way_enters
from .model import PrismModel

__all__ = ["check_path_3d"]


def check_path_3d(path: np.ndarray, start: np.ndarray, goal: np.ndarray,
                  model: PrismModel, obstacle_model: ObstacleModel = ObstacleModel.HULL, *,
                  start_way: np.ndarray | None = None,
                  goal_way: np.ndarray | None = None) -> PathCheck:
    """Check a 3-D path: end points, band, leg directions, and every leg against every prism.

    Parameters
    ----------
    path : numpy.ndarray
        Waypoints, shape (N, 3).
    start, goal : numpy.ndarray
        Where it must begin and end, shape (3,).
    model : PrismModel
        The prisms, band and clearances.
    obstacle_model : ObstacleModel
        The footprints' model (``hull`` or ``polygon``).
    start_way, goal_way : numpy.ndarray, optional
        The ways out of the start's and into the goal's clearance margin (each from the end
        point to its free point, (K, 3)): the path must begin with the first and end with
        the second reversed; those legs need only enter no prism.

    Returns
    -------
    PathCheck
        ``ok`` when the path begins at ``start``, ends at ``goal``, stays in the band, every
        leg is horizontal (constant z) or vertical (constant x, y), no horizontal leg at z
        comes closer than α to (or enters) the footprint of a prism that blocks z, and no
        vertical leg from z1 to z2 stands within α of the footprint of a prism whose band
        ``[bottom - β, top + β]`` meets (z1, z2). ``min_clearance`` is the smallest
        horizontal distance to a prism met at the path's altitude (outside the ways).
    """
    path = np.asarray(path, dtype=np.float64)
    if start_way is not None or goal_way is not None:
        return _check_with_ways(path, start, goal, model, obstacle_model, start_way, goal_way)
    if path.ndim != 2 or path.shape[1] != 3 or len(path) < 2:
        return PathCheck(False, f"path has shape {path.shape}, expected (N >= 2, 3)", math.nan)
    if not np.all(np.isfinite(path)):
        return PathCheck(False, "path has non-finite waypoints", math.nan)
    if not np.array_equal(path[0], start):
        return PathCheck(False, "path does not begin at the start", math.nan)
    if not np.array_equal(path[-1], goal):
        return PathCheck(False, "path does not end at the goal", math.nan)
    lo, hi = model.band
    outside = np.flatnonzero((path[:, 2] < lo) | (path[:, 2] > hi))
    if len(outside):
        k = int(outside[0])
        return PathCheck(False, f"waypoint {k} at altitude {path[k, 2]:g} lies outside the band "
                                f"[{lo:g}, {hi:g}]", math.nan)
    flat = path[1:, 2] == path[:-1, 2]
    upright = np.all(path[1:, :2] == path[:-1, :2], axis=1)
    slanted = np.flatnonzero(~flat & ~upright)
    if len(slanted):
        return PathCheck(False, f"leg {int(slanted[0])} is neither horizontal nor vertical",
                         math.nan)
    clearance = math.inf
    leg = 0
    while leg < len(path) - 1:
        if flat[leg]:
            end = leg
            while end < len(path) - 1 and flat[end]:
                end += 1
            verdict = _check_horizontal(path[leg:end + 1], model, obstacle_model)
            if not verdict.ok:
                return PathCheck(False, f"horizontal legs {leg}..{end - 1} at altitude "
                                        f"{path[leg, 2]:g}: {verdict.reason}", math.nan)
            clearance = min(clearance, verdict.min_clearance)
            leg = end
            continue
        a, b = path[leg], path[leg + 1]
        blocker = int(model.vertical_blockers(a[None, :2], float(a[2]), float(b[2]),
                                              obstacle_model)[0])
        dist = _vertical_clearance(a[:2], float(a[2]), float(b[2]), model, obstacle_model)
        if blocker >= 0:
            return PathCheck(False, f"vertical leg {leg} at ({a[0]:.6g}, {a[1]:.6g}) from "
                                    f"{a[2]:g} to {b[2]:g} passes prism {blocker} (horizontal "
                                    f"distance {dist:.6g}, clearance {model.alpha:g})", math.nan)
        clearance = min(clearance, dist)
        leg += 1
    return PathCheck(True, "", clearance)


def _check_with_ways(path: np.ndarray, start: np.ndarray, goal: np.ndarray, model: PrismModel,
                     obstacle_model: ObstacleModel, start_way: np.ndarray | None,
                     goal_way: np.ndarray | None) -> PathCheck:
    """Check the ways out of (into) the margins, then the path between their free ends."""
    path = np.asarray(path, dtype=np.float64)
    ways = []
    for which, way in (("start", start_way), ("goal", goal_way)):
        if way is None or len(way) < 2:
            continue
        way = np.asarray(way, dtype=np.float64)
        end = start if which == "start" else goal
        piece = path[:len(way)] if which == "start" else path[::-1][:len(way)]
        if len(path) < len(way) or not np.array_equal(piece, way) or not np.array_equal(
                way[0], end):
            return PathCheck(False, f"path does not follow the {which}'s way out of its "
                                    "clearance margin", math.nan)
        reason = way_enters(model, way, obstacle_model)
        if reason:
            return PathCheck(False, f"{which}: {reason}", math.nan)
        ways.append(which)
    body_from = len(start_way) - 1 if "start" in ways else 0
    body_to = len(path) - (len(goal_way) - 1 if "goal" in ways else 0)
    body = path[body_from:body_to]
    if len(body) == 1:  # both ways meet at one free point
        return PathCheck(True, "", math.inf)
    return check_path_3d(body, body[0], body[-1], model, obstacle_model)


def _vertical_clearance(xy: np.ndarray, z1: float, z2: float, model: PrismModel,
                        obstacle_model: ObstacleModel) -> float:
    """Return the horizontal distance from (x, y) to the prisms a vertical leg there meets."""
    shapes, owners = model.shapes(obstacle_model)
    met = np.flatnonzero(model.meeting(z1, z2)[owners])
    if len(met) == 0:
        return math.inf
    return float(shapely.distance(shapely.points(xy), shapes.geoms[met]).min())


def _check_horizontal(run: np.ndarray, model: PrismModel,
                      obstacle_model: ObstacleModel = ObstacleModel.HULL) -> PathCheck:
    """Check legs at one altitude with the 2-D checker, among the prisms that block it."""
    blocking = model.blocking(float(run[0, 2]))
    if obstacle_model is ObstacleModel.POLYGON:
        # The real footprints (holes free), in world coordinates like the path: no leg may
        # enter one or come closer than α (the polygon model's grown obstacles contain that
        # disc offset), within the checker's rounding slack — so the ulps by which a level's
        # local frame and the next level's differ cannot fail a leg along a grown boundary.
        shapes, owners = model.shapes(obstacle_model)
        index = np.flatnonzero(np.isin(owners, blocking))
        footprints = ObstacleSet(shapes.geoms[index], [shapes.sources[i] for i in index])
        xy = run[:, :2]
        return check_path(xy, xy[0], xy[-1], footprints, footprints, model.alpha)
    mask = np.isin(model.hull_owner, blocking)
    index = np.flatnonzero(mask)
    assert model.hulls.vertices is not None
    hulls = ObstacleSet.from_convex([model.hulls.vertices[i] for i in index],
                                    [model.hulls.sources[i] for i in index])
    xy = run[:, :2]
    # Footprints may overlap (they are not merged here), which the 2-D checker allows: it
    # tests every leg against every obstacle, entry and clearance alike.
    return check_path(xy, xy[0], xy[-1], hulls, hulls, model.alpha)
