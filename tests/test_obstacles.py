"""The obstacle model: normalisation (Algorithm 1), merging, errors, and the ObstacleSet queries."""

import numpy as np
import pytest
import shapely

import igpath
from igpath import InvalidInputError
from igpath.geometry.hull import signed_area
from igpath.obstacles import (
    ObstacleSet,
    convex_covers,
    inflate_all,
    merge_touching,
    split_raw_obstacles,
)

SQUARE_CCW = [(0, 0), (2, 0), (2, 2), (0, 2)]


def _as_set(ring):
    return {tuple(map(float, v)) for v in ring}


def _check_normal(ring):
    """CCW, no closing vertex, float64 (N, 2), strictly convex."""
    assert ring.dtype == np.float64 and ring.ndim == 2 and ring.shape[1] == 2
    assert signed_area(ring) > 0
    assert not np.array_equal(ring[0], ring[-1])
    assert len(np.unique(ring, axis=0)) == len(ring)
    poly = shapely.Polygon(ring)
    assert poly.is_valid and poly.convex_hull.area == pytest.approx(poly.area)


@pytest.mark.parametrize(
    "raw",
    [
        SQUARE_CCW,
        SQUARE_CCW[::-1],                                         # clockwise
        [*SQUARE_CCW, SQUARE_CCW[0]],                             # closed ring
        [(0, 0), (0, 0), (2, 0), (2, 2), (2, 2), (0, 2), (0, 0)],  # duplicate vertices
        [(0, 0), (2, 0), (2, 2), (1, 0.5), (0, 2)],               # concave (dent)
        [(0, 0), (2, 2), (2, 0), (0, 2)],                          # bow-tie
        [(0, 0), (1, 0), (2, 0), (2, 2), (0, 2)],                  # collinear point on an edge
        [(2, 2), (0, 0), (0, 2), (2, 0), (1, 1)],                  # any order, interior point
        np.array(SQUARE_CCW, dtype=np.int64),
        shapely.Polygon(SQUARE_CCW[::-1]),
        shapely.Polygon([(0, 0), (2, 0), (2, 2), (0, 2)], holes=[[(0.5, 0.5), (1, 0.5), (1, 1)]]),
    ],
    ids=["ccw", "cw", "closed", "duplicates", "concave", "bowtie", "collinear", "shuffled",
         "int-array", "shapely-cw", "shapely-hole"],
)
def test_every_input_form_becomes_the_same_ccw_cover(raw):
    env = igpath.Environment([raw], clearance=0)
    (ring,) = env.obstacles
    _check_normal(ring)
    assert _as_set(ring) == _as_set(SQUARE_CCW)


def test_cover_is_the_hull_of_a_concave_polygon():
    star = [(np.cos(a) * r, np.sin(a) * r)
            for a, r in zip(np.linspace(0, 2 * np.pi, 10, endpoint=False), [3, 1] * 5, strict=True)]
    (ring,) = igpath.Environment([star], clearance=0).obstacles
    _check_normal(ring)
    assert shapely.Polygon(ring).equals(shapely.Polygon(star).convex_hull)
    assert shapely.Polygon(ring).covers(shapely.Polygon(star))


def test_multipolygon_parts_are_separate_obstacles_of_the_same_input():
    multi = shapely.MultiPolygon([shapely.box(0, 0, 1, 1), shapely.box(3, 3, 4, 4)])
    env = igpath.Environment([shapely.box(10, 10, 11, 11), multi], clearance=0)
    assert len(env.obstacles) == 3
    assert sorted(env.workspace.covers().sources) == [(0,), (1,), (1,)]
    parts = split_raw_obstacles([multi])
    assert [index for index, _ in parts] == [0, 0]


def test_touching_multipolygon_parts_merge():
    multi = shapely.MultiPolygon([shapely.box(0, 0, 1, 1), shapely.box(1, 1, 2, 2)])
    env = igpath.Environment([multi], clearance=0)
    assert len(env.obstacles) == 1
    assert _as_set(env.obstacles[0]) == {(0, 0), (1, 0), (2, 1), (2, 2), (1, 2), (0, 1)}


@pytest.mark.parametrize(
    "second",
    [
        shapely.box(2, 0, 3, 2),            # shares an edge
        shapely.box(2, 2, 3, 3),            # shares a corner only
        shapely.box(1, 1, 3, 3),            # overlaps
        shapely.box(0.5, 0.5, 1.5, 1.5),    # inside
    ],
    ids=["edge", "corner", "overlap", "inside"],
)
def test_touching_or_overlapping_obstacles_merge_and_are_reported(second):
    far = shapely.box(10, 10, 11, 11)
    env = igpath.Environment([shapely.box(0, 0, 2, 2), far, second], clearance=0)
    assert len(env.obstacles) == 2
    assert env.merged == [(0, 2)]
    first = shapely.box(0, 0, 2, 2)
    merged = next(r for r in env.obstacles if shapely.Polygon(r).intersects(first))
    _check_normal(merged)
    union = shapely.union_all([shapely.box(0, 0, 2, 2), second])
    assert shapely.Polygon(merged).equals(union.convex_hull)
    grown = env.workspace.grown_covers()
    assert "obstacles 0+2 (merged)" in {grown.name(i) for i in range(len(grown))}


def test_merging_repeats_until_no_two_touch():
    a, b = shapely.box(0, 0, 1, 1), shapely.box(1, 1, 2, 2)  # touch at a corner
    c = shapely.box(0.4, 1.3, 0.6, 1.5)  # touches neither, but the hull of a ∪ b
    assert not c.intersects(a) and not c.intersects(b)
    env = igpath.Environment([a, b, c], clearance=0)
    assert len(env.obstacles) == 1
    assert env.merged == [(0, 1, 2)]


def test_merge_touching_keeps_disjoint_and_returns_sorted_sources():
    hulls, sources = convex_covers([shapely.box(5, 0, 6, 1), shapely.box(0, 0, 1, 1),
                                    shapely.box(1, 0, 2, 1)])
    merged, merged_sources = merge_touching(hulls, sources)
    assert sorted(merged_sources) == [(0,), (1, 2)]
    geoms = [shapely.Polygon(h) for h in merged]
    assert not geoms[0].intersects(geoms[1])


def test_obstacles_that_meet_only_once_grown_merge_in_the_covers():
    a, b = shapely.box(0, 0, 1, 1), shapely.box(1.6, 0, 2.6, 1)  # gap 0.6 < 2 × 0.5
    env = igpath.Environment([a, b], clearance=0.5)
    assert len(env.obstacles) == 2  # the originals stay separate
    assert len(env.covers) == 1
    assert env.merged == [(0, 1)]
    wide = igpath.Environment([a, shapely.box(3, 0, 4, 1)], clearance=0.5)
    assert wide.merged == [] and len(wide.covers) == 2


def test_inflate_all_grows_each():
    hulls, _ = convex_covers([shapely.box(0, 0, 1, 1), shapely.box(5, 5, 6, 7)])
    for hull, grown in zip(hulls, inflate_all(hulls, 0.25), strict=True):
        assert shapely.Polygon(grown).exterior.distance(shapely.Polygon(hull)) >= 0.25 * (1 - 1e-9)


# -- every InvalidInputError case: names the obstacle by index and the reason ---------------
GOOD = [(0, 0), (1, 0), (0, 1)]


@pytest.mark.parametrize(
    "bad, reason",
    [
        ([(0, 0), (1, 1)], "fewer than 3 distinct vertices"),
        ([(0, 0), (1, 1), (0, 0), (1, 1)], "fewer than 3 distinct vertices"),
        ([(0, 0), (0, 0), (0, 0)], "fewer than 3 distinct vertices"),
        ([(0, 0), (1, 1), (2, 2)], "zero area"),
        ([(0, 0), (1, 1), (3, 3), (2, 2)], "collinear"),
        ([(0, 0), (1, float("nan")), (0, 1)], "not finite"),
        ([(0, 0), (float("inf"), 1), (0, 1)], "not finite"),
        ([(0, 0), (1, "x"), (0, 1)], "not numeric"),
        ([(0, 0), (1, None), (0, 1)], "not finite|not numeric"),
        ("polygon", "string"),
        ([(0, 0, 0), (1, 0, 0), (0, 1, 0)], "shape"),
        ([(0, 0), (1,), (0, 1)], "shape"),
        ([0, 1, 2, 3, 4, 5], "shape"),
        (7, "shape"),
        ([], "no vertices"),
        (shapely.Point(0, 0), "Point is not a polygon"),
        (shapely.LineString([(0, 0), (1, 1)]), "LineString is not a polygon"),
        (shapely.Polygon(), "empty"),
    ],
)
def test_invalid_obstacle_named_by_index(bad, reason):
    with pytest.raises(InvalidInputError, match=reason) as info:
        igpath.Environment([GOOD, [(5, 5), (6, 5), (5, 6)], bad])
    assert str(info.value).startswith("obstacle 2")


def test_empty_multipolygon_is_named():
    with pytest.raises(InvalidInputError, match="^obstacle 1: empty multipolygon"):
        igpath.Environment([GOOD, shapely.MultiPolygon()])


def test_degenerate_multipolygon_part_is_named():
    # Shapely builds a zero-area part without complaint; the message names input and part.
    sliver = shapely.Polygon([(5, 5), (6, 6), (7, 7)])
    multi = shapely.MultiPolygon([shapely.box(0, 0, 1, 1), sliver])
    with pytest.raises(InvalidInputError, match="^obstacle 1.*zero area|^obstacle 1.*collinear"):
        igpath.Environment([GOOD, multi])


@pytest.mark.parametrize("raw", ["abc", 5, None])
def test_obstacles_not_a_sequence(raw):
    with pytest.raises(InvalidInputError, match="obstacles"):
        igpath.Environment(raw)


# -- ObstacleSet queries ---------------------------------------------------------------------
@pytest.fixture
def three():
    hulls, sources = convex_covers([shapely.box(2, -1, 4, 1), shapely.box(6, -1, 8, 1),
                                    shapely.box(2, 5, 4, 7)])
    return ObstacleSet.from_convex(hulls, sources)


def test_blocking_and_first_blocking(three):
    a, b = np.array([0.0, 0.0]), np.array([10.0, 0.0])
    assert sorted(three.blocking(a, b).tolist()) == [0, 1]
    assert three.first_blocking(a, b) == 0
    assert three.first_blocking(b, a) == 1  # nearest to the segment's own start
    assert not three.is_free(a, b)
    along = np.array([0.0, 1.0]), np.array([10.0, 1.0])  # slides along top edges
    assert three.is_free(*along) and three.first_blocking(*along) is None


def test_first_blocking_any_direction(three):
    # Formula 1 must work for every direction of S–T, not only up-and-right.
    for a, b, expected in [((3, 10), (3, -3), 2), ((3, -3), (3, 10), 0),
                           ((9, -0.5), (1, -0.5), 1), ((1, 0.5), (9, 0.5), 0)]:
        assert three.first_blocking(np.array(a, float), np.array(b, float)) == expected


def test_containing_excludes_the_boundary(three):
    assert three.containing(np.array([3.0, 0.0])).tolist() == [0]
    assert len(three.containing(np.array([4.0, 0.0]))) == 0
    assert len(three.containing(np.array([5.0, 0.0]))) == 0


def test_distance_and_name(three):
    assert three.distance(shapely.Point(5, 0)) == pytest.approx(1.0)
    assert three.name(2) == "obstacle 2"
    empty = ObstacleSet.from_convex([], [])
    assert empty.distance(shapely.Point(0, 0)) == float("inf")
    assert empty.is_free(np.zeros(2), np.ones(2))
    assert len(empty.containing(np.zeros(2))) == 0


def test_entry_distances_of_convex_obstacles_match_shapely():
    # first_blocking orders convex obstacles by a Cyrus–Beck entry distance; it must agree
    # with the distance from a to the segment's intersection with each obstacle.
    from igpath.generate import random_convex_polygon

    rng = np.random.default_rng(5)
    polys = [random_convex_polygon(rng, (3.0 * k, rng.uniform(-1, 1)), 1.2) for k in range(1, 9)]
    obstacles = ObstacleSet.from_convex(polys, [(k,) for k in range(len(polys))])
    for _ in range(50):
        a = np.array([-1.0, rng.uniform(-2, 2)])
        b = np.array([30.0, rng.uniform(-2, 2)])
        hits = obstacles.blocking(a, b)
        if len(hits) == 0:
            continue
        ours = obstacles._entries(a, b, hits)
        crossings = shapely.intersection(shapely.LineString([a, b]), obstacles.geoms[hits])
        theirs = shapely.distance(shapely.Point(a), crossings)
        np.testing.assert_allclose(ours, theirs, rtol=1e-9, atol=1e-9)
        assert obstacles.first_blocking(a, b) == int(hits[np.argmin(theirs)])
