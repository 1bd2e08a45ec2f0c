"""Prism: heights checked at construction, footprints when a 3-D environment is built."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from igpath import Environment3D, InvalidInputError, Prism
from igpath.threed.prism import as_prisms

SQUARE = [(0, 0), (1, 0), (1, 1), (0, 1)]


def test_defaults_are_ground_to_unlimited():
    p = Prism(SQUARE)
    assert p.bottom == -math.inf and p.top == math.inf
    assert Prism(SQUARE, 0, np.float32(12)).top == 12.0


@pytest.mark.parametrize("bottom, top, reason", [
    (10, 10, r"prism: bottom \(10\) must be below top \(10\)"),
    (12, 5, r"bottom \(12\) must be below top \(5\)"),
    (math.nan, 5, "prism: bottom: must be a number, got nan"),
    (0, math.nan, "prism: top: must be a number, got nan"),
    (True, 5, "prism: bottom: expected a number"),
    ("0", 5, "prism: bottom: expected a number"),
    (math.inf, math.inf, "must be below"),
    (0, 1e300, "within"),
])
def test_bad_heights(bottom, top, reason):
    with pytest.raises(InvalidInputError, match=reason):
        Prism(SQUARE, bottom, top)


def test_triples_are_named_by_index():
    with pytest.raises(InvalidInputError, match=r"^prism 1: bottom \(5\) must be below top \(2\)"):
        as_prisms([Prism(SQUARE), (SQUARE, 5, 2)])


@pytest.mark.parametrize("footprint, reason", [
    ([(0, 0), (1, 1), (2, 2)], "prism 0: footprint: zero area"),
    ([(0, 0), (1, math.nan), (2, 0)], "prism 0: footprint: vertex 1 is not finite"),
    (shapely.LineString([(0, 0), (1, 1)]), "prism 0: footprint: a LineString is not a polygon"),
    ("abc", "prism 0: footprint"),
])
def test_bad_footprints_name_the_prism(footprint, reason):
    with pytest.raises(InvalidInputError, match=reason):
        Environment3D([Prism(footprint, 0, 5)])


def test_footprints_as_the_2d_api_takes_them():
    shapes = [SQUARE, np.array(SQUARE) + 3, shapely.box(6, 0, 7, 1),
              shapely.MultiPolygon([shapely.box(9, 0, 10, 1), shapely.box(12, 0, 13, 1)])]
    prisms = as_prisms([Prism(s, 0, 5) for s in shapes])
    assert len(prisms) == 4
    # A plain obstacle is a prism of unlimited height; a tuple of three points is a triangle.
    assert as_prisms([SQUARE])[0].top == math.inf
    triangle = as_prisms([((0, 0), (4, 0), (0, 4))])[0]
    assert triangle.bottom == -math.inf


@pytest.mark.parametrize("core, reason", [
    (shapely.box(0.5, 0.5, 2, 2), "prism 0: core must lie within the footprint"),
    ([(0, 0), (1, 1), (2, 2)], "prism 0: core: zero area"),
    ("abc", "prism 0: core"),
])
def test_bad_cores_name_the_prism(core, reason):
    with pytest.raises(InvalidInputError, match=reason):
        as_prisms([Prism(SQUARE, 0, 5, core=core)])


def test_a_core_within_the_footprint_is_kept():
    prism = as_prisms([Prism(SQUARE, 0, 5, core=shapely.box(0.25, 0.25, 0.75, 0.75))])[0]
    assert prism.core.equals(shapely.box(0.25, 0.25, 0.75, 0.75))
