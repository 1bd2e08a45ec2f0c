"""Scale benchmark: Environment preparation and query times from 10 to 10,000 obstacles.

Obstacles are seeded random convex polygons, one per 10 × 10 cell of a square grid (so the
map grows with the count and stays navigable). For each size the script prepares an
Environment (clearance 0.5), then runs seeded random queries between free points with igp
(and every other registered method, on fewer queries), and prints a table. Bars: preparation
≤ 2 s and igp median ≤ 20 ms at 10,000 obstacles, judged on queries between random free
points anywhere on the map (they cross up to ~140 obstacles at 10,000); the median of
"local" queries (goal within ten cells of the start) is printed beside it. Every other
registered method (``visgraph`` among them) is prepared and queried in a child process
with a time limit (``--prepare-timeout``) and an address-space cap (``--memory-cap``), and
its preparation time and peak resident memory are printed (or why it did not finish).

Usage: ``python benchmarks/scale.py [--sizes 10 100 1000 10000] [--queries 50] [--seed 0]
[--json out.json]``.
"""

from __future__ import annotations

import argparse
import json
import math
import multiprocessing
import platform
import resource
import statistics
import sys
import time

import numpy as np

import igpath
from igpath import Environment, InvalidInputError

CELL = 10.0
PREPARE_BAR_S = 2.0
IGP_MEDIAN_BAR_MS = 20.0


def grid_obstacles(count: int, seed: int, cell: float = CELL, fill: float = 0.35
                   ) -> list[np.ndarray]:
    """``count`` seeded random convex obstacles, one per cell of a square grid."""
    rng = np.random.default_rng(seed)
    side = math.ceil(math.sqrt(count))
    out = []
    for k in range(count):
        row, col = divmod(k, side)
        centre = (np.array([col, row]) + 0.5 + rng.uniform(-0.1, 0.1, 2)) * cell
        slots = np.sort(rng.choice(48, size=int(rng.integers(4, 9)), replace=False))
        angles = slots * (2 * math.pi / 48)
        r = fill * cell * rng.uniform(0.7, 1.0, len(slots))
        out.append(centre + np.column_stack([r * np.cos(angles), r * np.sin(angles)]))
    return out


def free_points(env: Environment, count: int, side: float, rng: np.random.Generator
                ) -> list[np.ndarray]:
    """Seeded random points outside every obstacle's clearance zone."""
    out: list[np.ndarray] = []
    while len(out) < count:
        p = rng.uniform(0.0, side, 2)
        try:
            out.append(env.check_endpoint(p, "point"))
        except InvalidInputError:
            continue
    return out


def local_pairs(env: Environment, starts: list[np.ndarray], side: float,
                rng: np.random.Generator, reach: float = 10 * CELL
                ) -> list[tuple[np.ndarray, np.ndarray]]:
    """For each start, a free goal at most ``reach`` away (about ten obstacles)."""
    out = []
    for s in starts:
        for _ in range(1000):
            g = np.clip(s + rng.uniform(-reach, reach, 2), 0.0, side)
            try:
                out.append((s, env.check_endpoint(g, "goal")))
                break
            except InvalidInputError:
                continue
    return out


def time_queries(env: Environment, method: str, pairs: list[tuple[np.ndarray, np.ndarray]],
                 time_limit: float) -> tuple[list[float], dict[str, int]]:
    env.planner(method)  # prepared before timing
    seconds, statuses = [], {}
    for s, g in pairs:
        t0 = time.perf_counter()
        res = env.plan(s, g, method, time_limit=time_limit)
        seconds.append(time.perf_counter() - t0)
        statuses[res.status.value] = statuses.get(res.status.value, 0) + 1
    return seconds, statuses


def _prepare_child(conn, method: str, obstacles: list[np.ndarray], side: float,
                   pairs: list, time_limit: float, memory_cap: float) -> None:
    """Child process: build the environment, prepare ``method``, time its queries."""
    cap = int(memory_cap * 2**30)
    resource.setrlimit(resource.RLIMIT_AS, (cap, cap))
    try:
        env = Environment(obstacles, clearance=0.5, bounds=(0.0, 0.0, side, side))
        t0 = time.perf_counter()
        env.planner(method)
        prep = time.perf_counter() - t0
        secs, stat = time_queries(env, method, pairs, time_limit)
        rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # KiB → MiB
        conn.send({"prepare_s": prep, "peak_rss_mb": rss,
                   "median_ms": 1e3 * statistics.median(secs), "statuses": stat})
    except MemoryError:
        conn.send({"error": f"prepare exceeded the {memory_cap:g} GiB memory cap"})
    except Exception as exc:  # noqa: BLE001 - reported, not hidden
        conn.send({"error": f"{type(exc).__name__}: {exc}"})


def prepare_elsewhere(method: str, obstacles: list[np.ndarray], side: float, pairs: list,
                      time_limit: float, timeout: float, memory_cap: float) -> dict:
    """Prepare and query ``method`` in a child process with a time and memory cap."""
    ctx = multiprocessing.get_context("fork")
    parent, child = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_prepare_child,
                       args=(child, method, obstacles, side, pairs, time_limit, memory_cap))
    t0 = time.perf_counter()
    proc.start()
    child.close()
    got = parent.poll(timeout)
    result = parent.recv() if got else {"error": f"prepare + queries took > {timeout:g} s"}
    if proc.is_alive():
        proc.kill()
    proc.join()
    result.setdefault("wall_s", time.perf_counter() - t0)
    return result


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[10, 100, 1000, 10000])
    parser.add_argument("--queries", type=int, default=50, help="igp queries per size")
    parser.add_argument("--other-queries", type=int, default=10,
                        help="queries per size for the other methods")
    parser.add_argument("--time-limit", type=float, default=10.0)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--methods", nargs="*", default=None,
                        help="other methods to time beside igp (default: all registered)")
    parser.add_argument("--prepare-timeout", type=float, default=300.0,
                        help="seconds allowed to prepare another method (in a child process)")
    parser.add_argument("--memory-cap", type=float, default=4.0,
                        help="address-space cap in GiB for that child process")
    parser.add_argument("--json", help="also write the raw results here")
    args = parser.parse_args(argv)

    methods = igpath.available_methods() if args.methods is None else ["igp", *args.methods]
    print(f"igpath {igpath.__version__}, Python {platform.python_version()}, "
          f"{platform.machine()}, seed {args.seed}, methods {methods}")
    rows = []
    header = (f"{'obstacles':>9} {'covers':>7} {'prepare s':>9} {'igp med ms':>10} "
              f"{'igp p90 ms':>10} {'igp max ms':>10} {'local med':>10}  "
              "igp statuses; other methods: median ms (prepare s / child peak RSS)")
    print(header)
    print("-" * len(header))
    for n in args.sizes:
        obstacles = grid_obstacles(n, args.seed)
        side = math.ceil(math.sqrt(n)) * CELL
        t0 = time.perf_counter()
        env = Environment(obstacles, clearance=0.5, bounds=(0.0, 0.0, side, side))
        prepare = time.perf_counter() - t0
        rng = np.random.default_rng([args.seed, n])
        pts = free_points(env, 2 * args.queries, side, rng)
        pairs = list(zip(pts[::2], pts[1::2], strict=True))
        igp_s, igp_status = time_queries(env, "igp", pairs, args.time_limit)
        local = local_pairs(env, pts[::2], side, rng)
        local_s, _ = time_queries(env, "igp", local, args.time_limit)
        row = {"obstacles": n, "covers": len(env.covers), "prepare_s": prepare,
               "igp_median_ms": 1e3 * statistics.median(igp_s),
               "igp_p90_ms": 1e3 * float(np.quantile(igp_s, 0.9)),
               "igp_max_ms": 1e3 * max(igp_s), "igp_statuses": igp_status,
               "igp_local_median_ms": 1e3 * statistics.median(local_s), "other": {}}
        notes = [",".join(f"{k} {v}" for k, v in sorted(igp_status.items()))]
        for method in methods:
            if method == "igp":
                continue
            other = prepare_elsewhere(method, obstacles, side, pairs[: args.other_queries],
                                      args.time_limit, args.prepare_timeout, args.memory_cap)
            row["other"][method] = other
            if "error" in other:
                notes.append(f"{method}: {other['error']}")
            else:
                notes.append(f"{method} {other['median_ms']:.1f} (prep "
                             f"{other['prepare_s']:.2f}s/{other['peak_rss_mb']:.0f}MB)")
        rows.append(row)
        print(f"{n:>9} {row['covers']:>7} {prepare:>9.3f} {row['igp_median_ms']:>10.2f} "
              f"{row['igp_p90_ms']:>10.2f} {row['igp_max_ms']:>10.2f} "
              f"{row['igp_local_median_ms']:>10.2f}  " + "; ".join(notes))
    biggest = max(rows, key=lambda r: r["obstacles"])
    ok_prep = biggest["prepare_s"] <= PREPARE_BAR_S
    ok_igp = biggest["igp_median_ms"] <= IGP_MEDIAN_BAR_MS
    print(f"bars at {biggest['obstacles']} obstacles: prepare {biggest['prepare_s']:.3f} s "
          f"(<= {PREPARE_BAR_S} s: {'ok' if ok_prep else 'MISSED'}), igp median "
          f"{biggest['igp_median_ms']:.2f} ms (<= {IGP_MEDIAN_BAR_MS} ms: "
          f"{'ok' if ok_igp else 'MISSED'})")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump({"igpath": igpath.__version__, "python": sys.version, "seed": args.seed,
                       "host": platform.node(), "rows": rows}, fh, indent=1)
    return 0 if ok_prep and ok_igp else 1


if __name__ == "__main__":
    sys.exit(main())
