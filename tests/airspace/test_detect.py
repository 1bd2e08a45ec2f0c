"""Format told by content; ``format=`` overrides; neither format is refused."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from zone_data import ed269_doc, ed318_doc

from igpath import InvalidInputError
from igpath.airspace import ZoneFormat, detect_format, parse_zones, read_zones

EXAMPLES = Path(__file__).parents[2] / "examples"


def test_detection_by_content_whatever_the_suffix(tmp_path: Path) -> None:
    for doc, fmt in ((ed269_doc(), "ed269"), (ed318_doc(), "ed318")):
        assert detect_format(doc) is ZoneFormat(fmt)
        for suffix in (".json", ".geojson", ".txt"):
            path = tmp_path / f"z{suffix}"
            path.write_text(json.dumps(doc))
            assert read_zones(path).format == fmt


def test_the_examples_are_detected() -> None:
    assert read_zones(EXAMPLES / "ed269-example.json").format == "ed269"
    assert read_zones(EXAMPLES / "ed318-example.geojson").format == "ed318"


def test_an_empty_ed269_file_has_no_zones() -> None:
    assert parse_zones({"title": "none", "features": []}).zones == []


@pytest.mark.parametrize("doc", [{}, [], {"features": [{"geometry": {}}]}, "text", None,
                                 {"type": "Feature"}])
def test_neither_format_is_refused(doc: object) -> None:
    with pytest.raises(InvalidInputError, match="not a geozone file"):
        parse_zones(doc)


def test_format_overrides_detection() -> None:
    with pytest.raises(InvalidInputError, match="ED-269: 'features' must be a list"):
        parse_zones({"type": "FeatureCollection", "features": None}, format="ed269")
    with pytest.raises(InvalidInputError, match="ED-318: expected type 'FeatureCollection'"):
        parse_zones(ed269_doc(), format="ed318")
    assert parse_zones(ed269_doc(), format=ZoneFormat.ED269).format == "ed269"


def test_an_unknown_format_is_refused_before_reading(tmp_path: Path) -> None:
    with pytest.raises(InvalidInputError, match="format: 'ed999' is not valid; choose one of"):
        read_zones(tmp_path / "missing.json", format="ed999")


def test_plain_geojson_no_fly_zones_are_not_taken_for_ed318() -> None:
    with pytest.raises(InvalidInputError, match="without ED-318 zones .* igpath plan"):
        read_zones(EXAMPLES / "heathrow-illustrative.geojson")
    # ... unless asked: then its first feature is refused for what ED-318 needs.
    with pytest.raises(InvalidInputError, match="feature 0 .*: type: None is not a restriction"):
        read_zones(EXAMPLES / "heathrow-illustrative.geojson", format="ed318")
    assert detect_format({"type": "FeatureCollection", "features": []}) is ZoneFormat.ED318
