"""Distinct pairs and points by a hash table, against dict-based oracles (first occurrence)."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from igpath.navmesh.distinct import distinct_points, first_ids

_INT64 = st.integers(-(2**63), 2**63 - 1)


def first_ids_oracle(a: list[int], b: list[int]) -> tuple[list[int], list[int]]:
    """Number the pairs by a dict in the order they are first seen."""
    seen: dict[tuple[int, int], int] = {}
    ids, first = [], []
    for i, pair in enumerate(zip(a, b, strict=True)):
        if pair not in seen:
            seen[pair] = len(first)
            first.append(i)
        ids.append(seen[pair])
    return ids, first


def check_first_ids(a: list[int], b: list[int]) -> None:
    ids, first = first_ids(np.column_stack([np.array(a, dtype=np.int64),
                                            np.array(b, dtype=np.int64)]))
    want_ids, want_first = first_ids_oracle(a, b)
    assert ids.tolist() == want_ids
    assert first.tolist() == want_first
    assert ids.dtype == np.int64 and first.dtype == np.int64


@st.composite
def int_pairs(draw, values):
    """Pairs drawn from a small pool (many repeats) or freely, in any order."""
    pool = draw(st.lists(st.tuples(values, values), min_size=1, max_size=12))
    picks = draw(st.lists(st.one_of(st.sampled_from(pool), st.tuples(values, values)),
                          max_size=80))
    return [p[0] for p in picks], [p[1] for p in picks]


@given(int_pairs(st.integers(-5, 5)))
def test_first_ids_small_values_with_negatives(pairs):
    check_first_ids(*pairs)


@given(int_pairs(st.one_of(_INT64, st.sampled_from([0, -1, 2**32, -(2**32), 2**31 - 1,
                                                     2**63 - 1, -(2**63), 1 << 40]))))
def test_first_ids_any_int64(pairs):
    check_first_ids(*pairs)


def test_first_ids_pairs_that_differ_only_in_the_bits_the_hash_folds():
    # a ^ (a >> 32) folds the high half onto the low one: these all hash alike in a, so
    # only the equality test tells them apart.
    base = [0, 1 << 32 | 1, 2 << 32 | 2, -1, -(1 << 32) - 1, 3 << 32 | 3]
    a = base * 3
    b = [7] * len(a)
    check_first_ids(a, b)
    check_first_ids(b, a)


def test_first_ids_many_repeats_and_a_full_range():
    rng = np.random.default_rng(5)
    a = rng.integers(-3, 3, 5000).tolist()
    b = rng.integers(-3, 3, 5000).tolist()
    check_first_ids(a, b)
    n = 3000  # all distinct, more than the table's minimum size many times over
    check_first_ids(list(range(n)), list(range(n, 0, -1)))


def test_first_ids_empty():
    ids, first = first_ids(np.empty((0, 2), dtype=np.int64))
    assert ids.shape == (0,) and first.shape == (0,)


def test_first_ids_takes_any_integer_rows():
    pairs = np.array([[3, -1], [2, 2], [3, -1], [-1, 3]], dtype=np.int32)
    ids, first = first_ids(pairs)
    assert ids.tolist() == [0, 1, 0, 2] and first.tolist() == [0, 1, 3]
    ids, first = first_ids(pairs[:, ::-1])  # not contiguous: the rows as they read
    assert ids.tolist() == [0, 1, 0, 2] and first.tolist() == [0, 1, 3]


def distinct_oracle(points: list[tuple[float, float]]):
    """Dedup by Python float equality (-0.0 == 0.0), first occurrence kept."""
    seen: dict[tuple[float, float], int] = {}
    kept, index = [], []
    for p in points:
        if p not in seen:  # dict lookup is by ==: -0.0 and 0.0 hash and compare alike
            seen[p] = len(kept)
            kept.append(p)
        index.append(seen[p])
    return kept, index


def check_distinct(points: list[tuple[float, float]]) -> None:
    xy = np.array(points, dtype=np.float64).reshape(-1, 2)
    got, index = distinct_points(xy)
    kept, want_index = distinct_oracle(points)
    assert index.tolist() == want_index
    assert got.shape == (len(kept), 2)
    # The kept point is the first occurrence itself, bit for bit (its sign of zero too).
    assert np.array_equal(got.view(np.int64), np.array(kept, dtype=np.float64)
                          .reshape(-1, 2).view(np.int64))
    assert np.array_equal(got[index], xy)  # every point maps to one equal to it


_FLOATS = st.one_of(
    st.floats(allow_nan=False, allow_infinity=False),
    st.sampled_from([0.0, -0.0, 5e-324, -5e-324, 2.2250738585072014e-308, 1e308, -1e308,
                     1.0, 1.0000000000000002, 0.9999999999999999]))


@st.composite
def float_points(draw):
    pool = draw(st.lists(st.tuples(_FLOATS, _FLOATS), min_size=1, max_size=10))
    return draw(st.lists(st.one_of(st.sampled_from(pool), st.tuples(_FLOATS, _FLOATS)),
                         max_size=60))


@given(float_points())
def test_distinct_points_against_exact_equality(points):
    check_distinct(points)


def test_negative_zero_equals_zero_and_the_first_one_is_kept():
    points = [(-0.0, 0.0), (0.0, -0.0), (0.0, 0.0), (-0.0, -0.0), (1.0, -0.0), (1.0, 0.0)]
    check_distinct(points)
    got, index = distinct_points(np.array(points))
    assert index.tolist() == [0, 0, 0, 0, 1, 1]
    assert np.signbit(got[0, 0]) and not np.signbit(got[0, 1])


def test_huge_tiny_and_neighbouring_floats_stay_apart():
    tiny, huge = 5e-324, 1.7976931348623157e308
    points = [(tiny, 0.0), (0.0, tiny), (-tiny, 0.0), (huge, -huge), (-huge, huge),
              (1.0, np.nextafter(1.0, 2.0)), (1.0, 1.0), (np.nextafter(1.0, 0.0), 1.0),
              (tiny, 0.0), (huge, -huge), (1.0, 1.0)]
    check_distinct(points)
    assert len(distinct_points(np.array(points))[0]) == 8


def test_many_repeated_points():
    rng = np.random.default_rng(11)
    pool = rng.normal(size=(7, 2)) * 1e3
    xy = pool[rng.integers(0, 7, 4000)]
    check_distinct([tuple(p) for p in xy.tolist()])
    got, index = distinct_points(xy)
    assert len(got) == len(np.unique(xy, axis=0))


def test_distinct_points_empty():
    got, index = distinct_points(np.empty((0, 2)))
    assert got.shape == (0, 2) and index.shape == (0,)
