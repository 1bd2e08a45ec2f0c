"""``igpath plan ZONES.json`` for an ED-269 / ED-318 file: decide, plan in 3-D, write missions.

The zones are decided for the flight (``--at``, ``--authorised``, ``--home-amsl``, the band
from ``--band`` or from the ground to ``--altitude``, with ``--vertical-clearance`` as the
margin), printed one line per volume (avoided or ignored, and why, with the assumptions
made), and the avoided volumes are flown as prisms by the 3-D geographic planner
(:class:`~igpath.airspace.planning.AirspaceEnvironment`). Every ``-o`` format the registry
knows is written from the checked route, each waypoint at its own altitude; the map's
tooltips carry each volume's decision. Bad input exits 2 before any file is written.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ..errors import InvalidInputError

__all__ = ["add_airspace_arguments", "plan_airspace", "AIRSPACE_OPTIONS"]

#: The ``plan`` options only a geozone file takes (argparse destinations).
AIRSPACE_OPTIONS = ("at", "authorised", "home_amsl")


def add_airspace_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the geozone options (``--at``, ``--authorised``, ``--home-amsl``) to ``plan``."""
    from .cli import _metres, parse_at

    g = parser.add_argument_group("geozone files (ED-269 / ED-318)")
    g.add_argument("--at", type=parse_at, default=None, metavar="TIME",
                   help="time of flight, e.g. 2022-06-18T20:00:00Z (default: every zone that "
                        "could be active is avoided)")
    g.add_argument("--authorised", "--authorized", dest="authorised", action="append",
                   metavar="ID", help="a zone identifier the flight may enter (repeatable); an "
                                      "identifier no zone has is reported, not an error")
    g.add_argument("--home-amsl", type=_metres, default=None, metavar="M",
                   help="home's altitude above mean sea level, metres (without it AMSL floors "
                        "are taken as the ground and AMSL ceilings as unlimited)")


def refuse_airspace_options(args: argparse.Namespace) -> None:
    """Refuse the geozone options for any other kind of input."""
    for name in AIRSPACE_OPTIONS:
        if getattr(args, name, None) is not None:
            raise InvalidInputError(f"--{name.replace('_', '-')}: only for ED-269 / ED-318 "
                                    "geozone files")


def plan_airspace(args: argparse.Namespace, read: Any) -> int:
    """Plan a flight through the zones of a geozone file (see the module docstring).

    Parameters
    ----------
    args : argparse.Namespace
        The ``plan`` command's arguments.
    read : callable
        The registry's reader for the file (returns a ZoneFile).

    Returns
    -------
    int
        0 with a checked route, 1 without.
    """
    from ..io.geojson import parse_lonlat
    from ..options import DEFAULT_CLEARANCE
    from ..threed.cli import check_geo_outputs, finish_geo_3d, geo_model
    from ..threed.geo import DEFAULT_ALTITUDE_M
    from .planning import AirspaceEnvironment

    if args.safety != "inflate" or args.compare:
        raise InvalidInputError("geozone files are planned in 3-D: only --safety inflate, and "
                                "no --compare")
    model = geo_model(args)
    if args.altitude is not None and args.altitude <= 0:
        raise InvalidInputError(f"--altitude: must be > 0 metres above home, got "
                                f"{args.altitude:g}")
    if args.altitude is None and args.band is not None and not (
            args.band[0] <= DEFAULT_ALTITUDE_M <= args.band[1]):
        raise InvalidInputError(f"--altitude: the default {DEFAULT_ALTITUDE_M:g} m lies outside "
                                f"--band {args.band[0]:g},{args.band[1]:g}; give --altitude")
    outputs = check_geo_outputs(args)
    for role in ("start", "goal"):
        if getattr(args, role) is None:
            raise InvalidInputError(f"--{role}: a geozone file has no {role}; give --{role} "
                                    "LON,LAT")
    start = parse_lonlat(args.start, "--start")
    goal = parse_lonlat(args.goal, "--goal")
    zone_file = read(args.scenario)
    clearance = DEFAULT_CLEARANCE if args.clearance is None else args.clearance
    genv = AirspaceEnvironment(
        zone_file.zones, clearance, start=start, goal=goal, at=args.at,
        authorised=args.authorised or (), home_amsl_m=args.home_amsl,
        altitude=DEFAULT_ALTITUDE_M if args.altitude is None else args.altitude,
        band=args.band, vertical_clearance=args.vertical_clearance, model=model)
    print_selection(args.scenario, zone_file, genv.selection)
    covered = convex_cover_notes(genv.selection) if model == "hull" else []
    if covered:
        print("note: zones are flown around as their convex covers (--model hull, the paper's "
              "model; the default flies their exact shapes), which here also closes: "
              + ", ".join(covered))
    name = zone_file.title or Path(args.scenario).stem
    return finish_geo_3d(args, genv, genv.selection.decisions, name, clearance, outputs)


def print_selection(path: Any, zone_file: Any, selection: Any) -> None:
    """Print the file's summary, one line per volume with its decision, and the notes."""
    from collections import Counter

    title = f" ({zone_file.title})" if zone_file.title else ""
    print(f"{path}: {zone_file.format.upper()}, {len(zone_file.zones)} zones{title}")
    if selection.decisions:
        print(selection.table())
    for zone in zone_file.zones:
        for note in zone.notes:
            print(f"read: {zone.label}: {note}")
    ignored = Counter(d.why.value for d in selection.ignored)
    why = ", ".join(f"{n} {w}" for w, n in sorted(ignored.items()))
    zones = len({d.zone.key for d in selection.avoided})
    print(f"avoided {len(selection.avoided)} of {len(selection.decisions)} volumes "
          f"({zones} zones); ignored {len(selection.ignored)}" + (f" ({why})" if why else ""))


def convex_cover_notes(selection: Any) -> list[str]:
    """Name the avoided volumes whose convex cover is larger than the volume itself.

    The 3-D planner flies around each footprint's convex cover (``--model hull``); a
    concave footprint or one with holes gives up airspace the exact shape would leave open,
    and the summary says which.

    Returns
    -------
    list of str
        ``"EXA0003 (concave)"`` or ``"EXA0003 (holes)"`` per such volume.
    """
    import shapely

    names = []
    for volume in selection.avoided_volumes():
        exterior, holes = volume.rings[0], volume.rings[1:]
        polygon = shapely.Polygon(exterior, holes)
        hull = shapely.convex_hull(shapely.Polygon(exterior))
        if holes:
            names.append(f"{volume.label} (holes)")
        elif float(hull.area - polygon.area) > 1e-3 * float(hull.area):
            names.append(f"{volume.label} (concave)")
    return names
