"""Scenario files are untrusted: the reader and the CLI fail cleanly on anything malformed.

Whatever bytes a file holds, :func:`igpath.io.read_scenario` returns a Scenario or raises
InvalidInputError with a message naming the file; ``igpath plan`` exits 0, 1 or 2 — on bad
input 2 with exactly one line on stderr — and never leaves a partial output file.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from _fuzz_cli import assert_refused, run_plan, write_input
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from igpath import InvalidInputError
from igpath.cli import main
from igpath.io import read_scenario

VALID = {
    "start": [0.0, 0.0],
    "goal": [10.0, 0.0],
    "clearance": 0.5,
    "bounds": [-2.0, -4.0, 12.0, 4.0],
    "obstacles": [[[4.0, -1.0], [6.0, -1.0], [6.0, 1.0], [4.0, 1.0]]],
}
VALID_TEXT = json.dumps(VALID)

#: Malformed files: name → content. Each must be refused with InvalidInputError.
MALFORMED: dict[str, str | bytes] = {
    "empty": "",
    "whitespace": " \n\t ",
    "bom-only": "\ufeff",
    "invalid-utf8": b"\xff\xfe{\"start\": [0, 0]}",
    "truncated-object": VALID_TEXT[: len(VALID_TEXT) // 2],
    "truncated-number": '{"start": [0, 0], "goal": [1.',
    "not-an-object": "[1, 2, 3]",
    "a-number": "42",
    "null": "null",
    "nan-constant": '{"start": [NaN, 0], "goal": [1, 1]}',
    "infinity-constant": '{"start": [0, 0], "goal": [Infinity, 1]}',
    "nan-string": '{"start": ["NaN", 0], "goal": [1, 1]}',
    "number-strings": '{"start": ["0", "0"], "goal": [1, 1]}',
    "huge-float": '{"start": [1e400, 0], "goal": [1, 1]}',
    "huge-int": '{"start": [1' + "0" * 400 + ', 0], "goal": [1, 1]}',
    "huge-clearance-int": '{"start": [0, 0], "goal": [1, 1], "clearance": 1' + "0" * 400 + "}",
    "huge-coordinates": '{"start": [0, 0], "goal": [1, 1], '
                        '"obstacles": [[[1e300, 1e300], [2e300, 1e300], [2e300, 2e300]]]}',
    "deeply-nested": "[" * 100_000 + "]" * 100_000,
    "deeply-nested-obstacles": '{"start": [0, 0], "goal": [1, 1], "obstacles": '
                               + "[" * 900 + "]" * 900 + "}",
    "missing-start": '{"goal": [1, 1]}',
    "missing-goal": '{"start": [1, 1]}',
    "goal-and-goals": '{"start": [0, 0], "goal": [1, 1], "goals": [[2, 2]]}',
    "empty-goals": '{"start": [0, 0], "goals": []}',
    "goals-object": '{"start": [0, 0], "goals": {"a": [1, 1]}}',
    "point-3d": '{"start": [0, 0, 0], "goal": [1, 1]}',
    "point-scalar": '{"start": 0, "goal": [1, 1]}',
    "point-bool": '{"start": [true, false], "goal": [1, 1]}',
    "obstacles-object": '{"start": [0, 0], "goal": [1, 1], "obstacles": {"a": 1}}',
    "obstacle-ragged": '{"start": [0, 0], "goal": [1, 1], "obstacles": [[[0, 0], [1], [2, 2]]]}',
    "obstacle-two-vertices": '{"start": [0, 0], "goal": [9, 9], "obstacles": [[[2, 2], [3, 3]]]}',
    "obstacle-collinear": '{"start": [0, 0], "goal": [9, 9], '
                          '"obstacles": [[[2, 2], [3, 3], [4, 4]]]}',
    "obstacle-empty": '{"start": [0, 0], "goal": [9, 9], "obstacles": [[]]}',
    "bounds-short": '{"start": [0, 0], "goal": [1, 1], "bounds": [0, 0, 1]}',
    "bounds-strings": '{"start": [0, 0], "goal": [1, 1], "bounds": ["a", 0, 1, 1]}',
    "bounds-inverted": '{"start": [0, 0], "goal": [1, 1], "bounds": [5, 5, -5, -5]}',
    "clearance-string": '{"start": [0, 0], "goal": [1, 1], "clearance": "0.5"}',
    "clearance-negative": '{"start": [0, 0], "goal": [1, 1], "clearance": -1}',
    "clearance-huge": '{"start": [0, 0], "goal": [1, 1], "clearance": 1e308}',
    "name-number": '{"start": [0, 0], "goal": [1, 1], "name": 7}',
    "goal-inside-obstacle": '{"start": [0, 0], "goal": [5, 0], '
                            '"obstacles": [[[4, -1], [6, -1], [6, 1], [4, 1]]]}',
    "start-outside-bounds": '{"start": [-50, 0], "goal": [1, 1], "bounds": [-2, -2, 2, 2]}',
}



def _write(tmp_path: Path, name: str, content: str | bytes) -> Path:
    return write_input(tmp_path, name, content, ".json")



@pytest.mark.parametrize("name", sorted(MALFORMED))
def test_malformed_file_is_an_input_error_and_the_cli_exits_2(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], name: str) -> None:
    path = _write(tmp_path, name, MALFORMED[name])
    try:
        read_scenario(path)
    except InvalidInputError as exc:
        assert str(exc)
    # Either the reader or the environment/planning step refuses it; never another error.
    code, err, out = run_plan(tmp_path, path, capsys)
    assert_refused(code, err, out)


def test_a_missing_file_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, err, out = run_plan(tmp_path, tmp_path / "nope.json", capsys)
    assert_refused(code, err, out)


def test_a_bad_second_output_leaves_no_first_output(tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    scenario = _write(tmp_path, "ok", VALID_TEXT)
    good, bad = tmp_path / "good.json", tmp_path / "bad.unknown-suffix"
    code = main(["plan", str(scenario), "-o", str(good), "-o", str(bad)])
    assert_refused(code, capsys.readouterr().err, good)
    code = main(["plan", str(scenario), "-o", str(good), "-o", str(tmp_path / "no/dir/r.json")])
    assert_refused(code, capsys.readouterr().err, good)


def test_a_valid_file_plans_and_writes_its_output(tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    code, err, out = run_plan(tmp_path, _write(tmp_path, "ok", VALID_TEXT), capsys)
    assert code == 0 and err == ""
    assert json.loads(out.read_text())["results"][0]["status"] == "success"


def test_python_m_igpath_exits_2_with_one_line(tmp_path: Path) -> None:
    path = _write(tmp_path, "truncated", MALFORMED["truncated-object"])
    out = tmp_path / "r.json"
    proc = subprocess.run([sys.executable, "-m", "igpath", "plan", str(path), "-o", str(out)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert len(proc.stderr.splitlines()) == 1 and "truncated.json" in proc.stderr
    assert not out.exists()


# -- hypothesis -----------------------------------------------------------------------------
_numbers = st.one_of(
    st.integers(-(10**30), 10**30),
    st.floats(allow_nan=False, allow_infinity=False),
    st.sampled_from([0, -0.0, 1e-320, 1e308, 2**63, -(2**63) - 1]),
)
_json_values = st.recursive(
    st.none() | st.booleans() | _numbers | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=5) | st.dictionaries(st.text(max_size=6), inner,
                                                                max_size=4),
    max_leaves=30,
)
_point = st.lists(_numbers, min_size=2, max_size=2)
_ring = st.lists(_point, min_size=0, max_size=6)
_keys = ["start", "goal", "goals", "obstacles", "bounds", "clearance", "name"]


@st.composite
def scenario_like(draw: st.DrawFn) -> object:
    """Mostly scenario-shaped data with some fields replaced by arbitrary JSON values."""
    data: dict[str, object] = {
        "start": draw(_point),
        "goal": draw(_point),
        "obstacles": draw(st.lists(_ring, max_size=3)),
    }
    if draw(st.booleans()):
        data["bounds"] = draw(st.lists(_numbers, min_size=4, max_size=4))
    if draw(st.booleans()):
        data["clearance"] = draw(_numbers)
    for key in draw(st.lists(st.sampled_from(_keys), max_size=3, unique=True)):
        if draw(st.booleans()):
            data[key] = draw(_json_values)
        else:
            data.pop(key, None)
    return data


def _encode(data: object) -> str:
    # allow_nan: the writer may emit NaN/Infinity, which the reader must refuse.
    return json.dumps(data, allow_nan=True)


@given(data=scenario_like() | _json_values)
@example(data={"start": [0, 0], "goal": [1, 1], "clearance": 10**400})
@example(data={"start": [10**400, 0], "goal": [1, 1]})
@example(data={"start": [0, 0], "goal": [1, 1], "obstacles": [[[1e300, 0], [2e300, 0],
                                                                 [2e300, 1e300]]]})
@settings(suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
          max_examples=80)
def test_any_json_reads_or_is_an_input_error(tmp_path: Path, data: object) -> None:
    path = tmp_path / "s.json"
    path.write_text(_encode(data), encoding="utf-8")
    try:
        read_scenario(path)
    except InvalidInputError as exc:
        assert str(exc).startswith(str(path))


@given(data=scenario_like(), cut=st.floats(0.0, 1.0))
@settings(suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
          max_examples=40)
def test_the_cli_never_crashes_on_any_scenario(tmp_path: Path, capsys, data: object,
                                               cut: float) -> None:
    text = _encode(data)
    if cut < 0.3:  # truncate a third of the files
        text = text[: int(len(text) * cut / 0.3)]
    path = tmp_path / "s.json"
    path.write_text(text, encoding="utf-8")
    code, err, out = run_plan(tmp_path, path, capsys)
    assert code in (0, 1, 2)
    if code == 2:
        assert_refused(code, err, out)
    else:
        assert out.exists() and err == ""


@given(cut=st.integers(0, len(VALID_TEXT) - 1))
@settings(suppress_health_check=[HealthCheck.function_scoped_fixture])
def test_every_truncation_of_a_valid_file_is_refused(tmp_path: Path, cut: int) -> None:
    path = tmp_path / "t.json"
    path.write_text(VALID_TEXT[:cut], encoding="utf-8")
    with pytest.raises(InvalidInputError, match=r"t\.json: "):
        read_scenario(path)
