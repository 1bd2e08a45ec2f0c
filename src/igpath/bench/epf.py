"""extremitypathfinder beside polyanya on the same grown polygons (``igpath bench navmesh``).

Its prepare builds a visibility graph of every polygon vertex (minutes at 100 grown
L-shapes), so the benchmark runs it at the smallest sizes only; each of its paths is checked
like ours before its length is compared.
"""

from __future__ import annotations

import math
import statistics
import time
from typing import Any

import numpy as np

__all__ = ["measure_epf"]


def measure_epf(env: Any, model: Any, pairs: list, ours: list[float], clearance: float
                ) -> dict[str, Any]:
    """Run extremitypathfinder on the environment's planning polygons, beside polyanya.

    Parameters
    ----------
    env : Environment
        The environment (its polyanya planner gives the box the polygons lie in).
    model : ObstacleModel
        The obstacle model whose polygons are extremitypathfinder's holes.
    pairs : list of tuple of numpy.ndarray
        ``(start, goal)`` queries (world frame).
    ours : list of float
        Polyanya's length for each query (``inf`` when it found none).
    clearance : float
        The clearance the paths are checked with.

    Returns
    -------
    dict
        ``epf_prepare_s``, ``epf_query_ms`` (median), ``epf_valid`` (paths that pass the
        path check, out of the queries) and ``epf_max_rel_diff`` (the largest relative
        length difference from ``ours`` over the valid ones).

    Raises
    ------
    ImportError
        Without extremitypathfinder (the ``[bench]`` extra).
    """
    import shapely
    from extremitypathfinder import PolygonEnvironment

    from ..planning.validation import check_path

    planning = env.planning_obstacles(model)
    planner = env.planner("polyanya", model=model)
    xmin, ymin, xmax, ymax = planner.mesh.box
    boundary = [(xmin, ymin), (xmax, ymin), (xmax, ymax), (xmin, ymax)]
    oriented = shapely.orient_polygons(planning.geoms, exterior_cw=True)
    holes = [np.asarray(p.exterior.coords)[:-1] for p in oriented]  # clockwise holes
    t0 = time.perf_counter()
    epf = PolygonEnvironment()
    epf.store(boundary, holes, validate=False)
    prepare = time.perf_counter() - t0
    times, diffs, valid = [], [], 0
    for (s, g), best in zip(pairs, ours, strict=True):
        s_local, g_local = env.to_local(s), env.to_local(g)
        t0 = time.perf_counter()
        path, _ = epf.find_shortest_path(tuple(s_local), tuple(g_local), verify=False)
        times.append(time.perf_counter() - t0)
        if not path:
            continue
        local = np.asarray(path, dtype=np.float64)
        verdict = check_path(local, s_local, g_local, planning, env.reference_obstacles(model),
                             clearance, env.origin)
        if verdict.ok and math.isfinite(best):
            legs = np.diff(local, axis=0)
            valid += 1
            diffs.append(abs(float(np.hypot(legs[:, 0], legs[:, 1]).sum()) - best) / best)
    return {"epf_prepare_s": prepare, "epf_query_ms": 1e3 * statistics.median(times),
            "epf_valid": f"{valid}/{len(pairs)}",
            "epf_max_rel_diff": max(diffs) if diffs else math.nan}
