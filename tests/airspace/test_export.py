"""The decisions as GeoJSON: one Feature per volume, closed rings, JSON-ready properties."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import shapely

from igpath.airspace import read_zones, select_zones
from igpath.airspace.export import selection_to_geojson

EXAMPLE = Path(__file__).parents[2] / "examples" / "ed269-example.json"


def test_every_volume_is_a_feature_with_its_decision() -> None:
    sel = select_zones(read_zones(EXAMPLE).zones, band=(0, 40))
    data = json.loads(json.dumps(selection_to_geojson(sel, title="t")))  # JSON-ready
    assert data["name"] == "t" and data["at"] is None and data["band_m"] == [0.0, 40.0]
    assert data["notes"] == list(sel.notes)
    assert len(data["features"]) == len(sel.decisions)
    for feature, decision in zip(data["features"], sel.decisions, strict=True):
        props = feature["properties"]
        assert props["avoided"] == decision.avoided and props["reason"] == decision.reason
        assert props["key"] == decision.zone.key and props["volume"] == decision.volume_index
        rings = feature["geometry"]["coordinates"]
        assert all(r[0] == r[-1] for r in rings)
        assert shapely.Polygon(rings[0], rings[1:]).is_valid
    reservoir = next(f for f in data["features"] if f["properties"]["key"] == "EXA0006")
    assert reservoir["properties"]["top_m"] is None  # unlimited without home AMSL
    assert reservoir["properties"]["upper"] == "500 FT AMSL"
    prison = data["features"][0]
    assert prison["properties"]["circle"] == {"center": [-0.485, 51.472], "radius_m": 500.0}
    poly = shapely.Polygon(prison["geometry"]["coordinates"][0])
    assert poly.contains(shapely.Point(-0.485, 51.472))
    assert np.isclose(poly.area, np.pi * 500.0**2 / (111_320 * 69_430), rtol=0.02)
