"""``igpath batch SCENARIO QUERIES -o RESULTS``: many queries on every core, or on Dask.

Exit codes: 0 when every query has a successful row, 1 when every query has a row but some
did not succeed (no path, failed, timeout, invalid), 2 on bad input (nothing planned), 130
when interrupted (the results file holds the rows done; run again with ``--resume``).
"""

from __future__ import annotations

import argparse
import sys

__all__ = ["_add_batch_parser"]


def _load(args: argparse.Namespace):
    """Return the environment (or geographic zones) and the geographic options asked for.

    The options are None for planar and prism scenarios (they are set on the environment);
    for GeoJSON zones and geozone files (ED-269 / ED-318) they are the clearance (metres)
    and the 3-D settings, which apply to queries with altitudes.
    """
    from ..airspace.plan_cli import refuse_airspace_options
    from ..environment import Environment
    from ..errors import InvalidInputError
    from ..io.formats.geozones_reader import GEOZONE_FORMATS
    from ..io.registry import reader_for

    spec = reader_for(args.scenario)
    if spec.name in GEOZONE_FORMATS or spec.name == "geojson":
        if args.safety != "inflate":
            raise InvalidInputError("--safety: geographic scenarios use 'inflate' (the "
                                    "clearance is a guarantee)")
        if spec.name == "geojson":
            refuse_airspace_options(args)
        return spec.read(args.scenario), _geo_options(args, spec.name in GEOZONE_FORMATS)
    refuse_airspace_options(args)
    from ..io.scenario_json import parse_json, read_scenario, read_text
    from ..threed.scenario import is_3d_scenario

    if is_3d_scenario(parse_json(read_text(args.scenario), str(args.scenario))):
        return _load_3d(args), None
    _refuse_3d_options(args)
    scenario = read_scenario(args.scenario)
    clearance = args.clearance if args.clearance is not None else (
        scenario.clearance if scenario.clearance is not None else 0.5)
    return Environment(scenario.obstacles, clearance=clearance, safety=args.safety,
                       bounds=scenario.bounds), None


def _geo_options(args: argparse.Namespace, geozones: bool) -> dict:
    """Return a geographic batch's clearance and the 3-D settings given on the command line."""
    options: dict = {"clearance": 0.5 if args.clearance is None else args.clearance}
    for name in ("band", "vertical_clearance"):
        if getattr(args, name) is not None:
            options[name] = getattr(args, name)
    if geozones:
        options.update(at=args.at, authorised=tuple(args.authorised or ()),
                       home_amsl_m=args.home_amsl)
    return options


def _load_3d(args: argparse.Namespace):
    """Return the Environment3D of a 3-D scenario file (prisms, band), as ``igpath plan``."""
    from ..errors import InvalidInputError
    from ..io.scenario_json import parse_json, read_text
    from ..threed.scenario import Scenario3D

    if args.safety != "inflate":
        raise InvalidInputError("--safety: 3-D scenarios use 'inflate' (the clearance is a "
                                "guarantee)")
    try:
        scenario = Scenario3D.from_dict(parse_json(read_text(args.scenario), str(args.scenario)))
    except InvalidInputError as exc:
        raise InvalidInputError(f"{args.scenario}: {exc}") from None
    return scenario.environment(args.clearance, args.vertical_clearance, args.band)


def _refuse_3d_options(args: argparse.Namespace) -> None:
    from ..errors import InvalidInputError
    from ..threed.cli import defaults_only

    if not defaults_only(args) or args.method == "layered":
        raise InvalidInputError("--band, --vertical-clearance, --climb-cost, --descent-cost, "
                                "--method layered: only for 3-D scenarios (prisms) and "
                                "geographic queries with altitudes")


def _cost_options(args: argparse.Namespace) -> dict[str, float]:
    """Return the climb and descent costs that differ from the default (3-D plans only)."""
    return {k: v for k, v in (("climb_cost", args.climb_cost),
                              ("descent_cost", args.descent_cost)) if v != 1.0}


def _cmd_batch(args: argparse.Namespace) -> int:
    from .progress import BatchProgress
    from .results import check_results_path
    from .runner import plan_to_file

    progress = BatchProgress(0)
    try:
        env, geo = _load(args)
        check_results_path(args.out, geo is not None)
        # Geographic zones: their exact shapes by polyanya (layered with altitudes) unless
        # asked otherwise, as igpath plan.
        summary = plan_to_file(env, args.queries, args.out, args.method, workers=args.workers,
                               scheduler=args.scheduler, resume=args.resume,
                               progress=progress, model=args.model,
                               time_limit=args.time_limit, **(geo or {}),
                               **_cost_options(args))
    except KeyboardInterrupt as exc:
        done = getattr(exc, "summary", None)
        rows = f"{done.written:,} rows" if done is not None else "the rows done"
        print(f"igpath: interrupted; {args.out} holds {rows} of this run (run again with "
              "--resume to add the rest)", file=sys.stderr)
        return 130
    statuses = ", ".join(f"{k} {v:,}" for k, v in sorted(summary.statuses.items())) or "none"
    skipped = f" ({summary.skipped:,} already there, skipped)" if summary.skipped else ""
    print(f"wrote {summary.written:,} rows to {args.out}{skipped} in {summary.seconds:.1f} s "
          f"({summary.rows_per_second:,.0f} rows/s): {statuses}")
    # Rows of earlier runs (--resume) that belong to ids of this table count too.
    failed = sum(v for k, v in (summary.statuses + summary.earlier).items() if k != "success")
    return 0 if failed == 0 else 1


def _add_batch_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``batch`` to the ``igpath`` subcommands.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``parser.add_subparsers()`` returned in :func:`igpath.cli.build_parser`.

    Returns
    -------
    argparse.ArgumentParser
        The ``batch`` parser.
    """
    from ..airspace.plan_cli import add_airspace_arguments
    from ..cli_types import positive_int
    from ..options import ObstacleModel, Safety
    from ..planning.registry import available_methods
    from ..threed.cli import add_3d_arguments
    from ..threed.front import LAYERED

    p = subparsers.add_parser(
        "batch", help="plan a table of queries on every core (or a Dask cluster)",
        description="Plan every query of QUERIES (CSV or Parquet: id,start_x,start_y,goal_x,"
                    "goal_y, or id,start_lon,start_lat,goal_lon,goal_lat for geographic "
                    "zones; start_z and goal_z for a 3-D scenario of prisms, or altitudes "
                    "above home in metres for geographic zones, which a geozone file "
                    "needs) and stream one row per query to RESULTS (.csv, .parquet, or "
                    ".geojson for geographic scenarios).")
    p.add_argument("scenario", help="scenario JSON file (2-D, or 3-D with prisms), a .geojson "
                                    "of no-fly zones (lon/lat), or an ED-269 / ED-318 "
                                    "geozone file")
    p.add_argument("queries", help="query table: .csv or .parquet")
    p.add_argument("-o", "--out", required=True, metavar="RESULTS",
                   help="results file; the suffix picks the format")
    p.add_argument("--method", default=None, choices=[*available_methods(), LAYERED],
                   help="the planner (default igp; polyanya for geographic zones, layered "
                        "with altitudes; layered: 3-D scenarios; any other method plans a 3-D "
                        "query at one cruise level)")
    p.add_argument("--workers", type=positive_int, default=None, metavar="N",
                   help="worker processes (default: every core); with --scheduler local, the "
                        "cluster's workers")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run on Dask: 'local' starts a LocalCluster, tcp://HOST:PORT uses a "
                        "running dask.distributed scheduler (pip install 'igpath[dask]')")
    p.add_argument("--resume", action="store_true",
                   help="keep the rows already in RESULTS, skip their ids, add the rest")
    p.add_argument("--clearance", type=float, default=None,
                   help="safety threshold α (default: the scenario's, else 0.5); metres for "
                        ".geojson")
    p.add_argument("--safety", default=Safety.INFLATE.value, choices=[s.value for s in Safety])
    p.add_argument("--model", "--obstacles", dest="model", default=None,
                   choices=[m.value for m in ObstacleModel],
                   help="obstacle model: convex covers (hull, default) or the polygons "
                        "themselves (polygon; visgraph only)")
    p.add_argument("--time-limit", type=float, default=None, metavar="SECONDS",
                   help="give up on a query after this long (status timeout)")
    add_3d_arguments(p)
    add_airspace_arguments(p)
    p.set_defaults(func=_cmd_batch)
    return p
