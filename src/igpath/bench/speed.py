"""``igpath bench speed``: query times against compiled grid planners, with and without kernels.

On each map the same queries are planned, interleaved in one run, by

- ``igp`` and ``visgraph`` with the compiled kernels (:mod:`igpath.kernels`) and without
  them (``…-geos``: every decision by GEOS, the code before the kernels), full
  ``env.plan`` calls (end-point checks, planning, the path check), clearance 0;
- ``pyastar2d`` (C++ A*, 8-connected) and scikit-image's ``MCP_Geometric`` on a 1 m grid of
  the same obstacles (a cell is blocked when its centre is in or on an obstacle), prepared
  once per map; their path runs from the start through the cell centres to the goal.

Maps: seeded dense 40×40 (~30 obstacles) and sparse 100×100 (~15) maps of ``igpath
generate`` from the paper's start (1, 1), as ``igpath bench igp`` uses them, and square
grids of 500 and 10,000 random convex obstacles (one per 10 m cell) with random free end
points. Also the path checker alone on the dense-40 ``igp`` paths. The bars are issue 14's;
the run exits 1 when one is missed or when a kernel run's status or length (1e-12 relative)
differs from the GEOS run's.
"""

from __future__ import annotations

import cProfile
import io
import math
import pstats
import statistics
import time
from collections import defaultdict
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import shapely

from .. import kernels
from ..environment import Environment
from ..errors import InvalidInputError
from ..generate import random_convex_polygon, random_scenario
from ..planning.validation import check_path
from .igp import MAPS
from .records import prepare_run, provenance, write_csv

__all__ = ["run_speed", "BARS_MS", "PATH_CHECK_BAR_US", "SPEED_COLUMNS", "grid_obstacles"]

#: Issue 14's bars: median full ``env.plan`` ms per (map, method).
BARS_MS = {("dense-40", "igp"): 0.15, ("dense-40", "visgraph"): 0.10,
           ("sparse-100", "igp"): 0.15, ("sparse-100", "visgraph"): 0.10,
           ("obstacles-500", "igp"): 1.0, ("obstacles-500", "visgraph"): 0.5,
           ("obstacles-10000", "igp"): 3.0}
#: The path check's bar on a dense-40 path (µs).
PATH_CHECK_BAR_US = 30.0
#: The visibility graph is not prepared above this many obstacles (memory grows with n²).
VISGRAPH_MAX = 1000
CELL = 10.0
SPEED_COLUMNS = ["map", "seed", "query", "label", "status", "length", "median_ms", "min_ms",
                 "repeats", "message"]


def grid_obstacles(count: int, seed: int) -> list[np.ndarray]:
    """Return ``count`` seeded random convex obstacles, one per 10 m cell of a square grid."""
    rng = np.random.default_rng(seed)
    side = math.ceil(math.sqrt(count))
    out = []
    for k in range(count):
        row, col = divmod(k, side)
        centre = (np.array([col, row]) + 0.5 + rng.uniform(-0.1, 0.1, 2)) * CELL
        out.append(random_convex_polygon(rng, centre, 0.35 * CELL, int(rng.integers(4, 9))))
    return out


def _maps(quick: bool, seeds: int, targets: int, sizes: Sequence[int]):
    """Yield (map name, seed, environment, [(start, goal), ...])."""
    for name, (area, count) in MAPS.items():  # the maps of `igpath bench igp`
        for seed in range(seeds):
            sc = random_scenario(area, count, seed, goals=targets, clearance=0.0)
            env = Environment(sc.obstacles, clearance=0.0, bounds=sc.bounds)
            yield name, seed, env, [(sc.start, g) for g in sc.goals]
    for count in sizes:
        obstacles = grid_obstacles(count, 0)
        side = math.ceil(math.sqrt(count)) * CELL
        env = Environment(obstacles, clearance=0.0, bounds=(0, 0, side, side))
        rng = np.random.default_rng([count, 1])
        points: list[np.ndarray] = []
        while len(points) < 2 * targets:
            try:
                points.append(env.check_endpoint(rng.uniform(0.0, side, 2), "point"))
            except InvalidInputError:
                continue
        yield f"obstacles-{count}", 0, env, list(zip(points[::2], points[1::2], strict=True))


class _Grid:
    """A 1 m occupancy grid of an environment's covers, for the grid planners."""

    def __init__(self, env: Environment) -> None:
        xmin, ymin, xmax, ymax = env.bounds
        self.lo = np.array([xmin, ymin])
        nx, ny = int(math.ceil(xmax - xmin)), int(math.ceil(ymax - ymin))
        cx, cy = np.meshgrid(xmin + np.arange(nx) + 0.5, ymin + np.arange(ny) + 0.5,
                             indexing="ij")
        covers = shapely.union_all([shapely.Polygon(c) for c in env.convex_covers])
        shapely.prepare(covers)
        self.blocked = shapely.intersects_xy(covers, cx, cy)
        self.weights = np.where(self.blocked, np.inf, 1.0).astype(np.float32)
        self.costs = np.where(self.blocked, np.inf, 1.0)
        self.shape = (nx, ny)

    def cell(self, p: np.ndarray) -> tuple[int, int] | None:
        i, j = (int(v) for v in np.floor(p - self.lo))
        i, j = min(max(i, 0), self.shape[0] - 1), min(max(j, 0), self.shape[1] - 1)
        return None if self.blocked[i, j] else (i, j)

    def length(self, start: np.ndarray, goal: np.ndarray, cells: np.ndarray) -> float:
        pts = np.vstack([start, self.lo + np.asarray(cells, dtype=float) + 0.5, goal])
        legs = np.diff(pts, axis=0)
        return float(np.hypot(legs[:, 0], legs[:, 1]).sum())


def _require_grid_planners() -> None:
    """Refuse to start without the grid planners the run is measured against."""
    import importlib.util

    missing = [name for name, module in (("pyastar2d", "pyastar2d"), ("scikit-image", "skimage"))
               if importlib.util.find_spec(module) is None]
    if missing:
        raise InvalidInputError(f"igpath bench speed compares against {' and '.join(missing)}, "
                                "which is not installed: pip install -e '.[bench]'")


def _grid_planners(grid: _Grid) -> dict[str, Callable[[np.ndarray, np.ndarray], Any]]:
    import pyastar2d
    from skimage.graph import MCP_Geometric

    mcp = MCP_Geometric(grid.costs, fully_connected=True)

    def astar(s, g):
        a, b = grid.cell(s), grid.cell(g)
        return None if a is None or b is None else pyastar2d.astar_path(
            grid.weights, a, b, allow_diagonal=True)

    def mcp_path(s, g):
        a, b = grid.cell(s), grid.cell(g)
        if a is None or b is None:
            return None
        mcp.find_costs([a], [b], find_all_ends=True)
        return np.array(mcp.traceback(b))

    return {"pyastar2d": astar, "skimage-mcp": mcp_path}


def _time(fn: Callable[[], Any]) -> tuple[float, Any]:
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def _query_rows(name, seed, env, queries, repeats, grid_fns, grid, rows, paths) -> None:
    """Time every variant on every query, interleaved; append one row per (query, variant)."""
    methods = ["igp"] + (["visgraph"] if len(env.workspace.covers()) <= VISGRAPH_MAX else [])
    s0, g0 = queries[0]
    for m in methods:  # prepared, and the kernels compiled (or loaded), before any timing
        for on in (True, True, False):  # the second: the one-call route (igpath.one_call)
            with kernels.use(on):
                env.plan(s0, g0, m)
    for q, (s, g) in enumerate(queries):
        times: dict[str, list[float]] = defaultdict(list)
        outcome: dict[str, tuple[str, float, str]] = {}
        for _ in range(repeats):
            for m in methods:
                for on in (True, False):
                    label = m if on else f"{m}-geos"
                    with kernels.use(on):
                        sec, res = _time(lambda m=m, s=s, g=g: env.plan(s, g, m))
                    times[label].append(sec)
                    outcome[label] = (res.status.value, res.length, res.message)
                    if on and m == "igp" and name == "dense-40" and res.success:
                        paths[(seed, q)] = res.path
            for label, fn in grid_fns.items():
                sec, cells = _time(lambda fn=fn, s=s, g=g: fn(s, g))
                times[label].append(sec)
                outcome[label] = (("no_path", math.inf, "start/goal cell blocked") if cells is None
                                  or len(cells) == 0 else
                                  ("success", grid.length(s, g, cells), ""))
        for label, secs in times.items():
            status, length, message = outcome[label]
            rows.append({"map": name, "seed": seed, "query": q, "label": label,
                         "status": status, "length": length,
                         "median_ms": 1e3 * statistics.median(secs), "min_ms": 1e3 * min(secs),
                         "repeats": repeats, "message": message})


def _path_check_us(maps_envs: dict, paths: dict, repeats: int) -> dict[str, float]:
    """Median µs of check_path on the dense-40 igp paths, kernels on and off (interleaved)."""
    out: dict[str, list[float]] = {"kernels": [], "geos": []}
    for (seed, _), world in paths.items():
        ws = maps_envs[seed].workspace
        local = ws.to_local(world)
        args = (local, local[0], local[-1], ws.grown_covers(), ws.covers(),
                ws.promised_clearance, ws.origin)
        for _ in range(max(repeats, 3)):
            for on, key in ((True, "kernels"), (False, "geos")):
                with kernels.use(on):
                    out[key].append(_time(lambda args=args: check_path(*args))[0])
    return {k: 1e6 * statistics.median(v) if v else math.nan for k, v in out.items()}


def _mismatches(rows: list[dict]) -> list[str]:
    """Return the queries whose kernel run differs from the GEOS run (status, length 1e-12)."""
    index = {(r["map"], r["seed"], r["query"], r["label"]): r for r in rows}
    out = []
    for (m, seed, q, label), r in index.items():
        ref = index.get((m, seed, q, f"{label}-geos"))
        if ref is None:
            continue
        same_len = (r["length"] == ref["length"] or math.isclose(r["length"], ref["length"],
                                                                 rel_tol=1e-12))
        if r["status"] != ref["status"] or not same_len:
            out.append(f"{m} seed {seed} query {q} {label}: {r['status']} {r['length']!r} vs "
                       f"GEOS {ref['status']} {ref['length']!r}")
    return out


def _summary(rows: list[dict], check_us: dict[str, float], mismatches: list[str]
             ) -> tuple[str, int]:
    """Return the Markdown summary and the number of bars missed."""
    optimum = {(r["map"], r["seed"], r["query"]): r["length"] for r in rows
               if r["label"] == "visgraph-geos" and r["status"] == "success"}
    groups: dict[tuple[str, str], list[dict]] = defaultdict(list)
    for r in rows:
        groups[(r["map"], r["label"])].append(r)
    lines = ["| map | method | queries | median ms | p95 ms | success | length / optimum "
             "(median, p95) | bar |", "|---|---|---|---|---|---|---|---|"]
    missed = 0
    for (m, label), rs in groups.items():
        ms = [r["median_ms"] for r in rs]
        med = statistics.median(ms)
        ok = [r for r in rs if r["status"] == "success"]
        ratios = [r["length"] / optimum[(m, r["seed"], r["query"])] for r in ok
                  if (m, r["seed"], r["query"]) in optimum]
        ratio = (f"{np.percentile(ratios, 50):.3f}, {np.percentile(ratios, 95):.3f}"
                 if ratios else "n/a")
        bar = BARS_MS.get((m, label))
        verdict = ""
        if bar is not None:
            met = med <= bar
            missed += not met
            verdict = f"≤ {bar:g} ms: {'met' if met else 'MISSED'}"
        lines.append(f"| {m} | {label} | {len(rs)} | {med:.3f} | {np.percentile(ms, 95):.3f} "
                     f"| {len(ok) / len(rs):.0%} | {ratio} | {verdict} |")
    k_us, g_us = check_us["kernels"], check_us["geos"]
    met = k_us <= PATH_CHECK_BAR_US
    missed += not met
    lines += ["", f"Path check on the dense-40 igp paths: {k_us:.1f} µs with kernels, "
              f"{g_us:.1f} µs GEOS only (bar ≤ {PATH_CHECK_BAR_US:g} µs: "
              f"{'met' if met else 'MISSED'})."]
    lines += ["", f"Kernel runs identical to GEOS runs (status, length to 1e-12): "
              f"{'yes' if not mismatches else 'NO, ' + str(len(mismatches)) + ' differ'}."]
    lines += [f"- {m}" for m in mismatches[:20]]
    return "\n".join(lines), missed + (1 if mismatches else 0)


def profile_queries(repeats: int = 200) -> str:
    """Return cProfile's top functions of one dense-40 igp and one visgraph query, repeated."""
    sc = random_scenario(40, 30, 0, goals=1, clearance=0.0)
    env = Environment(sc.obstacles, clearance=0.0, bounds=sc.bounds)
    out = []
    for method in ("igp", "visgraph"):
        env.plan(sc.start, sc.goals[0], method)
        prof = cProfile.Profile()
        prof.enable()
        for _ in range(repeats):
            env.plan(sc.start, sc.goals[0], method)
        prof.disable()
        buffer = io.StringIO()
        pstats.Stats(prof, stream=buffer).sort_stats("tottime").print_stats(12)
        out.append(f"## {method} (kernels {'on' if kernels.enabled() else 'off'}), "
                   f"{repeats} queries\n\n```\n{buffer.getvalue().strip()}\n```")
    return "\n\n".join(out)


def run_speed(out: str | Path, *, quick: bool = False, repeats: int | None = None,
              seeds: int | None = None, targets: int | None = None,
              sizes: Sequence[int] | None = None) -> tuple[Path, int]:
    """Run the speed benchmark; write ``speed.csv`` and ``summary-speed.md`` into ``out``.

    Parameters
    ----------
    out : path-like
        Output folder (created).
    quick : bool
        One seed, 4 targets, 1 repeat, no large maps (seconds).
    repeats : int, optional
        Timings per query and variant (default 5; 1 when quick); their median is kept.
    seeds : int, optional
        Maps per kind (default 3; 1 when quick).
    targets : int, optional
        Queries per map (default 20; 4 when quick).
    sizes : sequence of int, optional
        Obstacle counts of the large maps (default 500 and 10,000; none when quick).

    Returns
    -------
    pathlib.Path, int
        The CSV written and the number of bars missed (a differing kernel run counts as one).
    """
    _require_grid_planners()
    folder, repeats = prepare_run(out, repeats, 1 if quick else 5)
    seeds = seeds or (1 if quick else 3)
    targets = targets or (4 if quick else 20)
    sizes = tuple(sizes) if sizes is not None else (() if quick else (500, 10_000))
    if not kernels.available():
        raise InvalidInputError("kernels: numba is not importable here; nothing to compare")
    rows: list[dict] = []
    paths: dict = {}
    dense_envs: dict = {}
    for name, seed, env, queries in _maps(quick, seeds, targets, sizes):
        if name == "dense-40":
            dense_envs[seed] = env
        grid = _Grid(env)
        _query_rows(name, seed, env, queries, repeats, _grid_planners(grid), grid, rows, paths)
    check_us = _path_check_us(dense_envs, paths, repeats)
    mismatches = _mismatches(rows)
    summary, missed = _summary(rows, check_us, mismatches)
    header = provenance(benchmark="igpath bench speed", repeats=repeats, seeds=seeds,
                        targets=targets, sizes=list(sizes), clearance="0",
                        path_check_us_kernels=f"{check_us['kernels']:.2f}",
                        path_check_us_geos=f"{check_us['geos']:.2f}")
    csv_path = folder / "speed.csv"
    write_csv(csv_path, header, rows, SPEED_COLUMNS)
    text = "\n".join(f"- {k}: {v}" for k, v in header.items()) + "\n\n" + summary + "\n"
    (folder / "summary-speed.md").write_text(text, encoding="utf-8")
    return csv_path, missed
