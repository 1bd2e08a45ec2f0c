"""``igpath bench fairness``: is igpath's grid A* a fair baseline? Against ``pathfinding``'s A*.

Both search the same occupancy grid (igpath's rasterisation of the grown obstacles, on the
paper's environments), from the centre of the start cell to the centre of the goal cell,
8-connected without corner cutting (pathfinding's ``DiagonalMovement.only_when_no_obstacle``),
octile heuristic. Only the search is timed: igpath's ``AStarPlanner.query`` (which allocates
its per-query state) against pathfinding's ``find_path`` (its per-query ``grid.cleanup()`` is
*not* timed, in its favour). Bars: the median time ratio igpath / pathfinding ≤ 2 (a baseline
no more than twice as slow as a plain implementation) and equal lengths (both are optimal on
the grid; 1e-9 relative). Needs ``pip install 'igpath[bench]'`` (pathfinding); without it the
bars are not measured and the run exits 1.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Sequence
from importlib import metadata
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from ..planning.base import Deadline
from .paper import environment_specs, make_environment
from .records import Progress, prepare_run, provenance
from .report import Bar, bar_limits, write_report

__all__ = ["run_fairness", "BARS"]

BARS = {"time_ratio_median": 2.0, "length_rel_diff": 1e-9}
RESOLUTIONS = (1.0, 0.5)
#: (coverages, resolutions, targets per environment, repeats) of a full and a quick run.
FULL_SIZE = ((0.2, 0.3), RESOLUTIONS, 4, 9)
QUICK_SIZE = ((0.2,), (1.0,), 2, 1)


def _cell(grid: Any, point: np.ndarray) -> tuple[int, int]:
    rows, cols = grid.shape
    u = (point - grid.origin) / grid.resolution
    return (min(max(int(np.floor(u[1])), 0), rows - 1),
            min(max(int(np.floor(u[0])), 0), cols - 1))


def _grid_queries(env: Any, spec: Any, targets: Sequence[np.ndarray], resolution: float,
                  repeats: int) -> list[dict[str, Any]]:
    """Time both searches on one environment's grid at one resolution."""
    from pathfinding.core.diagonal_movement import DiagonalMovement
    from pathfinding.core.grid import Grid
    from pathfinding.core.heuristic import octile
    from pathfinding.finder.a_star import AStarFinder

    planner = env.planner("astar", resolution=resolution)
    grid = planner.grid
    pf_grid = Grid(matrix=(~grid.blocked).astype(int).tolist())  # [row][col], 1 = walkable
    finder = AStarFinder(heuristic=octile, diagonal_movement=DiagonalMovement.only_when_no_obstacle)
    start_rc = _cell(grid, env.to_local(np.asarray(spec.start, float)))
    rows = []
    for target in targets:
        goal_rc = _cell(grid, env.to_local(target))
        if grid.blocked[start_rc] or grid.blocked[goal_rc]:
            continue
        s = grid.centres(np.array([start_rc[0]]), np.array([start_rc[1]]))[0]
        g = grid.centres(np.array([goal_rc[0]]), np.array([goal_rc[1]]))[0]
        ours, theirs, out, path = [], [], None, []
        for _ in range(repeats):
            t0 = time.perf_counter()
            out = planner.query(s, g, Deadline(None))
            ours.append(time.perf_counter() - t0)
            pf_grid.cleanup()
            a, b = pf_grid.node(start_rc[1], start_rc[0]), pf_grid.node(goal_rc[1], goal_rc[0])
            t0 = time.perf_counter()
            path, _runs = finder.find_path(a, b, pf_grid)
            theirs.append(time.perf_counter() - t0)
        if out is None or out.path is None or not path:
            continue
        legs = zip(path, path[1:], strict=False)
        world = env.to_world(g)
        rows.append({"environment": spec.name, "resolution": resolution,
                     "target": [float(world[0]), float(world[1])],
                     "igpath_ms": 1e3 * statistics.median(ours),
                     "pathfinding_ms": 1e3 * statistics.median(theirs),
                     "igpath_length": float(np.hypot(*np.diff(out.path, axis=0).T).sum()),
                     "pathfinding_length": resolution * sum(math.hypot(p.x - q.x, p.y - q.y)
                                                            for p, q in legs)})
    return rows


def run_fairness(out: str | Path, *, quick: bool = False, seed: int = 11,
                 repeats: int | None = None, bars: Sequence[str] | None = None,
                 stream: TextIO | None = None) -> int:
    """Run the comparison; write ``fairness.json`` and ``summary-fairness.md`` into ``out``.

    Parameters
    ----------
    out : path-like
        Output folder (created).
    quick : bool
        One environment, resolution 1, two targets, no repeats (seconds).
    seed : int
        Seed of the environments.
    repeats : int, optional
        Timings per query, median kept (default 9; 1 quick).
    bars : sequence of str, optional
        ``KEY=VALUE`` changes to the bars (:data:`BARS`).
    stream : file, optional
        Where the progress bar goes (default stderr).

    Returns
    -------
    int
        0 when every bar is met, 1 otherwise (also when pathfinding is not installed).
    """
    limits = bar_limits(BARS, bars)
    coverages, resolutions, n_targets, d_repeats = QUICK_SIZE if quick else FULL_SIZE
    folder, repeats = prepare_run(out, repeats, d_repeats)
    try:
        version = metadata.version("pathfinding")
    except metadata.PackageNotFoundError:
        version = None
    specs = environment_specs(coverages=coverages)
    if quick:
        specs = specs[:1]
    rows: list[dict[str, Any]] = []
    if version is not None:
        progress = Progress(len(specs) * len(resolutions), stream)
        for spec in specs:
            env, _scenario, targets = make_environment(spec, seed, n_targets=n_targets)
            for resolution in resolutions:
                rows += _grid_queries(env, spec, targets, resolution, repeats)
                progress.step(f"{spec.name} resolution {resolution:g}")
    ratios = [r["igpath_ms"] / r["pathfinding_ms"] for r in rows]
    diffs = [abs(r["igpath_length"] - r["pathfinding_length"]) / r["pathfinding_length"]
             for r in rows if r["pathfinding_length"] > 0]
    header = provenance(benchmark="igpath bench fairness", seed=seed, repeats=repeats,
                        quick=quick, pathfinding=version or "not installed",
                        coverages=",".join(f"{c:g}" for c in coverages),
                        resolutions=",".join(f"{r:g}" for r in resolutions))
    judged = [Bar("time_ratio_median", "median search time ratio igpath / pathfinding",
                  statistics.median(ratios) if ratios else math.nan,
                  limits["time_ratio_median"]),
              Bar("length_rel_diff", "largest relative length difference",
                  max(diffs) if diffs else math.nan, limits["length_rel_diff"])]
    return write_report(folder, "fairness", header, rows, judged,
                        "Grid A*: igpath against pathfinding on the same grids",
                        _summary(rows, ratios, version))


def _summary(rows: Sequence[dict], ratios: Sequence[float], version: str | None) -> str:
    if version is None:
        return "pathfinding is not installed (`pip install 'igpath[bench]'`): nothing measured."
    total = (sum(r["igpath_ms"] for r in rows) / sum(r["pathfinding_ms"] for r in rows)
             if rows else math.nan)
    out = [f"pathfinding {version}; {len(rows)} queries; time ratio igpath / pathfinding: "
           f"median {statistics.median(ratios) if ratios else math.nan:.3f}, max "
           f"{max(ratios, default=math.nan):.3f}, total-time ratio {total:.3f} "
           "(below 1: igpath is faster).", "",
           "| environment | resolution | target | igpath ms | pathfinding ms | ratio | "
           "length igpath | length pathfinding |", "|---|---|---|---|---|---|---|---|"]
    for r, q in zip(rows, ratios, strict=True):
        out.append(f"| {r['environment']} | {r['resolution']:g} | ({r['target'][0]:.1f}, "
                   f"{r['target'][1]:.1f}) | {r['igpath_ms']:.3f} | {r['pathfinding_ms']:.3f} | "
                   f"{q:.2f} | {r['igpath_length']:.4f} | {r['pathfinding_length']:.4f} |")
    return "\n".join(out)
