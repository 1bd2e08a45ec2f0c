"""``igpath zones FILE``: which zones of an ED-269 / ED-318 file a flight avoids, and why.

Reads the file (format told by content unless ``--format``), decides per volume for the
flight described by ``--at``, ``--authorised``, ``--home-amsl`` and ``--altitude``, and
prints one line per volume (avoided or ignored, and why) with the assumptions made; ``-o
zones.geojson`` also writes them as GeoJSON for a map. Bad input exits 2 with one line on
stderr, nothing on stdout and no file written.
"""

from __future__ import annotations

import argparse
import json
import math
from datetime import datetime
from pathlib import Path

__all__ = ["add_zones_parser", "parse_at"]


def parse_at(text: str) -> datetime:
    """Read ``--at``: an ISO 8601 / RFC 3339 time with its offset (``Z`` for UTC).

    Examples
    --------
    >>> parse_at("2022-06-18T20:00:00Z").isoformat()
    '2022-06-18T20:00:00+00:00'
    """
    try:
        value = datetime.fromisoformat(text.strip())
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a time like 2022-06-18T20:00:00Z, got {text!r}") from None
    if value.tzinfo is None:
        raise argparse.ArgumentTypeError(
            f"{text!r} has no timezone; add Z for UTC (2022-06-18T20:00:00Z)")
    return value


def _metres(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected metres, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a finite number of metres, got {text!r}")
    return value


def _cmd_zones(args: argparse.Namespace) -> int:
    from . import read_zones, select_zones
    from .plan_cli import print_selection

    if args.altitude is not None and args.altitude < 0:
        from ..errors import InvalidInputError

        raise InvalidInputError(f"--altitude: must be >= 0 metres above home, got "
                                f"{args.altitude:g}")
    outputs = list(args.out or [])
    for path in outputs:
        _check_output(path)
    zone_file = read_zones(args.file, format=args.format)
    band = (0.0, math.inf if args.altitude is None else args.altitude)
    selection = select_zones(zone_file.zones, at=args.at, authorised=args.authorised or (),
                             home_amsl_m=args.home_amsl, band=band)
    print_selection(args.file, zone_file, selection)
    if outputs:
        from ..io.atomic import write_atomic
        from .export import selection_to_geojson

        text = json.dumps(selection_to_geojson(selection, title=zone_file.title), indent=1)
        for path in outputs:
            write_atomic(path, text + "\n")
            print(f"wrote {path}")
    return 0


def _check_output(path: str) -> None:
    """Refuse an output igpath cannot write before reading anything, so nothing is half done."""
    from ..errors import InvalidInputError

    if Path(path).suffix.lower() not in (".geojson", ".json"):
        raise InvalidInputError(f"{path}: igpath zones writes .geojson (or .json) only")
    if not Path(path).resolve().parent.is_dir():
        raise InvalidInputError(f"{path}: the folder does not exist")


def add_zones_parser(sub: argparse._SubParsersAction) -> None:
    """Add the ``zones`` subcommand to the ``igpath`` parser.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the ``igpath`` parser.
    """
    z = sub.add_parser("zones", help="list which zones of an ED-269 / ED-318 file a flight "
                                     "avoids, and why")
    z.add_argument("file", help="ED-269 JSON or ED-318 GeoJSON geozone file")
    z.add_argument("--format", choices=["ed269", "ed318"], default=None,
                   help="read as this format (default: told by the content)")
    z.add_argument("--at", type=parse_at, default=None, metavar="TIME",
                   help="time of flight, e.g. 2022-06-18T20:00:00Z (default: every zone that "
                        "could be active is avoided)")
    z.add_argument("--authorised", "--authorized", dest="authorised", action="append",
                   metavar="ID", help="a zone identifier the flight is authorised to enter "
                                      "(repeatable)")
    z.add_argument("--home-amsl", type=_metres, default=None, metavar="M",
                   help="home's altitude above mean sea level, metres (without it AMSL floors "
                        "are taken as the ground and AMSL ceilings as unlimited)")
    z.add_argument("--altitude", type=_metres, default=None, metavar="M",
                   help="highest altitude of the flight, metres above home (default: any); "
                        "volumes entirely above it are ignored")
    z.add_argument("-o", "--out", action="append", metavar="PATH.geojson",
                   help="also write every volume's footprint and decision as GeoJSON "
                        "(repeatable)")
    z.set_defaults(func=_cmd_zones)
