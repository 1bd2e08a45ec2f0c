"""What the zones mean for one flight: which volumes to avoid, which to ignore, and why.

For each zone, in this order: a ``NO_RESTRICTION`` zone is ignored; a zone whose identifier
(or key) is authorised is ignored; with a time of flight ``at``, a zone not active then
(validity window, weekly schedule) is ignored; without ``at`` every zone is taken as
possibly active. Then, per volume, its limits are turned into metres above home, and a
volume entirely above or below the flight band is ignored. Everything else — PROHIBITED,
REQ_AUTHORISATION and CONDITIONAL volumes that the flight could meet — is avoided.

Limits relative to home (the ground is taken as flat at home's height):

- AGL: the value itself.
- AMSL: the value minus ``home_amsl_m``. Without it an AMSL floor is taken as 0 (the
  ground) and an AMSL ceiling as unlimited — the volume then reaches down to the ground and
  up without end, so it is avoided whenever it could be — and the selection's ``notes`` say so.
- WGS84 (ellipsoidal heights, ED-318): like AMSL, widened by :data:`GEOID_ALLOWANCE_M` both
  ways, since igpath carries no geoid model (the geoid departs from the ellipsoid by less
  than that anywhere on Earth).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from datetime import UTC, datetime
from enum import StrEnum

import numpy as np
import shapely

from ..errors import InvalidInputError
from ..io.geojson import is_finite_number as _is_finite
from ..io.projection import LocalProjection
from .circles import DEFAULT_TOLERANCE_M
from .footprints import project_footprint
from .schedule import zone_active_at
from .zones import GeoZone, Limit, Restriction, VerticalReference, ZoneVolume

__all__ = ["Why", "Decision", "AvoidedVolume", "Selection", "select_zones",
           "GEOID_ALLOWANCE_M"]

#: Metres added both ways to a WGS84 (ellipsoidal) limit: a bound on the geoid's departure
#: from the WGS 84 ellipsoid (EGM96 ranges from about −107 m to +86 m).
GEOID_ALLOWANCE_M = 110.0


class Why(StrEnum):
    """Why a volume is avoided or ignored."""

    AVOIDED = "avoided"
    NO_RESTRICTION = "no restriction"
    AUTHORISED = "authorised"
    NOT_ACTIVE = "not active"
    ALTITUDE = "altitude"


@dataclass(frozen=True, eq=False)
class Decision:
    """The decision for one volume of one zone.

    Attributes
    ----------
    zone : GeoZone
        The zone.
    volume_index : int
        Which of its volumes.
    why : Why
        ``Why.AVOIDED``, or why it is ignored.
    reason : str
        The same in words, for the summary.
    bottom_m, top_m : float
        The volume's floor and ceiling in metres above home, as used for the decision
        (conservative where a reference could not be converted; ``top_m`` may be ``inf``).
    """

    zone: GeoZone
    volume_index: int
    why: Why
    reason: str
    bottom_m: float
    top_m: float

    @property
    def avoided(self) -> bool:
        """True if the flight must stay out of this volume."""
        return self.why is Why.AVOIDED

    @property
    def volume(self) -> ZoneVolume:
        """The volume decided on."""
        return self.zone.volumes[self.volume_index]

    @property
    def label(self) -> str:
        """The zone's label, with the volume's index when the zone has several."""
        if len(self.zone.volumes) == 1:
            return self.zone.label
        return f"{self.zone.label} volume {self.volume_index}"


@dataclass(frozen=True, eq=False)
class AvoidedVolume:
    """A volume to keep out of, ready to become a prism once projected.

    Attributes
    ----------
    label : str
        The zone (and volume) it comes from, for messages.
    rings : list of numpy.ndarray
        The footprint in (lon, lat) degrees: exterior first, then holes; open rings, shape
        (N, 2). A circle's is a polygon that contains it.
    bottom_m, top_m : float
        Floor and ceiling, metres above home (``top_m`` may be ``inf``).
    decision : Decision
        The decision it comes from.
    """

    label: str
    rings: list[np.ndarray]
    bottom_m: float
    top_m: float
    decision: Decision

    def footprint_in(self, projection: LocalProjection) -> shapely.Polygon:
        """Return the footprint in ``projection``'s metres, grown to contain the true edges.

        Parameters
        ----------
        projection : LocalProjection
            The planning frame.

        Returns
        -------
        shapely.Polygon
            See :func:`~igpath.airspace.footprints.project_footprint`.
        """
        return project_footprint(self.rings, projection)

    def prism_args(self, projection: LocalProjection) -> tuple[shapely.Polygon, float, float]:
        """Return ``(footprint, bottom, top)`` for a 3-D prism in ``projection``'s metres.

        A floor at or below home's ground (``bottom_m <= 0``) becomes ``-inf``: the volume
        reaches the ground, and nothing flies beneath it. ``top`` may be ``inf``.

        Parameters
        ----------
        projection : LocalProjection
            The planning frame.

        Returns
        -------
        tuple
            The footprint (:meth:`footprint_in`), the bottom and the top, metres.
        """
        bottom = -math.inf if self.bottom_m <= 0.0 else self.bottom_m
        return self.footprint_in(projection), bottom, self.top_m


@dataclass(frozen=True, eq=False)
class Selection:
    """Every volume's decision for one flight, with the assumptions made.

    Attributes
    ----------
    decisions : tuple of Decision
        One per volume, in file order.
    notes : tuple of str
        Assumptions the summary must show (conservative AMSL handling, unused
        authorisations).
    at : datetime or None
        The time of flight, if given.
    band : tuple of float
        The flight band, metres above home.
    """

    decisions: tuple[Decision, ...]
    notes: tuple[str, ...]
    at: datetime | None
    band: tuple[float, float]

    @property
    def avoided(self) -> list[Decision]:
        """The volumes to avoid."""
        return [d for d in self.decisions if d.avoided]

    @property
    def ignored(self) -> list[Decision]:
        """The volumes ignored, each with its reason."""
        return [d for d in self.decisions if not d.avoided]

    def avoided_volumes(self, tolerance_m: float = DEFAULT_TOLERANCE_M) -> list[AvoidedVolume]:
        """Return the footprint (lon/lat) and the limits (above home) of every avoided volume.

        Parameters
        ----------
        tolerance_m : float
            How far (metres) a circle's polygon may reach beyond the circle.

        Returns
        -------
        list of AvoidedVolume
        """
        return [AvoidedVolume(d.label, d.volume.footprint(tolerance_m), d.bottom_m, d.top_m, d)
                for d in self.avoided]

    def table(self) -> str:
        """Return the decisions as a text table (one line per volume) and the notes."""
        rows = [("zone", "name", "restriction", "above home", "decision", "why")]
        for d in self.decisions:
            rows.append((d.zone.key + (f"/{d.volume_index}" if len(d.zone.volumes) > 1 else ""),
                         d.zone.name[:32], d.zone.restriction.value,
                         f"{_m(d.bottom_m)}–{_m(d.top_m)} m",
                         "avoided" if d.avoided else "ignored", d.reason))
        widths = [max(len(r[k]) for r in rows) for k in range(5)]
        lines = ["  ".join(c.ljust(w) for c, w in zip(r[:5], widths, strict=True)) + "  " + r[5]
                 for r in rows]
        return "\n".join(lines + [f"note: {n}" for n in self.notes])


def select_zones(zones: Iterable[GeoZone], *, at: datetime | None = None,
                 authorised: Iterable[str] = (), home_amsl_m: float | None = None,
                 band: Sequence[float] = (0.0, math.inf),
                 vertical_margin_m: float = 0.0) -> Selection:
    """Decide, for one flight, which zone volumes to avoid and which to ignore, and why.

    Parameters
    ----------
    zones : iterable of GeoZone
        As read by :func:`~igpath.airspace.read_zones`.
    at : datetime, optional
        The time of flight (timezone-aware). Without it every zone is taken as possibly
        active.
    authorised : iterable of str
        Identifiers (or keys, ``ID#2``) of zones the flight is authorised to enter.
    home_amsl_m : float, optional
        Home's altitude above mean sea level, metres; needed to place AMSL limits.
    band : (float, float)
        The altitudes the flight may take, metres above home (low, high; high may be inf).
    vertical_margin_m : float
        A volume counts as outside the band only if it is at least this far above or below.

    Returns
    -------
    Selection

    Raises
    ------
    InvalidInputError
        On a naive ``at``, a non-finite home altitude, or a band that is not low <= high.

    Examples
    --------
    >>> from igpath.airspace import parse_ed269
    >>> vol = {"uomDimensions": "M", "lowerLimit": 50, "upperLimit": 120,
    ...        "lowerVerticalReference": "AGL", "upperVerticalReference": "AGL",
    ...        "horizontalProjection": {"type": "Circle", "center": [-0.45, 51.47],
    ...                                 "radius": 200}}
    >>> zf = parse_ed269({"features": [{"identifier": "R1", "restriction": "PROHIBITED",
    ...                                 "geometry": [vol]}]})
    >>> sel = select_zones(zf.zones, band=(0, 40))
    >>> [(d.avoided, d.why.value) for d in sel.decisions]
    [(False, 'altitude')]
    >>> select_zones(zf.zones, band=(0, 60)).decisions[0].avoided
    True
    """
    at = _check_at(at)
    lo, hi = _check_band(band)
    home = None if home_amsl_m is None else _finite(home_amsl_m, "home AMSL")
    margin = _finite(vertical_margin_m, "vertical margin")
    wanted = _check_authorised(authorised)
    zones = list(zones)
    notes: dict[str, None] = {}
    decisions = []
    used: set[str] = set()
    for zone in zones:
        granted = wanted & {zone.identifier, zone.key}
        used |= granted
        common = _zone_reason(zone, at, granted)
        for k, volume in enumerate(zone.volumes):
            assumed: dict[str, None] = {}  # kept only where the altitude decides
            bottom = _relative(volume.lower, home, floor=True, notes=assumed)
            top = _relative(volume.upper, home, floor=False, notes=assumed)
            if common is None:
                notes.update(assumed)
            if common is not None:
                why, reason = common
            elif bottom >= top:
                why, reason = Why.ALTITUDE, (f"empty once placed above home (floor "
                                             f"{volume.lower}, ceiling {volume.upper})")
            elif bottom > hi + margin or top < lo - margin:
                side = "above" if bottom > hi + margin else "below"
                why, reason = Why.ALTITUDE, (f"{_m(bottom)}–{_m(top)} m above home is {side} "
                                             f"the flight band {_m(lo)}–{_m(hi)} m")
            else:
                when = ("active at " + at.strftime("%Y-%m-%dT%H:%M:%SZ") if at is not None
                        else "may be active (no time of flight given)")
                why, reason = Why.AVOIDED, (f"{zone.restriction.value}, {when}, meets the "
                                            f"flight band {_m(lo)}–{_m(hi)} m")
            decisions.append(Decision(zone, k, why, reason, bottom, top))
    for name in sorted(wanted - used):
        notes[f"authorised {name!r} matches no zone identifier"] = None
    return Selection(tuple(decisions), tuple(notes), at, (lo, hi))


def _zone_reason(zone: GeoZone, at: datetime | None, granted: set[str]
                 ) -> tuple[Why, str] | None:
    """Why the whole zone is ignored, or None if its volumes must be looked at."""
    if zone.restriction is Restriction.NO_RESTRICTION:
        return Why.NO_RESTRICTION, "restriction NO_RESTRICTION"
    if granted:
        return Why.AUTHORISED, f"authorised ({', '.join(sorted(granted))})"
    if at is not None:
        inactive = zone_active_at(zone.applicability, at)
        if inactive is not None:
            when = at.strftime("%Y-%m-%dT%H:%M:%SZ")
            return Why.NOT_ACTIVE, f"not active at {when}: {inactive}"
    return None


def _relative(limit: Limit, home: float | None, *, floor: bool, notes: dict[str, None]
              ) -> float:
    """Return a limit in metres above home (flat ground there), conservative if unknown."""
    value = limit.value_m
    if limit.reference is VerticalReference.AGL or math.isinf(value):
        return value
    ref = limit.reference.value
    if home is None:
        if floor:
            notes[f"{ref} floors taken as 0 m above home (the ground): no home AMSL given "
                  "(--home-amsl)"] = None
            return 0.0
        notes[f"{ref} ceilings taken as unlimited: no home AMSL given (--home-amsl)"] = None
        return math.inf
    relative = value - home
    if limit.reference is VerticalReference.WGS84:
        notes[f"WGS84 (ellipsoidal) limits widened by {GEOID_ALLOWANCE_M:g} m each way "
              "(no geoid model)"] = None
        relative += -GEOID_ALLOWANCE_M if floor else GEOID_ALLOWANCE_M
    return relative


def _check_authorised(authorised: Iterable[str]) -> set[str]:
    names = [authorised] if isinstance(authorised, str) else list(authorised)
    for name in names:
        if not isinstance(name, str):
            raise InvalidInputError(f"authorised: expected zone identifiers (strings), got "
                                    f"{name!r:.40}")
    return {n.strip() for n in names}


def _check_at(at: datetime | None) -> datetime | None:
    if at is None:
        return None
    if not isinstance(at, datetime):
        raise InvalidInputError(f"at: expected a datetime, got {type(at).__name__}")
    if at.tzinfo is None or at.utcoffset() is None:
        raise InvalidInputError(f"at: {at.isoformat()} has no timezone; give it in UTC "
                                "(e.g. 2022-06-18T20:00:00Z)")
    try:
        return at.astimezone(UTC)
    except OverflowError:
        raise InvalidInputError(f"at: {at.isoformat()} is out of range") from None


def _check_band(band: Sequence[float]) -> tuple[float, float]:
    try:
        lo, hi = (float(b) for b in band)
    except (TypeError, ValueError, OverflowError):
        raise InvalidInputError(f"band: expected (low, high) metres, got {band!r}") from None
    if math.isnan(lo) or math.isnan(hi) or math.isinf(lo) or lo > hi:
        raise InvalidInputError(f"band: expected finite low <= high (high may be inf), got "
                                f"{band!r}")
    return lo, hi


def _finite(value: float, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not _is_finite(value):
        raise InvalidInputError(f"{what}: expected a finite number of metres, got {value!r}")
    return float(value)


def _m(value: float) -> str:
    if math.isinf(value):
        return "unlimited" if value > 0 else "-unlimited"
    return f"{round(value, 1):g}"
