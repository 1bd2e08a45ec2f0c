"""``igpath bench paper | plot | scale | threed``: the paper's simulation, scaling, 3-D.

The heavy modules are imported when a subcommand runs, so ``igpath --help`` stays fast.
"""

from __future__ import annotations

import argparse
from pathlib import Path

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


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {text!r}")
    return value


def _cmd_paper(args: argparse.Namespace) -> int:
    from .figures import plot_paper
    from .paper import DEFAULT_COVERAGES, run_paper

    coverages = tuple(args.coverage) if args.coverage else DEFAULT_COVERAGES
    csv_path = run_paper(args.out, quick=args.quick, coverages=coverages, repeats=args.repeats,
                         seed=args.seed, n_targets=args.targets, gap=args.gap)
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


def _cmd_threed(args: argparse.Namespace) -> int:
    from .threed import run_threed

    csv_path, ok = run_threed(args.out, quick=args.quick, queries=args.queries,
                              repeats=args.repeats, seed=args.seed)
    print(f"wrote {csv_path}")
    print((Path(args.out) / "threed.md").read_text(encoding="utf-8").rstrip())
    return 0 if ok else 1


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
    """Add ``bench`` (with ``paper``, ``plot``, ``scale``) to the ``igpath`` subcommands.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``parser.add_subparsers()`` returned in :func:`igpath.cli.build_parser`.

    Returns
    -------
    argparse.ArgumentParser
        The ``bench`` parser.
    """
    bench = subparsers.add_parser("bench", help="reproduce the paper's simulation (Figs 7-9)")
    sub = bench.add_subparsers(dest="bench_command", required=True)

    p = sub.add_parser("paper", help="run the §IV sweep: scenario JSONs, paper.csv, figures")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder")
    p.add_argument("--quick", action="store_true", help="a small run (under a minute)")
    p.add_argument("--coverage", type=_coverage, action="append", metavar="C",
                   help="share of the area covered, e.g. 0.2 or 20 (repeatable; "
                        "default: 0.2 and 0.3)")
    p.add_argument("--repeats", type=_positive_int, default=None,
                   help="repeats per query, median kept (default 7; 2 with --quick)")
    p.add_argument("--targets", type=_positive_int, default=None,
                   help="targets per environment (default 12; 3 with --quick)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--gap", type=_positive_float, default=1.05,
                   help="smallest distance between obstacles (default 1.05, just above twice "
                        "the clearance 0.5)")
    p.add_argument("--no-plot", action="store_true", help="skip the figures")
    p.set_defaults(func=_cmd_paper)

    q = sub.add_parser("plot", help="draw fig7-9.png (and scale.png) from the CSVs in DIR")
    q.add_argument("dir", metavar="DIR")
    q.set_defaults(func=_cmd_plot)

    s = sub.add_parser("scale", help="query time vs obstacle count and vs area (log-log)")
    s.add_argument("--out", required=True, metavar="DIR", help="output folder")
    s.add_argument("--quick", action="store_true", help="small sweeps (seconds)")
    s.add_argument("--repeats", type=_positive_int, default=None,
                   help="repeats per query (default 3; 1 with --quick)")
    s.add_argument("--seed", type=int, default=1)
    s.add_argument("--no-plot", action="store_true", help="skip scale.png")
    s.set_defaults(func=_cmd_scale)

    t = sub.add_parser("threed", help="3-D: layered and single-level planners on a city map")
    t.add_argument("--out", required=True, metavar="DIR", help="output folder")
    t.add_argument("--quick", action="store_true", help="120 buildings, 4 queries (seconds)")
    t.add_argument("--queries", type=_positive_int, default=None,
                   help="queries (default 30; 4 with --quick)")
    t.add_argument("--repeats", type=_positive_int, default=None,
                   help="repeats per query (default 3; 1 with --quick)")
    t.add_argument("--seed", type=int, default=1)
    t.set_defaults(func=_cmd_threed)

    v = sub.add_parser("speed", help="query and path-check times vs grid planners, with and "
                                     "without the compiled kernels (issue 14's bars)")
    v.add_argument("--out", required=True, metavar="DIR", help="output folder")
    v.add_argument("--quick", action="store_true", help="small maps only (seconds)")
    v.add_argument("--repeats", type=_positive_int, default=None,
                   help="timings per query (default 5; 1 with --quick)")
    v.add_argument("--seeds", type=_positive_int, default=None, help="maps per kind (3)")
    v.add_argument("--targets", type=_positive_int, default=None, help="queries per map (20)")
    v.add_argument("--sizes", type=_positive_int, nargs="*", default=None,
                   help="obstacle counts of the large maps (default 500 10000)")
    v.add_argument("--profile", action="store_true",
                   help="also print cProfile's top functions of one igp and visgraph query")
    v.set_defaults(func=_cmd_speed)
    return bench
