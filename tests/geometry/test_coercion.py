"""as_point and as_vertices: float64 arrays out, errors that name the input and the reason."""

import numpy as np
import pytest
import shapely

from igpath import InvalidInputError
from igpath.geometry.coercion import as_point, as_vertices


@pytest.mark.parametrize(
    "value", [(1, 2), [1.0, 2.0], np.array([1, 2], dtype=np.int32), shapely.Point(1, 2)]
)
def test_as_point_accepts_pairs(value):
    p = as_point(value, "start")
    assert p.dtype == np.float64 and p.shape == (2,)
    assert p.tolist() == [1.0, 2.0]


@pytest.mark.parametrize(
    "value, reason",
    [
        ("12", "string"),
        ((1, "a"), "not numeric"),
        ((1, 2, 3), "got shape"),
        ((1,), "got shape"),
        (5, "got shape"),
        (None, "got shape"),
        ([[1, 2]], "got shape"),
        ([[1, 2], [3]], "wrong shape, ragged"),
        ((1, float("nan")), "finite"),
        ((float("inf"), 0), "finite"),
        ({"x": 1}, "not numeric"),
    ],
)
def test_as_point_rejects(value, reason):
    with pytest.raises(InvalidInputError, match=reason) as info:
        as_point(value, "goal")
    assert str(info.value).startswith("goal: ")


def test_as_vertices_keeps_order_and_closing_vertex():
    ring = [(0, 0), (1, 0), (0, 1), (0, 0)]
    arr = as_vertices(ring, "obstacle 0")
    assert arr.dtype == np.float64 and arr.shape == (4, 2)
    assert arr.tolist() == [[0, 0], [1, 0], [0, 1], [0, 0]]


@pytest.mark.parametrize(
    "value, reason",
    [
        ([], "no vertices"),
        ("abc", "string"),
        ([[0, 0], [1, "a"], [2, 2]], "not numeric"),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], "got shape"),
        ([0, 1, 2, 3], "got shape"),
        ([[0, 0], [1], [2, 2]], "wrong shape, ragged"),
        ([[0, 0], [1, float("nan")], [0, 1]], "vertex 1 is not finite"),
        ([[0, 0], [1, 0], [float("-inf"), 1]], "vertex 2 is not finite"),
        (None, "got shape"),
    ],
)
def test_as_vertices_rejects(value, reason):
    with pytest.raises(InvalidInputError, match=reason) as info:
        as_vertices(value, "obstacle 4")
    assert str(info.value).startswith("obstacle 4: ")


def test_errors_are_value_errors():
    assert issubclass(InvalidInputError, ValueError)
    with pytest.raises(ValueError):
        as_point("x", "start")
