"""The front: a workspace prepared once, planners cached, every query's end points and path checked.

:class:`Environment` is what users hold. It owns a :class:`~igpath.workspace.Workspace` (the
obstacles, frame, clearance, bounds) and does only the front's jobs: the planner cache, the
end-point checks, running a query under its deadline, the path checker, building the
:class:`~igpath.planning.base.PlanResult`, and the comparison with the exact optimum.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import time
import warnings
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from .endpoint_pair import resolve_endpoints
from .endpoints import Endpoint, join_ways, margin_notes, resolve_endpoint
from .errors import InvalidInputError, PlanningFailure, PlanningTimeout
from .geometry.coercion import two_numbers
from .geometry.inflation import DEFAULT_ARC_SEGMENTS
from .obstacles import ObstacleSet
from .one_call import plan_once
from .options import (
    DEFAULT_CLEARANCE,
    ObstacleModel,
    QueryOptions,
    Safety,
    convert_field,
    query_options,
)
from .planning.base import (
    Deadline,
    Planner,
    PlannerOutput,
    PlanResult,
    PlanStatus,
    optimal_length_of,
    options_key,
    plan_result,
    world_path,
)
from .planning.registry import exact_methods, planner_class
from .planning.simplify import drop_repeated
from .planning.validation import check_path, check_planned
from .workspace import Workspace, polygon_model

__all__ = ["Environment", "plan", "polygon_model", "optimal_length_of"]

_UNSET: Any = object()


def resolve_model(model: Any, obstacles: Any = _UNSET, *, stacklevel: int = 3) -> ObstacleModel:
    """Return the obstacle model from ``model=`` or its deprecated alias ``obstacles=``.

    Parameters
    ----------
    model : str or ObstacleModel
        The obstacle model (``"hull"`` or ``"polygon"``).
    obstacles : str or ObstacleModel, optional
        The old name of the same option; warns (DeprecationWarning) when given.
    stacklevel : int
        Where the warning points (the user's call).

    Returns
    -------
    ObstacleModel
    """
    if model is _UNSET and obstacles is _UNSET:
        return ObstacleModel.HULL  # the default (what converting it would give), at once
    if obstacles is not _UNSET:
        warnings.warn("the obstacles= option (the obstacle model) is renamed model=; "
                      "obstacles= will be removed in the next release",
                      DeprecationWarning, stacklevel=stacklevel)
        if model is not _UNSET and model != obstacles:
            raise InvalidInputError("model: give model= or its old name obstacles=, not both")
        return convert_field(QueryOptions, "model", obstacles, label="obstacles")
    return convert_field(QueryOptions, "model", ObstacleModel.HULL if model is _UNSET else model)


class Environment:
    """Obstacles prepared for planning: checked now, each obstacle model built on first use.

    Parameters
    ----------
    obstacles : iterable
        Point sequences, (N, 2) arrays, or Shapely (Multi)Polygons, in any winding; concave
        or self-intersecting ones are replaced by their convex cover (the paper's model).
    clearance : float
        The safety threshold α (the paper uses 0.5), in the obstacles' units.
    safety : {"inflate", "paper"}
        ``inflate`` grows every obstacle by α so every path keeps at least α from every
        obstacle; ``paper`` applies the paper's shift of detour points and reports the
        clearance achieved.
    bounds : sequence of 4 floats, optional
        ``[xmin, ymin, xmax, ymax]`` of the flight area: start and goal must lie inside, and
        grid planners search it.
    arc_segments : int
        Segments per quarter circle in an inflated obstacle's rounded corners.

    Attributes
    ----------
    workspace : Workspace
        The prepared obstacles, frame, clearance and bounds (immutable).

    Examples
    --------
    >>> import igpath
    >>> env = igpath.Environment([[(2, -1), (4, -1), (4, 1), (2, 1)]], clearance=0.0)
    >>> res = env.plan((0, 0), (6, 0))
    >>> res.status.name, round(res.length, 4)
    ('SUCCESS', 6.4721)
    """

    def __init__(
        self,
        obstacles: Iterable[Any] = (),
        *,
        clearance: float = DEFAULT_CLEARANCE,
        safety: str | Safety = Safety.INFLATE,
        bounds: Sequence[float] | None = None,
        arc_segments: int = DEFAULT_ARC_SEGMENTS,
    ) -> None:
        self.workspace = Workspace(obstacles, clearance=clearance, safety=safety, bounds=bounds,
                                   arc_segments=arc_segments)
        self._planners: dict[tuple, Planner] = {}
        self._checked: dict[tuple, tuple[type[Planner], Any]] = {}
        self._one_call: dict[str, Any] = {}  # per method: its one-call query (or None)

    # -- the workspace, read through -------------------------------------------------------
    @property
    def clearance(self) -> float:
        """The safety threshold α."""
        return self.workspace.clearance

    @property
    def safety(self) -> Safety:
        """How α is applied."""
        return self.workspace.safety

    @property
    def bounds(self) -> tuple[float, float, float, float] | None:
        """The flight area ``(xmin, ymin, xmax, ymax)``, or None."""
        return self.workspace.bounds

    @property
    def origin(self) -> np.ndarray:
        """The local frame's origin (world coordinates)."""
        return self.workspace.origin

    @property
    def input_count(self) -> int:
        """How many input obstacles there are."""
        return self.workspace.input_count

    @property
    def input_polygons(self) -> tuple:
        """The obstacles as given."""
        return self.workspace.input_polygons

    @property
    def convex_covers(self) -> list[np.ndarray]:
        """Convex covers of the inputs (merged where they touch), counter-clockwise, world."""
        return self._world(self.workspace.covers())

    @property
    def grown_covers(self) -> list[np.ndarray]:
        """What the planners avoid: the convex covers, grown by α in ``inflate`` mode, world."""
        return self._world(self.workspace.grown_covers())

    #: The convex covers (the name the README's paper table uses): :attr:`convex_covers`.
    obstacles = convex_covers
    #: The grown covers, by their older name: :attr:`grown_covers`.
    covers = grown_covers

    @property
    def merged(self) -> list[tuple[int, ...]]:
        """Groups of input obstacle indices that were merged into one cover."""
        return self.workspace.merged

    def _world(self, obstacles: ObstacleSet) -> list[np.ndarray]:
        assert obstacles.vertices is not None
        return [v + self.workspace.origin for v in obstacles.vertices]

    def planning_obstacles(self, model: ObstacleModel = ObstacleModel.HULL) -> ObstacleSet:
        """Return the grown covers of ``model`` (local frame): see ``Workspace.grown_covers``."""
        return self.workspace.grown_covers(model)

    def reference_obstacles(self, model: ObstacleModel = ObstacleModel.HULL) -> ObstacleSet:
        """Return the covers of ``model`` (local frame), not grown: see ``Workspace.covers``."""
        return self.workspace.covers(model)

    def to_local(self, point: np.ndarray) -> np.ndarray:
        """World coordinates → the local planning frame."""
        return self.workspace.to_local(point)

    def to_world(self, points: np.ndarray) -> np.ndarray:
        """Convert the local planning frame to world coordinates."""
        return self.workspace.to_world(points)

    # -- queries -------------------------------------------------------------------------------
    def check_endpoint(self, point: Any, what: str,
                       model: ObstacleModel = ObstacleModel.HULL) -> np.ndarray:
        """Return ``point`` as an array, or raise unless it is free: a start needing no way out.

        Parameters
        ----------
        point : array_like
            The point, world coordinates.
        what : str
            ``"start"`` or ``"goal"``, for the message.
        model : ObstacleModel
            The obstacle model it must lie outside of.

        Returns
        -------
        numpy.ndarray
            The point, shape (2,).

        Raises
        ------
        InvalidInputError
            If it is not a finite 2-D point, lies outside the bounds, or lies inside an
            obstacle or its clearance zone (on the boundary is allowed). :meth:`plan` accepts
            a point in a clearance zone and leaves it by the shortest way (:meth:`endpoint`).
        """
        return resolve_endpoint(self.workspace, point, what, model, margin=False).point

    def endpoint(self, point: Any, what: str,
                 model: ObstacleModel = ObstacleModel.HULL) -> Endpoint:
        """Return a start or goal as :meth:`plan` takes it: checked, with its way out of a margin.

        See :func:`igpath.endpoints.resolve_endpoint` (parameters as :meth:`check_endpoint`).
        ``way`` (local frame) is the shortest way to just outside every grown cover that
        enters no obstacle; a single row when the point is free.
        """
        return resolve_endpoint(self.workspace, point, what, model)

    def planner(self, method: str = "igp", *, model: str | ObstacleModel = _UNSET,
                obstacles: str | ObstacleModel = _UNSET, **options: Any) -> Planner:
        """Return the prepared planner for ``method`` and options (built once, then reused).

        Parameters
        ----------
        method : str
            A registered method name (see :func:`igpath.available_methods`).
        model : {"hull", "polygon"}
            The obstacle model (default ``hull``).
        obstacles : {"hull", "polygon"}
            Deprecated name of ``model``.
        **options
            The planner's options.

        Returns
        -------
        Planner

        Raises
        ------
        InvalidInputError
            On an unknown method, an obstacle model it does not support, a workspace
            without the bounds it needs, or a bad option.
        PlanningFailure
            When the planner cannot be prepared for this workspace (e.g. too big).
        """
        chosen = resolve_model(model, obstacles)
        cls, parsed = self._planner_spec(method, chosen, options)
        return self._prepared(cls, method, chosen, parsed)

    def _planner_spec(self, method: str, model: ObstacleModel, options: dict[str, Any]
                      ) -> tuple[type[Planner], Any]:
        """Check the method, its capabilities against the query, and its options.

        Many queries repeat the same options: a checked set is remembered, keyed by each
        value's type as well (1 == True, but only True is a flag).
        """
        key = options_key(method, model, options)
        if key is not None and key in self._checked:
            return self._checked[key]
        cls = planner_class(method)
        cls.check_model(model)
        if cls.capabilities.needs_bounds and self.workspace.bounds is None:
            raise InvalidInputError(f"bounds: method {method!r} needs the flight area's bounds")
        checked = cls, cls.parse_options(options)
        if key is not None and len(self._checked) < _MEMO_SIZE:
            self._checked[key] = checked
        return checked

    def _prepared(self, cls: type[Planner], method: str, model: ObstacleModel,
                  options: Any) -> Planner:
        key = (method, model, options)
        if key not in self._planners:
            self._planners[key] = cls(self.workspace, model, options)
        return self._planners[key]

    def plan(
        self,
        start: Any,
        goal: Any,
        method: str = "igp",
        *,
        model: str | ObstacleModel = _UNSET,
        obstacles: str | ObstacleModel = _UNSET,
        time_limit: float | None = None,
        compare: bool = False,
        **options: Any,
    ) -> PlanResult:
        """Plan a checked path from ``start`` to ``goal``.

        Parameters
        ----------
        start, goal : array_like
            (x, y) points outside every obstacle. One inside an obstacle's clearance zone
            (in ``inflate`` mode) is left by the shortest way that enters no obstacle (the
            goal reached by it): those legs keep less than the clearance, which is measured
            and noted in ``message`` and ``stats`` (``reduced_clearance_start``/``_goal``).
        method : str
            ``"igp"`` (the paper's planner), ``"traditional"``, or another registered method.
        model : {"hull", "polygon"}
            The obstacle model (``polygon`` only for methods that support it).
        obstacles : {"hull", "polygon"}
            Deprecated name of ``model`` (warns).
        time_limit : float, optional
            Seconds allowed; past it the result is TIMEOUT.
        compare : bool
            Also compute the exact shortest length on the same obstacles (the first
            registered exact planner, ``visgraph``) and report it as ``optimal_length``
            (see ``PlanResult.ratio_to_optimal``).
        **options
            The method's options, e.g. ``shortcut=False`` for ``igp``.

        Returns
        -------
        PlanResult
            Every SUCCESS path has been checked: it starts at ``start``, ends at ``goal``,
            enters no obstacle and keeps the clearance promised. A planner that cannot be
            prepared for this workspace gives FAILED with the reason.

        Raises
        ------
        InvalidInputError
            On a bad start, goal, method, option or time limit.
        """
        if not options and time_limit is None and compare is False and model is obstacles is \
                _UNSET and (done := plan_once(self, start, goal, method)) is not None:
            return done  # a plain query, answered in one compiled call
        if (options or not (two_numbers(start) and two_numbers(goal))) \
                and _threed().wants_3d(start, goal, (), options):
            return _threed().plan_in_environment(self, start, goal, method, model=model,
                                              obstacles=obstacles, time_limit=time_limit,
                                              compare=compare, **options)
        chosen = resolve_model(model, obstacles)
        query = query_options(chosen, time_limit, compare)
        s, g = resolve_endpoints(self.workspace, start, goal, chosen)
        # Checked before preparing, which can take seconds (a visibility graph, a grid).
        cls, parsed = self._planner_spec(method, chosen, options)
        result = self._run(cls, method, parsed, s, g, query)
        if not query.compare:
            return result
        if cls.capabilities.exact:
            exact: PlanResult | None = result
        else:
            exact = None
            for reference in exact_methods(chosen):  # the next where one cannot be prepared
                exact = self.plan(s.point, g.point, reference, model=chosen,
                                  time_limit=query.time_limit)
                if exact.status is not PlanStatus.FAILED:
                    break
        optimum = None if exact is None else optimal_length_of(exact)
        return dataclasses.replace(result, optimal_length=optimum)

    def _run(self, cls: type[Planner], method: str, options: Any, start: Endpoint,
             goal: Endpoint, query: QueryOptions) -> PlanResult:
        """Prepare (or reuse) the planner, run the query under its deadline, check the answer.

        The planner goes from the start's free point to the goal's (the end points
        themselves, unless they lie in a clearance margin).
        """
        t0 = time.perf_counter()
        try:
            planner = self._prepared(cls, method, query.model, options)
            t0 = time.perf_counter()  # preparing is not part of the query's time
            a, b = start.free, goal.free
            if a[0] == b[0] and a[1] == b[1]:
                out = PlannerOutput(PlanStatus.SUCCESS, np.vstack([a, b]))
            else:
                out = planner.query(a, b, Deadline(query.time_limit))
        except (PlanningTimeout, PlanningFailure) as exc:
            status = PlanStatus.TIMEOUT if isinstance(exc, PlanningTimeout) else PlanStatus.FAILED
            return _empty_result(status, method, str(exc),
                                 {**exc.stats, "seconds": time.perf_counter() - t0})
        return self._finish(out, start, goal, method, query.model, time.perf_counter() - t0)

    def _finish(self, out: PlannerOutput, start: Endpoint, goal: Endpoint, method: str,
                model: ObstacleModel, seconds: float) -> PlanResult:
        """Check a planner's output and turn it into a PlanResult (world coordinates)."""
        ws = self.workspace
        stats = {**out.stats, "seconds": seconds}
        if out.status is not PlanStatus.SUCCESS:
            return _empty_result(out.status, method, out.message or "no path", stats)
        if out.path is None:
            return _empty_result(PlanStatus.FAILED, method, "planner returned no path", stats)
        local = np.asarray(out.path, dtype=np.float64)
        fast = None if len(start.way) > 1 or len(goal.way) > 1 else check_planned(
            local, start.local, goal.local, ws.grown_covers(model), ws.covers(model),
            ws.promised_clearance, ws.origin, start.point, goal.point)  # usually one call
        if fast is not None:  # passed (else the steps below say why)
            return plan_result(PlanStatus.SUCCESS, fast[1], fast[2], fast[0], method,
                               out.message or "", stats)
        if local.ndim == 2 and local.shape[1] == 2 and len(local) >= 2:
            # Repeated waypoints dropped (a copy); the end points are checked, not patched.
            local = drop_repeated(local)
        local, legs = join_ways(start, local, goal)
        verdict = check_path(
            local, start.local, goal.local, ws.grown_covers(model), ws.covers(model),
            ws.promised_clearance, ws.origin, margin_legs=legs,
        )
        if not verdict.ok:
            return _empty_result(PlanStatus.FAILED, method,
                                 f"invalid path rejected: {verdict.reason}", stats)
        world, length = world_path(local, ws.origin, start.point, goal.point)
        notes = [out.message] if out.message else []
        if legs is not None:  # an end point in a margin (None: neither is)
            margin_notes(start, goal, verdict, ws.clearance, notes, stats)
        return plan_result(PlanStatus.SUCCESS, world, length, verdict.min_clearance, method,
                           "; ".join(notes), stats)


@functools.cache
def _threed() -> Any:
    """Return :mod:`igpath.threed.front`, imported on first use (it imports this module)."""
    from .threed import front

    return front


# Distinct option sets remembered per environment (a sweep may try many).
_MEMO_SIZE = 256


def _empty_result(status: PlanStatus, method: str, message: str, stats: dict) -> PlanResult:
    return plan_result(status, np.empty((0, 2)), math.inf, math.nan, method, message, stats)


def plan(
    start: Any,
    goal: Any,
    obstacles: Iterable[Any] = (),
    method: str = "igp",
    *,
    clearance: float = DEFAULT_CLEARANCE,
    safety: str | Safety = Safety.INFLATE,
    bounds: Sequence[float] | None = None,
    model: str | ObstacleModel = ObstacleModel.HULL,
    **options: Any,
) -> PlanResult:
    """Plan one query without keeping the environment (see :class:`Environment`).

    Parameters
    ----------
    start, goal : array_like
        (x, y) points.
    obstacles : iterable
        The obstacles, as :class:`Environment` takes them.
    method : str
        The planner.
    clearance : float
        The safety threshold α.
    safety : {"inflate", "paper"}
        How α is applied.
    bounds : sequence of 4 floats, optional
        The flight area.
    model : {"hull", "polygon"}
        The obstacle model.
    **options
        Passed to :meth:`Environment.plan` (``time_limit``, ``compare``, the method's
        options).

    Returns
    -------
    PlanResult

    Examples
    --------
    >>> import igpath
    >>> res = igpath.plan((0, 0), (10, 0), [[(4, -1), (6, -1), (6, 1), (4, 1)]], clearance=0)
    >>> res.path.tolist()
    [[0.0, 0.0], [4.0, -1.0], [6.0, -1.0], [10.0, 0.0]]
    """
    from .threed.front import plan_3d, wants_3d  # lazy: threed imports this module

    if wants_3d(start, goal, obstacles, options):
        return plan_3d(start, goal, obstacles, method, clearance=clearance, safety=safety,
                       bounds=bounds, model=model, **options)
    env = Environment(obstacles, clearance=clearance, safety=safety, bounds=bounds)
    return env.plan(start, goal, method, model=model, **options)
