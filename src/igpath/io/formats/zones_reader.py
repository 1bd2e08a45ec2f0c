"""Reader: a GeoJSON FeatureCollection of no-fly zones in lon/lat."""

from __future__ import annotations

import os

from ..geojson import GeoScenario, read_geojson
from ..registry import register_reader

__all__ = ["read_zones_geojson"]


@register_reader("geojson", (".geojson",), geographic=True)
def read_zones_geojson(path: str | os.PathLike[str]) -> GeoScenario:
    """Read no-fly zones (see :func:`igpath.io.geojson.read_geojson`)."""
    return read_geojson(path)
