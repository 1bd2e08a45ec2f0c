"""A local metric frame for a geographic scenario: azimuthal equidistant, centred on it.

Why azimuthal equidistant (AEQD): distances and azimuths *from the centre* are exact, and the
only distortion is a stretch across the radial direction that grows with the distance ρ from
the centre, as (ρ/R) / sin(ρ/R) on a sphere of radius R: 1 + 4e-7 at 10 km, 1 + 4e-5 at
100 km, 1 + 2.6e-4 at 250 km (the largest radius igpath accepts, a scenario 500 km across).
Map distances are therefore never *shorter* than true ones by more than that factor, and
:meth:`LocalProjection.max_scale` measures it (on the WGS 84 ellipsoid) so the clearance can
be grown to make up for it. Unlike UTM there is no zone to choose and no zone edge to fall
off, and unlike a tangent plane the round trip is exact to machine precision.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

__all__ = ["LocalProjection", "MAX_RADIUS_M"]

#: The largest distance from the centre igpath projects (a scenario up to 500 km across).
MAX_RADIUS_M = 250_000.0

_WGS84 = "EPSG:4326"


class LocalProjection:
    """An azimuthal equidistant projection on WGS 84 centred at (``lon0``, ``lat0``).

    Coordinates are always (lon, lat) in degrees and (x, y) = (east, north) in metres
    (``always_xy=True``), the GeoJSON order.

    Parameters
    ----------
    lon0, lat0 : float
        The centre, degrees.

    Examples
    --------
    >>> proj = LocalProjection(-0.4543, 51.4700)
    >>> xy = proj.forward([[-0.4543, 51.4700], [-0.4400, 51.4700]])
    >>> xy[0].tolist(), round(float(xy[1, 0]), 1)
    ([0.0, 0.0], 993.7)
    >>> bool(np.allclose(proj.inverse(xy), [[-0.4543, 51.47], [-0.44, 51.47]], atol=1e-12))
    True
    """

    def __init__(self, lon0: float, lat0: float) -> None:
        from pyproj import CRS, Geod, Transformer

        self.lon0 = float(lon0)
        self.lat0 = float(lat0)
        self._proj4 = (f"+proj=aeqd +lat_0={self.lat0!r} +lon_0={self.lon0!r} +datum=WGS84 "
                       "+units=m +no_defs")
        self.crs = CRS.from_proj4(self._proj4)
        self._transformer = Transformer.from_crs(_WGS84, self.crs, always_xy=True)
        self.geod = Geod(ellps="WGS84")

    @classmethod
    def around(cls, lonlat: Any) -> LocalProjection:
        """Return the projection centred on the bounding box of ``lonlat`` points.

        Parameters
        ----------
        lonlat : array_like
            Shape (N, 2), degrees; the caller has checked they do not straddle the
            antimeridian.

        Returns
        -------
        LocalProjection
        """
        pts = np.asarray(lonlat, dtype=np.float64).reshape(-1, 2)
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        centre = (lo + hi) / 2
        return cls(float(centre[0]), float(centre[1]))

    @property
    def proj4(self) -> str:
        """The PROJ string of the projection."""
        return self._proj4

    def forward(self, lonlat: Any) -> np.ndarray:
        """Project (lon, lat) degrees to (x, y) metres.

        Parameters
        ----------
        lonlat : array_like
            Shape (N, 2) or (2,).

        Returns
        -------
        numpy.ndarray
            The same shape, metres east and north of the centre.
        """
        pts = np.asarray(lonlat, dtype=np.float64)
        flat = pts.reshape(-1, 2)
        x, y = self._transform(flat)
        return np.column_stack([x, y]).reshape(pts.shape)

    def inverse(self, xy: Any) -> np.ndarray:
        """Project (x, y) metres back to (lon, lat) degrees (the inverse of :meth:`forward`).

        Parameters
        ----------
        xy : array_like
            Shape (N, 2) or (2,).

        Returns
        -------
        numpy.ndarray
            The same shape, degrees.
        """
        pts = np.asarray(xy, dtype=np.float64)
        flat = pts.reshape(-1, 2)
        lon, lat = self._transform(flat, direction="INVERSE")
        return np.column_stack([lon, lat]).reshape(pts.shape)

    def _transform(self, flat: np.ndarray, **kwargs: Any) -> tuple[Any, Any]:
        if len(flat) == 1:  # pyproj takes a one-element array for a scalar, with a warning
            a, b = self._transformer.transform(float(flat[0, 0]), float(flat[0, 1]), **kwargs)
            return np.array([a]), np.array([b])
        return self._transformer.transform(flat[:, 0], flat[:, 1], **kwargs)

    def distance_from_centre(self, lonlat: Any) -> np.ndarray:
        """Return the geodesic distance (metres) of each point from the centre.

        Parameters
        ----------
        lonlat : array_like
            Shape (N, 2).

        Returns
        -------
        numpy.ndarray
            Shape (N,).
        """
        pts = np.asarray(lonlat, dtype=np.float64).reshape(-1, 2)
        n = len(pts)
        if n == 1:  # pyproj takes a one-element array for a scalar, with a NumPy warning
            _, _, d = self.geod.inv(self.lon0, self.lat0, float(pts[0, 0]), float(pts[0, 1]))
            return np.array([d], dtype=np.float64)
        _, _, dist = self.geod.inv(np.full(n, self.lon0), np.full(n, self.lat0),
                                   pts[:, 0], pts[:, 1])
        return np.asarray(dist, dtype=np.float64)

    def max_scale(self, radius_m: float, azimuths: int = 72) -> float:
        """Return the largest scale factor of the projection within ``radius_m`` of the centre.

        The scale grows with the distance from the centre, so it is sampled on the circle of
        that radius (``azimuths`` directions) and the largest Tissot semi-axis is taken, with
        a relative margin of 1e-9 for the sampling.

        Parameters
        ----------
        radius_m : float
            Metres, at most :data:`MAX_RADIUS_M` plus some.
        azimuths : int
            Directions sampled.

        Returns
        -------
        float
            A factor >= 1: map distance / true distance never exceeds it in that disc.
        """
        if radius_m <= 0:
            return 1.0
        az = np.linspace(0.0, 360.0, azimuths, endpoint=False)
        lon, lat, _ = self.geod.fwd(np.full(azimuths, self.lon0), np.full(azimuths, self.lat0),
                                    az, np.full(azimuths, float(radius_m)))
        from pyproj import Proj

        factors = Proj(self.crs).get_factors(np.asarray(lon), np.asarray(lat))
        scale = float(np.max(factors.tissot_semimajor))
        return max(1.0, scale) * (1.0 + 1e-9)

    def to_dict(self) -> dict[str, Any]:
        """Return the projection as JSON-ready data (centre and PROJ string)."""
        return {"lon0": self.lon0, "lat0": self.lat0, "proj": self.proj4}

    def __repr__(self) -> str:
        return f"LocalProjection(lon0={self.lon0!r}, lat0={self.lat0!r})"

    def geodesic_points(self, a: Sequence[float], b: Sequence[float], n: int) -> np.ndarray:
        """Return ``n`` points strictly between ``a`` and ``b`` (lon, lat) on their geodesic.

        Parameters
        ----------
        a, b : sequence of float
            End points, degrees.
        n : int
            How many interior points.

        Returns
        -------
        numpy.ndarray
            Shape (n, 2).
        """
        if n <= 0:
            return np.empty((0, 2))
        pts = self.geod.npts(float(a[0]), float(a[1]), float(b[0]), float(b[1]), n)
        return np.asarray(pts, dtype=np.float64).reshape(-1, 2)
