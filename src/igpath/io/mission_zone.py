"""A zone as mission and map files show it: footprint, vertical limits, restriction, why."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from ..geometry.coercion import MAX_COORDINATE
from ..options import OptionSpec, convert

__all__ = ["NO_FLY", "MissionZone", "as_mission_zone"]

#: The restriction of a zone read from plain GeoJSON (no restriction given: a no-fly zone).
NO_FLY = "NO_FLY"


_LONGITUDE = OptionSpec("number", minimum=-180.0, maximum=180.0)
_LATITUDE = OptionSpec("number", minimum=-90.0, maximum=90.0)
_RADIUS = OptionSpec("number", minimum=0.0, exclusive_minimum=True, maximum=MAX_COORDINATE)
#: A floor or ceiling: -inf (no floor) and inf (no ceiling) are allowed and become None.
_LIMIT = OptionSpec("number", finite=False)


@dataclass(frozen=True, eq=False)
class MissionZone:
    """A zone as the mission and map files show it.

    Attributes
    ----------
    name : str
        How the zone is labelled ("" when unnamed).
    rings : list of numpy.ndarray
        Exterior rings, (lon, lat) degrees, shape (N, 2), not closed; empty for a circle.
    holes : list of list of numpy.ndarray
        Interior rings per exterior ring (kept for the map and KML; igpath does not fly into
        them with the convex model).
    circle : tuple of float, optional
        ``(lon, lat, radius_m)`` for a circular zone.
    lower_m, upper_m : float, optional
        Vertical limits, metres above home; None (or -inf, inf) for the ground and for no
        ceiling.
    restriction : str
        ``NO_FLY`` for plain GeoJSON zones; ED-269 readers fill PROHIBITED,
        REQ_AUTHORISATION, CONDITIONAL or NO_RESTRICTION.
    avoided : bool
        Whether the route was planned around it (an ignored zone is drawn but not fenced).
    reason : str
        Why it was avoided or ignored, for tooltips ("no-fly zone", "not active at ...").
    feature : int or None
        Index of the source feature, when read from a file.
    properties : dict
        The source feature's properties (written back by the GeoJSON writer).
    """

    name: str = ""
    rings: list[np.ndarray] = field(default_factory=list)
    holes: list[list[np.ndarray]] = field(default_factory=list)
    circle: tuple[float, float, float] | None = None
    lower_m: float | None = None
    upper_m: float | None = None
    restriction: str = NO_FLY
    avoided: bool = True
    reason: str = "no-fly zone"
    feature: int | None = None
    properties: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        what = self.label
        from ..geometry.coercion import as_vertices

        object.__setattr__(self, "rings", [as_vertices(r, f"{what}: ring") for r in self.rings])
        if self.circle is not None:
            lon, lat, radius = self.circle
            circle = (convert(f"{what}: circle longitude", lon, _LONGITUDE),
                      convert(f"{what}: circle latitude", lat, _LATITUDE),
                      convert(f"{what}: circle radius", radius, _RADIUS))
            object.__setattr__(self, "circle", circle)
        elif not self.rings:
            raise InvalidInputError(f"{what}: a zone needs a polygon or a circle")
        for name, unbounded in (("lower_m", -math.inf), ("upper_m", math.inf)):
            value = getattr(self, name)
            if value is not None:
                value = convert(f"{what}: {name}", value, _LIMIT)
                if value == -unbounded:
                    raise InvalidInputError(f"{what}: {name} cannot be {value}")
                value = None if value == unbounded else value
            object.__setattr__(self, name, value)
        if (self.lower_m is not None and self.upper_m is not None
                and self.lower_m >= self.upper_m):
            raise InvalidInputError(f"{what}: lower_m {self.lower_m:g} is not below upper_m "
                                    f"{self.upper_m:g}")

    @property
    def label(self) -> str:
        """How messages name the zone."""
        base = f"feature {self.feature}" if self.feature is not None else "zone"
        return base + (f" ({self.name!r})" if self.name else "")

    def limits_text(self) -> str:
        """``"ground to unlimited"``, ``"50 m to 120 m above home"``..."""
        low = "ground" if self.lower_m is None or self.lower_m <= 0 else f"{self.lower_m:g} m"
        high = "unlimited" if self.upper_m is None else f"{self.upper_m:g} m"
        if low == "ground" and self.upper_m is None:
            return "ground to unlimited"
        return f"{low} to {high} above home"

    def spans(self, low: float, high: float) -> bool:
        """Return True when the zone covers every altitude from ``low`` to ``high`` (metres)."""
        return ((self.lower_m is None or self.lower_m <= low)
                and (self.upper_m is None or self.upper_m >= high))

    def polygon_rings(self, sides: int = 64) -> list[np.ndarray]:
        """Return the footprint as rings; a circle as a polygon that contains it."""
        if self.circle is None:
            return list(self.rings)
        from pyproj import Geod

        lon, lat, radius = self.circle
        # A regular n-gon whose edges touch the circle has its vertices at r / cos(pi / n).
        az = np.linspace(0.0, 360.0, sides, endpoint=False)
        far = radius / math.cos(math.pi / sides)
        lons, lats, _ = Geod(ellps="WGS84").fwd(np.full(sides, lon), np.full(sides, lat), az,
                                                np.full(sides, far))
        return [np.column_stack([lons, lats])[::-1]]  # counter-clockwise


def as_mission_zone(zone: Any) -> MissionZone:
    """Return ``zone`` as a :class:`MissionZone` (a NoFlyZone from a GeoJSON file, or itself).

    Attributes a reader may add to its zones are used when present: ``circle``,
    ``lower_m``/``upper_m`` (else the ``lower_m``/``upper_m`` properties), ``restriction``,
    ``avoided`` and ``reason``. A decision about one volume of a geozone (an object with
    ``zone``, ``volume``, ``avoided``, ``reason``, ``bottom_m`` and ``top_m``, as the airspace
    readers' selection gives) becomes one zone: that volume's polygon or circle between its
    floor and ceiling, with the zone's name, restriction and the decision's reason.

    Parameters
    ----------
    zone : MissionZone, NoFlyZone or a volume decision
        The zone.

    Returns
    -------
    MissionZone
    """
    if isinstance(zone, MissionZone):
        return zone
    if hasattr(zone, "zone") and hasattr(zone, "volume"):
        return _from_volume_decision(zone)
    props: Mapping[str, Any] = getattr(zone, "properties", {}) or {}
    limits = {}
    for name in ("lower_m", "upper_m"):
        value = getattr(zone, name, props.get(name))
        limits[name] = value if isinstance(value, int | float) and not isinstance(
            value, bool) else None
    return MissionZone(
        name=getattr(zone, "name", ""), rings=list(getattr(zone, "rings", [])),
        holes=list(getattr(zone, "holes", [])), circle=getattr(zone, "circle", None),
        restriction=str(getattr(zone, "restriction", None) or NO_FLY),
        avoided=bool(getattr(zone, "avoided", True)),
        reason=str(getattr(zone, "reason", None) or "no-fly zone"),
        feature=getattr(zone, "feature", None), properties=dict(props), **limits)


def _from_volume_decision(decision: Any) -> MissionZone:
    source, volume = decision.zone, decision.volume
    restriction = getattr(source, "restriction", None)
    center = getattr(volume, "center", None)
    if center is not None:
        circle = (float(center[0]), float(center[1]), float(volume.radius_m))
        rings, holes = [], []
    else:
        circle, rings, holes = None, [volume.exterior], [list(getattr(volume, "holes", ()))]
    return MissionZone(
        name=getattr(source, "name", "") or getattr(source, "identifier", ""), rings=rings,
        holes=holes, circle=circle, lower_m=decision.bottom_m, upper_m=decision.top_m,
        restriction=str(getattr(restriction, "value", restriction) or NO_FLY),
        avoided=bool(decision.avoided), reason=str(decision.reason),
        feature=getattr(source, "index", None),
        properties=dict(getattr(source, "properties", {}) or {}))
