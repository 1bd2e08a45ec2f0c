"""onecall: the end-point pair, the planner and the checker's finish in one call, as three."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import igpath
from igpath.generate import random_convex_polygon
from igpath.kernels import detours, endpoints, onecall, pathcheck, vgsearch
from igpath.options import ObstacleModel

HULL = ObstacleModel.HULL


def _setup(seed, clearance, bounded):
    rng = np.random.default_rng(seed)
    polys = [random_convex_polygon(rng, rng.uniform(0, 30, 2), rng.uniform(1, 4), 6)
             for _ in range(int(rng.integers(2, 10)))]
    env = igpath.Environment(polys, clearance=clearance,
                             bounds=(-5, -5, 35, 35) if bounded else None)
    planner = env.planner("visgraph")
    ws = env.workspace
    ref, grown = ws.covers(HULL), ws.grown_covers(HULL)
    rp, gp = ref.kernel_pack(), grown.kernel_pack()
    graph, room = planner.compiled_graph()
    measure = len(ref) <= 2000 and ref.rings_are_vertices()
    constants = onecall.query_constants(ws.origin.tolist(), ws.bounds, measure, rp,
                                        None if grown is ref else gp, graph=graph, room=room)
    return rng, env, (ws, graph, room, measure, rp, gp, grown is ref), constants


def _three_calls(sx, sy, gx, gy, fixed):
    """The front's kernels one by one (what plan_query must give)."""
    ws, graph, room, measure, rp, gp, same = fixed
    box = (False, 0.0, 0.0, 0.0, 0.0) if ws.bounds is None else (True, *ws.bounds)
    args = (sx, sy, gx, gy, *ws.origin.tolist(), *box, *rp)
    local = endpoints.free_pair(*args) if same else endpoints.free_pair_grown(*args, *gp)
    if len(local) != 2:
        return ("fallback",)
    (ax, ay), (bx, by) = local.tolist()
    counts = (-1, -1)
    if ax == bx and ay == by:
        path = local
    else:
        n = len(graph[0])
        state = vgsearch.SearchState(n, vgsearch.capacity_for(n))
        code, path = vgsearch.search_path(ax, ay, bx, by, *graph, *gp, *state.arrays(),
                                          1 << 62, room)
        counts = (int(state.counters[1]), int(state.counters[2]))
        if code == vgsearch.NO_PATH:
            return ("no path", *counts)
        if code not in (vgsearch.FOUND, vgsearch.STRAIGHT):
            return ("fallback",)
    out = pathcheck.finish_path_two(path, ax, ay, bx, by, sx, sy, gx, gy,
                                    *ws.origin.tolist(), measure, *gp, *rp)
    if out[0] != pathcheck.PATH_OK:
        return ("fallback",)
    return ("done", out[5].tolist(), out[6], out[3], *counts)


def _one_call(sx, sy, gx, gy, constants, n, capacity=None):
    state = onecall.state_arrays(n, capacity or vgsearch.capacity_for(n))
    code, world, length, clearance, expanded, checks = onecall.plan_visgraph(
        sx, sy, gx, gy, *constants, *state)
    if code == onecall.NO_PATH:
        return ("no path", expanded, checks)
    if code == onecall.GROW:
        return ("grow",)
    if code != onecall.DONE:
        return ("fallback",)
    return ("done", world.tolist(), length, clearance, expanded, checks)


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 10_000), st.sampled_from([0.0, 0.5]), st.booleans())
def test_one_call_is_the_three_kernels(seed, clearance, bounded):
    rng, env, fixed, constants = _setup(seed, clearance, bounded)
    n = len(fixed[1][0])
    verts = np.concatenate(env.convex_covers)
    for _ in range(8):
        pts = [verts[rng.integers(len(verts))] if rng.random() < 0.3
               else rng.uniform(-8, 38, 2) for _ in range(2)]
        if rng.random() < 0.1:
            pts[1] = pts[0]
        (sx, sy), (gx, gy) = (p.tolist() for p in pts)
        want = _three_calls(sx, sy, gx, gy, fixed)
        assert _one_call(sx, sy, gx, gy, constants, n) == want
        # A heap too small for the search: GROW, never another answer.
        small = _one_call(sx, sy, gx, gy, constants, n, capacity=1)
        assert small == want or small == ("grow",)


def test_the_constants_are_copies_cut_at_their_offsets():
    _, _, fixed, (cf, ci, cb) = _setup(1, 0.5, True)
    ws, graph, room, measure, rp, gp, same = fixed
    assert not same and cf.dtype == np.float64 and ci.dtype == np.int64 and cb.dtype == bool
    n = len(graph[0])
    assert ci[0] == n and ci[1] == room and ci[2] == 1 and ci[3] == measure and ci[4] == 1
    assert cf[:6].tolist() == [*ws.origin.tolist(), *ws.bounds]
    assert len(cf) == 6 + 6 * n + len(graph[5]) + sum(
        len(p.xs) * 2 + p.boxes.size + len(p.grid) for p in (rp, gp))
    assert len(cb) == len(rp.certified) + len(gp.certified)
    assert np.shares_memory(cf, graph[0]) is False


def _igp_three_calls(sx, sy, gx, gy, fixed, budget, shortcut):
    ws, _, _, measure, rp, gp, same = fixed
    box = (False, 0.0, 0.0, 0.0, 0.0) if ws.bounds is None else (True, *ws.bounds)
    args = (sx, sy, gx, gy, *ws.origin.tolist(), *box, *rp)
    local = endpoints.free_pair(*args) if same else endpoints.free_pair_grown(*args, *gp)
    if len(local) != 2:
        return ("fallback",)
    (ax, ay), (bx, by) = local.tolist()
    counts = (-1, -1)
    path = local
    if ax != bx or ay != by:
        code, path, _, spent, _, before = detours.igp_query(ax, ay, bx, by, budget, True,
                                                            shortcut, *gp)
        if code != detours.IGP_PATH:
            return ("fallback",)
        counts = (int(spent), int(before))
    out = pathcheck.finish_path_two(path, ax, ay, bx, by, sx, sy, gx, gy,
                                    *ws.origin.tolist(), measure, *gp, *rp)
    if out[0] != pathcheck.PATH_OK:
        return ("fallback",)
    return ("done", out[5].tolist(), out[6], out[3], *counts)


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 10_000), st.sampled_from([0.0, 0.5]), st.booleans(), st.booleans())
def test_igp_in_one_call_is_the_three_kernels(seed, clearance, bounded, shortcut):
    rng, env, fixed, _ = _setup(seed, clearance, bounded)
    ws, _, _, measure, rp, gp, same = fixed
    budget = 64 + 16 * len(ws.grown_covers(HULL))
    constants = onecall.query_constants(ws.origin.tolist(), ws.bounds, measure, rp,
                                        None if same else gp, budget=budget, replan=True,
                                        shortcut=shortcut)
    verts = np.concatenate(env.convex_covers)
    for _ in range(8):
        pts = [verts[rng.integers(len(verts))] if rng.random() < 0.3
               else rng.uniform(-8, 38, 2) for _ in range(2)]
        if rng.random() < 0.1:
            pts[1] = pts[0]
        (sx, sy), (gx, gy) = (p.tolist() for p in pts)
        code, world, length, clearance_, spent, before = onecall.plan_igp(sx, sy, gx, gy,
                                                                         *constants)
        got = (("fallback",) if code != onecall.DONE else
               ("done", world.tolist(), length, clearance_, spent, before))
        assert got == _igp_three_calls(sx, sy, gx, gy, fixed, budget, shortcut)
