"""PrismModel: blocking, levels, vertical legs, the band; the level environments it keeps."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from igpath import InvalidInputError, ObstacleModel, Prism
from igpath.threed.model import PrismModel, as_band

A = Prism(shapely.box(0, 0, 2, 2), bottom=-math.inf, top=10)
B = Prism(shapely.box(5, 0, 7, 2), bottom=20, top=30)
C = Prism(shapely.box(10, 0, 12, 2))


def model(band=(0, 50), alpha=0.5, beta=1.0):
    return PrismModel([A, B, C], band, alpha, beta)


def test_blocking_is_the_open_band_grown_by_beta():
    m = model()
    assert m.blocking(5) == (0, 2)
    assert m.blocking(10.99) == (0, 2)
    assert m.blocking(11) == (2,)       # top + β: on the boundary, not blocked
    assert m.blocking(19) == (2,)       # bottom - β
    assert m.blocking(19.01) == (1, 2)
    assert m.blocking(31.5) == (2,)


def test_levels_are_the_ends_and_every_edge_inside_the_band():
    m = model(band=(0, 25))
    assert m.levels(3, 3).tolist() == [3, 11, 19]      # 31 is above the band, ±inf are not
    assert m.levels(0, 25).tolist() == [0, 11, 19, 25]
    assert model(beta=0).levels(5, 5).tolist() == [5, 10, 20, 30]


@given(st.floats(-100, 100), st.floats(-100, 100), st.floats(0, 3))
def test_the_blocking_set_is_constant_between_adjacent_levels(z1, z2, beta):
    m = model(band=(-100, 100), beta=beta)
    levels = m.levels(z1, z2)
    for lo, hi in zip(levels[:-1], levels[1:], strict=True):
        inside = {m.blocking(lo + t * (hi - lo)) for t in (0.01, 0.5, 0.99)}
        assert len(inside) == 1
        (middle,) = inside
        assert set(m.blocking(lo)) <= set(middle) and set(m.blocking(hi)) <= set(middle)


def test_vertical_legs():
    m = model()
    beside = np.array([[1, 2.5], [1, 2.4], [6, 1]])
    assert m.vertical_blocked(beside, 0, 5).tolist() == [False, True, False]
    assert m.vertical_blocked(beside, 11, 18).tolist() == [False, False, False]
    assert m.vertical_blocked(beside, 11, 19.5).tolist() == [False, False, True]
    assert m.vertical_blocked(beside, 5, 5).tolist() == [False, False, False]
    # With α = 0 the footprint itself, its boundary allowed.
    flat = PrismModel([A], (0, 50), 0.0, 0.0)
    assert flat.vertical_blocked(np.array([[2, 1], [1.9, 1]]), 0, 5).tolist() == [False, True]


@pytest.mark.parametrize("band, reason", [
    ((5, 1), r"band: lo \(5\) must not be above hi \(1\)"),
    ((math.nan, 1), "band: lo: must be a number"),
    ((0,), "band: expected"),
    ("ab", "band: expected"),
    ((0, "x"), "band: hi: expected a number"),
])
def test_bad_bands(band, reason):
    with pytest.raises(InvalidInputError, match=reason):
        as_band(band)


def test_band_defaults_to_unlimited_and_may_be_flat():
    assert as_band(None) == (-math.inf, math.inf)
    assert as_band((10, 10)) == (10.0, 10.0)


def test_bad_vertical_clearance():
    with pytest.raises(InvalidInputError, match=r"vertical_clearance: must be >= 0 .*, got -1"):
        PrismModel([A], (0, 1), 0.5, -1)


def test_level_environments_are_built_once():
    m = model()
    assert m.level_environment((0, 2)) is m.level_environment((0, 2))
    assert m.level_environment((0, 2)).input_count == 2


def test_the_polygon_model_keeps_holes_and_concave_parts():
    ring = Prism(shapely.Polygon([(0, 0), (10, 0), (10, 10), (0, 10)],
                                 [[(3, 3), (3, 7), (7, 7), (7, 3)]]), bottom=5, top=20)
    ell = Prism(shapely.Polygon([(20, 0), (26, 0), (26, 2), (22, 2), (22, 6), (20, 6)]))
    m = PrismModel([ring, ell], (0, 50), 0.5, 0.5)
    hulls, hull_owner = m.shapes()
    shapes, owner = m.shapes(ObstacleModel.POLYGON)
    assert hull_owner.tolist() == owner.tolist() == [0, 1]
    assert shapes.geoms[0].equals(ring.footprint) and shapes.geoms[1].equals(ell.footprint)
    assert m.shapes(ObstacleModel.POLYGON)[0] is shapes  # built once
    # In the ring's hole and in the ell's inner corner: blocked only by the convex covers.
    points = np.array([[5, 5], [24, 4], [3.2, 5], [5, 11]])
    assert m.vertical_blocked(points, 0, 30).tolist() == [True, True, True, False]
    exact = m.vertical_blocked(points, 0, 30, ObstacleModel.POLYGON)
    assert exact.tolist() == [False, False, True, False]   # 0.2 from the hole's rim: blocked
    assert m.vertical_blockers(points, 0, 30, ObstacleModel.POLYGON).tolist() == [-1, -1, 0, -1]


@pytest.mark.parametrize("obstacle_model", list(ObstacleModel))
def test_cores_are_the_footprints_unless_a_prism_has_one(obstacle_model):
    plain = PrismModel([Prism(shapely.box(0, 0, 4, 4), 0, 10)], (0, 50), 0.5)
    assert not plain.has_cores
    assert plain.cores(obstacle_model)[0] is plain.shapes(obstacle_model)[0]
    level = plain.level_environment((0,))
    assert plain.level_cores((0,), obstacle_model) is level.reference_obstacles(obstacle_model)
    cored = PrismModel([Prism(shapely.box(0, 0, 4, 4), 0, 10),
                        Prism(shapely.box(10, 0, 16, 6), 0, 10, core=shapely.box(11, 1, 15, 5))],
                       (0, 50), 0.5)
    cores, owners = cored.cores(obstacle_model)
    assert cored.has_cores and owners.tolist() == [0, 1]
    assert shapely.normalize(cores.geoms[1]).equals(shapely.box(11, 1, 15, 5))
    local = cored.level_cores((1, 0), obstacle_model)  # numbered as the level numbers them
    origin = cored.level_environment((1, 0)).origin
    assert list(local.sources) == [(1,), (0,)]
    assert shapely.equals(shapely.transform(local.geoms[1], lambda xy: xy + origin),
                          shapely.box(11, 1, 15, 5))
