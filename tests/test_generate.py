"""Seeded random scenarios like the paper's."""

import numpy as np
import pytest
import shapely

import igpath
from igpath import InvalidInputError
from igpath.generate import PAPER_START, random_convex_polygon, random_obstacles, random_scenario
from igpath.geometry.hull import signed_area


def test_same_seed_same_obstacles_other_seed_others():
    a, b = random_obstacles(40, 30, 5), random_obstacles(40, 30, 5)
    assert len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    c = random_obstacles(40, 30, 6)
    assert not all(np.array_equal(x, y) for x, y in zip(a, c, strict=False))


@pytest.mark.parametrize("area, count", [(40, 30), (100, 15), (20, 5)])
def test_obstacles_are_convex_separate_inside_and_keep_the_start_free(area, count):
    obstacles = random_obstacles(area, count, 1)
    assert 0.8 * count <= len(obstacles) <= count
    shapes = [shapely.Polygon(o) for o in obstacles]
    for ring, shape in zip(obstacles, shapes, strict=True):
        assert signed_area(ring) > 0
        assert shape.convex_hull.area == pytest.approx(shape.area)
        xmin, ymin, xmax, ymax = shape.bounds
        assert xmin >= 0 and ymin >= 0 and xmax <= area and ymax <= area
        assert shape.distance(shapely.Point(PAPER_START)) >= 1.5
    for i in range(len(shapes)):
        for j in range(i + 1, len(shapes)):
            assert shapes[i].distance(shapes[j]) >= 1.2
    # none merge when planned with the paper's clearance
    env = igpath.Environment(obstacles, clearance=0.5)
    assert env.merged == [] and len(env.covers) == len(obstacles)


def test_sparse_obstacles_are_large():
    dense = random_obstacles(40, 30, 2)
    sparse = random_obstacles(100, 15, 2)
    mean_area = [np.mean([shapely.Polygon(o).area for o in obs]) for obs in (dense, sparse)]
    assert mean_area[1] > 4 * mean_area[0]


def test_random_scenario():
    sc = random_scenario(40, 30, 3, goals=25, clearance=0.5)
    assert sc.start.tolist() == list(PAPER_START)
    assert len(sc.goals) == 25 and sc.bounds == (0, 0, 40, 40) and sc.clearance == 0.5
    env = igpath.Environment(sc.obstacles, clearance=0.5, bounds=sc.bounds)
    for goal in sc.goals:
        env.check_endpoint(goal, "goal")  # outside every cover: no error
    again = random_scenario(40, 30, 3, goals=25, clearance=0.5)
    assert all(np.array_equal(g, h) for g, h in zip(sc.goals, again.goals, strict=True))


def test_random_convex_polygon_within_radius():
    rng = np.random.default_rng(0)
    for _ in range(50):
        ring = random_convex_polygon(rng, (5, 5), 2.0, 6)
        assert signed_area(ring) > 0
        assert np.all(np.hypot(*(ring - 5).T) <= 2.0 + 1e-12)


def test_no_obstacles_and_bad_arguments():
    assert random_obstacles(10, 0, 1) == []
    assert len(random_scenario(10, 0, 1, goals=3).goals) == 3
    with pytest.raises(InvalidInputError, match="area"):
        random_obstacles(0, 3, 1)
    with pytest.raises(InvalidInputError, match="area"):
        random_obstacles(float("nan"), 3, 1)
    with pytest.raises(InvalidInputError, match="obstacles"):
        random_obstacles(10, -1, 1)


@pytest.mark.parametrize(
    "kwargs, pattern",
    [
        ({"goals": 0}, "goals"),
        ({"goals": -2}, "goals"),
        ({"clearance": -1.0}, "clearance"),
        ({"clearance": float("nan")}, "clearance"),
    ],
)
def test_random_scenario_rejects_bad_arguments(kwargs, pattern):
    with pytest.raises(InvalidInputError, match=pattern):
        random_scenario(40, 5, 1, **kwargs)


@pytest.mark.parametrize("seed", [-1, 1.5, "one"])
def test_bad_seed(seed):
    with pytest.raises(InvalidInputError, match="seed"):
        random_obstacles(40, 5, seed)


def test_huge_area_is_an_input_error_not_an_overflow():
    with pytest.raises(InvalidInputError, match="area"):
        random_obstacles(1e300, 3, 1)


def test_too_many_random_obstacles_is_refused():
    from igpath.generate import MAX_RANDOM_OBSTACLES, random_obstacles

    with pytest.raises(igpath.InvalidInputError, match="at most"):
        random_obstacles(100, MAX_RANDOM_OBSTACLES + 1, 0)
