"""Environment and igpath.plan: endpoint checks, trivial queries, option errors, safety modes."""

import math
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
import pytest
import shapely
import shapely.affinity

import igpath
from igpath import InvalidInputError, PlanStatus
from igpath.options import OptionsBase, option
from igpath.planning.base import Planner, PlannerOutput, PlanningFailure
from igpath.planning.registry import PLANNERS

BOX = shapely.box(4, -1, 6, 1)


# -- start and goal ------------------------------------------------------------------------
@pytest.mark.parametrize("safety", ["inflate", "paper"])
@pytest.mark.parametrize("which", ["start", "goal"])
def test_endpoint_inside_an_obstacle(which, safety):
    env = igpath.Environment([shapely.box(20, 20, 21, 21), BOX], clearance=0.5, safety=safety)
    inside, free = (5.0, 0.5), (0.0, 0.0)
    args = (inside, free) if which == "start" else (free, inside)
    with pytest.raises(InvalidInputError, match=rf"^{which}: .*inside obstacle 1$"):
        env.plan(*args)


@pytest.mark.parametrize("which", ["start", "goal"])
def test_endpoint_inside_the_inflated_cover(which):
    env = igpath.Environment([BOX], clearance=0.5)
    near = (6.3, 0.0)  # 0.3 from the obstacle: outside it, inside its cover
    args = (near, (0.0, 0.0)) if which == "start" else ((0.0, 0.0), near)
    # Not a free point ...
    with pytest.raises(InvalidInputError, match=rf"^{which}: .*clearance 0.5 of obstacle 0"):
        env.check_endpoint(near, which)
    # ... but a plan leaves it by the shortest way (0.2 east) and reports the clearance.
    res = env.plan(*args)
    assert res.success
    way = res.path[:2] if which == "start" else res.path[:-3:-1]
    assert way[0].tolist() == [6.3, 0.0]
    assert way[1][1] == 0.0 and way[1][0] == pytest.approx(6.5, abs=1e-8)
    assert res.min_clearance == pytest.approx(0.3)
    assert res.stats[f"reduced_clearance_{which}"] == pytest.approx(0.3)
    assert res.stats[f"margin_legs_{which}"] == 1
    verb = "left by the shortest way" if which == "start" else "reached by the shortest way in"
    assert res.message == (f"{which} lay within the clearance 0.5 of obstacle 0 (0.3 from "
                           f"obstacle 0); {verb} (0.2); clearance reduced to 0.3")
    # The same point is free with clearance 0, or in paper mode (nothing is grown).
    for free_env in (igpath.Environment([BOX], clearance=0),
                     igpath.Environment([BOX], clearance=0.5, safety="paper")):
        res = free_env.plan(*args)
        assert res.success and not res.message
        assert not any(k.startswith(("reduced", "margin")) for k in res.stats)


def test_endpoint_inside_a_merged_obstacle_names_the_inputs():
    env = igpath.Environment([shapely.box(0, 0, 1, 1), shapely.box(1, 0, 2, 1)], clearance=0)
    with pytest.raises(InvalidInputError, match=r"start: .*obstacles 0\+1 \(merged\)"):
        env.plan((1.0, 0.5), (5.0, 5.0))


def test_endpoint_on_the_boundary_is_allowed():
    env = igpath.Environment([BOX], clearance=0)
    for start in [(4.0, 0.0), (4.0, -1.0), (5.0, 1.0)]:
        res = env.plan(start, (10.0, 0.0))
        assert res.success
        assert res.path[0].tolist() == list(start)
    # Centred on the origin, so the local frame is the world frame and the cover's vertices
    # are exactly on its boundary (elsewhere they are rounded on the way to world coordinates).
    grown = igpath.Environment([shapely.box(-1, -1, 1, 1)], clearance=0.5)
    assert np.array_equal(grown.origin, [0, 0])
    for start in grown.covers[0]:
        res = grown.plan(start, (10.0, 3.0))
        assert res.success and np.array_equal(res.path[0], start)


@pytest.mark.parametrize(
    "point, reason",
    [((0, float("nan")), "finite"), ((0, 1, 2), "shape"), ("ab", "string"), (None, "shape")],
)
def test_endpoint_must_be_a_finite_point(point, reason):
    env = igpath.Environment([BOX])
    with pytest.raises(InvalidInputError, match=f"start: .*{reason}"):
        env.plan(point, (0, 0))
    with pytest.raises(InvalidInputError, match=f"goal: .*{reason}"):
        env.plan((0, 0), point)


def test_endpoint_outside_the_bounds():
    env = igpath.Environment([BOX], bounds=(0, -5, 10, 5))
    with pytest.raises(InvalidInputError, match="goal: .*outside the bounds"):
        env.plan((1, 1), (11, 0))
    assert env.plan((0, -5), (10, 5)).success  # the bounds' own edge is inside


@pytest.mark.parametrize(
    "bounds", [(0, 0, 1), (1, 0, 0, 1), (0, 0, float("inf"), 1), "abcd", (0, 0, 0, 1)]
)
def test_bad_bounds(bounds):
    with pytest.raises(InvalidInputError, match="bounds"):
        igpath.Environment([], bounds=bounds)


# -- trivial queries -----------------------------------------------------------------------
@pytest.mark.parametrize("method", ["igp", "traditional"])
def test_start_equal_goal_is_success_of_length_zero(method):
    env = igpath.Environment([BOX])
    res = env.plan((1.0, 1.0), (1.0, 1.0), method)
    assert res.status is PlanStatus.SUCCESS
    assert res.length == 0.0
    assert res.path.shape[1] == 2 and np.all(res.path == [1.0, 1.0])


@pytest.mark.parametrize("method", ["igp", "traditional"])
def test_no_obstacles_gives_the_straight_line(method):
    res = igpath.plan((0, 0), (3, -4), [], method)
    assert res.success
    assert res.path.tolist() == [[0, 0], [3, -4]]
    assert res.length == 5.0
    assert res.min_clearance == math.inf
    assert res.method == method


def test_free_line_among_obstacles_is_kept():
    env = igpath.Environment([BOX, shapely.box(4, 5, 6, 6)])
    res = env.plan((0, 2.5), (10, 2.5))
    assert res.path.tolist() == [[0, 2.5], [10, 2.5]]
    assert res.min_clearance == pytest.approx(1.5)


def test_result_fields_on_success():
    res = igpath.plan((0, 0), (10, 0), [BOX], clearance=0.5)
    assert res.status is PlanStatus.SUCCESS and res.success
    assert res.path.dtype == np.float64 and res.path.ndim == 2 and res.path.shape[1] == 2
    assert res.path[0].tolist() == [0, 0] and res.path[-1].tolist() == [10, 0]
    legs = np.diff(res.path, axis=0)
    assert res.length == pytest.approx(float(np.hypot(*legs.T).sum()))
    assert res.min_clearance >= 0.5 * (1 - 1e-9)
    assert res.min_clearance == pytest.approx(BOX.distance(shapely.LineString(res.path)))
    assert res.stats["seconds"] >= 0 and "iterations" in res.stats


def test_plan_function_matches_environment():
    obstacles = [BOX, [(7, 2), (9, 2), (8, 4)]]
    env = igpath.Environment(obstacles, clearance=0.3)
    a = env.plan((0, 0), (12, 3))
    b = igpath.plan((0, 0), (12, 3), obstacles, clearance=0.3)
    assert np.array_equal(a.path, b.path) and a.length == b.length


def test_planner_is_prepared_once_and_reused():
    env = igpath.Environment([BOX])
    assert env.planner("igp") is env.planner("igp")
    assert env.planner("igp", shortcut=False) is not env.planner("igp")


def test_far_coordinates_plan_like_near_ones():
    """A UTM-sized offset changes nothing but the offset (planning runs in a local frame)."""
    shift = np.array([523_417.0, 4_182_901.0])
    obstacles = [BOX, shapely.box(7, -3, 8, 2)]
    near = igpath.plan((0, 0), (12, 0.5), obstacles)
    far = igpath.plan(shift + (0, 0), shift + (12, 0.5),
                      [shapely.affinity.translate(o, *shift) for o in obstacles])
    assert far.success and len(far.path) == len(near.path)
    assert np.allclose(far.path - shift, near.path, atol=1e-9)
    assert far.length == pytest.approx(near.length, rel=1e-12)
    assert far.path[0].tolist() == list(shift + (0, 0))  # end points returned exactly


# -- options -------------------------------------------------------------------------------
def test_unknown_method_lists_the_choices():
    with pytest.raises(InvalidInputError, match=r"method: 'astra' is not valid; choose one") as e:
        igpath.Environment([BOX]).plan((0, 0), (10, 0), "astra")
    for name in igpath.available_methods():
        assert repr(name) in str(e.value)


def test_unknown_safety_lists_the_choices():
    with pytest.raises(InvalidInputError, match="safety: 'grow'.*'inflate', 'paper'"):
        igpath.Environment([BOX], safety="grow")
    with pytest.raises(InvalidInputError, match="safety"):
        igpath.plan((0, 0), (1, 1), [], safety=3)


def test_unknown_option_lists_the_valid_options():
    with pytest.raises(InvalidInputError, match="unknown option 'shortcuts'.*shortcut"):
        igpath.Environment([BOX]).plan((0, 0), (10, 0), shortcuts=False)
    with pytest.raises(InvalidInputError, match="'traditional': unknown option 'shortcut'"):
        igpath.Environment([BOX]).plan((0, 0), (10, 0), "traditional", shortcut=False)


@pytest.mark.parametrize("clearance", [-0.1, -1, float("nan"), float("inf"), "wide", None])
def test_bad_clearance(clearance):
    with pytest.raises(InvalidInputError, match="clearance"):
        igpath.Environment([BOX], clearance=clearance)


def test_bad_obstacle_model_and_time_limit():
    env = igpath.Environment([BOX])
    with pytest.raises(InvalidInputError, match="^model: 'convex'.*'hull', 'polygon'"):
        env.plan((0, 0), (10, 0), model="convex")
    with pytest.raises(InvalidInputError, match="^model: method 'igp' supports only 'hull'"):
        env.plan((0, 0), (10, 0), model="polygon")
    for limit in (0, -1):
        with pytest.raises(InvalidInputError, match="time_limit"):
            env.plan((0, 0), (10, 0), time_limit=limit)


CONCAVE = [(0, 0), (10, 0), (10, 10), (6, 10), (6, 3), (4, 3), (4, 10), (0, 10)]  # a U


def test_the_obstacle_model_is_chosen_with_model_everywhere():
    env = igpath.Environment([CONCAVE], clearance=0)
    start, goal = (5, 12), (5, 5)  # the goal lies in the U's notch: inside the hull only
    with pytest.raises(InvalidInputError, match="inside obstacle 0"):
        env.plan(start, goal, "visgraph", model="hull")
    inner = env.plan(start, goal, "visgraph", model="polygon")
    assert inner.success
    direct = igpath.plan(start, goal, [CONCAVE], "visgraph", clearance=0, model="polygon")
    assert direct.path.tolist() == inner.path.tolist()
    assert env.planner("visgraph", model="polygon").obstacle_model is igpath.ObstacleModel.POLYGON


def test_obstacles_is_a_deprecated_alias_of_model():
    env = igpath.Environment([CONCAVE], clearance=0)
    with pytest.warns(DeprecationWarning, match="renamed model="):
        old = env.plan((5, 12), (5, 5), "visgraph", obstacles="polygon")
    assert old.path.tolist() == env.plan((5, 12), (5, 5), "visgraph", model="polygon").path.tolist()
    with pytest.warns(DeprecationWarning):
        assert env.planner("visgraph", obstacles="polygon") is env.planner("visgraph",
                                                                            model="polygon")
    with pytest.warns(DeprecationWarning), pytest.raises(InvalidInputError, match="not both"):
        env.plan((5, 12), (5, 5), "visgraph", model="hull", obstacles="polygon")
    with pytest.warns(DeprecationWarning), pytest.raises(InvalidInputError,
                                                         match="^obstacles: 'convex'"):
        env.plan((5, 12), (5, 5), obstacles="convex")


# -- safety modes ---------------------------------------------------------------------------
def test_inflate_mode_keeps_the_clearance():
    obstacles = [BOX, shapely.box(7, -3, 8, 2), shapely.box(1, 2, 3, 3)]
    env = igpath.Environment(obstacles, clearance=0.5)
    for goal in [(12, 0), (10, 4), (5, -4)]:
        res = env.plan((0, 0), goal)
        assert res.success
        line = shapely.LineString(res.path)
        true_clearance = min(o.distance(line) for o in obstacles)
        assert true_clearance >= 0.5 * (1 - 1e-6)
        assert res.min_clearance == pytest.approx(true_clearance)


def test_paper_mode_shifts_detours_perpendicular_to_st_and_reports_clearance():
    env = igpath.Environment([BOX], clearance=0.5, safety="paper")
    res = env.plan((0, 0), (10, 0), shortcut=False)
    assert res.success
    # the right-side detour (4, -1), (6, -1): "ordinate minus α"
    assert res.path.tolist() == [[0, 0], [4, -1.5], [6, -1.5], [10, 0]]
    achieved = BOX.distance(shapely.LineString(res.path))
    assert res.min_clearance == pytest.approx(achieved)
    assert 0 < achieved < 0.5  # the paper's rule does not guarantee α: it is reported


def test_paper_mode_shift_follows_the_st_direction():
    # The same scene rotated by 90°: S–T along +y, the shift is along x.
    box = shapely.box(-1, 4, 1, 6)
    res = igpath.plan((0, 0), (0, 10), [box], clearance=0.5, safety="paper", shortcut=False)
    assert res.success
    side = np.sign(res.path[1, 0])
    assert np.allclose(res.path[1:-1, 0], side * 1.5)
    assert res.min_clearance == pytest.approx(box.distance(shapely.LineString(res.path)))


# -- the environment checks every planner's output --------------------------------------------
class _Mode(StrEnum):
    THROUGH = "through"
    FAIL = "fail"
    NONE = "none"
    SPIN = "spin"


class _Bad(Planner):
    name = "test-bad"

    @dataclass(frozen=True)
    class Options(OptionsBase):
        mode: str = option("through", "choice", choices=_Mode)

    def __init__(self, workspace, obstacle_model, options=None):
        super().__init__(workspace, obstacle_model, options)
        self.mode = self.options.mode

    def query(self, start, goal, deadline):
        if self.mode == "through":
            return PlannerOutput(PlanStatus.SUCCESS, np.vstack([start, goal]))
        if self.mode == "fail":
            raise PlanningFailure("gave up on purpose")
        if self.mode == "none":
            return PlannerOutput(PlanStatus.SUCCESS, None)
        while True:
            deadline.check()


@pytest.fixture
def bad_planner():
    PLANNERS[_Bad.name] = _Bad
    yield _Bad.name
    del PLANNERS[_Bad.name]


def test_an_invalid_path_is_never_returned(bad_planner):
    env = igpath.Environment([BOX])
    res = env.plan((0, 0), (10, 0), bad_planner)
    assert res.status is PlanStatus.FAILED
    assert "invalid path rejected" in res.message and "obstacle 0" in res.message
    assert res.path.shape == (0, 2) and res.length == math.inf


def test_planner_failures_and_timeouts_become_statuses(bad_planner):
    env = igpath.Environment([BOX])
    fail = env.plan((0, 0), (10, 0), bad_planner, mode="fail")
    assert fail.status is PlanStatus.FAILED and "on purpose" in fail.message
    none = env.plan((0, 0), (10, 0), bad_planner, mode="none")
    assert none.status is PlanStatus.FAILED and none.path.shape == (0, 2)
    slow = env.plan((0, 0), (10, 0), bad_planner, mode="spin", time_limit=0.01)
    assert slow.status is PlanStatus.TIMEOUT and "time limit" in slow.message


@pytest.mark.parametrize(
    "options, pattern",
    [
        ({"max_depth": "x"}, "max_depth"),
        ({"max_depth": -1}, "max_depth"),
        ({"max_depth": [1]}, "max_depth: expected a whole number"),
        ({"work_limit": 0}, "work_limit"),
        ({"work_limit": -3}, "work_limit"),
        ({"work_limit": 2.5}, "work_limit"),
        ({"shortcut": "no"}, "shortcut"),
        ({"replan": None}, "replan"),
        ({"time_limit": "abc"}, "time_limit"),
    ],
)
def test_bad_option_values_name_the_option(options, pattern):
    env = igpath.Environment([BOX])
    with pytest.raises(InvalidInputError, match=f"^(method 'igp': )?{pattern}"):
        env.plan((0, 0), (10, 0), **options)


@pytest.mark.parametrize("work_limit", ["x", 0, True])
def test_bad_traditional_option(work_limit):
    env = igpath.Environment([BOX])
    with pytest.raises(InvalidInputError, match="work_limit"):
        env.plan((0, 0), (10, 0), "traditional", work_limit=work_limit)


def test_numpy_integers_and_bools_are_fine_as_options():
    env = igpath.Environment([BOX])
    assert env.plan((0, 0), (10, 0), max_depth=np.int64(3), shortcut=np.bool_(False)).success


@pytest.mark.parametrize("value", [True, [[True, False], [1, 0], [0, 1]]])
def test_booleans_are_not_numbers(value):
    if value is True:
        with pytest.raises(InvalidInputError, match="clearance"):
            igpath.Environment([BOX], clearance=value)
        with pytest.raises(InvalidInputError, match="start: .*not numeric"):
            igpath.Environment([BOX]).plan((True, False), (10, 0))
    else:
        with pytest.raises(InvalidInputError, match="obstacle 0: .*not numeric"):
            igpath.Environment([value])


def test_compare_gives_the_reference_the_same_time_limit():
    env = igpath.Environment([[(4, -1), (6, -1), (6, 1), (4, 1)]], clearance=0)
    res = env.plan((0, 0), (10, 0), "igp", compare=True, time_limit=1e-9)
    assert res.status is igpath.PlanStatus.TIMEOUT
    assert res.optimal_length is None  # the exact reference timed out too
    ok = env.plan((0, 0), (10, 0), "igp", compare=True)
    assert ok.ratio_to_optimal == pytest.approx(1.0)


def test_a_planner_whose_path_misses_its_end_points_is_failed(monkeypatch):
    from igpath.planning.base import Planner, PlannerOutput, PlanStatus
    from igpath.planning.registry import PLANNERS

    class Sloppy(Planner):
        name = "sloppy"

        def query(self, start, goal, deadline):
            return PlannerOutput(PlanStatus.SUCCESS, np.vstack([start + 1e-3, goal]))

    monkeypatch.setitem(PLANNERS, "sloppy", Sloppy)
    res = igpath.Environment([], clearance=0).plan((0, 0), (5, 5), "sloppy")
    assert res.status is igpath.PlanStatus.FAILED
    assert "does not begin at the start" in res.message
