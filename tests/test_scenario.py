"""Scenario.from_dict / to_dict: validated once, errors name the key, a lossless round trip."""

import numpy as np
import pytest

from igpath import InvalidInputError
from igpath.scenario import Scenario

BASE = {
    "start": [1, 1],
    "goal": [9, 9],
    "obstacles": [[[3, 3], [5, 3], [4, 5]], [[6, 6], [8, 6], [8, 8], [6, 8]]],
}


def test_from_dict_minimal():
    sc = Scenario.from_dict(BASE)
    assert sc.start.tolist() == [1, 1] and sc.start.dtype == np.float64
    assert [g.tolist() for g in sc.goals] == [[9, 9]]
    assert len(sc.obstacles) == 2 and sc.obstacles[1].shape == (4, 2)
    assert sc.bounds is None and sc.clearance is None and sc.name == ""


def test_obstacles_kept_as_given_not_convexified():
    concave = [[0, 0], [4, 0], [2, 1], [4, 4], [0, 4]]
    sc = Scenario.from_dict({"start": [5, 5], "goal": [6, 6], "obstacles": [concave]})
    assert sc.obstacles[0].tolist() == concave


def test_full_round_trip():
    data = {**BASE, "goals": [[9, 9], [2, 8]], "bounds": [0, 0, 10, 10], "clearance": 0.25,
            "name": "two", "note": {"kept": True}}
    del data["goal"]
    sc = Scenario.from_dict(data)
    assert len(sc.goals) == 2 and sc.bounds == (0, 0, 10, 10) and sc.clearance == 0.25
    assert sc.extra == {"note": {"kept": True}}
    again = sc.to_dict()
    assert again == {**data, "obstacles": [[[float(x) for x in p] for p in o]
                                          for o in data["obstacles"]]}
    assert Scenario.from_dict(again).to_dict() == again


def test_single_goal_written_as_goal():
    assert "goal" in Scenario.from_dict(BASE).to_dict()
    assert "goals" not in Scenario.from_dict(BASE).to_dict()


def test_no_obstacles_key_means_none():
    sc = Scenario.from_dict({"start": [0, 0], "goal": [1, 1]})
    assert sc.obstacles == []


@pytest.mark.parametrize(
    "change, pattern",
    [
        ({"start": None}, "^start: "),
        ({"start": [1, "a"]}, "^start: "),
        ({"goal": [1, 2, 3]}, "^goal: "),
        ({"goals": [[1, 1]]}, "either 'goal' or 'goals'"),
        ({"obstacles": {"a": 1}}, "^obstacles: "),
        ({"obstacles": [[[0, 0], [1, 0], [0, 1]], [[0, 0], [1, float("nan")]]]}, "^obstacle 1: "),
        ({"obstacles": [[[0, 0], [1], [0, 1]]]}, "^obstacle 0: "),
        ({"bounds": [0, 0, 1]}, "^bounds: "),
        ({"bounds": "0 0 1 1"}, "^bounds: "),
        ({"bounds": [0, 0, "x", 1]}, "bounds"),
        ({"clearance": -1}, "^clearance: "),
        ({"clearance": True}, "^clearance: "),
        ({"clearance": "0.5"}, "^clearance: "),
        ({"clearance": float("inf")}, "^clearance: "),
        ({"name": 3}, "^name: "),
    ],
)
def test_errors_name_the_key(change, pattern):
    with pytest.raises(InvalidInputError, match=pattern):
        Scenario.from_dict({**BASE, **change})


@pytest.mark.parametrize(
    "data, pattern",
    [
        ([], "expected a JSON object"),
        ({"goal": [1, 1]}, "missing 'start'"),
        ({"start": [1, 1]}, "missing 'goal'"),
        ({"start": [1, 1], "goals": []}, "^goals: "),
        ({"start": [1, 1], "goals": [[1, 1], [2]]}, "^goal 1: "),
    ],
)
def test_structural_errors(data, pattern):
    with pytest.raises(InvalidInputError, match=pattern):
        Scenario.from_dict(data)
