"""The compiled grid A* against the Python one (its reference and fallback)."""

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import igpath
from igpath import kernels
from igpath.bench.soak import _free_pairs, make_scenario
from igpath.generate import random_obstacles
from igpath.kernels import gridsearch
from igpath.planning import astar
from igpath.planning.base import Deadline, PlanningTimeout


def _answers(planner, start, goal):
    """The planner's output with the kernel, then with the Python search."""
    assert kernels.enabled()
    compiled = planner.query(start, goal, Deadline(None))
    with kernels.use(False):
        python = planner.query(start, goal, Deadline(None))
    return compiled, python


def _same(a, b):
    assert a.status is b.status, (a.message, b.message)
    assert a.message == b.message
    assert a.stats == b.stats
    if a.path is None:
        assert b.path is None
    else:
        assert np.array_equal(a.path, b.path)


def _free_points(env, rng, k, lo, hi):
    out = []
    for p in rng.uniform(lo, hi, (4 * k, 2)):
        try:
            out.append(env.to_local(env.check_endpoint(p, "point")))
        except igpath.InvalidInputError:
            continue
    return out[:k]


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), res=st.sampled_from([1.0, 0.5, 0.3, 0.25]),
       clearance=st.sampled_from([0.0, 0.5]), count=st.sampled_from([5, 20, 40]))
# A cell reached again at a lower cost whose f rounds to the same value: Python pops the
# older (dearer) entry first, by the −g tie-break, and expands the cell with its cost (a
# decrease-key heap that kept only the newer entry got another path here).
@example(seed=139, res=0.25, clearance=0.0, count=20)
def test_compiled_search_is_the_python_search_on_random_grids(seed, res, clearance, count):
    env = igpath.Environment(random_obstacles(30.0, count, seed), clearance=clearance,
                             bounds=[-2, -2, 32, 32])
    planner = env.planner("astar", resolution=res)
    rng = np.random.default_rng(seed)
    points = _free_points(env, rng, 10, -2, 32)
    # Cell corners and edges too: up to four source or target cells.
    points += [env.to_local(np.array([float(rng.integers(0, 30)), float(rng.integers(0, 30))]))
               for _ in range(4)]
    for i in range(len(points) - 1):
        try:
            compiled, python = _answers(planner, points[i], points[i + 1])
        except igpath.errors.PlanningFailure as exc:  # a blocked cell: the same either way
            with kernels.use(False), pytest.raises(igpath.errors.PlanningFailure) as again:
                planner.query(points[i], points[i + 1], Deadline(None))
            assert str(again.value) == str(exc)
            continue
        _same(compiled, python)


@pytest.mark.parametrize("index", [0, 3, 7])
def test_compiled_search_is_the_python_search_on_the_soaks_scenarios(index):
    sc = make_scenario(index, 0)
    env = igpath.Environment(sc["obstacles"], clearance=sc["clearance"], bounds=sc["bounds"])
    rng = np.random.default_rng([0, index, 1])
    for s, g in _free_pairs(env, sc["bounds"], 6, rng):
        on = env.plan(s, g, "astar", resolution=0.25 * sc["scale"])
        with kernels.use(False):
            off = env.plan(s, g, "astar", resolution=0.25 * sc["scale"])
        assert on.status is off.status, (on.message, off.message)
        assert on.message == off.message
        assert {k: v for k, v in on.stats.items() if k != "seconds"} == \
            {k: v for k, v in off.stats.items() if k != "seconds"}
        if on.success:
            assert np.array_equal(on.path, off.path)
            assert on.length == pytest.approx(off.length, rel=1e-12, abs=0)


def test_no_path_is_the_same_with_and_without_the_kernel():
    # A room of four walls with 0.4-wide gaps: closed on the unit grid.
    walls = [[(2, 2), (8, 2), (8, 2.8), (2, 2.8)], [(2, 8.6), (8, 8.6), (8, 9.4), (2, 9.4)],
             [(1.2, 3.2), (1.6, 3.2), (1.6, 8.2), (1.2, 8.2)],
             [(8.4, 3.2), (8.8, 3.2), (8.8, 8.2), (8.4, 8.2)]]
    env = igpath.Environment(walls, clearance=0.0, bounds=[0, 0, 10, 11])
    planner = env.planner("astar")
    compiled, python = _answers(planner, env.to_local(np.array([0.5, 0.5])),
                                env.to_local(np.array([5.5, 5.5])))
    assert compiled.status is igpath.PlanStatus.NO_PATH
    _same(compiled, python)


def test_a_queue_that_must_grow_gives_the_same_search():
    env = igpath.Environment(random_obstacles(40.0, 30, 5), clearance=0.0,
                             bounds=[-1, -1, 41, 41])
    planner = env.planner("astar", resolution=0.25)
    start, goal = _free_points(env, np.random.default_rng(2), 2, 0, 40)
    _ = planner.query(start, goal, Deadline(None))  # builds the kernel's state
    planner._kstate = gridsearch.GridState(len(planner._padded), capacity=16)
    compiled, python = _answers(planner, start, goal)
    assert len(planner._kstate.stack) > 18 and len(planner._kstate.pool) > 18  # it did grow
    _same(compiled, python)
    assert compiled.stats["expanded"] > 100


@pytest.mark.parametrize("window", [1e-3, 1e6])
def test_any_bucket_width_gives_the_same_search(monkeypatch, window):
    # 1e-3 cells: entries fall beyond the buckets' window and the Python search answers;
    # 1e6 cells: every entry shares one bucket and most go through the side heap.
    env = igpath.Environment(random_obstacles(30.0, 25, 9), clearance=0.25,
                             bounds=[-1, -1, 31, 31])
    planner = env.planner("astar", resolution=0.5)
    points = _free_points(env, np.random.default_rng(4), 6, 0, 30)
    legs = list(zip(points[:-1], points[1:], strict=True))
    before = [planner.query(a, b, Deadline(None)) for a, b in legs]
    monkeypatch.setattr(gridsearch, "WINDOW", window)
    wide = []
    real_search = astar._search
    monkeypatch.setattr(astar, "_search", lambda *a: wide.append(1) or real_search(*a))
    for (a, b), was in zip(legs, before, strict=True):
        compiled, python = _answers(planner, a, b)
        _same(compiled, python)
        _same(compiled, was)
    assert (len(wide) > len(before)) is (window < 1)  # the fallback ran only when narrow


def test_the_deadline_stops_the_compiled_search_and_leaves_no_state():
    wall = [(10, 3), (11, 3), (11, 197), (10, 197)]
    env = igpath.Environment([wall], clearance=0.0, bounds=[0, 0, 200, 200])
    planner = env.planner("astar")
    start, goal = env.to_local(np.array([5.5, 100.5])), env.to_local(np.array([15.5, 100.5]))
    planner.query(start, goal, Deadline(None))  # the kernel's state exists from here on

    class SecondCheck(Deadline):
        """Time is up at the second check: inside the search, at its first pause."""

        __slots__ = ("calls",)

        def __init__(self):
            super().__init__(1.0)
            self.calls = 0

        def check(self):
            self.calls += 1
            if self.calls > 1:
                raise PlanningTimeout("time limit reached")

    deadline = SecondCheck()
    with pytest.raises(PlanningTimeout):
        planner.query(start, goal, deadline)
    assert deadline.calls == 2
    state = planner._kstate
    assert not state.closed.any() and np.isinf(state.g).all() and (state.parent == -1).all()
    assert not state.counters.any() and (state.head == -1).all() and not state.count.any()
    res = env.plan((5.5, 100.5), (15.5, 100.5), "astar", time_limit=1e-6)
    assert res.status is igpath.PlanStatus.TIMEOUT
    compiled, python = _answers(planner, start, goal)
    _same(compiled, python)
    assert compiled.stats["expanded"] > 1024  # long enough to have paused for the deadline


def test_a_grid_larger_than_the_kernels_limit_uses_the_python_search(monkeypatch):
    env = igpath.Environment(random_obstacles(20.0, 8, 1), clearance=0.0,
                             bounds=[-1, -1, 21, 21])
    planner = env.planner("astar")
    start, goal = _free_points(env, np.random.default_rng(0), 2, 0, 20)
    on = planner.query(start, goal, Deadline(None))
    monkeypatch.setattr(astar, "KERNEL_CELLS", 10)
    planner._kstate = None
    off = planner.query(start, goal, Deadline(None))
    assert planner._kstate is None  # the kernel was not used
    _same(on, off)
