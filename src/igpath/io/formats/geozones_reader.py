"""Readers: EUROCAE ED-269 (JSON) and ED-318 (GeoJSON) geozone files, told by their content.

ED-269 shares ``.json`` with the native scenario and ED-318 shares ``.geojson`` with plain
no-fly zones, so each claims a file only when its content has the format's marks
(:func:`~igpath.airspace.ed269.looks_like_ed269`, :func:`~igpath.airspace.ed318.looks_like_ed318`;
an empty FeatureCollection stays plain GeoJSON). ``--format`` overrides.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

from ..registry import register_reader

__all__ = ["read_ed269", "read_ed318", "claims_ed269", "claims_ed318", "GEOZONE_FORMATS"]

#: The reader names of geozone files (their readers return an airspace ZoneFile).
GEOZONE_FORMATS = ("ed269", "ed318")


def claims_ed269(data: Any) -> bool:
    """Tell whether decoded JSON looks like ED-269 (``features`` whose geometry is a list)."""
    from ...airspace.ed269 import looks_like_ed269

    return looks_like_ed269(data)


def claims_ed318(data: Any) -> bool:
    """Tell whether decoded JSON is a non-empty FeatureCollection with ED-318 marks."""
    from ...airspace.ed318 import looks_like_ed318

    return (isinstance(data, Mapping) and bool(data.get("features"))
            and looks_like_ed318(data))


@register_reader("ed269", (".json",), geographic=True, claims=claims_ed269)
def read_ed269(path: str | os.PathLike[str]) -> Any:
    """Read an ED-269 file (see :func:`igpath.airspace.read_zones`)."""
    from ...airspace import read_zones

    return read_zones(path, format="ed269")


@register_reader("ed318", (".geojson", ".json"), geographic=True, claims=claims_ed318)
def read_ed318(path: str | os.PathLike[str]) -> Any:
    """Read an ED-318 file (see :func:`igpath.airspace.read_zones`)."""
    from ...airspace import read_zones

    return read_zones(path, format="ed318")
