"""Lenient on untidy metadata, with a note for every tidying."""

from __future__ import annotations

import numpy as np
import pytest
from zone_data import SQUARE, ed269_doc, ed269_feature, ed269_volume, ed318_doc, ed318_feature

from igpath import InvalidInputError
from igpath.airspace import parse_ed269, parse_ed318
from igpath.airspace.reading import text_of


def _triangle_as_five_points() -> list:
    a, b, c = [-0.471, 51.469], [-0.469, 51.469], [-0.470, 51.471]
    return [a, b, b, c, a]


def test_a_five_point_ring_that_is_a_triangle() -> None:
    shape = {"type": "Polygon", "coordinates": [_triangle_as_five_points()]}
    (z,) = parse_ed269(ed269_doc(ed269_feature(volumes=[ed269_volume(shape=shape)]))).zones
    assert z.volumes[0].exterior.shape == (3, 2)
    assert any("1 repeated consecutive vertices removed" in n for n in z.notes)


def test_an_unclosed_ring_is_closed() -> None:
    shape = {"type": "Polygon", "coordinates": [SQUARE[:-1]]}
    (z,) = parse_ed269(ed269_doc(ed269_feature(volumes=[ed269_volume(shape=shape)]))).zones
    np.testing.assert_array_equal(z.volumes[0].exterior, np.array(SQUARE[:-1]))
    assert any("not closed" in n for n in z.notes)


def test_a_long_identifier_is_kept_with_a_note() -> None:
    (z,) = parse_ed269(ed269_doc(ed269_feature("VERY-LONG-IDENTIFIER-0001"))).zones
    assert z.identifier == "VERY-LONG-IDENTIFIER-0001"
    assert any("longer than 7" in n for n in z.notes)


def test_a_numeric_or_missing_identifier() -> None:
    f1, f2 = ed269_feature(), ed269_feature()
    f1["identifier"] = 12
    del f2["identifier"]
    z1, z2 = parse_ed269(ed269_doc(f1, f2)).zones
    assert z1.identifier == "12" and z2.identifier == "#1" and z2.notes


@pytest.mark.parametrize("value, expected", [
    ("EUROCONTROL", ("EUROCONTROL",)), (["A", "B"], ("A", "B")), ([], ()), (None, ()),
    (7, ())])
def test_uspace_class_as_string_or_list(value: object, expected: tuple) -> None:
    (z,) = parse_ed269(ed269_doc(ed269_feature(uSpaceClass=value))).zones
    assert z.properties["uSpaceClass"] == expected
    (z,) = parse_ed318(ed318_doc(ed318_feature(uSpaceClass=value))).zones
    assert z.properties["uSpaceClass"] == expected


def test_two_features_with_the_same_identifier_are_both_kept_and_told_apart() -> None:
    for parse, make, doc in ((parse_ed269, ed269_feature, ed269_doc),
                             (parse_ed318, ed318_feature, ed318_doc)):
        zones = parse(doc(make("DUP0001"), make("DUP0001"), make("OTHER01"))).zones
        assert [z.identifier for z in zones] == ["DUP0001", "DUP0001", "OTHER01"]
        assert [z.key for z in zones] == ["DUP0001", "DUP0001#2", "OTHER01"]
        assert [z.name for z in zones] == ["zone DUP0001", "zone DUP0001 (2)", "zone OTHER01"]
        assert len({z.label for z in zones}) == 3
        assert all("used by 2 features" in z.notes[-1] for z in zones[:2])


def test_odd_metadata_types_read_as_empty_text() -> None:
    (z,) = parse_ed269(ed269_doc(ed269_feature(name={"x": 1}, message=["a", "b"]))).zones
    assert (z.name, z.message) == ("", "a")
    assert text_of([{"text": ""}, {"lang": "en"}]) == ""


def test_a_bare_day_string_is_one_day() -> None:
    app = [{"schedule": [{"day": "ANY", "startTime": "08:00Z", "endTime": "09:00Z"}]}]
    (z,) = parse_ed269(ed269_doc(ed269_feature(applicability=app))).zones
    assert z.applicability[0].schedule[0].days == tuple(range(7))


def test_a_daylight_event_bounds_the_slot_by_the_day() -> None:
    app = [{"schedule": [{"day": ["MON"], "startEvent": "SR", "endTime": "12:00Z"}]}]
    (z,) = parse_ed318(ed318_doc(ed318_feature(limited=app))).zones
    slot = z.applicability[0].schedule[0]
    assert (slot.start_s, slot.end_s) == (0.0, 43200.0)


def test_strict_geometry_is_not_tidied_away() -> None:
    ring = [[-0.471, 51.469], [-0.471, 51.469], [-0.469, 51.469], [-0.471, 51.469]]
    shape = {"type": "Polygon", "coordinates": [ring]}
    with pytest.raises(InvalidInputError, match="fewer than 3 distinct positions"):
        parse_ed269(ed269_doc(ed269_feature(volumes=[ed269_volume(shape=shape)])))


def test_names_and_identifiers_are_kept_on_one_line() -> None:
    feature = ed269_feature("A\nB\x00C", name="two\n  lines\tand\x07 a bell")
    (z,) = parse_ed269(ed269_doc(feature)).zones
    assert (z.identifier, z.name) == ("A BC", "two lines and a bell")
    feature = ed269_feature("X\n1", volumes=[ed269_volume(uom="KM")])
    with pytest.raises(InvalidInputError) as info:
        parse_ed269(ed269_doc(feature))
    assert "\n" not in str(info.value) and "feature 0 (X 1)" in str(info.value)
    blank = ed269_feature(" \n ")
    assert parse_ed269(ed269_doc(blank)).zones[0].identifier == "#0"
