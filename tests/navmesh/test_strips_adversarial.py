"""Review of the two-strip navigation mesh (navmesh/strips.py): adversarial cases.

The split is forced on small scenes (``SPLIT_MIN_POINTS = 0``). Polyanya's lengths on the
stitched mesh are checked against the mesh built in one piece and against ``visgraph``; the
stitched mesh's invariants (areas, neighbour symmetry, components, point location on the
cut) are checked directly; and ``find_cut`` is checked against a brute-force gap finder.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

import igpath
from igpath.navmesh import mesh as navmesh_mod
from igpath.navmesh import search as search_mod
from igpath.navmesh import strips
from igpath.navmesh.locate import PointLocator
from igpath.navmesh.mesh import build_navmesh, constraints

REL = 1e-9
_SETTINGS = settings(deadline=None,
                     suppress_health_check=[HealthCheck.too_slow,
                                            HealthCheck.function_scoped_fixture])


# -- find_cut against a brute-force gap finder -------------------------------------------------
def _brute_cut(lo, hi, box):
    n = len(lo)
    if n < 2:
        return None
    min_gap = strips._MIN_GAP * (box[2] - box[0])
    best, best_off = None, n + 1
    for g0 in sorted(set(hi.tolist())):
        later = lo[lo > g0]
        if not len(later):
            continue
        g1 = later.min()
        if not all(h <= g0 or a >= g1 for a, h in zip(lo, hi, strict=True)):
            continue
        if not g0 + min_gap < g1:
            continue
        west = int((hi <= g0).sum())
        if not (strips._BALANCE * n <= west <= (1 - strips._BALANCE) * n):
            continue
        off = abs(2 * west - n)
        if off < best_off:
            best, best_off = (g0 + g1) / 2, off
    return best


@st.composite
def _intervals(draw):
    n = draw(st.integers(0, 9))
    lo = np.array([draw(st.integers(0, 12)) for _ in range(n)], dtype=float)
    width = np.array([draw(st.sampled_from([0.0, 1e-7, 1.0, 2.0, 5.0])) for _ in range(n)])
    return lo / draw(st.sampled_from([1.0, 3.0])), width


@_SETTINGS
@given(_intervals())
def test_find_cut_matches_a_brute_force_gap_finder(data):
    lo, width = data
    hi = lo + width
    box = (-1.0, -1.0, 20.0, 1.0)
    bounds = np.column_stack([lo, np.zeros_like(lo), hi, np.ones_like(lo)])
    got = strips.find_cut(bounds.reshape(-1, 4), box)
    want = _brute_cut(lo, hi, box)
    assert (got is None) == (want is None), (got, want)
    if got is not None:
        assert got == pytest.approx(want, abs=1e-12)
        assert not ((lo <= got) & (got <= hi)).any()  # no obstacle touches the cut


@pytest.mark.parametrize("lo, hi, expected", [
    ([0, 2], [1, 3], 1.5),            # two apart
    ([0, 1], [1, 2], None),           # touching: no gap
    ([0, 0], [1, 1], None),           # equal xmin, nothing east
    ([0, 1, 5], [10, 2, 6], None),    # the second nested in the first, the third inside too
    ([0, 1, 12], [10, 2, 13], 11.0),  # nested, then a gap
    ([0], [1], None),                 # fewer than 2
    ([0, 1 + 1e-9], [1, 2], None),    # a gap narrower than the minimum
])
def test_find_cut_cases(lo, hi, expected):
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    bounds = np.column_stack([lo, np.zeros_like(lo), hi, np.ones_like(lo)])
    got = strips.find_cut(bounds, (-1.0, -1.0, 20.0, 2.0))
    assert got == expected if expected is None else got == pytest.approx(expected)


# -- scenes with a street between a west and an east group -------------------------------------
def _shape(draw, x, y):
    kind = draw(st.sampled_from(["box", "tri", "ell", "holed", "ring"]))
    w, h = draw(st.integers(16, 96)) / 32, draw(st.integers(16, 96)) / 32
    if kind == "box":
        return shapely.box(x, y, x + w, y + h)
    if kind == "tri":
        return shapely.Polygon([(x, y), (x + w, y), (x + w / 2, y + h)])
    if kind == "ell":
        return shapely.Polygon([(x, y), (x + w, y), (x + w, y + h / 3), (x + w / 3, y + h / 3),
                                (x + w / 3, y + h), (x, y + h)])
    outer = shapely.box(x, y, x + w + 1, y + h + 1)
    if kind == "holed":
        return outer.difference(shapely.box(x + 0.4, y + 0.4, x + w + 0.6, y + h + 0.6))
    # a ring with an island in its hole: enclosed free space
    return shapely.union(outer.difference(shapely.box(x + 0.3, y + 0.3, x + w + 0.7,
                                                      y + h + 0.7)),
                         shapely.box(x + 0.45, y + 0.45, x + 0.55, y + 0.55))


@st.composite
def street_scenes(draw):
    """Obstacles west of x = 9 and east of x = 11 (1-3 a side), maybe touching (pinches)."""
    groups = []
    for x0 in (0.0, 11.0):
        polys = []
        for _ in range(draw(st.integers(1, 3))):
            # On a 1/32 grid: no near-duplicate points (see the tests at the end for those).
            x, y = x0 + draw(st.integers(0, 128)) / 32, draw(st.integers(0, 256)) / 32
            polys.append(_shape(draw, x, y))
        parts = shapely.get_parts(shapely.union_all(polys))
        parts = [p for p in parts if p.geom_type == "Polygon" and p.bounds[2] <= x0 + 8.9]
        if draw(st.booleans()) and parts:  # a box touching the group's east-most at a corner
            east = max(parts, key=lambda p: p.bounds[2])
            vx, vy = max(np.asarray(east.exterior.coords), key=lambda v: (v[0], v[1]))
            if vx <= x0 + 7.9:
                corner = shapely.box(vx, vy, vx + 1, vy + 1)
                if not any(corner.intersection(p).area > 0 for p in parts):
                    parts.append(corner)
        groups.append(parts)
    return [*groups[0], *groups[1]]


def _plan(obstacles, pairs, clearance, model, landmarks=0, bounds=None):
    env = igpath.Environment(obstacles, clearance=clearance, bounds=bounds)
    out = []
    for s, g in pairs:
        try:
            res = env.plan(s, g, "polyanya", model=model, landmarks=landmarks)
        except igpath.InvalidInputError:
            out.append(None)
            continue
        out.append((res.status, res.length))
    return env, out


def _pairs(env_mesh_box, cut):
    xmin, ymin, xmax, ymax = env_mesh_box
    eps = (ymax - ymin) * 1e-9
    on_cut = [(cut, ymin + eps), (cut, ymax - eps), (cut, (ymin + ymax) / 2),
              (cut, ymin + 0.25 * (ymax - ymin))]
    # Off the diagonals of the box (a point on a mesh edge may not be located: see
    # test_a_point_on_an_edge_from_the_box_corner_is_located).
    far = [(xmin + 0.1, ymin + 0.137), (xmax - 0.1, ymax - 0.137), (xmin + 0.1, ymax - 0.137),
           (xmax - 0.1, ymin + 0.137), (2.0, 5.0), (15.0, 5.0), (3.0, 3.0), (12.5, 9.5)]
    pairs = [(a, b) for a in on_cut for b in far[:4]]
    pairs += [(on_cut[0], on_cut[1]), (on_cut[2], on_cut[3])]  # along the cut
    pairs += [(a, b) for a in far for b in far if a < b]
    return pairs


def _mesh_cut(mesh):
    xmin, ymin, xmax, ymax = mesh.box
    v = mesh.vertices
    on = np.flatnonzero((v[:, 1] == ymin) & (v[:, 0] > xmin) & (v[:, 0] < xmax))
    return float(v[on[0], 0]) if len(on) else None


def _same_lengths(obstacles, clearance, model, split, monkeypatch, landmarks=0, bounds=None):
    env, forced = _plan(obstacles, [], clearance, model, bounds=bounds)
    planner = env.planner("polyanya", model=model, landmarks=landmarks)
    cut = _mesh_cut(planner.mesh)
    if not split or cut is None:
        return 0
    pairs = _pairs(planner.mesh.box if bounds is None else bounds, cut)
    _, forced = _plan(obstacles, pairs, clearance, model, landmarks, bounds)
    monkeypatch.setattr(strips, "SPLIT_MIN_POINTS", 1 << 60)
    env1, whole = _plan(obstacles, pairs, clearance, model, landmarks, bounds)
    assert _mesh_cut(env1.planner("polyanya", model=model, landmarks=landmarks).mesh) is None
    monkeypatch.setattr(strips, "SPLIT_MIN_POINTS", 0)
    checked = 0
    for (s, g), a, b in zip(pairs, forced, whole, strict=True):
        assert (a is None) == (b is None), (s, g)
        if a is None:
            continue
        vis = env1.plan(s, g, "visgraph", model=model)
        assert a[0] is b[0] is vis.status, (s, g, a, b, vis.status)
        if vis.status is igpath.PlanStatus.SUCCESS:
            assert a[1] == pytest.approx(vis.length, rel=REL), (s, g)
            assert b[1] == pytest.approx(vis.length, rel=REL), (s, g)
        checked += 1
    return checked


@_SETTINGS
@given(obstacles=street_scenes(), clearance=st.sampled_from([0.0, 0.3]),
       model=st.sampled_from(["polygon", "hull"]))
def test_polyanya_on_the_stitched_mesh_equals_one_piece_and_visgraph(obstacles, clearance,
                                                                     model, split, monkeypatch):
    monkeypatch.setattr(strips, "SPLIT_MIN_POINTS", 0)
    split.clear()
    checked = _same_lengths(obstacles, clearance, model, split, monkeypatch)
    event("split" if split else "not split")
    assert checked > 0 or not split


def test_enclosed_goal_pinch_at_the_cut_and_landmarks(split, monkeypatch):
    ring = shapely.box(0, 0, 6, 6).difference(shapely.box(1, 1, 5, 5))
    west = [ring, shapely.box(6, 6, 8, 8)]  # touching the ring's corner: a pinch
    east = [shapely.box(11, 0, 14, 3), shapely.box(14, 3, 16, 5)]
    obstacles = [*west, *east]
    for clearance, model, k in [(0.0, "polygon", 0), (0.0, "polygon", 4), (0.2, "hull", 4)]:
        checked = _same_lengths(obstacles, clearance, model, split, monkeypatch, landmarks=k)
        assert checked > 20
    env = igpath.Environment(obstacles, clearance=0.0)
    res = env.plan((3, 3), (9.5, 1), "polyanya", model="polygon")
    assert res.status is igpath.PlanStatus.NO_PATH
    assert split


def test_flight_area_bounds_and_queries_beyond_the_box(split, monkeypatch):
    obstacles = [shapely.box(0, 0, 3, 8), shapely.box(4, 2, 6, 4), shapely.box(11, 0, 14, 6),
                 shapely.box(15, 5, 17, 9)]
    checked = _same_lengths(obstacles, 0.0, "polygon", split, monkeypatch,
                            bounds=(-2.0, -2.0, 19.0, 11.0))
    assert checked > 20
    env = igpath.Environment(obstacles, clearance=0.0)
    planner = env.planner("polyanya", model="polygon", landmarks=4)
    before = planner.mesh.box
    for s, g in [((-30.0, 4.0), (40.0, 4.0)), ((8.5, -50.0), (8.5, 60.0)),
                 ((1.5, 9.0), (12.0, -1.0))]:
        res = env.plan(s, g, "polyanya", model="polygon", landmarks=4)
        vis = env.plan(s, g, "visgraph", model="polygon")
        assert res.status is vis.status is igpath.PlanStatus.SUCCESS
        assert res.length == pytest.approx(vis.length, rel=REL)
    assert planner.mesh.box != before and _mesh_cut(planner.mesh) is not None


# -- the stitched mesh's invariants --------------------------------------------------------
def _areas(mesh, which):
    p = mesh.vertices[mesh.triangles[which]]
    return 0.5 * ((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
                  - (p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0]))


def _check_invariants(mesh, whole, geoms):
    box = mesh.box
    box_area = (box[2] - box[0]) * (box[3] - box[1])
    all_areas = _areas(mesh, slice(None))
    assert (all_areas > 0).all()
    assert all_areas.sum() == pytest.approx(box_area, rel=1e-9)
    free_area = box_area - shapely.area(shapely.union_all(geoms))
    assert _areas(mesh, mesh.free).sum() == pytest.approx(free_area, rel=1e-9)
    # Neighbours (free or not) are symmetric and share the edge reversed.
    t, k = np.nonzero(mesh.neighbours >= 0)
    n = mesh.neighbours[t, k]
    a, b = mesh.triangles[t, k], mesh.triangles[t, (k + 1) % 3]
    back = (mesh.neighbours[n] == t[:, None])
    assert back.sum(axis=1).min() == 1
    j = back.argmax(axis=1)
    assert np.array_equal(mesh.triangles[n, j], b)
    assert np.array_equal(mesh.triangles[n, (j + 1) % 3], a)
    # An edge without a neighbour lies on the box's boundary.
    tb, kb = np.nonzero(mesh.neighbours < 0)
    mids = (mesh.vertices[mesh.triangles[tb, kb]]
            + mesh.vertices[mesh.triangles[tb, (kb + 1) % 3]]) / 2
    assert shapely.dwithin(shapely.points(mids), shapely.box(*box).exterior, 1e-9).all()
    # As many components as the mesh built in one piece, and the same fans at the pinches.
    comps = set(mesh.component[mesh.free].tolist())
    assert len(comps) == len(set(whole.component[whole.free].tolist()))
    assert sorted(len(f) for f in mesh.fans.values()) == sorted(
        len(f) for f in whole.fans.values())
    assert mesh.corner.sum() - 2 <= whole.corner.sum() <= mesh.corner.sum()


def _check_cut_location(mesh, cut):
    box = mesh.box
    loc = PointLocator(mesh)
    on = np.flatnonzero(mesh.vertices[:, 0] == cut)
    ends = [int(v) for v in on if mesh.vertices[v, 1] in (box[1], box[3])]
    assert len(ends) == 2
    for v in ends:
        around = mesh.triangles_at(v)
        assert len(around) >= 2
        xs = mesh.vertices[mesh.triangles[around]][:, :, 0]
        assert (xs < cut).any() and (xs > cut).any()  # both strips' triangles
        tris, vertex = loc.locate(mesh.vertices[v])
        assert vertex == v and sorted(tris) == sorted(t for t in around.tolist()
                                                      if mesh.free[t])
    for y in np.linspace(box[1], box[3], 13):
        tris, _ = loc.locate(np.array([cut, y]))
        assert len(tris) >= 2  # the cut lies in free space: both sides hold it
        for t in tris:
            p = mesh.vertices[mesh.triangles[t]]
            o = [(p[(i + 1) % 3, 0] - p[i, 0]) * (y - p[i, 1])
                 - (p[(i + 1) % 3, 1] - p[i, 1]) * (cut - p[i, 0]) for i in range(3)]
            assert min(o) >= -1e-9 * (box[3] - box[1])


@_SETTINGS
@given(obstacles=street_scenes())
def test_the_stitched_mesh_tiles_the_box_and_locates_the_cut(obstacles, split, monkeypatch):
    monkeypatch.setattr(strips, "SPLIT_MIN_POINTS", 0)
    split.clear()
    geoms = np.array(obstacles, dtype=object)
    box = (-1.5, -1.0, 21.0, 13.0)
    mesh = build_navmesh(geoms, box)
    cut = strips.find_cut(shapely.bounds(geoms), box)
    event("split" if cut is not None else "not split")
    if cut is None:
        return
    assert split and split[-1] == cut
    monkeypatch.setattr(strips, "SPLIT_MIN_POINTS", 1 << 60)
    whole = build_navmesh(geoms, box)
    _check_invariants(mesh, whole, geoms)
    _check_cut_location(mesh, cut)


def test_the_cut_is_one_edge_on_either_side(split):
    # Many vertices line up just west and east of the cut: the CDT must not split the side.
    west = [shapely.box(0, y, 4.5, y + 0.5) for y in np.arange(0, 10, 1.0)]
    east = [shapely.box(4.5 + 1e-3, y, 8, y + 0.5) for y in np.arange(0.5, 10, 1.0)]
    box = (-1.0, -1.0, 9.0, 11.0)
    geoms = np.array(west + east, dtype=object)
    points, edges = constraints(geoms, box)
    assert strips.in_two_strips(geoms, box, points, edges, navmesh_mod.inserted,
                               navmesh_mod._triangulate) is not None
    mesh = build_navmesh(geoms, box)
    _check_cut_location(mesh, split[-1])


def test_a_cut_through_a_flight_area_corner(split, monkeypatch):
    # The flight area's corner lies on the cut's line; end points at the corner and on the line.
    obstacles = [shapely.box(0, 0, 2, 2), shapely.box(8, 0, 10, 2)]
    bounds = (5.0, -1.0, 12.0, 3.0)
    env = igpath.Environment(obstacles, clearance=0.0, bounds=bounds)
    planner = env.planner("polyanya", model="polygon", landmarks=0)
    cut = _mesh_cut(planner.mesh)
    assert cut is not None
    for s, g in [((5.0, -1.0), (11.9, 2.9)), ((5.0, 3.0), (9.0, -0.5)), ((cut, 0.5), (11, 1))]:
        res = env.plan(s, g, "polyanya", model="polygon", landmarks=0)
        vis = env.plan(s, g, "visgraph", model="polygon")
        assert res.status is vis.status
        assert res.length == pytest.approx(vis.length, rel=REL)


def test_curve_order_on_a_stitched_mesh(split, monkeypatch):
    obstacles = [shapely.box(0, 0, 3, 8), shapely.box(4, 2, 6, 4), shapely.box(11, 0, 14, 6),
                 shapely.box(15, 5, 17, 9)]
    pairs = [((-1, -1), (18, 10)), ((8.5, 1), (16, 9.5)), ((3.5, 8.5), (14.5, -0.5))]
    _, plain = _plan(obstacles, pairs, 0.0, "polygon")
    monkeypatch.setattr(search_mod, "CURVE_ORDER_MIN", 0)
    _, curved = _plan(obstacles, pairs, 0.0, "polygon")
    for a, b in zip(plain, curved, strict=True):
        assert a[0] is b[0] is igpath.PlanStatus.SUCCESS
        assert a[1] == pytest.approx(b[1], rel=REL)
    assert split

def test_degenerate_boxes_and_huge_coordinates(split):
    # Far from the origin (rounding of the cut's midpoint) and very flat boxes.
    for off, sy in [(1e6, 1.0), (1e9, 1.0), (0.0, 1e-6), (-3e7, 1e3)]:
        geoms = np.array([shapely.box(off, 0, off + 1, sy), shapely.box(off + 2, 0, off + 3, sy),
                          shapely.box(off + 4, 0, off + 5, sy)], dtype=object)
        box = (off - 1, -sy, off + 6, 2 * sy)
        cut = strips.find_cut(shapely.bounds(geoms), box)
        mesh = build_navmesh(geoms, box)
        if cut is None:
            continue
        assert math.isfinite(cut)
        box_area = (box[2] - box[0]) * (box[3] - box[1])
        free = box_area - shapely.area(geoms).sum()
        assert _areas(mesh, mesh.free).sum() == pytest.approx(free, rel=1e-6)
        assert _areas(mesh, slice(None)).sum() == pytest.approx(box_area, rel=1e-6)

def test_landmarks_on_the_cut_s_ends_of_a_symmetric_map(split, monkeypatch):
    # Symmetric obstacles: the cut is the box's middle, so the side-midpoint landmarks are
    # the cut's two end vertices (located as vertices shared by both strips).
    obstacles = [shapely.box(0, 0, 3, 4), shapely.box(0, 6, 3, 10), shapely.box(7, 0, 10, 4),
                 shapely.box(7, 6, 10, 10), shapely.box(1, 4.5, 2, 5.5),
                 shapely.box(8, 4.5, 9, 5.5)]
    env = igpath.Environment(obstacles, clearance=0.0)
    planner = env.planner("polyanya", model="polygon", landmarks=16)
    box = planner.mesh.box
    assert _mesh_cut(planner.mesh) == pytest.approx((box[0] + box[2]) / 2, abs=1e-12)
    assert planner.landmark_stats["landmarks"] == 16
    pairs = [((-0.3, 5), (10.3, 5)), ((5, -0.4), (5, 10.4)), ((1.5, 5.9), (8.5, 4.1)),
             ((3.5, 0.1), (6.5, 9.9)), ((-0.4, -0.4), (10.4, 10.4))]
    for s, g in pairs:
        vis = env.plan(s, g, "visgraph", model="polygon")
        for k in (0, 4, 8, 16):
            res = env.plan(s, g, "polyanya", model="polygon", landmarks=k)
            assert res.status is vis.status is igpath.PlanStatus.SUCCESS
            assert res.length == pytest.approx(vis.length, rel=REL), (s, g, k)


def test_the_narrowest_gap_that_splits(split):
    # A gap just over the minimum (a millionth of the box's width): ring points lie within
    # a millionth of the cut on either side; the CDT must keep the cut one edge.
    box = (-1.0, -1.0, 9.0, 11.0)
    gap = 1.5e-6 * (box[2] - box[0])
    ys = np.arange(0, 10, 0.5)
    west = [shapely.Polygon([(0, y), (4, y), (4, y + 0.25), (0, y + 0.5)]) for y in ys]
    east = [shapely.Polygon([(4 + gap, y), (8, y + 0.25), (8, y + 0.5), (4 + gap, y + 0.25)])
            for y in ys]
    geoms = np.array(west + east, dtype=object)
    points, edges = constraints(geoms, box)
    assert strips.in_two_strips(geoms, box, points, edges, navmesh_mod.inserted,
                               navmesh_mod._triangulate) is not None
    mesh = build_navmesh(geoms, box)
    whole_split = list(split)
    strips.SPLIT_MIN_POINTS = 1 << 60  # restored by the fixture's monkeypatch
    whole = build_navmesh(geoms, box)
    _check_invariants(mesh, whole, geoms)
    _check_cut_location(mesh, whole_split[-1])


def test_overlapping_rings_with_steiner_points_in_one_strip(split, monkeypatch):
    # build_navmesh given rings that cross (not the planners' unioned obstacles): the CDT adds
    # Steiner points in the west strip only; the east strip's vertices must still follow.
    geoms = np.array([shapely.box(0, 0, 3, 3), shapely.box(1, 1, 4, 4),
                      shapely.box(8, 0, 10, 2), shapely.box(8, 5, 10, 7)], dtype=object)
    box = (-1.0, -1.0, 11.0, 8.0)
    mesh = build_navmesh(geoms, box)
    assert split
    monkeypatch.setattr(strips, "SPLIT_MIN_POINTS", 1 << 60)
    whole = build_navmesh(geoms, box)
    assert len(mesh.vertices) == len(whole.vertices) + 2
    assert _areas(mesh, mesh.free).sum() == pytest.approx(_areas(whole, whole.free).sum(),
                                                         rel=1e-9)
    box_area = (box[2] - box[0]) * (box[3] - box[1])
    assert _areas(mesh, slice(None)).sum() == pytest.approx(box_area, rel=1e-9)
    assert len(set(mesh.component[mesh.free].tolist())) == len(
        set(whole.component[whole.free].tolist()))


def test_a_city_map_large_enough_to_split_unforced():
    from igpath.generate import building_obstacles

    obstacles, w, h = building_obstacles(200, 5, shape="mixed")
    env = igpath.Environment(obstacles, clearance=0.2, bounds=(0, 0, w, h))
    planner = env.planner("polyanya", model="polygon", landmarks=4)
    cut = _mesh_cut(planner.mesh)
    assert cut is not None  # over SPLIT_MIN_POINTS ring points, with streets
    rng = np.random.default_rng(3)
    checked = 0
    for _ in range(12):
        s, g = tuple(rng.uniform(0, [w, h]).tolist()), (cut, float(rng.uniform(0, h)))
        try:
            res = env.plan(s, g, "polyanya", model="polygon", landmarks=4)
        except igpath.InvalidInputError:
            continue
        vis = env.plan(s, g, "visgraph", model="polygon")
        assert res.status is vis.status
        if vis.status is igpath.PlanStatus.SUCCESS:
            assert res.length == pytest.approx(vis.length, rel=REL), (s, g)
        checked += 1
    assert checked >= 6
