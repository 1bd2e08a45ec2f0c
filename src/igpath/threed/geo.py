"""3-D planning among geographic zones: each zone between its lower and upper limit.

A GeoJSON zone may carry ``lower_m`` and ``upper_m`` (metres above home; either may be left
out for "unlimited"), and a building ``height_m`` (from the ground up to that height). A
zone without any of them is unlimited, as in 2-D. :class:`GeoEnvironment3D` prepares the
zones exactly as :class:`~igpath.io.geoenv.GeoEnvironment` does (projection, edge bows, each
zone's own clearance grown into its footprint), makes every zone part a
:class:`~igpath.Prism` between its limits, and plans with the 3-D planners.

Zones are flown as their **exact shapes** by default (``model="polygon"``: each part's
projected, densified polygon with its holes, grown by the zone's extra clearance with
:func:`~igpath.geometry.inflate_polygon`); ``model="hull"`` flies each part's convex hull
(the paper's model, as :class:`~igpath.io.geoenv.GeoEnvironment` prepares it). The geodesic
promise holds per altitude, against the shapes of the model flown: every horizontal leg keeps
each zone that blocks its altitude at least the zone's clearance away (geodesically), every
vertical leg keeps each zone whose limits (widened by β) it passes that far away, checked
after planning as in 2-D. An end point within a zone's clearance (outside the zone) is left
(reached) by the shortest way (:mod:`igpath.threed.ends`); those legs are checked to enter no
zone and their clearance is reported, everything else keeps the full guarantee.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely

from ..errors import InvalidInputError
from ..geometry.inflation import inflate_polygon
from ..io.geoenv import EDGE_ALLOWANCE_M, GeoEnvironment
from ..io.geojson import GeoScenario, NoFlyZone
from ..io.geolegs import split_legs
from ..options import ObstacleModel, QueryOptions, convert_field
from ..planning.base import PlanResult, PlanStatus
from .ends import End3D, resolve_end
from .front import LAYERED, Environment3D
from .prism import Prism, as_altitude

__all__ = ["GeoEnvironment3D", "GeoPlanResult3D", "zone_limits", "DEFAULT_ALTITUDE_M"]

#: The ends' altitude when none is given: the 2-D missions' default altitude above home.
DEFAULT_ALTITUDE_M = 60.0


def zone_limits(zone: NoFlyZone) -> tuple[float, float]:
    """Return a zone's ``(lower, upper)`` in metres above home from its properties.

    ``lower_m`` / ``upper_m`` bound an airspace zone (a missing one is unlimited);
    ``height_m`` makes a building, from the ground up. None of them: unlimited both ways.

    Raises
    ------
    InvalidInputError
        Naming the zone's feature: a limit that is not a finite number, ``height_m`` with
        ``lower_m``/``upper_m``, or ``lower_m >= upper_m``.
    """
    props: Mapping[str, Any] = zone.properties
    given = {k: props[k] for k in ("lower_m", "upper_m", "height_m") if props.get(k) is not None}
    values = {k: as_altitude(v, f"{zone.label}: {k}", allow_inf=False) for k, v in given.items()}
    if "height_m" in values:
        if len(values) > 1:
            raise InvalidInputError(f"{zone.label}: give height_m (a building) or "
                                    "lower_m/upper_m (an airspace zone), not both")
        if values["height_m"] <= 0:
            raise InvalidInputError(f"{zone.label}: height_m must be > 0, got "
                                    f"{values['height_m']:g}")
        return -math.inf, values["height_m"]
    lower, upper = values.get("lower_m", -math.inf), values.get("upper_m", math.inf)
    if not lower < upper:
        raise InvalidInputError(f"{zone.label}: lower_m ({lower:g}) must be below upper_m "
                                f"({upper:g})")
    return lower, upper


@dataclass(frozen=True)
class GeoPlanResult3D:
    """A checked 3-D plan in both frames.

    Attributes
    ----------
    result : PlanResult
        The plan in the local frame (metres, (N, 3)), split waypoints included.
    lonlat : numpy.ndarray
        The waypoints (lon, lat) degrees, (N, 2); empty unless SUCCESS.
    altitudes_m : numpy.ndarray
        Each waypoint's altitude above home, (N,).
    clearance_m : float
        A lower bound on the geodesic horizontal clearance to every zone met at the route's
        altitudes (inf if none is met), the ways out of the ends' margins included (0 for a
        way straight down or up under a zone: the note gives its vertical gap).
    zone_clearance_m : list of float
        The same bound per zone (inf for a zone never met).
    """

    result: PlanResult
    lonlat: np.ndarray
    altitudes_m: np.ndarray
    clearance_m: float
    zone_clearance_m: list[float]

    @property
    def success(self) -> bool:
        """True if a checked route was found."""
        return self.result.status is PlanStatus.SUCCESS


class GeoEnvironment3D(GeoEnvironment):
    """Geographic zones as prisms between their limits, prepared for 3-D planning.

    Parameters
    ----------
    scenario : GeoScenario
        The zones (with ``lower_m``/``upper_m``/``height_m``) and the end points.
    clearance : float
        The global horizontal clearance, metres (a zone's ``clearance_m`` overrides it).
    start, goal : array_like, optional
        (lon, lat) degrees, overriding the scenario's.
    altitude : float
        Both ends' altitude above home, metres (the cruise altitude of a 2-D mission).
    start_altitude, goal_altitude : float, optional
        One end's own altitude, overriding ``altitude``.
    band : (float, float), optional
        The flight band, metres above home; default unlimited.
    vertical_clearance : float, optional
        β, metres; default the global clearance.
    model : {"polygon", "hull"}
        The zones' shapes flown by default: ``polygon`` (default), their exact shapes;
        ``hull``, their convex hulls (the paper's model).
    extent : array_like, optional
        More (lon, lat) points the projection must hold (see
        :class:`~igpath.io.geoenv.GeoEnvironment` and :meth:`for_ends`).

    Examples
    --------
    >>> from igpath.io.geojson import parse_geojson
    >>> square = [[[0, -0.002], [0.004, -0.002], [0.004, 0.002], [0, 0.002], [0, -0.002]]]
    >>> sc = parse_geojson({"type": "FeatureCollection", "features": [{"type": "Feature",
    ...     "properties": {"lower_m": 100}, "geometry": {"type": "Polygon",
    ...     "coordinates": square}}]})
    >>> genv = GeoEnvironment3D(sc, 10.0, start=(-0.003, 0.0), goal=(0.007, 0.0), altitude=60)
    >>> res = genv.plan()
    >>> res.success, res.altitudes_m.tolist()  # straight under the zone, 30 m below its floor
    (True, [60.0, 60.0])
    """

    def __init__(self, scenario: GeoScenario, clearance: float, *, start: Any = None,
                 goal: Any = None, altitude: float = DEFAULT_ALTITUDE_M,
                 start_altitude: float | None = None, goal_altitude: float | None = None,
                 band: Any = None, vertical_clearance: float | None = None,
                 model: str | ObstacleModel = ObstacleModel.POLYGON, extent: Any = None
                 ) -> None:
        super().__init__(scenario, clearance, start=start, goal=goal, extent=extent)
        self.model = convert_field(QueryOptions, "model", model)
        self.zone_limits = [zone_limits(z) for z in self.zones]
        self._beta = self.clearance if vertical_clearance is None else vertical_clearance
        self._band = band
        # A zone with a larger clearance is grown by the difference; its own hull stays its
        # core, so that an end point in the difference is led out, as in 2-D.
        assert self._zone_set.vertices is not None
        prisms = [Prism(self.env.input_polygons[part], *self.zone_limits[z],
                        core=self._core(self._zone_set.vertices[part] + self.env.origin, z))
                  for part, z in enumerate(self._part_zone)]
        self.env3d = Environment3D(prisms, band=band, clearance=self.env.clearance,
                                   vertical_clearance=self._beta)
        self.env3d.model.labels = self._labels()
        # The exact shapes' model, built on first use; a dict so that every view of this
        # environment (for_ends) shares it.
        self._exact: dict[str, tuple[Environment3D, list[Any], list[float]]] = {}
        zs = altitude if start_altitude is None else start_altitude
        zg = altitude if goal_altitude is None else goal_altitude
        self._set_altitudes(zs, zg)

    def _set_altitudes(self, start_altitude: Any, goal_altitude: Any) -> None:
        """Place the ends at their altitudes and check them in the default model."""
        self._altitudes = {"start": as_altitude(start_altitude, "start altitude",
                                                allow_inf=False),
                           "goal": as_altitude(goal_altitude, "goal altitude", allow_inf=False)}
        self.start_m3 = np.array([*self.start_m, self._altitudes["start"]])
        self.goal_m3 = np.array([*self.goal_m, self._altitudes["goal"]])
        self._ends3: dict[ObstacleModel, tuple[End3D, End3D]] = {}
        self.ends(self.model)  # refuse bad ends now, naming the zone

    def for_ends(self, start: Any, goal: Any, *, start_altitude: float | None = None,
                 goal_altitude: float | None = None) -> GeoEnvironment3D:
        """Return this environment for other ends, sharing the projection and the models.

        Parameters
        ----------
        start, goal : array_like
            (lon, lat) degrees.
        start_altitude, goal_altitude : float, optional
            Metres above home; default this environment's.

        Returns
        -------
        GeoEnvironment3D
            Plans equal to those of an environment built for these ends with this one's
            extent (see :meth:`igpath.io.geoenv.GeoEnvironment.for_ends`).
        """
        other = super().for_ends(start, goal)
        assert isinstance(other, GeoEnvironment3D)
        other._set_altitudes(
            self._altitudes["start"] if start_altitude is None else start_altitude,
            self._altitudes["goal"] if goal_altitude is None else goal_altitude)
        return other

    def _check_endpoint(self, lonlat: np.ndarray, xy: np.ndarray, role: str) -> None:
        """Skip the 2-D check: in 3-D an end may lie under or over a zone (see ends)."""

    # -- the two models ----------------------------------------------------------------------
    def environment(self, model: ObstacleModel) -> Environment3D:
        """Return the prepared 3-D environment of a model (the exact one built on first use)."""
        if model is ObstacleModel.HULL:
            return self.env3d
        return self._exact_model()[0]

    def _exact_model(self) -> tuple[Environment3D, list[Any], list[float]]:
        """Return the exact shapes' 3-D environment, each zone's polygons and edge bulge."""
        if "model" not in self._exact:
            alpha = self.env.clearance
            prisms, shapes, bulges = [], [[] for _ in self.zones], list(self.zone_bulge)
            parts = []
            for part, z in enumerate(self._part_zone):
                k = part - self._part_zone.index(z)
                zone = self.zones[z]
                exterior, _ = self._densified(zone.rings[k])
                holes = []
                for hole in (zone.holes[k] if k < len(zone.holes) else []):
                    xy, bulge = self._densified(np.asarray(hole, dtype=np.float64))
                    holes.append(xy)
                    bulges[z] = max(bulges[z], bulge)
                polygon = shapely.Polygon(exterior, holes)
                if not polygon.is_valid:
                    polygon = shapely.make_valid(polygon)
                parts.append((z, polygon))
                shapes[z].append(polygon)
            for z, polygon in parts:
                # The zone's own clearance beyond α, and any larger bulge of a hole's edges.
                extra = self.map_clearance[z] - alpha + (bulges[z] - self.zone_bulge[z])
                # Tangent corners, as the 2-D polygon model grows a zone: every side keeps
                # exactly the extra clearance (rounded ones keep up to 4.5 % more).
                grown = inflate_polygon(polygon, extra) if extra > 0 else polygon
                prisms.append(Prism(grown, *self.zone_limits[z],
                                    core=polygon if extra > 0 else None))
            env = Environment3D(prisms, band=self._band, clearance=alpha,
                                vertical_clearance=self._beta)
            env.model.labels = self._labels()
            geoms = [shapely.union_all(g) for g in shapes]
            self._exact["model"] = (env, geoms, bulges)
        return self._exact["model"]

    def _core(self, hull: np.ndarray, zone: int) -> np.ndarray | None:
        """Return a hull part's core: the hull itself when its zone was grown, else None."""
        return hull if self.map_clearance[zone] > self.env.clearance else None

    def _labels(self) -> list[str]:
        """Each prism's zone, as messages name it."""
        return [f"no-fly zone {self.zones[z].label}" for z in self._part_zone]

    def _inside_zone(self, lonlat: np.ndarray, z: int) -> bool:
        """Return True when (lon, lat) lies in zone ``z``'s exact shape (holes free)."""
        zone = self.zones[z]
        parts = [shapely.Polygon(r, zone.holes[k] if k < len(zone.holes) else [])
                 for k, r in enumerate(zone.rings)]
        return bool(shapely.contains_xy(shapely.union_all(parts), *lonlat))

    def _geoms(self, model: ObstacleModel) -> tuple[list[Any], list[float]]:
        """Each zone's shapes as the model flies them (map metres), and their edge bulge."""
        if model is ObstacleModel.HULL:
            return self._zone_geoms, self.zone_bulge
        _, geoms, bulges = self._exact_model()
        return geoms, bulges

    def ends(self, model: ObstacleModel) -> tuple[End3D, End3D]:
        """Return the start and goal checked in a model, with their ways out of a margin."""
        if model not in self._ends3:
            self._ends3[model] = (self._end3(self.start, self.start_m3, "start", model),
                                  self._end3(self.goal, self.goal_m3, "goal", model))
        return self._ends3[model]

    def _end3(self, lonlat: np.ndarray, point: np.ndarray, role: str,
              model: ObstacleModel) -> End3D:
        """Return an end with its way out of a margin, refusing it inside a zone there."""
        env = self.environment(model)
        text = f"{role} ({lonlat[0]:.7g}, {lonlat[1]:.7g}) at {point[2]:g} m"
        try:
            return resolve_end(env.model, point, role, model)
        except InvalidInputError as exc:
            if "band" in str(exc) or "bounds" in str(exc):
                raise
            geoms, _ = self._geoms(model)
            xy = shapely.points(point[:2])
            blocking = env.model.blocking(float(point[2]))
            zones = sorted({self._part_zone[i] for i in blocking}) or list(range(len(geoms)))
            near = min(zones, key=lambda i: float(shapely.distance(xy, geoms[i])))
            lower, upper = self.zone_limits[near]
            inside = self._inside_zone(lonlat, near) and lower < point[2] < upper
            floor = "ground" if math.isinf(lower) else f"{lower:g} m"
            ceiling = "unlimited" if math.isinf(upper) else f"{upper:g} m"
            limits = (f"({floor} to {ceiling}, clearance {self.zone_clearance[near]:g} m "
                      f"horizontal, {env.model.beta:g} m vertical)")
            if inside:
                raise InvalidInputError(f"{text} lies inside no-fly zone "
                                        f"{self.zones[near].label} {limits}") from None
            if "lies inside" in str(exc) and model is ObstacleModel.HULL:
                raise InvalidInputError(
                    f"{text} lies inside the convex cover of no-fly zone "
                    f"{self.zones[near].label} {limits}; --model polygon (the default) "
                    "flies its exact shape") from None
            reason = str(exc).split(", and ", 1)
            tail = f", and {reason[1]}" if len(reason) > 1 else ""
            raise InvalidInputError(f"{text} lies within the clearance of no-fly zone "
                                    f"{self.zones[near].label} {limits}{tail}") from None

    # -- planning ------------------------------------------------------------------------------
    def plan(self, method: str = LAYERED, *, time_limit: float | None = None,  # type: ignore[override]
             climb_cost: float = 1.0, descent_cost: float = 1.0,
             model: str | ObstacleModel | None = None, **options: Any) -> GeoPlanResult3D:
        """Plan in 3-D and return the route in both frames, checked geodesically.

        Parameters
        ----------
        method : str
            ``"layered"`` or a 2-D method (flown at the best single level).
        time_limit : float, optional
            Seconds allowed.
        climb_cost, descent_cost : float
            Cost per metre climbed and descended.
        model : {"polygon", "hull"}, optional
            The zones' shapes flown (default: the environment's ``model``).
        **options
            The method's options.

        Returns
        -------
        GeoPlanResult3D
        """
        chosen = self.model if model is None else convert_field(QueryOptions, "model", model)
        env = self.environment(chosen)
        start, goal = self.ends(chosen)
        res = env.plan(self.start_m3, self.goal_m3, method, climb_cost=climb_cost,
                       descent_cost=descent_cost, time_limit=time_limit, model=chosen,
                       **options)
        if not res.success:
            return self._failed(res, res.message)
        raw = res.path
        n_s = len(start.way) - 1 if start.in_margin else 0
        n_g = len(goal.way) - 1 if goal.in_margin else 0
        body_raw = raw[n_s:len(raw) - n_g]
        head = self._split_horizontal(raw[:n_s + 1])
        body = self._split_horizontal(body_raw)
        tail = self._split_horizontal(raw[len(raw) - n_g - 1:])
        path = np.vstack([head[:-1], body, tail[1:]])
        geoms, bulges = self._geoms(chosen)
        per_zone = self._zone_distances(body, env, geoms)
        for z, d in enumerate(per_zone):
            need = self.zone_clearance[z] * self.scale + EDGE_ALLOWANCE_M / 2 + bulges[z]
            if d < need:
                return self._failed(res, f"route passes {d:.3f} m (map) from "
                                         f"{self.zones[z].label}, below the {need:.3f} m needed")
        if float(np.hypot(path[:, 0], path[:, 1]).max()) > self.reach_m:
            return self._failed(res, "route leaves the projected area")
        lonlat = self.projection.inverse(path[:, :2])
        # The ends exactly as given, also along a vertical leg at either end (a mission
        # recognises its take-off climb by an unchanged lon/lat).
        lonlat[np.all(path[:, :2] == path[0, :2], axis=1)] = self.start
        lonlat[np.all(path[:, :2] == path[-1, :2], axis=1)] = self.goal
        bound = [(d - EDGE_ALLOWANCE_M / 2 - b) / self.scale
                 for d, b in zip(per_zone, bulges, strict=True)]
        stats = dict(res.stats)
        for end, way in ((start, head), (goal, tail[::-1])):
            if not end.in_margin:
                continue
            # A geodesic bound on what its way keeps, folded into the route's (a way down
            # or up under a zone keeps no horizontal distance from it: its vertical gap is
            # in the note).
            met = self._zone_distances(way, env, geoms)
            kept = [max(0.0, (d - EDGE_ALLOWANCE_M / 2 - b) / self.scale)
                    for d, b in zip(met, bulges, strict=True)]
            bound = [min(a, k) for a, k in zip(bound, kept, strict=True)]
            if end.direction == "horizontal":
                stats[f"reduced_clearance_{end.role}_m"] = min(kept, default=math.inf)
        res = dataclasses.replace(res, path=path, stats=stats)
        return GeoPlanResult3D(res, lonlat, path[:, 2].copy(), min(bound, default=math.inf),
                               bound)

    def _failed(self, res: PlanResult, message: str) -> GeoPlanResult3D:
        status = res.status if not res.success else PlanStatus.FAILED
        failed = dataclasses.replace(res, status=status, path=np.empty((0, 3)), length=math.inf,
                                     cost=math.inf, min_clearance=math.nan, message=message)
        return GeoPlanResult3D(failed, np.empty((0, 2)), np.empty(0), math.nan,
                               [math.inf] * len(self.zones))

    def _split_horizontal(self, path: np.ndarray) -> np.ndarray:
        """Split horizontal legs until each geodesic stays within ε/2 of its map segment."""
        out = [path[0]]
        for a, b in zip(path[:-1], path[1:], strict=True):
            if a[2] != b[2]:
                out.append(b)
                continue
            pieces = split_legs(self.projection, np.vstack([a[:2], b[:2]]))[1:]
            out.extend(np.array([p[0], p[1], a[2]]) for p in pieces)
        return np.array(out)

    def _zone_distances(self, path: np.ndarray, env: Environment3D,
                        geoms: list[Any]) -> list[float]:
        """Per zone, the smallest map distance to a leg at an altitude the zone is met."""
        model = env.model
        dist = [math.inf] * len(self.zones)
        for a, b in zip(path[:-1], path[1:], strict=True):
            if a[2] == b[2]:
                met = model.blocking(float(a[2]))
                leg = shapely.linestrings([a[:2], b[:2]]) if np.any(a[:2] != b[:2]) else \
                    shapely.points(a[:2])
            else:
                met = tuple(np.flatnonzero(model.meeting(float(a[2]), float(b[2]))).tolist())
                leg = shapely.points(a[:2])
            for z in {self._part_zone[i] for i in met}:
                dist[z] = min(dist[z], float(shapely.distance(leg, geoms[z])))
        return dist
