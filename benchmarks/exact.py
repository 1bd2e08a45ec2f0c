"""Benchmark the exact planner (``visgraph``) and measure every method against it.

Two parts, both seeded:

``speed``   prepare and query medians, peak memory, on random convex maps of 10–500
            obstacles at the density of the paper's 40×40 maps (plus the 40×40/~25 and
            100×100/~15 anchor maps), start (1, 1), a grid sweep of targets; where installed
            (``pip install -e '.[bench]'``) extremitypathfinder and pyvisgraph run on the same
            obstacles in the same run: time ratios and length agreement.
``ratios``  the part-1 comparison: igp (shortcut on, and the paper's exact algorithm) and
            traditional, clearance 0.5 inflate, length / optimum (median, p95, max) on dense
            40×40 (~30 obstacles) and sparse 100×100 (~15 large obstacles) maps.

Run ``python benchmarks/exact.py [speed|ratios|all] [--out results.json]``; raw numbers go to
the JSON file (with versions, host, seeds), the tables to stdout. ``--quick`` runs small
sizes only. The functions :func:`speed_table` and :func:`ratio_table` can be called directly.
"""

from __future__ import annotations

import argparse
import gc
import json
import math
import platform
import statistics
import sys
import time
import tracemalloc
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

import igpath
from igpath.compare import ratio_summary
from igpath.generate import PAPER_START, random_obstacles
from igpath.planning.base import Deadline
from igpath.planning.validation import check_path
from igpath.planning.visgraph import VisibilityGraphPlanner

SEED = 2024
SIZES = (10, 50, 100, 200, 500)


# -- maps and targets --------------------------------------------------------------------------
def density_area(count: int) -> float:
    """Side of the square that holds ``count`` obstacles at the density of 25 in 40×40."""
    return 40.0 * math.sqrt(count / 25.0)


def target_sweep(env: igpath.Environment, area: float, per_side: int) -> list[np.ndarray]:
    """A grid of targets over the map, keeping those outside every (grown) obstacle."""
    ticks = np.linspace(0.12 * area, 0.97 * area, per_side)
    goals = []
    for x in ticks:
        for y in ticks:
            goal = np.array([x, y])
            try:
                env.check_endpoint(goal, "goal")
            except igpath.InvalidInputError:
                continue
            goals.append(goal)
    return goals


def maps(quick: bool) -> list[tuple[str, float, int]]:
    """(label, area, obstacle count) of every map of the speed benchmark."""
    anchors = [("40x40/25", 40.0, 25), ("100x100/15", 100.0, 15)]
    sizes = (10, 50, 100) if quick else SIZES
    return anchors + [(f"n={n}", density_area(n), n) for n in sizes]


# -- our planner -------------------------------------------------------------------------------
def time_visgraph(env: igpath.Environment, goals: list[np.ndarray], repeats: int
                  ) -> dict[str, Any]:
    """Prepare median (a fresh planner each time), query and plan medians, lengths."""
    model = igpath.ObstacleModel.HULL
    prepare = []
    planner = None
    for _ in range(repeats):
        gc.collect()
        t0 = time.perf_counter()
        planner = VisibilityGraphPlanner(env, model)
        prepare.append(time.perf_counter() - t0)
    assert planner is not None
    env._planners[("visgraph", model, ())] = planner  # plan() below reuses this one
    start = env.to_local(np.asarray(PAPER_START, float))
    query, plan, lengths = [], [], []
    for goal in goals:
        local = env.to_local(goal)
        t0 = time.perf_counter()
        planner.query(start, local, Deadline(None))
        query.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        res = env.plan(PAPER_START, goal, "visgraph")
        plan.append(time.perf_counter() - t0)
        lengths.append(res.length if res.success else math.inf)
    return {
        "prepare_ms": 1e3 * statistics.median(prepare),
        "prepare_min_ms": 1e3 * min(prepare),
        "query_ms": 1e3 * statistics.median(query),
        "query_p95_ms": 1e3 * float(np.percentile(query, 95)),
        "plan_ms": 1e3 * statistics.median(plan),
        "nodes": len(planner.nodes),
        "edges": planner.edge_count,
        "prepare_stats": planner.prepare_stats,
        "lengths": lengths,
    }


def peak_memory_mb(env: igpath.Environment, goals: list[np.ndarray]) -> float:
    """Peak traced memory of preparing the planner and answering the queries, in MB."""
    gc.collect()
    tracemalloc.start()
    planner = VisibilityGraphPlanner(env, igpath.ObstacleModel.HULL)
    start = env.to_local(np.asarray(PAPER_START, float))
    for goal in goals:
        planner.query(start, env.to_local(goal), Deadline(None))
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak / 2**20


# -- other exact planners ------------------------------------------------------------------------
def _installed(name: str) -> str | None:
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return None


def _local_problem(env: igpath.Environment, goals: list[np.ndarray]
                   ) -> tuple[list[np.ndarray], np.ndarray, list[np.ndarray]]:
    """Obstacles, start and goals in the environment's local frame.

    The other planners get exactly the polygons ours plans among (world coordinates would
    round differently on the way back and make exact tangent paths graze the obstacles).
    """
    covers = env.planning_obstacles().vertices
    assert covers is not None
    start = env.to_local(np.asarray(PAPER_START, float))
    return list(covers), start, [env.to_local(g) for g in goals]


def _valid_length(env: igpath.Environment, path: list, start: np.ndarray, end: np.ndarray
                  ) -> float | None:
    """The length of another planner's path (local frame) if our checker accepts it."""
    if path is None or len(path) < 2:
        return None
    local = np.asarray(path, dtype=float)
    local[0], local[-1] = start, end
    verdict = check_path(local, start, end, env.planning_obstacles(),
                         env.reference_obstacles(), 0.0)
    if not verdict.ok:
        return None
    legs = np.diff(local, axis=0)
    return float(np.hypot(legs[:, 0], legs[:, 1]).sum())


def time_extremitypathfinder(env: igpath.Environment, goals: list[np.ndarray]
                             ) -> dict[str, Any]:
    from extremitypathfinder import PolygonEnvironment

    covers, start, local_goals = _local_problem(env, goals)
    lo = np.min([c.min(axis=0) for c in covers], axis=0) - 5.0
    hi = np.max([c.max(axis=0) for c in covers], axis=0) + 5.0
    ends = np.vstack([start, *local_goals])
    lo, hi = np.minimum(lo, ends.min(axis=0) - 5.0), np.maximum(hi, ends.max(axis=0) + 5.0)
    boundary = [(lo[0], lo[1]), (hi[0], lo[1]), (hi[0], hi[1]), (lo[0], hi[1])]
    holes = [c[::-1] for c in covers]  # clockwise
    t0 = time.perf_counter()
    epf = PolygonEnvironment()
    epf.store(boundary, holes, validate=False)
    prepare = time.perf_counter() - t0
    query, lengths = [], []
    for goal in local_goals:
        t0 = time.perf_counter()
        path, _ = epf.find_shortest_path(tuple(start), tuple(goal), verify=False)
        query.append(time.perf_counter() - t0)
        lengths.append(_valid_length(env, path, start, goal))
    return {"prepare_ms": 1e3 * prepare, "query_ms": 1e3 * statistics.median(query),
            "lengths": lengths}


def time_pyvisgraph(env: igpath.Environment, goals: list[np.ndarray]) -> dict[str, Any]:
    import pyvisgraph as vg

    covers, start, local_goals = _local_problem(env, goals)
    polys = [[vg.Point(float(x), float(y)) for x, y in c] for c in covers]
    t0 = time.perf_counter()
    graph = vg.VisGraph()
    graph.build(polys, workers=1, status=False)
    prepare = time.perf_counter() - t0
    query, lengths = [], []
    for goal in local_goals:
        t0 = time.perf_counter()
        path = graph.shortest_path(vg.Point(float(start[0]), float(start[1])),
                                   vg.Point(float(goal[0]), float(goal[1])))
        query.append(time.perf_counter() - t0)
        lengths.append(_valid_length(env, [(p.x, p.y) for p in path], start, goal))
    return {"prepare_ms": 1e3 * prepare, "query_ms": 1e3 * statistics.median(query),
            "lengths": lengths}


def agreement(ours: list[float], theirs: list[float | None]) -> dict[str, Any]:
    """Length agreement with another planner, over the queries where its path is valid."""
    rel, shorter = [], 0
    for a, b in zip(ours, theirs, strict=True):
        if b is None or not math.isfinite(a):
            continue
        rel.append(abs(b - a) / a if a > 0 else abs(b - a))
        shorter += b < a * (1 - 1e-9)  # a valid path shorter than "the optimum": a bug
    return {"valid": len(rel), "invalid": sum(b is None for b in theirs),
            "max_rel_diff": max(rel) if rel else math.nan, "shorter_than_ours": shorter}


def speed_table(quick: bool = False, repeats: int = 5, per_side: int = 6,
                competitors_max: int = 100, pyvisgraph_max: int = 50) -> list[dict[str, Any]]:
    """Run the speed benchmark and print its table; return the raw rows."""
    rows = []
    have_epf = _installed("extremitypathfinder")
    have_pvg = _installed("pyvisgraph")
    print("visgraph (ours): prepare / query medians; 'plan' adds endpoint checks and the "
          "path checker")
    print(f"{'map':>11} {'obst':>4} {'nodes':>5} {'edges':>6} {'goals':>5} {'prepare':>10} "
          f"{'(min)':>10} {'query':>8} {'q p95':>8} {'plan':>8} {'peak MB':>7}")
    for label, area, count in maps(quick):
        obstacles = random_obstacles(area, count, SEED)
        env = igpath.Environment(obstacles, clearance=0.5)
        goals = target_sweep(env, area, per_side)
        ours = time_visgraph(env, goals, repeats if count < 500 else max(1, repeats // 2))
        peak = peak_memory_mb(env, goals)
        row: dict[str, Any] = {"map": label, "area": area, "obstacles": len(obstacles),
                               "goals": len(goals), "visgraph": ours, "peak_mb": peak}
        print(f"{label:>11} {len(obstacles):>4} {ours['nodes']:>5} {ours['edges']:>6} "
              f"{len(goals):>5} {ours['prepare_ms']:>7.1f} ms {ours['prepare_min_ms']:>7.1f} ms "
              f"{ours['query_ms']:>5.2f} ms "
              f"{ours['query_p95_ms']:>5.2f} ms {ours['plan_ms']:>5.2f} ms {peak:>7.1f}")
        sys.stdout.flush()
        if have_epf and count <= competitors_max:
            row["extremitypathfinder"] = time_extremitypathfinder(env, goals)
        if have_pvg and count <= pyvisgraph_max:
            row["pyvisgraph"] = time_pyvisgraph(env, goals)
        rows.append(row)
    for name, version in (("extremitypathfinder", have_epf), ("pyvisgraph", have_pvg)):
        if not version:
            print(f"\n{name}: not installed (pip install -e '.[bench]')")
            continue
        print(f"\n{name} {version} on the same obstacles: time ratios (theirs / ours) and "
              "length agreement where their path passes our checker")
        print(f"{'map':>11} {'prepare':>10} {'x':>7} {'query':>9} {'x':>7} {'valid':>5} "
              f"{'invalid':>7} {'max rel diff':>12} {'shorter':>7}")
        for row in rows:
            if name not in row:
                continue
            theirs, ours = row[name], row["visgraph"]
            agree = agreement(ours["lengths"], theirs["lengths"])
            theirs["agreement"] = agree
            print(f"{row['map']:>11} {theirs['prepare_ms']:>7.1f} ms "
                  f"{theirs['prepare_ms'] / ours['prepare_ms']:>6.1f}x "
                  f"{theirs['query_ms']:>6.2f} ms {theirs['query_ms'] / ours['query_ms']:>6.1f}x "
                  f"{agree['valid']:>5} {agree['invalid']:>7} {agree['max_rel_diff']:>12.2e} "
                  f"{agree['shorter_than_ours']:>7}")
    return rows


# -- the part-1 ratio comparison ---------------------------------------------------------------
METHODS = (("igp", {}), ("igp (paper, no shortcut)", {"shortcut": False}),
           ("traditional", {}))


def ratio_table(seeds: range = range(1, 11), per_side: int = 8,
                clearance: float = 0.5) -> dict[str, Any]:
    """Length / optimum of igp and traditional on dense-40 and sparse-100 maps; print a table.

    Parameters
    ----------
    seeds : range
        Map seeds per map kind.
    per_side : int
        Targets per side of the grid sweep (from start (1, 1)).
    clearance : float
        Clearance, inflate mode.

    Returns
    -------
    dict
        Per map kind and method: the ratio summary, failures, query time median.
    """
    kinds = (("dense-40 (~30)", 40.0, 30), ("sparse-100 (~15 large)", 100.0, 15))
    out: dict[str, Any] = {}
    print(f"length / optimum (visgraph on the same obstacles), clearance {clearance:g} inflate, "
          f"start (1, 1), {per_side}x{per_side} target sweep, seeds "
          f"{seeds.start}..{seeds.stop - 1}")
    print("'all': every query the optimum reaches; 'detour': only those whose optimum is not "
          "the straight line; 'not ok': the method's result was not SUCCESS")
    print(f"{'maps':>24} {'method':>25} {'queries':>10} {'median':>9} {'p95':>9} {'max':>9} "
          f"{'not ok':>6} {'ms':>6}")
    for label, area, count in kinds:
        names = [m for m, _ in METHODS]
        ratios: dict[str, list[float]] = {m: [] for m in names}
        detour: dict[str, list[float]] = {m: [] for m in names}
        failed = dict.fromkeys(names, 0)
        times: dict[str, list[float]] = {m: [] for m in names}
        for seed in seeds:
            env = igpath.Environment(random_obstacles(area, count, seed), clearance=clearance)
            for goal in target_sweep(env, area, per_side):
                best = env.plan(PAPER_START, goal, "visgraph")
                if not best.success:
                    continue
                straight = len(best.path) == 2
                for name, options in METHODS:
                    res = env.plan(PAPER_START, goal, name.split()[0], **options)
                    times[name].append(res.stats.get("seconds", math.nan))
                    if not res.success:
                        failed[name] += 1
                        continue
                    ratio = res.length / best.length if best.length else 1.0
                    ratios[name].append(ratio)
                    if not straight:
                        detour[name].append(ratio)
        out[label] = {}
        for name in names:
            ms = 1e3 * statistics.median(times[name]) if times[name] else math.nan
            entry = {"all": ratio_summary(ratios[name]), "detour": ratio_summary(detour[name]),
                     "failed": failed[name], "query_ms": ms}
            out[label][name] = entry
            for which in ("all", "detour"):
                sm = entry[which]
                print(f"{label:>24} {name:>25} {which + ' ' + str(sm['n']):>10} "
                      f"{sm['median']:>9.6f} {sm['p95']:>9.6f} {sm['max']:>9.6f} "
                      f"{failed[name]:>6} {ms:>6.2f}")
    return out


def provenance() -> dict[str, Any]:
    return {
        "python": sys.version.split()[0], "platform": platform.platform(),
        "machine": platform.machine(), "processor": platform.processor(),
        "versions": {p: _installed(p) for p in
                     ("igpath", "numpy", "shapely", "extremitypathfinder", "pyvisgraph")},
        "seed": SEED, "time": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("part", nargs="?", default="all", choices=["speed", "ratios", "all"])
    parser.add_argument("--quick", action="store_true", help="small maps, fewer seeds")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--competitors-max", type=int, default=100,
                        help="largest map for extremitypathfinder")
    parser.add_argument("--pyvisgraph-max", type=int, default=50,
                        help="largest map for pyvisgraph (pure Python, slow)")
    parser.add_argument("--out", type=Path, help="write the raw results as JSON")
    args = parser.parse_args(argv)
    results: dict[str, Any] = {"provenance": provenance()}
    if args.part in ("speed", "all"):
        results["speed"] = speed_table(args.quick, args.repeats,
                                       competitors_max=args.competitors_max,
                                       pyvisgraph_max=args.pyvisgraph_max)
        print()
    if args.part in ("ratios", "all"):
        results["ratios"] = ratio_table(range(1, 4) if args.quick else range(1, 11))
    if args.out:
        args.out.write_text(json.dumps(results, indent=1, default=float) + "\n")
        print(f"\nwrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
