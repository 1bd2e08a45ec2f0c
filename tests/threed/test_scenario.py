"""The 3-D scenario JSON: what makes a file 3-D, its keys, and the errors naming them."""

from __future__ import annotations

import math

import numpy as np
import pytest

from igpath import InvalidInputError
from igpath.threed.scenario import Scenario3D, is_3d_scenario

BASE = {"start": [0, 0, 5], "goal": [10, 0, 5],
        "prisms": [{"footprint": [[4, -1], [6, -1], [6, 1], [4, 1]], "top": 10}]}


@pytest.mark.parametrize("data, three_d", [
    (BASE, True),
    ({"start": [0, 0], "goal": [1, 1], "obstacles": []}, False),
    ({"start": [0, 0, 1], "goal": [1, 1, 1]}, True),
    ({"start": [0, 0], "goal": [1, 1], "band": [0, 10]}, True),
    ([1, 2], False),
])
def test_is_3d_scenario(data, three_d):
    assert is_3d_scenario(data) is three_d


def test_reads_prisms_obstacles_and_options():
    sc = Scenario3D.from_dict({**BASE, "band": [0, 50], "clearance": 1,
                               "vertical_clearance": 2, "name": "x",
                               "obstacles": [[[20, 0], [21, 0], [21, 1]]]})
    assert len(sc.prisms) == 2
    assert sc.prisms[0].bottom == -math.inf and sc.prisms[0].top == 10
    assert sc.prisms[1].top == math.inf  # a plain obstacle: unlimited
    assert sc.band == (0.0, 50.0) and sc.clearance == 1.0 and sc.vertical_clearance == 2.0
    assert np.array_equal(sc.goals[0], [10, 0, 5]) and sc.name == "x"
    many = Scenario3D.from_dict({**{k: v for k, v in BASE.items() if k != "goal"},
                                 "goals": [[10, 0, 5], [12, 3, 7]]})
    assert len(many.goals) == 2


@pytest.mark.parametrize("change, message", [
    ({"start": [0, 0]}, r"start: expected a 3-D point"),
    ({"goals": [[1, 1, 1]]}, "give either 'goal' or 'goals'"),
    ({"prisms": [{"top": 3}]}, "prism 0: expected an object with a 'footprint'"),
    ({"prisms": [{"footprint": [[0, 0], [1, 0], [1, 1]], "height": 3}]},
     "prism 0: unknown key 'height'"),
    ({"prisms": [{"footprint": [[0, 0], [1, 0], [1, 1]], "bottom": 4, "top": 3}]},
     r"prism 0: bottom \(4\) must be below top \(3\)"),
    ({"prisms": [{"footprint": [[0, 0], [1, 0], [1, 1]], "top": True}]},
     "prism 0: top: expected a number"),
    ({"band": [0]}, r"band: expected \[lo, hi\]"),
    ({"clearance": "1"}, "clearance: expected a number"),
    ({"speed": 3}, "unknown key 'speed'"),
    ({"prisms": {}}, "prisms: expected a list"),
])
def test_errors_name_the_key(change, message):
    with pytest.raises(InvalidInputError, match=message):
        Scenario3D.from_dict({**BASE, **change})
