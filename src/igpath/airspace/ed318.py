"""Read EUROCAE ED-318 geozone files (a GeoJSON FeatureCollection, ED-269's successor).

Each Feature is a zone. Its ``properties`` carry ``identifier``, ``name`` and ``message``
(texts: a string or a list of ``{text, lang}``; English preferred), ``type`` (PROHIBITED,
REQ_AUTHORIZATION — with a z —, CONDITIONAL, NO_RESTRICTION, or USPACE, read as requiring
authorisation since a U-space flight needs its services) and ``limitedApplicability[]``
(``startDateTime``, ``endDateTime``, ``schedule[]``; none means always). Its ``geometry`` is a
Polygon, a MultiPolygon, a Point with ``extent {subType: "Circle", radius}`` (metres), or a
GeometryCollection of those, each with a ``layer {upper, upperReference, lower,
lowerReference, uom}`` (references AGL, AMSL, WGS84; ``uom`` m or ft, m when absent), as in
EUROCONTROL's LayeredGeoJSON. A ``layer`` in the feature's ``properties`` is accepted for a
geometry that has none. See :mod:`igpath.airspace.reading` for strict and lenient reading.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from ..errors import InvalidInputError
from .reading import (
    check_limits,
    feature_label,
    finish_zones,
    kind,
    read_applicability,
    read_circle,
    read_identifier,
    read_limit,
    read_polygon,
    read_uspace_class,
    text_of,
)
from .zones import GeoZone, Limit, Restriction, ZoneFile, ZoneVolume

__all__ = ["parse_ed318", "looks_like_ed318"]

_KEPT = ("country", "variant", "restrictionConditions", "region", "reason", "otherReasonInfo",
         "regulationExemption", "zoneAuthority", "extendedProperties")
_MAX_COLLECTION_DEPTH = 4


def looks_like_ed318(data: Any) -> bool:
    """Tell whether decoded JSON is a FeatureCollection of ED-318 zones.

    A plain GeoJSON FeatureCollection (hand-drawn no-fly zones) is not: among its first
    features one must carry an ED-318 ``type`` or ``identifier`` property, or a ``layer``.
    An empty collection is taken as ED-318 with no zones.
    """
    if not isinstance(data, Mapping) or data.get("type") != "FeatureCollection":
        return False
    features = data.get("features")
    if not isinstance(features, list) or not features:
        return True
    return any(_has_ed318_marks(f) for f in features[:5])


def _has_ed318_marks(feature: Any) -> bool:
    if not isinstance(feature, Mapping):
        return False
    props, geometry = feature.get("properties"), feature.get("geometry")
    if isinstance(props, Mapping) and ("layer" in props or "identifier" in props
                                       or "limitedApplicability" in props):
        return True
    return isinstance(geometry, Mapping) and ("layer" in geometry or "geometries" in geometry)


def parse_ed318(data: Any) -> ZoneFile:
    """Validate a decoded ED-318 FeatureCollection and return its zones.

    Parameters
    ----------
    data : dict
        The decoded file.

    Returns
    -------
    ZoneFile

    Raises
    ------
    InvalidInputError
        Naming the feature (index and identifier) and the field.

    Examples
    --------
    >>> zf = parse_ed318({"type": "FeatureCollection", "features": [{"type": "Feature",
    ...     "properties": {"identifier": "T2", "type": "REQ_AUTHORIZATION",
    ...                    "name": [{"text": "Test", "lang": "en-GB"}]},
    ...     "geometry": {"type": "Point", "coordinates": [-0.45, 51.47],
    ...                  "extent": {"subType": "Circle", "radius": 300},
    ...                  "layer": {"lower": 0, "lowerReference": "AGL", "upper": 300,
    ...                            "upperReference": "AMSL", "uom": "ft"}}}]})
    >>> z = zf.zones[0]
    >>> z.restriction.name, z.name, round(z.volumes[0].upper.value_m, 2)
    ('REQ_AUTHORISATION', 'Test', 91.44)
    """
    if not isinstance(data, Mapping):
        raise InvalidInputError(f"ED-318: expected a FeatureCollection object, got {kind(data)}")
    if data.get("type") != "FeatureCollection":
        raise InvalidInputError(f"ED-318: expected type 'FeatureCollection', got "
                                f"{data.get('type')!r:.40}")
    features = data.get("features")
    if not isinstance(features, list):
        raise InvalidInputError(f"ED-318: 'features' must be a list, got {kind(features)}")
    zones = [_read_feature(i, f) for i, f in enumerate(features)]
    meta = data.get("metadata")
    description = text_of(meta.get("description")) if isinstance(meta, Mapping) else ""
    return ZoneFile(finish_zones(zones), "ed318", text_of(data.get("name")),
                    description or text_of(data.get("description")))


def _read_feature(index: int, feature: Any) -> GeoZone:
    if not isinstance(feature, Mapping):
        raise InvalidInputError(f"feature {index}: expected a Feature object, got "
                                f"{kind(feature)}")
    props = feature.get("properties")
    if not isinstance(props, Mapping):
        raise InvalidInputError(f"feature {index}: 'properties' must be an object, got "
                                f"{kind(props)}")
    notes: list[str] = []
    identifier = read_identifier(props.get("identifier", feature.get("id")), index, notes)
    what = feature_label(index, identifier)
    published = props.get("type")
    if isinstance(published, str) and published.strip().upper() == "USPACE":
        notes.append("type USPACE (U-space airspace) read as REQ_AUTHORISATION")
        restriction = Restriction.REQ_AUTHORISATION
    else:
        restriction = Restriction.parse(published, f"{what}: type")
    geometry = feature.get("geometry")
    volumes = _read_geometry(geometry, props.get("layer"), f"{what}: geometry", notes, 0)
    applicability = read_applicability(props.get("limitedApplicability"),
                                       f"{what}: limitedApplicability", ed269=False)
    kept = {k: props[k] for k in _KEPT if k in props}
    kept["uSpaceClass"] = read_uspace_class(props.get("uSpaceClass"))
    return GeoZone(index, identifier, text_of(props.get("name")), restriction, tuple(volumes),
                   applicability, text_of(props.get("message")), source="ed318",
                   published_type=str(published), properties=kept, notes=tuple(notes))


def _read_geometry(geometry: Any, fallback_layer: Any, what: str, notes: list[str],
                   depth: int) -> list[ZoneVolume]:
    if not isinstance(geometry, Mapping):
        raise InvalidInputError(f"{what}: expected a geometry object, got {kind(geometry)}")
    gtype = geometry.get("type")
    if gtype == "GeometryCollection":
        parts = geometry.get("geometries")
        if not isinstance(parts, list) or not parts:
            raise InvalidInputError(f"{what}: a GeometryCollection needs a non-empty "
                                    "'geometries' list")
        if depth >= _MAX_COLLECTION_DEPTH:
            raise InvalidInputError(f"{what}: GeometryCollections nested too deeply")
        return [v for k, part in enumerate(parts)
                for v in _read_geometry(part, fallback_layer, f"{what}.geometries[{k}]", notes,
                                        depth + 1)]
    layer = geometry.get("layer", fallback_layer)
    coords = geometry.get("coordinates")
    if gtype == "Point":
        extent = geometry.get("extent")
        if not isinstance(extent, Mapping) or extent.get("subType") != "Circle":
            raise InvalidInputError(f"{what}: a Point is a zone only with extent "
                                    "{subType: 'Circle', radius}")
        lower, upper = _read_layer(layer, what)
        center, radius = read_circle(coords, extent.get("radius"), what)
        return [ZoneVolume(lower, upper, center=center, radius_m=radius)]
    if gtype == "Polygon":
        polygons = [coords]
    elif gtype == "MultiPolygon":
        if not isinstance(coords, list) or not coords:
            raise InvalidInputError(f"{what}: MultiPolygon coordinates must be a non-empty list")
        polygons = coords
    else:
        raise InvalidInputError(f"{what}: type must be Polygon, MultiPolygon, Point (with a "
                                f"Circle extent) or GeometryCollection, got {gtype!r:.40}")
    lower, upper = _read_layer(layer, what)
    out = []
    for k, poly in enumerate(polygons):
        where = f"{what}: coordinates" + (f"[{k}]" if gtype == "MultiPolygon" else "")
        exterior, holes = read_polygon(poly, where, notes)
        out.append(ZoneVolume(lower, upper, exterior=exterior, holes=holes))
    return out


def _read_layer(layer: Any, what: str) -> tuple[Limit, Limit]:
    where = f"{what}: layer"
    if not isinstance(layer, Mapping):
        raise InvalidInputError(f"{where}: expected {{upper, upperReference, lower, "
                                f"lowerReference, uom}}, got {kind(layer)}")
    unit = layer.get("uom", "m")
    lower = read_limit(layer.get("lower"), unit, layer.get("lowerReference"), f"{where}.lower",
                       missing=0.0)
    upper = read_limit(layer.get("upper"), unit, layer.get("upperReference"), f"{where}.upper",
                       missing=math.inf)
    check_limits(lower, upper, where)
    return lower, upper
