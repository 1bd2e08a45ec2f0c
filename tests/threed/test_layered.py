"""The layered planner against the issue's properties and a brute-force layered model."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

import igpath
from igpath import Environment3D, Prism
from igpath.threed import check_path_3d
from igpath.threed.layered import vertical_exact

from ._oracle import assert_valid_3d, layered_oracle
from ._scenes import BAND, crossings, scenes, shape_scenes


def env_of(scene, **kw):
    return Environment3D(scene.prisms, band=scene.band, clearance=scene.alpha,
                         vertical_clearance=scene.beta, **kw)


@settings(max_examples=40)
@given(st.one_of(scenes(), crossings()))
def test_equals_a_brute_force_search_of_the_same_model(scene):
    env = env_of(scene)
    for climb, descent in [(1.0, 1.0), (0.2, 0.5)]:
        res = env.plan(scene.start, scene.goal, climb_cost=climb, descent_cost=descent)
        best = layered_oracle(scene.start, scene.goal, scene.prisms, scene.band, scene.alpha,
                              scene.beta, climb, descent)
        assert math.isfinite(best)  # the ends stand outside every footprint: a route exists
        assert res.success, res.message
        assert res.cost == pytest.approx(best, rel=1e-9)
        assert_valid_3d(res, scene.start, scene.goal, scene.prisms, scene.band, scene.alpha,
                        scene.beta)


@given(scenes(heights=False, same_altitude=True))
def test_prisms_spanning_the_whole_band_give_the_2d_optimum(scene):
    res = env_of(scene).plan(scene.start, scene.goal)
    flat = igpath.Environment([p.footprint for p in scene.prisms], clearance=scene.alpha)
    exact = flat.plan(scene.start[:2], scene.goal[:2], "visgraph")
    assert res.success and exact.success
    assert res.length == pytest.approx(exact.length, rel=1e-9)
    assert res.cost == pytest.approx(exact.length, rel=1e-9)
    assert res.climb == 0 and res.descent == 0
    assert np.all(res.path[:, 2] == scene.start[2])


@given(st.floats(1.0, 40.0), st.floats(0.0, 2.0), st.floats(0.0, 1.0), st.floats(0.1, 3.0),
       st.floats(0.1, 3.0), st.floats(2.0, 80.0))
def test_a_wall_is_climbed_over_exactly_when_that_is_cheaper(height, beta, frac, climb,
                                                             descent, half_width):
    wall = Prism(shapely.box(4, -half_width, 6, half_width), top=height)
    z = frac * (height + beta) * 0.999  # below the wall's top plus β
    start, goal = (0.0, 0.0, z), (10.0, 0.0, z)
    env = Environment3D([wall], band=(0.0, height + beta + 10.0), clearance=0.0,
                        vertical_clearance=beta)
    res = env.plan(start, goal, climb_cost=climb, descent_cost=descent)
    around = igpath.Environment([wall.footprint], clearance=0.0).plan(
        start[:2], goal[:2], "visgraph").length
    over = 10.0 + (climb + descent) * (height + beta - z)
    assert res.success
    assert res.cost == pytest.approx(min(over, around), rel=1e-9)
    if not math.isclose(over, around, rel_tol=1e-6):
        assert (res.climb > 0) == (over < around)
        if over < around:
            assert res.climb == pytest.approx(height + beta - z)
            assert res.path[:, 2].max() == pytest.approx(height + beta)


@given(scenes(heights=False, same_altitude=True), st.floats(0.5, 10.0))
def test_a_prism_whose_bottom_is_above_the_cruise_level_is_ignored(scene, gap):
    z = scene.start[2]
    if z + gap + scene.beta > BAND[1]:
        return  # no room above the cruise level for the floating prism
    floater = Prism(shapely.box(-10, -10, 40, 40), bottom=z + gap + scene.beta, top=BAND[1] + 5)
    base = env_of(scene).plan(scene.start, scene.goal)
    scene.prisms = [*scene.prisms, floater]
    res = env_of(scene).plan(scene.start, scene.goal)
    assert res.success and base.success
    assert res.cost == pytest.approx(base.cost, rel=1e-12)
    assert np.array_equal(res.path, base.path)


@settings(max_examples=30)
@given(scenes())
def test_costs_no_more_than_the_best_single_level_route(scene):
    env = env_of(scene)
    layered = env.plan(scene.start, scene.goal)
    for method in ("visgraph", "igp"):
        single = env.plan(scene.start, scene.goal, method)
        assert single.success, single.message
        assert layered.cost <= single.cost * (1 + 1e-9)
        assert_valid_3d(single, scene.start, scene.goal, scene.prisms, scene.band,
                        scene.alpha, scene.beta)


@settings(max_examples=30)
@given(scenes(), st.floats(0.0, 3.0), st.floats(0.0, 5.0))
def test_raising_climb_cost_never_increases_the_climb(scene, low, extra):
    env = env_of(scene)
    cheap = env.plan(scene.start, scene.goal, climb_cost=low)
    dear = env.plan(scene.start, scene.goal, climb_cost=low + extra)
    assert cheap.success and dear.success
    assert dear.climb <= cheap.climb + 1e-9 * (1 + cheap.climb)


@settings(max_examples=20)
@given(scenes(), st.floats(0.0, 3.0), st.floats(0.0, 3.0))
def test_reversed_query_with_swapped_costs_costs_the_same(scene, climb, descent):
    env = env_of(scene)
    there = env.plan(scene.start, scene.goal, climb_cost=climb, descent_cost=descent)
    back = env.plan(scene.goal, scene.start, climb_cost=descent, descent_cost=climb)
    assert there.cost == pytest.approx(back.cost, rel=1e-9, abs=1e-12)


@settings(max_examples=20)
@given(scenes(), st.sampled_from([(1000.0, -500.0), (5e5, 4e6)]))
def test_translated_scene_costs_the_same(scene, shift):
    base = env_of(scene).plan(scene.start, scene.goal)
    moved = [Prism(shapely.affinity.translate(p.footprint, *shift), p.bottom, p.top)
             for p in scene.prisms]
    start = (scene.start[0] + shift[0], scene.start[1] + shift[1], scene.start[2])
    goal = (scene.goal[0] + shift[0], scene.goal[1] + shift[1], scene.goal[2])
    res = Environment3D(moved, band=scene.band, clearance=scene.alpha,
                        vertical_clearance=scene.beta).plan(start, goal)
    assert res.success, res.message
    assert res.cost == pytest.approx(base.cost, rel=1e-8)


def test_level_graphs_are_built_once_and_reused():
    wall = Prism(shapely.box(4, -5, 6, 5), top=10)
    env = Environment3D([wall], band=(0, 50), clearance=0.5)
    env.plan((0, 0, 2), (10, 0, 2))
    planner = env.layered_planner()
    built = dict(planner._graphs)
    env.plan((0, 1, 3), (10, -1, 2))
    assert all(planner._graphs[k] is g for k, g in built.items())


def test_goal_between_touching_walls_is_inside_their_merged_cover():
    # Four walls around the goal touch, so the 2-D model merges them into one convex cover
    # (no path passes between touching obstacles), and the goal lies inside it.
    walls = [Prism(shapely.box(-5, -5, 5, -4), top=100), Prism(shapely.box(-5, 4, 5, 5), top=100),
             Prism(shapely.box(-5, -4, -4, 4), top=100), Prism(shapely.box(4, -4, 5, 4), top=100)]
    env = Environment3D(walls, band=(0, 50), clearance=0.0)
    with pytest.raises(igpath.InvalidInputError, match=r"goal: .*inside prisms 0\+1\+2\+3"):
        env.plan((-10, 0, 10), (0, 0, 10))


def test_known_limit_altitude_changes_only_at_turning_points_of_both_levels():
    # Under a slab from 3 up that covers the start, a wall to 4 across the way: the cheapest
    # flight goes under the slab, then climbs over the wall where the slab ends — at a point
    # that is a turning point of neither level, so the layered model flies around instead.
    slab = Prism(shapely.box(-10, -20, 2, 30), bottom=3)
    wall = Prism(shapely.box(10, -50, 11, 50), top=4)
    env = Environment3D([slab, wall], band=(0, 20), clearance=0.0, vertical_clearance=0.5)
    res = env.plan((-3, 5, 0), (20, 5, 0))
    assert res.success and res.climb == 0
    over = np.array([[-3, 5, 0], [5, 5, 0], [5, 5, 4.5], [15, 5, 4.5], [15, 5, 0], [20, 5, 0]],
                    dtype=float)
    assert check_path_3d(over, over[0], over[-1], env.model).ok
    assert 23 + 9 < res.cost  # the flight over costs 32: cheaper, and outside the model


def test_time_limit_is_a_timeout_with_the_reason():
    prisms = [Prism(shapely.box(x, y, x + 1, y + 1), top=float(1 + (x * 7 + y) % 9))
              for x in range(0, 15, 3) for y in range(0, 15, 3)]
    env = Environment3D(prisms, band=(0, 20), clearance=0.2)
    res = env.plan((-2, -2, 0), (17, 17, 0), time_limit=1e-9)
    assert res.status is igpath.PlanStatus.TIMEOUT and "time limit" in res.message
    assert res.path.shape == (0, 3)
    assert env.plan((-2, -2, 0), (17, 17, 0)).success


def test_vertical_exact_makes_climbs_vertical_and_merges_them():
    path = np.array([[0, 0, 0], [0, 0, 5], [1e-15, 0, 9], [7, 0, 9], [7, 0, 9],
                     [7, 1e-15, 3], [8, 0, 3]], dtype=float)
    out = vertical_exact(path)
    assert out.tolist() == [[0, 0, 0], [0, 0, 9], [7, 0, 9], [7, 0, 3], [8, 0, 3]]
    # A run of altitude changes that ends at the goal takes the goal's exact (x, y).
    end = vertical_exact(np.array([[0, 0, 0], [5, 5, 0], [5 + 1e-15, 5, 4]]))
    assert end.tolist() == [[0, 0, 0], [5 + 1e-15, 5, 0], [5 + 1e-15, 5, 4]]


# -- the polygon model: real footprints, concave and holed ---------------------------------------
@settings(max_examples=25)
@given(shape_scenes())
def test_polygon_model_equals_a_brute_force_search_of_the_same_model(scene):
    env = env_of(scene)
    res = env.plan(scene.start, scene.goal, model="polygon")
    best = layered_oracle(scene.start, scene.goal, scene.prisms, scene.band, scene.alpha,
                          scene.beta, exact=True)
    assert math.isfinite(best)
    assert res.success, res.message
    assert res.cost == pytest.approx(best, rel=1e-9)
    assert check_path_3d(res.path, res.path[0], res.path[-1], env.model,
                         igpath.ObstacleModel.POLYGON).ok
    assert_valid_3d(res, scene.start, scene.goal, scene.prisms, scene.band, scene.alpha,
                    scene.beta, exact=True)


@settings(max_examples=25)
@given(shape_scenes(alphas=(0.0,)))
def test_polygon_model_never_costs_more_than_the_hull_model(scene):
    # With α = 0 nothing is approximated: the real footprints are inside their covers and
    # every cover vertex is a convex vertex of the footprints' union, so the hull model's
    # layered graph is a subgraph of the polygon model's.
    env = env_of(scene)
    hull = env.plan(scene.start, scene.goal, model="hull")
    exact = env.plan(scene.start, scene.goal, model="polygon")
    assert hull.success and exact.success
    assert exact.cost <= hull.cost * (1 + 1e-12)


@settings(max_examples=15)
@given(shape_scenes(max_prisms=2))
def test_polygon_model_single_level_with_exact_2d_methods(scene):
    env = env_of(scene)
    layered = env.plan(scene.start, scene.goal, model="polygon")
    vis = env.plan(scene.start, scene.goal, "visgraph", model="polygon")
    mesh = env.plan(scene.start, scene.goal, "polyanya", model="polygon")
    assert vis.success and mesh.success, (vis.message, mesh.message)
    assert mesh.cost == pytest.approx(vis.cost, rel=1e-9)
    assert layered.cost <= vis.cost * (1 + 1e-9)
    for res in (vis, mesh):
        assert_valid_3d(res, scene.start, scene.goal, scene.prisms, scene.band, scene.alpha,
                        scene.beta, exact=True)


U_ZONE = Prism(shapely.Polygon([(0, 0), (9, 0), (9, 9), (6, 9), (6, 3), (3, 3), (3, 9),
                                (0, 9)]), bottom=-math.inf, top=20)


@pytest.mark.parametrize("method", ["layered", "visgraph", "polyanya"])
def test_a_start_in_a_u_zones_notch_below_its_ceiling_plans_in_the_polygon_model(method):
    env = Environment3D([U_ZONE], band=(0, 100), clearance=0.5)
    res = env.plan((4.5, 7, 10), (4.5, -5, 10), method, model="polygon")
    assert res.success, res.message
    # Out of the notch's open side (or over the top), never through the U.
    assert res.cost < 2 * 30
    assert_valid_3d(res, (4.5, 7, 10), (4.5, -5, 10), [U_ZONE], (0, 100), 0.5, 0.5, exact=True)
    with pytest.raises(igpath.InvalidInputError, match=r"^start: .* lies inside prism 0"):
        env.plan((4.5, 7, 10), (4.5, -5, 10), method, model="hull")


def test_a_hole_is_free_in_the_polygon_model():
    ring = Prism(shapely.Polygon([(0, 0), (10, 0), (10, 10), (0, 10)],
                                 [[(3, 3), (3, 7), (7, 7), (7, 3)]]), bottom=5, top=20)
    env = Environment3D([ring], band=(0, 30), clearance=0.5, vertical_clearance=1.0)
    # In the hole at 10 m: out under the ring (floor 5 - β = 4) to the goal.
    res = env.plan((5, 5, 10), (15, 5, 10), model="polygon")
    assert res.success, res.message
    assert res.path[:, 2].min() == pytest.approx(4.0)
    assert res.cost == pytest.approx(10 + 2 * 6)
