"""ED-269: every field read, feet converted, and geometry refused with feature and field named."""

from __future__ import annotations

import json
import math
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import pytest
from zone_data import SQUARE, deep, ed269_doc, ed269_feature, ed269_volume

from igpath import InvalidInputError
from igpath.airspace import Restriction, VerticalReference, parse_ed269, read_zones

EXAMPLE = Path(__file__).parents[2] / "examples" / "ed269-example.json"


def test_every_field_is_read() -> None:
    feature = ed269_feature(
        "TST0001", "REQ_AUTHORISATION", message="call first", region=3, reason=["PRIVACY"],
        uSpaceClass="EUROCONTROL", zoneAuthority=[{"name": "A", "purpose": "AUTHORIZATION"}],
        applicability=[{"permanent": "NO", "startDateTime": "2022-01-01T00:00:00Z",
                        "endDateTime": "2022-12-31T23:59:59Z",
                        "schedule": [{"day": ["MON", "FRI"], "startTime": "08:00:00.00Z",
                                      "endTime": "18:00:00.00Z"}]}],
        volumes=[ed269_volume(10, 400, "FT", "AGL", "AMSL"),
                 ed269_volume(0, 50, shape={"type": "Circle", "center": [-0.47, 51.47],
                                            "radius": 150.5})])
    zf = parse_ed269(ed269_doc(feature))
    assert (zf.format, zf.title, zf.description) == ("ed269", "test zones", "made-up test data")
    (z,) = zf.zones
    assert (z.index, z.identifier, z.key, z.name, z.message) == (
        0, "TST0001", "TST0001", "zone TST0001", "call first")
    assert z.restriction is Restriction.REQ_AUTHORISATION and z.source == "ed269"
    assert z.properties["uSpaceClass"] == ("EUROCONTROL",)
    assert z.properties["region"] == 3 and z.properties["reason"] == ["PRIVACY"]
    assert z.properties["country"] == "XXX" and z.notes == ()
    (period,) = z.applicability
    assert not period.permanent
    assert period.start == datetime(2022, 1, 1, tzinfo=UTC)
    assert period.end == datetime(2022, 12, 31, 23, 59, 59, tzinfo=UTC)
    (slot,) = period.schedule
    assert slot.days == (0, 4) and (slot.start_s, slot.end_s) == (8 * 3600, 18 * 3600)
    poly, circle = z.volumes
    assert poly.lower.value_m == pytest.approx(3.048) and poly.upper.value_m == pytest.approx(
        121.92)
    assert poly.lower.reference is VerticalReference.AGL
    assert poly.upper.reference is VerticalReference.AMSL
    np.testing.assert_array_equal(poly.exterior, np.array(SQUARE[:-1]))
    assert poly.holes == ()
    assert circle.is_circle and circle.radius_m == 150.5
    np.testing.assert_array_equal(circle.center, [-0.47, 51.47])
    assert (circle.lower.value_m, circle.upper.value_m) == (0.0, 50.0)


def test_permanent_yes_and_lowercase_units_and_references() -> None:
    vol = ed269_volume(0, 100, "ft", "agl", "amsl")
    (z,) = parse_ed269(ed269_doc(ed269_feature(volumes=[vol]))).zones
    assert z.applicability[0].permanent
    assert z.volumes[0].upper.value_m == pytest.approx(30.48)


def test_missing_limits_are_ground_and_unlimited() -> None:
    (z,) = parse_ed269(ed269_doc(ed269_feature(volumes=[ed269_volume(None, None)]))).zones
    assert z.volumes[0].lower.value_m == 0.0 and math.isinf(z.volumes[0].upper.value_m)


def test_a_polygon_with_a_hole() -> None:
    hole = [[-0.4705, 51.4695], [-0.4705, 51.4705], [-0.4695, 51.4705], [-0.4695, 51.4695],
            [-0.4705, 51.4695]]
    shape = {"type": "Polygon", "coordinates": [SQUARE, hole]}
    (z,) = parse_ed269(ed269_doc(ed269_feature(volumes=[ed269_volume(shape=shape)]))).zones
    assert len(z.volumes[0].holes) == 1


def _refused(doc: dict, *patterns: str) -> str:
    with pytest.raises(InvalidInputError) as info:
        parse_ed269(doc)
    for p in patterns:
        assert p in str(info.value), str(info.value)
    return str(info.value)


def _with_volume(**changes) -> dict:
    vol = ed269_volume()
    vol.update(changes)
    return ed269_doc(ed269_feature("BAD0001"), ed269_feature("BAD0002", volumes=[vol]))


@pytest.mark.parametrize("changes, field", [
    ({"uomDimensions": "KM"}, "lowerLimit: unknown unit 'KM'"),
    ({"uomDimensions": None}, "unknown unit"),
    ({"lowerVerticalReference": "QNH"}, "lowerLimit: unknown vertical reference 'QNH'"),
    ({"upperVerticalReference": 5}, "upperLimit: unknown vertical reference"),
    ({"lowerLimit": "10"}, "lowerLimit: expected a finite number"),
    ({"upperLimit": True}, "upperLimit: expected a finite number"),
    ({"lowerLimit": 200, "upperLimit": 100}, "lower limit 200 m AGL is above upper limit"),
    ({"lowerLimit": 100, "upperLimit": 100}, "is equal to upper limit 100 m AGL (an empty"),
    ({"horizontalProjection": None}, "horizontalProjection: expected an object"),
    ({"horizontalProjection": {"type": "Ellipse"}}, "type must be 'Polygon' or 'Circle'"),
])
def test_bad_volumes_name_feature_and_field(changes: dict, field: str) -> None:
    _refused(_with_volume(**changes), "feature 1 (BAD0002): geometry[0]: ", field)


@pytest.mark.parametrize("shape, field", [
    ({"type": "Circle", "center": [-0.47, 51.47], "radius": -5}, "radius must be > 0"),
    ({"type": "Circle", "center": [-0.47, 51.47], "radius": 0}, "radius must be > 0"),
    ({"type": "Circle", "center": [-0.47, 51.47]}, "radius: expected a finite number"),
    ({"type": "Circle", "center": [-0.47, 95.0], "radius": 5}, "latitude 95.0 outside ±90"),
    ({"type": "Circle", "center": [190.0, 5.0], "radius": 5}, "longitude 190.0 outside ±180"),
    ({"type": "Circle", "center": [179.9999, 0.0], "radius": 5000}, "antimeridian"),
    ({"type": "Polygon", "coordinates": [[[0, 0], [1, 1], [0, 0], [1, 1], [0, 0]]]},
     "fewer than 3 distinct positions"),
    ({"type": "Polygon", "coordinates": [[[0, 0], [1, 1], [2, 2], [0, 0]]]}, "zero area"),
    ({"type": "Polygon", "coordinates": [[[0, 0], [1, 1], [1, 0], [0, 1], [0, 0]]]},
     "not a valid polygon (Self-intersection"),
    ({"type": "Polygon", "coordinates": [[[0, 0], [0, 95], [1, 0], [0, 0]]]},
     "ring 0: position 1: latitude 95"),
    ({"type": "Polygon", "coordinates": []}, "non-empty list of rings"),
    ({"type": "Polygon", "coordinates": [[[0, 0], [1, "a"], [1, 0], [0, 0]]]},
     "coordinates must be finite numbers"),
])
def test_bad_shapes_name_feature_and_field(shape: dict, field: str) -> None:
    _refused(_with_volume(horizontalProjection=shape),
             "feature 1 (BAD0002): geometry[0]: horizontalProjection", field)


@pytest.mark.parametrize("changes, field", [
    ({"restriction": "MAYBE"}, "feature 0 (TST0001): restriction: 'MAYBE'"),
    ({"restriction": None}, "restriction: None is not a restriction"),
    ({"geometry": []}, "geometry must be a non-empty list"),
    ({"geometry": {"type": "Polygon"}}, "geometry must be a non-empty list"),
    ({"geometry": [3]}, "geometry[0]: expected a volume object"),
    ({"applicability": {"permanent": "YES"}}, "applicability: expected a list"),
    ({"applicability": [{"permanent": "MAYBE"}]}, "applicability[0].permanent"),
    ({"applicability": [{"startDateTime": "2022-02-30T00:00:00Z"}]},
     "applicability[0].startDateTime"),
    ({"applicability": [{"startDateTime": "2023-01-01T00:00:00Z",
                         "endDateTime": "2022-01-01T00:00:00Z"}]}, "is before startDateTime"),
    ({"applicability": [{"schedule": [{"day": ["FUNDAY"], "startTime": "08:00Z",
                                       "endTime": "09:00Z"}]}]}, "schedule[0].day"),
    ({"applicability": [{"schedule": [{"day": ["MON"], "startTime": "08:00Z"}]}]},
     "schedule[0]: missing endTime"),
    ({"applicability": [{"schedule": [{"day": [], "startTime": "08:00Z", "endTime": "9:00Z"}]}]},
     "schedule[0].day: expected a non-empty list"),
    ({"identifier": {"a": 1}}, "feature 0: identifier must be a string"),
])
def test_bad_features_name_feature_and_field(changes: dict, field: str) -> None:
    feature = ed269_feature()
    feature.update(changes)
    _refused(ed269_doc(feature), field)


@pytest.mark.parametrize("doc, message", [
    ([], "expected an object with 'features'"), ({"features": {}}, "'features' must be a list"),
    ({"features": [None]}, "feature 0: expected an object")])
def test_bad_documents(doc: object, message: str) -> None:
    _refused(doc, message)


def test_the_example_file_reads() -> None:
    zf = read_zones(EXAMPLE)
    assert zf.format == "ed269" and "NOT real aeronautical data" in zf.description
    assert [z.identifier for z in zf.zones] == [f"EXA000{k}" for k in range(1, 8)]
    restrictions = {z.restriction for z in zf.zones}
    assert restrictions == set(Restriction)
    assert any(v.is_circle for z in zf.zones for v in z.volumes)
    assert all(z.notes == () for z in zf.zones)


def test_read_errors_start_with_the_file(tmp_path: Path) -> None:
    doc = deep(json.loads(EXAMPLE.read_text()))
    doc["features"][2]["geometry"][0]["horizontalProjection"]["coordinates"][0][1][1] = 91.0
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(InvalidInputError, match=r"^.*bad\.json: feature 2 \(EXA0003\): "
                                                r"geometry\[0\]: horizontalProjection: "
                                                r"coordinates: ring 0: position 1: latitude 91"):
        read_zones(path)
