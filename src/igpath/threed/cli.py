"""``igpath plan`` for a 3-D scenario file: plan, print, ``-o`` JSON, ``--plot`` both views.

:func:`plan_3d_scenario` is what the ``plan`` command calls first: it answers for 3-D
scenario files and returns None for any other file, which the 2-D path then reads.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from ..options import DEFAULT_CLEARANCE
from ..planning.base import PlanResult

__all__ = ["defaults_only", "plan_3d_scenario", "plan_3d_geojson", "add_3d_arguments", "OPTIONS_3D",
           "check_geo_outputs", "finish_geo_3d", "geo_model"]

#: The ``plan`` options only a 3-D scenario takes (argparse destinations).
OPTIONS_3D = ("band", "vertical_clearance", "climb_cost", "descent_cost")


def _band(text: str) -> tuple[float, float]:
    parts = text.split(",")
    try:
        lo, hi = (float(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected LO,HI, got {text!r}") from None
    return lo, hi


def add_3d_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the 3-D options to the ``plan`` parser."""
    g = parser.add_argument_group("3-D scenarios (JSON with prisms, a band or (x, y, z) ends)")
    g.add_argument("--band", type=_band, default=None, metavar="LO,HI",
                   help="flight band (default: the scenario's, else unlimited)")
    g.add_argument("--vertical-clearance", type=float, default=None, metavar="M",
                   help="vertical clearance β (default: the scenario's, else the clearance)")
    g.add_argument("--climb-cost", type=float, default=1.0, help="cost per unit climbed")
    g.add_argument("--descent-cost", type=float, default=1.0, help="cost per unit descended")


def _fmt(p: np.ndarray) -> str:
    return "(" + ", ".join(f"{v:.6g}" for v in p) + ")"


def defaults_only(args: argparse.Namespace) -> bool:
    """Return True if none of the 3-D options (band, β, climb and descent costs) was set."""
    return (getattr(args, "band", None) is None and getattr(args, "vertical_clearance", None)
            is None and getattr(args, "climb_cost", 1.0) == 1.0
            and getattr(args, "descent_cost", 1.0) == 1.0)


def plan_3d_scenario(args: argparse.Namespace) -> int | None:
    """Plan a 3-D scenario file; None if the file is not one (then 3-D options are refused).

    Parameters
    ----------
    args : argparse.Namespace
        The ``plan`` command's arguments.

    Returns
    -------
    int or None
        The exit code (0 every goal reached, 1 not), or None for a 2-D file.
    """
    from ..io.scenario_json import parse_json, read_text
    from .scenario import Scenario3D, is_3d_scenario

    data = parse_json(read_text(args.scenario), str(args.scenario))
    if not is_3d_scenario(data):
        if not defaults_only(args):
            raise InvalidInputError("--band, --vertical-clearance, --climb-cost, --descent-cost: "
                                    "only for 3-D scenarios")
        return None
    for option in ("start", "goal", "altitude", "speed", "acceptance_radius"):
        if getattr(args, option, None) is not None:
            raise InvalidInputError(f"--{option.replace('_', '-')}: only for .geojson scenarios")
    if args.safety != "inflate" or args.compare:
        raise InvalidInputError("3-D scenarios: only --safety inflate, and no --compare")
    outputs = _check_json_outputs(args)
    try:
        scenario = Scenario3D.from_dict(data)
    except InvalidInputError as exc:
        raise InvalidInputError(f"{args.scenario}: {exc}") from None
    env = scenario.environment(args.clearance, args.vertical_clearance, args.band)
    clearance = env.model.alpha
    method = args.method
    results = [env.plan(scenario.start, goal, method, climb_cost=args.climb_cost,
                        descent_cost=args.descent_cost, time_limit=args.time_limit,
                        model=getattr(args, "model", "hull"))
               for goal in scenario.goals]
    ok = _report(scenario.goals, results)
    for path in outputs:
        _write_json(path, scenario.start, scenario.goals, results)
        print(f"wrote {path}")
    if args.plot:
        from ..plotting import plot_3d, save_figure

        save_figure(plot_3d(env, results, title=f"{method}, clearance {clearance:g}",
                            model=getattr(args, "model", "hull")),
                    args.plot)
        print(f"wrote {args.plot}")
    return 0 if ok else 1


def _report(goals: list[np.ndarray], results: list[PlanResult]) -> bool:
    ok = True
    for goal, res in zip(goals, results, strict=True):
        ms = res.stats.get("seconds", math.nan) * 1e3
        if res.success:
            print(f"goal {_fmt(goal)}: success, cost {res.cost:.6g}, length {res.length:.6g}, "
                  f"climb {res.climb:.6g}, descent {res.descent:.6g}, clearance "
                  f"{res.min_clearance:.4g}, {len(res.path)} waypoints, {ms:.3f} ms")
            print("  waypoints: " + " ".join(_fmt(p) for p in res.path))
        else:
            ok = False
            print(f"goal {_fmt(goal)}: {res.status.value} ({res.message}), {ms:.3f} ms")
    return ok


def _number(x: float) -> float | None:
    return x if math.isfinite(x) else None


def _write_json(path: str, start: np.ndarray, goals: list[np.ndarray],
                results: list[PlanResult]) -> None:
    from ..io.atomic import write_atomic

    data = {"start": start.tolist(), "results": [
        {"goal": g.tolist(), "status": r.status.value, "method": r.method,
         "message": r.message, "path": r.path.tolist(), "length": _number(r.length),
         "cost": _number(r.cost), "climb": r.climb, "descent": r.descent,
         "min_clearance": _number(r.min_clearance), "seconds": r.stats.get("seconds")}
        for g, r in zip(goals, results, strict=True)]}
    write_atomic(path, json.dumps(data, indent=1) + "\n")


def _check_json_outputs(args: argparse.Namespace) -> list[str]:
    outputs = list(args.out or [])
    for path in outputs:
        if Path(path).suffix.lower() != ".json":
            raise InvalidInputError(f"{path}: a 3-D plan is written as .json only")
        if not Path(path).resolve().parent.is_dir():
            raise InvalidInputError(f"{path}: the folder does not exist")
    if args.plot:
        from ..plotting import figure_format

        figure_format(args.plot)
    return outputs


def plan_3d_geojson(args: argparse.Namespace) -> int | None:
    """Plan a .geojson scenario in 3-D when it is one; None when it is a 2-D one.

    It is 3-D when a zone has ``lower_m``, ``upper_m`` or ``height_m``, or a 3-D option
    (``--band``, ``--vertical-clearance``, ``--climb-cost``, ``--descent-cost``) is given.
    ``--altitude`` is then both ends' altitude above home (default 60 m).

    Parameters
    ----------
    args : argparse.Namespace
        The ``plan`` command's arguments.

    Returns
    -------
    int or None
    """
    from ..io.geojson import parse_lonlat, read_geojson
    from .geo import DEFAULT_ALTITUDE_M, GeoEnvironment3D

    scenario = read_geojson(args.scenario)
    limits = ("lower_m", "upper_m", "height_m")
    if defaults_only(args) and not any(z.properties.get(k) is not None
                                        for z in scenario.zones for k in limits):
        return None
    model = geo_model(args)
    outputs = check_geo_outputs(args)
    start = parse_lonlat(args.start, "--start") if args.start is not None else None
    goal = parse_lonlat(args.goal, "--goal") if args.goal is not None else None
    clearance = DEFAULT_CLEARANCE if args.clearance is None else args.clearance
    altitude = DEFAULT_ALTITUDE_M if args.altitude is None else args.altitude
    genv = GeoEnvironment3D(scenario, clearance, start=start, goal=goal, altitude=altitude,
                            band=args.band, vertical_clearance=args.vertical_clearance,
                            model=model)
    zones = [_mission_zone(z, limits) for z, limits in zip(genv.zones, genv.zone_limits,
                                                           strict=True)]
    name = scenario.name or Path(args.scenario).stem
    return finish_geo_3d(args, genv, zones, name, clearance, outputs)


def _mission_zone(zone: Any, limits: tuple[float, float]) -> Any:
    """Return a GeoJSON zone for the mission files, between the limits the planner used."""
    from ..io.mission import as_mission_zone

    mz = as_mission_zone(zone)
    lower, upper = limits
    return dataclasses.replace(mz, lower_m=lower if math.isfinite(lower) else None,
                               upper_m=upper if math.isfinite(upper) else None)


def geo_model(args: argparse.Namespace) -> str:
    """Return the zones' model for a geographic 3-D plan, and set the default method.

    Without ``--model`` the zones are flown as their exact shapes (``polygon``); without
    ``--method``, by the layered planner. ``--method igp --model hull`` is the paper's model.

    Raises
    ------
    InvalidInputError
        For ``--safety paper``, ``--compare``, or a method that cannot fly the model.
    """
    from ..planning.registry import planner_class
    from .front import LAYERED

    if args.safety != "inflate" or args.compare:
        raise InvalidInputError("3-D scenarios: only --safety inflate, and no --compare")
    if not getattr(args, "method_given", True):
        args.method = LAYERED
    model = args.model if getattr(args, "model_given", True) else "polygon"
    if args.method != LAYERED and model not in {
            m.value for m in planner_class(args.method).capabilities.obstacle_models}:
        raise InvalidInputError(
            f"--model: method {args.method!r} flies the zones' convex covers only; give "
            f"--model hull (the paper's model), or a method for their exact shapes (layered, "
            f"visgraph, polyanya)")
    return model


def check_geo_outputs(args: argparse.Namespace) -> list[str]:
    """Check a geographic 3-D plan's ``-o`` and ``--plot`` paths before planning."""
    from ..io.registry import check_output

    outputs = list(args.out or [])
    for path in outputs:
        check_output(path, geographic=True)
    if args.plot:
        from ..plotting import figure_format

        figure_format(args.plot)
        if not Path(args.plot).resolve().parent.is_dir():
            raise InvalidInputError(f"{args.plot}: the folder does not exist")
    return outputs


def finish_geo_3d(args: argparse.Namespace, genv: Any, zones: Sequence[Any], name: str,
                  clearance: float, outputs: Sequence[str]) -> int:
    """Plan a prepared geographic 3-D environment, print the route and write every output.

    Parameters
    ----------
    args : argparse.Namespace
        The ``plan`` command's arguments (method, costs, time limit, mission options, plot).
    genv : GeoEnvironment3D
        The prepared zones and ends.
    zones : sequence
        The zones for the mission and map files (MissionZone, NoFlyZone or decisions).
    name : str
        The route's name in the files.
    clearance : float
        The clearance asked for, metres (for the summary).
    outputs : sequence of str
        The checked ``-o`` paths.

    Returns
    -------
    int
        0 with a checked route (every file written), 1 without (none written).
    """
    from ..io.mission import EndAction, GeoMission, check_mission_options
    from ..io.registry import write_output
    from ..io.results import PlanOutput

    given = {k: getattr(args, k) for k in ("speed", "acceptance_radius", "end")
             if getattr(args, k, None) is not None}
    options = check_mission_options(**given)
    res = genv.plan(args.method, climb_cost=args.climb_cost, descent_cost=args.descent_cost,
                    time_limit=args.time_limit)
    r = res.result
    ms = r.stats.get("seconds", math.nan) * 1e3
    if not res.success:
        print(f"{r.status.value}: {r.message} ({ms:.3f} ms); no files written")
        return 1
    kept = f"clearance >= {res.clearance_m:.2f} m" if math.isfinite(res.clearance_m) else \
        "no zone met"
    print(f"{r.status.value}: {r.length:.1f} m, cost {r.cost:.1f}, climb {r.climb:.1f} m, "
          f"descent {r.descent:.1f} m, {len(res.lonlat)} waypoints, {kept} (geodesic; asked "
          f"{clearance:g} m), {r.method}, {ms:.3f} ms")
    if r.message:  # e.g. an end point led out of a zone's clearance margin
        print(f"  note: {r.message}")
    print("  waypoints (lon, lat, m above home): " + " ".join(
        f"({lon:.7f}, {lat:.7f}, {z:.1f})"
        for (lon, lat), z in zip(res.lonlat, res.altitudes_m, strict=True)))
    mission = GeoMission(np.column_stack([res.lonlat, res.altitudes_m]), zones, name=name,
                         speed=options.speed, acceptance_radius=options.acceptance_radius,
                         end=options.end,
                         properties={"method": r.method, "length_m": round(r.length, 3),
                                     "cost": round(r.cost, 3), "climb_m": round(r.climb, 3),
                                     "descent_m": round(r.descent, 3),
                                     "clearance_m": clearance,
                                     "min_clearance_m": _number(round(res.clearance_m, 3))})
    if mission.end is EndAction.RTL:
        print("  note: --end rtl returns by the autopilot's own straight route, which igpath "
              "has not planned around the zones")
    output = PlanOutput([r], [genv.goal_m3], genv.start_m3, genv.env.convex_covers,
                        extra={"projection": genv.projection.to_dict(), "cost": r.cost,
                               "climb_m": r.climb, "descent_m": r.descent}, geo=mission)
    for path in outputs:
        write_output(path, output)
        print(f"wrote {path}")
    if args.plot:
        from ..plotting import plot_3d, save_figure

        save_figure(plot_3d(genv.env3d, r, title=f"{args.method}, clearance {clearance:g} m "
                                                 "(metres from the scenario's centre)",
                            model=genv.model),
                    args.plot)
        print(f"wrote {args.plot}")
    return 0
