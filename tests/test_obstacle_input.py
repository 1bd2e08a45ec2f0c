"""Raw obstacles read at once: the same errors as the per-obstacle path, the same extent."""

import numpy as np
import pytest
import shapely
from hypothesis import example, given
from hypothesis import strategies as st

from igpath import InvalidInputError
from igpath.obstacle_input import read_obstacles
from igpath.obstacles import convex_covers
from igpath.workspace import local_origin

GOOD = [(0, 0), (1, 0), (0, 1)]
SQUARE = shapely.box(5, 5, 6, 6)


def _outcome(fn, raw):
    """Return ("ok", None) or ("error", message) for ``fn(raw)``."""
    try:
        fn(raw)
    except InvalidInputError as exc:
        return "error", str(exc)
    return "ok", None


BAD_INPUTS = [
    [GOOD, [(0, 0), (1, 1)]],
    [GOOD, np.zeros((0, 2))],
    [GOOD, np.array([[0.0, 0.0], [1.0, 1.0]])],
    [np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]), GOOD],
    [GOOD, np.array([[0.0, 0.0], [1.0, np.nan], [0.0, 1.0]])],
    [GOOD, np.array([[0.0, 0.0], [1e13, 0.0], [0.0, 1.0]])],
    # An earlier bad coordinate wins over a later refused type, as one by one.
    [np.array([[0.0, 0.0], [1.0, np.inf], [0.0, 1.0]]), shapely.LineString([(0, 0), (1, 1)])],
    [shapely.LineString([(0, 0), (1, 1)]), np.array([[0.0, 0.0], [1.0, np.inf], [0.0, 1.0]])],
    # An earlier zero-area cover loses to a later bad coordinate (coordinates come first).
    [[(0, 0), (1, 1), (2, 2)], [(0, 0), (1, "x"), (0, 1)]],
    [GOOD, shapely.Polygon()],
    [GOOD, shapely.MultiPolygon()],
    [GOOD, shapely.MultiPolygon([shapely.box(0, 0, 1, 1), shapely.Polygon([(5, 5), (6, 6),
                                                                           (7, 7)])])],
    [GOOD, shapely.Polygon([(0, 0, 1), (1, 0, 1), (0, 1, 1)])],
    [GOOD, shapely.Point(0, 0)],
    [GOOD, [(0, 0, 0), (1, 0, 0), (0, 1, 0)]],
    [GOOD, [(0, 0), (1, True), (0, 1)]],
    [GOOD, []],
    [GOOD, 7],
    "abc",
    5,
    None,
]


@pytest.mark.parametrize("raw", BAD_INPUTS)
def test_bad_input_gets_the_per_obstacle_error(raw):
    expected = _outcome(convex_covers, raw)
    assert expected[0] == "error"
    assert _outcome(read_obstacles, raw) == expected


def test_a_tiny_obstacle_far_from_zero_is_settled_exactly_and_accepted():
    # A 3 mm box at UTM coordinates: doubtful to the array screen, fine for Algorithm 1.
    tiny = shapely.box(512_340.0, 4_212_340.0, 512_340.003, 4_212_340.002)
    checked = read_obstacles([tiny, SQUARE])
    assert checked.count == 2
    assert _outcome(convex_covers, [tiny]) == ("ok", None)


def test_groups_keep_the_input_order():
    raw = [SQUARE, GOOD, shapely.MultiPolygon([shapely.box(0, 0, 1, 1), shapely.box(3, 3, 4, 4)]),
           np.array([[9.0, 9.0], [10.0, 9.0], [9.0, 10.0]])]
    checked = read_obstacles(raw)
    assert checked.count == 4
    assert checked.ring_owner.tolist() == [1, 3] and checked.shape_owner.tolist() == [0, 2]
    polys = checked.polygons(np.array([1.0, 2.0]))
    assert polys[0].equals(shapely.box(4, 3, 5, 4))
    assert polys[1].equals(shapely.Polygon([(-1, -2), (0, -2), (-1, -1)]))
    assert len(polys[2].geoms) == 2


# Small integer rings: many are degenerate (repeats, collinear), some fine.
_ring = st.lists(st.tuples(st.integers(-3, 3), st.integers(-3, 3)), min_size=0, max_size=6)


def _as_kind(ring, kind, shift):
    pts = [(x + shift[0], y + shift[1]) for x, y in ring]
    if kind == "array":
        return np.array(pts, dtype=np.float64).reshape(-1, 2)
    if kind == "polygon" and len(pts) >= 3:
        return shapely.Polygon(pts)
    return pts


@given(st.lists(st.tuples(_ring, st.sampled_from(["array", "list", "polygon"])), max_size=5),
       st.sampled_from([(0.0, 0.0), (512_000.0, 4_212_000.0), (-7.5, 0.25)]))
@example([([(0, 0), (1, 0), (0, 1)], "array"), ([(0, 0), (2, 2), (1, 1)], "list")], (0.0, 0.0))
def test_reader_agrees_with_the_per_obstacle_path(rings, shift):
    raw = [_as_kind(r, kind, shift) for r, kind in rings]
    expected = _outcome(convex_covers, raw)
    assert _outcome(read_obstacles, raw) == expected
    if expected[0] == "ok" and raw:
        # The origin is read from the vertices, not the covers: the same numbers.
        hulls, _ = convex_covers(raw)
        checked = read_obstacles(raw)
        assert checked.count == len(raw)
        assert local_origin([checked.exterior_coords]).tolist() == local_origin(hulls).tolist()
