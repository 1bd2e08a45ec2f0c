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

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..errors import PlanningFailure, PlanningTimeout
from ..kernels.switch import kernel_module
from ..options import OptionsBase, Safety, option
from .base import Capabilities, Deadline, Planner, PlannerOutput, success_output
from .detour_loop import WorkBudget, default_work_limit, detours_and_links, exact_links
from .registry import register
from .simplify import shortcut as shortcut_path
from .single_obstacle import shorter_side

if TYPE_CHECKING:
    from ..obstacles import ObstacleSet
    from ..options import ObstacleModel
    from ..workspace import Workspace

__all__ = ["IGPPlanner", "default_work_limit"]

# Rounds of the final leg check (step 3); each round re-plans every still-blocked leg.
_LEG_CHECK_ROUNDS = 4


@register
class IGPPlanner(Planner):
    """The improved geometric planner of the paper.

    Parameters
    ----------
    workspace : Workspace
        The workspace.
    obstacle_model : ObstacleModel
        Only ``hull``: the algorithm needs convex obstacles.
    options : IGPPlanner.Options
        See :class:`IGPPlanner.Options`.
    """

    name = "igp"
    capabilities = Capabilities(exact=False)

    @dataclass(frozen=True)
    class Options(OptionsBase):
        """The options of ``igp``.

        ``shortcut=None`` means: True with ``safety="inflate"``, False with
        ``safety="paper"``, whose clearance lives in the shifted detour points that
        shortcutting would remove.
        """

        replan: bool = option(
            True, "flag", doc="run the re-planning pass (the paper's 'quadratic programming'); "
                              "False gives the initial path of Algorithm 3 only")
        shortcut: bool | None = option(
            None, "flag", doc="drop waypoints whose neighbours see each other (beyond the "
                              "paper; False is the paper's algorithm exactly)")
        max_depth: int = option(12, "integer", minimum=0,
                                doc="deepest recursion of the re-planning pass")
        work_limit: int | None = option(
            None, "integer", minimum=1,
            doc="obstacle detours allowed per query; default 64 + 16 x obstacles")

    def __init__(self, workspace: Workspace, obstacle_model: ObstacleModel,
                 options: IGPPlanner.Options | None = None) -> None:
        super().__init__(workspace, obstacle_model, options)
        opts = self.options
        self.replan = opts.replan
        self.shortcut = (workspace.safety is not Safety.PAPER if opts.shortcut is None
                         else opts.shortcut)
        self.max_depth = opts.max_depth
        self.work_limit = opts.work_limit
        self._shift = workspace.detour_shift

    def query(self, start: np.ndarray, goal: np.ndarray, deadline: Deadline) -> PlannerOutput:
        """Plan from ``start`` to ``goal``; see the module docstring for the steps."""
        obstacles = self.obstacles
        limit = self.work_limit or default_work_limit(len(obstacles))
        budget = WorkBudget(limit)
        stats = {"replans": 0, "leg_rounds": 0}
        try:
            fast = self._compiled(start, goal, obstacles, budget, deadline, stats)
            if isinstance(fast, PlannerOutput):
                return fast
            if fast is not None:  # the loop's detours, a link to re-plan
                detours, links = fast
            else:
                detours, links = detours_and_links(
                    start, goal, obstacles, shorter_side, deadline, budget, self._shift
                )
            if self.replan:
                inner = self._join(start, detours, goal, 0, budget, deadline, stats, links)
            else:
                inner = detours
            # Blocks of waypoints, not rows: one concatenation (vstack of rows cost more).
            path = np.concatenate([start[None, :], *inner, goal[None, :]])
            if self.replan and self._shift > 0.0:
                # Step 3 can only find work with the paper's shift, which moves detours off
                # their covers. Without it every leg is known free already: each link was
                # tested in _join, every other leg is an edge of a cover and covers are
                # disjoint. (The front's checker still tests every leg.)
                path = self._repair_legs(path, budget, deadline, stats)
            stats["iterations"] = budget.used
            stats["waypoints_before_shortcut"] = len(path)
            if self.shortcut:
                path = shortcut_path(path, obstacles, deadline)
        except (PlanningFailure, PlanningTimeout) as exc:
            stats["iterations"] = budget.used
            raise exc.with_stats(stats) from None
        return success_output(path, stats)

    def _compiled(self, start: np.ndarray, goal: np.ndarray, obstacles: ObstacleSet,
                  budget: WorkBudget, deadline: Deadline, stats: dict
                  ) -> PlannerOutput | tuple[list[np.ndarray], list[bool] | None] | None:
        """Answer the query in one compiled call (:func:`igpath.kernels.detours.igp_query`).

        Returns the output when the kernel planned the whole query; the detour loop's
        detours and links when a link must be re-planned (Python joins them, as after
        :func:`detours_and_links`); None where the kernels do not run or hand the query
        back (the Python steps then decide).
        """
        pack = obstacles.kernel_pack() if self._shift == 0.0 and len(obstacles) else None
        if pack is None:
            return None
        kernels = kernel_module("detours")
        deadline.check()  # before and after: the kernel makes at most LOOP_MAX detours
        code, path, ends, spent, links, before = kernels.igp_query(
            float(start[0]), float(start[1]), float(goal[0]), float(goal[1]),
            budget.limit - budget.used, bool(self.replan), bool(self.shortcut), *pack)
        if code == kernels.IGP_ASK:
            return None
        budget.used += int(spent)
        deadline.check()
        if code == kernels.IGP_JOIN:
            bounds = [0, *ends.tolist()]
            detours = [path[bounds[j]:bounds[j + 1]] for j in range(len(bounds) - 1)]
            return detours, exact_links(start, goal, detours, links, obstacles)
        stats["iterations"] = budget.used
        stats["waypoints_before_shortcut"] = int(before)
        if code == kernels.IGP_SHORTCUT:  # a test too close to call: the Python passes
            path = shortcut_path(path, obstacles, deadline)
        return success_output(path, stats)

    def _replan_link(self, a: np.ndarray, b: np.ndarray, depth: int, budget: WorkBudget,
                     deadline: Deadline, stats: dict) -> list[np.ndarray]:
        """Waypoints strictly between ``a`` and ``b`` of a sub-plan of the blocked link a–b.

        In blocks (arrays of shape (K, 2)), in order, as :meth:`_join` returns them.
        """
        if depth > self.max_depth:
            raise PlanningFailure(f"re-planning recursion deeper than {self.max_depth}")
        stats["replans"] += 1
        detours, links = detours_and_links(
            a, b, self.obstacles, shorter_side, deadline, budget, self._shift
        )
        return self._join(a, detours, b, depth, budget, deadline, stats, links)

    def _join(self, a: np.ndarray, detours: list[np.ndarray], b: np.ndarray, depth: int,
              budget: WorkBudget, deadline: Deadline, stats: dict,
              links: list[bool] | None = None) -> list[np.ndarray]:
        """Join ``a``, the detours and ``b``, re-planning every blocked link between them.

        ``links``: which links are blocked, when the detour loop has decided it already
        (:func:`~igpath.planning.detour_loop.detours_and_links`); else tested here.
        Returns the waypoints strictly between ``a`` and ``b``, in blocks (the detours and
        the sub-plans, arrays of shape (K, 2)) in order.
        """
        if not detours:  # the loop found a–b free (exactly, as the link test would)
            return []
        if links is not None and not any(links):
            return list(detours)
        pieces = [*detours, b[None, :]]
        ends = np.array([a] + [seg[-1] for seg in detours])
        firsts = np.array([seg[0] for seg in pieces])
        if links is None:
            blocked = self.obstacles.blocked_segments(ends, firsts).tolist()
            if not any(blocked):
                return list(detours)
        else:
            blocked = links
        out: list[np.ndarray] = []
        for seg, previous, first, is_blocked in zip(pieces, ends, firsts, blocked, strict=True):
            if is_blocked:
                out.extend(self._replan_link(previous, first, depth + 1, budget, deadline,
                                             stats))
            out.append(seg)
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
                    sub = self._replan_link(path[i], path[i + 1], 1, budget, deadline, stats)
                    pieces.extend(sub)
                pieces.append(path[i + 1 : i + 2])
            path = np.vstack(pieces)
        raise PlanningFailure(f"legs still blocked after {_LEG_CHECK_ROUNDS} re-planning rounds")
