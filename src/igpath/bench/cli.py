"""``igpath bench …``: the paper's simulation, the scaling study, 3-D and the other benchmarks.

``paper``, ``plot`` and ``scale`` reproduce and extend the paper's §IV; ``threed`` measures the
3-D planners; ``igp``, ``exact``,
``fairness``, ``soak``, ``geo`` and ``large`` each measure one promise of the README and exit
1 when they miss its bar (``--bar KEY=VALUE`` changes a limit). The heavy modules are imported
when a subcommand runs, so ``igpath --help`` stays fast.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ..cli_types import positive_int

__all__ = ["add_bench_parser"]


def _coverage(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if value > 1:
        value /= 100.0  # "30" means 30 %
    if not (0 < value <= 0.6):
        raise argparse.ArgumentTypeError(f"must be in (0, 0.6] (or a percentage), got {text!r}")
    return value


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (value > 0 and value < float("inf")):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text!r}")
    return value




def _cmd_paper(args: argparse.Namespace) -> int:
    from .figures import plot_paper
    from .paper import DEFAULT_COVERAGES, DEFAULT_GAPS, run_paper

    coverages = tuple(args.coverage) if args.coverage else DEFAULT_COVERAGES
    gaps = tuple(args.gap) if args.gap else DEFAULT_GAPS
    csv_path = run_paper(args.out, quick=args.quick, coverages=coverages, repeats=args.repeats,
                         seed=args.seed, n_targets=args.targets, gaps=gaps, seeds=args.seeds,
                         workers=args.workers, scheduler=args.scheduler)
    print(f"wrote {csv_path} and the scenario JSONs beside it")
    print((Path(args.out) / "summary.md").read_text(encoding="utf-8").rstrip())
    if not args.no_plot:
        for fig in plot_paper(args.out):
            print(f"wrote {fig}")
    return 0


def _cmd_plot(args: argparse.Namespace) -> int:
    from ..errors import InvalidInputError
    from .figures import plot_paper
    from .scale import plot_scale

    folder = Path(args.dir)
    drawn = []
    if (folder / "paper.csv").exists():
        drawn += plot_paper(folder)
    if (folder / "scale.csv").exists():
        drawn.append(plot_scale(folder))
    if not drawn:
        raise InvalidInputError(f"{folder}: no paper.csv or scale.csv (run 'igpath bench paper' "
                                "or 'igpath bench scale' first)")
    for fig in drawn:
        print(f"wrote {fig}")
    return 0


def _cmd_scale(args: argparse.Namespace) -> int:
    from .scale import plot_scale, run_scale

    csv_path = run_scale(args.out, quick=args.quick, repeats=args.repeats, seed=args.seed)
    print(f"wrote {csv_path}")
    print((Path(args.out) / "summary-scale.md").read_text(encoding="utf-8").rstrip())
    if not args.no_plot:
        print(f"wrote {plot_scale(args.out)}")
    return 0


def _cmd_navmesh(args: argparse.Namespace) -> int:
    from .navmesh import plot_navmesh, run_navmesh

    csv_path, verdicts = run_navmesh(args.out, quick=args.quick, sizes=args.size,
                                     queries=args.queries, seed=args.seed,
                                     compare=not args.no_compare)
    print(f"wrote {csv_path}")
    print((Path(args.out) / "summary-navmesh.md").read_text(encoding="utf-8").rstrip())
    if not args.no_plot:
        print(f"wrote {plot_navmesh(args.out)}")
    return 1 if any(v.startswith("MISSED") for v in verdicts) else 0


def _finish(out: str, name: str, status: int) -> int:
    """Print the summary a benchmark wrote and pass its exit status on."""
    folder = Path(out)
    print((folder / f"summary-{name}.md").read_text(encoding="utf-8").rstrip())
    print(f"wrote {folder / (name + '.json')} and {folder / ('summary-' + name + '.md')}")
    return status


def _cmd_soak(args: argparse.Namespace) -> int:
    from .soak import run_soak

    return _finish(args.out, "soak", run_soak(
        args.out, quick=args.quick, queries=args.queries, scenarios=args.scenarios,
        seed=args.seed, time_limit=args.time_limit, oracle=args.oracle, bars=args.bar))


def _cmd_igp(args: argparse.Namespace) -> int:
    from .igp import run_igp

    return _finish(args.out, "igp", run_igp(args.out, quick=args.quick, seeds=args.seeds,
                                            targets=args.targets, repeats=args.repeats,
                                            bars=args.bar))


def _cmd_exact(args: argparse.Namespace) -> int:
    from .exact import run_exact

    return _finish(args.out, "exact", run_exact(args.out, quick=args.quick,
                                                repeats=args.repeats, per_side=args.per_side,
                                                others=args.others, bars=args.bar))


def _cmd_fairness(args: argparse.Namespace) -> int:
    from .fairness import run_fairness

    return _finish(args.out, "fairness", run_fairness(args.out, quick=args.quick,
                                                      seed=args.seed, repeats=args.repeats,
                                                      bars=args.bar))


def _cmd_geo(args: argparse.Namespace) -> int:
    from .geo import run_geo

    return _finish(args.out, "geo", run_geo(args.out, quick=args.quick, seed=args.seed,
                                            repeats=args.repeats, bars=args.bar))


def _cmd_large(args: argparse.Namespace) -> int:
    from .large import run_large

    return _finish(args.out, "large", run_large(
        args.out, quick=args.quick, sizes=args.sizes, queries=args.queries,
        other_queries=args.other_queries, seed=args.seed, time_limit=args.time_limit,
        prepare_timeout=args.prepare_timeout, memory_cap_gb=args.memory_cap,
        methods=args.methods, bars=args.bar))


def _common(p: argparse.ArgumentParser, quick: str, seed: int) -> None:
    """Add the options every judged benchmark has: output folder, size, seed, bars."""
    p.add_argument("--out", required=True, metavar="DIR", help="output folder")
    p.add_argument("--quick", action="store_true", help=quick)
    p.add_argument("--seed", type=int, default=seed, help=f"seed (default {seed})")
    p.add_argument("--bar", action="append", metavar="KEY=VALUE",
                   help="change a bar's limit (repeatable; the summary lists the keys)")


def _add_judged(sub: argparse._SubParsersAction) -> None:
    """Add the benchmarks that judge themselves against a bar (exit 1 when one is missed)."""
    i = sub.add_parser("igp", help="igp on dense-40/sparse-100 maps; bars: median query <= 1 ms,"
                                   " 100 %% SUCCESS, length ratio median <= 1.01, p95 <= 1.05")
    _common(i, "one map per kind, 8 targets (seconds)", 0)
    i.add_argument("--seeds", type=positive_int, default=None,
                   help="maps per kind, seeds 0..n-1 (default 5)")
    i.add_argument("--targets", type=positive_int, default=None,
                   help="targets per map (default 50)")
    i.add_argument("--repeats", type=positive_int, default=None,
                   help="timings per query, fastest kept (default 3)")
    i.set_defaults(func=_cmd_igp)

    e = sub.add_parser("exact", help="visgraph speed and memory, 10-500 obstacles, against "
                                     "extremitypathfinder and pyvisgraph where installed")
    _common(e, "two small maps (seconds)", 2024)
    e.add_argument("--repeats", type=positive_int, default=None,
                   help="preparations per map, median kept (default 5)")
    e.add_argument("--per-side", type=positive_int, default=None,
                   help="targets per side of the sweep (default 6)")
    e.add_argument("--no-others", dest="others", action="store_false",
                   help="do not run the other exact planners")
    e.set_defaults(func=_cmd_exact)

    f = sub.add_parser("fairness", help="grid A* against the pathfinding package on the same "
                                        "grids; bars: within 2x, equal lengths")
    _common(f, "one environment, two targets (seconds)", 11)
    f.add_argument("--repeats", type=positive_int, default=None,
                   help="timings per query, median kept (default 9)")
    f.set_defaults(func=_cmd_fairness)

    g = sub.add_parser("geo", help="lon/lat zone fields 5-340 km across; bars: every route "
                                   "planned, geodesic clearance kept")
    _common(g, "two small fields (seconds)", 11)
    g.add_argument("--repeats", type=positive_int, default=None,
                   help="repeats per case, median kept (default 3)")
    g.set_defaults(func=_cmd_geo)

    lg = sub.add_parser("large", help="10 to 10,000 obstacles; bars at the largest: prepare "
                                      "<= 2 s, igp median <= 20 ms")
    _common(lg, "10 and 100 obstacles (seconds)", 0)
    lg.add_argument("--sizes", type=positive_int, nargs="+", default=None,
                    help="obstacle counts (default 10 100 1000 10000)")
    lg.add_argument("--queries", type=positive_int, default=None,
                    help="igp queries per size (default 50)")
    lg.add_argument("--other-queries", type=positive_int, default=10,
                    help="queries per size for the other methods (default 10)")
    lg.add_argument("--time-limit", type=_positive_float, default=10.0,
                    help="seconds per query (default 10)")
    lg.add_argument("--prepare-timeout", type=_positive_float, default=300.0,
                    help="seconds allowed to prepare another method in its child process")
    lg.add_argument("--memory-cap", type=_positive_float, default=4.0,
                    help="address-space cap of that child process, GiB (default 4)")
    lg.add_argument("--methods", nargs="*", default=None,
                    help="other methods timed beside igp (default: every registered one)")
    lg.set_defaults(func=_cmd_large)

    k = sub.add_parser("soak", help="100,000 checked queries of every method; bars: no invalid "
                                    "path, no exception, igp/visgraph never FAILED if solvable")
    _common(k, "1,000 queries on 10 scenarios (seconds)", 0)
    k.add_argument("--queries", type=positive_int, default=None,
                   help="queries in total over all methods (default 100,000; 1,000 quick)")
    k.add_argument("--scenarios", type=positive_int, default=None,
                   help="random scenarios (default 200; 10 quick)")
    k.add_argument("--time-limit", type=_positive_float, default=5.0,
                   help="seconds per query (default 5)")
    k.add_argument("--no-oracle", dest="oracle", action="store_false",
                   help="skip the brute-force solvability check")
    k.set_defaults(func=_cmd_soak)


def _cmd_threed(args: argparse.Namespace) -> int:
    from .threed import run_threed

    csv_path, ok = run_threed(args.out, quick=args.quick, queries=args.queries,
                              repeats=args.repeats, seed=args.seed)
    print(f"wrote {csv_path}")
    print((Path(args.out) / "threed.md").read_text(encoding="utf-8").rstrip())
    return 0 if ok else 1


def _cmd_pathcheck(args: argparse.Namespace) -> int:
    from .pathcheck import run_pathcheck

    csv_path, missed = run_pathcheck(args.out, quick=args.quick, sizes=args.sizes,
                                     queries=args.queries, repeats=args.repeats)
    print(f"wrote {csv_path}")
    print((Path(args.out) / "summary-pathcheck.md").read_text(encoding="utf-8").rstrip())
    return 1 if missed else 0


def _cmd_speed(args: argparse.Namespace) -> int:
    from .speed import profile_queries, run_speed

    csv_path, missed = run_speed(args.out, quick=args.quick, repeats=args.repeats,
                                 seeds=args.seeds, targets=args.targets, sizes=args.sizes)
    print(f"wrote {csv_path}")
    print((Path(args.out) / "summary-speed.md").read_text(encoding="utf-8").rstrip())
    if args.profile:
        print(profile_queries())
    return 1 if missed else 0


def add_bench_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``bench`` and its subcommands to the ``igpath`` subcommands.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``parser.add_subparsers()`` returned in :func:`igpath.cli.build_parser`.

    Returns
    -------
    argparse.ArgumentParser
        The ``bench`` parser.
    """
    bench = subparsers.add_parser("bench", help="reproduce the paper's simulation (Figs 7-9) "
                                  "and run the benchmarks")
    sub = bench.add_subparsers(dest="bench_command", required=True)

    p = sub.add_parser("paper", help="run the §IV sweep: scenario JSONs, paper.csv, figures")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder")
    p.add_argument("--quick", action="store_true", help="a small run (under a minute)")
    p.add_argument("--coverage", type=_coverage, action="append", metavar="C",
                   help="share of the area covered, e.g. 0.2 or 20 (repeatable; "
                        "default: 0.2 and 0.3)")
    p.add_argument("--repeats", type=positive_int, default=None,
                   help="repeats per query, median kept (default 7; 2 with --quick)")
    p.add_argument("--targets", type=positive_int, default=None,
                   help="targets per environment (default 12; 3 with --quick)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--gap", type=_positive_float, action="append", metavar="G",
                   help="smallest distance between obstacles (repeatable; default 3.0, the "
                        "paper's setup where the unit-grid A* reaches every target, and 1.05, "
                        "the 'tight' variant just above twice the clearance 0.5)")
    p.add_argument("--seeds", type=positive_int, default=1, metavar="N",
                   help="run seeds SEED..SEED+N-1 (in parallel) and summarise over them")
    p.add_argument("--workers", type=positive_int, default=None, metavar="N",
                   help="local worker processes for the seeds (default: every core)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run the seeds on Dask: 'local' or tcp://HOST:PORT")
    p.add_argument("--no-plot", action="store_true", help="skip the figures")
    p.set_defaults(func=_cmd_paper)

    q = sub.add_parser("plot", help="draw fig7-9.png (and scale.png) from the CSVs in DIR")
    q.add_argument("dir", metavar="DIR")
    q.set_defaults(func=_cmd_plot)

    s = sub.add_parser("scale", help="query time vs obstacle count and vs area (log-log)")
    s.add_argument("--out", required=True, metavar="DIR", help="output folder")
    s.add_argument("--quick", action="store_true", help="small sweeps (seconds)")
    s.add_argument("--repeats", type=positive_int, default=None,
                   help="repeats per query (default 3; 1 with --quick)")
    s.add_argument("--seed", type=int, default=1)
    s.add_argument("--no-plot", action="store_true", help="skip scale.png")
    s.set_defaults(func=_cmd_scale)

    n = sub.add_parser("navmesh", help="polyanya from 100 to 100,000 L-shaped obstacles: "
                                       "prepare, query, memory (exit 1 on a missed bar)")
    n.add_argument("--out", required=True, metavar="DIR", help="output folder")
    n.add_argument("--quick", action="store_true", help="100 to 1,000 obstacles only")
    n.add_argument("--size", type=positive_int, action="append", metavar="N",
                   help="an obstacle count (repeatable; default 100 ... 100,000)")
    n.add_argument("--queries", type=positive_int, default=None,
                   help="cross-map queries per size (default 5; 3 with --quick)")
    n.add_argument("--seed", type=int, default=0)
    n.add_argument("--no-compare", action="store_true",
                   help="skip visgraph and extremitypathfinder")
    n.add_argument("--no-plot", action="store_true", help="skip navmesh.png")
    n.set_defaults(func=_cmd_navmesh)
    _add_judged(sub)

    t = sub.add_parser("threed", help="3-D: layered and single-level planners on a city map")
    t.add_argument("--out", required=True, metavar="DIR", help="output folder")
    t.add_argument("--quick", action="store_true", help="120 buildings, 4 queries (seconds)")
    t.add_argument("--queries", type=positive_int, default=None,
                   help="queries (default 30; 4 with --quick)")
    t.add_argument("--repeats", type=positive_int, default=None,
                   help="repeats per query (default 3; 1 with --quick)")
    t.add_argument("--seed", type=int, default=1)
    t.set_defaults(func=_cmd_threed)

    v = sub.add_parser("speed", help="query and path-check times vs grid planners, with and "
                                     "without the compiled kernels (issue 14's bars)")
    v.add_argument("--out", required=True, metavar="DIR", help="output folder")
    v.add_argument("--quick", action="store_true", help="small maps only (seconds)")
    v.add_argument("--repeats", type=positive_int, default=None,
                   help="timings per query (default 5; 1 with --quick)")
    v.add_argument("--seeds", type=positive_int, default=None, help="maps per kind (3)")
    v.add_argument("--targets", type=positive_int, default=None, help="queries per map (20)")
    v.add_argument("--sizes", type=positive_int, nargs="*", default=None,
                   help="obstacle counts of the large maps (default 500 10000)")
    v.add_argument("--profile", action="store_true",
                   help="also print cProfile's top functions of one igp and visgraph query")
    v.set_defaults(func=_cmd_speed)

    c = sub.add_parser("pathcheck", help="the path check and leg test of cross-map polyanya "
                                         "paths at 10,000 and 100,000 obstacles, kernels on/off")
    c.add_argument("--out", required=True, metavar="DIR", help="output folder")
    c.add_argument("--quick", action="store_true", help="1,000 obstacles only (seconds)")
    c.add_argument("--sizes", type=positive_int, nargs="*", default=None,
                   help="obstacle counts (default 10000 100000)")
    c.add_argument("--queries", type=positive_int, default=3, help="queries per size (3)")
    c.add_argument("--repeats", type=positive_int, default=None,
                   help="timings per path (default 7; 3 with --quick)")
    c.set_defaults(func=_cmd_pathcheck)

    from .batch import add_batch_bench_parser
    add_batch_bench_parser(sub)
    return bench
