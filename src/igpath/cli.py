"""The command line: ``igpath plan | generate | demo`` (also ``python -m igpath``).

Exit codes: 0 success, 1 no path found (or the planner failed), 2 bad input (one line on
stderr, no traceback).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

import numpy as np

from . import __version__
from .environment import Environment
from .errors import InvalidInputError
from .generate import random_scenario
from .io.results import PlanOutput, write_output
from .io.scenario_json import read_scenario, write_scenario
from .options import ObstacleModel, Safety
from .planning.base import PlanResult
from .planning.registry import available_methods

__all__ = ["main", "build_parser"]


def _fmt_point(p: np.ndarray) -> str:
    return f"({p[0]:.6g}, {p[1]:.6g})"


def _ratio_text(res: PlanResult) -> str:
    ratio = res.ratio_to_optimal
    if ratio is None or res.optimal_length is None:
        return "ratio to optimum: n/a (the exact planner did not finish)"
    return f"ratio to optimum: {ratio:.6f} (optimal length {res.optimal_length:.6g})"


def _cmd_plan(args: argparse.Namespace) -> int:
    scenario = read_scenario(args.scenario)
    clearance = args.clearance if args.clearance is not None else (
        scenario.clearance if scenario.clearance is not None else 0.5)
    env = Environment(scenario.obstacles, clearance=clearance, safety=args.safety,
                      bounds=scenario.bounds)
    results = [env.plan(scenario.start, goal, args.method, obstacles=args.obstacles,
                        compare=args.compare) for goal in scenario.goals]
    if env.merged:
        groups = ", ".join("+".join(map(str, g)) for g in env.merged)
        print(f"merged touching obstacles: {groups}")
    ok = True
    for goal, res in zip(scenario.goals, results, strict=True):
        seconds = res.stats.get("seconds", float("nan"))
        if res.success:
            print(f"goal {_fmt_point(goal)}: {res.status.value}, length {res.length:.6g}, "
                  f"clearance {res.min_clearance:.4g}, {len(res.path)} waypoints, "
                  f"{seconds * 1e3:.3f} ms")
            if args.compare:
                print("  " + _ratio_text(res))
            print("  waypoints: " + " ".join(_fmt_point(p) for p in res.path))
        else:
            ok = False
            print(f"goal {_fmt_point(goal)}: {res.status.value} ({res.message}), "
                  f"{seconds * 1e3:.3f} ms")
    output = PlanOutput(results, scenario.goals, scenario.start, env.obstacles)
    for path in args.out or []:
        write_output(path, output)
    if args.plot:
        from .plotting import plot, save_figure

        save_figure(plot(env, results, start=scenario.start, goal=scenario.goals[0],
                         title=f"{args.method}, clearance {clearance:g}"), args.plot)
    return 0 if ok else 1


def _cmd_generate(args: argparse.Namespace) -> int:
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
          f"clearance 0.5 (inflate), start {_fmt_point(sc.start)}, goal {_fmt_point(sc.goals[0])}")
    for res in run.results:
        if res.success:
            print(f"  {res.method:<12} {res.status.value:<8} length {res.length:8.3f}  "
                  f"clearance {res.min_clearance:6.3f}  waypoints {len(res.path):3d}  "
                  f"{res.stats['seconds'] * 1e3:8.3f} ms")
        else:
            print(f"  {res.method:<12} {res.status.value:<8} {res.message}")
    save_figure(plot(run.env, run.results, start=sc.start, goal=sc.goals[0],
                     title="igpath demo: 40x40, clearance 0.5"), args.out)
    print(f"wrote {args.out}")
    return 0 if any(r.success for r in run.results) else 1


def build_parser() -> argparse.ArgumentParser:
    """Return the argument parser of the ``igpath`` command."""
    parser = argparse.ArgumentParser(
        prog="igpath", description="Collision-free UAV paths among polygon obstacles.")
    parser.add_argument("--version", action="version", version=f"igpath {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("plan", help="plan paths for a scenario file")
    p.add_argument("scenario", help="scenario JSON file")
    p.add_argument("--method", default="igp", choices=available_methods())
    p.add_argument("--clearance", type=float, default=None,
                   help="safety threshold α (default: the scenario's, else 0.5)")
    p.add_argument("--safety", default=Safety.INFLATE.value, choices=[s.value for s in Safety])
    p.add_argument("--obstacles", default=ObstacleModel.HULL.value,
                   choices=[m.value for m in ObstacleModel],
                   help="obstacle model: convex covers (hull) or the polygons themselves "
                        "(polygon; visgraph only)")
    p.add_argument("--compare", action="store_true",
                   help="also print each path's length ratio to the exact optimum (visgraph)")
    p.add_argument("-o", "--out", action="append", metavar="PATH",
                   help="write results; the suffix picks the format (repeatable)")
    p.add_argument("--plot", metavar="PATH.png", help="draw the obstacles and paths")
    p.set_defaults(func=_cmd_plan)

    g = sub.add_parser("generate", help="write a seeded random scenario like the paper's")
    g.add_argument("--area", type=float, default=40.0, help="side of the square area")
    g.add_argument("--obstacles", type=int, default=30, help="number of obstacles")
    g.add_argument("--seed", type=int, default=1)
    g.add_argument("--goals", type=int, default=1, help="number of random goals")
    g.add_argument("--clearance", type=float, default=0.5)
    g.add_argument("-o", "--out", required=True, metavar="PATH.json")
    g.set_defaults(func=_cmd_generate)

    d = sub.add_parser("demo", help="plan a built-in 40x40 example and draw it")
    d.add_argument("-o", "--out", default="igpath-demo.png", metavar="PATH.png")
    d.set_defaults(func=_cmd_demo)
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
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except InvalidInputError as exc:
        print(f"igpath: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"igpath: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
