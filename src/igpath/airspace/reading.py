"""What the ED-269 and ED-318 readers share: strict geometry, lenient metadata.

Geometry is read strictly: a position that is not ``[lon, lat]`` in range, a ring that stays
degenerate once repeated consecutive vertices are removed, a non-positive radius, a limit
that is not a number or is in an unknown unit or reference raises
:class:`~igpath.InvalidInputError` naming the feature (index and identifier) and the field.
Metadata is read leniently: repeated vertices and an unclosed ring are tidied, an over-long
identifier kept, ``uSpaceClass`` taken as a string or a list, repeated identifiers and names
told apart; each tidying is recorded in the zone's ``notes``.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping
from dataclasses import replace
from typing import Any

import numpy as np
import shapely

from ..errors import InvalidInputError
from ..io.geojson import check_zone_ring, is_finite_number, lonlat_position
from .circles import circle_polygon
from .schedule import DAYS, Applicability, DailyPeriod, parse_datetime, parse_time_of_day
from .zones import FEET_M, GeoZone, Limit, VerticalReference

__all__ = ["check_limits", "one_line", "kind", "feature_label", "number", "text_of", "read_ring",
           "read_polygon", "read_circle", "read_limit", "read_applicability", "read_identifier",
           "read_uspace_class", "finish_zones", "MAX_IDENTIFIER", "MAX_LIMIT_M"]

#: The longest identifier both formats allow (longer ones are kept, with a note).
MAX_IDENTIFIER = 7

#: The largest vertical limit accepted, metres either way (airspace ends ~20 km up).
MAX_LIMIT_M = 1e6

_UNITS = {"M": 1.0, "FT": FEET_M}


def kind(value: Any) -> str:
    """Return the JSON kind of ``value``, for messages."""
    return "null" if value is None else type(value).__name__


def feature_label(index: int, identifier: str) -> str:
    """``feature 3 (EGTEST1)`` — how a feature is named while it is read."""
    return f"feature {index}" + (f" ({identifier})" if identifier else "")


def number(value: Any, what: str) -> float:
    """Return a finite JSON number as a float (not a bool, not a string, not 1e400)."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not is_finite_number(value):
        raise InvalidInputError(f"{what}: expected a finite number, got {value!r:.60}")
    return float(value)


def text_of(value: Any) -> str:
    """Return a free text as a string: ED-269 gives a string, ED-318 a list of ``{text, lang}``.

    English is preferred when several languages are given; anything else reads as "".
    """
    if isinstance(value, str):
        return one_line(value)
    if isinstance(value, int | float) and not isinstance(value, bool):
        return str(value)
    if isinstance(value, Mapping):
        return text_of(value.get("text"))
    if isinstance(value, list):
        texts = [(item.get("lang") if isinstance(item, Mapping) else None, text_of(item))
                 for item in value]
        texts = [(lang, t) for lang, t in texts if t]
        english = [t for lang, t in texts if isinstance(lang, str) and lang.lower()
                   .startswith("en")]
        return (english or [t for _, t in texts] or [""])[0]
    return ""


def one_line(text: str) -> str:
    """Return ``text`` on one line: whitespace runs become one space, control characters go.

    Names and identifiers end up in one-line messages and tables.
    """
    return " ".join("".join(c for c in part if c.isprintable()) for part in text.split())


def read_ring(coords: Any, what: str, notes: list[str]) -> np.ndarray:
    """Read a linear ring: positions checked, repeats removed, closed or not; shape (N, 2), open."""
    if not isinstance(coords, list):
        raise InvalidInputError(f"{what}: expected a list of positions, got {kind(coords)}")
    pts = np.array([lonlat_position(p, f"{what}: position {i}") for i, p in enumerate(coords)])
    pts = pts.reshape(-1, 2)
    if len(pts) and not np.array_equal(pts[0], pts[-1]):
        notes.append(f"{what}: ring not closed; closed it")
    keep = np.ones(len(pts), dtype=bool)
    keep[1:] = np.any(pts[1:] != pts[:-1], axis=1)
    tidy = pts[keep]
    if len(tidy) > 1 and np.array_equal(tidy[0], tidy[-1]):
        tidy = tidy[:-1]
    repeats = len(pts) - len(tidy) - (1 if len(pts) and np.array_equal(pts[0], pts[-1]) else 0)
    if repeats > 0:
        notes.append(f"{what}: {repeats} repeated consecutive vertices removed")
    if len(tidy) < 3:
        raise InvalidInputError(f"{what}: fewer than 3 distinct positions (after removing "
                                f"repeats), got {len(tidy)}")
    check_zone_ring(tidy, what)
    return tidy


def read_polygon(coords: Any, what: str, notes: list[str]) -> tuple[np.ndarray, tuple]:
    """Read a polygon's rings ``[outer, hole, ...]``: the exterior and the holes, valid together."""
    if not isinstance(coords, list) or not coords:
        raise InvalidInputError(f"{what}: a polygon needs a non-empty list of rings, got "
                                f"{kind(coords)}")
    rings = [read_ring(r, f"{what}: ring {k}", notes) for k, r in enumerate(coords)]
    poly = shapely.Polygon(rings[0], rings[1:])
    if not shapely.is_valid(poly):
        raise InvalidInputError(f"{what}: not a valid polygon ({shapely.is_valid_reason(poly)})")
    return rings[0], tuple(rings[1:])


def read_circle(center: Any, radius: Any, what: str) -> tuple[np.ndarray, float]:
    """Read a circle's centre (lon, lat) and radius (metres, > 0), checked like a zone ring."""
    c = lonlat_position(center, f"{what}: center")
    r = number(radius, f"{what}: radius")
    if not r > 0.0:
        raise InvalidInputError(f"{what}: radius must be > 0 metres, got {radius!r}")
    try:
        ring = circle_polygon(c, r)
    except InvalidInputError as exc:
        raise InvalidInputError(f"{what}: {exc}") from None
    check_zone_ring(ring, f"{what} (circle)")
    return c, r


def read_limit(value: Any, unit: Any, reference: Any, what: str, *,
               missing: float | None = None) -> Limit:
    """Read a vertical limit in metres: ``value`` in ``unit`` (M/FT) above ``reference``.

    ``missing`` (0 for a floor, inf for a ceiling) stands in for an absent (null) value;
    without it an absent value is an error.
    """
    factor = _UNITS.get(unit.strip().upper()) if isinstance(unit, str) else None
    if factor is None:
        raise InvalidInputError(f"{what}: unknown unit {unit!r}; expected M or FT")
    ref_name = reference.strip().upper() if isinstance(reference, str) else None
    if ref_name not in VerticalReference.__members__:
        listed = ", ".join(r.value for r in VerticalReference)
        raise InvalidInputError(f"{what}: unknown vertical reference {reference!r}; expected "
                                f"one of {listed}")
    ref = VerticalReference[ref_name]
    if value is None and missing is not None:
        return Limit(missing, ref, f"(none) {ref.value}")
    metres = number(value, what) * factor
    if not abs(metres) <= MAX_LIMIT_M:
        raise InvalidInputError(f"{what}: {value:g} {unit} is beyond ±{MAX_LIMIT_M:g} m; not "
                                "an airspace limit")
    return Limit(metres, ref, f"{value:g} {unit} {ref.value}")


def read_applicability(periods: Any, what: str, *, ed269: bool) -> tuple[Applicability, ...]:
    """Read periods of applicability (ED-269 ``applicability``, ED-318 ``limitedApplicability``)."""
    if periods is None:
        return ()
    if not isinstance(periods, list):
        raise InvalidInputError(f"{what}: expected a list of periods, got {kind(periods)}")
    out = []
    for k, period in enumerate(periods):
        where = f"{what}[{k}]"
        if not isinstance(period, Mapping):
            raise InvalidInputError(f"{where}: expected an object, got {kind(period)}")
        permanent = period.get("permanent") if ed269 else None
        if permanent is not None and (not isinstance(permanent, str)
                                      or permanent.strip().upper() not in ("YES", "NO")):
            raise InvalidInputError(f"{where}.permanent: expected YES or NO, got {permanent!r}")
        start = _optional_datetime(period.get("startDateTime"), f"{where}.startDateTime")
        end = _optional_datetime(period.get("endDateTime"), f"{where}.endDateTime")
        if start is not None and end is not None and end < start:
            raise InvalidInputError(f"{where}: endDateTime {end.isoformat()} is before "
                                    f"startDateTime {start.isoformat()}")
        schedule = period.get("schedule")
        if schedule is not None and not isinstance(schedule, list):
            raise InvalidInputError(f"{where}.schedule: expected a list, got {kind(schedule)}")
        slots = tuple(_daily(s, f"{where}.schedule[{j}]") for j, s in enumerate(schedule or []))
        out.append(Applicability(permanent is not None and permanent.strip().upper() == "YES",
                                 start, end, slots))
    return tuple(out)


def _optional_datetime(value: Any, what: str) -> Any:
    return None if value is None else parse_datetime(value, what)


def _daily(slot: Any, what: str) -> DailyPeriod:
    if not isinstance(slot, Mapping):
        raise InvalidInputError(f"{what}: expected an object, got {kind(slot)}")
    days = slot.get("day")
    days = [days] if isinstance(days, str) else days  # lenient: one day as a bare string
    if not isinstance(days, list) or not days:
        raise InvalidInputError(f"{what}.day: expected a non-empty list of MON..SUN or ANY, "
                                f"got {days!r:.60}")
    numbers: set[int] = set()
    for day in days:
        code = day.strip().upper() if isinstance(day, str) else None
        if code == "ANY":
            numbers.update(range(7))
        elif code in DAYS:
            numbers.add(DAYS.index(code))
        else:
            raise InvalidInputError(f"{what}.day: {day!r:.40} is not MON..SUN or ANY")
    # ED-318 may bound a slot by a daylight event (sunrise ...) instead of a time; igpath does
    # not compute those, so such an end of the slot is taken as far as the day goes.
    start_s, start_off = _slot_time(slot, "start", what, 0.0)
    end_s, end_off = _slot_time(slot, "end", what, 86_400.0)
    offset = start_off if slot.get("startTime") is not None else end_off
    if end_off != offset and slot.get("endTime") is not None:
        end_s += offset - end_off  # both ends in the start's offset
    names = ",".join(DAYS[d] for d in sorted(numbers)) if len(numbers) < 7 else "ANY"
    published = f"{names} {slot.get('startTime', slot.get('startEvent'))}" \
                f"–{slot.get('endTime', slot.get('endEvent'))}"
    return DailyPeriod(tuple(sorted(numbers)), start_s, end_s, offset, published)


def _slot_time(slot: Mapping[str, Any], end: str, what: str, default: float
               ) -> tuple[float, int]:
    value = slot.get(f"{end}Time")
    if value is not None:
        return parse_time_of_day(value, f"{what}.{end}Time")
    if slot.get(f"{end}Event") is not None:
        return default, 0
    raise InvalidInputError(f"{what}: missing {end}Time")


def read_identifier(value: Any, index: int, notes: list[str]) -> str:
    """Read the identifier as a string (lenient: a number is spelled out, a long one kept)."""
    if value is None or value == "":
        notes.append("no identifier; named by its index")
        return f"#{index}"
    if isinstance(value, bool) or not isinstance(value, str | int | float):
        raise InvalidInputError(f"feature {index}: identifier must be a string, got "
                                f"{kind(value)}")
    text = one_line(value) if isinstance(value, str) else str(value)
    if not text:
        notes.append("blank identifier; named by its index")
        return f"#{index}"
    if len(text) > MAX_IDENTIFIER:
        notes.append(f"identifier {text[:40]!r} is longer than {MAX_IDENTIFIER} characters")
    return text[:200]


def read_uspace_class(value: Any) -> tuple[str, ...]:
    """Read ``uSpaceClass`` as a tuple of strings (published as a string or a list)."""
    if isinstance(value, str):
        return (value,) if value else ()
    if isinstance(value, list):
        return tuple(v for v in (text_of(item) for item in value) if v)
    return ()


def finish_zones(zones: list[GeoZone]) -> list[GeoZone]:
    """Give every zone a unique ``key`` and ``name``: repeats get ``#k`` and `` (k)``."""
    ids, names = Counter(z.identifier for z in zones), Counter(z.name for z in zones if z.name)
    seen_id: Counter[str] = Counter()
    seen_name: Counter[str] = Counter()
    out = []
    for zone in zones:
        seen_id[zone.identifier] += 1
        key, name, notes = zone.identifier, zone.name, list(zone.notes)
        if ids[zone.identifier] > 1:
            notes.append(f"identifier {zone.identifier!r} is used by {ids[zone.identifier]} "
                         "features; both kept")
            if seen_id[zone.identifier] > 1:
                key = f"{zone.identifier}#{seen_id[zone.identifier]}"
        if name:
            seen_name[name] += 1
            if names[name] > 1 and seen_name[name] > 1:
                name = f"{name} ({seen_name[name]})"
        out.append(replace(zone, key=key, name=name, notes=tuple(notes)))
    return out


def check_limits(lower: Limit, upper: Limit, what: str) -> None:
    """Refuse a floor at or above its ceiling when both have the same reference."""
    if lower.reference is upper.reference and lower.value_m >= upper.value_m:
        word = "above" if lower.value_m > upper.value_m else "equal to"
        raise InvalidInputError(f"{what}: lower limit {lower} is {word} upper limit {upper} "
                                "(an empty volume)")
