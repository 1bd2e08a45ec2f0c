"""The obstacle-by-obstacle loop shared by the paper's planner and the traditional one.

From the current point C, take the obstacle that blocks C–T nearest to C (candidates come
from the spatial index's box query: the paper's Formula 1, in any direction), detour around
it, and continue from the detour's last point, until C–T is free (Algorithm 3, lines 1–12).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ..errors import PlanningFailure
from ..kernels.switch import kernel_module
from ..obstacles import ObstacleSet
from .base import Deadline
from .single_obstacle import Detour, Side, shorter_side, side_detours

__all__ = ["SideChooser", "WorkBudget", "default_work_limit", "detours_between",
           "detours_and_links", "shift_detour"]

#: Picks one of the (right, left) detours given S and T; None when neither is feasible.
SideChooser = Callable[[np.ndarray, np.ndarray, Detour | None, Detour | None], Detour | None]


def default_work_limit(n_obstacles: int) -> int:
    """Detours allowed per query by default: generous, but linear in the obstacle count."""
    return 64 + 16 * n_obstacles


class WorkBudget:
    """Counts obstacle detours across one query and stops a query that would not end.

    Parameters
    ----------
    limit : int
        Detours allowed in the whole query.
    """

    __slots__ = ("limit", "used")

    def __init__(self, limit: int) -> None:
        self.limit = limit
        self.used = 0

    def spend(self) -> None:
        """Count one detour; raise :class:`PlanningFailure` past the limit."""
        self.used += 1
        if self.used > self.limit:
            raise PlanningFailure(f"work bound reached ({self.limit} obstacle detours)")


def shift_detour(
    points: np.ndarray, side: Side, s: np.ndarray, t: np.ndarray, alpha: float
) -> np.ndarray:
    """Move a detour's points by α away from the obstacle, perpendicular to S–T (paper rule).

    With S–T along +x this is the paper's "ordinate minus α" for a detour on the right and
    "plus α" on the left.

    Parameters
    ----------
    points : numpy.ndarray
        The detour's waypoints, shape (K, 2).
    side : Side
        Side of the directed S–T line the detour is on.
    s, t : numpy.ndarray
        The current S and T.
    alpha : float
        The safety threshold.

    Returns
    -------
    numpy.ndarray
        The shifted waypoints.
    """
    d = t - s
    norm = float(np.hypot(d[0], d[1]))
    left_normal = np.array([-d[1], d[0]]) / norm
    return points + (int(side) * alpha) * left_normal


def detours_between(
    s: np.ndarray,
    t: np.ndarray,
    obstacles: ObstacleSet,
    choose: SideChooser,
    deadline: Deadline,
    budget: WorkBudget,
    shift: float = 0.0,
) -> list[np.ndarray]:
    """Run the detour loop from ``s`` to ``t``; see :func:`detours_and_links` (its detours)."""
    return detours_and_links(s, t, obstacles, choose, deadline, budget, shift)[0]


def detours_and_links(
    s: np.ndarray,
    t: np.ndarray,
    obstacles: ObstacleSet,
    choose: SideChooser,
    deadline: Deadline,
    budget: WorkBudget,
    shift: float = 0.0,
) -> tuple[list[np.ndarray], list[bool] | None]:
    """Run the detour loop from ``s`` to ``t``; return the detours' waypoint arrays in order.

    Parameters
    ----------
    s, t : numpy.ndarray
        Start and target, shape (2,).
    obstacles : ObstacleSet
        Convex obstacles (``vertices`` set).
    choose : SideChooser
        How a side is chosen at each obstacle.
    deadline : Deadline
        Checked once per detour.
    budget : WorkBudget
        Shared by every loop of one query.
    shift : float
        With ``shift > 0`` each detour is moved by that much away from its obstacle (the
        paper's safety rule); 0 plans on the obstacles as given.

    Returns
    -------
    detours : list of numpy.ndarray
        One (K, 2) array per obstacle passed; empty when s–t is free.
    blocked_links : list of bool or None
        When the compiled loop ran and passed obstacles: whether each link from ``s``
        through the detours to ``t`` (``s`` to the first detour's first point, each
        detour's last point to the next one's first, the last one to ``t``) is blocked,
        exactly as ``obstacles.blocked_segments`` answers; None otherwise.

    Raises
    ------
    PlanningFailure
        When no side of an obstacle is feasible, or the loop revisits a state.
    """
    assert obstacles.vertices is not None
    if shift == 0.0 and choose is shorter_side:
        pack = obstacles.kernel_pack()
        if pack is not None and len(obstacles):
            # The deadline before and after: one call makes at most LOOP_MAX detours.
            deadline.check()
            compiled = _compiled_detours(s, t, pack, budget)
            if compiled is not None:
                deadline.check()
                return compiled[0], exact_links(s, t, compiled[0], compiled[1], obstacles)
    segments: list[np.ndarray] = []
    current = s
    seen: set[tuple[int, float, float]] = set()
    while True:
        deadline.check()
        index = obstacles.first_blocking(current, t)
        if index is None:
            return segments, None
        state = (index, float(current[0]), float(current[1]))
        if state in seen:
            raise PlanningFailure(f"detour loop cycles at {obstacles.name(index)}")
        seen.add(state)
        budget.spend()
        right, left = side_detours(current, t, obstacles.vertices[index])
        detour = choose(current, t, right, left)
        if detour is None:
            raise PlanningFailure(
                f"no side of {obstacles.name(index)} can be passed from "
                f"({current[0]:.6g}, {current[1]:.6g})"
            )
        points = detour.points
        if shift > 0.0:
            points = shift_detour(points, detour.side, current, t, shift)
        segments.append(points)
        current = points[-1]


def _compiled_detours(s: np.ndarray, t: np.ndarray, pack: Any, budget: WorkBudget
                      ) -> tuple[list[np.ndarray], np.ndarray] | None:
    """Run the loop in one compiled call (:func:`igpath.kernels.detours.detour_loop`).

    The same detours as the Python loop, and the certified states of their links (see
    :func:`detours_and_links`); None (the budget untouched) where the kernel hands the
    query back: the Python loop then decides, or raises the error that says why. The
    compiled loop does not look at the clock; it makes at most ``LOOP_MAX`` detours.
    """
    kernels = kernel_module("detours")
    code, points, ends, spent, links = kernels.detour_loop(
        float(s[0]), float(s[1]), float(t[0]), float(t[1]), budget.limit - budget.used, *pack)
    if code != kernels.LOOP_DONE:
        return None
    budget.used += int(spent)
    bounds = [0, *ends.tolist()]
    return [points[bounds[j]:bounds[j + 1]] for j in range(len(bounds) - 1)], links


def exact_links(s: np.ndarray, t: np.ndarray, detours: list[np.ndarray], states: np.ndarray,
                 obstacles: ObstacleSet) -> list[bool] | None:
    """Return which links are blocked, from the kernel's states; GEOS decides unsure ones.

    A list: a handful of links, for which Python's comparisons cost less than NumPy's.
    """
    if not detours:
        return None
    segments = kernel_module("segments")  # loaded already (the kernels ran)
    codes = states.tolist()
    blocked = [code == segments.BLOCKED for code in codes]
    for j, code in enumerate(codes):
        if code == segments.UNSURE:
            a = s if j == 0 else detours[j - 1][-1]
            b = t if j == len(detours) else detours[j][0]
            blocked[j] = len(obstacles.exact_blocking(a, b)) > 0
    return blocked
