"""Is igpath's grid A* a fair baseline? Compare it with the `pathfinding` package's A*.

Both search the same occupancy grid (igpath's rasterisation of the grown obstacles), from
the centre of the start cell to the centre of the goal cell, 8-connected without corner
cutting (pathfinding's ``DiagonalMovement.only_when_no_obstacle``), octile heuristic. Only
the search is timed: igpath's ``AStarPlanner.query`` (which allocates its per-query state)
against pathfinding's ``find_path`` (its per-query ``grid.cleanup()`` is *not* timed, in its
favour). The goal: igpath within 2x of pathfinding (lower ratio is better for igpath).

    pip install -e '.[bench]'      # brings in pathfinding
    python benchmarks/astar_fairness.py [--repeats 9] [--seed 11]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time

import numpy as np

import igpath
from igpath.bench.paper import environment_specs, make_environment
from igpath.planning.base import Deadline


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=9)
    parser.add_argument("--seed", type=int, default=11)
    args = parser.parse_args(argv)
    try:
        from pathfinding.core.diagonal_movement import DiagonalMovement
        from pathfinding.core.grid import Grid
        from pathfinding.core.heuristic import octile
        from pathfinding.finder.a_star import AStarFinder
    except ImportError:
        print("pathfinding is not installed: pip install -e '.[bench]'", file=sys.stderr)
        return 1
    from importlib.metadata import version

    print(f"# igpath {igpath.__version__}, pathfinding {version('pathfinding')},"
          f" Python {platform.python_version()}, host {platform.node()}, seed {args.seed}, "
          f"repeats {args.repeats} (median)")
    print(f"{'environment':<14} {'resolution':>10} {'target':>14} {'igpath ms':>10} "
          f"{'pathfinding ms':>15} {'ratio':>6} {'len igpath':>11} {'len pf':>9}")
    ratios, ours_total, pf_total = [], [], []
    for spec in environment_specs(coverages=(0.2, 0.3)):
        env, _scenario, targets = make_environment(spec, args.seed, n_targets=4)
        for resolution in (1.0, 0.5):
            planner = env.planner("astar", resolution=resolution)
            grid = planner.grid
            rows, cols = grid.shape
            matrix = (~grid.blocked).astype(int).tolist()  # matrix[row][col], 1 = walkable
            pf_grid = Grid(matrix=matrix)
            finder = AStarFinder(heuristic=octile,
                                 diagonal_movement=DiagonalMovement.only_when_no_obstacle)
            start_rc = _cell(grid, env.to_local(np.asarray(spec.start, float)))
            for target in targets:
                goal_rc = _cell(grid, env.to_local(target))
                if grid.blocked[start_rc] or grid.blocked[goal_rc]:
                    continue
                s = grid.centres(np.array([start_rc[0]]), np.array([start_rc[1]]))[0]
                g = grid.centres(np.array([goal_rc[0]]), np.array([goal_rc[1]]))[0]
                ours, theirs = [], []
                out = None
                for _ in range(args.repeats):
                    t0 = time.perf_counter()
                    out = planner.query(s, g, Deadline(None))
                    ours.append(time.perf_counter() - t0)
                    pf_grid.cleanup()
                    a = pf_grid.node(start_rc[1], start_rc[0])
                    b = pf_grid.node(goal_rc[1], goal_rc[0])
                    t0 = time.perf_counter()
                    path, _runs = finder.find_path(a, b, pf_grid)
                    theirs.append(time.perf_counter() - t0)
                if out is None or out.path is None or not path:
                    continue
                ours_len = float(np.hypot(*np.diff(out.path, axis=0).T).sum())
                legs = zip(path, path[1:], strict=False)
                pf_len = resolution * sum(float(np.hypot(p.x - q.x, p.y - q.y)) for p, q in legs)
                t_ours, t_pf = statistics.median(ours), statistics.median(theirs)
                ratios.append(t_ours / t_pf)
                ours_total.append(t_ours)
                pf_total.append(t_pf)
                world = env.to_world(g)
                print(f"{spec.name:<14} {resolution:>10g} {f'({world[0]:.1f},{world[1]:.1f})':>14} "
                      f"{t_ours * 1e3:>10.3f} {t_pf * 1e3:>15.3f} {t_ours / t_pf:>6.2f} "
                      f"{ours_len:>11.4f} {pf_len:>9.4f}")
    if ratios:
        total = sum(ours_total) / sum(pf_total)
        print(f"# time ratio igpath/pathfinding: median {statistics.median(ratios):.3f}, "
              f"max {max(ratios):.3f}, total-time ratio {total:.3f} over {len(ratios)} queries "
              f"(goal: <= 2); load average {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    return 0


def _cell(grid, point):
    rows, cols = grid.shape
    u = (point - grid.origin) / grid.resolution
    return (min(max(int(np.floor(u[1])), 0), rows - 1), min(max(int(np.floor(u[0])), 0), cols - 1))


if __name__ == "__main__":
    sys.exit(main())
