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


# -- building-like maps (igpath generate --shape) ------------------------------------------
from igpath.generate import BUILDING_SHAPES, building_obstacles, building_scenario  # noqa: E402


@pytest.mark.parametrize("shape", BUILDING_SHAPES)
def test_buildings_are_valid_apart_counter_clockwise_and_seeded(shape):
    obstacles, width, height = building_obstacles(400, 7, shape=shape)
    assert len(obstacles) == 400
    polys = [shapely.Polygon(o) for o in obstacles]
    assert all(p.is_valid for p in polys)
    assert all(signed_area(o) > 0 for o in obstacles)
    tree = shapely.STRtree(polys)
    a, b = tree.query(polys, predicate="dwithin", distance=1.999)
    assert (a == b).all()  # the streets keep them at least 2 apart
    union = shapely.union_all(polys)
    assert shapely.box(0, 0, width, height).contains(union)
    again, _, _ = building_obstacles(400, 7, shape=shape)
    assert all(np.array_equal(x, y) for x, y in zip(obstacles, again, strict=True))
    kinds = {len(o) for o in obstacles}
    assert kinds == {"lshape": {6}, "convex": {8}, "mixed": {6, 8}}[shape]


def test_l_shapes_are_concave_and_convex_shapes_convex():
    ls, _, _ = building_obstacles(50, 1, shape="lshape")
    cs, _, _ = building_obstacles(50, 1, shape="convex")
    assert all(shapely.Polygon(o).convex_hull.area > shapely.Polygon(o).area * 1.01 for o in ls)
    assert all(shapely.Polygon(o).convex_hull.area == pytest.approx(shapely.Polygon(o).area)
               for o in cs)


def test_building_map_of_100000_is_fast_enough_to_generate():
    obstacles, width, height = building_obstacles(100_000, 0)
    assert len(obstacles) == 100_000 and (width, height) == (3170.0, 3160.0)


def test_building_scenario_goals_are_free_and_plannable():
    sc = building_scenario(100, 2, shape="mixed", goals=4, clearance=0.5)
    env = igpath.Environment(sc.obstacles, clearance=0.5, bounds=sc.bounds)
    for goal in sc.goals:
        assert env.plan(sc.start, goal, "polyanya", model="polygon").success


@pytest.mark.parametrize("kwargs, word", [
    ({"count": -1, "seed": 0}, "obstacles"), ({"count": 10, "seed": -1}, "seed"),
    ({"count": 10, "seed": 0, "shape": "round"}, "shape"),
    ({"count": 10, "seed": 0, "street": 6.0}, "street"),
])
def test_building_obstacles_refuse_bad_input(kwargs, word):
    with pytest.raises(InvalidInputError, match=word):
        building_obstacles(**kwargs)


def test_cli_generate_shape(tmp_path):
    from igpath.cli import main
    from igpath.io.scenario_json import read_scenario

    out = tmp_path / "city.json"
    assert main(["generate", "--shape", "lshape", "--obstacles", "50", "--goals", "3",
                 "-o", str(out)]) == 0
    sc = read_scenario(out)
    assert len(sc.obstacles) == 50 and len(sc.goals) == 3
    assert main(["plan", str(out), "--method", "polyanya", "--model", "polygon"]) == 0
