"""Mission and map files for a geographic plan, chosen by suffix (see :mod:`igpath.io.results`).

- ``.plan``: QGroundControl plan JSON: the route as NAV_WAYPOINT items at a height above
  home, the no-fly zones as exclusion geofence polygons.
- ``.waypoints``: the ``QGC WPL 110`` text format of Mission Planner and ArduPilot.
- ``.geojson``: the route as a ``role: route`` LineString plus the start, the goal and the
  zones with their properties; :func:`igpath.io.geojson.read_geojson` reads it back.
- ``.kml``: the route and the zones for Google Earth.

Every mission starts at home (the start): the first waypoint is the start itself at the
mission altitude, then the route's turning points, ending over the goal. ``speed``, when
given, adds a DO_CHANGE_SPEED item before the first waypoint.
"""

from __future__ import annotations

import json
import math
import os
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from .atomic import write_atomic
from .geojson import NoFlyZone
from .results import PlanOutput, register_writer

__all__ = [
    "GeoMission",
    "mission_items",
    "plan_document",
    "waypoints_text",
    "route_geojson",
    "kml_document",
    "write_plan",
    "write_waypoints",
    "write_route_geojson",
    "write_kml",
    "MAV_CMD_NAV_WAYPOINT",
    "MAV_CMD_DO_CHANGE_SPEED",
    "MAV_FRAME_GLOBAL",
    "MAV_FRAME_GLOBAL_RELATIVE_ALT",
    "MAV_FRAME_MISSION",
]

MAV_CMD_NAV_WAYPOINT = 16
MAV_CMD_DO_CHANGE_SPEED = 178
MAV_FRAME_GLOBAL = 0
MAV_FRAME_GLOBAL_RELATIVE_ALT = 3
MAV_FRAME_MISSION = 2
_MAV_TYPE_QUADROTOR = 2
_MAV_AUTOPILOT_GENERIC = 0
_KML_NS = "http://www.opengis.net/kml/2.2"


def _check_number(value: Any, what: str, *, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise InvalidInputError(f"{what}: expected a finite number, got {value!r}")
    if value < 0 or (positive and value == 0):
        raise InvalidInputError(f"{what}: must be {'> 0' if positive else '>= 0'}, got {value!r}")
    return float(value)


@dataclass(frozen=True)
class GeoMission:
    """A route in lon/lat with the zones it avoids and the settings of the mission.

    Parameters
    ----------
    route : numpy.ndarray
        Waypoints (lon, lat) degrees, shape (N >= 2, 2), start first.
    zones : sequence of NoFlyZone
        The no-fly zones (written as geofence exclusion polygons and map features).
    altitude : float
        Metres above home for every waypoint.
    speed : float, optional
        Metres per second; adds a DO_CHANGE_SPEED item and sets the plan's speeds.
    acceptance_radius : float
        Metres; 0 lets the autopilot use its default.
    home_altitude : float
        Home's altitude above mean sea level, metres (0 when unknown; it does not move the
        waypoints, which are relative to home).
    name : str
        A label for the files.
    properties : dict
        Extra properties of the route feature (method, length, clearance...).
    """

    route: np.ndarray
    zones: Sequence[NoFlyZone] = ()
    altitude: float = 60.0
    speed: float | None = None
    acceptance_radius: float = 0.0
    home_altitude: float = 0.0
    name: str = "igpath route"
    properties: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        from ..geometry.coercion import as_vertices

        route = as_vertices(self.route, "route")
        if route.ndim != 2 or route.shape[1] != 2 or len(route) < 2:
            raise InvalidInputError(f"route: expected (lon, lat) waypoints, shape (N >= 2, 2), "
                                    f"got shape {route.shape}")
        object.__setattr__(self, "route", route)
        _check_number(self.altitude, "altitude", positive=True)
        if self.speed is not None:
            _check_number(self.speed, "speed", positive=True)
        _check_number(self.acceptance_radius, "acceptance_radius")
        if (isinstance(self.home_altitude, bool) or not isinstance(self.home_altitude, int | float)
                or not math.isfinite(self.home_altitude)):
            raise InvalidInputError(f"home_altitude: expected a finite number, got "
                                    f"{self.home_altitude!r}")

    @property
    def home(self) -> np.ndarray:
        """The home position (the start), (lon, lat)."""
        return self.route[0]


def mission_items(mission: GeoMission) -> list[dict[str, Any]]:
    """Return the mission items (after home): speed change, if any, then the waypoints.

    Parameters
    ----------
    mission : GeoMission
        The mission.

    Returns
    -------
    list of dict
        ``{"command", "frame", "params": [p1..p7]}`` with ``p5, p6, p7 = lat, lon, alt``;
        a NaN yaw means "leave the heading alone".
    """
    items: list[dict[str, Any]] = []
    if mission.speed is not None:
        items.append({"command": MAV_CMD_DO_CHANGE_SPEED, "frame": MAV_FRAME_MISSION,
                      "params": [1.0, float(mission.speed), -1.0, 0.0, 0.0, 0.0, 0.0]})
    for lon, lat in mission.route:
        items.append({"command": MAV_CMD_NAV_WAYPOINT, "frame": MAV_FRAME_GLOBAL_RELATIVE_ALT,
                      "params": [0.0, float(mission.acceptance_radius), 0.0, math.nan,
                                 float(lat), float(lon), float(mission.altitude)]})
    return items


def plan_document(mission: GeoMission) -> dict[str, Any]:
    """Return the QGroundControl ``.plan`` document (JSON-ready).

    Parameters
    ----------
    mission : GeoMission
        The mission.

    Returns
    -------
    dict
        ``fileType "Plan"``, ``mission.items`` as ``SimpleItem`` entries (frame 3,
        ``AltitudeMode`` 1, params with a null yaw), ``plannedHomePosition`` at the start,
        ``geoFence.polygons`` holding each zone (each MultiPolygon part) as an exclusion
        polygon in [lat, lon] order, and no rally points.
    """
    items = []
    for seq, item in enumerate(mission_items(mission), start=1):
        params = [None if math.isnan(p) else p for p in item["params"]]
        entry: dict[str, Any] = {"autoContinue": True, "command": item["command"],
                                 "doJumpId": seq, "frame": item["frame"], "params": params,
                                 "type": "SimpleItem"}
        if item["command"] == MAV_CMD_NAV_WAYPOINT:
            entry.update({"AMSLAltAboveTerrain": None, "Altitude": float(mission.altitude),
                          "AltitudeMode": 1})
        items.append(dict(sorted(entry.items())))
    polygons = [{"inclusion": False, "polygon": ring[:, ::-1].tolist(), "version": 1}
                for zone in mission.zones for ring in zone.rings]
    home = mission.home
    speed = mission.speed
    return {
        "fileType": "Plan",
        "geoFence": {"circles": [], "polygons": polygons, "version": 2},
        "groundStation": "QGroundControl",
        "mission": {
            "cruiseSpeed": speed if speed is not None else 15.0,
            "firmwareType": _MAV_AUTOPILOT_GENERIC,
            "globalPlanAltitudeMode": 1,
            "hoverSpeed": speed if speed is not None else 5.0,
            "items": items,
            "plannedHomePosition": [float(home[1]), float(home[0]), float(mission.home_altitude)],
            "vehicleType": _MAV_TYPE_QUADROTOR,
            "version": 2,
        },
        "rallyPoints": {"points": [], "version": 2},
        "version": 1,
    }


def _fmt(value: float, decimals: int) -> str:
    return f"{value:.{decimals}f}"


def waypoints_text(mission: GeoMission) -> str:
    """Return the mission as ``QGC WPL 110`` text (Mission Planner, ArduPilot).

    Each row has 12 tab-separated columns: index, current, frame, command, param1–4,
    latitude, longitude, altitude, autocontinue. Row 0 is home (the start, frame 0, at
    ``home_altitude`` above sea level); the others follow :func:`mission_items` (yaw 0).

    Parameters
    ----------
    mission : GeoMission
        The mission.

    Returns
    -------
    str
        The file's content.
    """
    home = mission.home
    rows = [[0, 1, MAV_FRAME_GLOBAL, MAV_CMD_NAV_WAYPOINT, 0.0, 0.0, 0.0, 0.0,
             float(home[1]), float(home[0]), float(mission.home_altitude), 1]]
    for seq, item in enumerate(mission_items(mission), start=1):
        p = [0.0 if math.isnan(v) else v for v in item["params"]]
        rows.append([seq, 0, item["frame"], item["command"], *p, 1])
    lines = ["QGC WPL 110"]
    for r in rows:
        cells = [str(r[0]), str(r[1]), str(r[2]), str(r[3])]
        cells += [_fmt(v, 8) for v in r[4:8]]
        cells += [_fmt(r[8], 10), _fmt(r[9], 10), _fmt(r[10], 6), str(r[11])]
        lines.append("\t".join(cells))
    return "\n".join(lines) + "\n"


def route_geojson(mission: GeoMission) -> dict[str, Any]:
    """Return the route, start, goal and zones as a GeoJSON FeatureCollection.

    The route is a LineString with ``role: route`` (ignored when read back), the end points
    are Points with ``role`` start and goal, and the zones keep their properties, so
    :func:`igpath.io.geojson.read_geojson` reads the file back as the same scenario.

    Parameters
    ----------
    mission : GeoMission
        The mission.

    Returns
    -------
    dict
    """
    route_props = {"role": "route", "altitude_m": float(mission.altitude), **mission.properties}
    features: list[dict[str, Any]] = [
        {"type": "Feature", "properties": route_props,
         "geometry": {"type": "LineString", "coordinates": mission.route.tolist()}},
        {"type": "Feature", "properties": {"role": "start"},
         "geometry": {"type": "Point", "coordinates": mission.route[0].tolist()}},
        {"type": "Feature", "properties": {"role": "goal"},
         "geometry": {"type": "Point", "coordinates": mission.route[-1].tolist()}},
    ]
    for zone in mission.zones:
        features.append({"type": "Feature", "properties": dict(zone.properties),
                         "geometry": zone.to_geometry()})
    return {"type": "FeatureCollection", "name": mission.name, "features": features}


def _coords(points: np.ndarray, altitude: float) -> str:
    return " ".join(f"{_fmt(lon, 10)},{_fmt(lat, 10)},{_fmt(altitude, 3)}" for lon, lat in points)


def _sub(parent: ET.Element, tag: str, text: str | None = None) -> ET.Element:
    el = ET.SubElement(parent, f"{{{_KML_NS}}}{tag}")
    if text is not None:
        el.text = text
    return el


def kml_document(mission: GeoMission) -> bytes:
    """Return the route (at its altitude above ground) and the zones as KML 2.2.

    Parameters
    ----------
    mission : GeoMission
        The mission.

    Returns
    -------
    bytes
        UTF-8 XML.
    """
    ET.register_namespace("", _KML_NS)
    root = ET.Element(f"{{{_KML_NS}}}kml")
    doc = _sub(root, "Document")
    _sub(doc, "name", mission.name)
    for style_id, line, width, poly in (("zone", "ff0000b4", "1.5", "590000ff"),
                                        ("route", "ffff7f00", "3", None)):
        style = _sub(doc, "Style")
        style.set("id", style_id)
        ls = _sub(style, "LineStyle")
        _sub(ls, "color", line)
        _sub(ls, "width", width)
        if poly is not None:
            _sub(_sub(style, "PolyStyle"), "color", poly)
    folder = _sub(doc, "Folder")
    _sub(folder, "name", "No-fly zones")
    for zone in mission.zones:
        pm = _sub(folder, "Placemark")
        _sub(pm, "name", zone.name or f"zone (feature {zone.feature})")
        _sub(pm, "styleUrl", "#zone")
        parent = _sub(pm, "MultiGeometry") if len(zone.rings) > 1 else pm
        for k, ring in enumerate(zone.rings):
            poly = _sub(parent, "Polygon")
            _sub(poly, "tessellate", "1")
            outer = _sub(_sub(poly, "outerBoundaryIs"), "LinearRing")
            _sub(outer, "coordinates", _coords(np.vstack([ring, ring[:1]]), 0.0))
            for hole in zone.holes[k] if k < len(zone.holes) else []:
                inner = _sub(_sub(poly, "innerBoundaryIs"), "LinearRing")
                _sub(inner, "coordinates", _coords(np.vstack([hole, hole[:1]]), 0.0))
    pm = _sub(doc, "Placemark")
    _sub(pm, "name", "Route")
    _sub(pm, "styleUrl", "#route")
    line = _sub(pm, "LineString")
    _sub(line, "altitudeMode", "relativeToGround")
    _sub(line, "coordinates", _coords(mission.route, mission.altitude))
    for name, point in (("Start", mission.route[0]), ("Goal", mission.route[-1])):
        pm = _sub(doc, "Placemark")
        _sub(pm, "name", name)
        _sub(_sub(pm, "Point"), "coordinates", _coords(point[None, :], 0.0))
    ET.indent(root)
    return ET.tostring(root, encoding="utf-8", xml_declaration=True) + b"\n"


def _mission(path: str | os.PathLike[str], output: PlanOutput) -> GeoMission:
    if output.geo is None:
        raise InvalidInputError(
            f"{path}: mission files need a geographic scenario (a .geojson input)")
    return output.geo


@register_writer(".plan")
def write_plan(path: str | os.PathLike[str], output: PlanOutput) -> None:
    """Write a QGroundControl ``.plan`` file (see :func:`plan_document`)."""
    text = json.dumps(plan_document(_mission(path, output)), indent=4, allow_nan=False)
    write_atomic(path, text + "\n")


@register_writer(".waypoints")
def write_waypoints(path: str | os.PathLike[str], output: PlanOutput) -> None:
    """Write a ``QGC WPL 110`` ``.waypoints`` file (see :func:`waypoints_text`)."""
    write_atomic(path, waypoints_text(_mission(path, output)))


@register_writer(".geojson")
def write_route_geojson(path: str | os.PathLike[str], output: PlanOutput) -> None:
    """Write the route and zones as GeoJSON (see :func:`route_geojson`)."""
    text = json.dumps(route_geojson(_mission(path, output)), indent=1, allow_nan=False)
    write_atomic(path, text + "\n")


@register_writer(".kml")
def write_kml(path: str | os.PathLike[str], output: PlanOutput) -> None:
    """Write the route and zones as KML (see :func:`kml_document`)."""
    write_atomic(path, kml_document(_mission(path, output)))
