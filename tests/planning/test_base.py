"""The planner interface: capabilities, one failure route, the raw output type, the registry."""

import dataclasses
from dataclasses import dataclass

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

import igpath
from igpath import InvalidInputError, ObstacleModel, PlanStatus
from igpath.errors import PlanningError, PlanningFailure, PlanningTimeout
from igpath.options import OptionsBase, option
from igpath.planning import base
from igpath.planning.base import Capabilities, Deadline, Planner, PlannerOutput
from igpath.planning.registry import PLANNERS, available_methods, exact_method
from igpath.planning.visgraph import VisibilityGraphPlanner

BOX = shapely.box(4, -1, 6, 1)


def test_built_in_capabilities():
    caps = {m: PLANNERS[m].capabilities for m in available_methods()}
    assert [m for m, c in caps.items() if c.exact] == ["visgraph", "polyanya"]
    for exact in ("visgraph", "polyanya"):
        assert caps[exact].obstacle_models == (ObstacleModel.HULL, ObstacleModel.POLYGON)
    assert all(c.obstacle_models == (ObstacleModel.HULL,) for m, c in caps.items()
               if m not in ("visgraph", "polyanya"))
    assert not any(c.three_d or c.needs_bounds for c in caps.values())
    for m in available_methods():  # the older attribute reads the capability
        assert PLANNERS[m].obstacle_models == caps[m].obstacle_models
    assert exact_method(ObstacleModel.HULL) == exact_method(ObstacleModel.POLYGON) == "visgraph"


class _ExactCopy(VisibilityGraphPlanner):
    name = "exact-copy"
    capabilities = Capabilities(exact=True)


def _no_exact_builtins(monkeypatch):
    for cls in (VisibilityGraphPlanner, PLANNERS["polyanya"]):
        monkeypatch.setattr(cls, "capabilities",
                            Capabilities(exact=False, obstacle_models=(ObstacleModel.HULL,)))


def test_compare_finds_the_reference_by_capability_not_by_name(monkeypatch):
    monkeypatch.setitem(PLANNERS, _ExactCopy.name, _ExactCopy)
    _no_exact_builtins(monkeypatch)
    assert exact_method() == "exact-copy"
    out = igpath.compare((0, 0), (10, 0.5), [BOX], clearance=0)
    assert list(out) == ["igp", "traditional", "exact-copy"]
    assert out["igp"].optimal_length == pytest.approx(out["exact-copy"].length)
    env = igpath.Environment([BOX], clearance=0)
    res = env.plan((0, 0), (10, 0.5), "visgraph", compare=True)  # not exact any more: compared
    assert res.ratio_to_optimal == pytest.approx(1.0)
    # An exact planner is its own reference.
    own = env.plan((0, 0), (10, 0.5), "exact-copy", compare=True)
    assert own.optimal_length == own.length


def test_without_an_exact_planner_the_optimum_is_unknown(monkeypatch):
    _no_exact_builtins(monkeypatch)
    res = igpath.Environment([BOX], clearance=0).plan((0, 0), (10, 0), compare=True)
    assert res.success and res.optimal_length is None and res.ratio_to_optimal is None
    with pytest.raises(InvalidInputError, match="no exact planner"):
        igpath.compare((0, 0), (10, 0), [BOX], clearance=0)


class _NeedsBounds(Planner):
    name = "needs-bounds"
    capabilities = Capabilities(needs_bounds=True)

    def query(self, start, goal, deadline):
        return PlannerOutput(PlanStatus.SUCCESS, np.vstack([start, goal]))


def test_a_planner_that_needs_bounds_is_refused_without_them(monkeypatch):
    monkeypatch.setitem(PLANNERS, _NeedsBounds.name, _NeedsBounds)
    with pytest.raises(InvalidInputError, match="^bounds: method 'needs-bounds' needs"):
        igpath.Environment([BOX]).plan((0, 0), (0, 5), "needs-bounds")
    ok = igpath.Environment([BOX], bounds=(-1, -1, 11, 6)).plan((0, 0), (0, 5), "needs-bounds")
    assert ok.success


# -- one failure route ------------------------------------------------------------------------
def test_errors_live_in_one_module():
    assert base.PlanningFailure is igpath.errors.PlanningFailure
    assert base.PlanningTimeout is igpath.errors.PlanningTimeout
    assert issubclass(PlanningFailure, PlanningError) and issubclass(PlanningTimeout,
                                                                     PlanningError)
    assert not issubclass(PlanningError, InvalidInputError)


def test_planning_errors_carry_their_stats_from_the_constructor():
    err = PlanningTimeout("late", {"iterations": 3})
    assert err.stats == {"iterations": 3}
    more = err.with_stats({"replans": 1})
    assert type(more) is PlanningTimeout and str(more) == "late"
    assert more.stats == {"iterations": 3, "replans": 1} and err.stats == {"iterations": 3}
    assert PlanningFailure("x").stats == {}


@pytest.mark.parametrize("status", [PlanStatus.FAILED, PlanStatus.TIMEOUT])
def test_a_planner_cannot_return_a_failure(status):
    with pytest.raises(TypeError, match="raise PlanningFailure or PlanningTimeout"):
        PlannerOutput(status)
    assert PlannerOutput(PlanStatus.NO_PATH, None, "enclosed").message == "enclosed"


class _Raiser(Planner):
    name = "raiser"

    @dataclass(frozen=True)
    class Options(OptionsBase):
        timeout: bool = option(False, "flag", doc="raise a timeout instead of a failure")
        in_constructor: bool = option(False, "flag", doc="fail while preparing")

    def __init__(self, workspace, obstacle_model, options=None):
        super().__init__(workspace, obstacle_model, options)
        if self.options.in_constructor:
            raise PlanningFailure("cannot prepare here", {"estimate_mb": 1e6})

    def query(self, start, goal, deadline):
        if self.options.timeout:
            raise PlanningTimeout("time limit of 1 s reached", {"iterations": 7})
        raise PlanningFailure("gave up", {"iterations": 5})


@pytest.fixture
def raiser(monkeypatch):
    monkeypatch.setitem(PLANNERS, _Raiser.name, _Raiser)
    return _Raiser.name


def test_raised_failures_and_timeouts_become_statuses_with_their_stats(raiser):
    env = igpath.Environment([BOX])
    fail = env.plan((0, 0), (10, 0), raiser)
    assert fail.status is PlanStatus.FAILED and fail.message == "gave up"
    assert fail.stats["iterations"] == 5 and fail.stats["seconds"] >= 0
    late = env.plan((0, 0), (10, 0), raiser, timeout=True)
    assert late.status is PlanStatus.TIMEOUT and late.stats["iterations"] == 7


def test_a_planner_that_cannot_be_prepared_is_failed_not_an_input_error(raiser):
    env = igpath.Environment([BOX])
    res = env.plan((0, 0), (10, 0), raiser, in_constructor=True)
    assert res.status is PlanStatus.FAILED and res.message == "cannot prepare here"
    assert res.stats["estimate_mb"] == 1e6
    with pytest.raises(PlanningFailure):
        env.planner(raiser, in_constructor=True)
    # The same for a real planner: visgraph over its memory limit.
    tiny = env.plan((0, 0), (10, 0), "visgraph", memory_limit_mb=1e-9)
    assert tiny.status is PlanStatus.FAILED and "memory_limit_mb" in tiny.message


@pytest.mark.parametrize("method", ["igp", "traditional"])
def test_a_timeout_inside_a_built_in_planner_keeps_its_counters(method):
    env = igpath.Environment([BOX], clearance=0)
    planner = env.planner(method)
    deadline = Deadline(-1.0)  # already over
    with pytest.raises(PlanningTimeout) as info:
        planner.query(np.array([-5.0, 0.0]), np.array([5.0, 0.0]), deadline)
    assert info.value.stats["iterations"] == 0


def test_option_names_and_parse_options():
    cls = PLANNERS["igp"]
    assert cls.option_names() == ["replan", "shortcut", "max_depth", "work_limit"]
    opts = cls.parse_options({"max_depth": np.int64(4)})
    assert opts == cls.Options(max_depth=4) and hash(opts) == hash(cls.Options(max_depth=4))
    with pytest.raises(InvalidInputError, match="^method 'igp': unknown option 'depth'"):
        cls.parse_options({"depth": 3})


def test_the_recipe_in_the_docstring_builds_a_working_planner(monkeypatch):
    import textwrap

    text = base.__doc__.split("::\n", 1)[1].split("\nThe front converts", 1)[0]
    monkeypatch.setattr("igpath.planning.registry.PLANNERS", dict(PLANNERS))
    namespace: dict = {}
    exec(compile(textwrap.dedent(text), "recipe", "exec"), namespace)  # noqa: S102
    cls = namespace["StraightPlanner"]
    env = igpath.Environment([BOX], clearance=0)
    free = env.plan((0, 5), (10, 5), "straight", checks=np.int64(2))
    assert free.success and free.stats["checks"] == 2 and free.length == pytest.approx(10)
    blocked = env.plan((0, 0), (10, 0), "straight")
    assert blocked.status is PlanStatus.FAILED and blocked.stats["checks"] == 1
    with pytest.raises(InvalidInputError, match="^checks: expected a whole number >= 1"):
        env.plan((0, 0), (10, 0), "straight", checks=True)
    assert cls.option_names() == ["checks"]


@given(status=st.sampled_from(list(PlanStatus)),
       length=st.floats(allow_nan=True, allow_infinity=True),
       clearance=st.floats(allow_nan=True, allow_infinity=True),
       method=st.text(max_size=8), message=st.text(max_size=8),
       stats=st.dictionaries(st.text(max_size=4), st.integers(), max_size=3))
@settings(max_examples=50)
def test_plan_result_builds_what_the_constructor_builds(status, length, clearance, method,
                                                         message, stats):
    path = np.arange(6.0).reshape(3, 2)
    fast = base.plan_result(status, path, length, clearance, method, message, stats)
    slow = base.PlanResult(status, path, length, clearance, method, message, stats)
    assert type(fast) is base.PlanResult
    assert list(vars(fast)) == [f.name for f in dataclasses.fields(base.PlanResult)]
    for f in dataclasses.fields(base.PlanResult):
        a, b = getattr(fast, f.name), getattr(slow, f.name)
        assert a is b or a == b or (a != a and b != b), f.name  # NaN: the same NaN given
    with pytest.raises(dataclasses.FrozenInstanceError):
        fast.length = 1.0  # type: ignore[misc]
    assert dataclasses.replace(fast, method="x").method == "x"


@given(st.lists(st.tuples(st.floats(-1e6, 1e6), st.floats(-1e6, 1e6)), min_size=2,
                max_size=40),
       st.tuples(st.floats(-1e7, 1e7), st.floats(-1e7, 1e7)))
@settings(max_examples=60)
def test_world_path_is_the_same_with_and_without_kernels(points, origin):
    from igpath import kernels

    local = np.array(points, dtype=np.float64)
    origin = np.array(origin)
    first, last = local[0] + origin + 0.25, local[-1] + origin - 0.5
    got, length = base.world_path(local, origin, first, last)
    with kernels.use(False):
        want, want_length = base.world_path(local, origin, first, last)
    np.testing.assert_array_equal(got, want)
    assert length == want_length == base.path_length(local)
    assert got.dtype == np.float64 and got.flags.c_contiguous


def test_success_output_builds_what_the_constructor_builds():
    path = np.arange(6.0).reshape(3, 2)
    stats = {"expanded": 3}
    fast, slow = base.success_output(path, stats), PlannerOutput(PlanStatus.SUCCESS, path, "",
                                                                  stats)
    assert type(fast) is PlannerOutput
    assert list(vars(fast)) == [f.name for f in dataclasses.fields(PlannerOutput)]
    for f in dataclasses.fields(PlannerOutput):
        assert getattr(fast, f.name) is getattr(slow, f.name) or (
            getattr(fast, f.name) == getattr(slow, f.name)), f.name


def test_check_model_names_the_models_a_planner_supports():
    from igpath.planning.registry import planner_class

    planner_class("visgraph").check_model(ObstacleModel.POLYGON)  # supported: no error
    with pytest.raises(InvalidInputError,
                       match=r"model: method 'igp' supports only 'hull', not 'polygon'"):
        planner_class("igp").check_model(ObstacleModel.POLYGON)
