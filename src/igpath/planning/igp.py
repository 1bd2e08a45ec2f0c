"""The paper's improved geometric planner (IGP): Algorithm 3 with its re-planning pass.

1. The detour loop (:mod:`.detour_loop`) passes each blocking obstacle on its shorter side
   (Algorithm 2), giving path segments ``S, Path_1, ..., Path_n, T``.
2. The paper's "quadratic programming" — a second planning pass, not a QP solver: wherever
   the link from one segment's last point to the next segment's first point is blocked, plan
   again between those two points and insert the sub-path, recursively.
3. Every leg of the result is checked; a leg still blocked is re-planned the same way.
4. Optionally (``shortcut=True``, beyond the paper) drop waypoints whose neighbours see each
   other.

Work is bounded (detours per query, recursion depth) and the detour loop detects cycles, so a
query always ends.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..options import ObstacleModel, Safety, check_count, check_flag
from .base import (
    Deadline,
    Planner,
    PlannerOutput,
    PlanningFailure,
    PlanningTimeout,
    PlanStatus,
)
from .detour_loop import WorkBudget, initial_segments
from .registry import register
from .simplify import shortcut as shortcut_path
from .single_obstacle import shorter_side

if TYPE_CHECKING:
    from ..environment import Environment

__all__ = ["IGPPlanner", "default_work_limit"]

# Rounds of the final leg check (step 3); each round re-plans every still-blocked leg.
_LEG_CHECK_ROUNDS = 4


def default_work_limit(n_obstacles: int) -> int:
    """Detours allowed per query by default: generous, but linear in the obstacle count."""
    return 64 + 16 * n_obstacles


@register
class IGPPlanner(Planner):
    """The improved geometric planner of the paper.

    Parameters
    ----------
    env : Environment
        The environment.
    obstacle_model : ObstacleModel
        Only ``hull``: the algorithm needs convex obstacles.
    replan : bool
        Run the re-planning pass (the paper's "quadratic programming"); False gives the
        initial path of Algorithm 3 only.
    shortcut : bool, optional
        Drop waypoints whose neighbours see each other (beyond the paper). False is the
        paper's algorithm exactly. Default: True with ``safety="inflate"``, False with
        ``safety="paper"``, whose clearance lives in the shifted detour points that
        shortcutting would remove.
    max_depth : int
        Deepest recursion of the re-planning pass.
    work_limit : int, optional
        Obstacle detours allowed per query; default ``64 + 16 × obstacles``.
    """

    name = "igp"

    def __init__(
        self,
        env: Environment,
        obstacle_model: ObstacleModel,
        *,
        replan: bool = True,
        shortcut: bool | None = None,
        max_depth: int = 12,
        work_limit: int | None = None,
    ) -> None:
        super().__init__(env, obstacle_model)
        self.replan = check_flag("replan", replan)
        if shortcut is None:
            shortcut = env.safety is not Safety.PAPER
        self.shortcut = check_flag("shortcut", shortcut)
        self.max_depth = check_count("max_depth", max_depth, 0)
        self.work_limit = None if work_limit is None else check_count("work_limit", work_limit, 1)
        self._shift = env.clearance if env.safety is Safety.PAPER else 0.0

    def query(self, start: np.ndarray, goal: np.ndarray, deadline: Deadline) -> PlannerOutput:
        """Plan from ``start`` to ``goal``; see the module docstring for the steps."""
        obstacles = self.obstacles
        limit = self.work_limit or default_work_limit(len(obstacles))
        budget = WorkBudget(limit)
        stats = {"replans": 0, "leg_rounds": 0}
        try:
            segments = initial_segments(
                start, goal, obstacles, shorter_side, deadline, budget, self._shift
            )
            if self.replan:
                inner = self._link(start, segments, goal, 0, budget, deadline, stats)
            else:
                inner = [p for seg in segments for p in seg]
            path = np.vstack([start, *inner, goal]) if inner else np.vstack([start, goal])
            if self.replan and self._shift > 0.0:
                # Step 3 can only find work with the paper's shift, which moves detours off
                # their covers. Without it every leg is known free already: each link was
                # tested in _link, every other leg is an edge of a cover and covers are
                # disjoint. (The environment's checker still tests every leg.)
                path = self._repair_legs(path, budget, deadline, stats)
            stats["iterations"] = budget.used
            stats["waypoints_before_shortcut"] = len(path)
            if self.shortcut:
                path = shortcut_path(path, obstacles, deadline)
        except PlanningFailure as exc:
            stats["iterations"] = budget.used
            return PlannerOutput(PlanStatus.FAILED, None, str(exc), stats)
        except PlanningTimeout as exc:
            stats["iterations"] = budget.used
            exc.stats.update(stats)
            raise
        return PlannerOutput(PlanStatus.SUCCESS, path, "", stats)

    def _connect(self, a: np.ndarray, b: np.ndarray, depth: int, budget: WorkBudget,
                 deadline: Deadline, stats: dict) -> list[np.ndarray]:
        """Waypoints strictly between ``a`` and ``b`` of a sub-plan from a to b."""
        if depth > self.max_depth:
            raise PlanningFailure(f"re-planning recursion deeper than {self.max_depth}")
        stats["replans"] += 1
        segments = initial_segments(
            a, b, self.obstacles, shorter_side, deadline, budget, self._shift
        )
        return self._link(a, segments, b, depth, budget, deadline, stats)

    def _link(self, a: np.ndarray, segments: list[np.ndarray], b: np.ndarray, depth: int,
              budget: WorkBudget, deadline: Deadline, stats: dict) -> list[np.ndarray]:
        """Join ``a``, the segments and ``b``, re-planning every blocked link between them."""
        pieces = [*segments, b[None, :]]
        ends = np.array([a] + [seg[-1] for seg in segments])
        firsts = np.array([seg[0] for seg in pieces])
        blocked = self.obstacles.blocked_segments(ends, firsts)
        out: list[np.ndarray] = []
        for seg, previous, first, is_blocked in zip(pieces, ends, firsts, blocked, strict=True):
            if is_blocked:
                out.extend(self._connect(previous, first, depth + 1, budget, deadline, stats))
            out.extend(seg)
        out.pop()  # that is b itself
        return out

    def _repair_legs(self, path: np.ndarray, budget: WorkBudget, deadline: Deadline,
                     stats: dict) -> np.ndarray:
        """Re-plan every leg of ``path`` that is still blocked, for a bounded number of rounds."""
        obstacles = self.obstacles
        for _ in range(_LEG_CHECK_ROUNDS):
            blocked = set(np.flatnonzero(obstacles.blocked_segments(path[:-1], path[1:])).tolist())
            if not blocked:
                return path
            stats["leg_rounds"] += 1
            pieces: list[np.ndarray] = [path[:1]]
            for i in range(len(path) - 1):
                if i in blocked:
                    sub = self._connect(path[i], path[i + 1], 1, budget, deadline, stats)
                    if sub:
                        pieces.append(np.array(sub))
                pieces.append(path[i + 1 : i + 2])
            path = np.vstack(pieces)
        raise PlanningFailure(f"legs still blocked after {_LEG_CHECK_ROUNDS} re-planning rounds")
