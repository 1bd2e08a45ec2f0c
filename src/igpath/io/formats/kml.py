"""Writer ``.kml``: the route in 3-D and the zones between their limits, for Google Earth.

Altitudes are ``relativeToGround``: igpath's altitudes are metres above home over flat ground
at home's height, so this is exact where the ground is flat and an approximation elsewhere.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET

import numpy as np

from ..atomic import write_atomic
from ..mission import GeoMission, MissionZone
from ..registry import register_writer
from ..results import PlanOutput

__all__ = ["kml_document", "write_kml"]

_KML_NS = "http://www.opengis.net/kml/2.2"


def _coords(points: np.ndarray, altitude: float | np.ndarray) -> str:
    alts = np.broadcast_to(np.asarray(altitude, dtype=np.float64), (len(points),))
    return " ".join(f"{lon:.10f},{lat:.10f},{alt:.3f}"
                    for (lon, lat), alt in zip(points, alts, strict=True))


def _sub(parent: ET.Element, tag: str, text: str | None = None) -> ET.Element:
    el = ET.SubElement(parent, f"{{{_KML_NS}}}{tag}")
    if text is not None:
        el.text = text
    return el


def _polygon(parent: ET.Element, ring: np.ndarray, holes: list[np.ndarray], altitude: float,
             *, mode: str, extrude: bool) -> None:
    poly = _sub(parent, "Polygon")
    if extrude:
        _sub(poly, "extrude", "1")
    if mode == "clampToGround":
        _sub(poly, "tessellate", "1")
    _sub(poly, "altitudeMode", mode)
    for tag, r in [("outerBoundaryIs", ring)] + [("innerBoundaryIs", h) for h in holes]:
        _sub(_sub(_sub(poly, tag), "LinearRing"), "coordinates",
             _coords(np.vstack([r, r[:1]]), altitude))


def _walls(parent: ET.Element, ring: np.ndarray, low: float, high: float) -> None:
    """One vertical quad per edge of ``ring`` from ``low`` to ``high`` metres."""
    closed = np.vstack([ring, ring[:1]])
    for a, b in zip(closed[:-1], closed[1:], strict=True):
        poly = _sub(parent, "Polygon")
        _sub(poly, "altitudeMode", "relativeToGround")
        _sub(_sub(_sub(poly, "outerBoundaryIs"), "LinearRing"), "coordinates",
             _coords(np.array([a, b, b, a, a]), np.array([low, low, high, high, low])))


def _zone(folder: ET.Element, zone: MissionZone) -> None:
    pm = _sub(folder, "Placemark")
    _sub(pm, "name", zone.name or zone.label)
    _sub(pm, "description", f"{zone.restriction}: {zone.reason}; {zone.limits_text()}")
    _sub(pm, "styleUrl", "#zone")
    rings = zone.polygon_rings()
    holes = [zone.holes[k] if k < len(zone.holes) else [] for k in range(len(rings))]
    geom = _sub(pm, "MultiGeometry")
    low = zone.lower_m if zone.lower_m is not None and zone.lower_m > 0 else None
    for ring, hs in zip(rings, holes, strict=True):
        if zone.upper_m is None and low is None:  # ground to unlimited: its footprint
            _polygon(geom, ring, hs, 0.0, mode="clampToGround", extrude=False)
        elif low is None:  # from the ground up to the ceiling: one extruded polygon
            _polygon(geom, ring, hs, float(zone.upper_m), mode="relativeToGround", extrude=True)
        elif zone.upper_m is None:  # a floor, no ceiling: the floor
            _polygon(geom, ring, hs, low, mode="relativeToGround", extrude=False)
        else:  # floating between floor and ceiling: floor, ceiling and walls
            for alt in (low, float(zone.upper_m)):
                _polygon(geom, ring, hs, alt, mode="relativeToGround", extrude=False)
            for r in [ring, *hs]:
                _walls(geom, r, low, float(zone.upper_m))


def kml_document(mission: GeoMission) -> bytes:
    """Return the route (3-D, extruded to the ground) and the avoided zones as KML 2.2.

    Zones with limits are drawn between them (relative to the ground): up from the ground to
    the ceiling as an extruded polygon, a floating zone as floor, ceiling and walls; a zone
    with no limits as its footprint on the ground.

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
                                        ("route", "ffff7f00", "3", "40ff7f00")):
        style = _sub(doc, "Style")
        style.set("id", style_id)
        ls = _sub(style, "LineStyle")
        _sub(ls, "color", line)
        _sub(ls, "width", width)
        _sub(_sub(style, "PolyStyle"), "color", poly)
    folder = _sub(doc, "Folder")
    _sub(folder, "name", "No-fly zones")
    for zone in mission.zones:
        if zone.avoided:
            _zone(folder, zone)
    pm = _sub(doc, "Placemark")
    _sub(pm, "name", "Route")
    _sub(pm, "styleUrl", "#route")
    line = _sub(pm, "LineString")
    _sub(line, "extrude", "1")
    _sub(line, "altitudeMode", "relativeToGround")
    _sub(line, "coordinates", _coords(mission.route, mission.altitudes))
    for name, k in (("Start", 0), ("Goal", -1)):
        pm = _sub(doc, "Placemark")
        _sub(pm, "name", name)
        point = _sub(pm, "Point")
        _sub(point, "altitudeMode", "relativeToGround")
        _sub(point, "coordinates", _coords(mission.route[k][None, :], mission.altitudes[k]))
    ET.indent(root)
    return ET.tostring(root, encoding="utf-8", xml_declaration=True) + b"\n"


@register_writer(".kml", geographic=True, description="route and zones for Google Earth (KML)")
def write_kml(path: str | os.PathLike[str], output: PlanOutput) -> None:
    """Write the route and zones as KML (see :func:`kml_document`)."""
    write_atomic(path, kml_document(output.mission(path)))
