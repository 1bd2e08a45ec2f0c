import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pyproj import Geod

from igpath.io.projection import MAX_RADIUS_M, LocalProjection

GEOD = Geod(ellps="WGS84")

centres = st.tuples(st.floats(-179.0, 179.0), st.floats(-84.0, 84.0))


def _points_around(lon0, lat0, n, radius, seed):
    rng = np.random.default_rng(seed)
    az = rng.uniform(0, 360, n)
    dist = rng.uniform(0, radius, n)
    lon, lat, _ = GEOD.fwd(np.full(n, lon0), np.full(n, lat0), az, dist)
    return np.column_stack([lon, lat])


@settings(max_examples=40, deadline=None)
@given(centres, st.integers(0, 2**32 - 1))
def test_round_trip_within_1e_7_degrees(centre, seed):
    proj = LocalProjection(*centre)
    pts = _points_around(*centre, 50, MAX_RADIUS_M, seed)
    back = proj.inverse(proj.forward(pts))
    assert np.abs(back - pts).max() < 1e-7


def test_centre_is_origin_and_single_points_keep_shape():
    proj = LocalProjection(12.5, 41.9)
    assert proj.forward([12.5, 41.9]).tolist() == [0.0, 0.0]
    assert proj.forward([12.6, 41.9]).shape == (2,)
    assert proj.inverse([0.0, 0.0]) == pytest.approx([12.5, 41.9], abs=1e-12)


@settings(max_examples=20, deadline=None)
@given(centres, st.integers(0, 2**32 - 1))
def test_distance_from_centre_is_exact(centre, seed):
    # The defining property of the azimuthal equidistant projection. PROJ's ellipsoidal
    # series hold it to ~0.1 mm at 250 km at most centres, but to ~1 mm at 30 km for a
    # centre within ~1e-8 degrees of the equator (seen at centre (0, 9.6e-9)).
    proj = LocalProjection(*centre)
    pts = _points_around(*centre, 30, MAX_RADIUS_M, seed)
    xy = proj.forward(pts)
    np.testing.assert_allclose(np.hypot(xy[:, 0], xy[:, 1]), proj.distance_from_centre(pts),
                               rtol=1e-7, atol=1e-6)


@settings(max_examples=20, deadline=None)
@given(centres, st.integers(0, 2**32 - 1))
def test_max_scale_bounds_map_over_true_distance(centre, seed):
    proj = LocalProjection(*centre)
    radius = 200_000.0
    a = _points_around(*centre, 200, radius, seed)
    b = _points_around(*centre, 200, radius, seed + 1)
    _, _, true = GEOD.inv(a[:, 0], a[:, 1], b[:, 0], b[:, 1])
    mapped = np.linalg.norm(proj.forward(a) - proj.forward(b), axis=1)
    keep = true > 1.0
    assert (mapped[keep] / true[keep]).max() <= proj.max_scale(radius)


def test_max_scale_matches_the_spherical_formula():
    proj = LocalProjection(0.0, 45.0)
    theta = MAX_RADIUS_M / 6_371_000.0
    assert proj.max_scale(MAX_RADIUS_M) == pytest.approx(theta / np.sin(theta), rel=1e-5)
    assert proj.max_scale(0.0) == 1.0
    assert proj.max_scale(10_000.0) < proj.max_scale(100_000.0)


def test_around_centres_the_bounding_box():
    proj = LocalProjection.around([[10.0, 50.0], [10.2, 50.4], [10.1, 50.1]])
    assert (proj.lon0, proj.lat0) == pytest.approx((10.1, 50.2))
    assert "+proj=aeqd" in proj.proj4 and proj.to_dict()["lat0"] == proj.lat0


def test_geodesic_points_lie_on_the_geodesic():
    proj = LocalProjection(0.0, 0.0)
    a, b = (0.0, 0.0), (1.0, 1.0)
    pts = proj.geodesic_points(a, b, 5)
    _, _, total = GEOD.inv(*a, *b)
    _, _, d1 = GEOD.inv(np.full(5, a[0]), np.full(5, a[1]), pts[:, 0], pts[:, 1])
    _, _, d2 = GEOD.inv(pts[:, 0], pts[:, 1], np.full(5, b[0]), np.full(5, b[1]))
    np.testing.assert_allclose(d1 + d2, total, rtol=1e-12)
    assert proj.geodesic_points(a, b, 0).shape == (0, 2)
