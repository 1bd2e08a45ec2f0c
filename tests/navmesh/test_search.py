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
        for landmarks in (0, 3):  # given: the default differs (none without numba)
            r = env.plan(s, g, "polyanya", model=model, landmarks=landmarks)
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
    # Grown many times over, yet the same search: a successor handed on when the pools
    # were full waits for them to grow instead of going to the heap.
    assert {k: v for k, v in again.stats.items() if k != "seconds"} == {
        k: v for k, v in first.stats.items() if k != "seconds"}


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


def test_pools_beyond_the_mesh_s_limit_are_let_go():
    obstacles, w, h = building_obstacles(40, 2)
    env = igpath.Environment(obstacles, clearance=0.5, bounds=(0, 0, w, h))
    sm = env.planner("polyanya", model="polygon")._search_mesh
    free = env.planner("polyanya", model="polygon").mesh.free_count
    assert sm.keep_nodes == max(search._KEEP_NODES, search._KEEP_PER_TRIANGLE * free)
    first = env.plan((0.5, 0.5), (w - 0.5, h - 0.5), "polyanya", model="polygon")
    assert sm.pools is not None
    sm.keep_nodes = 1000  # below what the query needed: nothing is held afterwards
    again = env.plan((0.5, 0.5), (w - 0.5, h - 0.5), "polyanya", model="polygon")
    assert sm.pools is None and np.array_equal(again.path, first.path)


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


def _pinched_mesh():
    """A ring with a hole, boxes touching at corners (pinches) and a notched polygon."""
    import shapely

    from igpath.navmesh.mesh import build_navmesh

    ring = shapely.box(2, 2, 10, 10).difference(shapely.box(4, 4, 8, 8))
    notch = shapely.Polygon([(12, 2), (18, 2), (18, 8), (16, 8), (16, 4), (14, 4), (14, 8),
                             (12, 8)])
    boxes = [shapely.box(12, 12, 14, 14), shapely.box(14, 14, 16, 16), shapely.box(14, 10, 16, 12)]
    return build_navmesh(np.array([ring, notch, *boxes], dtype=object), (0.0, 0.0, 20.0, 20.0))


def test_the_kernel_arrays_are_the_free_mesh_renumbered():
    mesh = _pinched_mesh()
    assert len(mesh.fans) >= 2
    sm = search.SearchMesh.from_mesh(mesh)
    xy, tri, adj, adj_edge, corner, wedge, pinch, fan_ptr, fan_tri_ptr, fan_tris, table = sm.mesh
    assert table.shape == (len(xy), 0)  # no landmarks until they are flooded
    t_rank, v_rank = sm.tri_rank, sm.vertex_rank
    free = np.flatnonzero(mesh.free)
    assert sorted(t_rank[free].tolist()) == list(range(len(free)))  # the free ones, each once
    assert (t_rank[~mesh.free] == -1).all() and len(tri) == len(free)
    assert sorted(v_rank.tolist()) == list(range(len(mesh.vertices)))
    assert np.array_equal(xy[v_rank], mesh.vertices)
    assert np.array_equal(corner[v_rank], mesh.corner)
    assert np.array_equal(tri[t_rank[free]], v_rank[mesh.triangles[free]])  # same corner order
    old_adj = mesh.adjacent[free]
    assert np.array_equal(adj[t_rank[free]], np.where(old_adj >= 0, t_rank[old_adj], -1))
    assert np.array_equal(adj_edge[t_rank[free]], mesh.adjacent_edge[free])
    assert np.array_equal(wedge[v_rank], np.where(mesh.wedge >= 0, v_rank[mesh.wedge], -1))
    assert sorted(np.flatnonzero(pinch >= 0).tolist()) == sorted(v_rank[list(mesh.fans)].tolist())
    for vertex, fans in mesh.fans.items():
        p = pinch[v_rank[vertex]]
        got = [fan_tris[fan_tri_ptr[f]:fan_tri_ptr[f + 1]].tolist()
               for f in range(fan_ptr[p], fan_ptr[p + 1])]
        assert got == [t_rank[fan].tolist() for fan in fans]


def test_the_curve_order_changes_no_path_and_no_counter():
    obstacles, w, h = building_obstacles(150, 4, shape="mixed")
    touching = [[(w + 2, 2), (w + 4, 2), (w + 4, 4), (w + 2, 4)],
                [(w + 4, 4), (w + 6, 4), (w + 6, 6), (w + 4, 6)]]  # a pinch at (w + 4, 4)
    env = igpath.Environment([*obstacles, *touching], clearance=0.0,
                             bounds=(0, 0, w + 8, h))
    planner = env.planner("polyanya", model="polygon")
    queries = [((0.5, 0.5), (w - 0.5, h - 0.5)), ((0.5, h - 0.5), (w + 7, 1)),
               ((w + 3, 4.2), (w + 5, 3))]  # the last one bends through the pinch

    def answers(curve_order: bool) -> list:
        planner._search_mesh = search.SearchMesh.from_mesh(planner.mesh, curve_order=curve_order)
        out = []
        for s, g in queries:
            r = env.plan(s, g, "polyanya", model="polygon")
            out.append((r.status, r.path.tolist(), {k: v for k, v in r.stats.items()
                                                    if k != "seconds"}))
        return out

    curve, mesh_order = answers(True), answers(False)
    assert all(status is igpath.PlanStatus.SUCCESS for status, _, _ in curve)
    assert curve[0][2]["expanded"] > 100  # a real search, not a straight line
    assert [w + 4, 4] in curve[2][1] and len(curve[2][1]) == 3
    assert curve == mesh_order


def test_only_large_meshes_are_put_in_curve_order(monkeypatch):
    obstacles, w, h = building_obstacles(30, 1, shape="lshape")
    mesh = igpath.Environment(obstacles, clearance=0.5).planner(
        "polyanya", model="polygon").mesh
    kept = search.SearchMesh.from_mesh(mesh)  # a few hundred triangles: the CDT's order
    assert np.array_equal(kept.vertex_rank, np.arange(len(mesh.vertices)))
    assert np.array_equal(kept.tri_rank[mesh.free], np.arange(mesh.free_count))
    monkeypatch.setattr(search, "CURVE_ORDER_MIN", mesh.free_count)
    curve = search.SearchMesh.from_mesh(mesh)
    assert np.array_equal(curve.vertex_rank, search.morton_order(mesh.vertices).argsort())
