"""as_point and as_vertices: float64 arrays out, errors that name the input and the reason."""

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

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


def _full_checks(value):
    """as_point with its fast path switched off: the result or the error's text."""
    from unittest import mock

    from igpath.geometry import coercion

    with mock.patch.object(coercion, "_plain_point", lambda v: None):
        try:
            return coercion.as_point(value, "p")
        except InvalidInputError as exc:
            return str(exc)


def _either(value):
    try:
        return as_point(value, "p")
    except InvalidInputError as exc:
        return str(exc)


_NUMBERS = st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                     st.integers(min_value=-(10**400), max_value=10**400), st.booleans(),
                     st.sampled_from([1e12, -1e12, 1e12 * (1 + 2**-52), 5e-324, -0.0]))


@given(st.one_of(st.tuples(_NUMBERS, _NUMBERS), st.lists(_NUMBERS, min_size=0, max_size=3),
                 st.tuples(_NUMBERS, _NUMBERS).map(lambda t: np.array(t, dtype=object)),
                 st.tuples(st.floats(), st.floats()).map(np.array)))
def test_the_fast_path_answers_exactly_as_the_full_checks(value):
    fast, full = _either(value), _full_checks(value)
    if isinstance(full, str):
        assert fast == full
    else:
        assert isinstance(fast, np.ndarray) and fast.dtype == np.float64
        np.testing.assert_array_equal(fast, full)
        assert np.signbit(fast).tolist() == np.signbit(full).tolist()  # -0.0 stays -0.0
        if isinstance(value, np.ndarray) and value.dtype == np.float64:
            assert fast is value  # a float64 array is returned itself, as before
