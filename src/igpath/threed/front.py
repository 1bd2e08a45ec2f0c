"""The 3-D front: prisms prepared once, 3-D queries checked before they are answered.

``igpath.plan`` and ``igpath.Environment.plan`` hand a query here when its start or goal is
(x, y, z), or when a 3-D option (``band``, ``vertical_clearance``, ``climb_cost``,
``descent_cost``) or a :class:`~igpath.Prism` is given; 2-D calls never reach this module.
"""

from __future__ import annotations

import math
import time
import weakref
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InvalidInputError, PlanningFailure, PlanningTimeout
from ..geometry.inflation import DEFAULT_ARC_SEGMENTS
from ..options import (
    DEFAULT_CLEARANCE,
    ObstacleModel,
    OptionsBase,
    QueryOptions,
    Safety,
    check_choice,
    convert_field,
    option,
    parse_option,
)
from ..planning.base import Deadline, PlanResult, PlanStatus
from ..planning.registry import available_methods, planner_class
from ..workspace import as_bounds
from .cruise import plan_single_level
from .ends import End3D, margin_note_3d, resolve_end, way_clearance
from .layered import LayeredPlanner
from .model import PrismModel, as_band
from .prism import Prism, as_prisms
from .validation import check_path_3d

if TYPE_CHECKING:
    from ..environment import Environment

__all__ = ["Environment3D", "CostOptions", "plan_3d", "wants_3d", "plan_in_environment",
           "LAYERED"]

#: The method name of the layered planner (every 2-D method name plans at one cruise level).
LAYERED = "layered"
#: Options that only a 3-D query takes.
_OPTIONS_3D = ("band", "vertical_clearance", "climb_cost", "descent_cost")


def _is_3d_point(value: Any) -> bool:
    if type(value) is tuple or type(value) is list:
        if len(value) != 3:  # np.shape's first axis: never (3,); asked on every 2-D query
            return False
    elif type(value) is np.ndarray:
        return value.shape == (3,)
    try:
        return np.shape(value) == (3,)
    except (ValueError, TypeError):  # ragged input: not a point; the 2-D checks name it
        return False


def wants_3d(start: Any, goal: Any, obstacles: Any, options: dict[str, Any]) -> bool:
    """Return True if a query is a 3-D one (see the module docstring).

    A 3-D start or goal makes it one; so does a 3-D option or a Prism among the obstacles.
    """
    if _is_3d_point(start) or _is_3d_point(goal) or any(k in options for k in _OPTIONS_3D):
        return True
    return isinstance(obstacles, list | tuple) and any(isinstance(o, Prism) for o in obstacles)


@dataclass(frozen=True)
class CostOptions(OptionsBase):
    """What a unit of altitude change costs, against a unit of horizontal distance."""

    climb_cost: float = option(1.0, "number", minimum=0.0, doc="cost per unit climbed")
    descent_cost: float = option(1.0, "number", minimum=0.0, doc="cost per unit descended")


def _check_dimensions(start: Any, goal: Any) -> None:
    """Refuse a 3-D end point paired with a 2-D one, naming the 3-D one (as 2-D calls do)."""
    for what, value, other, other_value in (("start", start, "goal", goal),
                                            ("goal", goal, "start", start)):
        if _is_3d_point(value) and _is_2d_point(other_value):
            raise InvalidInputError(
                f"{what}: shape (3,), a 3-D point, but the {other} is a 2-D point (x, y); "
                "give both as (x, y, z) for a 3-D plan, or both as (x, y)")


def _is_2d_point(value: Any) -> bool:
    try:
        return np.shape(value) == (2,)
    except (ValueError, TypeError):
        return False


class Environment3D:
    """Prisms in a flight band, prepared once for many 3-D queries.

    Parameters
    ----------
    prisms : iterable
        :class:`~igpath.Prism` objects, ``(footprint, bottom, top)`` triples, or plain 2-D
        obstacles (prisms of unlimited height).
    band : (float, float), optional
        The flight band ``(lo, hi)``; ``±inf`` allowed; default unlimited.
    clearance : float
        The horizontal clearance α (as in 2-D).
    vertical_clearance : float, optional
        The vertical clearance β; default α.
    bounds : sequence of 4 floats, optional
        The flight area in plan view, ``[xmin, ymin, xmax, ymax]``.
    arc_segments : int
        Segments per quarter circle of a grown corner.

    Examples
    --------
    >>> import igpath
    >>> wall = igpath.Prism([(4, -50), (6, -50), (6, 50), (4, 50)], top=10)  # from the ground
    >>> env = igpath.Environment3D([wall], band=(0, 100), clearance=0)
    >>> res = env.plan((0, 0, 5), (10, 0, 5))
    >>> res.path.tolist()
    [[0.0, 0.0, 5.0], [0.0, 0.0, 10.0], [10.0, 0.0, 10.0], [10.0, 0.0, 5.0]]
    >>> res.cost, res.climb, res.descent, res.length
    (20.0, 5.0, 5.0, 20.0)
    """

    def __init__(self, prisms: Iterable[Any] = (), *, band: Sequence[float] | None = None,
                 clearance: float = DEFAULT_CLEARANCE,
                 vertical_clearance: float | None = None,
                 bounds: Sequence[float] | None = None,
                 arc_segments: int = DEFAULT_ARC_SEGMENTS) -> None:
        self.model = PrismModel(as_prisms(prisms), as_band(band), clearance, vertical_clearance,
                                as_bounds(bounds), arc_segments)
        self._layered: dict[tuple, LayeredPlanner] = {}

    @property
    def prisms(self) -> list[Prism]:
        """The prisms, as given (plain obstacles as unlimited prisms)."""
        return self.model.prisms

    @property
    def band(self) -> tuple[float, float]:
        """The flight band ``(lo, hi)``."""
        return self.model.band

    def layered_planner(self, model: ObstacleModel = ObstacleModel.HULL,
                        **options: Any) -> LayeredPlanner:
        """Return the layered planner for this obstacle model and options (graphs kept).

        It takes ``visgraph``'s options (``memory_limit_mb``).
        """
        from ..planning.visgraph import VisibilityGraphPlanner

        parsed = VisibilityGraphPlanner.Options.from_mapping(options, owner=f"method {LAYERED!r}")
        key = (model, parsed)
        if key not in self._layered:
            self._layered[key] = LayeredPlanner(self.model, parsed, model)
        return self._layered[key]

    def check_settings(self, method: str = LAYERED,
                       model: str | ObstacleModel = ObstacleModel.HULL, *,
                       climb_cost: float = 1.0, descent_cost: float = 1.0, **options: Any
                       ) -> tuple[ObstacleModel, CostOptions, LayeredPlanner | None]:
        """Check a query's method, model, costs and options as :meth:`plan` does.

        Returns
        -------
        ObstacleModel, CostOptions, LayeredPlanner or None
            The model, the costs, and the layered planner (None for a single-level method).

        Raises
        ------
        InvalidInputError
            Naming the setting at fault.
        """
        check_choice("method", method, [LAYERED, *available_methods()])
        costs = CostOptions(climb_cost=climb_cost, descent_cost=descent_cost)
        chosen = convert_field(QueryOptions, "model", model)
        if method == LAYERED:
            return chosen, costs, self.layered_planner(chosen, **options)
        cls = planner_class(method)
        cls.parse_options(options)
        cls.check_model(chosen)
        return chosen, costs, None

    def plan(self, start: Any, goal: Any, method: str = LAYERED, *, climb_cost: float = 1.0,
             descent_cost: float = 1.0, time_limit: float | None = None,
             model: str | ObstacleModel = ObstacleModel.HULL, **options: Any) -> PlanResult:
        """Plan a checked 3-D path from ``start`` to ``goal``.

        Parameters
        ----------
        start, goal : array_like
            (x, y, z) points in the band, outside every prism. One within a prism's clearance
            (horizontally or vertically) is left by the shortest way that enters no prism
            (the goal reached by it, see :mod:`igpath.threed.ends`): those legs keep less
            than the clearance, which is measured and noted in ``message`` and ``stats``
            (``reduced_clearance_start``/``_goal``: (horizontal, vertical)).
        method : str
            ``"layered"``: the layered planner (the cheapest route in the model). Any 2-D
            method (``"igp"``, ``"visgraph"``, ...): the best single cruise level flown with
            that method.
        climb_cost, descent_cost : float
            Cost per unit of climb and of descent (>= 0).
        time_limit : float, optional
            Seconds allowed; past it the result is TIMEOUT.
        model : {"hull", "polygon"}
            The footprints' model: ``hull`` (default), each footprint's convex cover (the
            paper's model); ``polygon``, the real footprints (concave, holes free). A 2-D
            method must support it (``visgraph``, ``polyanya``).
        **options
            ``memory_limit_mb`` for ``layered``; the 2-D method's options otherwise.

        Returns
        -------
        PlanResult
            ``path`` is (N, 3); ``length`` the 3-D length; ``cost``, ``climb``, ``descent``.
            Every SUCCESS path has passed :func:`~igpath.threed.validation.check_path_3d`.
        """
        _check_dimensions(start, goal)
        chosen, costs, planner = self.check_settings(method, model, climb_cost=climb_cost,
                                                     descent_cost=descent_cost, **options)
        climb_cost, descent_cost = costs.climb_cost, costs.descent_cost
        time_limit = convert_field(QueryOptions, "time_limit", time_limit)
        s_end = resolve_end(self.model, start, "start", chosen)
        g_end = resolve_end(self.model, goal, "goal", chosen)
        s, g = s_end.free, g_end.free
        t0 = time.perf_counter()
        deadline = Deadline(time_limit)
        status, path, message, stats = PlanStatus.SUCCESS, None, "", {}
        try:
            if np.array_equal(s, g):
                path = np.vstack([s, g])
            elif method == LAYERED:
                path, stats = planner.query(s, g, climb_cost, descent_cost, deadline)
                if path is None:
                    status, message = PlanStatus.NO_PATH, "no route in the layered model"
            else:
                path, status, message, stats = plan_single_level(
                    self.model, s, g, method, climb_cost, descent_cost, deadline, options,
                    chosen)
        except PlanningTimeout as exc:
            status, path, message, stats = PlanStatus.TIMEOUT, None, str(exc), exc.stats
        except PlanningFailure as exc:
            status, path, message, stats = PlanStatus.FAILED, None, str(exc), exc.stats
        stats = dict(stats, seconds=time.perf_counter() - t0)
        return self._finish(path, status, message, stats, (s_end, g_end), method,
                            (climb_cost, descent_cost), chosen)

    def _finish(self, path: np.ndarray | None, status: PlanStatus, message: str, stats: dict,
                ends: tuple[End3D, End3D], method: str, costs: tuple[float, float],
                model: ObstacleModel) -> PlanResult:
        """Join the ways out of the margins, check the route and turn it into a PlanResult."""
        if status is not PlanStatus.SUCCESS or path is None:
            failed = PlanStatus.FAILED if status is PlanStatus.SUCCESS else status
            return _empty_result(failed, method, message or "planner returned no path", stats)
        start, goal = ends
        path = _joined(start, path, goal)
        verdict = check_path_3d(path, start.point, goal.point, self.model, model,
                                start_way=start.way if start.in_margin else None,
                                goal_way=goal.way if goal.in_margin else None)
        if not verdict.ok:
            return _empty_result(PlanStatus.FAILED, method,
                                 f"invalid path rejected: {verdict.reason}", stats)
        legs = np.diff(path, axis=0)
        horizontal = float(np.hypot(legs[:, 0], legs[:, 1]).sum())
        climb = float(np.clip(legs[:, 2], 0, None).sum())
        descent = float(np.clip(-legs[:, 2], 0, None).sum())
        cost = horizontal + costs[0] * climb + costs[1] * descent
        notes = [message] if message else []
        for end in ends:
            if end.in_margin:
                kept = way_clearance(self.model, end.way, model)
                notes.append(margin_note_3d(end, kept))
                stats[f"reduced_clearance_{end.role}"] = kept
        return PlanResult(PlanStatus.SUCCESS, path, horizontal + climb + descent,
                          verdict.min_clearance, method, "; ".join(notes), stats, cost=cost,
                          climb=climb, descent=descent)


def _joined(start: End3D, body: np.ndarray, goal: End3D) -> np.ndarray:
    """Return the ways out of (into) the margins joined to the planned path between them."""
    if not (start.in_margin or goal.in_margin):
        return body
    if len(body) == 2 and np.array_equal(body[0], body[1]):
        body = body[:1]  # both ways meet at one free point
    return np.vstack([start.way[:-1], body, goal.way[::-1][1:]])


def _empty_result(status: PlanStatus, method: str, message: str, stats: dict) -> PlanResult:
    return PlanResult(status, np.empty((0, 3)), math.inf, math.nan, method, message, stats)


def _check_safety(safety: Any) -> None:
    if parse_option("safety", safety, Safety) is not Safety.INFLATE:
        raise InvalidInputError("safety: 3-D planning grows footprints by the clearance; "
                                "only 'inflate' is supported")




def plan_3d(start: Any, goal: Any, obstacles: Iterable[Any], method: str, *, clearance: float,
            safety: Any, bounds: Sequence[float] | None, **options: Any) -> PlanResult:
    """Plan one 3-D query (what ``igpath.plan`` calls for a 3-D query).

    Parameters
    ----------
    start, goal : array_like
        (x, y, z) points.
    obstacles : iterable
        Prisms (or plain obstacles, as unlimited prisms).
    method : str
        ``"layered"`` or a 2-D method (flown at the best single level).
    clearance : float
        α.
    safety : str
        Must be ``"inflate"``.
    bounds : sequence of 4 floats, optional
        The flight area in plan view.
    **options
        ``band``, ``vertical_clearance``, ``arc_segments``, then as for
        :meth:`Environment3D.plan`.

    Returns
    -------
    PlanResult
    """
    _check_safety(safety)
    prepare = {k: options.pop(k) for k in ("band", "vertical_clearance", "arc_segments")
               if k in options}
    env = Environment3D(obstacles, clearance=clearance, bounds=bounds, **prepare)
    return env.plan(start, goal, method, **options)


# Environment3D of a 2-D Environment's obstacles (unlimited prisms), per band and β.
_FROM_2D: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def plan_in_environment(env: Environment, start: Any, goal: Any, method: str,
                        **options: Any) -> PlanResult:
    """Plan a 3-D query among a 2-D environment's obstacles, as prisms of unlimited height.

    What ``Environment.plan`` calls for a 3-D query; the 3-D environment is kept per
    ``band`` and ``vertical_clearance``, so repeated queries reuse its level graphs.

    Parameters
    ----------
    env : Environment
        The 2-D environment (``inflate`` mode).
    start, goal : array_like
        (x, y, z) points.
    method : str
        As for :meth:`Environment3D.plan`.
    **options
        ``band``, ``vertical_clearance``, then as for :meth:`Environment3D.plan`
        (``compare`` is not supported).

    Returns
    -------
    PlanResult
    """
    from ..environment import _UNSET, resolve_model

    _check_safety(env.safety)
    model = options.pop("model", _UNSET)
    obstacles = options.pop("obstacles", _UNSET)  # the deprecated name warns, as in 2-D
    chosen = resolve_model(model, obstacles, stacklevel=4)
    if options.pop("compare", False):
        raise InvalidInputError("compare: not supported for 3-D plans")
    band = options.pop("band", None)
    beta = options.pop("vertical_clearance", None)
    key = (as_band(band), repr(beta))
    cache = _FROM_2D.setdefault(env, {})
    if key not in cache:
        cache[key] = Environment3D(env.input_polygons, band=band, clearance=env.clearance,
                                   vertical_clearance=beta, bounds=env.bounds,
                                   arc_segments=env.workspace.arc_segments)
    return cache[key].plan(start, goal, method, model=chosen, **options)
