"""GeoJSON scenario files are untrusted too: refuse anything malformed cleanly.

:func:`igpath.io.geojson.read_geojson` returns a GeoScenario or raises InvalidInputError
naming the file; ``igpath plan x.geojson`` exits 0, 1 or 2 — on bad input 2 with exactly
one line on stderr — and leaves no output file behind.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from _fuzz_cli import assert_refused, run_plan, write_input
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from igpath import InvalidInputError
from igpath.io.geojson import read_geojson


def _feature(geometry: object, **properties: object) -> dict:
    return {"type": "Feature", "properties": properties, "geometry": geometry}


_ZONE = {"type": "Polygon",
         "coordinates": [[[0.0, 0.0], [0.01, 0.0], [0.01, 0.01], [0.0, 0.01], [0.0, 0.0]]]}
VALID = {
    "type": "FeatureCollection",
    "features": [
        _feature(_ZONE, clearance_m=20),
        _feature({"type": "Point", "coordinates": [-0.01, 0.005]}, role="start"),
        _feature({"type": "Point", "coordinates": [0.02, 0.005]}, role="goal"),
    ],
}
VALID_TEXT = json.dumps(VALID)


def _with(features: list) -> str:
    return json.dumps({"type": "FeatureCollection", "features": features})


_START = VALID["features"][1]
_GOAL = VALID["features"][2]

MALFORMED: dict[str, str | bytes] = {
    "empty": "",
    "truncated": VALID_TEXT[: len(VALID_TEXT) * 2 // 3],
    "invalid-utf8": b"\xff\xfe{}",
    "not-an-object": "[]",
    "wrong-type": '{"type": "Feature", "features": []}',
    "features-object": '{"type": "FeatureCollection", "features": {}}',
    "feature-number": _with([3]),
    "geometry-null-zone": _with([_feature(None), _START, _GOAL]),
    "unknown-geometry": _with([_feature({"type": "Circle", "coordinates": [0, 0]}),
                               _START, _GOAL]),
    "coordinates-string": _with([_feature({"type": "Polygon", "coordinates": "0,0"}),
                                 _START, _GOAL]),
    "nan-constant": VALID_TEXT.replace("0.01, 0.0]", "NaN, 0.0]", 1),
    "nan-string": VALID_TEXT.replace("[-0.01, 0.005]", '["NaN", 0.005]'),
    "huge-number": VALID_TEXT.replace("[-0.01, 0.005]", "[1e400, 0.005]"),
    "huge-int": VALID_TEXT.replace("[-0.01, 0.005]", "[1" + "0" * 400 + ", 0.005]"),
    "lat-out-of-range": VALID_TEXT.replace("[0.02, 0.005]", "[0.02, 95.0]"),
    "bool-coordinate": VALID_TEXT.replace("[-0.01, 0.005]", "[true, 0.005]"),
    "ring-two-points": _with([_feature({"type": "Polygon", "coordinates": [[[0, 0], [1, 1]]]}),
                              _START, _GOAL]),
    "deeply-nested": '{"type": "FeatureCollection", "features": ' + "[" * 50_000
                     + "]" * 50_000 + "}",
    "deeply-nested-coordinates": _with([_feature({"type": "Polygon",
                                                   "coordinates": [[[[[[[[0]]]]]]]]}),
                                         _START, _GOAL]),
    "huge-int-clearance": VALID_TEXT.replace('"clearance_m": 20', '"clearance_m": 1' + "0" * 400),
    "huge-clearance": VALID_TEXT.replace('"clearance_m": 20', '"clearance_m": 1e300'),
    "negative-clearance": VALID_TEXT.replace('"clearance_m": 20', '"clearance_m": -5'),
    "string-clearance": VALID_TEXT.replace('"clearance_m": 20', '"clearance_m": "20"'),
    "two-starts": _with([_feature(_ZONE), _START, _START, _GOAL]),
    "goal-in-zone": _with([_feature(_ZONE), _START,
                           _feature({"type": "Point", "coordinates": [0.005, 0.005]},
                                    role="goal")]),
    "too-far-apart": _with([_feature(_ZONE), _START,
                            _feature({"type": "Point", "coordinates": [10.0, 0.005]},
                                     role="goal")]),
}



def _write(tmp_path: Path, name: str, content: str | bytes) -> Path:
    return write_input(tmp_path, name, content, ".geojson")



def test_the_valid_file_plans(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, err, out = run_plan(tmp_path, _write(tmp_path, "ok", VALID_TEXT), capsys)
    assert code == 0 and err == "" and out.exists()


@pytest.mark.parametrize("name", sorted(MALFORMED))
def test_malformed_geojson_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                      name: str) -> None:
    path = _write(tmp_path, name, MALFORMED[name])
    try:
        read_geojson(path)
    except InvalidInputError as exc:
        assert str(exc).startswith(str(path))
    code, err, out = run_plan(tmp_path, path, capsys)
    assert_refused(code, err, out)


_numbers = st.one_of(st.floats(allow_nan=False, allow_infinity=False),
                     st.integers(-(10**20), 10**20),
                     st.floats(-0.05, 0.05))
_json = st.recursive(st.none() | st.booleans() | _numbers | st.text(max_size=6),
                     lambda inner: st.lists(inner, max_size=4)
                     | st.dictionaries(st.sampled_from(["type", "coordinates", "geometry",
                                                        "properties", "role", "features"]),
                                       inner, max_size=4),
                     max_leaves=25)


@st.composite
def geojson_like(draw: st.DrawFn) -> object:
    """The valid collection with one part replaced by arbitrary JSON."""
    data = json.loads(VALID_TEXT)
    where = draw(st.sampled_from(["collection", "feature", "geometry", "coordinates",
                                  "position", "properties"]))
    junk = draw(_json)
    k = draw(st.integers(0, 2))
    if where == "collection":
        return junk
    if where == "feature":
        data["features"][k] = junk
    elif where == "geometry":
        data["features"][k]["geometry"] = junk
    elif where == "coordinates":
        data["features"][k]["geometry"]["coordinates"] = junk
    elif where == "position":
        data["features"][1 + k % 2]["geometry"]["coordinates"] = draw(
            st.lists(_numbers, min_size=0, max_size=3))
    else:
        data["features"][k]["properties"] = junk
    return data


@given(data=geojson_like())
@settings(suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
          max_examples=60)
def test_any_geojson_reads_or_is_an_input_error(tmp_path: Path, data: object) -> None:
    path = tmp_path / "g.geojson"
    path.write_text(json.dumps(data), encoding="utf-8")
    try:
        read_geojson(path)
    except InvalidInputError as exc:
        assert str(exc).startswith(str(path))


@given(data=geojson_like(), cut=st.floats(0.0, 1.0))
@settings(suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
          max_examples=30)
def test_the_cli_never_crashes_on_any_geojson(tmp_path: Path, capsys, data: object,
                                              cut: float) -> None:
    text = json.dumps(data)
    if cut < 0.3:
        text = text[: int(len(text) * cut / 0.3)]
    path = tmp_path / "g.geojson"
    path.write_text(text, encoding="utf-8")
    code, err, out = run_plan(tmp_path, path, capsys)
    assert code in (0, 1, 2)
    if code == 2:
        assert_refused(code, err, out)
    else:
        assert out.exists()
