"""Read EUROCAE ED-269 geozone files (JSON: ``{title, description, features[]}``).

Each feature is a zone: ``identifier``, ``name``, ``restriction`` (PROHIBITED,
REQ_AUTHORISATION, CONDITIONAL, NO_RESTRICTION), ``message``, ``applicability[]``
(``permanent`` YES/NO, ``startDateTime``, ``endDateTime``, ``schedule[]`` of ``day[]`` with
``startTime``/``endTime``) and ``geometry[]``, its volumes: ``uomDimensions`` (M or FT),
``lowerLimit``/``upperLimit`` with ``lowerVerticalReference``/``upperVerticalReference``
(AGL or AMSL) and a ``horizontalProjection``, either a ``Polygon`` (``coordinates``: rings of
``[lon, lat]``) or a ``Circle`` (``center`` ``[lon, lat]``, ``radius`` in metres). Field names
follow the public schema in interuss/uas_standards (``eurocae_ed269.py``). A missing
``lowerLimit`` is the ground and a missing ``upperLimit`` unlimited (the schema allows
null for both). See :mod:`igpath.airspace.reading` for what is read strictly and what
leniently.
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
from .zones import GeoZone, Restriction, ZoneFile, ZoneVolume

__all__ = ["parse_ed269", "looks_like_ed269"]

# Kept on the zone as published, not interpreted.
_KEPT = ("country", "type", "restrictionConditions", "region", "reason", "otherReasonInfo",
         "regulationExemption", "zoneAuthority", "extendedProperties")


def looks_like_ed269(data: Any) -> bool:
    """Tell whether decoded JSON has ED-269's shape: ``features`` whose ``geometry`` is a list."""
    if not isinstance(data, Mapping) or data.get("type") == "FeatureCollection":
        return False
    features = data.get("features")
    if not isinstance(features, list):
        return False
    return all(isinstance(f, Mapping) and isinstance(f.get("geometry"), list)
               for f in features[:5])


def parse_ed269(data: Any) -> ZoneFile:
    """Validate decoded ED-269 JSON and return its zones.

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
    >>> zf = parse_ed269({"features": [{"identifier": "T1", "restriction": "PROHIBITED",
    ...     "applicability": [{"permanent": "YES"}],
    ...     "geometry": [{"uomDimensions": "FT", "lowerLimit": 0, "upperLimit": 400,
    ...                   "lowerVerticalReference": "AGL", "upperVerticalReference": "AGL",
    ...                   "horizontalProjection": {"type": "Circle", "center": [-0.45, 51.47],
    ...                                            "radius": 500}}]}]})
    >>> z = zf.zones[0]
    >>> z.restriction.name, round(z.volumes[0].upper.value_m, 2), z.volumes[0].radius_m
    ('PROHIBITED', 121.92, 500.0)
    """
    if not isinstance(data, Mapping):
        raise InvalidInputError(f"ED-269: expected an object with 'features', got {kind(data)}")
    features = data.get("features")
    if not isinstance(features, list):
        raise InvalidInputError(f"ED-269: 'features' must be a list, got {kind(features)}")
    zones = [_read_feature(i, f) for i, f in enumerate(features)]
    return ZoneFile(finish_zones(zones), "ed269", text_of(data.get("title")),
                    text_of(data.get("description")))


def _read_feature(index: int, feature: Any) -> GeoZone:
    if not isinstance(feature, Mapping):
        raise InvalidInputError(f"feature {index}: expected an object, got {kind(feature)}")
    notes: list[str] = []
    identifier = read_identifier(feature.get("identifier"), index, notes)
    what = feature_label(index, identifier)
    restriction = Restriction.parse(feature.get("restriction"), f"{what}: restriction")
    volumes = feature.get("geometry")
    if not isinstance(volumes, list) or not volumes:
        raise InvalidInputError(f"{what}: geometry must be a non-empty list of volumes, got "
                                f"{kind(volumes)}")
    parsed = tuple(_read_volume(v, f"{what}: geometry[{k}]", notes)
                   for k, v in enumerate(volumes))
    applicability = read_applicability(feature.get("applicability"), f"{what}: applicability",
                                       ed269=True)
    props = {k: feature[k] for k in _KEPT if k in feature}
    props["uSpaceClass"] = read_uspace_class(feature.get("uSpaceClass"))
    return GeoZone(index, identifier, text_of(feature.get("name")), restriction, parsed,
                   applicability, text_of(feature.get("message")), source="ed269",
                   published_type=str(feature.get("restriction")), properties=props,
                   notes=tuple(notes))


def _read_volume(volume: Any, what: str, notes: list[str]) -> ZoneVolume:
    if not isinstance(volume, Mapping):
        raise InvalidInputError(f"{what}: expected a volume object, got {kind(volume)}")
    unit = volume.get("uomDimensions")
    lower = read_limit(volume.get("lowerLimit"), unit, volume.get("lowerVerticalReference"),
                       f"{what}: lowerLimit", missing=0.0)
    upper = read_limit(volume.get("upperLimit"), unit, volume.get("upperVerticalReference"),
                       f"{what}: upperLimit", missing=math.inf)
    check_limits(lower, upper, what)
    shape = volume.get("horizontalProjection")
    where = f"{what}: horizontalProjection"
    if not isinstance(shape, Mapping):
        raise InvalidInputError(f"{where}: expected an object, got {kind(shape)}")
    kind_name = shape.get("type")
    if kind_name == "Circle":
        center, radius = read_circle(shape.get("center"), shape.get("radius"), where)
        return ZoneVolume(lower, upper, center=center, radius_m=radius)
    if kind_name == "Polygon":
        exterior, holes = read_polygon(shape.get("coordinates"), f"{where}: coordinates", notes)
        return ZoneVolume(lower, upper, exterior=exterior, holes=holes)
    raise InvalidInputError(f"{where}: type must be 'Polygon' or 'Circle', got {kind_name!r:.40}")

