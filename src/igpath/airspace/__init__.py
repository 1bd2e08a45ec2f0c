"""Real airspace: EUROCAE ED-269 / ED-318 geozones, and what they mean for a flight."""

from .detect import ZoneFormat, detect_format, parse_zones, read_zones
from .ed269 import parse_ed269
from .ed318 import parse_ed318
from .schedule import Applicability, DailyPeriod
from .selection import AvoidedVolume, Decision, Selection, Why, select_zones
from .zones import GeoZone, Limit, Restriction, VerticalReference, ZoneFile, ZoneVolume

__all__ = [
    "ZoneFormat",
    "detect_format",
    "parse_zones",
    "read_zones",
    "parse_ed269",
    "parse_ed318",
    "Applicability",
    "DailyPeriod",
    "GeoZone",
    "Limit",
    "Restriction",
    "VerticalReference",
    "ZoneFile",
    "ZoneVolume",
    "AvoidedVolume",
    "Decision",
    "Selection",
    "Why",
    "select_zones",
]
