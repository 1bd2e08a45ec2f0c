"""What the zones mean for a flight: avoided or ignored, why, and the limits above home."""

from __future__ import annotations

import math
from datetime import UTC, datetime, timedelta, timezone
from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from zone_data import ed269_doc, ed269_feature, ed269_volume

from igpath import InvalidInputError
from igpath.airspace import Why, parse_ed269, read_zones, select_zones
from igpath.airspace.selection import GEOID_ALLOWANCE_M
from igpath.io.projection import LocalProjection

EXAMPLE = Path(__file__).parents[2] / "examples" / "ed269-example.json"
SAT_NOON = datetime(2026, 6, 20, 12, tzinfo=UTC)  # a Saturday
MON_NOON = datetime(2026, 6, 22, 12, tzinfo=UTC)


def _zones(*features):
    return parse_ed269(ed269_doc(*features)).zones


def _one(zones, **kwargs):
    (d,) = select_zones(zones, **kwargs).decisions
    return d


@pytest.mark.parametrize("restriction, avoided", [
    ("PROHIBITED", True), ("REQ_AUTHORISATION", True), ("CONDITIONAL", True),
    ("NO_RESTRICTION", False)])
def test_restrictions(restriction: str, avoided: bool) -> None:
    d = _one(_zones(ed269_feature(restriction=restriction)))
    assert d.avoided == avoided
    assert d.why is (Why.AVOIDED if avoided else Why.NO_RESTRICTION)
    assert (restriction in d.reason)


def test_authorised_zones_are_free_by_identifier_or_key() -> None:
    zones = _zones(ed269_feature("DUP0001"), ed269_feature("DUP0001"), ed269_feature("OTH0001"))
    sel = select_zones(zones, authorised=["DUP0001", "NOPE"])
    assert [d.why for d in sel.decisions] == [Why.AUTHORISED, Why.AUTHORISED, Why.AVOIDED]
    assert sel.decisions[0].reason == "authorised (DUP0001)"
    assert sel.notes == ("authorised 'NOPE' matches no zone identifier",)
    sel = select_zones(zones, authorised="DUP0001#2")  # one string, the second's key
    assert [d.avoided for d in sel.decisions] == [True, False, True]


def test_time_of_flight() -> None:
    app = [{"permanent": "NO", "startDateTime": "2026-01-01T00:00:00Z",
            "schedule": [{"day": ["SAT", "SUN"], "startTime": "10:00Z", "endTime": "18:00Z"}]}]
    zones = _zones(ed269_feature(applicability=app))
    assert _one(zones, at=SAT_NOON).avoided
    d = _one(zones, at=MON_NOON)
    assert d.why is Why.NOT_ACTIVE
    assert d.reason == ("not active at 2026-06-22T12:00:00Z: outside its weekly schedule "
                        "(SAT,SUN 10:00Z–18:00Z)")
    assert "before its validity window starts" in _one(zones, at=SAT_NOON.replace(2025)).reason
    # Without a time of flight a zone that could be active is avoided.
    d = _one(zones)
    assert d.avoided and "may be active (no time of flight given)" in d.reason
    # Any timezone is accepted and compared in UTC.
    assert _one(zones, at=SAT_NOON.astimezone(timezone(timedelta(hours=-9)))).avoided


def test_a_naive_time_is_refused() -> None:
    with pytest.raises(InvalidInputError, match="^at: .* has no timezone"):
        select_zones(_zones(ed269_feature()), at=datetime(2026, 6, 20, 12))


def test_agl_limits_are_metres_above_home_and_feet_are_converted() -> None:
    d = _one(_zones(ed269_feature(volumes=[ed269_volume(10, 400, "FT")])), home_amsl_m=300.0)
    assert d.bottom_m == pytest.approx(3.048) and d.top_m == pytest.approx(121.92)


def test_amsl_limits_with_and_without_home() -> None:
    zones = _zones(ed269_feature(volumes=[ed269_volume(100, 500, "FT", "AMSL", "AMSL")]))
    sel = select_zones(zones, home_amsl_m=20.0)
    d = sel.decisions[0]
    assert d.bottom_m == pytest.approx(30.48 - 20) and d.top_m == pytest.approx(152.4 - 20)
    assert sel.notes == ()
    sel = select_zones(zones)
    d = sel.decisions[0]
    assert (d.bottom_m, d.top_m) == (0.0, math.inf) and d.avoided
    assert any("AMSL floors taken as 0 m above home" in n and "--home-amsl" in n
               for n in sel.notes)
    assert any("AMSL ceilings taken as unlimited" in n for n in sel.notes)
    assert "note: AMSL floors taken as 0" in sel.table()


def test_an_amsl_zone_high_above_home_is_flown_under_only_when_home_is_known() -> None:
    zones = _zones(ed269_feature(volumes=[ed269_volume(300, 400, "M", "AMSL", "AMSL")]))
    assert _one(zones, home_amsl_m=50.0, band=(0, 120)).why is Why.ALTITUDE
    assert _one(zones, band=(0, 120)).avoided  # conservative: floor at the ground


def test_wgs84_limits_are_widened_by_the_geoid_allowance() -> None:
    zones = _zones(ed269_feature(volumes=[ed269_volume(100, 200, "M", "WGS84", "WGS84")]))
    sel = select_zones(zones, home_amsl_m=10.0)
    d = sel.decisions[0]
    assert d.bottom_m == 90.0 - GEOID_ALLOWANCE_M and d.top_m == 190.0 + GEOID_ALLOWANCE_M
    assert "WGS84" in sel.notes[0]


def test_stacked_floors_a_drone_at_40_m_flies_under_the_ring() -> None:
    zones = [z for z in read_zones(EXAMPLE).zones if z.identifier == "EXA0002"]
    low = select_zones(zones, band=(0, 40))
    assert [d.why for d in low.decisions] == [Why.AVOIDED, Why.ALTITUDE]
    assert low.decisions[1].reason == "50–120 m above home is above the flight band 0–40 m"
    assert [d.avoided for d in select_zones(zones, band=(0, 60)).decisions] == [True, True]
    assert [d.avoided for d in select_zones(zones, band=(0, 49.5),
                                            vertical_margin_m=1.0).decisions] == [True, True]
    high = select_zones(zones, band=(130, 150))
    assert [d.reason.endswith("below the flight band 130–150 m") for d in high.decisions] == [
        True, True]


def test_touching_the_band_counts_as_meeting_it() -> None:
    zones = _zones(ed269_feature(volumes=[ed269_volume(50, 120)]))
    assert _one(zones, band=(0, 50)).avoided and _one(zones, band=(120, 200)).avoided


def test_a_volume_empty_once_placed_is_ignored() -> None:
    zones = _zones(ed269_feature(volumes=[ed269_volume(100, 50, "M", "AMSL", "AGL")]))
    d = _one(zones, home_amsl_m=0.0)
    assert d.why is Why.ALTITUDE and "empty once placed above home" in d.reason


_REFS = st.sampled_from(["AGL", "AMSL"])


@settings(max_examples=200)
@given(lower=st.integers(-50, 500), height=st.integers(1, 500), other=st.integers(-50, 900),
       lref=_REFS, uref=_REFS, home=st.one_of(st.none(), st.floats(-20, 800)),
       lo=st.floats(0, 200), span=st.floats(0, 300))
def test_altitude_decisions_against_an_oracle(lower, height, other, lref, uref, home, lo,
                                              span) -> None:
    # With one reference the file has lower < upper; mixed ones may cross once placed.
    upper = lower + height if lref == uref else other
    zones = _zones(ed269_feature(volumes=[ed269_volume(lower, upper, "M", lref, uref)]))
    d = _one(zones, home_amsl_m=home, band=(lo, lo + span))

    def placed(value: float, ref: str, floor: bool) -> float:
        if ref == "AGL":
            return value
        if home is None:
            return 0.0 if floor else math.inf
        return value - home

    bottom, top = placed(lower, lref, True), placed(upper, uref, False)
    assert (d.bottom_m, d.top_m) == pytest.approx((bottom, top))
    meets = bottom < top and bottom <= lo + span and top >= lo
    assert d.avoided == meets
    assert d.why is (Why.AVOIDED if meets else Why.ALTITUDE)


def test_avoided_volumes_are_footprints_and_limits_ready_for_prisms() -> None:
    zf = read_zones(EXAMPLE)
    sel = select_zones(zf.zones, at=SAT_NOON, authorised=["EXA0004"], home_amsl_m=25.0,
                       band=(0, 40))
    avoided = sel.avoided_volumes()
    assert {a.label for a in avoided} == {
        "feature 0 (EXA0001 'Example prison (made-up)')",
        "feature 1 (EXA0002 'Example power station (made-up, stacked floors)') volume 0",
        "feature 2 (EXA0003 'Example sports ground (made-up, weekend afternoons)')",
        "feature 5 (EXA0006 'Example reservoir approach (made-up, AMSL ceiling)')"}
    assert {d.zone.identifier: d.why for d in sel.ignored} == {
        "EXA0002": Why.ALTITUDE, "EXA0004": Why.AUTHORISED, "EXA0005": Why.NO_RESTRICTION,
        "EXA0007": Why.NOT_ACTIVE}
    reservoir = next(a for a in avoided if "EXA0006" in a.label)
    assert reservoir.top_m == pytest.approx(500 * 0.3048 - 25.0)
    # The recipe in the README / report: project the rings, build the polygons.
    proj = LocalProjection.around(np.concatenate([r for a in avoided for r in a.rings]))
    for a in avoided:
        outer, *holes = (proj.forward(r) for r in a.rings)
        footprint = a.footprint_in(proj)  # the lon/lat edges, projected and contained
        assert footprint.is_valid and a.bottom_m < a.top_m
        assert footprint.covers(shapely.Polygon(outer, holes).buffer(-0.05))
    prison = next(a for a in avoided if "EXA0001" in a.label)
    centre = proj.forward(np.array([-0.485, 51.472]))
    ring_xy = proj.forward(prison.rings[0])
    assert shapely.Polygon(ring_xy).contains(shapely.Point(centre).buffer(499.0))


def test_the_table_lists_every_volume_and_its_reason() -> None:
    sel = select_zones(read_zones(EXAMPLE).zones, band=(0, 40))
    lines = sel.table().splitlines()
    assert lines[0].split()[:4] == ["zone", "name", "restriction", "above"]
    assert len([ln for ln in lines[1:] if not ln.startswith("note:")]) == len(sel.decisions)
    assert any(ln.startswith("EXA0002/1") and "ignored" in ln for ln in lines)


@pytest.mark.parametrize("kwargs, message", [
    ({"band": (10, 5)}, "band"), ({"band": (math.nan, 5)}, "band"), ({"band": "high"}, "band"),
    ({"band": (-math.inf, 5)}, "band"), ({"home_amsl_m": math.nan}, "home AMSL"),
    ({"home_amsl_m": "12"}, "home AMSL"), ({"vertical_margin_m": math.inf}, "vertical margin"),
    ({"at": "2026-06-20"}, "at: expected a datetime")])
def test_bad_flight_parameters_are_refused(kwargs: dict, message: str) -> None:
    with pytest.raises(InvalidInputError, match=message):
        select_zones(_zones(ed269_feature()), **kwargs)


def test_an_out_of_range_time_is_refused() -> None:
    far = datetime(9999, 12, 31, 23, 59, tzinfo=timezone(timedelta(hours=-14)))
    with pytest.raises(InvalidInputError, match="out of range"):
        select_zones(_zones(ed269_feature()), at=far)


def test_prism_args_reach_the_ground_from_a_floor_at_home() -> None:
    zones = [z for z in read_zones(EXAMPLE).zones if z.identifier == "EXA0002"]
    core, ring = select_zones(zones).avoided_volumes()
    proj = LocalProjection(-0.462, 51.470)
    footprint, bottom, top = core.prism_args(proj)
    assert (bottom, top) == (-math.inf, 120.0) and footprint.geom_type == "Polygon"
    footprint, bottom, top = ring.prism_args(proj)
    assert (bottom, top) == (50.0, 120.0) and len(footprint.interiors) == 1


def test_authorised_identifiers_are_stripped_and_must_be_strings() -> None:
    zones = _zones(ed269_feature("ABC0001"))
    assert _one(zones, authorised=[" ABC0001 "]).why is Why.AUTHORISED
    with pytest.raises(InvalidInputError, match="authorised: expected zone identifiers"):
        select_zones(zones, authorised=[3])


def test_assumptions_are_noted_only_where_the_altitude_decides() -> None:
    amsl = [ed269_volume(0, 500, "FT", "AGL", "AMSL")]
    zones = _zones(ed269_feature("FREE001", "NO_RESTRICTION", volumes=amsl))
    assert select_zones(zones).notes == ()
    zones = _zones(ed269_feature("KEEP001", volumes=amsl))
    assert select_zones(zones).notes == (
        "AMSL ceilings taken as unlimited: no home AMSL given (--home-amsl)",)
