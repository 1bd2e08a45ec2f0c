import json

from igpath.io.formats.zones_reader import read_zones_geojson
from igpath.io.registry import READERS, reader_for


def test_geojson_zones_are_a_geographic_reader(tmp_path):
    path = tmp_path / "z.GeoJSON"
    path.write_text(json.dumps({"type": "FeatureCollection", "name": "n", "features": []}))
    spec = reader_for(path)
    assert spec is READERS["geojson"] and spec.geographic
    assert read_zones_geojson(path).name == "n"
