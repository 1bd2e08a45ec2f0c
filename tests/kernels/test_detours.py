"""Algorithm 2's compiled chains give NumPy's detours bit for bit (points and lengths)."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from igpath import kernels
from igpath.geometry.hull import convex_hull
from igpath.kernels.detours import numpy_sum
from igpath.obstacles import inflate_all
from igpath.planning.single_obstacle import side_detours


def _same(got, want):
    assert (got is None) == (want is None)
    if want is not None:
        assert got.side == want.side and got.length == want.length
        np.testing.assert_array_equal(got.points, want.points)


@given(st.integers(0, 100_000), st.sampled_from([(0.0, 0.0), (5.0e5, 4.0e6)]),
       st.sampled_from(["random", "grid", "grown"]), st.sampled_from(["free", "vertex"]))
def test_side_detours_identical_to_numpy(seed, offset, kind, ends):
    rng = np.random.default_rng(seed)
    if kind == "grid":
        poly = convex_hull(rng.integers(0, 5, (8, 2)).astype(float)
                           if seed % 7 else np.array([[0, 0], [4, 0], [4, 4], [0, 4.]]))
    else:
        poly = convex_hull(rng.uniform(0, 10, (9, 2)))
        if kind == "grown":  # many vertices: lengths summed over more than 8 legs
            poly = inflate_all([poly], 0.7, 8)[0]
    poly = poly + np.array(offset)
    if ends == "vertex":
        s, t = poly[rng.integers(len(poly))], poly[rng.integers(len(poly))]
        s = s + (s - poly.mean(axis=0)) * rng.choice([0.0, 0.5])
    else:
        s, t = offset + rng.uniform(-8, 18, 2), offset + rng.uniform(-8, 18, 2)
    with kernels.use(False):
        want = side_detours(s, t, poly)
    got = side_detours(s, t, poly)
    _same(got[0], want[0])
    _same(got[1], want[1])


@given(st.lists(st.floats(0, 1e6), max_size=700))
def test_numpy_sum_order(values):
    a = np.array(values, dtype=np.float64)
    assert numpy_sum(a) == a.sum()


def test_numpy_sum_long_arrays():
    rng = np.random.default_rng(5)
    for n in (129, 136, 255, 1000, 4097):
        a = rng.uniform(0, 1, n) * 10.0 ** rng.uniform(-6, 6, n)
        assert numpy_sum(a) == a.sum()


def _loop_cases(seed, count, area):
    import igpath
    from igpath.generate import random_obstacles

    env = igpath.Environment(random_obstacles(area, count, seed), clearance=0.0)
    obstacles = env.planning_obstacles()
    rng = np.random.default_rng(seed)
    verts = np.concatenate(obstacles.vertices)
    pool = np.vstack([rng.uniform(-2, area + 2, (12, 2)), verts[rng.integers(0, len(verts), 6)]])
    pool = [p for p in pool if not len(obstacles.containing(p))]
    return obstacles, [(pool[i], pool[j]) for i, j in rng.integers(0, len(pool), (10, 2))]


def _python_loop(s, t, obstacles, limit):
    from igpath.errors import PlanningFailure
    from igpath.planning.base import Deadline
    from igpath.planning.detour_loop import WorkBudget, detours_between
    from igpath.planning.single_obstacle import shorter_side

    budget = WorkBudget(limit)
    try:
        with kernels.use(False):
            return detours_between(s, t, obstacles, shorter_side, Deadline(None), budget), budget
    except PlanningFailure as exc:
        return str(exc), budget


@given(st.integers(0, 10_000), st.sampled_from([(15, 30.0), (80, 60.0)]),
       st.sampled_from([3, 1000]))
def test_compiled_detour_loop_is_the_python_loop(seed, size, limit):
    from igpath.errors import PlanningFailure
    from igpath.planning.base import Deadline
    from igpath.planning.detour_loop import WorkBudget, _compiled_detours, detours_between
    from igpath.planning.single_obstacle import shorter_side

    obstacles, cases = _loop_cases(seed, *size)
    decided = tried = 0
    for s, t in cases:
        want, want_budget = _python_loop(s, t, obstacles, limit)
        for seconds in (None, 1e6):  # with a time limit: checked around the compiled call
            budget = WorkBudget(limit)
            try:
                got = detours_between(s, t, obstacles, shorter_side, Deadline(seconds), budget)
            except PlanningFailure as exc:
                got = str(exc)
            if isinstance(want, str):
                assert got == want  # handed back to the Python loop, which raises the same
                continue
            assert budget.used == want_budget.used
            assert len(got) == len(want)
            for a, b in zip(got, want, strict=True):
                np.testing.assert_array_equal(a, b)
        if isinstance(want, str):
            continue
        tried += 1
        decided += _compiled_detours(s, t, obstacles.kernel_pack(), WorkBudget(limit)) is not None
    assert decided >= tried // 2  # mostly decided in the kernel itself, not handed back


@given(st.lists(st.tuples(st.floats(-1e6, 1e6), st.floats(-1e6, 1e6)), min_size=2,
                max_size=300))
def test_polyline_length_is_numpys(points):
    from igpath.kernels.detours import polyline_length

    path = np.array(points, dtype=np.float64)
    legs = np.diff(path, axis=0)
    assert polyline_length(path) == np.hypot(legs[:, 0], legs[:, 1]).sum()


def test_expired_deadline_stops_the_compiled_loop():
    import pytest

    from igpath.planning.base import Deadline, PlanningTimeout
    from igpath.planning.detour_loop import WorkBudget, detours_between
    from igpath.planning.single_obstacle import shorter_side

    obstacles, cases = _loop_cases(3, 15, 30.0)
    s, t = cases[0]
    with pytest.raises(PlanningTimeout):
        detours_between(s, t, obstacles, shorter_side, Deadline(1e-12), WorkBudget(100))


@given(st.integers(0, 10_000), st.sampled_from([(15, 30.0), (80, 60.0)]))
def test_the_loops_link_states_are_the_batched_link_test(seed, size):
    from igpath.planning.base import Deadline
    from igpath.planning.detour_loop import WorkBudget, detours_and_links
    from igpath.planning.single_obstacle import shorter_side

    obstacles, cases = _loop_cases(seed, *size)
    for s, t in cases:
        detours, links = detours_and_links(s, t, obstacles, shorter_side, Deadline(None),
                                           WorkBudget(1000))
        if not detours:
            assert links is None
            continue
        if links is None:  # handed to the Python loop, which leaves the links to the caller
            continue
        ends = np.array([s] + [seg[-1] for seg in detours])
        firsts = np.array([seg[0] for seg in detours] + [t])
        with kernels.use(False):
            want = obstacles.blocked_segments(ends, firsts)
        assert links == want.tolist()


def _igp_answer(planner, s, t, limit):
    from igpath.errors import PlanningFailure
    from igpath.planning.base import Deadline

    try:
        out = planner.query(s, t, Deadline(limit))
    except PlanningFailure as exc:
        return str(exc), exc.stats
    return out.path, out.stats


@given(st.integers(0, 10_000), st.sampled_from([(15, 30.0), (80, 60.0)]),
       st.sampled_from([(True, True), (True, False), (False, True), (False, False)]),
       st.sampled_from([None, 1e6]))
def test_the_compiled_igp_query_is_the_step_by_step_one(seed, size, flags, limit):
    # igp_query (one call: loop, join, shortcut) answers as the Python steps with GEOS do:
    # the same path bit for bit, the same stats, or the same failure.
    import igpath
    from igpath.kernels.detours import IGP_PATH, igp_query

    obstacles, cases = _loop_cases(seed, *size)
    env = igpath.Environment([np.asarray(v) for v in obstacles.vertices], clearance=0.0)
    replan, shortcut = flags
    planner = env.planner("igp", replan=replan, shortcut=shortcut)
    pack = env.workspace.grown_covers().kernel_pack()
    whole = 0
    for s, t in cases:
        s, t = env.to_local(s), env.to_local(t)
        with kernels.use(False):
            want = _igp_answer(planner, s, t, limit)
        got = _igp_answer(planner, s, t, limit)
        assert type(got[0]) is type(want[0]) and got[1] == want[1]
        if isinstance(want[0], str):
            assert got[0] == want[0]
        else:
            np.testing.assert_array_equal(got[0], want[0])
        whole += igp_query(*s, *t, 1000, replan, shortcut, *pack)[0] == IGP_PATH
    assert whole > 0  # the kernel answers some queries whole
