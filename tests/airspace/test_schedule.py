"""Schedules and validity windows against a brute-force oracle over concrete dates."""

from __future__ import annotations

from datetime import UTC, date, datetime, timedelta, timezone

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from igpath import InvalidInputError
from igpath.airspace.reading import read_applicability
from igpath.airspace.schedule import (
    DAYS,
    Applicability,
    DailyPeriod,
    parse_datetime,
    parse_time_of_day,
    seconds_of_week,
    zone_active_at,
)


def _hhmm(minutes: int) -> str:
    return f"{minutes // 60:02d}:{minutes % 60:02d}"


def _offset_text(offset_min: int) -> str:
    if offset_min == 0:
        return "Z"
    sign = "+" if offset_min > 0 else "-"
    return f"{sign}{abs(offset_min) // 60:02d}:{abs(offset_min) % 60:02d}"


def oracle_slot_active(days: set[int], start_min: int, end_min: int, offset_min: int,
                       at: datetime) -> bool:
    """Walk the concrete local dates around ``at``: is it inside one occurrence (ends in)?"""
    local_zone = timezone(timedelta(minutes=offset_min))
    local_day = at.astimezone(local_zone).date()
    length = end_min - start_min if end_min > start_min else end_min - start_min + 1440
    for k in range(-2, 2):
        d = local_day + timedelta(days=k)
        if d.weekday() not in days:
            continue
        begin = datetime(d.year, d.month, d.day, tzinfo=local_zone) + timedelta(minutes=start_min)
        if begin <= at <= begin + timedelta(minutes=length):
            return True
    return False


_at = st.datetimes(min_value=datetime(2020, 1, 1), max_value=datetime(2030, 12, 31),
                   timezones=st.just(UTC))
_slot = st.tuples(st.sets(st.integers(0, 6), min_size=1),
                  st.integers(0, 1439),
                  st.integers(0, 1440),
                  st.sampled_from([0, 60, -60, 120, -300, 330, 840, -720]))


@settings(max_examples=300)
@given(slot=_slot, at=_at)
@example(slot=({5}, 22 * 60, 6 * 60, 0), at=datetime(2022, 6, 18, 23, 30, tzinfo=UTC))  # Sat night
@example(slot=({5}, 22 * 60, 6 * 60, 0), at=datetime(2022, 6, 19, 5, 59, tzinfo=UTC))  # Sun early
@example(slot=({6}, 1 * 60, 3 * 60, 120), at=datetime(2022, 6, 18, 23, 30, tzinfo=UTC))
@example(slot=({0}, 600, 600, 0), at=datetime(2022, 6, 21, 9, 0, tzinfo=UTC))  # Tue 09:00
@example(slot=({0}, 600, 1080, 0), at=datetime(2022, 6, 20, 18, 0, tzinfo=UTC))  # end instant
def test_a_slot_is_active_exactly_when_the_oracle_says(slot, at: datetime) -> None:
    days, start, end, offset = slot
    tz = _offset_text(offset)
    published = {"day": [DAYS[d] for d in sorted(days)], "startTime": f"{_hhmm(start)}{tz}",
                 "endTime": f"{_hhmm(end) if end < 1440 else '24:00'}{tz}"}
    (period,) = read_applicability([{"permanent": "NO", "schedule": [published]}], "t",
                                   ed269=True)
    assert period.active_at(at) == oracle_slot_active(days, start, end, offset, at)


def test_any_is_every_day() -> None:
    (period,) = read_applicability([{"schedule": [{"day": ["ANY"], "startTime": "08:00Z",
                                                   "endTime": "09:00Z"}]}], "t", ed269=False)
    for k in range(7):
        day = datetime(2022, 6, 13, 8, 30, tzinfo=UTC) + timedelta(days=k)
        assert period.active_at(day)
        assert not period.active_at(day + timedelta(hours=1, seconds=1))


@given(at=_at, start=_at, length_h=st.integers(0, 24 * 400))
def test_a_window_is_active_between_its_ends_inclusive(at: datetime, start: datetime,
                                                       length_h: int) -> None:
    end = start + timedelta(hours=length_h)
    period = Applicability(False, start, end)
    assert period.active_at(at) == (start <= at <= end)
    assert period.active_at(start) and period.active_at(end)
    assert Applicability(True, start, end).active_at(at)  # permanent: always


@given(at=_at, slot=_slot, start=_at, length_h=st.integers(0, 24 * 30))
def test_window_and_schedule_both_apply(at, slot, start, length_h) -> None:
    days, s, e, _ = slot
    e %= 1440
    end = start + timedelta(hours=length_h)
    daily = DailyPeriod(tuple(sorted(days)), s * 60.0, e * 60.0)
    period = Applicability(False, start, end, (daily,))
    expected = start <= at <= end and oracle_slot_active(days, s, e, 0, at)
    assert period.active_at(at) == expected
    assert (zone_active_at([period], at) is None) == expected


def test_a_zone_applies_when_any_period_does_and_always_without_periods() -> None:
    at = datetime(2022, 6, 18, 20, tzinfo=UTC)
    past = Applicability(False, None, datetime(2021, 1, 1, tzinfo=UTC))
    future = Applicability(False, datetime(2023, 1, 1, tzinfo=UTC), None)
    assert zone_active_at([], at) is None
    assert zone_active_at([past, Applicability()], at) is None
    reason = zone_active_at([past, future], at)
    assert "after its validity window ended (2021-01-01T00:00:00Z)" in reason
    assert "before its validity window starts (2023-01-01T00:00:00Z)" in reason


@pytest.mark.parametrize("text, seconds, offset", [
    ("00:00:00.00Z", 0.0, 0), ("08:30Z", 30600.0, 0), ("23:59:59", 86399.0, 0),
    ("24:00", 86400.0, 0), ("06:00+02:00", 21600.0, 7200), ("06:00-0130", 21600.0, -5400),
    ("7:05:30.5z", 25530.5, 0)])
def test_times_of_day(text: str, seconds: float, offset: int) -> None:
    assert parse_time_of_day(text, "t") == (seconds, offset)


@pytest.mark.parametrize("text", ["", "8", "25:00", "24:01", "12:60", "12:00:61", "noon",
                                  "12:00+19:00", 1200, None, "12:00 GMT"])
def test_bad_times_of_day_are_refused(text: object) -> None:
    with pytest.raises(InvalidInputError, match="^startTime"):
        parse_time_of_day(text, "startTime")


def test_datetimes() -> None:
    assert parse_datetime("2022-06-18T20:00:00Z", "d") == datetime(2022, 6, 18, 20, tzinfo=UTC)
    assert parse_datetime("2022-06-18T22:00:00.00+02:00", "d") == datetime(2022, 6, 18, 20,
                                                                            tzinfo=UTC)
    assert parse_datetime("2022-06-18T20:00:00", "d").tzinfo is UTC  # naive: UTC
    for bad in ("2022-13-01T00:00:00Z", "yesterday", 20220618, None):
        with pytest.raises(InvalidInputError, match="^endDateTime"):
            parse_datetime(bad, "endDateTime")


def test_seconds_of_week_counts_from_monday_utc() -> None:
    assert seconds_of_week(datetime(2022, 6, 20, tzinfo=UTC)) == 0.0  # a Monday
    cet = timezone(timedelta(hours=2))
    assert seconds_of_week(datetime(2022, 6, 20, 1, tzinfo=cet)) == 6 * 86400 + 23 * 3600
    assert date(2022, 6, 20).weekday() == 0
