"""When a zone applies: validity windows and weekly schedules, in UTC.

ED-269's ``applicability[]`` and ED-318's ``limitedApplicability[]`` both list periods: an
optional window (``startDateTime`` .. ``endDateTime``) and an optional weekly ``schedule[]``
of days (MON..SUN, ANY) with a ``startTime`` and an ``endTime``. A zone applies at an
instant when any of its periods does; a period applies when the instant is inside its
window and inside one of its daily slots (any instant, with no schedule). Boundaries count
as inside: at the published start or end the zone applies. A slot whose end is not after
its start crosses midnight (``22:00``–``06:00`` runs into the next day; ``00:00``–``00:00``
is a whole day). Times carry their UTC offset (``Z`` or ``+02:00``); a slot is turned into
an interval of the UTC week once, so a slot that a non-zero offset moves across midnight
lands on the right day.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta

from ..errors import InvalidInputError

__all__ = ["DailyPeriod", "Applicability", "DAYS", "parse_time_of_day", "parse_datetime",
           "seconds_of_week", "zone_active_at"]

#: Day codes, Monday first (``datetime.weekday()`` order); ``ANY`` means all seven.
DAYS = ("MON", "TUE", "WED", "THU", "FRI", "SAT", "SUN")

_DAY_S = 86_400
_WEEK_S = 7 * _DAY_S
_TIME = re.compile(r"^(\d{1,2}):(\d{2})(?::(\d{2})(\.\d+)?)?\s*(Z|[+-]\d{2}(?::?\d{2})?)?$",
                   re.IGNORECASE)


def parse_time_of_day(text: object, what: str) -> tuple[float, int]:
    """Read ``HH:MM[:SS[.ss]][Z|±HH:MM]``; return (seconds after midnight, UTC offset seconds).

    ``24:00`` is the end of the day. A time without an offset is UTC (both formats say so).

    Examples
    --------
    >>> parse_time_of_day("08:30:00.00Z", "startTime")
    (30600.0, 0)
    >>> parse_time_of_day("23:00+02:00", "endTime")
    (82800.0, 7200)
    """
    match = _TIME.match(text.strip()) if isinstance(text, str) else None
    if match is None:
        raise InvalidInputError(f"{what}: expected a time HH:MM[:SS][Z|±HH:MM], got {text!r}")
    hh, mm, ss = int(match[1]), int(match[2]), int(match[3] or 0)
    frac = float(match[4]) if match[4] else 0.0
    seconds = hh * 3600 + mm * 60 + ss + frac
    if mm > 59 or ss > 59 or seconds > _DAY_S:
        raise InvalidInputError(f"{what}: {text!r} is not a time of day")
    return seconds, _offset_seconds(match[5], text, what)


def _offset_seconds(zone: str | None, text: str, what: str) -> int:
    if zone is None or zone.upper() == "Z":
        return 0
    digits = zone[1:].replace(":", "")
    hours, minutes = int(digits[:2]), int(digits[2:] or 0)
    if hours > 18 or minutes > 59:
        raise InvalidInputError(f"{what}: {text!r} has no valid UTC offset")
    sign = -1 if zone[0] == "-" else 1
    return sign * (hours * 3600 + minutes * 60)


def parse_datetime(text: object, what: str) -> datetime:
    """Read an RFC 3339 date-time; one without an offset is taken as UTC.

    Examples
    --------
    >>> parse_datetime("2022-06-18T20:00:00Z", "startDateTime").isoformat()
    '2022-06-18T20:00:00+00:00'
    """
    if not isinstance(text, str):
        raise InvalidInputError(f"{what}: expected an RFC 3339 date-time string, got {text!r}")
    try:
        value = datetime.fromisoformat(text.strip())
    except ValueError:
        raise InvalidInputError(f"{what}: {text!r} is not an RFC 3339 date-time") from None
    if value.tzinfo is None:
        return value.replace(tzinfo=UTC)
    try:
        return value.astimezone(UTC)
    except OverflowError:
        raise InvalidInputError(f"{what}: {text!r} is out of range") from None


def seconds_of_week(at: datetime) -> float:
    """Return the seconds since Monday 00:00 UTC of ``at``'s week (``at`` aware)."""
    utc = at.astimezone(UTC)
    midnight = utc.replace(hour=0, minute=0, second=0, microsecond=0)
    return utc.weekday() * _DAY_S + (utc - midnight) / timedelta(seconds=1)


@dataclass(frozen=True)
class DailyPeriod:
    """A weekly slot: on ``days``, from ``start_s`` to ``end_s`` (local seconds, ``offset_s``).

    Attributes
    ----------
    days : tuple of int
        0 = Monday .. 6 = Sunday, sorted, unique.
    start_s, end_s : float
        Seconds after midnight in the published offset; ``end_s <= start_s`` crosses
        midnight.
    offset_s : int
        The published UTC offset, seconds (0 for ``Z``).
    published : str
        The slot as published, for messages.
    """

    days: tuple[int, ...]
    start_s: float
    end_s: float
    offset_s: int = 0
    published: str = ""

    def intervals(self) -> list[tuple[float, float]]:
        """Return the UTC intervals, seconds of the week (may start < 0 or end past a week)."""
        length = self.end_s - self.start_s
        if length <= 0:
            length += _DAY_S
        out = []
        for day in self.days:
            start = day * _DAY_S + self.start_s - self.offset_s
            out.append((start, start + length))
        return out

    def active_at(self, at: datetime) -> bool:
        """Tell whether ``at`` (aware) falls in the slot, ends included."""
        w = seconds_of_week(at)
        return any(a <= t <= b for a, b in self.intervals() for t in (w - _WEEK_S, w,
                                                                       w + _WEEK_S))


@dataclass(frozen=True)
class Applicability:
    """One period in which a zone applies.

    Attributes
    ----------
    permanent : bool
        ED-269 ``permanent: YES``: the zone always applies (window and schedule are then
        not consulted).
    start, end : datetime or None
        The validity window (aware, UTC); None for open.
    schedule : tuple of DailyPeriod
        Weekly slots; empty means any time within the window.
    """

    permanent: bool = False
    start: datetime | None = None
    end: datetime | None = None
    schedule: tuple[DailyPeriod, ...] = ()

    def inactive_reason(self, at: datetime) -> str | None:
        """None if the period applies at ``at``, else why not (for the summary)."""
        if self.permanent:
            return None
        if self.start is not None and at < self.start:
            return f"before its validity window starts ({_iso(self.start)})"
        if self.end is not None and at > self.end:
            return f"after its validity window ended ({_iso(self.end)})"
        if self.schedule and not any(p.active_at(at) for p in self.schedule):
            slots = "; ".join(p.published for p in self.schedule)
            return f"outside its weekly schedule ({slots})"
        return None

    def active_at(self, at: datetime) -> bool:
        """Tell whether the period applies at ``at`` (aware)."""
        return self.inactive_reason(at) is None


def zone_active_at(applicability: Iterable[Applicability], at: datetime) -> str | None:
    """None if a zone with these periods applies at ``at``; else why not (every period's reason).

    A zone with no periods always applies.
    """
    periods = list(applicability)
    reasons = [p.inactive_reason(at) for p in periods]
    if not periods or any(r is None for r in reasons):
        return None
    return "; ".join(dict.fromkeys(r for r in reasons if r is not None))


def _iso(value: datetime) -> str:
    return value.astimezone(UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
