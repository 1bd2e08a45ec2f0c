"""The path checker every planner's output passes before it reaches a user."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely

from ..kernels.switch import enabled as kernel_enabled
from ..kernels.switch import kernel_module
from ..obstacles import ObstacleSet

__all__ = ["PathCheck", "MarginLegs", "check_path", "check_planned", "CLEARANCE_TOLERANCE"]

#: Relative slack on the promised clearance, for the rounding of distances.
CLEARANCE_TOLERANCE = 1e-7
# Up to this many obstacles the clearance kernel (which looks at every box) is the faster.
_KERNEL_DISTANCE_UP_TO = 2000


@dataclass(frozen=True)
class PathCheck:
    """The verdict on one path: ``ok``, the reason if not, and the clearance measured.

    ``start_clearance`` and ``goal_clearance`` are the clearances measured along the ways
    out of and into a clearance margin (see :class:`MarginLegs`), nan without one.
    """

    ok: bool
    reason: str
    min_clearance: float
    start_clearance: float = math.nan
    goal_clearance: float = math.nan


@dataclass(frozen=True)
class MarginLegs:
    """The only legs of a path allowed inside the grown covers: the ways out of a margin.

    Attributes
    ----------
    start : numpy.ndarray or None
        The polyline the path must begin with, from a start inside a clearance margin to a
        point outside every grown cover (or to the goal, when the path is that short).
    goal : numpy.ndarray or None
        The polyline the path must end with, from a point outside every grown cover to a
        goal inside a clearance margin.

    These legs may not enter an obstacle (the reference set); their clearance is measured and
    reported, not required. Every other leg is checked in full.
    """

    start: np.ndarray | None = None
    goal: np.ndarray | None = None


def check_path(
    path: np.ndarray,
    start: np.ndarray,
    goal: np.ndarray,
    obstacles: ObstacleSet,
    reference: ObstacleSet,
    required_clearance: float,
    origin: np.ndarray | None = None,
    margin_legs: MarginLegs | None = None,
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
    margin_legs : MarginLegs, optional
        The ways out of (into) a clearance margin at the start (goal): the only legs
        excused from the grown covers and the promised clearance.

    Returns
    -------
    PathCheck
    """
    if margin_legs is not None and (margin_legs.start is not None
                                    or margin_legs.goal is not None):
        return _check_with_margin_legs(path, start, goal, obstacles, reference,
                                       required_clearance, origin, margin_legs)
    path = np.asarray(path, dtype=np.float64)
    if path.ndim != 2 or path.shape[1] != 2 or len(path) < 2:
        return PathCheck(False, f"path has shape {path.shape}, expected (N >= 2, 2)", math.nan)
    pack = obstacles.leg_pack(len(path) - 1) if len(obstacles) else None
    if pack is not None:
        compiled = _check_compiled(path, start, goal, obstacles, reference, pack,
                                   required_clearance, origin)
        if compiled is not None:
            return compiled
    if not np.all(np.isfinite(path)):
        return PathCheck(False, "path has non-finite waypoints", math.nan)
    if not np.array_equal(path[0], start):
        return PathCheck(False, "path does not begin at the start", math.nan)
    if not np.array_equal(path[-1], goal):
        return PathCheck(False, "path does not end at the goal", math.nan)
    flagged = np.flatnonzero(obstacles.blocked_segments(path[:-1], path[1:],
                                                        kernels=pack is not None))
    if len(flagged):  # the batched test decides; blocking() only names the obstacle
        return _blocked_leg(path, int(flagged[0]), obstacles, origin)
    moving = bool(np.any(path != path[0]))
    return _measured(path, start, moving, reference, required_clearance)


def check_planned(path: np.ndarray, start: np.ndarray, goal: np.ndarray,
                  obstacles: ObstacleSet, reference: ObstacleSet, required_clearance: float,
                  origin: np.ndarray, first: np.ndarray, last: np.ndarray
                  ) -> tuple[float, np.ndarray, float] | None:
    """Clean, check and place a planned path in one compiled call: the front's usual case.

    What ``drop_repeated``, then :func:`check_path` (no margin legs), then
    :func:`igpath.planning.base.world_path` give for a path that passes, via
    :func:`igpath.kernels.pathcheck.finish_path`.

    Parameters
    ----------
    path : numpy.ndarray
        A planner's waypoints (local frame), float64, shape (N >= 2, 2).
    start, goal : numpy.ndarray
        Where it must start and end (local frame), shape (2,).
    obstacles, reference, required_clearance, origin
        As :func:`check_path` takes them.
    first, last : numpy.ndarray
        The end points as given (world): the world path's ends.

    Returns
    -------
    (float, numpy.ndarray, float) or None
        The clearance measured (the passed verdict's ``min_clearance``), the path in world
        coordinates and its length; None for
        everything else (a failed or undecided check, the kernels off, ...): the caller
        then takes the steps one by one, which say why.
    """
    prepared = _finish_arguments(obstacles, reference, origin)
    if prepared is None or not (_plain(first) and _plain(last)) or path.dtype != np.float64 \
            or path.ndim != 2 or path.shape[1] != 2 or len(path) < 2:
        return None
    (sx, sy), (gx, gy), (fx, fy), (lx, ly) = (start.tolist(), goal.tolist(), first.tolist(),
                                              last.tolist())
    code, _, moving, clearance, kept, world, length = prepared[0](
        np.ascontiguousarray(path), sx, sy, gx, gy, fx, fy, lx, ly, *prepared[1])
    pc = _kernels()
    if code != pc.PATH_OK:
        return None
    if clearance < 0.0:  # not moving, or GEOS must measure it
        verdict = _measured(kept, start, moving, reference, required_clearance, False)
        return (verdict.min_clearance, world, float(length)) if verdict.ok else None
    if required_clearance > 0 and clearance < required_clearance * (1 - CLEARANCE_TOLERANCE):
        return None  # below the promise: _measured says so
    return float(clearance), world, float(length)


# The last (obstacles, reference, origin) check_planned ran on, with its kernel's arguments:
# one tuple, read and replaced whole (threads may share it).
_LAST_FINISH: list[Any] = [None]


def _finish_arguments(obstacles: ObstacleSet, reference: ObstacleSet, origin: np.ndarray
                      ) -> tuple | None:
    """Return ``(kernel, its arguments after the path's ends)`` for check_planned, or None.

    Kept for the last sets and origin asked about (a front asks about the same ones query
    after query); None with the kernels off or without packs.
    """
    if not kernel_enabled():
        return None
    last = _LAST_FINISH[0]
    if last is not None and last[0] is obstacles and last[1] is reference and last[2] is origin:
        return last[3]
    found = None
    pack = obstacles.kernel_pack() if len(obstacles) else None
    ref_pack = pack if reference is obstacles else reference.kernel_pack()
    if pack is not None and ref_pack is not None and _plain(origin):
        measure = len(reference) <= _KERNEL_DISTANCE_UP_TO and reference.rings_are_vertices()
        fixed = (*origin.tolist(), measure, *pack)
        pc = _kernels()
        found = ((pc.finish_path, fixed) if ref_pack is pack
                 else (pc.finish_path_two, (*fixed, *ref_pack)))
    _LAST_FINISH[0] = (obstacles, reference, origin, found)
    return found


def _plain(p: np.ndarray) -> bool:
    return type(p) is np.ndarray and p.dtype == np.float64 and p.shape == (2,)


def _kernels() -> Any:
    """Return :mod:`igpath.kernels.pathcheck`, imported on first use (it imports numba)."""
    return kernel_module("pathcheck")


def _check_compiled(path: np.ndarray, start: np.ndarray, goal: np.ndarray,
                    obstacles: ObstacleSet, reference: ObstacleSet, pack: Any,
                    required_clearance: float, origin: np.ndarray | None) -> PathCheck | None:
    """:func:`check_path`'s checks in one compiled call; None when GEOS must check the legs."""
    pc = _kernels()
    start = np.asarray(start, dtype=np.float64)
    goal = np.asarray(goal, dtype=np.float64)
    if start.shape != (2,) or goal.shape != (2,):
        return None  # the general path's comparisons say why
    path = np.ascontiguousarray(path)
    shares = None
    if obstacles.kernel_pack() is None:  # general polygons: their rings (kernels.rings)
        code, leg, moving = kernel_module("rings").ring_path_verdict(path, start, goal,
                                                                     *pack.leg_arguments())
    elif reference is obstacles:  # the clearance's vertex test in the same call
        code, leg, moving, shares = pc.path_verdict_vertex(path, start, goal, *pack)
    else:
        code, leg, moving = pc.path_verdict(path, start, goal, *pack)
    if code == pc.PATH_UNSURE:
        return None
    if code == pc.PATH_NOT_FINITE:
        return PathCheck(False, "path has non-finite waypoints", math.nan)
    if code == pc.PATH_BAD_START:
        return PathCheck(False, "path does not begin at the start", math.nan)
    if code == pc.PATH_BAD_GOAL:
        return PathCheck(False, "path does not end at the goal", math.nan)
    if code == pc.PATH_LEG_BLOCKED:
        return _blocked_leg(path, leg, obstacles, origin)
    return _measured(path, start, moving, reference, required_clearance, shares)


def _blocked_leg(path: np.ndarray, leg: int, obstacles: ObstacleSet,
                 origin: np.ndarray | None) -> PathCheck:
    """Return the verdict on a path whose leg ``leg`` enters an obstacle (GEOS names it)."""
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


def _measured(path: np.ndarray, start: np.ndarray, moving: bool, reference: ObstacleSet,
              required_clearance: float, shares: bool | None = None) -> PathCheck:
    """Return the verdict on a path with free legs: its clearance against the promise.

    ``shares``: whether a waypoint is a vertex of ``reference``, when the compiled check
    has found it out already (see :func:`_clearance`).
    """
    if moving:
        clearance = _clearance(path, reference, shares)
    else:
        clearance = reference.distance(shapely.points(start))
    if required_clearance > 0 and clearance < required_clearance * (1 - CLEARANCE_TOLERANCE):
        return PathCheck(
            False,
            f"clearance {clearance:.6g} is below the promised {required_clearance:.6g}",
            clearance,
        )
    return _passed(clearance)


def _passed(clearance: float) -> PathCheck:
    """Return ``PathCheck(True, "", clearance)``, without the frozen dataclass's setattrs."""
    verdict = object.__new__(PathCheck)
    verdict.__dict__.update(ok=True, reason="", min_clearance=clearance,
                            start_clearance=math.nan, goal_clearance=math.nan)
    return verdict


def _clearance(path: np.ndarray, reference: ObstacleSet, shares: bool | None = None) -> float:
    """GEOS's distance from the polyline ``path`` to the nearest obstacle of ``reference``.

    With the kernels on: 0 without asking GEOS when a waypoint is an obstacle vertex (GEOS
    gives exactly 0 then; ``shares`` says so when known, else it is looked up); else a
    float64 pass picks the few obstacles that can be nearest
    (:mod:`igpath.kernels.pathcheck`) and GEOS measures only those: the same value as
    asking GEOS about every obstacle.
    """
    pack = reference.kernel_pack() if len(reference) else None
    if pack is None or len(reference) > _KERNEL_DISTANCE_UP_TO:
        return _grid_clearance(path, reference, shares)
    pc = _kernels()
    path = np.ascontiguousarray(path)
    if shares is None:
        shares = pc.shares_vertex(path, pack.xs, pack.ys, pack.offsets, pack.boxes, pack.grid,
                                  pack.cell_start, pack.cell_items)
    if shares:
        return 0.0  # what GEOS gives for geometries sharing a point, without asking it
    if reference.rings_are_vertices():  # GEOS's operations on the candidates, compiled
        found = pc.geos_clearance(path, pack.xs, pack.ys, pack.offsets, pack.boxes,
                                  pack.certified)
        if found >= 0.0:
            return float(found)
    line = shapely.linestrings(path)
    near = pc.nearest_candidates(path, pack.xs, pack.ys, pack.offsets, pack.boxes)
    if len(near) == 1:  # the usual case: one GEOS call on one geometry (its scalar form)
        return float(line.distance(reference.geoms[int(near[0])]))
    return float(shapely.distance(line, reference.geoms[near]).min())


def _grid_clearance(path: np.ndarray, reference: ObstacleSet, shares: bool | None) -> float:
    """:func:`_clearance` through the box grid of the rings (any polygons, any number).

    The same value: 0 when a waypoint is a vertex, else GEOS on the candidates that
    :func:`igpath.kernels.nearest.grid_candidates` cannot rule out.
    """
    rings = reference.reused_ring_pack("clearance", 4 * (len(path) - 1))  # GEOS: ~4x a leg
    if rings is None or not math.isfinite(rings.scale):
        return reference.distance(shapely.linestrings(path))
    path = np.ascontiguousarray(path)
    if shares is None:
        shares = _kernels().shares_vertex(path, rings.xs, rings.ys, rings.vert_off, rings.boxes,
                                          rings.grid, rings.cell_start, rings.cell_items)
    if shares:
        return 0.0  # what GEOS gives for geometries sharing a point, without asking it
    nk = kernel_module("nearest")
    near, reach, legs = nk.grid_candidates(path, rings.xs, rings.ys, rings.ring_off,
                                           rings.poly_ring, rings.boxes, rings.grid,
                                           rings.cell_start, rings.cell_items, rings.scale)
    found = nk.geos_distance_among(path, rings.gxs, rings.gys, rings.ring_off, rings.poly_ring,
                                   rings.boxes, near, reach, legs)  # GEOS's ops, compiled
    if 0.0 <= found < math.inf or len(reference) == 0:
        return float(found)
    # -1 (GEOS must measure) or inf among obstacles (no candidate measured: never trust it)
    line = shapely.linestrings(path)
    if len(near) == 1:
        return float(line.distance(reference.geoms[int(near[0])]))
    return float(shapely.distance(line, reference.geoms[near]).min())


def _leg_text(a: np.ndarray, b: np.ndarray, origin: np.ndarray | None) -> str:
    if origin is not None:
        a, b = a + origin, b + origin
    return f"({a[0]:.6g}, {a[1]:.6g}) -> ({b[0]:.6g}, {b[1]:.6g})"


def _check_way(way: np.ndarray, which: str, whole: bool, obstacles: ObstacleSet,
               reference: ObstacleSet, origin: np.ndarray | None) -> PathCheck:
    """Check a way out of a margin (from the end point outward): enters no obstacle, ends free.

    ``whole``: the way is the whole path (start == goal), so it need not end free.
    """
    if not whole and len(obstacles.containing(way[-1])):
        return PathCheck(False, f"the way {which} ends inside a grown cover", math.nan)
    flagged = np.flatnonzero(reference.blocked_segments(way[:-1], way[1:]))
    if len(flagged):
        a, b = way[int(flagged[0])], way[int(flagged[0]) + 1]
        blockers = reference.blocking(a, b)
        what = reference.name(int(blockers[0])) if len(blockers) else "an obstacle"
        return PathCheck(False, f"the way {which}, leg {_leg_text(a, b, origin)}, enters {what}",
                         math.nan)
    line = shapely.linestrings(way) if len(np.unique(way, axis=0)) > 1 else shapely.points(way[0])
    return PathCheck(True, "", reference.distance(line))


def _check_with_margin_legs(path: np.ndarray, start: np.ndarray, goal: np.ndarray,
                            obstacles: ObstacleSet, reference: ObstacleSet,
                            required_clearance: float, origin: np.ndarray | None,
                            legs: MarginLegs) -> PathCheck:
    """:func:`check_path` for a path whose first and/or last legs leave a clearance margin.

    The path must begin (end) with exactly the given way; those legs must enter no obstacle
    and end outside every grown cover, and their clearance is measured; the rest of the path
    (between the two free points) gets the full check.
    """
    path = np.asarray(path, dtype=np.float64)
    if path.ndim != 2 or path.shape[1] != 2 or len(path) < 2 or not np.all(np.isfinite(path)):
        return check_path(path, start, goal, obstacles, reference, required_clearance, origin)
    if not np.array_equal(path[0], start):
        return PathCheck(False, "path does not begin at the start", math.nan)
    if not np.array_equal(path[-1], goal):
        return PathCheck(False, "path does not end at the goal", math.nan)
    n = len(path)
    head = None if legs.start is None else np.asarray(legs.start, dtype=np.float64)
    tail = None if legs.goal is None else np.asarray(legs.goal, dtype=np.float64)
    first = 0 if head is None else len(head) - 1
    last = n - 1 if tail is None else n - len(tail)
    if head is not None and (len(head) < 2 or first >= n
                             or not np.array_equal(path[:len(head)], head)):
        return PathCheck(False, "path does not begin with the way out of the start's margin",
                         math.nan)
    if tail is not None and (len(tail) < 2 or last < 0 or not np.array_equal(path[last:], tail)):
        return PathCheck(False, "path does not end with the way into the goal's margin",
                         math.nan)
    if first > last:
        return PathCheck(False, "the ways out of and into the margins overlap", math.nan)
    found: dict[str, float] = {}
    for name, way, which in (("start", head, "out of the start's margin"),
                             ("goal", tail, "into the goal's margin")):
        if way is None:
            continue
        verdict = _check_way(way if name == "start" else way[::-1], which, len(way) == n,
                             obstacles, reference, origin)
        if not verdict.ok:
            return verdict
        found[name] = verdict.min_clearance
    clearance = min(found.values())
    if last > first:  # the rest, between the two free points: the full check
        rest = check_path(path[first:last + 1], path[first], path[last], obstacles, reference,
                          required_clearance, origin)
        if not rest.ok:
            return rest
        clearance = min(clearance, rest.min_clearance)
    return PathCheck(True, "", clearance, found.get("start", math.nan),
                     found.get("goal", math.nan))
