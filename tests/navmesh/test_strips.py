"""Two-strip meshes: the cut, the split input, the stitch, and the same paths as one piece."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from igpath import Environment
from igpath.generate import building_obstacles
from igpath.navmesh import mesh as M
from igpath.navmesh import strips
from igpath.options import ObstacleModel

POLYGON = ObstacleModel.POLYGON


def brute_force_gaps(bounds: np.ndarray, width: float) -> list[tuple[float, float, int]]:
    """Every open gap (a, b) no x-extent touches, wider than the minimum, with its west count.

    Between two consecutive distinct interval ends, coverage is the same everywhere, so
    testing the midpoint decides the whole open interval.
    """
    ends = np.unique(bounds[:, [0, 2]])
    gaps = []
    for a, b in zip(ends[:-1], ends[1:], strict=True):
        mid = (a + b) / 2
        if ((bounds[:, 0] <= mid) & (mid <= bounds[:, 2])).any():
            continue
        if b - a > strips._MIN_GAP * width:
            gaps.append((float(a), float(b), int((bounds[:, 2] <= a).sum())))
    return gaps


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 40), st.integers(1, 6)), min_size=0, max_size=12))
def test_the_cut_lies_in_the_most_balanced_gap(spans):
    bounds = np.array([[x, 0.0, x + w, 1.0] for x, w in spans]).reshape(-1, 4)
    box = (-1.0, -1.0, 50.0, 2.0)
    cut = strips.find_cut(bounds, box)
    n = len(bounds)
    valid = [(a, b, west) for a, b, west in brute_force_gaps(bounds, box[2] - box[0])
             if n >= 2 and 0.25 * n <= west <= 0.75 * n]
    if not valid:
        assert cut is None
        return
    assert cut is not None
    assert not ((bounds[:, 0] <= cut) & (cut <= bounds[:, 2])).any()  # nothing touches it
    west = int((bounds[:, 2] < cut).sum())
    assert abs(2 * west - n) == min(abs(2 * w - n) for *_, w in valid)
    assert any(a < cut < b for a, b, _ in valid)


def test_fewer_than_two_obstacles_are_never_cut():
    assert strips.find_cut(np.empty((0, 4)), (0, 0, 1, 1)) is None
    assert strips.find_cut(np.array([[0.2, 0.2, 0.4, 0.4]]), (0, 0, 1, 1)) is None


def _city(count: int, seed: int = 0):
    obstacles, width, height = building_obstacles(count, seed, shape="lshape")
    env = Environment(obstacles, clearance=0.5, bounds=(0, 0, width, height))
    planner = env.planner("polyanya", model=POLYGON)
    return env, planner, np.asarray(planner.obstacles.geoms, dtype=object), planner.mesh.box


@pytest.mark.parametrize("count", [120, 300])
def test_each_strips_input_is_its_own_constraints(count):
    _, _, geoms, box = _city(count)
    points, edges = M.constraints(geoms, box)
    cut = strips.find_cut(shapely.bounds(geoms), box)
    assert cut is not None
    (pw, ew), (pe, ee) = strips.halves(points, edges, cut, box)
    west = shapely.bounds(geoms)[:, 2] < cut
    qw, fw = M.constraints(geoms[west], (box[0], box[1], cut, box[3]))
    qe, fe = M.constraints(geoms[~west], (cut, box[1], box[2], box[3]))
    assert np.array_equal(pw, qw) and np.array_equal(ew, fw)
    assert np.array_equal(pe, qe) and np.array_equal(ee, fe)
    assert 0.25 <= west.mean() <= 0.75


def _area(xy: np.ndarray, tri: np.ndarray) -> np.ndarray:
    a, b, c = xy[tri[:, 0]], xy[tri[:, 1]], xy[tri[:, 2]]
    return 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1])
                  - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))


def test_a_split_mesh_tiles_the_box_and_its_neighbours_agree():
    _, planner, geoms, box = _city(200)
    mesh = planner.mesh
    points, edges = M.constraints(geoms, box)
    assert strips.in_two_strips(geoms, box, points, edges, M.inserted, M._triangulate) is not None
    xy, tri, nb = mesh.vertices, mesh.triangles, mesh.neighbours
    area = _area(xy, tri)
    assert (area > 0).all()  # counter-clockwise, none degenerate
    box_area = (box[2] - box[0]) * (box[3] - box[1])
    assert math.isclose(area.sum(), box_area, rel_tol=1e-12)
    obstacles = float(shapely.area(shapely.union_all(geoms)))
    assert math.isclose(area[mesh.free].sum(), box_area - obstacles, rel_tol=1e-9)
    for t, k in zip(*np.nonzero(nb >= 0), strict=True):  # each edge reversed next door
        u = nb[t, k]
        a, b = tri[t, k], tri[t, (k + 1) % 3]
        j = [i for i in range(3) if tri[u, i] == b and tri[u, (i + 1) % 3] == a]
        assert len(j) == 1 and nb[u, j[0]] == t
    # Only the box's sides are open: the cut between the strips is an inner edge.
    open_edges = [(xy[tri[t, k]], xy[tri[t, (k + 1) % 3]]) for t, k in zip(*np.nonzero(nb < 0),
                                                                            strict=True)]
    on_box = [(p[0] in (box[0], box[2]) and q[0] == p[0]) or (p[1] in (box[1], box[3])
                                                              and q[1] == p[1])
              for p, q in open_edges]
    assert all(on_box)


def test_a_map_without_a_street_across_is_one_piece(monkeypatch):
    monkeypatch.setattr(strips, "SPLIT_MIN_POINTS", 0)
    long = np.array([shapely.box(0, 0, 10, 1), shapely.box(2, 2, 3, 3), shapely.box(7, 2, 8, 3),
                     shapely.box(4, 4, 6, 5)], dtype=object)  # the first spans every x
    box = (-1.0, -1.0, 11.0, 6.0)
    points, edges = M.constraints(long, box)
    assert strips.in_two_strips(long, box, points, edges, M.inserted, M._triangulate) is None


def _two_groups(draw_boxes):
    west = [shapely.box(x, y, x + w, y + h) for x, y, w, h in draw_boxes[0]]
    east = [shapely.box(12 + x, y, 12 + x + w, y + h) for x, y, w, h in draw_boxes[1]]
    return [list(p.exterior.coords)[:-1] for p in west + east]


boxes = st.lists(st.tuples(st.integers(0, 8), st.integers(0, 8), st.integers(1, 3),
                           st.integers(1, 3)), min_size=1, max_size=4)


@settings(max_examples=25, deadline=None)
@given(st.tuples(boxes, boxes), st.sampled_from([0.0, 0.4]),
       st.sampled_from([ObstacleModel.POLYGON, ObstacleModel.HULL]),
       st.lists(st.tuples(st.floats(-1, 24), st.floats(-1, 12)), min_size=4, max_size=4))
def test_split_meshes_give_the_lengths_of_one_piece_and_of_visgraph(groups, clearance, model,
                                                                   ends):
    obstacles = _two_groups(groups)
    stitched, stitch = [], strips.stitch

    def counted(*args):
        stitched.append(1)
        return stitch(*args)

    ends = [np.array(p) for p in ends] + [np.array([11.5, 5.0]), np.array([11.5, -0.9])]
    lengths = {}
    for name, threshold in (("split", 0), ("whole", 10**12)):
        # Any street splits (no balance asked), every stitch counted.
        strips.SPLIT_MIN_POINTS, strips._BALANCE, strips.stitch = threshold, 0.0, counted
        try:
            env = Environment(obstacles, clearance=clearance, bounds=(-1, -1, 24, 12))
            env.planner("polyanya", model=model)
            lengths[name] = []
            for s, g in zip(ends[::2], ends[1::2], strict=True):
                try:
                    res = env.plan(s, g, "polyanya", model=model)
                except Exception as exc:  # an end point inside an obstacle: the same error
                    lengths[name].append(type(exc).__name__)
                    continue
                lengths[name].append(res.length if res.success else None)
        finally:
            strips.SPLIT_MIN_POINTS, strips._BALANCE, strips.stitch = 1_000, 0.25, stitch
        if name == "split":
            assert stitched  # the split run was split
            stitched.clear()
    assert not stitched  # and the other was not
    env = Environment(obstacles, clearance=clearance, bounds=(-1, -1, 24, 12))
    for i, (s, g) in enumerate(zip(ends[::2], ends[1::2], strict=True)):
        split, whole = lengths["split"][i], lengths["whole"][i]
        if isinstance(whole, float):
            assert isinstance(split, float) and math.isclose(split, whole, rel_tol=1e-9)
            vis = env.plan(s, g, "visgraph", model=model)
            assert vis.success and math.isclose(split, vis.length, rel_tol=1e-9)
        else:
            assert split == whole


def test_the_worker_thread_is_new_after_a_fork(monkeypatch):
    first = strips._worker()
    assert strips._worker() is first
    monkeypatch.setattr(strips.os, "getpid", lambda: -1)  # as in a forked child
    second = strips._worker()
    assert second is not first and second.submit(lambda: 7).result() == 7
