"""The traditional geometric planner the paper improves on (its baseline).

The same obstacle-by-obstacle loop as IGP, but at each obstacle the side is chosen locally —
the side whose first tangent vertex lies nearest the S–T line — and there is no re-planning
pass. Its paths can cut through other obstacles (the paper's Fig. 5); the environment's
checker then reports the query FAILED with the reason, so benchmarks can count it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..options import ObstacleModel, Safety, check_count
from .base import (
    Deadline,
    Planner,
    PlannerOutput,
    PlanningFailure,
    PlanningTimeout,
    PlanStatus,
)
from .detour_loop import WorkBudget, initial_segments
from .igp import default_work_limit
from .registry import register
from .single_obstacle import Detour

if TYPE_CHECKING:
    from ..environment import Environment

__all__ = ["TraditionalPlanner", "nearest_first_vertex"]


def nearest_first_vertex(
    s: np.ndarray, t: np.ndarray, right: Detour | None, left: Detour | None
) -> Detour | None:
    """Side chooser of the traditional algorithm: first waypoint nearest the S–T line."""
    options = [d for d in (right, left) if d is not None]
    if not options:
        return None
    d = t - s

    def offset(detour: Detour) -> float:
        p = detour.points[0] - s
        return abs(d[0] * p[1] - d[1] * p[0])

    return min(options, key=offset)


@register
class TraditionalPlanner(Planner):
    """The traditional geometric algorithm: greedy local side choice, no re-planning.

    Parameters
    ----------
    env : Environment
        The environment.
    obstacle_model : ObstacleModel
        Only ``hull``.
    work_limit : int, optional
        Obstacle detours allowed per query; default ``64 + 16 × obstacles``.
    """

    name = "traditional"

    def __init__(
        self, env: Environment, obstacle_model: ObstacleModel, *, work_limit: int | None = None
    ) -> None:
        super().__init__(env, obstacle_model)
        self.work_limit = None if work_limit is None else check_count("work_limit", work_limit, 1)
        self._shift = env.clearance if env.safety is Safety.PAPER else 0.0

    def query(self, start: np.ndarray, goal: np.ndarray, deadline: Deadline) -> PlannerOutput:
        """Plan from ``start`` to ``goal`` with the detour loop alone."""
        obstacles = self.obstacles
        budget = WorkBudget(self.work_limit or default_work_limit(len(obstacles)))
        try:
            segments = initial_segments(
                start, goal, obstacles, nearest_first_vertex, deadline, budget, self._shift
            )
        except PlanningFailure as exc:
            return PlannerOutput(PlanStatus.FAILED, None, str(exc), {"iterations": budget.used})
        except PlanningTimeout as exc:
            exc.stats["iterations"] = budget.used
            raise
        path = np.vstack([start, *segments, goal])
        return PlannerOutput(PlanStatus.SUCCESS, path, "", {"iterations": budget.used})
