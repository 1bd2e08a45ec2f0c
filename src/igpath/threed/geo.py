"""3-D planning among geographic zones: each zone between its lower and upper limit.

A GeoJSON zone may carry ``lower_m`` and ``upper_m`` (metres above home; either may be left
out for "unlimited"), and a building ``height_m`` (from the ground up to that height). A
zone without any of them is unlimited, as in 2-D. :class:`GeoEnvironment3D` prepares the
zones exactly as :class:`~igpath.io.geoenv.GeoEnvironment` does (projection, edge bows, each
zone's own clearance grown into its footprint), makes every zone part a
:class:`~igpath.Prism` between its limits, and plans with the 3-D planners. The geodesic
promise holds per altitude: every horizontal leg keeps each zone that blocks its altitude at
least the zone's clearance away (geodesically), every vertical leg keeps each zone whose
limits (widened by β) it passes that far away, checked after planning as in 2-D.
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
from ..io.geoenv import EDGE_ALLOWANCE_M, GeoEnvironment
from ..io.geojson import GeoScenario, NoFlyZone
from ..planning.base import PlanResult, PlanStatus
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
        altitudes (inf if none is met).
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
                 band: Any = None, vertical_clearance: float | None = None) -> None:
        super().__init__(scenario, clearance, start=start, goal=goal)
        self.zone_limits = [zone_limits(z) for z in self.zones]
        prisms = [Prism(self.env.input_polygons[part], *self.zone_limits[z])
                  for part, z in enumerate(self._part_zone)]
        beta = self.clearance if vertical_clearance is None else vertical_clearance
        self.env3d = Environment3D(prisms, band=band, clearance=self.env.clearance,
                                   vertical_clearance=beta)
        zs = altitude if start_altitude is None else start_altitude
        zg = altitude if goal_altitude is None else goal_altitude
        self.start_m3 = self._end3(self.start, self.start_m, zs, "start")
        self.goal_m3 = self._end3(self.goal, self.goal_m, zg, "goal")

    def _check_endpoint(self, lonlat: np.ndarray, xy: np.ndarray, role: str) -> None:
        """Skip the 2-D check: in 3-D an end may lie under or over a zone (see _end3)."""

    def _end3(self, lonlat: np.ndarray, xy: np.ndarray, z: Any, role: str) -> np.ndarray:
        """Return an end in metres with its altitude, refusing it inside a zone there."""
        point = np.array([xy[0], xy[1], as_altitude(z, f"{role} altitude", allow_inf=False)])
        model = self.env3d.model
        text = f"{role} ({lonlat[0]:.7g}, {lonlat[1]:.7g}) at {point[2]:g} m"
        try:
            return model.check_endpoint(point, role)
        except InvalidInputError as exc:
            if "band" in str(exc):
                raise
            blocking = model.blocking(float(point[2]))
            zones = sorted({self._part_zone[i] for i in blocking})
            near = min(zones, key=lambda i: float(shapely.distance(
                shapely.points(xy), self._zone_geoms[i])))
            lower, upper = self.zone_limits[near]
            inside = float(shapely.distance(shapely.points(xy), self._zone_geoms[near])) == 0
            where = "inside" if inside and lower < point[2] < upper else "within the clearance of"
            floor = "ground" if math.isinf(lower) else f"{lower:g} m"
            ceiling = "unlimited" if math.isinf(upper) else f"{upper:g} m"
            raise InvalidInputError(
                f"{text} lies {where} no-fly zone {self.zones[near].label} ({floor} to "
                f"{ceiling}, clearance {self.zone_clearance[near]:g} m horizontal, "
                f"{model.beta:g} m vertical)") from None

    def plan(self, method: str = LAYERED, *, time_limit: float | None = None,  # type: ignore[override]
             climb_cost: float = 1.0, descent_cost: float = 1.0,
             **options: Any) -> GeoPlanResult3D:
        """Plan in 3-D and return the route in both frames, checked geodesically.

        Parameters
        ----------
        method : str
            ``"layered"`` or a 2-D method (flown at the best single level).
        time_limit : float, optional
            Seconds allowed.
        climb_cost, descent_cost : float
            Cost per metre climbed and descended.
        **options
            The method's options.

        Returns
        -------
        GeoPlanResult3D
        """
        res = self.env3d.plan(self.start_m3, self.goal_m3, method, climb_cost=climb_cost,
                              descent_cost=descent_cost, time_limit=time_limit, **options)
        if not res.success:
            return self._failed(res, res.message)
        path = self._split_horizontal(res.path)
        per_zone = self._zone_distances(path)
        for z, d in enumerate(per_zone):
            need = self.zone_clearance[z] * self.scale + EDGE_ALLOWANCE_M / 2 + self.zone_bulge[z]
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
                 for d, b in zip(per_zone, self.zone_bulge, strict=True)]
        res = dataclasses.replace(res, path=path)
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
            out.extend(np.array([p[0], p[1], a[2]]) for p in self._split(a[:2], b[:2], 0))
        return np.array(out)

    def _zone_distances(self, path: np.ndarray) -> list[float]:
        """Per zone, the smallest map distance to a leg at an altitude the zone is met."""
        model = self.env3d.model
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
                dist[z] = min(dist[z], float(shapely.distance(leg, self._zone_geoms[z])))
        return dist
