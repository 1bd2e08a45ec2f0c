"""The command line: ``igpath plan | generate | demo`` (also ``python -m igpath``).

Exit codes: 0 success, 1 no path found (or the planner failed), 2 bad input (one line on
stderr, no traceback).
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn, TextIO

import numpy as np

from . import __version__
from .environment import Environment
from .errors import InvalidInputError
from .generate import random_scenario
from .io.registry import check_output, reader_for, write_output
from .io.results import PlanOutput
from .io.scenario_json import read_scenario, write_scenario
from .options import DEFAULT_CLEARANCE, ObstacleModel, Safety
from .planning.base import PlanResult
from .planning.registry import available_methods

__all__ = ["main", "build_parser"]

#: Options whose value is a LON,LAT point: "--start -0.5,51.4" must not read as an option.
_POINT_OPTIONS = ("--start", "--goal")

#: ``--format`` choices that are not reader names, and the reader each stands for.
_FORMAT_NAMES = {"scenario": "scenario-json"}

#: The mission options of ``igpath plan`` (declared, with defaults, in io.mission.MissionOptions).
_MISSION_OPTIONS = ("altitude", "speed", "acceptance_radius", "end")


def _fmt_point(p: np.ndarray) -> str:
    return f"({p[0]:.6g}, {p[1]:.6g})"


def _check_outputs(paths: Sequence[str], geo: bool, plot: str | None = None) -> None:
    """Refuse unknown suffixes and missing folders before planning, so no file is half done."""
    if plot is not None:
        from .plotting import figure_format

        figure_format(plot)
        if not Path(plot).resolve().parent.is_dir():
            raise InvalidInputError(f"{plot}: the folder does not exist")
    for path in paths:
        check_output(path, geographic=geo)


def _mission_options(args: argparse.Namespace) -> dict[str, object]:
    """Return the mission options given on the command line, checked before any planning."""
    from .io.mission import check_mission_options

    given = {k: getattr(args, k) for k in _MISSION_OPTIONS if getattr(args, k) is not None}
    options = check_mission_options(**given)
    return {k: getattr(options, k) for k in _MISSION_OPTIONS}


def _ratio_text(res: PlanResult) -> str:
    ratio = res.ratio_to_optimal
    if ratio is None or res.optimal_length is None:
        return "ratio to optimum: n/a (the exact planner did not finish)"
    return f"ratio to optimum: {ratio:.6f} (optimal length {res.optimal_length:.6g})"


def _model(args: argparse.Namespace) -> str:
    """Return the obstacle model from --model or its deprecated alias --obstacles."""
    if args.model_alias is None:
        return args.model or ObstacleModel.HULL.value
    print("igpath: note: --obstacles is renamed --model; --obstacles will be removed in the "
          "next release", file=sys.stderr)
    if args.model is not None and args.model != args.model_alias:
        raise InvalidInputError("--model: give --model or its old name --obstacles, not both")
    return args.model_alias


def _cmd_plan(args: argparse.Namespace) -> int:
    from .airspace.plan_cli import plan_airspace, refuse_airspace_options
    from .io.formats.geozones_reader import GEOZONE_FORMATS
    from .threed.cli import plan_3d_geojson, plan_3d_scenario  # 3-D files are planned there

    # Geographic 3-D input defaults to the exact shapes and the layered planner (threed.cli).
    args.model_given = args.model is not None or args.model_alias is not None
    args.method_given = args.method is not None
    args.model = _model(args)
    spec = reader_for(args.scenario, _FORMAT_NAMES.get(args.format, args.format))
    if spec.name in GEOZONE_FORMATS:
        args.method = args.method or "layered"
        return plan_airspace(args, spec.read)
    refuse_airspace_options(args)
    args.method = args.method or "igp"
    if spec.name == "geojson":
        code = plan_3d_geojson(args)
        if code is not None:
            return code
        # 2-D zones: their exact shapes by polyanya unless asked otherwise (GeoEnvironment.plan)
        args.method = args.method if args.method_given else "polyanya"
        return _cmd_plan_geo(args, args.model if args.model_given else None)
    if (code := plan_3d_scenario(args)) is not None:
        return code
    for option in ("start", "goal", *_MISSION_OPTIONS):
        if getattr(args, option) is not None:
            raise InvalidInputError(f"--{option.replace('_', '-')}: only for .geojson scenarios")
    _check_outputs(args.out or [], geo=False, plot=args.plot)
    scenario = read_scenario(args.scenario)
    clearance = args.clearance if args.clearance is not None else (
        scenario.clearance if scenario.clearance is not None else DEFAULT_CLEARANCE)
    env = Environment(scenario.obstacles, clearance=clearance, safety=args.safety,
                      bounds=scenario.bounds)
    results = [env.plan(scenario.start, goal, args.method, model=args.model,
                        compare=args.compare, time_limit=args.time_limit)
               for goal in scenario.goals]
    # The convex covers are built only when a hull-model query asked for them (seconds at 1e5).
    hull = args.model == ObstacleModel.HULL.value
    if hull and env.merged:
        groups = ", ".join("+".join(map(str, g)) for g in env.merged)
        print(f"merged touching obstacles: {groups}")
    ok = True
    for goal, res in zip(scenario.goals, results, strict=True):
        seconds = res.stats.get("seconds", float("nan"))
        if res.success:
            print(f"goal {_fmt_point(goal)}: {res.status.value}, length {res.length:.6g}, "
                  f"clearance {res.min_clearance:.4g}, {len(res.path)} waypoints, "
                  f"{seconds * 1e3:.3f} ms")
            if res.message:  # e.g. an end point left by the shortest way out of a margin
                print(f"  note: {res.message}")
            if args.compare:
                print("  " + _ratio_text(res))
            print("  waypoints: " + " ".join(_fmt_point(p) for p in res.path))
        else:
            ok = False
            print(f"goal {_fmt_point(goal)}: {res.status.value} ({res.message}), "
                  f"{seconds * 1e3:.3f} ms")
    output = PlanOutput(results, scenario.goals, scenario.start, env.convex_covers if hull else [])
    for path in args.out or []:
        write_output(path, output)
    if args.plot:
        from .plotting import plot, save_figure

        save_figure(plot(env, results, start=scenario.start, goal=scenario.goals[0],
                         title=f"{args.method}, clearance {clearance:g}", model=args.model),
                    args.plot)
    return 0 if ok else 1


def _cmd_plan_geo(args: argparse.Namespace, model: str | None = None) -> int:
    from .io.geoenv import GeoEnvironment
    from .io.geojson import parse_lonlat
    from .io.mission import EndAction, GeoMission

    outputs = list(args.out or [])
    _check_outputs(outputs, geo=True, plot=args.plot)
    start = parse_lonlat(args.start, "--start") if args.start is not None else None
    goal = parse_lonlat(args.goal, "--goal") if args.goal is not None else None
    mission_options = _mission_options(args)
    scenario = reader_for(args.scenario, "geojson").read(args.scenario)
    clearance = DEFAULT_CLEARANCE if args.clearance is None else args.clearance
    genv = GeoEnvironment(scenario, clearance, start=start, goal=goal, safety=args.safety)
    chosen = genv.model_for(args.method, model)
    res = genv.plan(args.method, model=chosen, compare=args.compare, time_limit=args.time_limit)
    if merged := genv.merged_zones(chosen):
        groups = ", ".join("+".join(str(genv.zones[z].feature) for z in g) for g in merged)
        print(f"zones flown around as one (their clearances overlap): features {groups}")
    seconds = res.result.stats.get("seconds", float("nan"))
    if not res.success:
        print(f"{res.result.status.value}: {res.result.message} ({seconds * 1e3:.3f} ms); "
              "no files written")
        return 1
    kept = f"clearance >= {res.clearance_m:.2f} m" if np.isfinite(res.clearance_m) else "no zones"
    print(f"{res.result.status.value}: {res.result.length:.1f} m, {len(res.lonlat)} waypoints, "
          f"{kept} (geodesic; asked {clearance:g} m), {seconds * 1e3:.3f} ms")
    if res.result.message:
        print(f"  note: {res.result.message}")
    if args.compare:
        print("  " + _ratio_text(res.result))
    print("  waypoints (lon, lat): "
          + " ".join(f"({lon:.7f}, {lat:.7f})" for lon, lat in res.lonlat))
    mission = GeoMission(res.lonlat, genv.zones, name=scenario.name or Path(args.scenario).stem,
                         properties={"method": res.result.method, "model": chosen.value,
                                     "length_m": round(res.result.length, 3),
                                     "clearance_m": clearance,
                                     "min_clearance_m": round(res.clearance_m, 3)
                                     if np.isfinite(res.clearance_m) else None},
                         **mission_options)
    output = PlanOutput([res.result], [genv.goal_m], genv.start_m, genv.env.convex_covers,
                        extra={"projection": genv.projection.to_dict()}, geo=mission)
    if mission.end is EndAction.RTL:
        print("  note: --end rtl returns by the autopilot's own straight route, which igpath "
              "has not planned around the zones")
    for path in outputs:
        write_output(path, output)
        print(f"wrote {path}")
    if args.plot:
        from .plotting import save_figure

        label = scenario.name or Path(args.scenario).name
        save_figure(genv.plot(res, title=f"{label}: {args.method}, clearance {clearance:g} m"),
                    args.plot)
        print(f"wrote {args.plot}")
    return 0


def _cmd_generate(args: argparse.Namespace) -> int:
    if args.shape is not None:  # building-like footprints on city blocks
        from .generate import building_scenario

        block = 10.0 if args.block is None else args.block
        scenario = building_scenario(args.obstacles, args.seed, shape=args.shape,
                                     goals=args.goals, clearance=args.clearance, block=block)
        write_scenario(scenario, args.out)
        xmin, ymin, xmax, ymax = scenario.bounds or (0, 0, 0, 0)
        print(f"wrote {args.out}: {len(scenario.obstacles)} {args.shape} buildings in "
              f"{xmax - xmin:g}x{ymax - ymin:g}, start {_fmt_point(scenario.start)}, "
              f"{len(scenario.goals)} goal(s)")
        return 0
    scenario = random_scenario(args.area, args.obstacles, args.seed, goals=args.goals,
                               clearance=args.clearance)
    write_scenario(scenario, args.out)
    print(f"wrote {args.out}: {len(scenario.obstacles)} obstacles in {args.area:g}x{args.area:g}, "
          f"start {_fmt_point(scenario.start)}, {len(scenario.goals)} goal(s)")
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    from .demo import run_demo
    from .plotting import plot, save_figure

    run = run_demo()
    sc = run.scenario
    print(f"igpath demo: {len(sc.obstacles)} random convex obstacles in 40x40 (seed 7), "
          f"clearance {run.env.clearance:g} (inflate), start {_fmt_point(sc.start)}, "
          f"goal {_fmt_point(sc.goals[0])}")
    for res in run.results:
        if res.success:
            print(f"  {res.method:<12} {res.status.value:<8} length {res.length:8.3f}  "
                  f"clearance {res.min_clearance:6.3f}  waypoints {len(res.path):3d}  "
                  f"{res.stats['seconds'] * 1e3:8.3f} ms")
        else:
            print(f"  {res.method:<12} {res.status.value:<8} {res.message}")
    save_figure(plot(run.env, run.results, start=sc.start, goal=sc.goals[0],
                     title=f"igpath demo: 40x40, clearance {run.env.clearance:g}"), args.out)
    print(f"wrote {args.out}")
    return 0 if any(r.success for r in run.results) else 1


def _mission_default(name: str) -> object:
    from .io.mission import MissionOptions

    return getattr(MissionOptions, name)


def _end_actions() -> list:
    from .io.mission import EndAction

    return list(EndAction)


def _output_suffixes() -> list[str]:
    from .io.registry import WRITERS, available_outputs

    return [s + (" (geographic)" if WRITERS[s].geographic else "") for s in available_outputs()]


def _attach_point_values(argv: Sequence[str]) -> list[str]:
    """Join ``--start -0.5,51.4`` into ``--start=-0.5,51.4``.

    argparse takes a value that starts with "-" and is not a plain number for an option, so
    a negative longitude would need the ``=`` form; this lets both forms work.
    """
    out: list[str] = []
    args = list(argv)
    k = 0
    while k < len(args):
        if args[k] in _POINT_OPTIONS and k + 1 < len(args) and args[k + 1].startswith("-"):
            out.append(f"{args[k]}={args[k + 1]}")
            k += 2
            continue
        out.append(args[k])
        k += 1
    return out


class _QuietPipe:
    """stdout that goes quiet when the reader leaves (``igpath plan ... | head``).

    The command keeps running, so its output files are still written; only the printing
    stops. ``broken`` records that it happened.
    """

    def __init__(self, stream: TextIO) -> None:
        self._stream = stream
        self.broken = False

    def write(self, text: str) -> int:
        if not self.broken:
            try:
                self._stream.write(text)
            except BrokenPipeError:
                self._silence()
        return len(text)

    def flush(self) -> None:
        if not self.broken:
            try:
                self._stream.flush()
            except BrokenPipeError:
                self._silence()

    def _silence(self) -> None:
        self.broken = True
        # Point the descriptor at /dev/null so that the interpreter's last flush is quiet too.
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, self._stream.fileno())
            os.close(devnull)
        except (OSError, ValueError):
            pass

    def __getattr__(self, name: str) -> object:
        return getattr(self._stream, name)


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line on stderr, exit status 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """Return the argument parser of the ``igpath`` command."""
    parser = _Parser(
        prog="igpath", description="Collision-free UAV paths among polygon obstacles.")
    parser.add_argument("--version", action="version", version=f"igpath {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("plan", help="plan paths for a scenario file")
    p.add_argument("scenario", help="scenario JSON file, a .geojson of no-fly zones (lon/lat), "
                                    "or an ED-269 / ED-318 geozone file")
    p.add_argument("--method", default=None, choices=[*available_methods(), "layered"],
                   help="planner (default: igp; layered for ED-269 / ED-318 geozone files)")
    p.add_argument("--format", default=None, choices=["ed269", "ed318", "geojson", "scenario"],
                   help="read the input as this format (default: told by suffix and content)")
    p.add_argument("--clearance", type=float, default=None,
                   help=f"safety threshold α (default: the scenario's, else "
                        f"{DEFAULT_CLEARANCE:g}); metres for .geojson")
    p.add_argument("--safety", default=Safety.INFLATE.value, choices=[s.value for s in Safety])
    p.add_argument("--model", default=None, choices=[m.value for m in ObstacleModel],
                   help="obstacle model: convex covers (hull, default) or the polygons "
                        "themselves (polygon; visgraph only)")
    p.add_argument("--obstacles", dest="model_alias", default=None,
                   choices=[m.value for m in ObstacleModel],
                   help="deprecated name of --model")
    p.add_argument("--time-limit", type=float, default=None, metavar="SECONDS",
                   help="give up on a goal after this long (status timeout)")
    p.add_argument("--compare", action="store_true",
                   help="also print each path's length ratio to the exact optimum (visgraph)")
    p.add_argument("-o", "--out", action="append", metavar="PATH",
                   help="write results; the suffix picks the format (repeatable): "
                        + ", ".join(_output_suffixes()))
    p.add_argument("--plot", metavar="PATH.png", help="draw the obstacles and paths")
    geo = p.add_argument_group("geographic scenarios (.geojson)")
    geo.add_argument("--start", metavar="LON,LAT", help="start (else the role 'start' Point)")
    geo.add_argument("--goal", metavar="LON,LAT", help="goal (else the role 'goal' Point)")
    geo.add_argument("--altitude", type=float, default=None,
                     help=f"mission altitude, metres above home (default "
                          f"{_mission_default('altitude'):g})")
    geo.add_argument("--speed", type=float, default=None, help="mission speed, m/s")
    geo.add_argument("--acceptance-radius", type=float, default=None,
                     help="waypoint acceptance radius, metres (default: the autopilot's)")
    geo.add_argument("--end", default=None, choices=[e.value for e in _end_actions()],
                     help=f"what the aircraft does at the goal (default "
                          f"{_mission_default('end')}; rtl flies home by the autopilot's "
                          "straight route, not around the zones)")
    from .threed.cli import add_3d_arguments
    add_3d_arguments(p)
    from .airspace.plan_cli import add_airspace_arguments
    add_airspace_arguments(p)
    p.set_defaults(func=_cmd_plan)

    g = sub.add_parser("generate", help="write a seeded random scenario like the paper's")
    g.add_argument("--area", type=float, default=40.0, help="side of the square area")
    g.add_argument("--obstacles", type=int, default=30, help="number of obstacles")
    g.add_argument("--seed", type=int, default=1)
    g.add_argument("--goals", type=int, default=1, help="number of random goals")
    g.add_argument("--clearance", type=float, default=DEFAULT_CLEARANCE)
    g.add_argument("--shape", choices=["lshape", "convex", "mixed"], default=None,
                   help="building-like footprints on a grid of city blocks (--area unused)")
    g.add_argument("--block", type=float, default=None,
                   help="with --shape: side of a city block (default 10)")
    g.add_argument("-o", "--out", required=True, metavar="PATH.json")
    g.set_defaults(func=_cmd_generate)

    d = sub.add_parser("demo", help="plan a built-in 40x40 example and draw it")
    d.add_argument("-o", "--out", default="igpath-demo.png", metavar="PATH.png")
    d.set_defaults(func=_cmd_demo)

    from .bench.cli import add_bench_parser
    add_bench_parser(sub)
    from .batch.cli import _add_batch_parser
    _add_batch_parser(sub)
    from .airspace.cli import add_zones_parser
    add_zones_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        0 on success, 1 when a path was not found, 2 on bad input.
    """
    argv = _attach_point_values(sys.argv[1:] if argv is None else argv)
    stdout = sys.stdout
    quiet = _QuietPipe(stdout)
    sys.stdout = quiet  # type: ignore[assignment]
    try:
        args = build_parser().parse_args(argv)
        return args.func(args)
    except InvalidInputError as exc:
        print(f"igpath: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"igpath: error: {exc}", file=sys.stderr)
        return 2
    finally:
        quiet.flush()
        sys.stdout = stdout


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
