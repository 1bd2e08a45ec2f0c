"""Read geographic scenarios: a GeoJSON FeatureCollection of no-fly zones, start and goal.

The format is RFC 7946: positions are ``[lon, lat]`` (an altitude, if present, is ignored),
rings are closed, either winding is accepted. Features are read as:

- ``Polygon`` / ``MultiPolygon``: a no-fly zone. The optional property ``clearance_m``
  (metres, >= 0) overrides the global clearance for that zone; ``name`` labels it. Holes
  are ignored: igpath flies around a zone's convex cover (the paper's model), never into it.
- ``Point`` with property ``"role": "start"`` or ``"goal"``: an end point.
- ``LineString`` with ``"role": "route"``: ignored, so a route igpath wrote reads back.

Anything else is an error, and so is a zone that crosses the antimeridian or reaches a
pole, or a scenario more than 250 km from its centre (see :mod:`igpath.io.projection`).
Every error is an :class:`~igpath.InvalidInputError` naming the feature index and why.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely

from ..errors import InvalidInputError
from ..geometry.coercion import as_point
from ..options import WorkspaceOptions, convert_field
from .projection import MAX_RADIUS_M, LocalProjection
from .scenario_json import parse_json, read_text

__all__ = [
    "NoFlyZone",
    "GeoScenario",
    "read_geojson",
    "parse_geojson",
    "parse_lonlat",
    "as_lonlat",
    "as_lonlat_points",
    "check_extent",
    "lonlat_position",
    "is_finite_number",
    "check_zone_ring",
]

_ZONE_TYPES = ("Polygon", "MultiPolygon")
_ROLES = ("start", "goal")


@dataclass(frozen=True, eq=False)
class NoFlyZone:
    """One no-fly zone as read: its feature index, name, clearance and lon/lat polygons.

    Attributes
    ----------
    feature : int
        Index of the feature in the FeatureCollection.
    rings : list of numpy.ndarray
        Exterior rings, one per polygon (several for a MultiPolygon), (lon, lat) degrees,
        shape (N, 2), without the repeated closing position.
    clearance_m : float or None
        The zone's own clearance in metres, or None for the global one.
    name : str
        The ``name`` property, if any.
    properties : dict
        All the feature's properties (written back out by the GeoJSON writer).
    holes : list of list of numpy.ndarray
        Interior rings per polygon, kept only so the zone can be written back unchanged.
    """

    feature: int
    rings: list[np.ndarray]
    clearance_m: float | None = None
    name: str = ""
    properties: dict[str, Any] = field(default_factory=dict)
    holes: list[list[np.ndarray]] = field(default_factory=list)

    @property
    def label(self) -> str:
        """``feature 3 ('Runway 09L')`` — how messages name the zone."""
        return f"feature {self.feature}" + (f" ({self.name!r})" if self.name else "")

    def to_geometry(self) -> dict[str, Any]:
        """Return the zone as a GeoJSON geometry (closed rings, holes kept)."""
        polys = []
        for k, ring in enumerate(self.rings):
            holes = self.holes[k] if k < len(self.holes) else []
            polys.append([_closed(ring)] + [_closed(h) for h in holes])
        if len(polys) == 1:
            return {"type": "Polygon", "coordinates": polys[0]}
        return {"type": "MultiPolygon", "coordinates": polys}


def _closed(ring: np.ndarray) -> list[list[float]]:
    return np.vstack([ring, ring[:1]]).tolist()


@dataclass
class GeoScenario:
    """No-fly zones with an optional start and goal, in lon/lat degrees.

    Attributes
    ----------
    zones : list of NoFlyZone
        The zones, in feature order.
    start, goal : numpy.ndarray or None
        (lon, lat) degrees, if a ``role`` Point gave them.
    start_feature, goal_feature : int or None
        The feature index each came from.
    name : str
        The collection's ``name`` member, if any.
    """

    zones: list[NoFlyZone]
    start: np.ndarray | None = None
    goal: np.ndarray | None = None
    start_feature: int | None = None
    goal_feature: int | None = None
    name: str = ""

    def all_points(self) -> np.ndarray:
        """Every zone vertex and end point, (lon, lat), shape (N, 2)."""
        parts = [r for z in self.zones for r in z.rings]
        parts += [p[None, :] for p in (self.start, self.goal) if p is not None]
        return np.concatenate(parts) if parts else np.empty((0, 2))


def read_geojson(path: str | os.PathLike[str]) -> GeoScenario:
    """Read a GeoJSON FeatureCollection of no-fly zones (and optionally start and goal).

    Parameters
    ----------
    path : path-like
        The file.

    Returns
    -------
    GeoScenario

    Raises
    ------
    InvalidInputError
        If the file is missing, not JSON, or not a valid scenario; the message names the
        file, the feature index and the problem.
    """
    data = parse_json(read_text(path), str(path))
    try:
        return parse_geojson(data)
    except InvalidInputError as exc:
        raise InvalidInputError(f"{path}: {exc}") from None


def parse_geojson(data: Any) -> GeoScenario:
    """Validate decoded GeoJSON (see the module docstring for what is accepted).

    Parameters
    ----------
    data : dict
        A decoded FeatureCollection.

    Returns
    -------
    GeoScenario

    Raises
    ------
    InvalidInputError
        Naming the feature index and the problem.

    Examples
    --------
    >>> sc = parse_geojson({"type": "FeatureCollection", "features": [
    ...     {"type": "Feature", "properties": {"clearance_m": 50},
    ...      "geometry": {"type": "Polygon",
    ...                   "coordinates": [[[0, 0], [0.01, 0], [0.01, 0.01], [0, 0]]]}},
    ...     {"type": "Feature", "properties": {"role": "start"},
    ...      "geometry": {"type": "Point", "coordinates": [-0.01, 0.005]}}]})
    >>> len(sc.zones), sc.zones[0].clearance_m, sc.start.tolist(), sc.goal
    (1, 50.0, [-0.01, 0.005], None)
    """
    if not isinstance(data, Mapping):
        raise InvalidInputError(f"GeoJSON: expected a FeatureCollection object, got {_kind(data)}")
    if data.get("type") != "FeatureCollection":
        raise InvalidInputError(
            f"GeoJSON: expected type 'FeatureCollection', got {data.get('type')!r}")
    features = data.get("features")
    if not isinstance(features, list):
        raise InvalidInputError(f"GeoJSON: 'features' must be a list, got {_kind(features)}")
    name = data.get("name", "")
    scenario = GeoScenario([], name=name if isinstance(name, str) else "")
    for index, feature in enumerate(features):
        _read_feature(index, feature, scenario)
    return scenario


def _kind(value: Any) -> str:
    return "null" if value is None else type(value).__name__


def _read_feature(index: int, feature: Any, scenario: GeoScenario) -> None:
    what = f"feature {index}"
    if not isinstance(feature, Mapping):
        raise InvalidInputError(f"{what}: expected a Feature object, got {_kind(feature)}")
    if feature.get("type") != "Feature":
        raise InvalidInputError(f"{what}: expected type 'Feature', got {feature.get('type')!r}")
    props = feature.get("properties")
    if props is None:
        props = {}
    if not isinstance(props, Mapping):
        raise InvalidInputError(
            f"{what}: 'properties' must be an object or null, got {_kind(props)}")
    label = props.get("name", "")
    if isinstance(label, str) and label:
        what = f"{what} ({label!r})"
    if "geometry" not in feature:
        raise InvalidInputError(f"{what}: missing 'geometry'")
    geometry = feature["geometry"]
    if geometry is None:
        raise InvalidInputError(f"{what}: geometry is null (an unlocated feature cannot be a zone)")
    if not isinstance(geometry, Mapping):
        raise InvalidInputError(f"{what}: 'geometry' must be an object, got {_kind(geometry)}")
    gtype = geometry.get("type")
    if "coordinates" not in geometry and gtype != "GeometryCollection":
        raise InvalidInputError(f"{what}: {gtype or 'geometry'} has no 'coordinates'")
    coords = geometry.get("coordinates")
    if gtype in _ZONE_TYPES:
        scenario.zones.append(_read_zone(index, what, gtype, coords, props))
    else:
        _read_marker(index, what, gtype, coords, props.get("role"), scenario)


def _read_marker(index: int, what: str, gtype: Any, coords: Any, role: Any,
                 scenario: GeoScenario) -> None:
    """Read a feature that is not a zone: a start or goal Point, or an ignored route line."""
    if gtype == "Point":
        if role not in _ROLES:
            raise InvalidInputError(
                f"{what}: a Point needs property role 'start' or 'goal', got {role!r}")
        point = lonlat_position(coords, f"{what}: coordinates")
        previous = getattr(scenario, f"{role}_feature")
        if previous is not None:
            raise InvalidInputError(f"{what}: a second {role} point (feature {previous} is one)")
        setattr(scenario, role, point)
        setattr(scenario, f"{role}_feature", index)
    elif gtype == "LineString":
        if role != "route":
            raise InvalidInputError(
                f"{what}: a LineString is not a no-fly zone (only role 'route' lines are "
                f"accepted, and ignored), got role {role!r}")
        _positions(coords, f"{what}: coordinates", minimum=2)  # still must be well formed
    else:
        raise InvalidInputError(
            f"{what}: unsupported geometry type {gtype!r} (expected Polygon, MultiPolygon, "
            "Point or LineString)")


def _read_zone(index: int, what: str, gtype: str, coords: Any,
               props: Mapping[str, Any]) -> NoFlyZone:
    clearance = props.get("clearance_m")
    if clearance is not None:
        clearance = convert_field(WorkspaceOptions, "clearance", clearance,
                                  label=f"{what}: clearance_m")
    if gtype == "Polygon":
        polygons = [_polygon(coords, f"{what}: coordinates")]
    else:
        if not isinstance(coords, list) or not coords:
            raise InvalidInputError(
                f"{what}: MultiPolygon coordinates must be a non-empty list of polygons")
        polygons = [_polygon(p, f"{what}: coordinates: polygon {k}") for k, p in enumerate(coords)]
    for k, rings in enumerate(polygons):
        check_zone_ring(rings[0], what if len(polygons) == 1 else f"{what} (polygon {k})")
    name = props.get("name", "")
    return NoFlyZone(index, [p[0] for p in polygons], clearance,
                     name if isinstance(name, str) else "", dict(props),
                     [p[1:] for p in polygons])


def _polygon(coords: Any, what: str) -> list[np.ndarray]:
    if not isinstance(coords, list) or not coords:
        raise InvalidInputError(f"{what}: a Polygon needs a non-empty list of linear rings")
    rings = []
    for r, ring in enumerate(coords):
        pts = _positions(ring, f"{what}: ring {r}", minimum=4)
        if not np.array_equal(pts[0], pts[-1]):
            raise InvalidInputError(
                f"{what}: ring {r} is not closed (first position {pts[0].tolist()} differs "
                f"from last {pts[-1].tolist()})")
        rings.append(pts[:-1])
    return rings


def _positions(coords: Any, what: str, minimum: int) -> np.ndarray:
    if not isinstance(coords, list):
        raise InvalidInputError(f"{what}: expected a list of positions, got {_kind(coords)}")
    if len(coords) < minimum:
        raise InvalidInputError(f"{what}: needs at least {minimum} positions, got {len(coords)}")
    return np.array([lonlat_position(p, f"{what}: position {i}") for i, p in enumerate(coords)])


def lonlat_position(value: Any, what: str) -> np.ndarray:
    """Return a GeoJSON position ``[lon, lat]`` (an altitude is dropped) as a checked array.

    Raises
    ------
    InvalidInputError
        Naming ``what``, if it is not 2 or 3 finite numbers or lies outside ±180 / ±90.
    """
    if not isinstance(value, list) or len(value) not in (2, 3):
        raise InvalidInputError(f"{what}: expected a position [lon, lat] (or [lon, lat, alt]), "
                                f"got {value!r}")
    for v in value:
        if isinstance(v, bool) or not isinstance(v, int | float) or not is_finite_number(v):
            raise InvalidInputError(f"{what}: coordinates must be finite numbers, got {value!r}")
    return _in_range(float(value[0]), float(value[1]), what)


def is_finite_number(v: int | float) -> bool:
    """Return True if a JSON number is finite as a float (a huge int is not)."""
    try:
        return math.isfinite(v)
    except OverflowError:  # an int too large for a float (JSON allows any number of digits)
        return False


def _in_range(lon: float, lat: float, what: str) -> np.ndarray:
    if not -90.0 <= lat <= 90.0:
        raise InvalidInputError(f"{what}: latitude {lat!r} outside ±90 (positions are [lon, lat])")
    if not -180.0 <= lon <= 180.0:
        raise InvalidInputError(f"{what}: longitude {lon!r} outside ±180")
    return np.array([lon, lat])


def check_zone_ring(ring: np.ndarray, what: str) -> None:
    """Refuse rings the local projection cannot hold: across the antimeridian, at a pole."""
    if np.any(np.abs(ring[:, 1]) == 90.0):
        raise InvalidInputError(f"{what}: reaches a pole (latitude ±90); polar zones are not "
                                "supported")
    if np.any(np.abs(ring[:, 0]) == 180.0):
        raise InvalidInputError(f"{what}: touches the antimeridian (longitude ±180); zones "
                                "crossing it are not supported")
    dlon = np.diff(np.vstack([ring, ring[:1]])[:, 0])
    if np.any(np.abs(dlon) > 180.0):
        raise InvalidInputError(f"{what}: crosses the antimeridian (an edge spans more than 180° "
                                "of longitude); zones crossing it are not supported")
    if len(np.unique(ring, axis=0)) < 3:
        raise InvalidInputError(f"{what}: fewer than 3 distinct positions")
    if shapely.Polygon(ring).convex_hull.area == 0.0:
        raise InvalidInputError(f"{what}: zero area (all positions are collinear)")


def parse_lonlat(text: str, what: str) -> np.ndarray:
    """Parse a ``LON,LAT`` command-line point.

    Parameters
    ----------
    text : str
        E.g. ``"-0.4543,51.4700"``.
    what : str
        The option, for messages (``"--start"``).

    Returns
    -------
    numpy.ndarray
        (lon, lat) degrees.

    Examples
    --------
    >>> parse_lonlat("-0.45, 51.47", "--start").tolist()
    [-0.45, 51.47]
    """
    parts = text.split(",")
    if len(parts) != 2:
        raise InvalidInputError(f"{what}: expected LON,LAT, got {text!r}")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise InvalidInputError(f"{what}: expected two numbers LON,LAT, got {text!r}") from None
    return as_lonlat(values, what)


def as_lonlat(value: Any, what: str) -> np.ndarray:
    """Return a (lon, lat) point as a float64 array, checking the ranges.

    Parameters
    ----------
    value : array_like
        (lon, lat) degrees.
    what : str
        How to name it in a message.

    Returns
    -------
    numpy.ndarray
        Shape (2,).

    Raises
    ------
    InvalidInputError
        If it is not two finite numbers, or lat is outside ±90 or lon outside ±180.
    """
    p = as_point(value, what)
    return _in_range(float(p[0]), float(p[1]), what)


def as_lonlat_points(points: Any, what: str) -> np.ndarray:
    """Return (lon, lat) rows as a float64 array of shape (N, 2), checking each point.

    Raises
    ------
    InvalidInputError
        If ``points`` is not N >= 1 rows of two numbers, or a point is out of range (the
        message names ``what`` and the row).
    """
    try:
        rows = list(points)
    except TypeError:
        raise InvalidInputError(f"{what}: expected (lon, lat) rows, got {points!r}") from None
    if not rows:
        raise InvalidInputError(f"{what}: expected (lon, lat) rows, shape (N, 2), got none")
    return np.vstack([as_lonlat(p, f"{what} point {i}") for i, p in enumerate(rows)])


def check_extent(scenario: GeoScenario, extra: Sequence[tuple[str, np.ndarray]] = (), *,
                 endpoints: bool = True) -> LocalProjection:
    """Choose the local projection for a scenario, refusing one it cannot hold accurately.

    Parameters
    ----------
    scenario : GeoScenario
        Zones (and end points).
    extra : sequence of (str, numpy.ndarray)
        More named (lon, lat) points to include (end points given on the command line).
    endpoints : bool
        Include the scenario's own start and goal (False when ``extra`` replaces them).

    Returns
    -------
    LocalProjection
        Centred on the bounding box of every point.

    Raises
    ------
    InvalidInputError
        If the scenario straddles the antimeridian or reaches beyond
        :data:`~igpath.io.projection.MAX_RADIUS_M` from its centre; the message names the
        feature (or point) farthest out.
    """
    named = [(z.label, np.concatenate(z.rings)) for z in scenario.zones]
    if endpoints and scenario.start is not None:
        named.append((f"start (feature {scenario.start_feature})", scenario.start[None, :]))
    if endpoints and scenario.goal is not None:
        named.append((f"goal (feature {scenario.goal_feature})", scenario.goal[None, :]))
    named += [(n, np.asarray(p, float).reshape(-1, 2)) for n, p in extra]
    if not named:
        raise InvalidInputError("GeoJSON: no zones and no end points")
    pts = np.concatenate([p for _, p in named])
    west, east = named[int(np.argmin([p[:, 0].min() for _, p in named]))][0], \
        named[int(np.argmax([p[:, 0].max() for _, p in named]))][0]
    if pts[:, 0].max() - pts[:, 0].min() > 180.0:
        raise InvalidInputError(
            f"scenario straddles the antimeridian ({west} at longitude {pts[:, 0].min():g}, "
            f"{east} at {pts[:, 0].max():g}); not supported")
    projection = LocalProjection.around(pts)
    far = [float(projection.distance_from_centre(p).max()) for _, p in named]
    worst = int(np.argmax(far))
    if far[worst] > MAX_RADIUS_M:
        raise InvalidInputError(
            f"{named[worst][0]}: lies {far[worst] / 1e3:.0f} km from the scenario centre "
            f"({projection.lon0:.5f}, {projection.lat0:.5f}); igpath's local projection holds "
            f"at most {MAX_RADIUS_M / 1e3:.0f} km ({2 * MAX_RADIUS_M / 1e3:.0f} km across)")
    return projection
