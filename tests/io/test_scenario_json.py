"""The native JSON scenario files: read, write, and every way a file can be bad."""

import json

import pytest

from igpath import InvalidInputError
from igpath.io.scenario_json import parse_json, read_scenario, read_text, write_scenario
from igpath.scenario import Scenario

DATA = {"start": [1, 1], "goals": [[9, 9], [9, 1]], "bounds": [0, 0, 10, 10], "clearance": 0.5,
        "obstacles": [[[3, 3], [5, 3], [4, 5]]]}


def test_write_then_read(tmp_path):
    path = tmp_path / "s.json"
    write_scenario(Scenario.from_dict(DATA), path)
    assert json.loads(path.read_text())["goals"] == [[9.0, 9.0], [9.0, 1.0]]
    sc = read_scenario(path)
    assert sc.to_dict() == Scenario.from_dict(DATA).to_dict()
    assert [p.name for p in tmp_path.iterdir()] == ["s.json"]  # no temporary left behind


def test_read_hand_written_file(tmp_path):
    path = tmp_path / "hand.json"
    path.write_text(json.dumps(DATA))
    assert len(read_scenario(str(path)).goals) == 2


@pytest.mark.parametrize(
    "text, pattern",
    [
        ("{", "not valid JSON"),
        ("", "not valid JSON"),
        ('{"start": [NaN, 1], "goal": [1, 1]}', "NaN"),
        ('{"start": [Infinity, 1], "goal": [1, 1]}', "Infinity"),
        ("[1, 2]", "expected a JSON object"),
        ('{"start": [1, 1]}', "missing 'goal'"),
        ('{"start": [1, 1], "goal": [2, 2], "obstacles": [[[0, 0], [1, 1]], 5]}', "obstacle 1"),
        ("[" * 100000 + "]" * 100000, "nested too deeply|not valid JSON"),
        ('{"start": [1' + "0" * 5000 + ', 1], "goal": [1, 1]}', "a number igpath cannot read"),
    ],
)
def test_bad_files_name_the_file(tmp_path, text, pattern):
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(InvalidInputError, match=pattern) as info:
        read_scenario(path)
    assert str(path) in str(info.value)


def test_missing_and_unreadable(tmp_path):
    with pytest.raises(InvalidInputError, match="no such file"):
        read_scenario(tmp_path / "nope.json")
    with pytest.raises(InvalidInputError, match="cannot be read"):
        read_text(tmp_path)  # a directory
    binary = tmp_path / "bin.json"
    binary.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(InvalidInputError, match="cannot be read"):
        read_scenario(binary)


def test_parse_json_names_the_source():
    assert parse_json('{"a": 1}', "x") == {"a": 1}
    with pytest.raises(InvalidInputError, match="^memory: not valid JSON"):
        parse_json("{]", "memory")
