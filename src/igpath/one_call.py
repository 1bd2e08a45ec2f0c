"""A plain query in one compiled call, where the planner offers one (``visgraph``).

:meth:`igpath.Environment.plan` asks :func:`plan_once` first when a query has no options
(the default model, no time limit, no comparison, no planner options) and its planner is
prepared. The answer is the one the front's steps give (the end-point checks, the query, the
path check: :mod:`igpath.kernels.vgquery` runs their kernels in order), or None: then the
steps run, and say why when something is wrong. With the kernels off, None.

A query made this way costs one dispatch of six arrays instead of three calls with ~80
arguments and the Python between them, which is most of a small map's query time once the
CPU caches are cold (as they are between other work).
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
from .planning.visgraph import _NO_PATH, VisibilityGraphPlanner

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
    if not kernel_switch.enabled():
        return None
    runner = env._one_call.get(method, _UNKNOWN)
    if runner is _UNKNOWN:
        planner = _prepared(env, method)
        if planner is None:  # not prepared yet: the steps prepare it (and check everything)
            return None
        runner = env._one_call[method] = OneCall.of(env.workspace, planner)
    if runner is None:
        return None
    s, g = plain_point(start), plain_point(goal)
    if s is None or g is None:
        return None
    return runner.plan(s, g, method)


_UNKNOWN: Any = object()


def _prepared(env: Any, method: str) -> Planner | None:
    """Return the planner ``env.plan(..., method)`` would use, if already prepared, else None."""
    key = options_key(method, _HULL, {})
    checked = None if key is None else env._checked.get(key)
    if checked is None:
        return None
    return env._planners.get((method, _HULL, checked[1]))


class OneCall:
    """A prepared planner's one-call query: the packed arguments and a pool of search states.

    Build with :meth:`of`.
    """

    __slots__ = ("constants", "nodes", "capacity", "states", "required", "kernel", "codes")

    def __init__(self, constants: tuple[np.ndarray, ...], nodes: int, required: float) -> None:
        vq = kernel_switch.kernel_module("vgquery")
        self.constants = constants
        self.nodes = nodes
        self.capacity = kernel_switch.kernel_module("vgsearch").capacity_for(nodes)
        self.states: list[tuple[np.ndarray, ...]] = []  # one per query at a time (threads)
        self.required = required
        self.kernel = vq.plan_query
        self.codes = (vq.DONE, vq.NO_PATH, vq.GROW)

    @classmethod
    def of(cls, ws: Workspace, planner: Planner) -> OneCall | None:
        """Return the one-call query of ``planner`` in ``ws``, or None when it has none.

        Only the built-in ``visgraph`` (not a subclass, which may answer differently) on
        convex covers, with obstacles, and the kernels on.
        """
        if type(planner) is not VisibilityGraphPlanner or planner.obstacle_model is not _HULL:
            return None
        reference, grown = ws.covers(_HULL), ws.grown_covers(_HULL)
        ref_pack, grown_pack = reference.kernel_pack(), grown.kernel_pack()
        if not len(grown) or ref_pack is None or grown_pack is None:
            return None  # the steps' own route (check_planned needs obstacles and packs)
        # The checker measures the clearance itself where check_planned lets it.
        measure = len(reference) <= _KERNEL_DISTANCE_UP_TO and reference.rings_are_vertices()
        graph, room = planner.compiled_graph()
        vq = kernel_switch.kernel_module("vgquery")
        constants = vq.query_constants(ws.origin.tolist(), ws.bounds, measure, room, graph,
                                       ref_pack, None if grown is reference else grown_pack)
        return cls(constants, len(graph[0]), ws.promised_clearance)

    def plan(self, start: np.ndarray, goal: np.ndarray, method: str) -> PlanResult | None:
        """Return the checked answer from ``start`` to ``goal`` (world, plain), or None."""
        (sx, sy), (gx, gy) = start.tolist(), goal.tolist()
        try:
            state = self.states.pop()
        except IndexError:
            state = kernel_switch.kernel_module("vgquery").state_arrays(self.nodes,
                                                                         self.capacity)
        t0 = time.perf_counter()
        code, world, length, clearance, expanded, checks = self.kernel(
            sx, sy, gx, gy, *self.constants, *state)
        seconds = time.perf_counter() - t0
        done, no_path, grow = self.codes
        if code == grow:  # the next query gets a bigger heap; this one takes the steps
            self.capacity = max(self.capacity, 2 * (len(state[2]) - self.nodes))
            return None
        self.states.append(state)
        stats = ({"seconds": seconds} if expanded < 0 else
                 {"expanded": expanded, "checks": checks, "seconds": seconds})
        if code == no_path:
            return plan_result(PlanStatus.NO_PATH, np.empty((0, 2)), math.inf, math.nan,
                               method, _NO_PATH, stats)
        # What check_planned accepts: a measured clearance, and the promise kept.
        if code != done or clearance < 0.0 or (
                self.required > 0 and clearance < self.required * (1 - CLEARANCE_TOLERANCE)):
            return None
        return plan_result(PlanStatus.SUCCESS, world, length, clearance, method, "", stats)

