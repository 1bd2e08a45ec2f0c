"""Soak benchmark: many random scenarios × many queries per method, every answer checked.

Each scenario is seeded: paper-like random convex obstacles, some replaced by star-shaped
concave ones, sometimes packed closely (they merge), at a random clearance, placed near the
origin or at UTM-sized coordinates and at a random scale. Every registered method answers
the same queries (random free start/goal pairs), with a time limit. Every SUCCESS path is
re-checked independently (``tests/contract/oracle.py``: plain Shapely on the raw obstacles).
With ``--oracle`` (default on) a brute-force visibility graph says which queries are
solvable, so FAILED answers on solvable queries are counted per method.

Prints: queries run, invalid paths (must be 0), exceptions (must be 0), statuses by method,
FAILED and NO_PATH answers on solvable queries, the slowest query. (Among disjoint convex
covers a path always exists in the unbounded plane, so "unsolvable" stays 0 unless a
planner confines itself to the bounds, as the grid of astar does.) Exit code 1 if any path
was invalid or any exception escaped.

Usage: ``python benchmarks/soak.py [--queries 100000] [--scenarios 200] [--quick]
[--seed 0] [--json out.json]``.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import sys
import time
import traceback
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import igpath  # noqa: E402
from contract.oracle import Reference, VisibilityOracle, check_path  # noqa: E402
from igpath import Environment, InvalidInputError, PlanStatus  # noqa: E402
from igpath.generate import random_obstacles  # noqa: E402
from igpath.planning.registry import planner_class  # noqa: E402


def star(centre: np.ndarray, radius: float, rng: np.random.Generator) -> np.ndarray:
    """A star-shaped concave polygon around ``centre``."""
    points = int(rng.integers(3, 8))
    k = np.arange(2 * points)
    angles = (k + rng.uniform()) * math.pi / points
    radii = np.where(k % 2 == 0, radius, radius * rng.uniform(0.25, 0.6))
    return centre + np.column_stack([radii * np.cos(angles), radii * np.sin(angles)])


def make_scenario(index: int, seed: int) -> dict:
    """Scenario ``index`` of the run: obstacles, clearance and bounds, world coordinates."""
    rng = np.random.default_rng([seed, index])
    area = float(rng.choice([20.0, 40.0, 100.0]))
    count = int(rng.integers(5, 50))
    clearance = float(rng.choice([0.0, 0.25, 0.5]))
    gap = float(rng.choice([0.05, 0.6, 1.2]))  # 0.05: obstacles that merge once grown
    unit = random_obstacles(area, count, int(rng.integers(2**31)), gap=gap, keep_free=())
    obstacles = []
    for ring in unit:
        if rng.uniform() < 0.25:
            centre = ring.mean(axis=0)
            obstacles.append(star(centre, float(np.abs(ring - centre).max()), rng))
        else:
            obstacles.append(ring)
    scale = float(rng.choice([1e-3, 1.0, 1.0, 1e3]))
    offset = np.array([5.0e5, 4.0e6]) if rng.uniform() < 0.3 else np.zeros(2)
    world = [offset + scale * o for o in obstacles]
    lo, hi = offset + scale * -1.0, offset + scale * (area + 1.0)
    return {"index": index, "obstacles": world, "clearance": clearance * scale,
            "bounds": (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])),
            "scale": scale, "offset": offset.tolist(), "count": len(world), "area": area}


def free_pairs(env: Environment, bounds: tuple, count: int, rng: np.random.Generator
               ) -> list[tuple[np.ndarray, np.ndarray]]:
    """``count`` random start/goal pairs outside every obstacle's clearance zone."""
    lo, hi = np.array(bounds[:2]), np.array(bounds[2:])
    points: list[np.ndarray] = []
    tries = 0
    while len(points) < 2 * count and tries < 200 * count:
        tries += 1
        p = lo + rng.uniform(size=2) * (hi - lo)
        try:
            points.append(env.check_endpoint(p, "point"))
        except InvalidInputError:
            continue
    return list(zip(points[::2], points[1::2], strict=False))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--queries", type=int, default=100_000,
                        help="queries in total, over all methods (default 100,000)")
    parser.add_argument("--scenarios", type=int, default=200)
    parser.add_argument("--quick", action="store_true", help="2,000 queries on 20 scenarios")
    parser.add_argument("--time-limit", type=float, default=5.0)
    parser.add_argument("--no-oracle", dest="oracle", action="store_false",
                        help="skip the brute-force solvability check")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", help="write raw counts here")
    args = parser.parse_args(argv)
    if args.quick:
        args.queries, args.scenarios = 2_000, 20

    methods = igpath.available_methods()
    per = max(1, math.ceil(args.queries / (args.scenarios * len(methods))))
    print(f"igpath {igpath.__version__}, Python {platform.python_version()}, seed {args.seed}: "
          f"{args.scenarios} scenarios x {per} queries x {len(methods)} methods {methods}, "
          f"time limit {args.time_limit:g} s")
    statuses: dict[str, dict[str, int]] = {m: {} for m in methods}
    failed_solvable = dict.fromkeys(methods, 0)
    no_path_solvable = dict.fromkeys(methods, 0)
    seconds_by_method = dict.fromkeys(methods, 0.0)
    solvable = unsolvable = 0
    invalid: list[str] = []
    crashes: list[str] = []
    slowest = (0.0, "")
    run = 0
    t_start = time.perf_counter()
    for index in range(args.scenarios):
        sc = make_scenario(index, args.seed)
        try:
            env = Environment(sc["obstacles"], clearance=sc["clearance"], bounds=sc["bounds"])
        except InvalidInputError as exc:
            print(f"scenario {index}: refused ({exc})")
            continue
        reference = Reference(sc["obstacles"], "hull")
        # A grid planner's cell follows the scenario's scale (about 4 cells per unit).
        options = {m: ({"resolution": 0.25 * sc["scale"]}
                       if "resolution" in planner_class(m).option_names() else {})
                   for m in methods}
        oracle = VisibilityOracle(env.planning_obstacles().vertices) if args.oracle else None
        rng = np.random.default_rng([args.seed, index, 1])
        for s, g in free_pairs(env, sc["bounds"], per, rng):
            exists = None
            if oracle is not None:
                exists = math.isfinite(oracle.shortest(env.to_local(s), env.to_local(g)))
                solvable += exists
                unsolvable += not exists
            for method in methods:
                run += 1
                where = (f"scenario {index} (seed {args.seed}) {method} "
                         f"{s.tolist()} -> {g.tolist()}")
                t0 = time.perf_counter()
                try:
                    res = env.plan(s, g, method, time_limit=args.time_limit,
                                   **options[method])
                except Exception:  # noqa: BLE001 - counting every escape is the point
                    crashes.append(f"{where}: {traceback.format_exc(limit=3)}")
                    continue
                dt = time.perf_counter() - t0
                seconds_by_method[method] += dt
                if dt > slowest[0]:
                    slowest = (dt, f"{where}: {res.status.value}, {len(sc['obstacles'])} "
                                   f"obstacles, scale {sc['scale']:g}")
                st = res.status.value
                statuses[method][st] = statuses[method].get(st, 0) + 1
                if res.status is PlanStatus.SUCCESS:
                    breach = check_path(res.path, s, g, reference, sc["clearance"])
                    if breach is not None:
                        invalid.append(f"{where}: {breach}")
                    if exists is False:
                        invalid.append(f"{where}: SUCCESS where the oracle finds no path")
                elif res.status is PlanStatus.FAILED and exists:
                    failed_solvable[method] += 1
                elif res.status is PlanStatus.NO_PATH and exists:
                    no_path_solvable[method] += 1
    total = time.perf_counter() - t_start

    print(f"queries run: {run} in {total:.1f} s")
    print(f"invalid paths: {len(invalid)}")
    for line in invalid[:10]:
        print(f"  {line}")
    print(f"exceptions: {len(crashes)}")
    for line in crashes[:5]:
        print(f"  {line}")
    print("statuses by method:")
    for method in methods:
        counts = ", ".join(f"{k} {v}" for k, v in sorted(statuses[method].items()))
        n = sum(statuses[method].values())
        mean_ms = 1e3 * seconds_by_method[method] / max(n, 1)
        print(f"  {method:<12} {counts}  (mean {mean_ms:.2f} ms)")
    if args.oracle:
        print(f"solvable queries (brute-force visibility graph): {solvable}, "
              f"unsolvable: {unsolvable}")
        for method in methods:
            rate = 100 * failed_solvable[method] / max(solvable, 1)
            print(f"  {method:<12} FAILED on solvable: {failed_solvable[method]} ({rate:.2f} %), "
                  f"NO_PATH on solvable: {no_path_solvable[method]}")
    print(f"slowest query: {slowest[0] * 1e3:.1f} ms, {slowest[1]}")
    if args.json:
        Path(args.json).write_text(json.dumps({
            "igpath": igpath.__version__, "python": sys.version, "host": platform.node(),
            "seed": args.seed, "scenarios": args.scenarios, "queries_per_method": per,
            "queries_run": run, "seconds": total, "invalid": invalid, "exceptions": crashes,
            "statuses": statuses, "solvable": solvable, "failed_on_solvable": failed_solvable,
            "no_path_on_solvable": no_path_solvable,
            "slowest": {"seconds": slowest[0], "query": slowest[1]},
        }, indent=1), encoding="utf-8")
    return 1 if invalid or crashes else 0


if __name__ == "__main__":
    sys.exit(main())
