"""check_path: the verdict every planner's output gets before it reaches a user."""

import math

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from igpath.geometry.hull import convex_hull
from igpath.geometry.inflation import inflate_convex
from igpath.obstacles import ObstacleSet, convex_covers
from igpath.planning.validation import MarginLegs, check_path

S, T = np.array([0.0, 0.0]), np.array([10.0, 0.0])


@pytest.fixture
def box():
    hulls, sources = convex_covers([shapely.box(4, -1, 6, 1)])
    return ObstacleSet.from_convex(hulls, sources)


@pytest.fixture
def grown(box):
    return ObstacleSet.from_convex([inflate_convex(box.vertices[0], 0.5)], box.sources)


def test_good_path(box):
    path = np.array([S, [4, -1], [6, -1], T])
    verdict = check_path(path, S, T, box, box, 0.0)
    assert verdict.ok and verdict.reason == ""
    assert verdict.min_clearance == 0.0


def test_leg_through_an_obstacle_names_leg_and_obstacle(box):
    path = np.array([S, [5, 3], [5, -3], T])
    verdict = check_path(path, S, T, box, box, 0.0)
    assert not verdict.ok
    assert verdict.reason.startswith("leg 1 (5, 3) -> (5, -3) enters obstacle 0")


@pytest.mark.parametrize(
    "path, reason",
    [
        (np.array([[1.0, 0.0], [5.0, 3.0], T]), "does not begin at the start"),
        (np.array([S, [5.0, 3.0], [9.0, 0.0]]), "does not end at the goal"),
        (np.array([S]), "shape"),
        (np.array([S, [np.nan, 1.0], T]), "non-finite"),
        (np.zeros((3, 3)), "shape"),
    ],
)
def test_malformed_paths(box, path, reason):
    verdict = check_path(path, S, T, box, box, 0.0)
    assert not verdict.ok and reason in verdict.reason


def test_clearance_promise(box, grown):
    # Around the grown obstacle's corners: at least 0.5 from the original everywhere.
    ring = grown.vertices[0]
    low = ring[ring[:, 1] < -1.4]
    path = np.array([S, *low[np.argsort(low[:, 0])], T])
    verdict = check_path(path, S, T, grown, box, 0.5)
    assert verdict.ok, verdict.reason
    assert verdict.min_clearance == pytest.approx(
        shapely.box(4, -1, 6, 1).distance(shapely.LineString(path)))
    # Hugging the original: no leg enters it, but the promise is broken.
    tight = np.array([S, [4, -1.2], [6, -1.2], T])
    verdict = check_path(tight, S, T, box, box, 0.5)
    assert not verdict.ok and "clearance 0.191565 is below the promised 0.5" in verdict.reason


def test_point_path_and_no_obstacles():
    empty = ObstacleSet.from_convex([], [])
    verdict = check_path(np.array([S, S]), S, S, empty, empty, 0.5)
    assert verdict.ok and verdict.min_clearance == math.inf


# -- the ways out of a clearance margin: the only legs excused from the clearance ----------
NEAR = np.array([6.25, 0.0])  # 0.25 east of the box: inside the grown cover (to x = 6.5)
OUT = np.array([6.6, 0.0])    # just outside it


def _out_and_around():
    return np.array([NEAR, OUT, [6.6, 1.6], T])


def test_a_way_out_of_the_margin_is_excused_and_measured(box, grown):
    path = _out_and_around()
    verdict = check_path(path, NEAR, T, grown, box, 0.5, margin_legs=MarginLegs(start=path[:2]))
    assert verdict.ok, verdict.reason
    assert verdict.start_clearance == pytest.approx(0.25)
    assert verdict.min_clearance == pytest.approx(0.25)
    assert math.isnan(verdict.goal_clearance)
    # Without the excuse the same path is refused: the relaxation is explicit.
    assert not check_path(path, NEAR, T, grown, box, 0.5).ok


def test_a_way_into_the_goals_margin_is_excused(box, grown):
    path = _out_and_around()[::-1].copy()
    verdict = check_path(path, T, NEAR, grown, box, 0.5, margin_legs=MarginLegs(goal=path[-2:]))
    assert verdict.ok and verdict.goal_clearance == pytest.approx(0.25)


def test_only_the_given_legs_are_excused(box, grown):
    # The second leg also runs inside the cover (along x = 6.3): not part of the way out.
    path = np.array([NEAR, [6.3, 0.0], [6.3, 1.6], T])
    verdict = check_path(path, NEAR, T, grown, box, 0.5, margin_legs=MarginLegs(start=path[:2]))
    assert not verdict.ok and "ends inside a grown cover" in verdict.reason
    # Given as the way, both legs are excused (the checker guarantees safety and measures the
    # clearance; that the front's way is the shortest is tested in tests/test_endpoints.py).
    verdict = check_path(path, NEAR, T, grown, box, 0.5, margin_legs=MarginLegs(start=path[:3]))
    assert verdict.ok and verdict.start_clearance == pytest.approx(0.25)


def test_a_way_out_may_not_enter_the_obstacle(box, grown):
    path = np.array([NEAR, [3.4, 0.0], [3.4, 1.6], T])  # straight through the box
    way = np.array([NEAR, [3.4, 0.0]])
    verdict = check_path(path, NEAR, T, grown, box, 0.5, margin_legs=MarginLegs(start=way))
    assert not verdict.ok
    assert verdict.reason.startswith("the way out of the start's margin, leg (6.25, 0) -> "
                                     "(3.4, 0), enters obstacle 0")


def test_the_path_must_begin_with_the_way_given(box, grown):
    path = _out_and_around()
    other = np.array([NEAR, [6.7, 0.0]])
    verdict = check_path(path, NEAR, T, grown, box, 0.5, margin_legs=MarginLegs(start=other))
    assert not verdict.ok and "does not begin with the way out" in verdict.reason


def test_the_rest_keeps_the_full_check(box, grown):
    path = np.array([NEAR, OUT, [6.6, 0.3], [3, 0.3], [0, 0]])  # back through the cover
    verdict = check_path(path, NEAR, S, grown, box, 0.5, margin_legs=MarginLegs(start=path[:2]))
    assert not verdict.ok and "enters obstacle 0" in verdict.reason


def test_no_move_in_a_margin(box, grown):
    path = np.array([NEAR, NEAR])
    verdict = check_path(path, NEAR, NEAR, grown, box, 0.5, margin_legs=MarginLegs(start=path))
    assert verdict.ok and verdict.min_clearance == pytest.approx(0.25)


@pytest.mark.parametrize("clearance", [0.0, 1.5, math.inf])
def test_a_passed_verdict_is_the_constructors(clearance):
    import dataclasses

    from igpath.planning.validation import PathCheck, _passed

    fast, slow = _passed(clearance), PathCheck(True, "", clearance)
    assert list(vars(fast)) == [f.name for f in dataclasses.fields(PathCheck)]
    for f in dataclasses.fields(PathCheck):
        a, b = getattr(fast, f.name), getattr(slow, f.name)
        assert a is b or a == b, f.name


@given(st.integers(0, 100_000), st.sampled_from([1e-3, 1.0, 1e4]),
       st.sampled_from([0.0, 4.0e6]), st.booleans())
def test_the_scalar_distance_is_the_array_distance(seed, scale, offset, prepared):
    # The checker's clearance asks GEOS through the geometry's scalar method: the value the
    # vectorised shapely.distance gives, bit for bit (touching and crossing paths too).
    rng = np.random.default_rng(seed)
    poly = shapely.Polygon(offset + scale * convex_hull(rng.uniform(0, 10, (7, 2))))
    if prepared:
        shapely.prepare(poly)
    path = offset + scale * rng.uniform(-5, 15, (int(rng.integers(2, 6)), 2))
    if seed % 3 == 0:  # a waypoint on an edge
        c = shapely.get_coordinates(poly)
        k = int(rng.integers(len(c) - 1))
        path[int(rng.integers(len(path)))] = c[k] + rng.random() * (c[k + 1] - c[k])
    line = shapely.linestrings(path)
    assert line.distance(poly) == shapely.distance(line, poly)


@given(st.integers(0, 10_000), st.sampled_from([0.0, 0.3]),
       st.sampled_from([(0.0, 0.0), (5.0e5, 4.0e6)]))
def test_check_planned_is_the_steps_one_by_one(seed, clearance, origin):
    # The front's one compiled call gives what drop_repeated, check_path and world_path
    # give, step by step (with the kernels off: GEOS), for a path that passes; None for one
    # that does not (the caller then takes the steps, which say why).
    from igpath import kernels
    from igpath.planning.base import world_path
    from igpath.planning.simplify import drop_repeated
    from igpath.planning.validation import check_planned

    rng = np.random.default_rng(seed)
    raw = [convex_hull(rng.uniform(0, 4, (6, 2)) + np.array([6.0 * k, 3.0 * (k % 2)]))
           for k in range(4)]
    reference = ObstacleSet.from_convex(raw, [(k,) for k in range(4)])
    obstacles = reference if clearance == 0.0 else ObstacleSet.from_convex(
        [inflate_convex(v, clearance) for v in raw], reference.sources)
    origin = np.array(origin)
    verts = np.concatenate(obstacles.vertices)
    pool = np.vstack([verts, rng.uniform(-3, 27, (12, 2)), rng.uniform(-3, 27, (2, 2))])
    for _ in range(6):
        path = pool[rng.integers(0, len(pool), rng.integers(2, 6))]
        if rng.random() < 0.3:
            path = np.repeat(path, rng.integers(1, 3, len(path)), axis=0)  # repeated points
        first, last = path[0] + origin, path[-1] + origin
        got = check_planned(path, path[0], path[-1], obstacles, reference, clearance, origin,
                            first, last)
        with kernels.use(False):
            kept = drop_repeated(path)
            want = check_path(kept, path[0], path[-1], obstacles, reference, clearance, origin)
            world, length = world_path(kept, origin, first, last)
        if got is None:
            continue  # the caller takes the steps (the general path, tested on its own)
        assert want.ok
        clearance, got_world, got_length = got
        assert clearance == want.min_clearance
        assert np.array_equal(got_world, world) and got_length == length


def test_check_planned_passes_the_usual_path_in_one_call(box):
    from igpath.planning.validation import check_planned

    path = np.array([S, [4.0, -1.0], [6.0, -1.0], T])
    got = check_planned(path, S, T, box, box, 0.0, np.zeros(2), S, T)
    assert got is not None and got[0] == 0.0
    assert got[2] == pytest.approx(2 + 2 * math.hypot(4, 1))
    blocked = np.array([S, T])  # through the box: not passed, the steps say why
    assert check_planned(blocked, S, T, box, box, 0.0, np.zeros(2), S, T) is None


def test_check_planned_hands_subnormal_legs_to_geos():
    # GEOS divides by a length that underflows to 0 here; the kernel leaves that to GEOS
    # (the contract suite's subnormal query), and the verdict is the step-by-step one.
    from igpath import kernels
    from igpath.planning.validation import check_planned

    quad = np.array([[0.003, 0.002], [0.00299144, 0.00213053], [0.00296593, 0.00225882],
                     [0.00100856, 0.00186947]])
    obs = ObstacleSet.from_convex([convex_hull(quad)], [(0,)])
    path = np.array([[0.0, 0.0], [0.0, 4.7473119e-167]])
    got = check_planned(path, path[0], path[-1], obs, obs, 0.0, np.zeros(2), path[0], path[1])
    with kernels.use(False):
        want = check_path(path, path[0], path[-1], obs, obs, 0.0)
    assert got is not None and got[0] == want.min_clearance
