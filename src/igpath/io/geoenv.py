"""Plan among geographic no-fly zones: project, plan in metres, project back, with a guarantee.

The promise: every point of the route, flown as geodesics between its waypoints, lies at
least the zone's clearance (its ``clearance_m``, else the global one) *geodesically* from the
zone. How it is kept:

1. Zone edges are straight in lon/lat (RFC 7946) and so slightly curved in the projection;
   each is split into pieces that bow about ``EDGE_PIECE_BOW_M`` (1 cm) off their chords, and
   the largest bow left, ``b_i`` (measured, times 1.5), is added to that zone's clearance. The
   zone's map shape is then, by the obstacle model (:mod:`igpath.io.geomodel`): ``polygon``
   (the default where the method supports it) the projected pieces themselves — concave,
   holes free —, ``hull`` (the paper's model) their convex hull. Either way the true zone
   lies within ``b_i`` of its map shape.
2. Map distances in the projection exceed true ones by at most ``k`` (the projection's
   largest scale factor over the scenario, :meth:`LocalProjection.max_scale`), so the map
   clearance of zone *i* is ``m_i = c_i·k + ε + b_i`` with ``ε = 1 cm``, half of it for the
   legs (step 4) and half for rounding.
3. :class:`~igpath.Environment` takes one clearance, so it is built with the smallest,
   ``α = min m_i``, and every zone with a larger ``m_i`` is first grown by ``m_i − α`` (by a
   growth that keeps at least that distance). A point outside the doubly grown zone is then
   at least ``(m_i − α) + α = m_i`` from it. Growing to the largest clearance everywhere
   would also be safe, but would close gaps between zones that need only a small clearance.
4. After planning, each leg whose geodesic strays more than ``ε/2`` from the planned straight
   map segment is split at its midpoint (the new waypoints lie on the segment, which is free),
   and the path is checked against every zone's own map shape: map distance >= ``c_i·k +
   ε/2 + b_i``, hence geodesic distance >= ``c_i``.
5. An end point within a zone's clearance (outside the zone) is the one exception: it is
   left (reached) by the shortest way that enters no zone's map shape, to just outside every
   grown cover (:func:`igpath.endpoints.way_out`); those legs are checked not to enter a
   zone, their clearance is measured with the same bound and reported (``result.message``,
   ``result.stats["reduced_clearance_start"]``, ``clearance_m``), and everything after
   them keeps the full guarantee.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely

from ..endpoints import Endpoint, margin_note, way_out
from ..errors import InvalidInputError
from ..geometry.predicates import INTERIORS_MEET
from ..options import (
    ObstacleModel,
    QueryOptions,
    Safety,
    WorkspaceOptions,
    convert_field,
    parse_option,
)
from ..planning.base import PlanResult, PlanStatus
from .geojson import GeoScenario, NoFlyZone, as_lonlat, as_lonlat_points, check_extent
from .geolegs import split_legs
from .geomodel import (
    EDGE_ALLOWANCE_M,
    EDGE_PIECE_BOW_M,
    ZoneModel,
    build_zone_model,
    densify_ring,
    lonlat_shape,
)
from .georesult import GeoPlanResult
from .projection import LocalProjection

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["GeoEnvironment", "GeoPlanResult", "EDGE_ALLOWANCE_M", "EDGE_PIECE_BOW_M"]


class GeoEnvironment:
    """No-fly zones projected to metres and prepared for planning.

    Parameters
    ----------
    scenario : GeoScenario
        The zones (and the end points, unless given here).
    clearance : float
        The global clearance, metres; a zone's ``clearance_m`` overrides it.
    start, goal : array_like, optional
        (lon, lat) degrees, overriding the scenario's.
    extent : array_like, optional
        More (lon, lat) points, shape (N, 2), that the projection must hold accurately: the
        end points of later :meth:`for_ends` calls (a batch passes its queries' corners).

    Attributes
    ----------
    env : Environment
        The paper's model of the zones (convex covers): see :meth:`zone_model` for either.

    Raises
    ------
    InvalidInputError
        On a missing end point, a scenario too large or across the antimeridian, a degenerate
        zone, or an end point inside a zone (naming the feature). An end point within a
        zone's clearance is left (reached) by the shortest way that enters no zone, and the
        reduced clearance is reported (``result.message``, ``result.stats``).

    Examples
    --------
    >>> from igpath.io.geojson import parse_geojson
    >>> square = [[[0, -0.002], [0.004, -0.002], [0.004, 0.002], [0, 0.002], [0, -0.002]]]
    >>> sc = parse_geojson({"type": "FeatureCollection", "features": [{"type": "Feature",
    ...     "properties": {}, "geometry": {"type": "Polygon", "coordinates": square}}]})
    >>> genv = GeoEnvironment(sc, 30.0, start=(-0.003, 0.0), goal=(0.007, 0.0))
    >>> res = genv.plan()  # polyanya, on the zones' exact shapes
    >>> res.success, res.clearance_m >= 30.0, res.model.value
    (True, True, 'polygon')
    >>> genv.plan("igp", model="hull").model.value  # the paper's planner and model
    'hull'
    """

    def __init__(self, scenario: GeoScenario, clearance: float, *, start: Any = None,
                 goal: Any = None, safety: str | Safety = Safety.INFLATE,
                 extent: Any = None) -> None:
        if parse_option("safety", safety, Safety) is not Safety.INFLATE:
            raise InvalidInputError(
                "safety: geographic scenarios use 'inflate' (the clearance is a guarantee)")
        self.scenario = scenario
        self.clearance = convert_field(WorkspaceOptions, "clearance", clearance)
        self.start = self._endpoint(start, scenario.start, "start")
        self.goal = self._endpoint(goal, scenario.goal, "goal")
        ends = [(role if given is not None else f"{role} (feature {feature})", point)
                for role, point, given, feature in (
                    ("start", self.start, start, scenario.start_feature),
                    ("goal", self.goal, goal, scenario.goal_feature))]
        served = [] if extent is None else [("extent", as_lonlat_points(extent, "extent"))]
        self.projection: LocalProjection = check_extent(scenario, ends + served,
                                                        endpoints=False)
        self.zones: list[NoFlyZone] = list(scenario.zones)
        self.zone_clearance = [z.clearance_m if z.clearance_m is not None else self.clearance
                               for z in self.zones]
        # The projection's scale over everywhere the route may go (the zones grown by their
        # clearance, plus a kilometre).
        everything = np.concatenate([r for z in self.zones for r in z.rings]
                                    + [np.vstack([self.start, self.goal])]
                                    + [p for _, p in served])
        self._box = (everything.min(axis=0), everything.max(axis=0))  # lon/lat, for for_ends
        reach = float(self.projection.distance_from_centre(everything).max())
        self._margin_m = max(self.zone_clearance, default=self.clearance) + 1000.0
        self.reach_m = reach + self._margin_m
        self.scale = self.projection.max_scale(self.reach_m)
        self._models: dict[ObstacleModel, ZoneModel] = {}
        self._model_ends: dict[ObstacleModel, dict[str, Endpoint]] = {}
        # The paper's model is built at once (cheap, and what 3-D subclasses read); the exact
        # shapes on first use.
        hull = self.zone_model(ObstacleModel.HULL)
        self.env = hull.env
        self.zone_bulge = hull.bulge  # how far the true edges may lie outside the hulls
        self.map_clearance = hull.map_clearance
        self._part_zone = hull.part_zone
        self._zone_geoms = hull.zone_geoms
        self._zone_set = hull.zone_set
        self.start_m = self.projection.forward(self.start)
        self.goal_m = self.projection.forward(self.goal)
        self._check_endpoint(self.start, self.start_m, "start")
        self._check_endpoint(self.goal, self.goal_m, "goal")

    def for_ends(self, start: Any, goal: Any) -> GeoEnvironment:
        """Return this environment for another start and goal, sharing everything prepared.

        The projection, the zone models and their planners are shared (a batch prepares
        them once); the new end points are checked as the constructor checks them, and must
        lie in the (lon, lat) box of the zones, this environment's end points and its
        ``extent``. When this environment's own end points lie in the box of the zones and
        the extent too (as a batch's first query does), the plans equal those of
        ``GeoEnvironment(scenario, clearance, start=start, goal=goal, extent=extent)``.

        Parameters
        ----------
        start, goal : array_like
            (lon, lat) degrees.

        Returns
        -------
        GeoEnvironment

        Raises
        ------
        InvalidInputError
            On a bad end point, one inside a zone, or one outside the area this environment
            was prepared for (give it in ``extent``).
        """
        other = object.__new__(type(self))  # subclasses reset their own end state too
        other.__dict__.update(self.__dict__)
        other.start, other.goal = as_lonlat(start, "start"), as_lonlat(goal, "goal")
        ends = np.vstack([other.start, other.goal])
        distances = self.projection.distance_from_centre(ends)
        lo, hi = self._box
        for k, role in enumerate(("start", "goal")):
            inside = bool(np.all(ends[k] >= lo) and np.all(ends[k] <= hi))
            if not inside or float(distances[k]) + self._margin_m > self.reach_m:
                raise InvalidInputError(
                    f"{_end_text(role, ends[k])} lies outside the area this environment was "
                    f"prepared for (the box of its zones, end points and extent; "
                    f"{float(distances[k]) / 1000:.1f} km from its centre); include it in "
                    "extent")
        other._model_ends = {}
        other.start_m = self.projection.forward(other.start)
        other.goal_m = self.projection.forward(other.goal)
        other._check_endpoint(other.start, other.start_m, "start")
        other._check_endpoint(other.goal, other.goal_m, "goal")
        return other

    def zone_model(self, model: str | ObstacleModel = ObstacleModel.POLYGON) -> ZoneModel:
        """Return the zones as ``model`` flies them (built once): see :mod:`igpath.io.geomodel`."""
        chosen = convert_field(QueryOptions, "model", model)
        if chosen not in self._models:
            self._models[chosen] = build_zone_model(chosen, self.zones, self.zone_clearance,
                                                    self.scale, self.clearance, self._densified)
        return self._models[chosen]

    def model_for(self, method: str, model: str | ObstacleModel | None = None
                  ) -> ObstacleModel:
        """Return the obstacle model a plan uses: ``model``, else the default for ``method``.

        The default is the zones' exact shapes (``polygon``) when the method supports them,
        else their convex covers (``hull``).
        """
        if model is not None:
            return convert_field(QueryOptions, "model", model)
        from ..planning.registry import planner_class

        supported = planner_class(method).capabilities.obstacle_models
        return ObstacleModel.POLYGON if ObstacleModel.POLYGON in supported else ObstacleModel.HULL

    def merged_zones(self, model: str | ObstacleModel = ObstacleModel.HULL) -> list[list[int]]:
        """Return the groups of zones flown around as one in ``model`` (clearances overlap)."""
        zm = self.zone_model(model)
        covers = zm.env.workspace.grown_covers(zm.model)
        return [zm.zone_of(src) for src in covers.sources if len(src) > 1]

    def _densified(self, ring: np.ndarray) -> tuple[np.ndarray, float]:
        """Project a lon/lat ring, edges split (see :func:`~igpath.io.geomodel.densify_ring`)."""
        return densify_ring(self.projection, ring)

    @staticmethod
    def _endpoint(given: Any, from_file: np.ndarray | None, role: str) -> np.ndarray:
        if given is not None:
            return as_lonlat(given, role)
        if from_file is None:
            raise InvalidInputError(
                f"no {role}: give a Point feature with property role '{role}', or "
                f"--{role} LON,LAT")
        return from_file

    def clearance_outlines(self, model: str | ObstacleModel = ObstacleModel.HULL
                           ) -> list[np.ndarray]:
        """Return the rings (map metres) a route in ``model`` keeps outside: the grown zones."""
        return self.zone_model(model).outlines()

    def zone_of(self, obstacle_sources: Sequence[int],
                model: str | ObstacleModel = ObstacleModel.HULL) -> list[int]:
        """Return the zones (indices) behind a prepared obstacle's sources (several if merged)."""
        return self.zone_model(model).zone_of(obstacle_sources)

    def _check_endpoint(self, lonlat: np.ndarray, xy: np.ndarray, role: str) -> None:
        """Refuse an end point inside a zone, naming it (whatever the obstacle model).

        The zone is its lon/lat polygon, holes free: what the GeoJSON says (RFC 7946).
        """
        point = shapely.points(lonlat)
        for zone in self.zones:
            if shapely.intersects(lonlat_shape(zone), point):
                raise InvalidInputError(f"{_end_text(role, lonlat)} lies inside no-fly zone "
                                        f"{zone.label}")

    def _ends(self, zm: ZoneModel) -> dict[str, Endpoint]:
        """Return the start and goal as ``zm`` plans them: checked, ways out of margins found."""
        if zm.model not in self._model_ends:
            self._model_ends[zm.model] = {
                role: self._model_endpoint(zm, lonlat, xy, role)
                for role, lonlat, xy in (("start", self.start, self.start_m),
                                         ("goal", self.goal, self.goal_m))}
        return self._model_ends[zm.model]

    def _model_endpoint(self, zm: ZoneModel, lonlat: np.ndarray, xy: np.ndarray,
                        role: str) -> Endpoint:
        """Refuse an end point in a zone's map shape; find the way out of a clearance.

        A point within a zone's clearance is left by the shortest way that enters no zone
        (see :func:`igpath.endpoints.way_out`); the returned ``way`` is in the environment's
        local frame, a single row when the point is free.
        """
        point = shapely.points(xy)
        text = _end_text(role, lonlat)
        for z, geom in enumerate(zm.zone_geoms):
            if float(shapely.distance(point, geom)) > 0.0:
                continue
            zone = self.zones[z]
            if shapely.intersects(lonlat_shape(zone), shapely.points(lonlat)):
                raise InvalidInputError(f"{text} lies inside no-fly zone {zone.label}")
            if zm.model is ObstacleModel.HULL:
                raise InvalidInputError(
                    f"{text} lies inside the convex cover of no-fly zone {zone.label} (the "
                    "hull model flies around each zone's convex hull; the polygon model "
                    "flies its exact shape)")
            raise InvalidInputError(  # within the 1 cm the edges are approximated to
                f"{text} lies on the edge of no-fly zone {zone.label}")
        ws = zm.env.workspace
        local = ws.to_local(xy)
        covers = ws.grown_covers(zm.model)
        inside = covers.containing(local)
        if not len(inside):
            return Endpoint(role, xy, local[None, :].copy())
        distances = [float(shapely.distance(point, g)) for g in zm.zone_geoms]
        z = int(np.argmin(distances))
        label = f"no-fly zone {self.zones[z].label}"
        way = way_out(local, covers, zm.zone_set, origin=ws.origin,
                      what=f"{text} lies within the {self.zone_clearance[z]:g} m clearance of "
                           f"{label}")
        return Endpoint(role, xy, way, label, label, self._geodesic_bound(distances[z], z, zm))

    def _geodesic_bound(self, map_distance: float, zone: int, zm: ZoneModel | None = None
                        ) -> float:
        """Return a lower bound on the geodesic distance (m) behind a map distance to a zone.

        Legs are split until their geodesics stay within ε/2 of the map segments, zone edges
        lie within the model's bulge of their map shapes, and map distances overstate true
        ones by at most the scale ``k``.
        """
        bulge = (self.zone_bulge if zm is None else zm.bulge)[zone]
        return max(0.0, (map_distance - EDGE_ALLOWANCE_M / 2 - bulge) / self.scale)

    # -- planning ------------------------------------------------------------------------------
    def plan(self, method: str = "polyanya", *, model: str | ObstacleModel | None = None,
             time_limit: float | None = None, **options: Any) -> GeoPlanResult:
        """Plan from the start to the goal and return the route in both frames.

        Parameters
        ----------
        method : str
            A registered planner (default ``polyanya``: the exact shortest route).
        model : {"polygon", "hull"}, optional
            The zones' exact shapes (``polygon``, holes free) or their convex covers
            (``hull``, the paper's model). Default: ``polygon`` when the method supports it
            (``polyanya``, ``visgraph``), else ``hull`` (``igp`` and the other methods of
            the paper).
        time_limit : float, optional
            Seconds allowed.
        **options
            The planner's options.

        Returns
        -------
        GeoPlanResult
            SUCCESS only when the route keeps every zone's clearance (see the module
            docstring for how that is checked).

        Raises
        ------
        InvalidInputError
            On a bad method, model or option, or an end point the model cannot leave (inside
            a zone's convex cover in the hull model, or in a margin enclosed by zones).
        """
        zm = self.zone_model(self.model_for(method, model))
        ends = self._ends(zm)
        ws = zm.env.workspace
        start, goal = ends["start"], ends["goal"]
        res = zm.env.plan(ws.to_world(start.free), ws.to_world(goal.free), method,
                          model=zm.model, time_limit=time_limit, **options)
        none = [math.inf] * len(self.zones)
        if not res.success:
            return GeoPlanResult(res, np.empty((0, 2)), math.nan, none, zm.model)
        path, ways = self._joined(res.path, zm, ends)
        lonlat = self.projection.inverse(path)
        lonlat[0], lonlat[-1] = self.start, self.goal
        body = path[len(ways["start"]) - 1:len(path) - len(ways["goal"]) + 1]
        line = shapely.linestrings(body) if len(np.unique(body, axis=0)) > 1 else \
            shapely.points(body[0])
        per_zone = [float(shapely.distance(line, g)) for g in zm.zone_geoms]
        if len(ways["start"]) == len(path):  # no move from a margin: nothing else to check
            per_zone = list(none)
        failed = self._check_ways(ways, res, zm) or self._check_route(res, path, per_zone, zm)
        if failed is not None:
            return GeoPlanResult(failed, np.empty((0, 2)), math.nan, per_zone, zm.model)
        # Geodesics stay within ε/2 of the map segments, zone edges within the bulge of
        # their map shapes, and map distances overstate true ones by at most the scale k.
        bound = [(d - EDGE_ALLOWANCE_M / 2 - b) / self.scale
                 for d, b in zip(per_zone, zm.bulge, strict=True)]
        res, bound = self._with_ways(res, path, ways, per_zone, bound, zm, ends)
        return GeoPlanResult(res, lonlat, min(bound, default=math.inf), bound, zm.model)

    def _check_route(self, res: PlanResult, path: np.ndarray, per_zone: list[float],
                     zm: ZoneModel) -> PlanResult | None:
        """Return a FAILED result if the route comes too close to a zone or leaves the map."""
        for z, d in enumerate(per_zone):
            need = self.zone_clearance[z] * self.scale + EDGE_ALLOWANCE_M / 2 + zm.bulge[z]
            if d < need:
                return _failed(res, f"route passes {d:.3f} m (map) from {self.zones[z].label}, "
                                    f"below the {need:.3f} m needed")
        if float(np.hypot(path[:, 0], path[:, 1]).max()) > self.reach_m:
            return _failed(res, "route leaves the projected area")
        return None

    def _joined(self, body: np.ndarray, zm: ZoneModel, ends: dict[str, Endpoint]
                ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Join the ways out of the end points' margins to the planned path, legs split.

        Returns the whole path (map metres) and each way as it appears in it (a single point
        when its end point is free): the start's from the start, the goal's to the goal.
        """
        ws = zm.env.workspace
        start, goal = ends["start"], ends["goal"]
        head = ws.to_world(start.way)
        head[0] = self.start_m
        tail = ws.to_world(goal.way[::-1])
        tail[-1] = self.goal_m
        if np.array_equal(self.start_m, self.goal_m):  # no move: nothing but the point itself
            path = np.vstack([self.start_m, self.goal_m])
            return path, {"start": path if start.in_margin else head[:1], "goal": tail[-1:]}
        head, tail = split_legs(self.projection, head), split_legs(self.projection, tail)
        body = split_legs(self.projection, body)
        if len(body) == 2 and np.array_equal(body[0], body[1]):
            body = body[:1]
        return np.vstack([head[:-1], body, tail[1:]]), {"start": head, "goal": tail}

    def _check_ways(self, ways: dict[str, np.ndarray], res: PlanResult, zm: ZoneModel
                    ) -> PlanResult | None:
        """Return a FAILED result if a way out of a margin enters a zone, else None."""
        for role, way in ways.items():
            if len(np.unique(way, axis=0)) < 2:
                continue
            line = shapely.linestrings(way)
            for z, geom in enumerate(zm.zone_geoms):
                if shapely.relate_pattern(line, geom, INTERIORS_MEET):
                    return _failed(res, f"the way out of the {role}'s margin enters "
                                        f"{self.zones[z].label}")
        return None

    def _with_ways(self, res: PlanResult, path: np.ndarray, ways: dict[str, np.ndarray],
                   per_zone: list[float], bound: list[float], zm: ZoneModel,
                   ends: dict[str, Endpoint]) -> tuple[PlanResult, list[float]]:
        """Return the result for the joined path: length, clearance measured on the ways, notes."""
        notes = [res.message] if res.message else []
        stats = dict(res.stats)
        per_zone, bound = list(per_zone), list(bound)
        same = np.array_equal(self.start_m, self.goal_m)
        for role, way in ways.items():
            end = ends[role]
            if not end.in_margin:
                continue
            line = shapely.linestrings(way) if len(np.unique(way, axis=0)) > 1 else \
                shapely.points(way[0])
            d = [float(shapely.distance(line, g)) for g in zm.zone_geoms]
            measured = [self._geodesic_bound(dz, z, zm) for z, dz in enumerate(d)]
            per_zone = [min(a, b) for a, b in zip(per_zone, d, strict=True)]
            bound = [min(a, b) for a, b in zip(bound, measured, strict=True)]
            stats[f"reduced_clearance_{role}"] = min(measured)
            stats[f"margin_legs_{role}"] = 1 if same else len(way) - 1
            z = int(np.argmin(d))
            if not (same and role == "goal"):
                notes.append(margin_note(end, self.zone_clearance[z], min(measured), " m",
                                         same=same))
        legs = np.diff(path, axis=0)
        res = dataclasses.replace(res, path=path, length=float(np.hypot(*legs.T).sum()),
                                  min_clearance=min(per_zone, default=math.inf),
                                  message="; ".join(notes), stats=stats)
        return res, bound

    # -- drawing -------------------------------------------------------------------------------
    def plot(self, results: GeoPlanResult | Sequence[GeoPlanResult] = (), ax: Axes | None = None,
             *, title: str | None = None) -> Axes:
        """Draw the zones, their clearance boundaries and routes in metres, with a scale bar.

        Parameters
        ----------
        results : GeoPlanResult or sequence of them
            Routes to draw (failed ones are skipped).
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure when None.
        title : str, optional
            The axes title.

        Returns
        -------
        matplotlib.axes.Axes
        """
        from ..plotting import plot_geo

        return plot_geo(self, results, ax, title=title)


def _failed(res: PlanResult, message: str) -> PlanResult:
    return dataclasses.replace(res, status=PlanStatus.FAILED, path=np.empty((0, 2)),
                               length=math.inf, min_clearance=math.nan, message=message)


def _end_text(role: str, lonlat: np.ndarray) -> str:
    return f"{role} ({lonlat[0]:.7g}, {lonlat[1]:.7g})"

