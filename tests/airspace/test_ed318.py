"""ED-318: layers, circles as Points with an extent, GeometryCollections, texts, USPACE."""

from __future__ import annotations

import math
from datetime import UTC, datetime
from pathlib import Path

import pytest
from zone_data import SQUARE, ed318_doc, ed318_feature, layer

from igpath import InvalidInputError
from igpath.airspace import Restriction, VerticalReference, parse_ed318, read_zones

EXAMPLE = Path(__file__).parents[2] / "examples" / "ed318-example.geojson"
EXAMPLE_269 = Path(__file__).parents[2] / "examples" / "ed269-example.json"


def test_every_field_is_read() -> None:
    limited = [{"startDateTime": "2022-06-01T00:00:00Z", "endDateTime": "2022-06-30T00:00:00Z",
                "schedule": [{"day": ["SAT"], "startTime": "20:00:00Z", "endTime": "02:00:00Z"}]}]
    feature = ed318_feature("TST0002", "REQ_AUTHORIZATION", limited=limited,
                            uSpaceClass=["A", {"text": "B"}], reason=["NATURE"], region=7)
    feature["geometry"]["layer"] = layer(100, 1000, "ft", "AMSL", "WGS84")
    zf = parse_ed318(ed318_doc(feature))
    assert (zf.format, zf.title, zf.description) == ("ed318", "test zones", "made-up test data")
    (z,) = zf.zones
    assert (z.identifier, z.name, z.message, z.source) == ("TST0002", "zone TST0002",
                                                          "keep out", "ed318")
    assert z.restriction is Restriction.REQ_AUTHORISATION
    assert z.published_type == "REQ_AUTHORIZATION"
    assert z.properties["uSpaceClass"] == ("A", "B")
    assert z.properties["variant"] == "COMMON" and z.properties["region"] == 7
    (period,) = z.applicability
    assert period.start == datetime(2022, 6, 1, tzinfo=UTC) and not period.permanent
    assert period.active_at(datetime(2022, 6, 19, 1, tzinfo=UTC))  # Saturday night, Sunday 01:00
    assert not period.active_at(datetime(2022, 6, 19, 3, tzinfo=UTC))
    (vol,) = z.volumes
    assert vol.lower.value_m == pytest.approx(30.48)
    assert vol.upper.value_m == pytest.approx(304.8)
    assert vol.lower.reference is VerticalReference.AMSL
    assert vol.upper.reference is VerticalReference.WGS84


def test_a_circle_is_a_point_with_a_circle_extent() -> None:
    geom = {"type": "Point", "coordinates": [-0.47, 51.47], "layer": layer(),
            "extent": {"subType": "Circle", "radius": 250}}
    (z,) = parse_ed318(ed318_doc(ed318_feature(geometry=geom))).zones
    assert z.volumes[0].is_circle and z.volumes[0].radius_m == 250.0


def test_a_geometry_collection_is_several_volumes_each_with_its_layer() -> None:
    geom = {"type": "GeometryCollection", "geometries": [
        {"type": "Polygon", "coordinates": [SQUARE], "layer": layer(0, 50)},
        {"type": "MultiPolygon", "coordinates": [[SQUARE], [SQUARE]], "layer": layer(50, 120)},
        {"type": "Point", "coordinates": [-0.47, 51.47], "layer": layer(120, 200),
         "extent": {"subType": "Circle", "radius": 10}}]}
    (z,) = parse_ed318(ed318_doc(ed318_feature(geometry=geom))).zones
    assert [(v.lower.value_m, v.upper.value_m, v.is_circle) for v in z.volumes] == [
        (0, 50, False), (50, 120, False), (50, 120, False), (120, 200, True)]


def test_uom_defaults_to_metres_and_a_layer_in_properties_is_accepted() -> None:
    lay = layer(0, 100)
    del lay["uom"]
    feature = ed318_feature(geometry={"type": "Polygon", "coordinates": [SQUARE]}, layer=lay)
    (z,) = parse_ed318(ed318_doc(feature)).zones
    assert z.volumes[0].upper.value_m == 100.0


def test_texts_prefer_english_and_accept_plain_strings() -> None:
    feature = ed318_feature(name=[{"text": "Zone", "lang": "de-DE"},
                                  {"text": "Zone en", "lang": "en-GB"}], message="plain")
    (z,) = parse_ed318(ed318_doc(feature)).zones
    assert (z.name, z.message) == ("Zone en", "plain")


def test_uspace_reads_as_requiring_authorisation_with_a_note() -> None:
    (z,) = parse_ed318(ed318_doc(ed318_feature(typ="USPACE"))).zones
    assert z.restriction is Restriction.REQ_AUTHORISATION and "USPACE" in z.notes[0]


def test_the_identifier_may_come_from_the_feature_id() -> None:
    feature = ed318_feature()
    del feature["properties"]["identifier"]
    feature["id"] = "FROMID"
    assert parse_ed318(ed318_doc(feature)).zones[0].identifier == "FROMID"


def test_no_limited_applicability_means_always() -> None:
    assert parse_ed318(ed318_doc(ed318_feature())).zones[0].applicability == ()


def _refused(feature: dict, *patterns: str) -> None:
    with pytest.raises(InvalidInputError) as info:
        parse_ed318(ed318_doc(ed318_feature("OK00001"), feature))
    for p in patterns:
        assert p in str(info.value), str(info.value)


@pytest.mark.parametrize("geometry, field", [
    (None, "geometry: expected a geometry object"),
    ({"type": "Point", "coordinates": [0, 0], "layer": layer()}, "a Point is a zone only with"),
    ({"type": "Point", "coordinates": [0, 0], "layer": layer(),
      "extent": {"subType": "Circle", "radius": -1}}, "radius must be > 0"),
    ({"type": "Point", "coordinates": [0, 0], "layer": layer(),
      "extent": {"subType": "Circle", "radius": float("nan")}}, "radius: expected a finite"),
    ({"type": "Point", "coordinates": [0, -91], "layer": layer(),
      "extent": {"subType": "Circle", "radius": 5}}, "latitude -91.0 outside ±90"),
    ({"type": "LineString", "coordinates": [[0, 0], [1, 1]], "layer": layer()},
     "type must be Polygon, MultiPolygon"),
    ({"type": "Polygon", "coordinates": [SQUARE]}, "layer: expected {upper"),
    ({"type": "Polygon", "coordinates": [SQUARE], "layer": layer(uom="yd")}, "unknown unit 'yd'"),
    ({"type": "Polygon", "coordinates": [SQUARE], "layer": layer(lref="SFC")},
     "unknown vertical reference 'SFC'"),
    ({"type": "Polygon", "coordinates": [SQUARE], "layer": layer(lower=300, upper=100)},
     "is above upper limit"),
    ({"type": "GeometryCollection", "geometries": []}, "non-empty 'geometries'"),
    ({"type": "MultiPolygon", "coordinates": [], "layer": layer()}, "non-empty list"),
    ({"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 0], [0, 0]]], "layer": layer()},
     "fewer than 3 distinct positions"),
])
def test_bad_geometry_names_feature_and_field(geometry: object, field: str) -> None:
    feature = ed318_feature("BAD0001")
    feature["geometry"] = geometry
    _refused(feature, "feature 1 (BAD0001): geometry", field)


@pytest.mark.parametrize("changes, field", [
    ({"type": "ALLOWED"}, "feature 1 (BAD0001): type: 'ALLOWED'"),
    ({"limitedApplicability": [{"schedule": [{"day": ["MON"], "startTime": "8h",
                                              "endTime": "9:00"}]}]},
     "limitedApplicability[0].schedule[0].startTime"),
])
def test_bad_properties_name_feature_and_field(changes: dict, field: str) -> None:
    _refused(ed318_feature("BAD0001", **changes), field)


def test_a_feature_without_properties_is_refused() -> None:
    with pytest.raises(InvalidInputError, match="feature 0: 'properties' must be an object"):
        parse_ed318({"type": "FeatureCollection", "features": [{"type": "Feature"}]})


def test_the_example_is_part_of_the_ed269_example_and_reads_the_same() -> None:
    z318 = read_zones(EXAMPLE).zones
    z269 = {z.identifier: z for z in read_zones(EXAMPLE_269).zones}
    assert "NOT real aeronautical data" in read_zones(EXAMPLE).description
    assert len(z318) == 4
    for z in z318:
        other = z269[z.identifier]
        assert (z.name, z.restriction) == (other.name, other.restriction)
        assert len(z.volumes) == len(other.volumes)
        for a, b in zip(z.volumes, other.volumes, strict=True):
            assert a.lower.value_m == pytest.approx(b.lower.value_m)
            assert a.upper.value_m == pytest.approx(b.upper.value_m)
            assert a.is_circle == b.is_circle
            assert a.radius_m == b.radius_m
        for t in (datetime(2026, 6, 20, 12, tzinfo=UTC), datetime(2026, 6, 22, 12, tzinfo=UTC)):
            assert all(p.active_at(t) for p in z.applicability) == all(
                p.active_at(t) for p in other.applicability)
    assert math.isfinite(z318[0].volumes[0].upper.value_m)
