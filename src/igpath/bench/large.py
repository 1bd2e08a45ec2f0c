"""``igpath bench large``: preparing and querying from 10 to 10,000 obstacles.

Obstacles are seeded random convex polygons, one per 10 × 10 cell of a square grid (so the
map grows with the count and stays navigable). For each size an ``Environment`` is prepared
(clearance 0.5) and seeded random queries between free points anywhere on the map (they cross
up to ~140 obstacles at 10,000) are planned with ``igp``; the median of "local" queries (goal
within ten cells of the start) is reported beside it. Every other registered method is
prepared and queried in a child process with a time limit and an address-space cap, and its
preparation time and peak resident memory are reported (or why it did not finish).

Bars, at the largest size run: preparing the ``Environment`` ≤ 2 s and the igp median query
≤ 20 ms.
"""

from __future__ import annotations

import math
import multiprocessing
import statistics
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from ..environment import Environment
from ..errors import InvalidInputError
from ..planning.registry import available_methods
from .records import Progress, prepare_run, provenance
from .report import Bar, bar_limits, write_report

__all__ = ["run_large", "grid_obstacles", "BARS", "FULL_SIZES", "QUICK_SIZES"]

CELL = 10.0
CLEARANCE = 0.5
FULL_SIZES = (10, 100, 1000, 10000)
QUICK_SIZES = (10, 100)
BARS = {"prepare_s": 2.0, "igp_median_ms": 20.0}


def grid_obstacles(count: int, seed: int, cell: float = CELL, fill: float = 0.35
                   ) -> list[np.ndarray]:
    """``count`` seeded random convex obstacles, one per cell of a square grid (fast at any n).

    Parameters
    ----------
    count : int
        Obstacles wanted.
    seed : int
        Random seed.
    cell : float
        Side of a grid cell; the grid starts at (0, 0).
    fill : float
        Obstacle radius as a fraction of the cell (below 0.5 leaves free corridors).

    Returns
    -------
    list of numpy.ndarray
        Counter-clockwise rings.
    """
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


def _free_points(env: Environment, count: int, side: float, rng: np.random.Generator
                 ) -> list[np.ndarray]:
    out: list[np.ndarray] = []
    while len(out) < count:
        try:
            out.append(env.check_endpoint(rng.uniform(0.0, side, 2), "point"))
        except InvalidInputError:
            continue
    return out


def _local_pairs(env: Environment, starts: list[np.ndarray], side: float,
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


def _time_queries(env: Environment, method: str, pairs: Sequence[tuple[np.ndarray, np.ndarray]],
                  time_limit: float) -> tuple[list[float], dict[str, int]]:
    env.planner(method)  # prepared before timing
    seconds, statuses = [], {}
    for s, g in pairs:
        t0 = time.perf_counter()
        res = env.plan(s, g, method, time_limit=time_limit)
        seconds.append(time.perf_counter() - t0)
        statuses[res.status.value] = statuses.get(res.status.value, 0) + 1
    return seconds, statuses


def _child(conn: Any, method: str, obstacles: list[np.ndarray], side: float, pairs: list,
           time_limit: float, memory_cap_gb: float) -> None:
    """Child process: build the environment, prepare ``method``, time its queries."""
    import resource

    cap = int(memory_cap_gb * 2**30)
    resource.setrlimit(resource.RLIMIT_AS, (cap, cap))
    try:
        env = Environment(obstacles, clearance=CLEARANCE, bounds=(0.0, 0.0, side, side))
        t0 = time.perf_counter()
        env.planner(method)
        prep = time.perf_counter() - t0
        secs, stat = _time_queries(env, method, pairs, time_limit)
        rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # KiB → MiB
        conn.send({"prepare_s": prep, "peak_rss_mb": rss,
                   "median_ms": 1e3 * statistics.median(secs), "statuses": stat})
    except MemoryError:
        conn.send({"error": f"prepare exceeded the {memory_cap_gb:g} GiB memory cap"})
    except Exception as exc:  # noqa: BLE001 - reported, not hidden
        conn.send({"error": f"{type(exc).__name__}: {exc}"})


def _elsewhere(method: str, obstacles: list[np.ndarray], side: float, pairs: list,
               time_limit: float, timeout: float, memory_cap_gb: float) -> dict[str, Any]:
    """Prepare and query ``method`` in a child process with a time and memory cap."""
    ctx = multiprocessing.get_context("fork")
    parent, child = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(child, method, obstacles, side, pairs, time_limit,
                                            memory_cap_gb))
    t0 = time.perf_counter()
    proc.start()
    child.close()
    result = (parent.recv() if parent.poll(timeout)
              else {"error": f"prepare + queries took > {timeout:g} s"})
    if proc.is_alive():
        proc.kill()
    proc.join()
    result.setdefault("wall_s", time.perf_counter() - t0)
    return result


def _size(n: int, seed: int, queries: int, other_queries: int, methods: Sequence[str],
          time_limit: float, timeout: float, memory_cap_gb: float) -> dict[str, Any]:
    obstacles = grid_obstacles(n, seed)
    side = math.ceil(math.sqrt(n)) * CELL
    t0 = time.perf_counter()
    env = Environment(obstacles, clearance=CLEARANCE, bounds=(0.0, 0.0, side, side))
    prepare = time.perf_counter() - t0
    rng = np.random.default_rng([seed, n])
    pts = _free_points(env, 2 * queries, side, rng)
    pairs = list(zip(pts[::2], pts[1::2], strict=True))
    igp_s, igp_status = _time_queries(env, "igp", pairs, time_limit)
    local_s, _ = _time_queries(env, "igp", _local_pairs(env, pts[::2], side, rng), time_limit)
    return {"obstacles": n, "covers": len(env.covers), "prepare_s": prepare,
            "igp_median_ms": 1e3 * statistics.median(igp_s),
            "igp_p90_ms": 1e3 * float(np.quantile(igp_s, 0.9)), "igp_max_ms": 1e3 * max(igp_s),
            "igp_statuses": igp_status, "igp_local_median_ms": 1e3 * statistics.median(local_s),
            "other": {m: _elsewhere(m, obstacles, side, pairs[:other_queries], time_limit,
                                    timeout, memory_cap_gb) for m in methods if m != "igp"}}


def run_large(out: str | Path, *, quick: bool = False, sizes: Sequence[int] | None = None,
              queries: int | None = None, other_queries: int = 10, seed: int = 0,
              time_limit: float = 10.0, prepare_timeout: float = 300.0,
              memory_cap_gb: float = 4.0, methods: Sequence[str] | None = None,
              bars: Sequence[str] | None = None, stream: TextIO | None = None) -> int:
    """Run the sizes; write ``large.json`` and ``summary-large.md`` into ``out``.

    Parameters
    ----------
    out : path-like
        Output folder (created).
    quick : bool
        10 and 100 obstacles, 10 queries each (seconds).
    sizes : sequence of int, optional
        Obstacle counts (default 10, 100, 1,000, 10,000).
    queries : int, optional
        igp queries per size (default 50; 10 quick).
    other_queries : int
        Queries per size for each other method.
    seed : int
        Seed of the maps and queries.
    time_limit : float
        Seconds per query.
    prepare_timeout : float
        Seconds allowed to prepare and query another method in its child process.
    memory_cap_gb : float
        Address-space cap of that child process, GiB.
    methods : sequence of str, optional
        Other methods timed beside igp (default: every registered one).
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
    folder, queries = prepare_run(out, queries, 10 if quick else 50)
    sizes = list(sizes or (QUICK_SIZES if quick else FULL_SIZES))
    if min(sizes) < 1:
        raise InvalidInputError(f"sizes: every obstacle count must be >= 1, got {sizes}")
    methods = list(available_methods() if methods is None else methods)
    progress = Progress(len(sizes), stream)
    rows = []
    for n in sizes:
        rows.append(_size(n, seed, queries, other_queries, methods, time_limit,
                          prepare_timeout, memory_cap_gb))
        progress.step(f"{n} obstacles")
    biggest = max(rows, key=lambda r: r["obstacles"])
    header = provenance(benchmark="igpath bench large", seed=seed, quick=quick,
                        sizes=",".join(map(str, sizes)), igp_queries=queries,
                        other_queries=other_queries, time_limit_s=time_limit,
                        memory_cap_gb=memory_cap_gb, clearance=f"{CLEARANCE:g} (inflate)",
                        methods=",".join(methods))
    n = biggest["obstacles"]
    judged = [Bar("prepare_s", f"preparing the Environment at {n} obstacles",
                  biggest["prepare_s"], limits["prepare_s"], unit="s"),
              Bar("igp_median_ms", f"igp median query at {n} obstacles (free points anywhere)",
                  biggest["igp_median_ms"], limits["igp_median_ms"], unit="ms")]
    return write_report(folder, "large", header, rows, judged,
                        "Large maps: 10 to 10,000 obstacles", _summary(rows))


def _summary(rows: Sequence[dict]) -> str:
    out = ["| obstacles | covers | prepare s | igp median ms | p90 ms | max ms | local median ms "
           "| igp statuses | other methods: median ms (prepare s / child peak RSS) |",
           "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        notes = []
        for m, o in r["other"].items():
            notes.append(f"{m}: {o['error']}" if "error" in o else
                         f"{m} {o['median_ms']:.1f} (prep {o['prepare_s']:.2f} s / "
                         f"{o['peak_rss_mb']:.0f} MB)")
        statuses = ", ".join(f"{k} {v}" for k, v in sorted(r["igp_statuses"].items()))
        out.append(f"| {r['obstacles']} | {r['covers']} | {r['prepare_s']:.3f} | "
                   f"{r['igp_median_ms']:.2f} | {r['igp_p90_ms']:.2f} | {r['igp_max_ms']:.2f} | "
                   f"{r['igp_local_median_ms']:.2f} | {statuses} | {'; '.join(notes)} |")
    out += ["", "Queries join random free points anywhere on the map; \"local\" ones end within "
            "ten cells of the start. Other methods run in a child process with a memory cap."]
    return "\n".join(out)
