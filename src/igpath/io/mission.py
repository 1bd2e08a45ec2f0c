"""A flyable mission: take-off, the route at its altitudes, an end action, and the zones.

This module holds the *model* every mission and map writer shares (the writers themselves are
one module per format in :mod:`igpath.io.formats`):

- :class:`~igpath.io.mission_zone.MissionZone` (re-exported here): a zone as the files show
  it: its footprint (polygons or a circle), its vertical limits, its restriction and whether
  (and why) the route avoided it.
- :class:`GeoMission`: the route in lon/lat with an altitude per waypoint (metres above home),
  the zones and the settings (speed, acceptance radius, end action).
- :func:`mission_items`: the MAVLink items of the mission after home, in order: NAV_TAKEOFF
  at the start to the first altitude, DO_CHANGE_SPEED (when a speed is given), one
  NAV_WAYPOINT per remaining waypoint at its own altitude, then the end action at the goal
  (NAV_LAND, NAV_RETURN_TO_LAUNCH, NAV_LOITER_UNLIM, or nothing). The ``.plan`` and
  ``.waypoints`` writers both write exactly these items.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any, ClassVar

import numpy as np

from ..errors import InvalidInputError
from ..geometry.coercion import MAX_COORDINATE
from ..options import OptionsBase, option
from .mission_zone import NO_FLY, MissionZone, as_mission_zone

__all__ = [
    "EndAction",
    "NO_FLY",
    "MissionZone",
    "GeoMission",
    "MissionItem",
    "mission_items",
    "MissionOptions",
    "check_mission_options",
    "as_mission_zone",
    "MAV_CMD_NAV_WAYPOINT",
    "MAV_CMD_NAV_LOITER_UNLIM",
    "MAV_CMD_NAV_RETURN_TO_LAUNCH",
    "MAV_CMD_NAV_LAND",
    "MAV_CMD_NAV_TAKEOFF",
    "MAV_CMD_DO_CHANGE_SPEED",
    "MAV_FRAME_GLOBAL",
    "MAV_FRAME_GLOBAL_RELATIVE_ALT",
    "MAV_FRAME_MISSION",
]

MAV_CMD_NAV_WAYPOINT = 16
MAV_CMD_NAV_LOITER_UNLIM = 17
MAV_CMD_NAV_RETURN_TO_LAUNCH = 20
MAV_CMD_NAV_LAND = 21
MAV_CMD_NAV_TAKEOFF = 22
MAV_CMD_DO_CHANGE_SPEED = 178
MAV_FRAME_GLOBAL = 0
MAV_FRAME_MISSION = 2
MAV_FRAME_GLOBAL_RELATIVE_ALT = 3


class EndAction(StrEnum):
    """What the aircraft does at the goal.

    ``land`` lands there (NAV_LAND); ``rtl`` returns to launch (NAV_RETURN_TO_LAUNCH: the
    autopilot flies home by its own straight route, which igpath has *not* planned around the
    zones); ``loiter`` circles over the goal until told otherwise (NAV_LOITER_UNLIM); ``none``
    ends the mission over the goal.
    """

    LAND = "land"
    RTL = "rtl"
    LOITER = "loiter"
    NONE = "none"


@dataclass(frozen=True)
class MissionOptions(OptionsBase):
    """The settings of a mission, each declared once (see :mod:`igpath.options`).

    Examples
    --------
    >>> MissionOptions(altitude=45, end="rtl").end
    <EndAction.RTL: 'rtl'>
    """

    owner: ClassVar[str] = "mission"

    altitude: float = option(
        60.0, "number", minimum=0.0, exclusive_minimum=True, maximum=MAX_COORDINATE,
        doc="metres above home for every waypoint of a 2-D route")
    speed: float | None = option(
        None, "number", minimum=0.0, exclusive_minimum=True, maximum=MAX_COORDINATE,
        doc="metres per second; adds a DO_CHANGE_SPEED item")
    acceptance_radius: float = option(
        0.0, "number", minimum=0.0, maximum=MAX_COORDINATE,
        doc="waypoint acceptance radius, metres; 0 leaves it to the autopilot")
    end: EndAction = option(
        EndAction.LAND, "choice", choices=EndAction, doc="what the aircraft does at the goal")
    home_altitude: float = option(
        0.0, "number", minimum=-MAX_COORDINATE, maximum=MAX_COORDINATE,
        doc="home's altitude above mean sea level, metres (0 when unknown)")


def check_mission_options(**values: Any) -> MissionOptions:
    """Check mission settings by name (the CLI calls this before planning).

    Parameters
    ----------
    **values
        Any of :class:`MissionOptions`' fields; the others take their defaults.

    Returns
    -------
    MissionOptions

    Raises
    ------
    InvalidInputError
        On an unknown name (listing the valid ones) or a bad value (naming it).

    Examples
    --------
    >>> check_mission_options(altitude=45, end="rtl").as_dict()["end"]
    'rtl'
    """
    return MissionOptions.from_mapping(values)


@dataclass(frozen=True)
class MissionItem:
    """One MAVLink mission item (after home): ``params`` p1–p7 with p5, p6, p7 = lat, lon, alt.

    A NaN param (the yaw of a waypoint) means "leave it alone"; the ``.plan`` writes it as
    null and the ``.waypoints`` as 0.
    """

    command: int
    frame: int
    params: tuple[float, float, float, float, float, float, float]

    @property
    def has_position(self) -> bool:
        """True for the items that fly to a place (take-off, waypoint, land, loiter)."""
        return self.command in (MAV_CMD_NAV_TAKEOFF, MAV_CMD_NAV_WAYPOINT, MAV_CMD_NAV_LAND,
                                MAV_CMD_NAV_LOITER_UNLIM)


def _as_route(value: Any) -> np.ndarray:
    """Return the route as float64 (N >= 2, 2 or 3), or raise naming what is wrong."""
    from ..geometry.coercion import as_vertices

    try:
        raw = None if isinstance(value, str | bytes) else np.asarray(value)
    except (TypeError, ValueError):
        raw = None
    if raw is not None and raw.ndim == 2 and raw.shape[1] == 3 and raw.dtype.kind in "iuf":
        route = np.column_stack([as_vertices(raw[:, :2], "route"), raw[:, 2].astype(float)])
    else:
        route = as_vertices(value, "route")
    if len(route) < 2:
        raise InvalidInputError(f"route: expected (lon, lat) or (lon, lat, alt) waypoints, "
                                f"shape (N >= 2, 2 or 3), got shape {route.shape}")
    return route


@dataclass(frozen=True)
class GeoMission:
    """A route in lon/lat with the zones it avoids and the settings of the mission.

    Parameters
    ----------
    route : numpy.ndarray
        Waypoints, start first: (lon, lat) degrees, shape (N >= 2, 2), or (lon, lat, alt)
        with each waypoint's altitude in metres above home, shape (N, 3).
    zones : sequence of MissionZone or NoFlyZone
        The zones (geofence exclusions and map features); converted with
        :func:`as_mission_zone`.
    altitude : float
        Metres above home for every waypoint of a 2-D route (ignored for a 3-D one).
    speed : float, optional
        Metres per second; adds a DO_CHANGE_SPEED item and sets the plan's speeds.
    acceptance_radius : float
        Metres; 0 lets the autopilot use its default.
    end : str or EndAction
        What happens at the goal (default ``land``).
    home_altitude : float
        Home's altitude above mean sea level, metres (0 when unknown; it does not move the
        waypoints, which are relative to home).
    altitudes : array_like, optional
        Per-waypoint altitudes above home for a 2-D ``route`` (instead of ``altitude``).
    name : str
        A label for the files.
    properties : dict
        Extra properties of the route feature (method, length, clearance...).

    Raises
    ------
    InvalidInputError
        On a bad route, a bad setting, a negative altitude, or a take-off altitude of 0.
    """

    route: np.ndarray
    zones: Sequence[Any] = ()
    altitude: float = 60.0
    speed: float | None = None
    acceptance_radius: float = 0.0
    end: EndAction | str = EndAction.LAND
    home_altitude: float = 0.0
    altitudes: Any = None
    name: str = "igpath route"
    properties: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        options = MissionOptions(altitude=self.altitude, speed=self.speed,
                                 acceptance_radius=self.acceptance_radius, end=self.end,
                                 home_altitude=self.home_altitude)
        for key in options.names():
            object.__setattr__(self, key, getattr(options, key))
        route = _as_route(self.route)
        if route.shape[1] == 3:
            alts = route[:, 2]
        elif self.altitudes is not None:
            alts = np.asarray(self.altitudes, dtype=np.float64).reshape(-1)
            if alts.shape != (len(route),):
                raise InvalidInputError(f"altitudes: expected one per waypoint ({len(route)}), "
                                        f"got {alts.size}")
        else:
            alts = np.full(len(route), self.altitude)
        if not np.all(np.isfinite(alts)) or np.any(alts < 0):
            bad = int(np.flatnonzero(~(np.isfinite(alts) & (alts >= 0)))[0])
            raise InvalidInputError(f"altitudes: waypoint {bad} has altitude {float(alts[bad]):g}; "
                                    "expected a finite number >= 0 m above home")
        lonlat = np.ascontiguousarray(route[:, :2], dtype=np.float64)
        object.__setattr__(self, "route", lonlat)
        object.__setattr__(self, "altitudes", np.array(alts, dtype=np.float64))
        object.__setattr__(self, "zones", tuple(as_mission_zone(z) for z in self.zones))
        first = self._climb_end()
        if self.altitudes[first] <= 0:
            raise InvalidInputError("altitudes: the take-off altitude (the first waypoint's) "
                                    "must be > 0 m above home")

    @property
    def home(self) -> np.ndarray:
        """The home position (the start), (lon, lat)."""
        return self.route[0]

    @property
    def route3d(self) -> np.ndarray:
        """The waypoints as (lon, lat, altitude above home), shape (N, 3)."""
        return np.column_stack([self.route, self.altitudes])

    def _climb_end(self) -> int:
        """Index of the last waypoint of the vertical climb at the start (0 when none)."""
        same = np.all(self.route == self.route[0], axis=1)
        k = 0
        while k + 1 < len(same) and same[k + 1]:
            k += 1
        return k

    def fenced_zones(self) -> list[MissionZone]:
        """Return the zones written as geofence exclusions.

        A geofence has no floor or ceiling, so only avoided zones that cover every altitude
        the mission flies at, from the ground to its highest waypoint, are fenced; a zone the
        route may fly over or under would make the autopilot refuse the mission.
        """
        top = float(self.altitudes.max())
        return [z for z in self.zones if z.avoided and z.spans(0.0, top)]


def mission_items(mission: GeoMission) -> list[MissionItem]:
    """Return the mission items after home (see the module docstring for the order).

    Parameters
    ----------
    mission : GeoMission
        The mission.

    Returns
    -------
    list of MissionItem

    Raises
    ------
    InvalidInputError
        If a waypoint after the take-off is at 0 m above home (only a last one, landed on by
        ``end=land``, may be).

    Examples
    --------
    >>> m = GeoMission(np.array([[0.0, 0.0], [0.001, 0.0]]), altitude=30)
    >>> [i.command for i in mission_items(m)]  # take-off, waypoint, land
    [22, 16, 21]
    """
    rel = MAV_FRAME_GLOBAL_RELATIVE_ALT
    nan = math.nan
    first = mission._climb_end()
    lon0, lat0 = (float(v) for v in mission.route[0])
    items = [MissionItem(MAV_CMD_NAV_TAKEOFF, rel,
                         (0.0, 0.0, 0.0, nan, lat0, lon0, float(mission.altitudes[first])))]
    if mission.speed is not None:
        items.append(MissionItem(MAV_CMD_DO_CHANGE_SPEED, MAV_FRAME_MISSION,
                                 (1.0, float(mission.speed), -1.0, 0.0, 0.0, 0.0, 0.0)))
    last = len(mission.route)
    if mission.end is EndAction.LAND and last - 1 > first and mission.altitudes[-1] == 0:
        last -= 1  # the descent onto the goal is the landing itself
    for k in range(first + 1, last):
        alt = float(mission.altitudes[k])
        if alt <= 0:
            raise InvalidInputError(f"altitudes: waypoint {k} is at {alt:g} m above home; "
                                    "only the take-off point and a landing may be on the ground")
        lon, lat = (float(v) for v in mission.route[k])
        items.append(MissionItem(MAV_CMD_NAV_WAYPOINT, rel,
                                 (0.0, float(mission.acceptance_radius), 0.0, nan, lat, lon,
                                  alt)))
    glon, glat = (float(v) for v in mission.route[-1])
    if mission.end is EndAction.LAND:
        items.append(MissionItem(MAV_CMD_NAV_LAND, rel, (0.0, 0.0, 0.0, nan, glat, glon, 0.0)))
    elif mission.end is EndAction.RTL:
        items.append(MissionItem(MAV_CMD_NAV_RETURN_TO_LAUNCH, MAV_FRAME_MISSION,
                                 (0.0,) * 7))
    elif mission.end is EndAction.LOITER:
        items.append(MissionItem(MAV_CMD_NAV_LOITER_UNLIM, rel,
                                 (0.0, 0.0, 0.0, nan, glat, glon,
                                  float(mission.altitudes[-1]))))
    return items
