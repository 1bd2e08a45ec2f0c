"""The single-level variant: change altitude at the start, fly 2-D at one level, then at the goal.

Fast on large maps: any 2-D method plans the cruise (``igp`` included), and the levels are
tried cheapest lower bound first, stopping as soon as no untried level can beat the best
route found. The result is the best single-level route *for that 2-D method*; with an exact
method (``visgraph``) it is the cheapest single-level route of the model, which the layered
planner never costs more than.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from ..options import ObstacleModel
from ..planning.base import Deadline, PlanningTimeout, PlanResult, PlanStatus
from .model import PrismModel

__all__ = ["plan_single_level", "vertical_cost"]


def vertical_cost(z_from: float, z_to: float, climb_cost: float, descent_cost: float) -> float:
    """Return the cost of a vertical move from ``z_from`` to ``z_to``."""
    dz = z_to - z_from
    return climb_cost * dz if dz > 0 else descent_cost * -dz


def plan_single_level(model: PrismModel, start: np.ndarray, goal: np.ndarray, method: str,
                      climb_cost: float, descent_cost: float, deadline: Deadline,
                      options: dict[str, Any],
                      obstacle_model: ObstacleModel = ObstacleModel.HULL
                      ) -> tuple[np.ndarray | None, PlanStatus, str, dict]:
    """Return the best single-level route, or None with the status and the reason.

    Parameters
    ----------
    model : PrismModel
        The prisms, band and clearances.
    start, goal : numpy.ndarray
        Checked end points, shape (3,).
    method : str
        The 2-D method flown at the cruise level.
    climb_cost, descent_cost : float
        Cost per unit of climb and of descent.
    deadline : Deadline
        The query's time budget, started by the caller (each 2-D query gets at most the
        whole budget, and the search stops once it has run out).
    options : dict
        The 2-D method's options.
    obstacle_model : ObstacleModel
        The footprints' model (the 2-D method must support it).

    Returns
    -------
    path : numpy.ndarray or None
        World coordinates, (N, 3).
    status : PlanStatus
        SUCCESS with a path; otherwise why not (NO_PATH when no level has a route).
    message : str
        The cruise level chosen, or the reason.
    stats : dict
        ``levels`` (candidates), ``planned`` (2-D queries run), ``cruise`` (altitude).
    """
    zs, zg = float(start[2]), float(goal[2])
    sxy, gxy = start[:2], goal[:2]
    direct = float(np.hypot(*(gxy - sxy)))
    candidates = []
    for z in model.levels(zs, zg).tolist():
        climb = vertical_cost(zs, z, climb_cost, descent_cost)
        climb += vertical_cost(z, zg, climb_cost, descent_cost)
        candidates.append((direct + climb, z, climb))
    candidates.sort()
    stats: dict[str, Any] = {"levels": len(candidates), "planned": 0}
    end = None if deadline.limit is None else time.perf_counter() + deadline.limit
    best: tuple[float, float, np.ndarray] | None = None
    failures: list[str] = []
    for bound, z, climb in candidates:
        if best is not None and bound >= best[0]:
            break
        if zs != z and model.vertical_blocked(sxy[None, :], zs, z, obstacle_model)[0]:
            continue
        if zg != z and model.vertical_blocked(gxy[None, :], z, zg, obstacle_model)[0]:
            continue
        env = model.level_environment(model.blocking(z))
        covers = env.planning_obstacles(obstacle_model)
        if len(covers.containing(env.to_local(sxy))) or len(covers.containing(env.to_local(gxy))):
            continue
        deadline.check()
        remaining = None if end is None else max(end - time.perf_counter(), 1e-6)
        res: PlanResult = env.plan(sxy, gxy, method, model=obstacle_model, time_limit=remaining,
                                   **options)
        stats["planned"] += 1
        if res.status is PlanStatus.TIMEOUT:
            raise PlanningTimeout(res.message)
        if not res.success:
            failures.append(f"at {z:g}: {res.status.value} ({res.message})")
            continue
        cost = res.length + climb
        if best is None or cost < best[0]:
            best = (cost, z, res.path)
    if best is None:
        if failures:
            return None, PlanStatus.FAILED, "no level flown: " + "; ".join(failures[:3]), stats
        return None, PlanStatus.NO_PATH, "no cruise level is reachable from both ends", stats
    _, z, flat = best
    stats["cruise"] = z
    points = [start]
    points += [np.array([x, y, z]) for x, y in flat]
    points.append(goal)
    path = np.array(points)
    # Drop a point equal to the next one (a zero climb or descent), so the goal stays last.
    keep = np.ones(len(path), dtype=bool)
    keep[:-1] = np.any(path[:-1] != path[1:], axis=1)
    return path[keep], PlanStatus.SUCCESS, f"cruise at {z:g}", stats
