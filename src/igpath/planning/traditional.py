"""The traditional geometric planner the paper improves on (its baseline).

The same obstacle-by-obstacle loop as IGP, but at each obstacle the side is chosen locally —
the side whose first tangent vertex lies nearest the S–T line — and there is no re-planning
pass. Its paths can cut through other obstacles (the paper's Fig. 5); the environment's
checker then reports the query FAILED with the reason, so benchmarks can count it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..errors import PlanningFailure, PlanningTimeout
from ..geometry.predicates import cross
from ..options import OptionsBase, option
from .base import Capabilities, Deadline, Planner, PlannerOutput, PlanStatus
from .detour_loop import WorkBudget, default_work_limit, detours_between
from .registry import register
from .single_obstacle import Detour

if TYPE_CHECKING:
    from ..options import ObstacleModel
    from ..workspace import Workspace

__all__ = ["TraditionalPlanner", "nearest_first_vertex"]


def nearest_first_vertex(
    s: np.ndarray, t: np.ndarray, right: Detour | None, left: Detour | None
) -> Detour | None:
    """Side chooser of the traditional algorithm: first waypoint nearest the S–T line."""
    options = [d for d in (right, left) if d is not None]
    if not options:
        return None
    return min(options, key=lambda detour: abs(cross(s, t, detour.points[0])))


@register
class TraditionalPlanner(Planner):
    """The traditional geometric algorithm: greedy local side choice, no re-planning.

    Parameters
    ----------
    workspace : Workspace
        The workspace.
    obstacle_model : ObstacleModel
        Only ``hull``.
    options : TraditionalPlanner.Options
        ``work_limit``: obstacle detours allowed per query; default ``64 + 16 × obstacles``.
    """

    name = "traditional"
    capabilities = Capabilities(exact=False)

    @dataclass(frozen=True)
    class Options(OptionsBase):
        """The options of ``traditional``."""

        work_limit: int | None = option(
            None, "integer", minimum=1,
            doc="obstacle detours allowed per query; default 64 + 16 x obstacles")

    def __init__(self, workspace: Workspace, obstacle_model: ObstacleModel,
                 options: TraditionalPlanner.Options | None = None) -> None:
        super().__init__(workspace, obstacle_model, options)
        self.work_limit = self.options.work_limit
        self._shift = workspace.detour_shift

    def query(self, start: np.ndarray, goal: np.ndarray, deadline: Deadline) -> PlannerOutput:
        """Plan from ``start`` to ``goal`` with the detour loop alone."""
        obstacles = self.obstacles
        budget = WorkBudget(self.work_limit or default_work_limit(len(obstacles)))
        try:
            detours = detours_between(
                start, goal, obstacles, nearest_first_vertex, deadline, budget, self._shift
            )
        except (PlanningFailure, PlanningTimeout) as exc:
            raise exc.with_stats({"iterations": budget.used}) from None
        path = np.vstack([start, *detours, goal])
        return PlannerOutput(PlanStatus.SUCCESS, path, "", {"iterations": budget.used})
