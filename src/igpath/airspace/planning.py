"""Plan a flight through published airspace: the selection's avoided volumes as 3-D zones.

:class:`AirspaceEnvironment` joins the pieces: the zones of an ED-269 / ED-318 file are
decided for one flight by :func:`~igpath.airspace.select_zones` (time, authorisations,
restriction, altitude), and every avoided volume becomes a geographic zone between its floor
and ceiling (metres above home) for :class:`~igpath.threed.geo.GeoEnvironment3D`, which
prepares them exactly as plain GeoJSON zones are prepared (projection, edge bows, the
projection's stretch added to the clearance) and checks the route geodesically per altitude.

The volume's limits follow :meth:`~igpath.airspace.AvoidedVolume.prism_args`: a floor at or
below home's ground reaches the ground (nothing flies beneath it), a ceiling may be
unlimited. A circle's footprint is the polygon that contains it.

The flight band is ``band`` when given, else from the ground to the cruise ``altitude``: the
flight keeps at or below its cruise altitude, so it may fly under a zone but not climb over
one (give ``band`` for that). The selection uses the vertical clearance β as its margin, so
"ignored for its altitude" and "not blocking the planner" are one and the same decision.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from datetime import datetime
from typing import Any

from ..io.geojson import GeoScenario, NoFlyZone
from ..options import WorkspaceOptions, convert_field
from ..threed.geo import DEFAULT_ALTITUDE_M, GeoEnvironment3D
from ..threed.prism import as_altitude
from .circles import DEFAULT_TOLERANCE_M
from .selection import Decision, Selection, select_zones
from .zones import GeoZone

__all__ = ["AirspaceZone", "AirspaceEnvironment", "selection_scenario"]


@dataclass(frozen=True, eq=False)
class AirspaceZone(NoFlyZone):
    """A no-fly zone made from one avoided volume; messages name the published zone.

    Attributes
    ----------
    decision : Decision or None
        The selection's decision for the volume it comes from.
    """

    decision: Decision | None = None

    @property
    def label(self) -> str:
        """``feature 0 (EXA0001 'Example prison')`` (with ``volume k`` for a zone of several)."""
        return self.decision.label if self.decision is not None else super().label


def selection_scenario(selection: Selection, *,
                       tolerance_m: float = DEFAULT_TOLERANCE_M) -> GeoScenario:
    """Return the avoided volumes of a selection as zones between their limits.

    Parameters
    ----------
    selection : Selection
        From :func:`~igpath.airspace.select_zones`.
    tolerance_m : float
        How far (metres) a circle's polygon may reach beyond the circle.

    Returns
    -------
    GeoScenario
        One :class:`AirspaceZone` per avoided volume, in file order, with ``lower_m`` (only
        for a floor above the ground) and ``upper_m`` (only for a finite ceiling).

    Examples
    --------
    >>> from igpath.airspace import parse_ed269, select_zones
    >>> vol = {"uomDimensions": "M", "lowerLimit": 0, "upperLimit": 120,
    ...        "lowerVerticalReference": "AGL", "upperVerticalReference": "AGL",
    ...        "horizontalProjection": {"type": "Circle", "center": [-0.45, 51.47],
    ...                                 "radius": 200}}
    >>> zf = parse_ed269({"features": [{"identifier": "R1", "restriction": "PROHIBITED",
    ...                                 "geometry": [vol]}]})
    >>> sc = selection_scenario(select_zones(zf.zones, band=(0, 40)))
    >>> sc.zones[0].label, sc.zones[0].properties["upper_m"], "lower_m" in sc.zones[0].properties
    ('feature 0 (R1)', 120.0, False)
    """
    zones = []
    for k, volume in enumerate(selection.avoided_volumes(tolerance_m)):
        source = volume.decision.zone
        props: dict[str, Any] = {"identifier": source.identifier,
                                 "restriction": source.restriction.value,
                                 "reason": volume.decision.reason}
        if volume.bottom_m > 0.0:
            props["lower_m"] = float(volume.bottom_m)
        if math.isfinite(volume.top_m):
            props["upper_m"] = float(volume.top_m)
        zones.append(AirspaceZone(k, [volume.rings[0]], name=source.name, properties=props,
                                  holes=[list(volume.rings[1:])], decision=volume.decision))
    return GeoScenario(zones)


class AirspaceEnvironment(GeoEnvironment3D):
    """Published zones decided for one flight and prepared for 3-D planning.

    Parameters
    ----------
    zones : iterable of GeoZone
        As read by :func:`~igpath.airspace.read_zones` (``.zones``).
    clearance : float
        Horizontal clearance α, metres.
    start, goal : array_like
        (lon, lat) degrees.
    at : datetime, optional
        Time of flight (aware); without it every zone that could be active is avoided.
    authorised : iterable of str
        Identifiers of zones the flight may enter.
    home_amsl_m : float, optional
        Home's altitude above mean sea level (places AMSL limits; without it they are taken
        conservatively and the selection's notes say so).
    altitude : float
        Both ends' altitude above home (the cruise altitude), metres.
    start_altitude, goal_altitude : float, optional
        One end's own altitude above home, overriding ``altitude``.
    band : (float, float), optional
        The flight band above home; default from the ground to the highest end
        (``altitude``, unless ``start_altitude`` or ``goal_altitude`` is higher).
    vertical_clearance : float, optional
        β, metres; default the clearance.
    model : {"polygon", "hull"}
        The zones' shapes flown: ``polygon`` (default), their exact shapes (concave, holes
        free); ``hull``, their convex covers (the paper's model).
    extent : array_like, optional
        More (lon, lat) points the projection must hold (the ends of later
        :meth:`~igpath.threed.geo.GeoEnvironment3D.for_ends` calls).

    Attributes
    ----------
    selection : Selection
        Every volume's decision (avoided or ignored, and why).

    Raises
    ------
    InvalidInputError
        On a bad time, band, altitude or home altitude, a start or goal inside an avoided
        zone (naming it) or within its clearance, or the errors of
        :class:`~igpath.threed.geo.GeoEnvironment3D`.
    """

    def __init__(self, zones: Iterable[GeoZone], clearance: float, *, start: Any, goal: Any,
                 at: datetime | None = None, authorised: Iterable[str] = (),
                 home_amsl_m: float | None = None, altitude: float = DEFAULT_ALTITUDE_M,
                 band: Any = None, vertical_clearance: float | None = None,
                 model: Any = "polygon", start_altitude: float | None = None,
                 goal_altitude: float | None = None, extent: Any = None) -> None:
        alpha = convert_field(WorkspaceOptions, "clearance", clearance)
        cruise = as_altitude(altitude, "altitude", allow_inf=False)
        beta = alpha if vertical_clearance is None else as_altitude(
            vertical_clearance, "vertical clearance", allow_inf=False)
        ends = [as_altitude(z, f"{role} altitude", allow_inf=False)
                for role, z in (("start", start_altitude), ("goal", goal_altitude))
                if z is not None]
        flight_band = (0.0, max([cruise, *ends])) if band is None else band
        self.selection = select_zones(zones, at=at, authorised=authorised,
                                      home_amsl_m=home_amsl_m, band=flight_band,
                                      vertical_margin_m=max(beta, 0.0))
        scenario = selection_scenario(self.selection)
        super().__init__(scenario, alpha, start=start, goal=goal, altitude=cruise,
                         start_altitude=start_altitude, goal_altitude=goal_altitude,
                         band=self.selection.band, vertical_clearance=beta, model=model,
                         extent=extent)
