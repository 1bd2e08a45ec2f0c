"""The compiled visibility-graph search against the Python one (its reference)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import igpath
from igpath import kernels
from igpath.generate import random_obstacles
from igpath.kernels import vgsearch
from igpath.planning.base import Deadline, PlanningTimeout


def _env(seed, count, area, clearance):
    return igpath.Environment(random_obstacles(area, count, seed), clearance=clearance)


def _queries(env, rng, k):
    """Random free points, and obstacle vertices (links along edges, through corners)."""
    planner = env.planner("visgraph")
    pts = list(rng.uniform(-2, env.bounds[2] + 2 if env.bounds else 50, (3 * k, 2)))
    pts += [env.to_world(planner.nodes[i]) for i in rng.integers(0, len(planner.nodes), k)]
    free = []
    for p in pts:
        try:
            free.append(env.check_endpoint(p, "point"))
        except igpath.InvalidInputError:
            continue
    return [(free[i], free[j]) for i, j in rng.integers(0, len(free), (k, 2))]


def _same(a, b):
    assert a.status is b.status, (a.message, b.message)
    if a.path is None:
        assert b.path is None
    else:
        assert np.array_equal(a.path, b.path)


@settings(max_examples=12, deadline=None)
@given(st.integers(0, 10_000), st.sampled_from([(12, 30.0), (60, 50.0)]),
       st.sampled_from([0.0, 0.5]))
def test_compiled_search_is_the_python_search(seed, size, clearance):
    count, area = size
    env = _env(seed, count, area, clearance)
    planner = env.planner("visgraph")
    rng = np.random.default_rng(seed)
    for s, g in _queries(env, rng, 8):
        ls, lg = env.to_local(s), env.to_local(g)
        if np.array_equal(ls, lg):
            continue
        compiled = planner._compiled_query(ls, lg, Deadline(None), planner.obstacles.kernel_pack())
        python = planner._python_query(ls, lg, Deadline(None))
        if compiled is None:  # too close to call for the certified kernel: Python answers
            continue
        _same(compiled, python)
        on = env.plan(s, g, "visgraph")
        with kernels.use(False):
            off = env.plan(s, g, "visgraph")
        assert on.status is off.status and np.array_equal(on.path, off.path)
        assert on.length == off.length or math.isclose(on.length, off.length, rel_tol=1e-12)


def test_heap_growth_and_deadline_pauses_give_the_same_path(monkeypatch):
    env = _env(4, 120, 90.0, 0.5)
    planner = env.planner("visgraph")
    rng = np.random.default_rng(4)
    cases = [(env.to_local(s), env.to_local(g)) for s, g in _queries(env, rng, 6)]
    want = [planner._python_query(s, g, Deadline(None)) for s, g in cases]
    monkeypatch.setattr(vgsearch, "capacity_for", lambda n: 1)  # grows many times
    pack = planner.obstacles.kernel_pack()
    for (s, g), w in zip(cases, want, strict=True):
        _same(planner._compiled_query(s, g, Deadline(None), pack), w)
        # A time limit: paused before the first expansion and every 256 after it.
        _same(planner._compiled_query(s, g, Deadline(1e6), pack), w)


def test_expired_deadline_is_a_timeout():
    env = _env(5, 200, 120.0, 0.5)
    planner = env.planner("visgraph")
    with pytest.raises(PlanningTimeout):
        planner.query(env.to_local(np.array([1.0, 1.0])), env.to_local(np.array([119.0, 119.0])),
                      Deadline(1e-9))


def test_an_undecided_link_falls_back_to_the_python_search(monkeypatch):
    env = _env(6, 20, 30.0, 0.0)
    planner = env.planner("visgraph")
    s, g = env.to_local(np.array([0.0, 0.0])), env.to_local(np.array([30.0, 30.0]))
    want = planner._python_query(s, g, Deadline(None))
    calls = []

    def undecided(*args):
        calls.append(1)
        return vgsearch.UNDECIDED, np.empty((0, 2))

    monkeypatch.setattr(vgsearch, "search_path", undecided)
    assert planner._compiled_query(s, g, Deadline(None), planner.obstacles.kernel_pack()) is None
    _same(planner.query(s, g, Deadline(None)), want)
    assert calls


def test_a_pocket_left_through_narrow_gaps():
    # Walls around the start with gaps of 0.2 at the corners: the path squeezes through one.
    walls = [[(0, 0), (10, 0), (10, 1), (0, 1)], [(0, 9), (10, 9), (10, 10), (0, 10)],
             [(-1.5, 1.2), (-0.5, 1.2), (-0.5, 8.8), (-1.5, 8.8)],
             [(10.5, 1.2), (11.5, 1.2), (11.5, 8.8), (10.5, 8.8)]]
    env = igpath.Environment(walls, clearance=0.0)
    res = env.plan((5, 5), (30, 30), "visgraph")
    with kernels.use(False):
        ref = env.plan((5, 5), (30, 30), "visgraph")
    assert res.success and len(res.path) > 2
    assert res.status is ref.status and np.array_equal(res.path, ref.path)


@given(st.integers(0, 10_000))
def test_the_compiled_path_walk_is_the_python_one(seed):
    # A random parent forest over the nodes: every chain walked back from a node.
    rng = np.random.default_rng(seed)
    env = _env(seed % 5, 10, 30.0, 0.0)
    planner = env.planner("visgraph")
    n = len(planner.nodes)
    order = rng.permutation(n)
    parent = np.full(n, -1, dtype=np.int64)
    for k in range(1, n):  # each node's parent comes earlier in the order: no cycles
        if rng.random() < 0.8:
            parent[order[k]] = order[int(rng.integers(k))]
    start, goal = rng.uniform(-5, 35, 2), rng.uniform(-5, 35, 2)
    last = int(order[int(rng.integers(n))])
    got = vgsearch.walk_path(float(start[0]), float(start[1]), float(goal[0]), float(goal[1]),
                             planner.nodes, parent, last)
    np.testing.assert_array_equal(got, planner._path(start, goal, parent, last))


@given(st.integers(0, 10_000))
def test_search_path_is_search_then_walk_path(seed):
    # The one call the planner makes: search's code, and the path walk_path gives from its
    # parents (FOUND) or the straight leg (STRAIGHT).
    env = _env(seed % 7, 20, 30.0, 0.0)
    planner = env.planner("visgraph")
    rng = np.random.default_rng(seed)
    pack = planner.obstacles.kernel_pack()
    n = len(planner.nodes)
    graph = (*planner._graph_arrays, *pack)
    for _ in range(4):
        s, g = env.to_local(rng.uniform(0, 30, 2)), env.to_local(rng.uniform(0, 30, 2))
        one, two = (vgsearch.SearchState(n, vgsearch.capacity_for(n)) for _ in range(2))
        code, path = vgsearch.search_path(*s, *g, *graph, *one.arrays(), 1 << 62,
                                          planner._room)
        want = vgsearch.search(*s, *g, *graph, *two.arrays(), 1 << 62, planner._room)
        assert code == want
        if code == vgsearch.FOUND:
            np.testing.assert_array_equal(path, vgsearch.walk_path(
                *s, *g, planner.nodes, two.parent, int(two.counters[3])))
        elif code == vgsearch.STRAIGHT:
            np.testing.assert_array_equal(path, np.array([s, g]))
        else:
            assert len(path) == 0
