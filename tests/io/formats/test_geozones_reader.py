"""Readers for ED-269 / ED-318 geozone files: found by content through the registry."""

import json
from pathlib import Path

import pytest

from igpath.errors import InvalidInputError
from igpath.io.registry import read_input, reader_for

EXAMPLES = Path(__file__).parents[3] / "examples"


def test_geozone_files_are_told_by_content():
    assert reader_for(EXAMPLES / "ed269-example.json").name == "ed269"
    assert reader_for(EXAMPLES / "ed318-example.geojson").name == "ed318"
    assert reader_for(EXAMPLES / "heathrow-illustrative.geojson").name == "geojson"


def test_an_ed318_file_with_a_json_suffix_and_an_empty_collection(tmp_path):
    ed318 = tmp_path / "zones.json"
    ed318.write_text((EXAMPLES / "ed318-example.geojson").read_text())
    assert reader_for(ed318).name == "ed318"
    empty = tmp_path / "empty.geojson"
    empty.write_text(json.dumps({"type": "FeatureCollection", "features": []}))
    assert reader_for(empty).name == "geojson"  # plain GeoJSON, not an empty ED-318 file


def test_the_readers_return_zone_files_and_format_overrides():
    zf = read_input(EXAMPLES / "ed269-example.json")
    assert zf.format == "ed269" and len(zf.zones) == 7
    assert read_input(EXAMPLES / "ed318-example.geojson", "ed318").format == "ed318"
    with pytest.raises(InvalidInputError, match="ED-318"):
        read_input(EXAMPLES / "ed269-example.json", "ed318")
