"""The planning problem's environment: obstacles normalised and indexed once, queried many times."""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
import shapely

from .errors import InvalidInputError
from .geometry.coercion import MAX_COORDINATE, as_point
from .geometry.inflation import DEFAULT_ARC_SEGMENTS
from .obstacles import ObstacleSet, convex_covers, inflate_all, merge_touching, split_raw_obstacles
from .options import ObstacleModel, Safety, parse_option
from .planning.base import (
    Deadline,
    Planner,
    PlannerOutput,
    PlanningFailure,
    PlanningTimeout,
    PlanResult,
    PlanStatus,
)
from .planning.registry import planner_class
from .planning.validation import check_path

__all__ = ["Environment", "plan", "polygon_model"]


def _as_clearance(value: Any) -> float:
    if isinstance(value, bool | np.bool_):
        raise InvalidInputError(f"clearance: expected a number, got {value!r}")
    try:
        clearance = float(value)
    except (TypeError, ValueError, OverflowError):
        raise InvalidInputError(f"clearance: expected a number, got {value!r}") from None
    if not math.isfinite(clearance) or clearance < 0:
        raise InvalidInputError(f"clearance: must be finite and >= 0, got {value!r}")
    if clearance > MAX_COORDINATE:
        raise InvalidInputError(f"clearance: must be at most {MAX_COORDINATE:g}, got {value!r}")
    return clearance


def _hashable(value: Any) -> bool:
    try:
        hash(value)
    except TypeError:
        return False
    return True


def _as_bounds(value: Any) -> tuple[float, float, float, float] | None:
    if value is None:
        return None
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidInputError(
            f"bounds: expected [xmin, ymin, xmax, ymax], got {value!r}") from None
    if arr.shape != (4,) or not np.all(np.isfinite(arr)):
        raise InvalidInputError(
            f"bounds: expected 4 finite numbers [xmin, ymin, xmax, ymax], got {value!r}")
    xmin, ymin, xmax, ymax = (float(v) for v in arr)
    if not (xmin < xmax and ymin < ymax):
        raise InvalidInputError(f"bounds: need xmin < xmax and ymin < ymax, got {arr.tolist()}")
    return xmin, ymin, xmax, ymax


def _as_time_limit(value: Any) -> float | None:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise InvalidInputError(f"time_limit: expected a number of seconds, got {value!r}")
    seconds = float(value)
    if not (seconds > 0):  # also refuses NaN
        raise InvalidInputError(f"time_limit: must be > 0 seconds, got {value!r}")
    return seconds


def _local_origin(vertices: Sequence[np.ndarray]) -> np.ndarray:
    """Return the local frame's origin: 0, or a whole number at the centre of far-off obstacles.

    Subtracting ``o`` from ``x`` is exact when ``o/2 <= x <= 2o`` (Sterbenz), so an axis is
    shifted only when every obstacle coordinate on it is that close to the origin: then
    UTM-sized inputs keep their full precision in the local frame and obstacles come back
    unchanged. Elsewhere (a map around 0) the axis is not shifted, which is exact too; a
    shift there would round vertices by an ulp and could move a point given exactly on an
    edge to just inside the obstacle.
    """
    if not vertices:
        return np.zeros(2)
    stacked = np.concatenate(vertices)
    lo, hi = stacked.min(axis=0), stacked.max(axis=0)
    centre = np.round((lo + hi) / 2)
    near, far = np.minimum(np.abs(lo), np.abs(hi)), np.maximum(np.abs(lo), np.abs(hi))
    same_sign = (np.sign(lo) == np.sign(centre)) & (np.sign(hi) == np.sign(centre))
    exact = same_sign & (centre != 0) & (near >= np.abs(centre) / 2) & (far <= 2 * np.abs(centre))
    return np.where(exact, centre, 0.0)


class Environment:
    """Obstacles prepared for planning: convex covers, merged, grown, indexed.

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
        clearance: float = 0.5,
        safety: str | Safety = Safety.INFLATE,
        bounds: Sequence[float] | None = None,
        arc_segments: int = DEFAULT_ARC_SEGMENTS,
    ) -> None:
        self.clearance = _as_clearance(clearance)
        self.safety = parse_option("safety", safety, Safety)
        self.bounds = _as_bounds(bounds)
        if not isinstance(arc_segments, int) or arc_segments < 1:
            raise InvalidInputError(
                f"arc_segments: must be a whole number >= 1, got {arc_segments!r}")
        # Anything but a non-string iterable goes through as is: split_raw_obstacles names it.
        is_sequence = isinstance(obstacles, Iterable) and not isinstance(obstacles, str | bytes)
        self._raw_obstacles = list(obstacles) if is_sequence else obstacles
        world_hulls, sources = convex_covers(self._raw_obstacles)
        self.origin = _local_origin(world_hulls)
        local = [h - self.origin for h in world_hulls]
        hulls, hull_sources = merge_touching(local, sources)
        self._hulls = ObstacleSet.from_convex(hulls, hull_sources)
        if self.safety is Safety.INFLATE and self.clearance > 0:
            grown = inflate_all(hulls, self.clearance, arc_segments)
            covers, cover_sources = merge_touching(grown, hull_sources)
            self._covers = ObstacleSet.from_convex(covers, cover_sources)
        else:
            self._covers = self._hulls
        self.input_count = len({s for src in sources for s in src})
        self._arc_segments = arc_segments
        self._polygon_model: tuple[ObstacleSet, ObstacleSet] | None = None
        self._planners: dict[tuple, Planner] = {}

    # -- the obstacle model, in world coordinates -------------------------------------------
    @property
    def obstacles(self) -> list[np.ndarray]:
        """Convex covers of the inputs (merged where they touch), counter-clockwise."""
        assert self._hulls.vertices is not None
        return [v + self.origin for v in self._hulls.vertices]

    @property
    def covers(self) -> list[np.ndarray]:
        """What the planners avoid: the obstacles, grown by the clearance in ``inflate`` mode."""
        assert self._covers.vertices is not None
        return [v + self.origin for v in self._covers.vertices]

    @property
    def merged(self) -> list[tuple[int, ...]]:
        """Groups of input obstacle indices that were merged into one cover."""
        return [src for src in self._covers.sources if len(src) > 1]

    def planning_obstacles(self, model: ObstacleModel = ObstacleModel.HULL) -> ObstacleSet:
        """Return the obstacles the planners avoid, in the local frame (see :attr:`origin`).

        ``hull``: the convex covers (grown by the clearance in ``inflate`` mode). ``polygon``:
        the union of the original polygons, holes kept as free space, grown by the clearance
        in ``inflate`` mode (see :func:`polygon_model`).
        """
        if model is ObstacleModel.HULL:
            return self._covers
        return self._polygons()[1]

    def reference_obstacles(self, model: ObstacleModel = ObstacleModel.HULL) -> ObstacleSet:
        """Return the obstacles clearance is measured to (before growing), local frame."""
        if model is ObstacleModel.HULL:
            return self._hulls
        return self._polygons()[0]

    def _polygons(self) -> tuple[ObstacleSet, ObstacleSet]:
        """Return the polygon model (reference, planning), built on first use."""
        if self._polygon_model is None:
            grow = self.clearance if self.safety is Safety.INFLATE else 0.0
            self._polygon_model = polygon_model(
                self._raw_obstacles, self.origin, grow, 2 * self._arc_segments
            )
        return self._polygon_model

    def to_local(self, point: np.ndarray) -> np.ndarray:
        """World coordinates → the local planning frame."""
        return point - self.origin

    def to_world(self, points: np.ndarray) -> np.ndarray:
        """Convert the local planning frame to world coordinates."""
        return points + self.origin

    # -- queries -------------------------------------------------------------------------------
    def check_endpoint(self, point: Any, what: str,
                       model: ObstacleModel = ObstacleModel.HULL) -> np.ndarray:
        """Return ``point`` as an array, or raise if it is not a valid start or goal.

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
            obstacle or its clearance zone (on the boundary is allowed).
        """
        p = as_point(point, what)
        if self.bounds is not None:
            xmin, ymin, xmax, ymax = self.bounds
            if not (xmin <= p[0] <= xmax and ymin <= p[1] <= ymax):
                raise InvalidInputError(
                    f"{what}: {p.tolist()} lies outside the bounds {list(self.bounds)}")
        local = self.to_local(p)
        inside = self.reference_obstacles(model).containing(local)
        if len(inside):
            name = self.reference_obstacles(model).name(int(inside[0]))
            raise InvalidInputError(f"{what}: {p.tolist()} lies inside {name}")
        covers = self.planning_obstacles(model)
        inside = covers.containing(local)
        if len(inside):
            raise InvalidInputError(
                f"{what}: {p.tolist()} lies within the clearance {self.clearance:g} of "
                f"{covers.name(int(inside[0]))}"
            )
        return p

    def planner(self, method: str = "igp", *, obstacles: str | ObstacleModel = ObstacleModel.HULL,
                **options: Any) -> Planner:
        """Return the prepared planner for ``method`` and options (built once, then reused).

        Parameters
        ----------
        method : str
            A registered method name (see :func:`igpath.available_methods`).
        obstacles : {"hull", "polygon"}
            The obstacle model.
        **options
            The planner's options.

        Returns
        -------
        Planner
        """
        cls = planner_class(method)
        model = parse_option("obstacles", obstacles, ObstacleModel)
        if model not in cls.obstacle_models:
            supported = ", ".join(repr(m.value) for m in cls.obstacle_models)
            raise InvalidInputError(
                f"obstacles: method {method!r} supports only {supported}, not {model.value!r}"
            )
        key = (method, model, tuple(sorted(options.items())))
        try:
            cached = key in self._planners
        except TypeError:
            bad = next((k for k, v in options.items() if not _hashable(v)), "?")
            raise InvalidInputError(
                f"method {method!r}: option {bad}: expected a scalar, got {options[bad]!r}"
            ) from None
        if not cached:
            cls.check_options(options)
            self._planners[key] = cls(self, model, **options)
        return self._planners[key]

    def plan(
        self,
        start: Any,
        goal: Any,
        method: str = "igp",
        *,
        obstacles: str | ObstacleModel = ObstacleModel.HULL,
        time_limit: float | None = None,
        compare: bool = False,
        **options: Any,
    ) -> PlanResult:
        """Plan a checked path from ``start`` to ``goal``.

        Parameters
        ----------
        start, goal : array_like
            (x, y) points outside every obstacle and its clearance zone.
        method : str
            ``"igp"`` (the paper's planner), ``"traditional"``, or another registered method.
        obstacles : {"hull", "polygon"}
            The obstacle model (``polygon`` only for methods that support it).
        time_limit : float, optional
            Seconds allowed; past it the result is TIMEOUT.
        compare : bool
            Also compute the exact shortest length on the same obstacles (``visgraph``)
            and report it as ``optimal_length`` (see ``PlanResult.ratio_to_optimal``).
        **options
            The method's options, e.g. ``shortcut=False`` for ``igp``.

        Returns
        -------
        PlanResult
            Every SUCCESS path has been checked: it starts at ``start``, ends at ``goal``,
            enters no obstacle and keeps the clearance promised.

        Raises
        ------
        InvalidInputError
            On a bad start, goal, method, option or time limit.
        """
        from .threed.front import plan_in_environment, wants_3d  # lazy: threed imports this

        if wants_3d(start, goal, (), options):
            return plan_in_environment(self, start, goal, method, obstacles=obstacles,
                                       time_limit=time_limit, compare=compare, **options)
        model = parse_option("obstacles", obstacles, ObstacleModel)
        time_limit = _as_time_limit(time_limit)
        s = self.check_endpoint(start, "start", model)
        g = self.check_endpoint(goal, "goal", model)
        # Checked before preparing, which can take seconds (a visibility graph, a grid).
        planner_class(method).check_options(options)
        try:
            planner: Planner | None = self.planner(method, obstacles=model, **options)
            refusal = ""
        except PlanningFailure as exc:  # the planner cannot be prepared here (e.g. too big)
            planner, refusal = None, str(exc)
        t0 = time.perf_counter()
        if planner is None:
            out = PlannerOutput(PlanStatus.FAILED, None, refusal)
        elif np.array_equal(s, g):
            out = PlannerOutput(PlanStatus.SUCCESS, np.vstack([s, g]) - self.origin)
        else:
            try:
                out = planner.query(self.to_local(s), self.to_local(g), Deadline(time_limit))
            except PlanningTimeout as exc:
                # What was done before the deadline, if the planner recorded it.
                out = PlannerOutput(PlanStatus.TIMEOUT, None, str(exc), dict(exc.stats))
            except PlanningFailure as exc:
                out = PlannerOutput(PlanStatus.FAILED, None, str(exc))
        result = self._finish(out, s, g, method, model, time.perf_counter() - t0)
        if not compare:
            return result
        exact = result if method == "visgraph" else self.plan(
            s, g, "visgraph", obstacles=model, time_limit=time_limit)
        return dataclasses.replace(result, optimal_length=optimal_length_of(exact))

    def _finish(self, out: PlannerOutput, start: np.ndarray, goal: np.ndarray, method: str,
                model: ObstacleModel, seconds: float) -> PlanResult:
        """Check a planner's output and turn it into a PlanResult (world coordinates)."""
        stats = dict(out.stats)
        stats["seconds"] = seconds
        if out.status is not PlanStatus.SUCCESS or out.path is None:
            status = PlanStatus.FAILED if out.status is PlanStatus.SUCCESS else out.status
            return _empty_result(status, method, out.message or "planner returned no path", stats)
        local = np.array(out.path, dtype=np.float64)
        local_start, local_goal = self.to_local(start), self.to_local(goal)
        if local.ndim == 2 and local.shape[1] == 2 and len(local) >= 2:
            # Repeated waypoints are dropped; the end points are checked, not patched.
            keep = np.ones(len(local), dtype=bool)
            keep[1:] = np.any(local[1:] != local[:-1], axis=1)
            keep[-1] = True
            local = local[keep] if keep.sum() >= 2 else local[[0, -1]]
        promised = self.clearance if self.safety is Safety.INFLATE else 0.0
        verdict = check_path(
            local, local_start, local_goal, self.planning_obstacles(model),
            self.reference_obstacles(model), promised, self.origin,
        )
        if not verdict.ok:
            return _empty_result(
                PlanStatus.FAILED, method, f"invalid path rejected: {verdict.reason}", stats
            )
        world = self.to_world(local)
        world[0], world[-1] = start, goal
        legs = np.diff(local, axis=0)
        length = float(np.hypot(legs[:, 0], legs[:, 1]).sum())
        return PlanResult(PlanStatus.SUCCESS, world, length, verdict.min_clearance, method,
                          out.message, stats)


def polygon_model(
    raw: Iterable[Any], origin: np.ndarray, clearance: float, quad_segs: int = 4
) -> tuple[ObstacleSet, ObstacleSet]:
    """Return the original polygons as obstacles: their union, holes kept, grown by α.

    Parameters
    ----------
    raw : iterable
        The raw obstacles, as :class:`Environment` takes them (already validated).
    origin : numpy.ndarray
        The local frame's origin, subtracted from every coordinate.
    clearance : float
        Growth (0 for none).
    quad_segs : int
        Segments per quarter circle of the grown corners.

    Returns
    -------
    reference, planning : ObstacleSet
        The union of the polygons (what clearance is measured to) and the union grown by
        ``clearance`` (what a path may not enter); each part (a polygon with its holes) is
        one obstacle, ``vertices`` is None.

    Notes
    -----
    GEOS buffers round corners with chords *inside* the circle of the buffer radius, and an
    arc of angle φ gets round(φ / q) chords (q = π / (2 quad_segs)), so a chord spans at most
    1.5 q. A buffer of radius α / cos(0.75 q) keeps every chord at least α from the polygon;
    the result is checked, and grown further in the (unexpected) case it falls short.
    """
    parts: list[shapely.Geometry] = []
    owners: list[int] = []
    for index, item in enumerate(raw):
        geom_type = getattr(item, "geom_type", None)
        if geom_type in ("Polygon", "MultiPolygon"):
            geom = item
        else:
            (_, vertices), = split_raw_obstacles([item])
            geom = shapely.Polygon(vertices)
        geom = shapely.transform(geom, lambda xy: xy - origin)
        if not geom.is_valid:
            geom = shapely.make_valid(geom)
        polys = shapely.get_parts(geom)
        polys = polys[shapely.get_type_id(polys) == 3]
        if len(polys) == 0 or shapely.area(shapely.union_all(polys)) <= 0:
            raise InvalidInputError(f"obstacle {index}: zero area")
        parts.extend(polys)
        owners.extend([index] * len(polys))
    union = shapely.union_all(parts) if parts else shapely.Polygon()
    reference = _polygon_set(union, parts, owners)
    if clearance <= 0 or union.is_empty:
        return reference, reference
    step = math.pi / (2 * quad_segs)
    radius = clearance / math.cos(0.75 * step) * (1 + 1e-9)
    for _ in range(8):
        grown = shapely.buffer(union, radius, quad_segs=quad_segs)
        if shapely.distance(grown.boundary, union) >= clearance:
            break
        radius *= 1.01
    else:  # pragma: no cover - GEOS would have to change its buffer
        raise InvalidInputError("clearance: could not grow the polygons by it")
    return reference, _polygon_set(grown, parts, owners)


def _polygon_set(union: shapely.Geometry, inputs: Sequence[shapely.Geometry],
                 owners: Sequence[int]) -> ObstacleSet:
    """Return the parts of ``union`` as an ObstacleSet, each tagged with its inputs."""
    polys = shapely.get_parts(union)
    polys = polys[shapely.get_type_id(polys) == 3]
    geoms = np.empty(len(polys), dtype=object)
    geoms[:] = list(polys)
    if len(geoms) == 0:
        return ObstacleSet(geoms, [])
    tree = shapely.STRtree(geoms)
    member, part = tree.query(np.asarray(inputs, dtype=object), predicate="intersects")
    sources: list[set[int]] = [set() for _ in range(len(geoms))]
    for m, p in zip(member.tolist(), part.tolist(), strict=True):
        sources[p].add(owners[m])
    return ObstacleSet(geoms, [tuple(sorted(s)) for s in sources])


def optimal_length_of(exact: PlanResult) -> float | None:
    """Return the optimum an exact result stands for: its length, inf if none, None if unknown.

    Parameters
    ----------
    exact : PlanResult
        A ``visgraph`` result.

    Returns
    -------
    float or None
        The length on SUCCESS, ``inf`` on NO_PATH, None when it timed out or failed.
    """
    if exact.success:
        return exact.length
    if exact.status is PlanStatus.NO_PATH:
        return math.inf
    return None


def _empty_result(status: PlanStatus, method: str, message: str, stats: dict) -> PlanResult:
    return PlanResult(status, np.empty((0, 2)), math.inf, math.nan, method, message, stats)


def plan(
    start: Any,
    goal: Any,
    obstacles: Iterable[Any] = (),
    method: str = "igp",
    *,
    clearance: float = 0.5,
    safety: str | Safety = Safety.INFLATE,
    bounds: Sequence[float] | None = None,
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
    **options
        Passed to :meth:`Environment.plan`.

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
                       bounds=bounds, **options)
    env = Environment(obstacles, clearance=clearance, safety=safety, bounds=bounds)
    return env.plan(start, goal, method, **options)
