"""Writer ``.geojson``: the route, start, goal and zones; it reads back as the same scenario."""

from __future__ import annotations

import json
import os
from typing import Any

import numpy as np

from ..atomic import write_atomic
from ..mission import GeoMission, MissionZone
from ..registry import register_writer
from ..results import PlanOutput

__all__ = ["route_geojson", "zone_geometry", "write_route_geojson"]


def _closed(ring: np.ndarray) -> list[list[float]]:
    return np.vstack([ring, ring[:1]]).tolist()


def zone_geometry(zone: MissionZone) -> dict[str, Any]:
    """Return a zone's footprint as a GeoJSON geometry (closed rings, holes kept).

    A circle becomes the polygon that contains it (:meth:`MissionZone.polygon_rings`).
    """
    polys = []
    for k, ring in enumerate(zone.polygon_rings()):
        holes = zone.holes[k] if k < len(zone.holes) else []
        polys.append([_closed(ring)] + [_closed(h) for h in holes])
    if len(polys) == 1:
        return {"type": "Polygon", "coordinates": polys[0]}
    return {"type": "MultiPolygon", "coordinates": polys}


def route_geojson(mission: GeoMission) -> dict[str, Any]:
    """Return the route, start, goal and avoided zones as a GeoJSON FeatureCollection.

    The route is a LineString with ``role: route`` (ignored when read back) whose
    ``altitudes_m`` property holds each waypoint's altitude above home; the end points are
    Points with ``role`` start and goal; the zones keep their properties, so
    :func:`igpath.io.geojson.read_geojson` reads the file back as the same scenario.

    Parameters
    ----------
    mission : GeoMission
        The mission.

    Returns
    -------
    dict
    """
    alts = mission.altitudes
    route_props: dict[str, Any] = {"role": "route", "end": mission.end.value,
                                   **mission.properties}
    if np.all(alts == alts[0]):
        route_props["altitude_m"] = float(alts[0])
    route_props["altitudes_m"] = alts.tolist()
    features: list[dict[str, Any]] = [
        {"type": "Feature", "properties": route_props,
         "geometry": {"type": "LineString", "coordinates": mission.route.tolist()}},
        {"type": "Feature", "properties": {"role": "start"},
         "geometry": {"type": "Point", "coordinates": mission.route[0].tolist()}},
        {"type": "Feature", "properties": {"role": "goal"},
         "geometry": {"type": "Point", "coordinates": mission.route[-1].tolist()}},
    ]
    for zone in mission.zones:
        if not zone.avoided:
            continue
        props = dict(zone.properties) or ({"name": zone.name} if zone.name else {})
        features.append({"type": "Feature", "properties": props,
                         "geometry": zone_geometry(zone)})
    return {"type": "FeatureCollection", "name": mission.name, "features": features}


@register_writer(".geojson", geographic=True, description="route and zones (GeoJSON)")
def write_route_geojson(path: str | os.PathLike[str], output: PlanOutput) -> None:
    """Write the route and zones as GeoJSON (see :func:`route_geojson`)."""
    text = json.dumps(route_geojson(output.mission(path)), indent=1, allow_nan=False)
    write_atomic(path, text + "\n")
