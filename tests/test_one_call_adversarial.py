"""Review of the one-call route (igpath.one_call): adversarial cases the unit tests skip.

Each outcome of ``env.plan`` made through the one compiled call is compared, field by
field, with the outcome the front's steps give for the same query on the same environment
(plan_once patched out), in large geographic frames, on obstacle vertices and edges, from
many threads at once, and in query orders that mix methods and end points.
"""

from __future__ import annotations

import threading
from unittest import mock

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import igpath
from igpath.generate import random_convex_polygon

# One outcome, field by field; the steps' outcome; plan_once counted: as the unit tests.
from test_one_call import _by_steps, _Counted, _outcome  # noqa: E402


def _map(seed, offset, count=8, spread=30.0):
    rng = np.random.default_rng(seed)
    polys = [random_convex_polygon(rng, rng.uniform(0, spread, 2), rng.uniform(1, 4), 6)
             + np.asarray(offset) for _ in range(count)]
    return rng, polys


def _special_points(rng, polys, k):
    """Vertices, edge points, points just off a vertex and random points."""
    verts = np.concatenate([np.asarray(p, float) for p in polys])
    out = []
    for _ in range(k):
        r = rng.random()
        if r < 0.3:
            p = verts[rng.integers(len(verts))].copy()
        elif r < 0.55:
            i = rng.integers(len(verts) - 1)
            p = verts[i] + rng.random() * (verts[i + 1] - verts[i])
        elif r < 0.7:
            p = verts[rng.integers(len(verts))] + rng.choice([-1, 1], 2) * 1e-9
        else:
            lo, hi = verts.min(0) - 3, verts.max(0) + 3
            p = rng.uniform(lo, hi)
        out.append(p)
    return out


@settings(max_examples=12, deadline=None)
@given(st.integers(0, 10_000), st.sampled_from([(0.0, 0.0), (5.3e5, 4.1e6), (-2.0e7, 9.0e6)]),
       st.sampled_from([0.0, 0.4]), st.booleans(), st.sampled_from(["visgraph", "igp"]))
def test_one_call_in_large_frames_is_the_steps(seed, offset, clearance, bounded, method):
    # Coordinates of a projected frame (UTM-like, and far beyond): the local origin's shift
    # happens on both routes; every field must still be equal to the bit.
    rng, polys = _map(seed, offset)
    ox, oy = offset
    env = igpath.Environment(polys, clearance=clearance,
                             bounds=(ox - 5, oy - 5, ox + 35, oy + 35) if bounded else None)
    pts = _special_points(rng, polys, 10)
    pairs = [*zip(pts[::2], pts[1::2], strict=True), (pts[0], pts[0]), (pts[1], pts[1])]
    counted = _Counted()
    with mock.patch("igpath.environment.plan_once", counted):
        for s, g in pairs:
            for wrap in (np.asarray, lambda p: tuple(p.tolist())):
                assert _outcome(env, wrap(s), wrap(g), method) == _by_steps(env, wrap(s),
                                                                             wrap(g), method)


def test_a_warm_environment_answers_through_the_route_in_a_large_frame():
    # (So the comparison above is not vacuous: the route does answer there.)
    _, polys = _map(4, (5.3e5, 4.1e6))
    env = igpath.Environment(polys, clearance=0.4)
    s, g = (5.3e5 - 4.0, 4.1e6 - 4.0), (5.3e5 + 36.0, 4.1e6 + 36.0)
    counted = _Counted()
    with mock.patch("igpath.environment.plan_once", counted):
        for method in ("visgraph", "igp"):
            first = _outcome(env, s, g, method)
            assert _outcome(env, s, g, method) == first == _by_steps(env, s, g, method)
    assert counted.answered == 2


@pytest.mark.parametrize("method", ["visgraph", "igp"])
def test_threads_sharing_one_environment_get_the_steps_answers(method):
    # The route keeps per-query search states in a pool (visgraph) and counters: threads
    # that share an Environment must each get their own query's answer.
    rng, polys = _map(11, (0.0, 0.0), count=14, spread=40.0)
    env = igpath.Environment(polys, clearance=0.3)
    pts = [rng.uniform(-4, 44, 2) for _ in range(24)]  # (some inside: the errors compared)
    pairs = list(zip(pts[::2], pts[1::2], strict=True))
    want = [_by_steps(env, s, g, method) for s, g in pairs]
    env.plan(pairs[0][0], pairs[0][1], method)  # the planner prepared: the route is live
    got: dict[tuple[int, int], object] = {}
    errors: list[BaseException] = []
    barrier = threading.Barrier(4)

    def work(t):
        try:
            barrier.wait()
            for rep in range(3):
                for i, (s, g) in enumerate(pairs):
                    got[(t, rep * 100 + i)] = _outcome(env, s, g, method)
        except BaseException as exc:  # (reported below, not lost in the thread)
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(t,)) for t in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert not errors
    for (_, key), out in got.items():
        assert out == want[key % 100]


def test_mixed_methods_and_repeats_in_any_order():
    # Interleaving the two methods (and polyanya's queries, which mesh the area they need),
    # repeats, coincident ends and points beyond the obstacles' box on an unbounded
    # environment: each query as the steps answer it.
    rng, polys = _map(21, (1.0e5, -3.0e5), count=10)
    env = igpath.Environment(polys, clearance=0.25)
    base = np.array([1.0e5, -3.0e5])
    far = [base + (-500.0, 400.0), base + (900.0, -700.0)]
    pts = [*_special_points(rng, polys, 8), *far]
    counted = _Counted()
    with mock.patch("igpath.environment.plan_once", counted):
        for _ in range(30):
            method = "igp" if rng.random() < 0.5 else "visgraph"
            s, g = pts[rng.integers(len(pts))], pts[rng.integers(len(pts))]
            assert _outcome(env, s, g, method) == _by_steps(env, s, g, method)
            if rng.random() < 0.3:  # another planner's query in between (a mesh beyond the box)
                _outcome(env, s, g, "polyanya")
    assert counted.answered > 0


@pytest.mark.parametrize("method", ["visgraph", "igp"])
def test_answers_share_no_memory_with_later_queries_or_the_inputs(method):
    # A path the route hands back, written to by the caller, and the caller's own end-point
    # arrays changed afterwards: no later answer changes, no earlier answer changes.
    _, polys = _map(3, (0.0, 0.0), count=10)
    env = igpath.Environment(polys, clearance=0.3)
    s, g = np.array([-4.0, -4.0]), np.array([34.0, 34.0])
    want = _by_steps(env, s, g, method)
    counted = _Counted()
    with mock.patch("igpath.environment.plan_once", counted):
        env.plan(s, g, method)
        first = env.plan(s, g, method)
        kept = first.path.copy()
        other = env.plan(np.array([34.0, -4.0]), np.array([-4.0, 34.0]), method)
        assert np.array_equal(first.path, kept)
        if first.path.flags.writeable:
            first.path[:] = 7.0
        if other.path.flags.writeable:
            other.path[:] = -7.0
        s2, g2 = s.copy(), g.copy()
        again = env.plan(s2, g2, method)
        s2[:] = 99.0
        g2[:] = 99.0
        assert again.path.tolist() == want[1]
        assert _outcome(env, s, g, method) == want
    assert counted.answered >= 3
