"""Query time, SUCCESS share and path quality of igp and traditional on the paper's maps.

Seeded dense 40×40 (~30 obstacles) and sparse 100×100 (~15 large obstacles) maps; on each,
a sweep of targets from the paper's start (1, 1), planned on a prepared Environment
(clearance 0.5, inflate). Prints one table row per (map, method); ``igp-noshort`` is igp
with ``shortcut=False`` (the paper's algorithm exactly):

- ``query ms``: median wall time of ``env.plan`` (endpoint checks, planning, the path check);
  ``planner ms``: median of the planner alone (``result.stats["seconds"]``);
- ``success``: share of queries with status SUCCESS (every goal here has a path: obstacles
  are at least 1.2 apart, so none merge once grown by 0.5);
- with ``visgraph`` registered (the exact shortest-path planner): its own row, and every
  method's length ratio to it (median / p95 / max), SUCCESS only.

Bar for igp: median query <= 1 ms, SUCCESS >= 99 % (exit status 1 when missed). Failing
queries are listed with their messages. ``--out FILE.json`` writes every query's raw
record with versions, host and seeds.

Run: ``python benchmarks/igp.py [--seeds 5] [--targets 50] [--repeat 3] [--out raw.json]``
"""

from __future__ import annotations

import argparse
import json
import platform
import re
import statistics
import sys
import time
from collections import defaultdict

import numpy as np
import shapely

import igpath
from igpath.generate import random_scenario

MAPS = {"dense-40": (40, 30), "sparse-100": (100, 15)}
#: (label, method, options): the planner of the bar, the paper's exact algorithm, the baseline.
VARIANTS = [("igp", "igp", {}), ("igp-noshort", "igp", {"shortcut": False}),
            ("traditional", "traditional", {})]
CLEARANCE = 0.5


def collect(seeds: int, targets: int, repeat: int) -> tuple[list[dict], list[dict]]:
    """Plan every query; return one record per query and one per prepared map."""
    records, maps = [], []
    compare = "visgraph" in igpath.available_methods()
    # the exact planner first (when registered): its answer is the reference for the others
    variants = [*([("visgraph", "visgraph", {})] if compare else []), *VARIANTS]
    for map_name, (area, count) in MAPS.items():
        for seed in range(seeds):
            sc = random_scenario(area, count, seed, goals=targets, clearance=CLEARANCE)
            t0 = time.perf_counter()
            env = igpath.Environment(sc.obstacles, clearance=CLEARANCE, safety="inflate",
                                     bounds=sc.bounds)
            t_env = time.perf_counter() - t0
            prep = {}
            for label, method, options in variants:
                t0 = time.perf_counter()
                env.planner(method, **options)
                prep[label] = time.perf_counter() - t0
            maps.append({"map": map_name, "seed": seed, "obstacles": len(sc.obstacles),
                         "environment_s": t_env, "prepare_s": prep})
            for k, goal in enumerate(sc.goals):
                reference = None
                for label, method, options in variants:
                    walls, inner, res = [], [], None
                    for _ in range(repeat):
                        t0 = time.perf_counter()
                        res = env.plan(sc.start, goal, method, **options)
                        walls.append(time.perf_counter() - t0)
                        inner.append(res.stats.get("seconds", float("nan")))
                    rec = {
                        "map": map_name, "seed": seed, "target": k, "goal": goal.tolist(),
                        "method": label, "status": res.status.value, "message": res.message,
                        "query_s": min(walls), "planner_s": min(inner),
                        "length": res.length if res.success else None,
                        "waypoints": len(res.path),
                    }
                    if label == "visgraph":
                        reference = res
                    if reference is not None:
                        rec["visgraph_status"] = reference.status.value
                        rec["visgraph_length"] = reference.length if reference.success else None
                    records.append(rec)
    return records, maps


def _pct(values: list[float], q: float) -> float:
    return float(np.percentile(values, q)) if values else float("nan")


def report(records: list[dict], maps: list[dict]) -> int:
    """Print the summary table and the failing queries; return the number of failed bars."""
    groups: dict[tuple[str, str], list[dict]] = defaultdict(list)
    for r in records:
        groups[(r["map"], r["method"])].append(r)
    compare = any("visgraph_status" in r for r in records)
    head = (f"{'map':<11} {'method':<12} {'queries':>7} {'query ms':>9} {'planner ms':>10} "
            f"{'p95 ms':>7} {'success':>8}")
    if compare:
        head += f" {'ratio med':>9} {'p95':>6} {'max':>6}"
    print(head)
    print("-" * len(head))
    failed_bars = 0
    for (map_name, method), rows in groups.items():
        # queries that have a path: all, unless visgraph says otherwise
        solvable = [r for r in rows if r.get("visgraph_status", "success") == "success"]
        ok = [r for r in solvable if r["status"] == "success"]
        query_ms = [1e3 * r["query_s"] for r in rows]
        planner_ms = [1e3 * r["planner_s"] for r in rows if r["planner_s"] is not None]
        share = len(ok) / len(solvable) if solvable else float("nan")
        line = (f"{map_name:<11} {method:<12} {len(rows):>7} {statistics.median(query_ms):>9.3f} "
                f"{statistics.median(planner_ms):>10.3f} {_pct(query_ms, 95):>7.3f} "
                f"{share:>8.1%}")
        if compare:
            ratios = [r["length"] / r["visgraph_length"] for r in ok
                      if r.get("visgraph_length")]
            line += (f" {_pct(ratios, 50):>9.4f} {_pct(ratios, 95):>6.3f} "
                     f"{max(ratios, default=float('nan')):>6.3f}")
        if method == "igp":
            meets = statistics.median(query_ms) <= 1.0 and share >= 0.99
            failed_bars += not meets
            line += "  bar met" if meets else "  BAR MISSED"
        print(line)
    prep = defaultdict(list)
    for m in maps:
        prep[m["map"]].append(1e3 * m["environment_s"])
        for method, s in m["prepare_s"].items():
            prep[(m["map"], method)].append(1e3 * s)
    print("\npreparation (median ms): " + ", ".join(
        f"{k if isinstance(k, str) else k[0] + ' ' + k[1]} {statistics.median(v):.2f}"
        for k, v in prep.items()))
    reasons: dict[tuple[str, str], int] = defaultdict(int)
    for r in records:
        if r["status"] != "success":
            # the reason without its numbers: "invalid path rejected: leg # ... enters obstacle #"
            words = re.sub(r"\(.*?\)|-?\d+(\.\d+)?(e[-+]?\d+)?", "#", r["message"]).split(":")
            reasons[(r["method"], ":".join(words[:2]).strip())] += 1
    if reasons:
        print("\nwhy queries did not succeed (method: count reason):")
        for (method, why), n in sorted(reasons.items(), key=lambda kv: -kv[1]):
            print(f"  {method}: {n:4d} {why}")
    failures = [r for r in records if r["method"] == "igp" and r["status"] != "success"]
    if failures:
        print(f"\nigp queries that did not succeed ({len(failures)}):")
        for r in failures:
            print(f"  {r['map']} seed {r['seed']} goal {r['goal']}: {r['status']}: {r['message']}")
    return failed_bars


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5, help="maps per kind (seeds 0..n-1)")
    parser.add_argument("--targets", type=int, default=50, help="targets per map")
    parser.add_argument("--repeat", type=int, default=3, help="timings per query (min is kept)")
    parser.add_argument("--out", help="write the raw records as JSON")
    args = parser.parse_args(argv)
    records, maps = collect(args.seeds, args.targets, args.repeat)
    print(f"igpath {igpath.__version__}, numpy {np.__version__}, shapely {shapely.__version__}, "
          f"python {platform.python_version()}, {platform.machine()} {platform.node()}; "
          f"seeds 0..{args.seeds - 1}, {args.targets} targets per map, clearance {CLEARANCE} "
          f"inflate, best of {args.repeat}\n")
    failed = report(records, maps)
    if args.out:
        meta = {"igpath": igpath.__version__, "numpy": np.__version__,
                "shapely": shapely.__version__, "python": platform.python_version(),
                "host": platform.node(), "machine": platform.machine(),
                "seeds": args.seeds, "targets": args.targets, "repeat": args.repeat,
                "clearance": CLEARANCE, "safety": "inflate"}
        with open(args.out, "w", encoding="utf-8") as fh:
            json.dump({"meta": meta, "maps": maps, "records": records}, fh, indent=1)
        print(f"\nwrote {args.out}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
