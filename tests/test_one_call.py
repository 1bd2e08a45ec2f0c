"""plan_once: a plain visgraph or igp query in one compiled call gives what the steps give."""

import math
from unittest import mock

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import igpath
from igpath import InvalidInputError, kernels
from igpath.generate import random_convex_polygon
from igpath.kernels import onecall, vgsearch
from igpath.one_call import OneCall
from igpath.planning.visgraph import VisibilityGraphPlanner
from test_endpoint_pair import _points  # end points on vertices, edges or anywhere


def _outcome(env, s, g, method="visgraph"):
    try:
        res = env.plan(s, g, method)
    except InvalidInputError as exc:
        return str(exc)
    stats = {k: v for k, v in res.stats.items() if k != "seconds"}
    return (res.status, res.path.tolist(), res.length, res.min_clearance, res.method,
            res.message, sorted(res.stats), stats, res.cost, res.optimal_length)


def _by_steps(env, s, g, method="visgraph"):
    with mock.patch("igpath.environment.plan_once", lambda *args: None):
        return _outcome(env, s, g, method)


class _Counted:
    """plan_once, counting the queries it answered (so a test knows it ran)."""

    def __init__(self):
        from igpath import one_call

        self.real, self.answered = one_call.plan_once, 0

    def __call__(self, *args):
        out = self.real(*args)
        self.answered += out is not None
        return out


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000), st.sampled_from([0.0, 0.5]), st.sampled_from(["inflate", "paper"]),
       st.sampled_from(["uniform", "vertex", "edge", "outside"]), st.booleans(),
       st.sampled_from(["array", "tuple", "list"]), st.sampled_from(["visgraph", "igp"]))
def test_one_call_is_the_steps(seed, clearance, safety, where, bounded, kind, method):
    # Every outcome (success, no path, the first bad end point's error) equal, field by field;
    # paths and lengths to the bit (the same kernels run, in the same order).
    rng = np.random.default_rng(seed)
    polys = [random_convex_polygon(rng, rng.uniform(0, 30, 2), rng.uniform(1, 5), 6)
             for _ in range(int(rng.integers(1, 12)))]
    env = igpath.Environment(polys, clearance=clearance, safety=safety,
                             bounds=(-5, -5, 35, 35) if bounded else None)
    wrap = {"array": np.asarray, "tuple": lambda p: tuple(p.tolist()),
            "list": lambda p: p.tolist()}[kind]
    pts = [wrap(p) for p in _points(rng, polys, where, 12)]
    pairs = [*zip(pts[::2], pts[1::2], strict=True), (pts[0], pts[0])]  # and a point to itself
    counted = _Counted()
    with mock.patch("igpath.environment.plan_once", counted):
        for s, g in pairs:
            got = _outcome(env, s, g, method)
            assert got == _by_steps(env, s, g, method)


@pytest.mark.parametrize("method, counters", [
    ("visgraph", ["expanded", "checks"]),
    ("igp", ["replans", "leg_rounds", "iterations", "waypoints_before_shortcut"])])
def test_the_usual_query_is_answered_in_one_call(method, counters):
    rng = np.random.default_rng(3)
    polys = [random_convex_polygon(rng, c, 2.0, 6) for c in ((10, 10), (20, 14), (14, 24))]
    env = igpath.Environment(polys, clearance=0.5, bounds=(0, 0, 35, 35))
    counted = _Counted()
    with mock.patch("igpath.environment.plan_once", counted):
        first = env.plan((1, 1), (33, 33), method)  # prepares the planner: the steps
        assert counted.answered == 0
        again = env.plan((1, 1), (33, 33), method)
        assert counted.answered == 1
        with pytest.raises(InvalidInputError, match="goal: .* lies inside"):  # the steps say
            env.plan((1, 1), np.array([20.0, 14.0]), method)
    assert counted.answered == 1 and first.success and again.success
    assert again.path.tolist() == first.path.tolist() and again.length == first.length
    assert list(again.stats) == [*counters, "seconds"]
    assert {k: v for k, v in again.stats.items() if k != "seconds"} == {
        k: v for k, v in first.stats.items() if k != "seconds"}


def test_none_with_the_kernels_off_options_or_another_planner():
    env = igpath.Environment([[(4, -1), (6, -1), (6, 1), (4, 1)]], clearance=0)
    counted = _Counted()
    with mock.patch("igpath.environment.plan_once", counted):
        for _ in range(2):
            env.plan((0, 0), (10, 0), "visgraph")
        assert counted.answered == 1
        with kernels.use(False):
            off = env.plan((0, 0), (10, 0), "visgraph")
        env.plan((0, 0), (10, 0), "visgraph", time_limit=5.0)
        env.plan((0, 0), (10, 0), "visgraph", model="polygon")
        env.plan((0, 0), (10, 0), "igp", shortcut=False)
        env.plan((0, 0), (10, 0), "astar")
        env.plan((0, 0), (10, 0), "astar")
        assert counted.answered == 1
    assert off.success and off.path.tolist() == [[0, 0], [4, -1], [6, -1], [10, 0]]


def test_a_subclass_the_papers_shift_or_an_empty_map_has_no_one_call():
    class Mine(VisibilityGraphPlanner):
        pass

    square = [[(4, -1), (6, -1), (6, 1), (4, 1)]]
    env = igpath.Environment(square, clearance=0)
    ws = env.workspace
    assert OneCall.of(ws, env.planner("visgraph")) is not None
    assert OneCall.of(ws, env.planner("igp")) is not None
    assert OneCall.of(ws, Mine(ws, igpath.ObstacleModel.HULL)) is None
    with mock.patch("igpath.one_call.MAX_COPIED_EDGES", 3):  # a big graph is not copied
        assert OneCall.of(ws, env.planner("visgraph")) is None
    paper = igpath.Environment(square, clearance=0.5, safety="paper")
    assert OneCall.of(paper.workspace, paper.planner("igp")) is None
    assert OneCall.of(paper.workspace, paper.planner("visgraph")) is not None
    empty = igpath.Environment([], clearance=0)
    assert OneCall.of(empty.workspace, empty.planner("visgraph")) is None
    assert empty.plan((0, 0), (1, 1), "visgraph").path.tolist() == [[0, 0], [1, 1]]


def test_a_small_heap_grows_and_the_answer_stays(monkeypatch):
    rng = np.random.default_rng(7)
    polys = [random_convex_polygon(rng, rng.uniform(0, 60, 2), 3.0, 7) for _ in range(25)]
    env = igpath.Environment(polys, clearance=0.0)
    env.plan((-3, -3), (65, 65), "visgraph")
    want = _by_steps(env, (-3, -3), (65, 65))
    monkeypatch.setattr(vgsearch, "capacity_for", lambda n: 1)
    env._one_call.clear()
    counted = _Counted()
    with mock.patch("igpath.environment.plan_once", counted):
        outs = [_outcome(env, (-3, -3), (65, 65)) for _ in range(12)]
    assert all(o == want for o in outs)
    assert counted.answered >= 1  # once the heap had grown enough


@pytest.mark.parametrize("clearance, code", [(-1.0, onecall.DONE), (0.1, onecall.DONE),
                                              (0.3, onecall.FALLBACK)])
def test_what_check_planned_would_not_accept_takes_the_steps(clearance, code):
    # A clearance the checker could not measure (-1), or below the promise: the steps decide.
    env = igpath.Environment([[(4, -1), (6, -1), (6, 1), (4, 1)]], clearance=0.5)
    env.plan((0, 0), (10, 0), "visgraph")
    runner = OneCall.of(env.workspace, env.planner("visgraph"))
    world = np.array([[0.0, 0.0], [10.0, 0.0]])
    runner.kernel = lambda *args: (code, world, 10.0, clearance, 1, 1)
    assert runner.plan(np.zeros(2), np.array([10.0, 0.0]), "visgraph") is None


def test_no_path_as_the_steps_report_it():
    # (Convex covers in the hull model leave a way round: the kernel's NO_PATH, faked here.)
    from igpath.planning.visgraph import _NO_PATH

    env = igpath.Environment([[(4, -1), (6, -1), (6, 1), (4, 1)]], clearance=0.0)
    env.plan((0, 0), (10, 0), "visgraph")
    runner = OneCall.of(env.workspace, env.planner("visgraph"))
    runner.kernel = lambda *args: (onecall.NO_PATH, np.empty((0, 2)), 0.0, 0.0, 5, 2)
    res = runner.plan(np.zeros(2), np.array([10.0, 0.0]), "visgraph")
    assert res.status is igpath.PlanStatus.NO_PATH and res.message == _NO_PATH
    assert res.path.shape == (0, 2) and res.length == math.inf and math.isnan(res.min_clearance)
    assert res.stats["expanded"] == 5 and res.stats["checks"] == 2 and res.cost == math.inf


def test_a_route_that_mostly_hands_back_is_no_longer_asked():
    # (igp on large maps: most queries leave a link to re-plan in Python.)
    env = igpath.Environment([[(4, -1), (6, -1), (6, 1), (4, 1)]], clearance=0.0)
    env.plan((0, 0), (10, 0), "igp")
    want = _by_steps(env, (0, 0), (10, 0), "igp")
    env.plan((0, 0), (10, 0), "igp")
    runner = env._one_call["igp"]
    calls = []

    def handing_back(*args):
        calls.append(1)
        return onecall.FALLBACK, np.empty((0, 2)), 0.0, 0.0, 0, 0

    runner.kernel = handing_back
    outs = [_outcome(env, (0, 0), (10, 0), "igp") for _ in range(50)]
    assert all(o == want for o in outs)
    assert len(calls) == 33 and not runner.worth_it  # the grace, then never again


def test_importing_the_front_keeps_the_registry_order():
    # one_call imports the planners only when it builds a route: importing them registers
    # them, and the registry's order (the order error messages list) is planning/builtin's.
    import re
    import subprocess
    import sys
    from pathlib import Path

    import igpath.planning.builtin as builtin

    modules = re.findall(r"^from \. import (\w+)", Path(builtin.__file__).read_text(), re.M)
    code = "import igpath; print(' '.join(igpath.available_methods()))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == modules
    with pytest.raises(InvalidInputError, match="method: \\['visgraph'\\] is not valid"):
        igpath.Environment([], clearance=0).plan((0, 0), (1, 1), ["visgraph"])
