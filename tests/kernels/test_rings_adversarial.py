"""An adversarial review of the general-polygon leg test and clearance (kernels/rings.py,
kernels/nearest.py).

Hand-made near-degenerate polygons (slivers, spikes, collinear runs, a hole touching the
shell, sub-millimetre features at 1e6, reflex corners grazed) against GEOS itself, and the
reproducers of the bugs this review found, fixed since (each marked where it stands).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import shapely
from shapely import Polygon

import igpath
from igpath import kernels
from igpath.obstacles import ObstacleSet
from igpath.planning import validation
from igpath.planning.validation import check_path

_L = [(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]  # its bottom edge lies on y = 0


def _set(polys):
    geoms = np.array([p if isinstance(p, Polygon) else Polygon(p) for p in polys], dtype=object)
    return ObstacleSet(geoms, [(k,) for k in range(len(geoms))])


def _geos_blocked(a, b, geoms):
    segs = shapely.linestrings(np.stack([a, b], axis=1))
    same = np.all(a == b, axis=1)
    if same.any():
        segs[same] = shapely.points(a[same])
    out = np.zeros(len(a), dtype=bool)
    for g in geoms:
        out |= shapely.relate_pattern(segs, g, "T********")
    return out


def _geos_clearance(path, geoms):
    return float(shapely.distance(shapely.linestrings(path), geoms).min())


_SHAPES = {
    "sliver": [Polygon([(0, 0), (10, 0), (10, 1e-7)])],
    "thin spike": [Polygon([(0, 0), (4, 0), (4, 2), (2.0000001, 2), (2, 5), (1.9999999, 2),
                            (0, 2)])],
    "collinear runs": [Polygon([(0, 0), (1, 0), (2, 0), (3, 0), (3, 1), (3, 2), (2, 2),
                                (1, 2), (0, 2), (0, 1)])],
    "hole touching the shell": [Polygon([(0, 0), (4, 0), (4, 4), (0, 4)],
                                        [[(2, 0), (3, 1), (1, 1)]])],
    "small L at 1e6": [shapely.affinity.translate(
        Polygon([(0, 0), (2e-3, 0), (2e-3, 1e-3), (1e-3, 1e-3), (1e-3, 2e-3), (0, 2e-3)]),
        1e6, 1e6)],
    "holed square at 3e6": [shapely.affinity.translate(
        Polygon([(0, 0), (4, 0), (4, 4), (0, 4)], [[(1, 1), (1, 3), (3, 3), (3, 1)]]),
        3.3e6, 5.7e6)],
    "U (reflex corners)": [Polygon([(0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3),
                                    (0, 3)])],
    "touching squares": [Polygon([(0, 0), (1, 0), (1, 1), (0, 1)]),
                         Polygon([(1, 1), (2, 1), (2, 2), (1, 2)]),
                         Polygon([(1, 0), (2, 0), (2, 1), (1, 1)])],
    "1e-12 dent": [Polygon([(0, 0), (1, 0), (2, 1e-12), (3, 0), (3, 2), (0, 2)])],
    "1e-12 bump": [Polygon([(0, 0), (1, 0), (2, -1e-12), (3, 0), (3, 2), (0, 2)])],
}


def _probe_points(geoms, seed):
    """Every vertex, every edge midpoint and a few random points around the set."""
    coords = shapely.get_coordinates(geoms)
    x0, y0, x1, y1 = shapely.total_bounds(geoms)
    pad = 0.2 * max(x1 - x0, y1 - y0)
    free = np.random.default_rng(seed).uniform([x0 - pad, y0 - pad], [x1 + pad, y1 + pad],
                                               (12, 2))
    return np.vstack([coords, (coords[:-1] + coords[1:]) / 2, free])


@pytest.mark.parametrize("name", sorted(_SHAPES))
def test_every_leg_between_probe_points_is_geos(name):
    # All pairs of vertices, edge midpoints and free points: along edges, through reflex
    # corners, across holes and spikes. The packed set (kernel first) must give GEOS's verdict.
    polys = _SHAPES[name]
    obs = _set(polys)
    assert obs.ring_pack() is not None
    pts = _probe_points(obs.geoms, 0)
    idx = np.array(list(itertools.product(range(len(pts)), repeat=2)))
    a, b = pts[idx[:, 0]], pts[idx[:, 1]]
    want = _geos_blocked(a, b, obs.geoms)
    np.testing.assert_array_equal(obs.blocked_segments(a, b), want)
    for i in range(0, len(a), 5):
        assert obs.is_free(a[i], b[i]) == (not want[i])


@pytest.mark.parametrize("name", sorted(_SHAPES))
def test_the_clearance_of_free_paths_is_geos(name):
    # Free polylines through the probe points that are not collinear with any edge (see the
    # tests below for those): the packed set's clearance is GEOS's, to the bit.
    obs = _set(_SHAPES[name])
    obs.ring_pack()
    pts = _probe_points(obs.geoms, 1)
    rng = np.random.default_rng(2)
    measured = 0
    for _ in range(150):
        path = pts[rng.integers(0, len(pts), int(rng.integers(2, 5)))]
        if np.any(np.all(path[1:] == path[:-1], axis=1)) or \
                _geos_blocked(path[:-1], path[1:], obs.geoms).any() or \
                _collinear_with_an_edge(path, obs.geoms):
            continue
        assert validation._clearance(path, obs) == _geos_clearance(path, obs.geoms), path
        measured += 1
    assert measured > 0


def _collinear_with_an_edge(path, geoms):
    for g in geoms:
        for ring in [g.exterior, *g.interiors]:
            c = np.asarray(ring.coords)
            for p, q in zip(path[:-1], path[1:], strict=True):
                for u, v in zip(c[:-1], c[1:], strict=True):
                    d = [(q[0] - p[0]) * (w[1] - p[1]) - (q[1] - p[1]) * (w[0] - p[0])
                         for w in (u, v)]
                    if d[0] == 0.0 and d[1] == 0.0:
                        return True
    return False


# -- bugs found ------------------------------------------------------------------------------
# kernels/nearest.ring_leg_distance asks pathcheck._crosses first, whose test
# (d1 * d2 <= 0 and d3 * d4 <= 0) is also true for two *collinear disjoint* segments (all four
# orientations are 0) and for two distinct degenerate (zero-length) segments. grid_candidates
# then takes 0 as the least distance, its reach shrinks to ~1e-8, geos_distance_among
# measures no polygon and returns inf, and _grid_clearance returns that inf.

_COLLINEAR = [
    pytest.param([_L], [[5.0, 0.0], [9.0, 0.0]], 3.0, id="leg on the line of an L's edge"),
    pytest.param([_L], [[5.0, 0.0], [9.0, 0.0], [9.0, 5.0]], 3.0, id="first of two legs"),
    pytest.param([np.array(_L) + (1e6, 2e6)], [[1000005.0, 2000000.0], [1000009.0, 2000000.0]],
                 3.0, id="the same at 1e6"),
    pytest.param([[(0, 0), (1, 0), (1, 0), (1, 1), (0, 1)]], [[3.0, 3.0], [3.0, 3.0], [4.0, 5.0]],
                 8 ** 0.5, id="zero-length leg, repeated vertex"),
]


# Fixed (the review found it): a leg collinear with a far edge measures inf.
@pytest.mark.parametrize("polys, path, want", _COLLINEAR)
def test_the_clearance_of_a_leg_collinear_with_an_edge(polys, path, want):
    obs = _set(polys)
    obs.ring_pack()  # (a workspace's set is packed after its first few queries)
    path = np.array(path)
    assert _geos_clearance(path, obs.geoms) == pytest.approx(want)
    assert validation._clearance(path, obs) == _geos_clearance(path, obs.geoms)


# Fixed (the review found it): the checker passes a too-close path (inf).
def test_the_checker_keeps_the_clearance_promise_next_to_a_collinear_edge():
    # B is 0.1 from the leg, 0.5 was promised: GEOS's route fails the path; once the rings
    # are packed the checker measures inf (the L's collinear edge) and passes it.
    b = Polygon([(6, 0.1), (7, 0.1), (7, 1), (6, 1)])
    ref = _set([_L, b])
    path = np.array([[5.0, 0.0], [9.0, 0.0]])
    before = check_path(path, path[0], path[-1], ref, ref, 0.5)
    assert not before.ok and before.min_clearance == pytest.approx(0.1)
    ref.ring_pack()
    after = check_path(path, path[0], path[-1], ref, ref, 0.5)
    assert (after.ok, after.min_clearance) == (before.ok, before.min_clearance)


# Fixed (the review found it): the same through Environment.plan.
def test_a_polygon_model_plan_along_a_walls_line_reports_its_clearance():
    # The third query onwards (the rings packed) said min_clearance=inf; GEOS says 3.
    env = igpath.Environment([_L, [(20, 20), (22, 20), (22, 22)]], clearance=0.0)
    got = [env.plan((5, 0), (9, 0), "visgraph", model="polygon").min_clearance
           for _ in range(4)]
    assert got == [3.0] * 4


# Fixed (the review found it): convex sets above 2000 take the same grid.
def test_many_convex_obstacles_and_a_collinear_leg(monkeypatch):
    # (validation._KERNEL_DISTANCE_UP_TO lowered as tests/kernels/test_nearest.py does: a
    # hull-model map of more than 2000 covers measures through the same grid.)
    monkeypatch.setattr(validation, "_KERNEL_DISTANCE_UP_TO", 1)
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    obs = ObstacleSet.from_convex([square, square + 20], [(0,), (1,)])
    obs.ring_pack()
    path = np.array([[5.0, 0.0], [9.0, 0.0]])
    assert validation._clearance(path, obs) == _geos_clearance(path, obs.geoms) == 4.0


_TINY_AT_4E6 = [
    pytest.param(
        ["POLYGON ((4300000.0075 -2099999.993, 4300000.0075 -2099999.989, 4300000.007 "
         "-2099999.99, 4300000.0065 -2099999.99, 4300000.007 -2099999.995, 4300000.0085 "
         "-2099999.998, 4300000.008 -2099999.9945, 4300000.0075 -2099999.993))"],
        [4300000.0095, -2099999.991], [4300000.007, -2099999.9885], id="4.3e6"),
    pytest.param(
        ["POLYGON ((1000000.004 1000000.0065, 1000000.003 1000000.0065, 1000000.003 "
         "1000000.0105, 1000000.0005 1000000.007, 999999.9995 1000000.0095, 999999.9985 "
         "1000000.0105, 1000000 1000000.006, 999999.999 1000000.004, 999999.9995 "
         "1000000.002, 1000000.003 1000000.0025, 1000000.0025 1000000.0045, 1000000.004 "
         "1000000.0065))"],
        [1000000.004, 1000000.0065], [1000000.0025000001, 1000000.0005], id="1e6"),
    pytest.param(
        ["POLYGON ((1000000.45 1000000.3, 1000000.1 1000000.65, 1000000.15 1000000.3, "
         "999999.8 1000000.25, 999999.9 1000000.2, 1000000.15 999999.8, 1000000.45 "
         "1000000.05, 1000000.45 1000000.3))"],
        [1000000.0, 999999.8500000001], [999999.7000000001, 1000000.4500000001],
        id="decimetre features at 1e6"),
]


# Fixed: the kernel now says UNSURE within GEOS's rounding of a line (rings._THIN).
@pytest.mark.parametrize("wkts, a, b", _TINY_AT_4E6)
def test_a_leg_past_a_vertex_of_a_millimetre_polygon_far_from_the_origin(wkts, a, b):
    # Millimetre to decimetre features at 1e6..4e6 (a random search found these): the leg
    # passes within ~1e-11 of a vertex. GEOS's relate (F01F.....) has it touch the boundary;
    # the ring kernel certifies BLOCKED, so kernels on and off disagree. (In exact rational
    # arithmetic that vertex lies strictly on the other side of the leg's line from all the
    # others and within the leg's span: the leg does cut a sliver of the interior, so the
    # kernel is the exact one and GEOS rounds; the claim broken is "GEOS's verdicts".)
    obs = _set([shapely.from_wkt(w) for w in wkts])
    obs.ring_pack()
    assert obs.rings.certified.all()
    a, b = np.array([a]), np.array([b])
    with kernels.use(False):
        want = obs.blocked_segments(a, b)
    assert want.tolist() == _geos_blocked(a, b, obs.geoms).tolist() == [False]
    assert obs.blocked_segments(a, b).tolist() == want.tolist()


# Fixed (the review found it): an UNSURE leg before a BLOCKED one is skipped.
def test_the_first_leg_that_enters_is_the_one_named():
    # Leg 0 starts on the 1e-12 bump's edge and crosses the interior: the ring kernel is
    # UNSURE of it, certain of leg 1, and ring_path_verdict returns leg 1 at once (as
    # pathcheck.path_verdict does for convex packs). GEOS's route names leg 0.
    obs = _set(_SHAPES["1e-12 bump"])
    obs.ring_pack()
    path = np.array([[1.5, -5e-13], [1.5, 2.0], [0.0, 0.0]])
    got = check_path(path, path[0], path[-1], obs, obs, 0.0)
    with kernels.use(False):
        want = check_path(path, path[0], path[-1], _set(_SHAPES["1e-12 bump"]),
                          _set(_SHAPES["1e-12 bump"]), 0.0)
    assert not want.ok and want.reason.startswith("leg 0 ")
    assert (got.ok, got.reason) == (want.ok, want.reason)
