"""``igpath bench batch``: rows per second of ``igpath batch`` with 1, 2, ... local workers.

One seeded dense 40×40 map (the paper's, :func:`igpath.bench.paper.make_environment`) and
random queries on it, every end point outside the grown obstacles, so every row is planned.
The queries are split into rounds; in each round the same queries are planned three ways,
side by side: ``env.plan`` in a loop (the baseline), then :func:`igpath.batch.plan_to_file`
to a CSV with each worker count, each round starting with another of them. A round's times
include starting the pool and writing the file. Reported: rows per second (median over
rounds); the speed-up of each worker count over one worker and the overhead per query of the
one-worker batch against the loop, both as the median over rounds of the ratio within a
round (the speed of these VMs drifts over seconds).

Bars (on a 2-core machine): 2 workers at least 1.7× one worker; overhead at most 10 % of the
query time. The command exits 1 when a bar is missed.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import time
from pathlib import Path
from typing import TextIO

import numpy as np
import shapely

from ..environment import Environment
from .records import prepare_run, provenance, write_csv

__all__ = ["run_batch_bench", "random_free_queries", "add_batch_bench_parser",
           "SPEEDUP_BAR", "OVERHEAD_BAR", "BATCH_COLUMNS"]

#: Two workers must plan at least this many times as many rows per second as one.
SPEEDUP_BAR = 1.7
#: The one-worker batch may spend at most this share of the query time on top of it.
OVERHEAD_BAR = 0.10

BATCH_COLUMNS = ["round", "config", "workers", "queries", "seconds", "rows_per_second",
                 "per_query_ms", "cpu_ms_per_query", "successes"]


def _cpu() -> float:
    """CPU seconds of this process and of its finished children (the pool's workers)."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def random_free_queries(env: Environment, n: int, seed: int, area: float = 40.0
                        ) -> list[tuple[str, tuple[float, float], tuple[float, float]]]:
    """Return ``n`` seeded queries whose end points lie outside every grown obstacle.

    Parameters
    ----------
    env : Environment
        The map.
    n : int
        How many.
    seed : int
        The random seed.
    area : float
        Side of the square area; points are drawn from [0.5, area - 0.5]².

    Returns
    -------
    list of (id, start, goal)
    """
    rng = np.random.default_rng(seed)
    union = shapely.union_all([shapely.Polygon(c) for c in env.covers])
    shapely.prepare(union)
    points: list[np.ndarray] = []
    need = 2 * n
    while len(points) < need:
        cand = rng.uniform(0.5, area - 0.5, size=(max(need, 1000), 2))
        free = ~shapely.intersects(union, shapely.points(cand))
        points.extend(cand[free][: need - len(points)])
    pts = np.array(points)
    return [(f"q{i}", tuple(pts[2 * i].tolist()), tuple(pts[2 * i + 1].tolist()))
            for i in range(n)]


def _loop(env: Environment, queries: list) -> tuple[float, float, int]:
    t0, c0 = time.perf_counter(), _cpu()
    ok = 0
    for _, start, goal in queries:
        ok += env.plan(start, goal).success
    return time.perf_counter() - t0, _cpu() - c0, ok


def _batch(env: Environment, queries: list, workers: int, out: Path
           ) -> tuple[float, float, int]:
    from ..batch import plan_to_file
    from ..batch.queries import QueryList

    table = QueryList(queries)  # in memory: the file reading is not what is measured
    t0, c0 = time.perf_counter(), _cpu()
    summary = plan_to_file(env, table, out, workers=workers)  # joins its workers
    return time.perf_counter() - t0, _cpu() - c0, summary.statuses.get("success", 0)


def run_batch_bench(out: str | Path, *, quick: bool = False, queries: int | None = None,
                    rounds: int | None = None, workers: tuple[int, ...] | None = None,
                    seed: int = 1, stream: TextIO | None = None) -> tuple[Path, bool]:
    """Run the benchmark; write ``batch.csv`` and ``summary-batch.md`` to ``out``.

    Parameters
    ----------
    out : path-like
        Output folder (created).
    quick : bool
        A small run (1,200 queries in 2 rounds) for tests; its times are noisy.
    queries : int, optional
        Queries in all (default 100,000; 1,200 when quick).
    rounds : int, optional
        Rounds the queries are split into (default 10; 2 when quick).
    workers : tuple of int, optional
        Worker counts (default 1, 2 and every core count above, up to 8).
    seed : int
        The map's and the queries' seed.
    stream : file, optional
        Where progress lines go (default: nowhere).

    Returns
    -------
    pathlib.Path, bool
        The CSV written, and whether both bars were met.
    """
    from ..batch.local import default_workers
    from .paper import environment_specs, make_environment

    folder, rounds = prepare_run(out, rounds, 2 if quick else 10)
    load_at_start = " ".join(f"{v:.2f}" for v in os.getloadavg()) \
        if hasattr(os, "getloadavg") else "n/a"
    total = queries if queries is not None else (1200 if quick else 100_000)
    cores = default_workers()
    counts = workers or tuple(sorted({1, 2, *range(3, min(cores, 8) + 1)}))
    spec = next(s for s in environment_specs((0.2,)) if s.kind == "dense")
    env, scenario, _ = make_environment(spec, seed, 1)
    planned = random_free_queries(env, total, seed)
    rows = []
    per_round = math.ceil(total / rounds)
    for r in range(rounds):
        part = planned[r * per_round:(r + 1) * per_round]
        if not part:
            break
        configs = [("loop", 0)] + [(f"batch-{w}", w) for w in counts]
        # Each round starts with another configuration: none is always first (these VMs'
        # speed drifts over seconds), and the ratios below are taken within a round.
        shift = r % len(configs)
        for name, w in configs[shift:] + configs[:shift]:
            if name == "loop":
                seconds, cpu, ok = _loop(env, part)
            else:
                seconds, cpu, ok = _batch(env, part, w, folder / "batch-rows.csv")
            rows.append({"round": r, "config": name, "workers": w, "queries": len(part),
                         "seconds": seconds, "rows_per_second": len(part) / seconds,
                         "per_query_ms": seconds / len(part) * 1e3,
                         "cpu_ms_per_query": cpu / len(part) * 1e3, "successes": ok})
            if stream is not None:
                print(f"round {r + 1}/{rounds} {name}: {len(part) / seconds:,.0f} rows/s",
                      file=stream, flush=True)
    (folder / "batch-rows.csv").unlink(missing_ok=True)
    summary, met = summary_table(rows, cores)
    header = provenance(benchmark="igpath bench batch", seed=seed, quick=quick, queries=total,
                        rounds=rounds, workers=",".join(map(str, counts)),
                        environment=f"{spec.name} ({len(scenario.obstacles)} obstacles, "
                                    f"gap {spec.gap:g}, clearance 0.5 inflate)",
                        load_average_start=load_at_start,
                        method="igp", bars=f"2 workers >= {SPEEDUP_BAR}x 1 worker; overhead "
                                           f"<= {OVERHEAD_BAR:.0%}")
    csv_path = folder / "batch.csv"
    write_csv(csv_path, header, rows, BATCH_COLUMNS)
    lines = [f"# igpath bench batch ({'quick' if quick else 'full'} run)", "",
             f"{total:,} queries (igp, all end points free) on {spec.name}, "
             f"{len(scenario.obstacles)} obstacles; {rounds} rounds, each planned every way "
             f"side by side; medians over rounds. {header['cpus']} CPUs, load average "
             f"{load_at_start} at the start and {header['load_average']} at the end; "
             f"igpath {header['igpath']} ({header['revision']}), {header['date_utc']}.", "",
             summary, ""]
    (folder / "summary-batch.md").write_text("\n".join(lines), encoding="utf-8")
    return csv_path, met


def _num(value: object) -> float:
    try:
        return float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return math.nan


def summary_table(rows: list[dict], cores: int) -> tuple[str, bool]:
    """Return the Markdown table of medians over rounds, and whether the bars were met.

    Parameters
    ----------
    rows : list of dict
        One per round and configuration (``BATCH_COLUMNS``).
    cores : int
        Cores available, for the note on worker counts above it.

    Returns
    -------
    str, bool
    """
    configs: dict[str, list[dict]] = {}
    for r in rows:
        configs.setdefault(str(r["config"]), []).append(r)
    rate = {c: statistics.median(float(x["rows_per_second"]) for x in rs)
            for c, rs in configs.items()}
    per_query = {c: statistics.median(float(x["per_query_ms"]) for x in rs)
                 for c, rs in configs.items()}
    cpu = {c: statistics.median(_num(x.get("cpu_ms_per_query")) for x in rs)
           for c, rs in configs.items()}
    # Overhead per round (same queries, one after the other), then the median.
    rounds = {int(r["round"]) for r in rows}
    overheads = []
    for k in sorted(rounds):
        by = {str(r["config"]): float(r["per_query_ms"]) for r in rows if int(r["round"]) == k}
        if "loop" in by and "batch-1" in by:
            overheads.append(by["batch-1"] / by["loop"] - 1.0)
    overhead = statistics.median(overheads) if overheads else math.nan
    speedups = _paired_speedups(rows)
    lines = ["| run | workers | rows/s | ms per query (wall) | CPU ms per query (all "
             "processes) | speed-up vs 1 worker | note |",
             "|---|---|---|---|---|---|---|"]
    for c in configs:
        w = int(configs[c][0]["workers"])
        note = ""
        if c == "loop":
            note = "env.plan in a loop (baseline)"
        elif c == "batch-1":
            note = f"overhead vs loop {overhead:+.1%} (bar <= {OVERHEAD_BAR:.0%})"
        elif w == 2:
            note = f"bar >= {SPEEDUP_BAR}x"
        elif w > cores:
            note = f"more workers than the {cores} cores"
        speedup = speedups.get(c, math.nan)
        lines.append(f"| {c} | {w or '–'} | {rate[c]:,.0f} | {per_query[c]:.3f} | "
                     f"{cpu[c]:.3f} | {'–' if math.isnan(speedup) else f'{speedup:.2f}x'} | "
                     f"{note} |")
    two = speedups.get("batch-2", math.nan)
    met = bool(two >= SPEEDUP_BAR and overhead <= OVERHEAD_BAR)
    verdict = (f"2 workers: {two:.2f}x one worker ({'ok' if two >= SPEEDUP_BAR else 'MISSED'}, "
               f"bar {SPEEDUP_BAR}x); overhead per query {overhead:+.1%} "
               f"({'ok' if overhead <= OVERHEAD_BAR else 'MISSED'}, bar {OVERHEAD_BAR:.0%})")
    return "\n".join(lines) + "\n\n" + verdict, met


def _paired_speedups(rows: list[dict]) -> dict[str, float]:
    """Return, per batch configuration, the median over rounds of its speed-up over batch-1."""
    ratios: dict[str, list[float]] = {}
    for k in sorted({int(r["round"]) for r in rows}):
        by = {str(r["config"]): float(r["per_query_ms"]) for r in rows
              if int(r["round"]) == k}
        for c, ms in by.items():
            if c != "loop" and "batch-1" in by and ms > 0:
                ratios.setdefault(c, []).append(by["batch-1"] / ms)
    return {c: statistics.median(v) for c, v in ratios.items()}


def _cmd_bench_batch(args: argparse.Namespace) -> int:
    import sys

    workers = tuple(args.workers) if args.workers else None
    csv_path, met = run_batch_bench(args.out, quick=args.quick, queries=args.queries,
                                    rounds=args.rounds, workers=workers, seed=args.seed,
                                    stream=sys.stderr)
    print(f"wrote {csv_path}")
    print((Path(args.out) / "summary-batch.md").read_text(encoding="utf-8").rstrip())
    return 0 if met else 1


def add_batch_bench_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``bench batch`` to the ``igpath bench`` subcommands.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The ``bench`` subparsers.

    Returns
    -------
    argparse.ArgumentParser
    """
    from ..cli_types import positive_int

    b = sub.add_parser("batch", help="igpath batch: rows/s with 1, 2, ... workers, overhead "
                                     "vs env.plan in a loop")
    b.add_argument("--out", required=True, metavar="DIR", help="output folder")
    b.add_argument("--quick", action="store_true", help="a small, noisy run (for tests)")
    b.add_argument("--queries", type=positive_int, default=None,
                   help="queries in all (default 100,000; 1,200 with --quick)")
    b.add_argument("--rounds", type=positive_int, default=None,
                   help="rounds, each planned every way side by side (default 10)")
    b.add_argument("--workers", type=positive_int, action="append", metavar="N",
                   help="a worker count to run (repeatable; default 1, 2 and up to the cores)")
    b.add_argument("--seed", type=int, default=1)
    b.set_defaults(func=_cmd_bench_batch)
    return b
