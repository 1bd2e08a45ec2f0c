"""``igpath bench igp``: query time, SUCCESS share and length ratio of igp on the paper's maps.

Seeded dense 40×40 (~30 obstacles) and sparse 100×100 (~15 large obstacles) maps; on each, a
sweep of targets from the paper's start (1, 1), planned on a prepared ``Environment``
(clearance 0.5, inflate), every query repeated and its fastest time kept. Methods: the exact
planner first (``visgraph``, found by its capability; its answer is the optimum the ratios
refer to and says which queries are solvable), ``igp``, ``igp-noshort``
(``shortcut=False``: the paper's algorithm exactly) and ``traditional``.

Per map and method: the median query time (the whole ``env.plan`` call, and the planner alone
from ``stats["seconds"]``), its p95, the share of solvable queries answered SUCCESS, and the
length ratio to the optimum (median, p95, max; over all queries and over those whose optimum
is not the straight line). Bars for ``igp`` on each map: median query ≤ 1 ms, SUCCESS on 100 %
of solvable queries, ratio median ≤ 1.01 and p95 ≤ 1.05. ``igp.json`` holds every query.
"""

from __future__ import annotations

import math
import statistics
import time
from collections import defaultdict
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from ..environment import Environment
from ..generate import random_scenario
from ..planning.registry import exact_method
from .records import MethodSpec, Progress, prepare_run, provenance
from .report import Bar, bar_limits, write_report

__all__ = ["run_igp", "summarise", "BARS", "MAPS"]

#: Map kinds: (side, obstacle count).
MAPS = {"dense-40": (40.0, 30), "sparse-100": (100.0, 15)}
CLEARANCE = 0.5
#: The methods measured against the exact reference (found by capability, run first).
VARIANTS = (MethodSpec("igp", "igp"), MethodSpec("igp-noshort", "igp", {"shortcut": False}),
            MethodSpec("traditional", "traditional"))
BARS = {"igp_median_ms": 1.0, "igp_success_pct": 100.0, "igp_ratio_median": 1.01,
        "igp_ratio_p95": 1.05}
#: (seeds per map kind, targets per map, repeats per query).
FULL_SIZE = (5, 50, 3)
QUICK_SIZE = (1, 8, 1)


def _time(env: Environment, spec: MethodSpec, start: np.ndarray, goal: np.ndarray,
          repeats: int) -> tuple[Any, float, float]:
    """Plan ``repeats`` times: the first result, the fastest wall and planner times."""
    walls, inner, first = [], [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = env.plan(start, goal, spec.method, **spec.options)
        walls.append(time.perf_counter() - t0)
        inner.append(float(res.stats.get("seconds", math.nan)))
        first = first or res
    return first, min(walls), min(inner)


def _map_records(kind: str, side: float, count: int, seed: int, targets: int, repeats: int,
                 methods: Sequence[MethodSpec], reference: str | None
                 ) -> tuple[list[dict], dict]:
    """Plan every target of one seeded map with every method."""
    sc = random_scenario(side, count, seed, goals=targets, clearance=CLEARANCE)
    t0 = time.perf_counter()
    env = Environment(sc.obstacles, clearance=CLEARANCE, safety="inflate", bounds=sc.bounds)
    prep = {"map": kind, "seed": seed, "obstacles": len(sc.obstacles),
            "environment_s": time.perf_counter() - t0, "prepare_s": {}}
    for m in methods:
        t0 = time.perf_counter()
        env.planner(m.method, **m.options)
        prep["prepare_s"][m.label] = time.perf_counter() - t0
    records = []
    for k, goal in enumerate(sc.goals):
        best = None
        for m in methods:
            res, wall, inner = _time(env, m, sc.start, goal, repeats)
            best = best or (res if m.label == reference else None)
            rec = {"map": kind, "seed": seed, "target": k, "goal": goal.tolist(),
                   "method": m.label, "status": res.status.value, "message": res.message,
                   "query_s": wall, "planner_s": inner,
                   "length": res.length if res.success else None, "waypoints": len(res.path)}
            if best is not None:
                rec.update(optimum=best.length if best.success else None,
                           straight=bool(best.success and len(best.path) == 2))
            records.append(rec)
    return records, prep


def _pct(values: Sequence[float], q: float) -> float:
    return float(np.percentile(values, q)) if len(values) else math.nan


def summarise(records: Sequence[dict]) -> list[dict]:
    """One row per (map, method): times, SUCCESS share of solvable queries, ratios.

    Parameters
    ----------
    records : sequence of dict
        The per-query records of a run.

    Returns
    -------
    list of dict
        Keys ``map``, ``method``, ``queries``, ``solvable``, ``success``, ``success_pct``,
        ``median_ms``, ``planner_ms``, ``p95_ms``, ``ratio_median``, ``ratio_p95``,
        ``ratio_max``, ``detour_median``, ``detour_p95`` (ratios nan without a reference).
    """
    groups: dict[tuple[str, str], list[dict]] = defaultdict(list)
    for r in records:
        groups[r["map"], r["method"]].append(r)
    rows = []
    for (kind, method), rs in groups.items():
        solvable = [r for r in rs if r.get("optimum", 0.0) is not None]
        ok = [r for r in solvable if r["status"] == "success"]
        ratios = [r["length"] / r["optimum"] if r["optimum"] else 1.0
                  for r in ok if "optimum" in r]
        detour = [r["length"] / r["optimum"] for r in ok
                  if "optimum" in r and not r["straight"] and r["optimum"]]
        rows.append({
            "map": kind, "method": method, "queries": len(rs), "solvable": len(solvable),
            "success": len(ok),
            "success_pct": 100.0 * len(ok) / len(solvable) if solvable else math.nan,
            "median_ms": 1e3 * statistics.median(r["query_s"] for r in rs),
            "planner_ms": 1e3 * statistics.median(r["planner_s"] for r in rs),
            "p95_ms": 1e3 * _pct([r["query_s"] for r in rs], 95),
            "ratio_median": _pct(ratios, 50), "ratio_p95": _pct(ratios, 95),
            "ratio_max": max(ratios, default=math.nan),
            "detour_median": _pct(detour, 50), "detour_p95": _pct(detour, 95)})
    return rows


def _table(rows: Sequence[dict]) -> str:
    out = ["| map | method | queries | median query ms | planner ms | p95 ms | SUCCESS of "
           "solvable | ratio median | p95 | max | detours only: median | p95 |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['map']} | {r['method']} | {r['queries']} | {r['median_ms']:.3f} | "
                   f"{r['planner_ms']:.3f} | {r['p95_ms']:.3f} | {r['success']}/{r['solvable']}"
                   f" ({r['success_pct']:.1f} %) | {r['ratio_median']:.4f} | "
                   f"{r['ratio_p95']:.4f} | {r['ratio_max']:.4f} | {r['detour_median']:.4f} | "
                   f"{r['detour_p95']:.4f} |")
    return "\n".join(out)


def _failures(records: Sequence[dict]) -> list[str]:
    return [f"- {r['map']} seed {r['seed']} goal {r['goal']}: {r['status']}: {r['message']}"
            for r in records if r["method"] == "igp" and r["status"] != "success"]


def run_igp(out: str | Path, *, quick: bool = False, seeds: int | None = None,
            targets: int | None = None, repeats: int | None = None,
            bars: Sequence[str] | None = None, stream: TextIO | None = None) -> int:
    """Run the benchmark; write ``igp.json`` and ``summary-igp.md`` into ``out``.

    Parameters
    ----------
    out : path-like
        Output folder (created).
    quick : bool
        One map per kind, 8 targets, no repeats (seconds).
    seeds, targets, repeats : int, optional
        Maps per kind (seeds 0 … n-1), targets per map, timings per query (the fastest kept);
        default 5, 50, 3 (quick: 1, 8, 1).
    bars : sequence of str, optional
        ``KEY=VALUE`` changes to the bars (:data:`BARS`).
    stream : file, optional
        Where the progress bar goes (default stderr).

    Returns
    -------
    int
        0 when every bar is met, 1 otherwise.
    """
    limits = bar_limits(BARS, bars)
    d_seeds, d_targets, d_repeats = QUICK_SIZE if quick else FULL_SIZE
    folder, repeats = prepare_run(out, repeats, d_repeats)
    _, seeds = prepare_run(folder, seeds, d_seeds)
    _, targets = prepare_run(folder, targets, d_targets)
    reference = exact_method()
    methods = [*([MethodSpec(reference, reference)] if reference else []), *VARIANTS]
    progress = Progress(len(MAPS) * seeds, stream)
    records, maps = [], []
    for kind, (side, count) in MAPS.items():
        for seed in range(seeds):
            recs, prep = _map_records(kind, side, count, seed, targets, repeats, methods,
                                      reference)
            records += recs
            maps.append(prep)
            progress.step(f"{kind} seed {seed}")
    rows = summarise(records)
    header = provenance(benchmark="igpath bench igp", seeds=f"0..{seeds - 1}",
                        targets=targets, repeats=f"{repeats} (fastest kept)", quick=quick,
                        clearance=f"{CLEARANCE:g} (inflate)",
                        methods=",".join(m.label for m in methods),
                        reference=reference or "none (no exact planner registered)")
    judged = []
    for r in (r for r in rows if r["method"] == "igp"):
        where = f"on {r['map']}"
        judged += [Bar("igp_median_ms", f"igp median query time {where}", r["median_ms"],
                       limits["igp_median_ms"], unit="ms"),
                   Bar("igp_success_pct", f"igp SUCCESS on solvable queries {where}",
                       r["success_pct"], limits["igp_success_pct"], at_most=False, unit="%"),
                   Bar("igp_ratio_median", f"igp median length / optimum {where}",
                       r["ratio_median"], limits["igp_ratio_median"]),
                   Bar("igp_ratio_p95", f"igp p95 length / optimum {where}", r["ratio_p95"],
                       limits["igp_ratio_p95"])]
    failures = _failures(records)
    body = "\n".join([
        f"{seeds} seeded maps per kind, {targets} targets each from (1, 1), clearance "
        f"{CLEARANCE:g} inflate, fastest of {repeats}; `{reference}` is the exact optimum the "
        "ratios refer to (ratios over the SUCCESS answers).", "", _table(rows), "",
        *(["igp queries that did not succeed:", "", *failures] if failures else [])])
    return write_report(folder, "igp", header, {"summary": rows, "maps": maps,
                                                "records": records},
                        judged, "igp on the paper's maps: time, SUCCESS, ratio to the optimum",
                        body)
