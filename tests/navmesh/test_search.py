"""The Polyanya kernel: plain Python and numba give identical answers; pools grow."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import igpath
from igpath.generate import building_obstacles
from igpath.navmesh import search

SRC = str(Path(igpath.__file__).resolve().parents[1])

_SCRIPT = """
import json, sys
import igpath
from igpath.generate import building_obstacles
from igpath.navmesh.search import JIT
obstacles, w, h = building_obstacles(60, 3, shape="mixed")
env = igpath.Environment(obstacles, clearance=0.3, bounds=(0, 0, w, h))
out = {"jit": JIT, "paths": []}
for model in ("hull", "polygon"):
    for s, g in [((0.5, 0.5), (w - 0.5, h - 0.5)), ((0.5, h - 0.5), (w - 0.5, 0.5))]:
        r = env.plan(s, g, "polyanya", model=model)
        out["paths"].append([r.status.value, r.path.tolist(), r.stats.get("expanded")])
print(json.dumps(out))
"""


def _run(no_numba: bool) -> dict:
    env = {**os.environ, "PYTHONPATH": SRC}
    if no_numba:
        env["IGPATH_NO_NUMBA"] = "1"
    else:
        env.pop("IGPATH_NO_NUMBA", None)
    out = subprocess.run([sys.executable, "-c", _SCRIPT], capture_output=True, text=True,
                         env=env, timeout=600, check=True)
    return json.loads(out.stdout)


@pytest.mark.skipif(not search.JIT, reason="numba is not installed: only one kernel to test")
def test_plain_python_and_numba_give_identical_paths():
    plain, jitted = _run(True), _run(False)
    assert plain["jit"] is False and jitted["jit"] is True
    assert plain["paths"] == jitted["paths"]  # bit for bit, node counts included
    assert all(p[0] == "success" for p in plain["paths"])


def test_pools_grow_when_a_search_outgrows_them(monkeypatch):
    obstacles, w, h = building_obstacles(40, 1)
    env = igpath.Environment(obstacles, clearance=0.5, bounds=(0, 0, w, h))
    first = env.plan((0.5, 0.5), (w - 0.5, h - 0.5), "polyanya", model="polygon")
    sm = env.planner("polyanya", model="polygon")._search_mesh
    assert sm.pools is not None and len(sm.pools[0]) > 1024  # kept for the next query
    sm.pools = None  # start from scratch: the pools must grow again
    real = search._new_state
    # Just the room the start needs (the kernel asks for more before every expansion).
    monkeypatch.setattr(search, "_new_state",
                        lambda sm, nodes, roots: real(sm, nodes - 1000, roots - 1000))
    again = env.plan((0.5, 0.5), (w - 0.5, h - 0.5), "polyanya", model="polygon")
    assert again.success and np.array_equal(again.path, first.path)


def test_a_mesh_reuses_its_pools_and_answers_the_same():
    obstacles, w, h = building_obstacles(40, 2)
    env = igpath.Environment(obstacles, clearance=0.5, bounds=(0, 0, w, h))
    first = env.plan((0.5, 0.5), (w - 0.5, h - 0.5), "polyanya", model="polygon")
    sm = env.planner("polyanya", model="polygon")._search_mesh
    kept = sm.pools
    other = env.plan((0.5, h - 0.5), (w - 0.5, 0.5), "polyanya", model="polygon")
    again = env.plan((0.5, 0.5), (w - 0.5, h - 0.5), "polyanya", model="polygon")
    assert other.success
    assert sm.pools[0] is kept[0] or len(sm.pools[0]) > len(kept[0])  # kept, or outgrown
    assert np.array_equal(again.path, first.path)

    def counters(res):
        return {k: v for k, v in res.stats.items() if k != "seconds"}  # all but the clock

    assert counters(again) == counters(first)


def _chain_state(points: list[tuple[float, float]]) -> tuple:
    """A state whose roots 0, 1, ... form one chain (each root's parent the one before)."""
    roots_f = np.array([(x, y, 0.0) for x, y in points])
    roots_i = np.array([(-1, i - 1) for i in range(len(points))], dtype=np.int64)
    return (None, None, None, None, roots_f, roots_i)


def test_the_legs_of_a_path_are_checked_in_one_batch_and_remembered():
    st = _chain_state([(0, 0), (1, 0), (2, 1), (3, 1)])
    calls = []

    def legs_free(a, b):
        calls.append((a.tolist(), b.tolist()))
        return np.ones(len(a), dtype=bool)

    checked = {0: True}
    assert search._legs_free(st, 2, (5.0, 5.0), legs_free, checked)
    # One call: the goal leg first, then every leg not checked before, from the root back.
    assert calls == [([[2, 1], [1, 0], [0, 0]], [[5, 5], [2, 1], [1, 0]])]
    assert checked == {0: True, 1: True, 2: True}
    calls.clear()
    assert search._legs_free(st, 3, (6.0, 6.0), legs_free, checked)
    assert calls == [([[3, 1], [2, 1]], [[6, 6], [3, 1]])]  # the chain to root 2 is known


def test_a_blocked_leg_rejects_the_path_and_every_root_behind_it():
    st = _chain_state([(0, 0), (1, 0), (2, 1), (3, 1)])
    blocked_leg = ((1.0, 0.0), (2.0, 1.0))  # the leg into root 2

    def legs_free(a, b):
        return np.array([(tuple(p), tuple(q)) != blocked_leg for p, q in zip(a, b, strict=True)])

    checked = {0: True}
    assert not search._legs_free(st, 3, (5.0, 5.0), legs_free, checked)
    assert checked == {0: True, 1: True, 2: False, 3: False}
    # A goal leg that is blocked rejects a path whose chain is clear.
    assert not search._legs_free(st, 1, (9.0, 9.0), lambda a, b: np.arange(len(a)) > 0,
                                 checked)
