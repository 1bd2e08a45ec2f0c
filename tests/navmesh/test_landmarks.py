"""Landmark floods: exact one-to-all distances, against a brute-force visibility graph."""

from __future__ import annotations

import heapq
import math
import sys
from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import igpath
from igpath.navmesh import landmarks
from igpath.navmesh.landmarks import add_landmarks, flood, perimeter_points
from igpath.planning import builtin  # noqa: F401  (registers the planners in their order first)
from igpath.planning.polyanya import PolyanyaPlanner

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "planning"))
from test_polyanya import lattice, ring_with_gap  # noqa: E402
from test_visgraph import scenario, star_polygon, valid_points  # noqa: E402

REL = 1e-9
#: A flight area around every scene (the mesh spans it: any free point can be a landmark).
BOUNDS = (-3.0, -3.0, 23.0, 23.0)
SETTINGS = settings(max_examples=60, deadline=None,
                    suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])


def brute_force_distances(obstacles, source, points) -> np.ndarray:
    """Dijkstra over the visibility graph of ``source`` and ``points``: distances to each."""
    pts = np.vstack([np.asarray(source, float).reshape(1, 2), points])
    n = len(pts)
    i, j = np.triu_indices(n, 1)
    free = np.ones(len(i), dtype=bool)
    same = np.all(pts[i] == pts[j], axis=1)
    segs = np.empty(len(i), dtype=object)
    segs[same] = shapely.points(pts[i[same]])
    segs[~same] = shapely.linestrings(np.stack([pts[i[~same]], pts[j[~same]]], axis=1))
    for geom in obstacles.geoms:
        free &= ~shapely.relate_pattern(segs, geom, "T********")
    adj: list[list[tuple[int, float]]] = [[] for _ in range(n)]
    for a, b in zip(i[free].tolist(), j[free].tolist(), strict=True):
        w = math.dist(pts[a], pts[b])
        adj[a].append((b, w))
        adj[b].append((a, w))
    dist = [math.inf] * n
    dist[0] = 0.0
    heap = [(0.0, 0)]
    while heap:
        d, u = heapq.heappop(heap)
        if d > dist[u]:
            continue
        for v, w in adj[u]:
            if d + w < dist[v]:
                dist[v] = d + w
                heapq.heappush(heap, (d + w, v))
    return np.array(dist[1:])


def flooded(planner: PolyanyaPlanner, point) -> np.ndarray:
    """Flood from ``point`` on the planner's mesh; the distances in the mesh's numbering."""
    sm = planner._search_mesh
    tris, vertex = planner.locator.locate(np.asarray(point, float))
    assert tris
    done = add_landmarks(sm, [((float(point[0]), float(point[1])), tris, vertex)], threads=1)
    assert done[0] >= 0  # 0 where the start's own triangles hold everything
    return sm.mesh[10][sm.vertex_rank, 0]


def assert_flood_exact(env, point, model):
    """Every vertex the flood reaches has its brute-force distance; it reaches every one."""
    planner = env.planner("polyanya", model=model, landmarks=0)
    mesh = planner.mesh
    local = env.to_local(np.asarray(point, float))
    got = flooded(planner, local)
    want = brute_force_distances(planner.obstacles, local, mesh.vertices)
    tris, _ = planner.locator.locate(local)
    comp = {int(mesh.component[t]) for t in tris}
    reached = np.zeros(len(mesh.vertices), dtype=bool)
    in_comp = mesh.free & np.isin(mesh.component, list(comp))
    reached[mesh.triangles[in_comp].ravel()] = True
    assert np.all(np.isfinite(got) == reached)
    np.testing.assert_allclose(got[reached], want[reached], rtol=REL, atol=1e-12)


@SETTINGS
@given(scenario(4), st.sampled_from([0.0, 0.0, 0.3]), st.sampled_from(["hull", "polygon"]),
       st.booleans())
def test_flood_distances_equal_brute_force(case, clearance, model, on_perimeter):
    polys, start, goal = case
    env = igpath.Environment(polys, clearance=clearance, bounds=BOUNDS)
    assume(valid_points(env, start, goal, model))
    if on_perimeter:  # a box corner (a mesh vertex) or a side's midpoint (on an edge)
        box = env.planner("polyanya", model=model, landmarks=0).mesh.box
        start = env.to_world(perimeter_points(box, 4 + int(goal[0]) % 4)[-1])
    assert_flood_exact(env, start, model)


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
@given(lattice(), st.tuples(st.integers(0, 40), st.integers(0, 40)), st.sampled_from([0.0, 0.25]))
def test_flood_on_touching_and_collinear_boxes(polys, a, clearance):
    env = igpath.Environment(polys, clearance=clearance, bounds=BOUNDS)
    point = (a[0] * 0.5, a[1] * 0.5)  # often on vertices and edges, through pinches
    assume(valid_points(env, point, point, "polygon"))
    assert_flood_exact(env, point, "polygon")


@settings(max_examples=25, deadline=None,
          suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
@given(ring_with_gap(), st.lists(star_polygon(), max_size=2), st.booleans())
def test_flood_into_and_out_of_holes(ring_case, others, inside):
    ring, (cx, cy) = ring_case
    env = igpath.Environment([ring, *others], clearance=0.0, bounds=BOUNDS)
    point = (cx, cy) if inside else (-1.0, -1.0)
    assume(valid_points(env, point, point, "polygon"))
    assert_flood_exact(env, point, "polygon")


def test_perimeter_points_are_corners_then_midpoints():
    pts = perimeter_points((0.0, 0.0, 4.0, 2.0), 8)
    assert pts[:4].tolist() == [[0, 0], [4, 2], [4, 0], [0, 2]]
    assert pts[4:].tolist() == [[2, 0], [2, 2], [4, 1], [0, 1]]
    assert len(perimeter_points((0.0, 0.0, 1.0, 1.0), 16)) == 16
    assert len({tuple(p) for p in perimeter_points((0.0, 0.0, 1.0, 1.0), 16)}) == 16


def _city(n: int = 60):
    from igpath.generate import building_obstacles

    obs, w, h = building_obstacles(n, 3, shape="lshape")
    return igpath.Environment(obs, clearance=0.5, bounds=(0, 0, w, h))


def test_compacting_the_pools_changes_no_distance(monkeypatch):
    env = _city()
    planner = env.planner("polyanya", model="polygon", landmarks=0)
    sm = planner._search_mesh
    tris, vertex = planner.locator.locate(np.array([0.0, 0.0]))
    sm.mesh = (*sm.mesh[:10], np.full((len(sm.mesh[0]), 2), np.inf))
    calls = []
    real = landmarks._compact

    def spy(st, margin):
        done = real(st, margin)
        calls.append(done)
        return done

    monkeypatch.setattr(landmarks, "_compact", spy)
    monkeypatch.setattr(landmarks, "_FLOOD_ROOM", 64)
    first = flood(sm, (0.0, 0.0), tris, vertex, 0)
    monkeypatch.setattr(landmarks, "_compact", lambda st, margin: False)  # grow only
    second = flood(sm, (0.0, 0.0), tris, vertex, 1)
    assert any(calls)  # the pools were compacted at least once
    assert first == second
    assert np.array_equal(sm.mesh[10][:, 0], sm.mesh[10][:, 1])


def test_a_flood_over_its_budget_drops_its_landmark():
    env = _city()
    planner = env.planner("polyanya", model="polygon", landmarks=0)
    sm = planner._search_mesh
    starts = []
    for p in perimeter_points(planner.mesh.box, 2):
        tris, vertex = planner.locator.locate(p)
        starts.append(((float(p[0]), float(p[1])), tris, vertex))
    done = add_landmarks(sm, starts, budget=None, threads=2)
    assert min(done) > 100 and sm.mesh[10].shape[1] == 2
    dropped = add_landmarks(sm, starts, budget=100, threads=1)
    assert dropped == [-1, -1] and sm.mesh[10].shape[1] == 0


@pytest.mark.parametrize("threads", [1, 2])
def test_threads_give_the_same_table(threads):
    env = _city()
    planner = env.planner("polyanya", model="polygon", landmarks=0)
    sm = planner._search_mesh
    starts = []
    for p in perimeter_points(planner.mesh.box, 3):
        tris, vertex = planner.locator.locate(p)
        starts.append(((float(p[0]), float(p[1])), tris, vertex))
    add_landmarks(sm, starts, threads=1)
    one = sm.mesh[10].copy()
    add_landmarks(sm, starts, threads=threads)
    assert np.array_equal(one, sm.mesh[10])
