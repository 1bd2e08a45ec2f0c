"""The decisions as GeoJSON: one Feature per volume, avoided or ignored, with why.

The FeatureCollection draws directly on a map (Leaflet, QGIS, geojson.io): each Feature is
the volume's footprint as a lon/lat Polygon (a circle as the polygon that contains it) with
properties naming the zone, its restriction, its limits as published and above home, the
decision and its reason. The collection's ``notes`` carry the assumptions made.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .selection import Decision, Selection

__all__ = ["selection_to_geojson", "decision_properties"]


def decision_properties(decision: Decision) -> dict[str, Any]:
    """Return a decision as JSON-ready properties (``top_m`` None when unlimited).

    Parameters
    ----------
    decision : Decision
        One volume's decision.

    Returns
    -------
    dict
    """
    zone, volume = decision.zone, decision.volume
    return {
        "key": zone.key, "identifier": zone.identifier, "name": zone.name,
        "feature": zone.index, "volume": decision.volume_index,
        "restriction": zone.restriction.value, "message": zone.message,
        "lower": volume.lower.published or str(volume.lower),
        "upper": volume.upper.published or str(volume.upper),
        "bottom_m": _metres(decision.bottom_m), "top_m": _metres(decision.top_m),
        "avoided": decision.avoided, "why": decision.why.value, "reason": decision.reason,
        "circle": ({"center": volume.center.tolist(), "radius_m": volume.radius_m}
                   if volume.center is not None else None),
        "read_notes": list(zone.notes),
    }


def selection_to_geojson(selection: Selection, *, title: str = "") -> dict[str, Any]:
    """Return every decision as a GeoJSON FeatureCollection (see the module docstring).

    Parameters
    ----------
    selection : Selection
        The decisions.
    title : str
        The collection's ``name``.

    Returns
    -------
    dict
        JSON-ready.
    """
    features = []
    for d in selection.decisions:
        rings = [_closed(r) for r in d.volume.footprint()]
        features.append({"type": "Feature", "properties": decision_properties(d),
                         "geometry": {"type": "Polygon", "coordinates": rings}})
    at = selection.at.strftime("%Y-%m-%dT%H:%M:%SZ") if selection.at is not None else None
    return {"type": "FeatureCollection", "name": title, "at": at,
            "band_m": [_metres(b) for b in selection.band], "notes": list(selection.notes),
            "features": features}


def _closed(ring: np.ndarray) -> list[list[float]]:
    return np.vstack([ring, ring[:1]]).tolist()


def _metres(value: float) -> float | None:
    return None if math.isinf(value) else round(float(value), 3)
