"""The paper's planner (Algorithm 3 + re-planning) on random dense and sparse maps."""

import contextlib
import signal

import numpy as np
import pytest
import shapely
from _pathcheck import assert_valid_path
from hypothesis import event, given, settings
from hypothesis import strategies as st

import igpath
from igpath import InvalidInputError, PlanStatus
from igpath.generate import random_convex_polygon, random_scenario

# (area, obstacles): the paper's dense 40×40 and sparse 100×100 maps of large obstacles.
MAPS = {"dense-40": (40, 30), "sparse-100": (100, 15)}


@contextlib.contextmanager
def must_finish(seconds):
    """Fail (instead of hanging) if the block runs longer than ``seconds``."""

    def alarm(signum, frame):
        raise AssertionError(f"planner did not finish within {seconds} s")

    previous = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


@pytest.fixture(scope="module", params=sorted(MAPS))
def random_maps(request):
    area, count = MAPS[request.param]
    return request.param, [random_scenario(area, count, seed, goals=20) for seed in range(5)]


def test_every_success_is_valid_and_the_success_rate(random_maps):
    name, scenarios = random_maps
    ok = total = 0
    for sc in scenarios:
        env = igpath.Environment(sc.obstacles, clearance=0.5, bounds=sc.bounds)
        for goal in sc.goals:
            res = env.plan(sc.start, goal, "igp")
            total += 1
            if res.success:
                ok += 1
                assert_valid_path(res, sc.start, goal, sc.obstacles, 0.5)
                assert res.min_clearance >= 0.5 * (1 - 1e-6)
            else:
                assert res.status in (PlanStatus.FAILED, PlanStatus.NO_PATH)
                assert res.message
    rate = ok / total
    print(f"igp SUCCESS on {name}: {ok}/{total} = {rate:.1%}")
    assert rate >= 0.99


@pytest.mark.parametrize("options", [{"shortcut": False}, {"replan": False}])
def test_variants_are_valid_when_they_succeed(random_maps, options):
    _, scenarios = random_maps
    for sc in scenarios[:2]:
        env = igpath.Environment(sc.obstacles, clearance=0.5, bounds=sc.bounds)
        for goal in sc.goals:
            res = env.plan(sc.start, goal, "igp", **options)
            if res.success:
                assert_valid_path(res, sc.start, goal, sc.obstacles, 0.5)


def test_shortcut_never_lengthens(random_maps):
    _, scenarios = random_maps
    sc = scenarios[0]
    env = igpath.Environment(sc.obstacles, clearance=0.5, bounds=sc.bounds)
    for goal in sc.goals:
        plain = env.plan(sc.start, goal, "igp", shortcut=False)
        short = env.plan(sc.start, goal, "igp")
        if plain.success:
            assert short.success
            assert short.length <= plain.length * (1 + 1e-12)
            assert len(short.path) <= len(plain.path)


def test_reversed_queries(random_maps):
    _, scenarios = random_maps
    sc = scenarios[1]
    env = igpath.Environment(sc.obstacles, clearance=0.5, bounds=sc.bounds)
    for goal in sc.goals:
        back = env.plan(goal, sc.start, "igp")
        assert back.success, back.message
        assert_valid_path(back, goal, sc.start, sc.obstacles, 0.5)


def test_clearance_zero_and_paper_mode_paths_are_valid(random_maps):
    _, scenarios = random_maps
    sc = scenarios[2]
    for kwargs in ({"clearance": 0.0}, {"clearance": 0.5, "safety": "paper"}):
        env = igpath.Environment(sc.obstacles, bounds=sc.bounds, **kwargs)
        for goal in sc.goals:
            res = env.plan(sc.start, goal, "igp")
            if res.success:
                assert_valid_path(res, sc.start, goal, sc.obstacles, 0.0)


def test_paper_mode_keeps_its_shifted_points_unless_shortcut_is_asked_for(random_maps):
    _, scenarios = random_maps
    sc = scenarios[2]
    env = igpath.Environment(sc.obstacles, bounds=sc.bounds, clearance=0.5, safety="paper")
    detoured = 0
    for goal in sc.goals:
        default = env.plan(sc.start, goal, "igp")
        exact = env.plan(sc.start, goal, "igp", shortcut=False)
        short = env.plan(sc.start, goal, "igp", shortcut=True)
        if not (default.success and exact.success and short.success):
            continue
        np.testing.assert_array_equal(default.path, exact.path)
        assert short.length <= exact.length + 1e-9
        detoured += len(exact.path) > 2
    assert detoured > 0


@st.composite
def soups(draw):
    """Random convex obstacles anywhere, overlapping or touching, of any size, and a query."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    count = draw(st.integers(0, 25))
    area = draw(st.sampled_from([10.0, 40.0]))
    obstacles = [
        random_convex_polygon(rng, rng.uniform(0, area, 2), rng.uniform(0.2, area / 5),
                              int(rng.integers(3, 9)))
        for _ in range(count)
    ]
    clearance = draw(st.sampled_from([0.0, 0.3, 1.0]))
    safety = draw(st.sampled_from(["inflate", "paper"]))
    start, goal = rng.uniform(-1, area + 1, 2), rng.uniform(-1, area + 1, 2)
    return obstacles, clearance, safety, start, goal


@settings(max_examples=120)
@given(soups(), st.sampled_from(["igp", "traditional"]))
def test_terminates_on_every_input(soup, method):
    obstacles, clearance, safety, start, goal = soup
    env = igpath.Environment(obstacles, clearance=clearance, safety=safety)
    with must_finish(20):
        try:
            res = env.plan(start, goal, method)
        except InvalidInputError as exc:  # start or goal inside an obstacle
            assert "start" in str(exc) or "goal" in str(exc)
            event("endpoint rejected")
            return
    event(f"{method} {res.status.value}")
    assert res.status in set(PlanStatus) - {PlanStatus.TIMEOUT}
    if res.success:
        required = clearance if safety == "inflate" else 0.0
        assert_valid_path(res, start, goal, obstacles, required, scale=40.0, merged=True)
    else:
        assert res.message and res.path.shape == (0, 2)


# -- the paper's figures ----------------------------------------------------------------------
def fig5_scene():
    """A big obstacle across S–T; smaller ones sit on the lines to its corners (paper Fig. 5)."""
    big = shapely.box(10, -5, 14, 5)
    upper = shapely.box(4.5, 2, 5.5, 3)      # on S → (10, 5)
    lower = shapely.box(4.5, -3, 5.5, -2)    # on S → (10, -5)
    return [big, upper, lower], (0.0, 0.0), (20.0, 0.0)


@pytest.mark.parametrize("clearance", [0.0, 0.5])
def test_fig5_replanning_repairs_what_the_loop_alone_gets_wrong(clearance):
    obstacles, s, t = fig5_scene()
    env = igpath.Environment(obstacles, clearance=clearance)
    res = env.plan(s, t, "igp", shortcut=False)
    assert res.success
    assert res.stats["replans"] >= 1
    assert_valid_path(res, s, t, obstacles, clearance)
    initial = env.plan(s, t, "igp", replan=False, shortcut=False)
    assert initial.status is PlanStatus.FAILED
    assert "invalid path rejected" in initial.message


def test_work_and_depth_bounds_end_a_query():
    obstacles, s, t = fig5_scene()
    env = igpath.Environment(obstacles, clearance=0)
    res = env.plan(s, t, "igp", work_limit=1)
    assert res.status is PlanStatus.FAILED and "work bound" in res.message
    res = env.plan(s, t, "igp", max_depth=0)
    assert res.status is PlanStatus.FAILED and "recursion" in res.message


def test_time_limit_gives_timeout():
    sc = random_scenario(40, 30, 3, goals=1)
    env = igpath.Environment(sc.obstacles, clearance=0.5)
    res = env.plan(sc.start, (39.0, 39.0), "igp", time_limit=1e-9)
    assert res.status is PlanStatus.TIMEOUT and res.path.shape == (0, 2)


TRANSFORMS = {
    "rotate-90": lambda p: np.column_stack([-p[..., 1], p[..., 0]]).reshape(p.shape),
    "mirror-x": lambda p: p * [-1.0, 1.0],
    "scale-2": lambda p: p * 2.0,
    "translate": lambda p: p + [1000.25, -3000.5],
}


@pytest.mark.parametrize("name", sorted(TRANSFORMS))
def test_transformed_scene_gives_the_transformed_path(name):
    """A rotated, mirrored, scaled or moved scene plans the same path, transformed."""
    f = TRANSFORMS[name]
    factor = 2.0 if name == "scale-2" else 1.0
    for area, count, seed in [(40, 30, 11), (100, 15, 12)]:
        sc = random_scenario(area, count, seed, goals=10)
        env = igpath.Environment(sc.obstacles, clearance=0.5)
        moved = igpath.Environment([f(np.asarray(o)) for o in sc.obstacles], clearance=0.5 * factor)
        for goal in sc.goals:
            a = env.plan(sc.start, goal)
            b = moved.plan(f(sc.start), f(goal))
            assert a.success and b.success
            assert b.length == pytest.approx(a.length * factor, rel=1e-9)
            assert np.allclose(b.path, f(a.path), rtol=0, atol=1e-9 * area)


def test_replanning_from_any_waypoint_is_accepted():
    """A waypoint lies on a cover's boundary, where a start is allowed: a UAV re-planning
    from where it is (a waypoint of its last path) must not be told it is inside the cover."""
    for area, count in MAPS.values():
        sc = random_scenario(area, count, 4, goals=15)
        env = igpath.Environment(sc.obstacles, clearance=0.5)
        for goal in sc.goals:
            res = env.plan(sc.start, goal)
            for waypoint in res.path[1:-1]:
                again = env.plan(waypoint, goal)  # no InvalidInputError
                assert again.success
                assert_valid_path(again, waypoint, goal, sc.obstacles, 0.5)


def test_replanning_from_waypoints_far_from_zero():
    # Far from zero the local frame rounds a returned waypoint (on its cover's boundary) by
    # an ulp, sometimes into the cover: it is then left by a tiny way out, not refused.
    shift = np.array([500_000.0, 4_100_000.0])
    sc = random_scenario(40, 30, 4, goals=15)
    env = igpath.Environment([o + shift for o in sc.obstacles], clearance=0.5)
    replanned = 0
    for goal in sc.goals:
        for waypoint in env.plan(sc.start + shift, goal + shift).path[1:-1]:
            res = env.plan(waypoint, goal + shift)
            assert res.success, res.message
            assert res.min_clearance >= 0.5 * (1 - 1e-6)
            if "reduced_clearance_start" in res.stats:
                replanned += 1
                assert res.stats["margin_legs_start"] == 1
                assert np.hypot(*(res.path[1] - res.path[0])) < 1e-6
    assert replanned > 0  # the rounding case this test is about does occur
