"""resolve_endpoints: a query's two end points, checked in one call, as one by one."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import igpath
from igpath import InvalidInputError, ObstacleModel
from igpath.generate import random_convex_polygon
from test_endpoints import _endpoint_or_error  # one end point's outcome, as the pair's


def _points(rng, polys, where, k):
    # k points: a vertex or a point on an edge half the time (where says), else uniform.
    verts = np.concatenate([np.asarray(p) for p in polys])
    out = []
    for _ in range(k):
        if where == "vertex" and rng.random() < 0.5:
            p = verts[rng.integers(len(verts))].copy()
        elif where == "edge" and rng.random() < 0.5:
            i = rng.integers(len(verts) - 1)
            p = verts[i] + rng.random() * (verts[i + 1] - verts[i])
        elif where == "outside":
            p = rng.uniform(-40, 70, 2)
        else:
            p = rng.uniform(-6, 36, 2)
        out.append(p)
    return out


def _pair_or_error(ws, start, goal, model):
    from igpath.endpoint_pair import resolve_endpoints

    try:
        ends = resolve_endpoints(ws, start, goal, model)
    except InvalidInputError as exc:
        return str(exc)
    return [(e.role, e.point.tolist(), e.way.tolist(), e.cover, e.nearest,
             None if math.isnan(e.distance) else e.distance) for e in ends]


@given(st.integers(0, 10_000), st.sampled_from([0.0, 0.5]),
       st.sampled_from(["uniform", "vertex", "edge", "outside"]),
       st.sampled_from([ObstacleModel.HULL, ObstacleModel.POLYGON]),
       st.sampled_from(["array", "tuple", "list"]))
def test_the_pair_checked_in_one_call_is_the_two_looked_up(seed, clearance, where, model,
                                                          kind):
    # resolve_endpoints' compiled pair check gives what resolve_endpoint gives for the start,
    # then the goal, with the kernels off: the same end points, or the first error.
    from igpath import kernels

    rng = np.random.default_rng(seed)
    polys = [random_convex_polygon(rng, rng.uniform(0, 30, 2), 3.0, 6) for _ in range(6)]
    bounds = None if where == "outside" and rng.random() < 0.5 else (-5, -5, 35, 35)
    env = igpath.Environment(polys, clearance=clearance, bounds=bounds)
    ws = env.workspace
    wrap = {"array": np.asarray, "tuple": lambda p: tuple(p.tolist()),
            "list": lambda p: p.tolist()}[kind]
    for _ in range(6):
        pair = [wrap(p) for p in _points(rng, polys, where, 2)]
        with kernels.use(False):
            want = _pair_or_error(ws, *pair, model)
            singles = [_endpoint_or_error(ws, pair[0], "start", model)]
            if not isinstance(singles[0], str):
                singles.append(_endpoint_or_error(ws, pair[1], "goal", model))
        assert _pair_or_error(ws, *pair, model) == want
        first_error = next((s for s in singles if isinstance(s, str)), None)
        assert want == (first_error if first_error is not None else singles)


def test_the_pair_check_takes_bad_input_through_the_full_checks():
    env = igpath.Environment([[(2, -1), (4, -1), (4, 1), (2, 1)]], clearance=0.0,
                             bounds=(-10, -10, 10, 10))
    for start, goal, text in [((0, 0), (3, 0), "goal: [3.0, 0.0] lies inside obstacle 0"),
                              ((20, 0), (3, 0), "start: [20.0, 0.0] lies outside the bounds"),
                              ((0, float("nan")), (1, 1), "start: coordinates must be finite"),
                              ((0, 0), (True, 1), "goal: coordinates are not numeric")]:
        with pytest.raises(InvalidInputError, match=text.replace("[", r"\[").replace(
                "]", r"\]")):
            env.plan(start, goal)
