"""A plain query in one compiled call, for the built-in ``visgraph`` and ``igp``.

:meth:`igpath.Environment.plan` asks :func:`plan_once` first when a query has no options
(the default model, no time limit, no comparison, no planner options) and its planner is
prepared. The answer is the one the front's steps give (the end-point checks, the query, the
path check: :mod:`igpath.kernels.onecall` runs their kernels in order), or None: then the
steps run, and say why when something is wrong. With the kernels off, None.

A query made this way costs one dispatch of three arrays (six for visgraph, with its search
state) instead of three calls with ~60-80 arguments and the Python between them, which is
most of a small map's query time once the CPU caches are cold (as between other work).
"""

from __future__ import annotations

import math
import time
from typing import TYPE_CHECKING, Any

import numpy as np

from .geometry.coercion import plain_point
from .kernels import switch as kernel_switch  # light: numba is imported only when used
from .options import ObstacleModel
from .planning.base import PlanResult, PlanStatus, options_key, plan_result
from .planning.validation import _KERNEL_DISTANCE_UP_TO, CLEARANCE_TOLERANCE

if TYPE_CHECKING:
    from .planning.base import Planner
    from .workspace import Workspace

__all__ = ["plan_once", "OneCall"]

_HULL = ObstacleModel.HULL


def plan_once(env: Any, start: Any, goal: Any, method: str) -> PlanResult | None:
    """Return ``env.plan(start, goal, method)`` made in one compiled call, or None.

    Parameters
    ----------
    env : Environment
        The environment (its planner cache, and its per-method :class:`OneCall`); not
        imported here, which :mod:`igpath.environment` imports.
    start, goal : object
        The end points as given.
    method : str
        The method as given.

    Returns
    -------
    PlanResult or None
        What :meth:`igpath.Environment.plan` returns (``stats["seconds"]`` is the one call's
        time), or None when the steps must answer: the kernels off, the planner not prepared
        yet or without a compiled route, end points that are not two plain numbers, or a
        step that leaves the compiled route.
    """
    if not kernel_switch.enabled() or type(method) is not str:  # (a bad one: the steps say so)
        return None
    runner = env._one_call.get(method, _UNKNOWN)
    if runner is _UNKNOWN:
        planner = _prepared(env, method)
        if planner is None:  # not prepared yet: the steps prepare it (and check everything)
            return None
        runner = env._one_call[method] = OneCall.of(env.workspace, planner)
    if runner is None or not runner.worth_it:
        return None
    s, g = plain_point(start), plain_point(goal)
    if s is None or g is None:
        return None
    return runner.plan(s, g, method)


_UNKNOWN: Any = object()
# Queries a one-call route may hand back to the steps before its rate of doing so counts.
_HANDED_BACK_GRACE = 32
# visgraph's route copies the graph (16 bytes a directed edge): not past this many edges,
# where the search's own work dwarfs what the one call saves.
MAX_COPIED_EDGES = 1 << 20


def _prepared(env: Any, method: str) -> Planner | None:
    """Return the planner ``env.plan(..., method)`` would use, if already prepared, else None."""
    key = options_key(method, _HULL, {})
    checked = None if key is None else env._checked.get(key)
    if checked is None:
        return None
    return env._planners.get((method, _HULL, checked[1]))


class OneCall:
    """A prepared planner's one-call query: its packed arguments (and visgraph's states).

    Build with :meth:`of`.
    """

    __slots__ = ("kernel", "constants", "nodes", "capacity", "states", "required", "tries",
                 "handed_back")

    def __init__(self, kernel: Any, constants: tuple[np.ndarray, ...], nodes: int | None,
                 required: float) -> None:
        self.kernel = kernel
        self.constants = constants
        self.nodes = nodes  # visgraph's graph nodes; None for igp (no search state)
        self.capacity = (0 if nodes is None else
                         kernel_switch.kernel_module("vgsearch").capacity_for(nodes))
        self.states: list[tuple[np.ndarray, ...]] = []  # one per query at a time (threads)
        self.required = required  # the clearance promised (check_planned's test)
        self.tries = self.handed_back = 0  # queries asked, and those the steps answered

    @property
    def worth_it(self) -> bool:
        """False once most queries went back to the steps (then the call only adds work).

        igp hands back every query whose detours leave a link to re-plan, which on large
        maps is most of them. The answer is the same either way; only the time differs.
        """
        return self.handed_back <= _HANDED_BACK_GRACE or 2 * self.handed_back <= self.tries

    @classmethod
    def of(cls, ws: Workspace, planner: Planner) -> OneCall | None:
        """Return the one-call query of ``planner`` in ``ws``, or None when it has none.

        Only the built-in ``visgraph`` and ``igp`` (not subclasses, which may answer
        differently) on convex covers, with obstacles, igp without the paper's shift.
        """
        # Imported here: importing the planners registers them, and their order is the
        # registry's (the order error messages list the methods in).
        from .planning.detour_loop import default_work_limit
        from .planning.igp import IGPPlanner
        from .planning.visgraph import VisibilityGraphPlanner

        kind = type(planner)
        if kind not in (VisibilityGraphPlanner, IGPPlanner) or planner.obstacle_model \
                is not _HULL or (kind is IGPPlanner and planner._shift != 0.0):
            return None
        reference, grown = ws.covers(_HULL), ws.grown_covers(_HULL)
        ref_pack, grown_pack = reference.kernel_pack(), grown.kernel_pack()
        if not len(grown) or ref_pack is None or grown_pack is None:
            return None  # the steps' own route (check_planned needs obstacles and packs)
        # The checker measures the clearance itself where check_planned lets it.
        measure = len(reference) <= _KERNEL_DISTANCE_UP_TO and reference.rings_are_vertices()
        fixed = (ws.origin.tolist(), ws.bounds, measure, ref_pack,
                 None if grown is reference else grown_pack)
        oc = _onecall()
        if kind is IGPPlanner:
            budget = planner.work_limit or default_work_limit(len(grown))
            constants = oc.query_constants(*fixed, budget=budget, replan=planner.replan,
                                           shortcut=planner.shortcut)
            return cls(oc.plan_igp, constants, None, ws.promised_clearance)
        graph, room = planner.compiled_graph()
        if len(graph[4]) > MAX_COPIED_EDGES:
            return None
        constants = oc.query_constants(*fixed, graph=graph, room=room)
        return cls(oc.plan_visgraph, constants, len(graph[0]), ws.promised_clearance)

    def plan(self, start: np.ndarray, goal: np.ndarray, method: str) -> PlanResult | None:
        """Return the checked answer from ``start`` to ``goal`` (world, plain), or None."""
        (sx, sy), (gx, gy) = start.tolist(), goal.tolist()
        oc = _onecall()
        state: tuple[np.ndarray, ...] = ()
        if self.nodes is not None:
            try:
                state = self.states.pop()
            except IndexError:
                state = oc.state_arrays(self.nodes, self.capacity)
        t0 = time.perf_counter()
        code, world, length, clearance, first, second = self.kernel(
            sx, sy, gx, gy, *self.constants, *state)
        seconds = time.perf_counter() - t0
        self.tries += 1
        if code == oc.FALLBACK:
            self.handed_back += 1
        if code == oc.GROW:  # the next query gets a bigger heap; this one takes the steps
            self.capacity = max(self.capacity, 2 * (len(state[2]) - self.nodes))
            return None
        if state:
            self.states.append(state)
        if first < 0:  # the end points coincide: the front's straight answer, no counters
            stats = {"seconds": seconds}
        elif self.nodes is None:  # what IGPPlanner.query counts
            stats = {"replans": 0, "leg_rounds": 0, "iterations": first,
                     "waypoints_before_shortcut": second, "seconds": seconds}
        else:
            stats = {"expanded": first, "checks": second, "seconds": seconds}
        if code == oc.NO_PATH:
            from .planning.visgraph import _NO_PATH  # (see of)

            return plan_result(PlanStatus.NO_PATH, np.empty((0, 2)), math.inf, math.nan,
                               method, _NO_PATH, stats)
        # What check_planned accepts: a measured clearance, and the promise kept.
        if code != oc.DONE or clearance < 0.0 or (
                self.required > 0 and clearance < self.required * (1 - CLEARANCE_TOLERANCE)):
            return None
        return plan_result(PlanStatus.SUCCESS, world, length, clearance, method, "", stats)


def _onecall() -> Any:
    """Return :mod:`igpath.kernels.onecall`, imported on first use (it imports numba)."""
    return kernel_switch.kernel_module("onecall")
