import numpy as np
import pytest
import shapely
from pyproj import Geod

from igpath.io.geolegs import split_legs
from igpath.io.geomodel import EDGE_ALLOWANCE_M
from igpath.io.projection import LocalProjection

GEOD = Geod(ellps="WGS84")


def _stray(projection, a, b):
    """Largest map distance of the a-b geodesic (pyproj, 50 samples) from the segment a-b."""
    lon_a, lat_a = projection.inverse(a[None, :])[0]
    lon_b, lat_b = projection.inverse(b[None, :])[0]
    inner = np.array(GEOD.npts(lon_a, lat_a, lon_b, lat_b, 50))
    return float(shapely.distance(shapely.points(projection.forward(inner)),
                                  shapely.linestrings([a, b])).max())


@pytest.mark.parametrize("centre", [(0.0, 0.0), (10.0, 60.0), (-120.0, -45.0)])
def test_long_legs_are_split_on_their_segment_until_geodesics_stay_close(centre):
    projection = LocalProjection.around(np.array([centre]))
    path = np.array([[-180e3, -20e3], [150e3, 90e3], [160e3, 90e3]])
    split = split_legs(projection, path)
    # the given waypoints are kept exactly, in order; new ones lie on their leg
    kept = [int(np.flatnonzero((split == p).all(axis=1))[0]) for p in path]
    assert kept == sorted(kept) and kept[0] == 0 and kept[-1] == len(split) - 1
    assert len(split) > len(path)
    first = split[kept[0]:kept[1] + 1]
    assert shapely.distance(shapely.points(first), shapely.linestrings(path[:2])).max() < 1e-6
    for a, b in zip(split[:-1], split[1:], strict=True):
        assert _stray(projection, a, b) <= EDGE_ALLOWANCE_M / 2 + 1e-4


def test_short_legs_are_left_alone():
    projection = LocalProjection.around(np.array([[5.0, 50.0]]))
    path = np.array([[0.0, 0.0], [90.0, 0.0], [90.0, 40.0]])
    np.testing.assert_array_equal(split_legs(projection, path), path)
