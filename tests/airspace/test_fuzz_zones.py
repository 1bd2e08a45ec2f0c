"""Geozone files are untrusted: anything malformed is an InvalidInputError, never another error.

:func:`igpath.airspace.read_zones` returns a ZoneFile or raises InvalidInputError naming the
file; ``igpath zones FILE`` exits 0, or 2 with exactly one line on stderr and nothing on
stdout.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from zone_data import (
    ed269_doc,
    ed269_feature,
    ed269_volume,
    ed318_doc,
    ed318_feature,
)
from zones_cli import assert_refused, run_zones

from igpath import InvalidInputError
from igpath.airspace import read_zones

_CIRCLE = {"type": "Circle", "center": [-0.47, 51.47], "radius": 300}
_APP = [{"permanent": "NO", "startDateTime": "2022-01-01T00:00:00Z",
         "schedule": [{"day": ["MON"], "startTime": "08:00Z", "endTime": "09:00Z"}]}]
VALID_269 = ed269_doc(ed269_feature("A000001", volumes=[ed269_volume(),
                                                        ed269_volume(shape=_CIRCLE)]),
                      ed269_feature("A000002", "CONDITIONAL", applicability=_APP))
_POINT = {"type": "Point", "coordinates": [-0.47, 51.47],
          "extent": {"subType": "Circle", "radius": 300},
          "layer": {"lower": 0, "lowerReference": "AGL", "upper": 120, "upperReference": "AGL"}}
VALID_318 = ed318_doc(ed318_feature("B000001"), ed318_feature("B000002", geometry=_POINT,
                                                              limited=_APP))
TEXT_269, TEXT_318 = json.dumps(VALID_269), json.dumps(VALID_318)

MALFORMED: dict[str, str | bytes] = {
    "empty": "",
    "truncated-269": TEXT_269[: len(TEXT_269) * 2 // 3],
    "truncated-318": TEXT_318[: len(TEXT_318) // 2],
    "invalid-utf8": b"\xff\xfe{}",
    "not-an-object": "[]",
    "a-number": "3",
    "features-object": '{"title": "x", "features": {}}',
    "nan-constant": TEXT_269.replace('"radius": 300', '"radius": NaN'),
    "infinity-constant": TEXT_318.replace('"radius": 300', '"radius": Infinity'),
    "huge-radius": TEXT_269.replace('"radius": 300', '"radius": 1e400'),
    "huge-int-radius": TEXT_269.replace('"radius": 300', '"radius": 1' + "0" * 400),
    "5000-digit-limit": TEXT_269.replace('"upperLimit": 120', '"upperLimit": 1' + "0" * 5000, 1),
    "huge-limit": TEXT_318.replace('"upper": 120', '"upper": 1e308', 1).replace(
        '"uom": "m"', '"uom": "ft"', 1),
    "negative-radius": TEXT_318.replace('"radius": 300', '"radius": -300'),
    "string-radius": TEXT_269.replace('"radius": 300', '"radius": "300"'),
    "lat-out-of-range": TEXT_269.replace("[-0.47, 51.47]", "[-0.47, 91.47]"),
    "lon-out-of-range": TEXT_318.replace("[-0.47, 51.47]", "[-180.47, 51.47]"),
    "bool-coordinate": TEXT_269.replace("[-0.47, 51.47]", "[true, 51.47]"),
    "unknown-unit": TEXT_269.replace('"uomDimensions": "M"', '"uomDimensions": "NM"', 1),
    "unknown-reference": TEXT_318.replace('"lowerReference": "AGL"', '"lowerReference": "SFC"', 1),
    "unknown-restriction": TEXT_269.replace('"PROHIBITED"', '"MAYBE"'),
    "bad-day": TEXT_318.replace('"MON"', '"MONDAY"'),
    "bad-time": TEXT_269.replace('"08:00Z"', '"8 o\'clock"'),
    "bad-datetime": TEXT_318.replace("2022-01-01T00:00:00Z", "2022-01-01T25:00:00Z"),
    "deeply-nested": '{"features": ' + "[" * 50_000 + "]" * 50_000 + "}",
    "deeply-nested-coordinates": json.dumps(ed269_doc(ed269_feature(volumes=[ed269_volume(
        shape={"type": "Polygon", "coordinates": [[[[[[[[0]]]]]]]]})]))),
    "nested-collections": json.dumps(ed318_doc(ed318_feature(geometry=json.loads(
        '{"type": "GeometryCollection", "geometries": [' * 30 + json.dumps(_POINT)
        + "]}" * 30)))),
    "plain-geojson": json.dumps({"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {}, "geometry": {"type": "Point",
                                                          "coordinates": [0, 0]}}]}),
}


def _write(tmp_path: Path, name: str, content: str | bytes) -> Path:
    path = tmp_path / f"{name}.json"
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    return path


@pytest.mark.parametrize("text", [TEXT_269, TEXT_318])
def test_the_valid_files_read(tmp_path: Path, capsys, text: str) -> None:
    path = _write(tmp_path, "ok", text)
    assert len(read_zones(path).zones) == 2
    code, out, err = run_zones(path, capsys)
    assert code == 0 and err == "" and "avoided" in out


@pytest.mark.parametrize("name", sorted(MALFORMED))
def test_malformed_files_are_refused(tmp_path: Path, capsys, name: str) -> None:
    path = _write(tmp_path, name, MALFORMED[name])
    with pytest.raises(InvalidInputError) as info:
        read_zones(path)
    assert str(info.value).startswith(str(path))
    out = tmp_path / "zones.geojson"
    assert_refused(*run_zones(path, capsys, "-o", str(out)), written=out)


_numbers = st.one_of(st.floats(allow_nan=False, allow_infinity=False),
                     st.integers(-(10**20), 10**20), st.floats(-200, 200))
_json = st.recursive(
    st.none() | st.booleans() | _numbers
    | st.sampled_from(["M", "FT", "AGL", "AMSL", "WGS84", "Polygon", "Circle", "Point", "ANY",
                       "PROHIBITED", "YES", "08:00Z", "2022-01-01T00:00:00Z", ""])
    | st.text(max_size=6),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(
        st.sampled_from(["type", "coordinates", "geometry", "properties", "features", "layer",
                         "center", "radius", "extent", "subType", "schedule", "day",
                         "horizontalProjection", "identifier", "restriction", "geometries"]),
        inner, max_size=4),
    max_leaves=25)

_PATHS_269 = [("features", 0), ("features", 0, "geometry", 0),
              ("features", 0, "geometry", 1, "horizontalProjection"),
              ("features", 0, "geometry", 1, "horizontalProjection", "center"),
              ("features", 0, "geometry", 0, "horizontalProjection", "coordinates", 0, 1),
              ("features", 0, "geometry", 0, "lowerLimit"), ("features", 1, "applicability"),
              ("features", 1, "applicability", 0, "schedule", 0), ("features", 1, "restriction"),
              ("features", 0, "identifier"), ("features", 0, "uSpaceClass")]
_PATHS_318 = [("features", 0), ("features", 0, "geometry"), ("features", 1, "geometry", "extent"),
              ("features", 1, "geometry", "layer"), ("features", 1, "geometry", "coordinates"),
              ("features", 0, "geometry", "coordinates", 0), ("features", 0, "properties"),
              ("features", 1, "properties", "limitedApplicability"),
              ("features", 0, "properties", "type"), ("features", 0, "properties", "name")]


@st.composite
def zone_file_like(draw: st.DrawFn) -> object:
    """A valid file (either format) with one part replaced by arbitrary JSON."""
    ed269 = draw(st.booleans())
    data = json.loads(TEXT_269 if ed269 else TEXT_318)
    path = draw(st.sampled_from([()] + (_PATHS_269 if ed269 else _PATHS_318)))
    junk = draw(_json)
    if not path:
        return junk
    node = data
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = junk
    return data


@given(data=zone_file_like())
@settings(suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
          max_examples=150)
def test_any_zone_file_reads_or_is_an_input_error(tmp_path: Path, data: object) -> None:
    path = tmp_path / "z.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    try:
        read_zones(path)
    except InvalidInputError as exc:
        assert str(exc).startswith(str(path))


@given(data=zone_file_like(), cut=st.floats(0.0, 1.0))
@settings(suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
          max_examples=40)
def test_the_cli_never_crashes_on_any_zone_file(tmp_path: Path, capsys, data: object,
                                                cut: float) -> None:
    text = json.dumps(data)
    if cut < 0.3:
        text = text[: int(len(text) * cut / 0.3)]
    path = tmp_path / "z.json"
    path.write_text(text, encoding="utf-8")
    written = tmp_path / "zones.geojson"
    written.unlink(missing_ok=True)
    code, out, err = run_zones(path, capsys, "-o", str(written))
    assert code in (0, 2)
    if code == 2:
        assert_refused(code, out, err, written)
    else:
        assert err == "" and out.splitlines()[-1] == f"wrote {written}"
        assert json.loads(written.read_text())["type"] == "FeatureCollection"
