"""``igpath bench navmesh``: Polyanya's prepare, query and memory from 100 to 100,000 buildings.

Maps: :func:`igpath.generate.building_obstacles` L-shaped footprints on city blocks,
clearance 0.5 (inflate), the ``polygon`` model (the footprints themselves, grown). Each size
runs in a fresh child process (``spawn``), so its peak resident memory is its own:

* ``env_s``: the :class:`~igpath.Environment` constructor (shared by every method: convex
  covers, inflation, index — not used by the polygon model);
* ``model_s``: the polygon model (union per cluster, grown by the clearance);
* ``mesh_s``: the planner's constructor (the CDT navigation mesh, point location and the
  landmark floods);
* ``landmarks``, ``flood_s``, ``flood_expanded``: the ALT landmarks the default picks (see
  :func:`igpath.planning.polyanya.auto_landmarks`), their floods' time (part of ``mesh_s``)
  and expansions;
* ``prepare_s`` = ``model_s + mesh_s``: what polyanya adds to an environment (the bars);
* ``first_s``: numba's cached kernels loaded (or compiled) and the mesh's worker thread
  started, by a query with a landmark on a 100-building map (large enough to be
  triangulated in two strips) before anything is timed (the floods in the constructor use
  the same kernel: without this, the loads would count as prepare at the first size);
* ``query_ms``: the median over cross-map queries (corner to opposite corner; whole
  ``env.plan`` calls, so every path is checked as always), each run once untimed first;
* ``pack_s``: the path checker's polygon rings packed for its kernels after that first
  run (a set's rings are packed once it has been asked about enough legs, inside whichever
  query gets there; packed here, the timed queries are the steady state);
* ``*_on_*``, ``*_off_*``: the same queries with 4 landmarks and without (one of them is
  the default's run, the other a second planner in the same child, built after ``peak_mb``
  is read); ``mesh_on_s`` and ``flood_on_s`` are the 4-landmark planner's constructor and
  floods, so both sides of the default's choice are measured at every size;
* ``random_*``: :data:`RANDOM_QUERIES` queries between random free points anywhere on the
  map (not only corner to corner: the landmarks' gain is not tuned to the corners);
* ``peak_mb``: the child's peak resident set size (with the default planner only).

In the same child, at the small sizes: ``visgraph`` on the same polygon model (its prepare,
queries and lengths) and extremitypathfinder (the ``[bench]`` extra) on the same grown
polygons. At :data:`RATIO_SIZE`, ``ratio_mesh_s`` and ``ratio_visgraph_s`` are the medians
of :data:`RATIO_REPEATS` fresh constructors of each, built in turns (the ratio's bar).
The run writes ``navmesh.csv`` (provenance header), ``summary-navmesh.md`` and
``navmesh.png``, and fails (exit 1) when a bar is missed.
"""

from __future__ import annotations

import math
import multiprocessing
import statistics
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .epf import measure_epf
from .records import prepare_run, provenance, read_csv, write_csv

__all__ = ["run_navmesh", "plot_navmesh", "check_bars", "NAVMESH_COLUMNS", "BARS",
           "FULL_SIZES", "QUICK_SIZES"]

CLEARANCE = 0.5
FULL_SIZES = (100, 200, 1000, 3000, 10_000, 30_000, 100_000)
QUICK_SIZES = (100, 200, 1000)
#: Sizes at which visgraph (polygon model) and extremitypathfinder run beside polyanya.
VISGRAPH_SIZES = (100, 200)
#: extremitypathfinder's prepare takes minutes already at 100 grown L-shapes (2,500 vertices).
EPF_MAX = 100
#: From this size on, fewer cross-map queries (each expands millions of nodes).
FEW_QUERIES_FROM, FEW_QUERIES = 30_000, 3
#: The map of the untimed first query (see ``first_s``).
WARM_SIZE = 100
#: Queries between random free points per size (beside the cross-map ones).
RANDOM_QUERIES = 5
#: size -> (prepare s, query median ms, peak MB) bars.
BARS = {10_000: (3.0, 20.0, 1024.0), 100_000: (20.0, 200.0, 4096.0)}
#: At this size polyanya's prepare must be this many times faster than visgraph's.
RATIO_SIZE, RATIO_BAR = 200, 100.0
#: ... judged on the medians of this many fresh constructors of each, taken in turns (a
#: single 4 ms polyanya prepare varies by +-20 % from run to run on these machines).
RATIO_REPEATS = 5

NAVMESH_COLUMNS = [
    "obstacles", "triangles", "env_s", "model_s", "mesh_s", "prepare_s", "first_s", "pack_s",
    "query_ms", "query_max_ms", "queries", "solved", "expanded_median", "peak_mb",
    "visgraph_prepare_s", "visgraph_query_ms", "visgraph_max_rel_diff",
    "epf_prepare_s", "epf_query_ms", "epf_valid", "epf_max_rel_diff", "jit",
    "landmarks", "flood_s", "flood_expanded", "random_query_ms", "random_expanded_median",
    "mesh_on_s", "flood_on_s", "query_on_ms", "expanded_on_median", "random_query_on_ms",
    "random_expanded_on_median", "query_off_ms", "expanded_off_median",
    "random_query_off_ms", "random_expanded_off_median", "landmark_max_rel_diff",
    "ratio_mesh_s", "ratio_visgraph_s",
]


def _queries(obstacles: list, width: float, height: float, count: int, seed: int
             ) -> list[tuple[np.ndarray, np.ndarray]]:
    """Cross-map queries: a free point near one corner to one near the opposite corner."""
    import shapely

    from ..obstacles import _polygon_array

    tree = shapely.STRtree(_polygon_array(obstacles))
    rng = np.random.default_rng([seed, 7])
    size = np.array([width, height])

    def free_points(corner: np.ndarray, n: int) -> np.ndarray:
        picked: list[np.ndarray] = []
        while len(picked) < n:
            pts = corner * size + (1 - 2 * corner) * rng.uniform(0, 0.08, (8 * n, 2)) * size
            near, _ = tree.query(shapely.points(pts), predicate="dwithin",
                                 distance=CLEARANCE * 1.05)
            picked.extend(np.delete(pts, np.unique(near), axis=0))
        return np.array(picked[:n])

    half = (count + 1) // 2
    pairs = []
    for a, b, n in (((0, 0), (1, 1), half), ((0, 1), (1, 0), count - half)):
        starts = free_points(np.array(a, float), n)
        goals = free_points(np.array(b, float), n)
        pairs.extend(zip(starts, goals, strict=True))
    return pairs


def _random_queries(obstacles: list, width: float, height: float, count: int, seed: int
                    ) -> list[tuple[np.ndarray, np.ndarray]]:
    """Return queries between free points drawn uniformly over the whole map."""
    import shapely

    from ..obstacles import _polygon_array

    tree = shapely.STRtree(_polygon_array(obstacles))
    rng = np.random.default_rng([seed, 11])
    picked: list[np.ndarray] = []
    while len(picked) < 2 * count:
        pts = rng.uniform(0, 1, (16 * count, 2)) * np.array([width, height])
        near, _ = tree.query(shapely.points(pts), predicate="dwithin", distance=CLEARANCE * 1.05)
        picked.extend(np.delete(pts, np.unique(near), axis=0))
    return [(picked[2 * i], picked[2 * i + 1]) for i in range(count)]


def _timed_queries(env: Any, model: Any, pairs: list, **options: Any
                   ) -> tuple[list[float], list[float], list[int]]:
    """Run ``env.plan`` over the pairs: times (s), lengths (inf if none), expansions."""
    times, lengths, expanded = [], [], []
    for s, g in pairs:
        t0 = time.perf_counter()
        res = env.plan(s, g, "polyanya", model=model, **options)
        times.append(time.perf_counter() - t0)
        lengths.append(res.length if res.success else math.inf)
        expanded.append(res.stats.get("expanded", 0))
    return times, lengths, expanded


def _other_landmarks(env: Any, model: Any, pairs: list, randoms: list, default: dict,
                     lengths: list, random_lengths: list) -> dict[str, Any]:
    """Run the same queries with the other landmark setting: on (4) if the default is off.

    Returns the ``*_on_*`` and ``*_off_*`` columns (one side is the default's own run) and
    the largest relative length difference between the two; nothing without numba (the
    floods would take minutes at the larger sizes).
    """
    from ..navmesh.search import JIT
    from ..planning.polyanya import AUTO_LANDMARKS

    if not (default["landmarks"] or JIT):  # floods in plain Python: ~1 ms a free triangle
        return {}
    k = 0 if default["landmarks"] else AUTO_LANDMARKS
    t0 = time.perf_counter()
    planner = env.planner("polyanya", model=model, landmarks=k)
    built = time.perf_counter() - t0
    _timed_queries(env, model, pairs, landmarks=k)  # warm, as the first planner was
    times, other_lengths, expanded = _timed_queries(env, model, pairs, landmarks=k)
    r_times, r_lengths, r_expanded = _timed_queries(env, model, randoms, landmarks=k)
    diffs = [0.0 if a == b else abs(a - b) / b
             for a, b in zip([*lengths, *random_lengths], [*other_lengths, *r_lengths],
                             strict=True)]
    other = {"query": 1e3 * statistics.median(times), "expanded": statistics.median(expanded),
             "random_query": 1e3 * statistics.median(r_times),
             "random_expanded": statistics.median(r_expanded)}
    own = {"query": default["query_ms"], "expanded": default["expanded_median"],
           "random_query": default["random_query_ms"],
           "random_expanded": default["random_expanded_median"]}
    on, off = (other, own) if k else (own, other)
    row: dict[str, Any] = {"landmark_max_rel_diff": max(diffs)}
    for side, values in (("on", on), ("off", off)):
        row.update({f"query_{side}_ms": values["query"],
                    f"expanded_{side}_median": values["expanded"],
                    f"random_query_{side}_ms": values["random_query"],
                    f"random_expanded_{side}_median": values["random_expanded"]})
    row["flood_on_s"] = (planner.landmark_stats.get("flood_s", 0.0) if k
                         else default["flood_s"])
    row["mesh_on_s"] = built if k else default["mesh_s"]
    return row


def _prepares_in_turns(obstacles: list, width: float, height: float, model: Any
                       ) -> tuple[float, float]:
    """Return the median constructor times of polyanya and visgraph, built in turns.

    Each build gets a fresh environment with its polygon model made first (untimed), as
    ``mesh_s`` and ``visgraph_prepare_s`` do; both planners' kernels are loaded by then.
    """
    from ..environment import Environment

    times: dict[str, list[float]] = {"polyanya": [], "visgraph": []}
    for _ in range(RATIO_REPEATS):
        for name, out in times.items():
            env = Environment(obstacles, clearance=CLEARANCE, bounds=(0, 0, width, height))
            env.planning_obstacles(model)
            t0 = time.perf_counter()
            env.planner(name, model=model)
            out.append(time.perf_counter() - t0)
    return statistics.median(times["polyanya"]), statistics.median(times["visgraph"])


def measure_size(count: int, seed: int, queries: int, compare: bool, *,
                 visgraph_sizes: Sequence[int] = VISGRAPH_SIZES, epf_max: int = EPF_MAX
                 ) -> dict[str, Any]:
    """Measure one size (run in a child process); return a CSV row."""
    import resource

    from ..environment import Environment
    from ..generate import building_obstacles
    from ..navmesh.search import JIT
    from ..options import ObstacleModel

    model = ObstacleModel.POLYGON
    obstacles, width, height = building_obstacles(count, seed, shape="lshape")
    pairs = _queries(obstacles, width, height, queries, seed)
    t0 = time.perf_counter()
    warm, w_width, w_height = building_obstacles(WARM_SIZE, seed + 1, shape="lshape")
    start, goal = _queries(warm, w_width, w_height, 1, seed)[0]
    Environment(warm, clearance=CLEARANCE).plan(start, goal, "polyanya", model=model,
                                                  landmarks=1)
    first = time.perf_counter() - t0
    t0 = time.perf_counter()
    env = Environment(obstacles, clearance=CLEARANCE, bounds=(0, 0, width, height))
    t1 = time.perf_counter()
    env.planning_obstacles(model)
    t2 = time.perf_counter()
    planner = env.planner("polyanya", model=model)
    t3 = time.perf_counter()
    # Warm: the pools at their full size and the front's path checker past its first calls
    # (it packs an obstacle set's rings after a few), so the timed runs with and without
    # landmarks below both start warm.
    _timed_queries(env, model, pairs)
    # The checker's rings are packed after a set's first queries (~4 cross-map ones at
    # 100,000 obstacles, see ObstacleSet.reused_ring_pack), inside whichever query gets
    # there: packed here instead, timed as pack_s, so the timed runs are the steady state.
    t4 = time.perf_counter()
    for obstacle_set in (env.planning_obstacles(model), env.reference_obstacles(model)):
        obstacle_set.ring_pack()
    pack = time.perf_counter() - t4
    times, lengths, expanded = _timed_queries(env, model, pairs)
    randoms = _random_queries(obstacles, width, height, RANDOM_QUERIES, seed)
    r_times, r_lengths, r_expanded = _timed_queries(env, model, randoms)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    marks = planner.landmark_stats
    row: dict[str, Any] = {
        "obstacles": count, "triangles": int(planner.mesh.free_count), "env_s": t1 - t0,
        "model_s": t2 - t1, "mesh_s": t3 - t2, "prepare_s": t3 - t1, "first_s": first,
        "pack_s": pack,
        "query_ms": 1e3 * statistics.median(times), "query_max_ms": 1e3 * max(times),
        "queries": len(pairs), "solved": sum(math.isfinite(x) for x in lengths),
        "expanded_median": statistics.median(expanded), "jit": JIT,
        "landmarks": marks["landmarks"], "flood_s": marks.get("flood_s", 0.0),
        "flood_expanded": marks.get("flood_expanded", 0),
        "random_query_ms": 1e3 * statistics.median(r_times),
        "random_expanded_median": statistics.median(r_expanded),
    }
    row.update(_other_landmarks(env, model, pairs, randoms, row, lengths, r_lengths))
    if compare and count in visgraph_sizes:
        t0 = time.perf_counter()
        env.planner("visgraph", model=model)
        row["visgraph_prepare_s"] = time.perf_counter() - t0
        vis_times, diffs = [], []
        for (s, g), ours in zip(pairs, lengths, strict=True):
            t0q = time.perf_counter()
            res = env.plan(s, g, "visgraph", model=model)
            vis_times.append(time.perf_counter() - t0q)
            if res.success and math.isfinite(ours):
                diffs.append(abs(res.length - ours) / res.length)
            elif res.success != math.isfinite(ours):
                diffs.append(math.inf)
        row["visgraph_query_ms"] = 1e3 * statistics.median(vis_times)
        row["visgraph_max_rel_diff"] = max(diffs) if diffs else math.nan
    if compare and count == RATIO_SIZE:
        row["ratio_mesh_s"], row["ratio_visgraph_s"] = _prepares_in_turns(
            obstacles, width, height, model)
    if compare and count <= epf_max:
        try:
            row.update(measure_epf(env, model, pairs, lengths, CLEARANCE))
        except ImportError:
            row["epf_valid"] = "not installed"
    row["peak_mb"] = peak
    return row


def _in_child(count: int, seed: int, queries: int, compare: bool) -> dict[str, Any]:
    ctx = multiprocessing.get_context("spawn")
    with ctx.Pool(1) as pool:
        return pool.apply(measure_size, (count, seed, queries, compare))


def check_bars(rows: Sequence[dict]) -> list[str]:
    """Return one line per bar, each starting with ``ok`` or ``MISSED``."""
    by_size = {int(float(r["obstacles"])): r for r in rows}
    lines = []
    for size, (prep, query, peak) in BARS.items():
        r = by_size.get(size)
        if r is None:
            continue
        for name, value, bar, unit in (("prepare", float(r["prepare_s"]), prep, "s"),
                                       ("query median", float(r["query_ms"]), query, "ms"),
                                       ("peak memory", float(r["peak_mb"]), peak, "MB")):
            verdict = "ok" if value <= bar else "MISSED"
            lines.append(f"{verdict}: {size} obstacles, {name} {value:.4g} {unit} "
                         f"(bar <= {bar:g} {unit})")
        if int(float(r["solved"])) != int(float(r["queries"])):
            lines.append(f"MISSED: {size} obstacles, solved {r['solved']}/{r['queries']}")
    r = by_size.get(RATIO_SIZE)
    if r is not None and str(r.get("ratio_visgraph_s", "")) not in ("", "nan"):
        ratio = float(r["ratio_visgraph_s"]) / float(r["ratio_mesh_s"])
        first = float(r["visgraph_prepare_s"]) / float(r["mesh_s"])
        verdict = "ok" if ratio >= RATIO_BAR else "MISSED"
        lines.append(f"{verdict}: {RATIO_SIZE} obstacles, visgraph prepare / polyanya prepare "
                     f"= {ratio:.4g}x (bar >= {RATIO_BAR:g}x; medians of {RATIO_REPEATS} "
                     f"each, built in turns, after the polygon model; the first of each: "
                     f"{first:.4g}x)")
    for r in rows:
        diff = str(r.get("landmark_max_rel_diff", ""))
        if diff not in ("", "nan") and not float(diff) <= 1e-9:
            lines.append(f"MISSED: {r['obstacles']} obstacles, landmarks changed a length by "
                         f"{float(diff):.3g} (relative)")
        diff = str(r.get("visgraph_max_rel_diff", ""))
        if diff not in ("", "nan") and float(diff) > 1e-9:
            lines.append(f"MISSED: {r['obstacles']} obstacles, length differs from visgraph "
                         f"by {float(diff):.3g} (relative)")
    return lines


def summary_table(rows: Sequence[dict]) -> str:
    """Return the rows as a markdown table."""
    def f(r: dict, key: str, scale: float = 1.0, fmt: str = ".3g") -> str:
        v = r.get(key, "")
        try:
            x = float(v) * scale
        except (TypeError, ValueError):
            return str(v) if v not in ("", None) else "–"
        return "–" if math.isnan(x) else format(x, fmt)

    out = ["| obstacles | free triangles | env s | polygon model s | mesh s | prepare s | "
           "kernel load s | checker pack s | query median ms | query max ms | solved | "
           "expanded (median) | "
           "peak MB | visgraph prepare s | visgraph query ms | epf prepare s | epf query ms | "
           "epf valid | landmarks | flood s | 4 landmarks: mesh s (floods s) | "
           "expanded with / without landmarks | query ms with / without | "
           "random: expanded with / without | random: query ms with / without |",
           "|" + "---|" * 25]
    for r in rows:
        out.append("| " + " | ".join([
            f(r, "obstacles", fmt=".0f"), f(r, "triangles", fmt=".0f"), f(r, "env_s"),
            f(r, "model_s"), f(r, "mesh_s"), f(r, "prepare_s"), f(r, "first_s"), f(r, "pack_s"),
            f(r, "query_ms"), f(r, "query_max_ms"),
            f"{f(r, 'solved', fmt='.0f')}/{f(r, 'queries', fmt='.0f')}",
            f(r, "expanded_median", fmt=".0f"), f(r, "peak_mb", fmt=".0f"),
            f(r, "visgraph_prepare_s"), f(r, "visgraph_query_ms"), f(r, "epf_prepare_s"),
            f(r, "epf_query_ms"), str(r.get("epf_valid", "") or "–"),
            f(r, "landmarks", fmt=".0f"), f(r, "flood_s"),
            f"{f(r, 'mesh_on_s')} ({f(r, 'flood_on_s')})",
            f"{f(r, 'expanded_on_median', fmt='.0f')} / "
            f"{f(r, 'expanded_off_median', fmt='.0f')}",
            f"{f(r, 'query_on_ms')} / {f(r, 'query_off_ms')}",
            f"{f(r, 'random_expanded_on_median', fmt='.0f')} / "
            f"{f(r, 'random_expanded_off_median', fmt='.0f')}",
            f"{f(r, 'random_query_on_ms')} / {f(r, 'random_query_off_ms')}"]) + " |")
    return "\n".join(out)


def run_navmesh(out: str | Path, *, quick: bool = False, sizes: Sequence[int] | None = None,
                queries: int | None = None, seed: int = 0, compare: bool = True
                ) -> tuple[Path, list[str]]:
    """Run the sweep; write ``navmesh.csv`` and ``summary-navmesh.md`` into ``out``.

    Parameters
    ----------
    out : path-like
        Output folder (created).
    quick : bool
        Sizes 100 to 1,000 only.
    sizes : sequence of int, optional
        Obstacle counts (default :data:`FULL_SIZES`, or :data:`QUICK_SIZES`).
    queries : int, optional
        Cross-map queries per size (default 5, 3 when quick; at most 3 from 30,000 obstacles).
    seed : int
        Map seed.
    compare : bool
        Also run visgraph and extremitypathfinder at the small sizes.

    Returns
    -------
    pathlib.Path, list of str
        The CSV written and the bar verdicts.
    """
    folder, queries = prepare_run(out, queries, 3 if quick else 5)
    sizes = tuple(sizes) if sizes else (QUICK_SIZES if quick else FULL_SIZES)
    rows = []
    for count in sizes:
        print(f"navmesh: {count} L-shaped obstacles ...", flush=True)
        n_queries = min(queries, FEW_QUERIES) if count >= FEW_QUERIES_FROM else queries
        rows.append(_in_child(int(count), seed, n_queries, compare))
    try:
        import numba

        jit_version = numba.__version__
    except ImportError:
        jit_version = "not installed"
    import pythoncdt

    header = provenance(benchmark="igpath bench navmesh", seed=seed, queries=queries,
                        clearance=f"{CLEARANCE:g} (inflate), polygon model",
                        shape="lshape (building_obstacles, block 10, street 2)",
                        numba=jit_version, pythoncdt=pythoncdt.__version__,
                        bars=f"{BARS}; {RATIO_SIZE}: >= {RATIO_BAR:g}x faster than visgraph")
    csv_path = folder / "navmesh.csv"
    write_csv(csv_path, header, rows, NAVMESH_COLUMNS)
    verdicts = check_bars(rows)
    text = (summary_table(rows) + "\n\n" + "\n".join(f"- {v}" for v in verdicts) + "\n")
    (folder / "summary-navmesh.md").write_text(text, encoding="utf-8")
    return csv_path, verdicts


def plot_navmesh(folder: str | Path) -> Path:
    """Draw ``navmesh.png`` (log-log: prepare, query median, peak memory) from the CSV."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    from .figures import save_small_png

    folder = Path(folder)
    header, rows = read_csv(folder / "navmesh.csv")

    def series(key: str, scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
        xs, ys = [], []
        for r in rows:
            try:
                y = float(r.get(key, "")) * scale
            except ValueError:
                continue
            if math.isfinite(y) and y > 0:
                xs.append(float(r["obstacles"]))
                ys.append(y)
        return np.array(xs), np.array(ys)

    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    panels = (("prepare (s)", [("polyanya", "prepare_s", 1.0), ("visgraph", "visgraph_prepare_s",
                                                                 1.0),
                               ("extremitypathfinder", "epf_prepare_s", 1.0)], 0),
              ("cross-map query median (ms)", [("polyanya", "query_ms", 1.0),
                                               ("visgraph", "visgraph_query_ms", 1.0),
                                               ("extremitypathfinder", "epf_query_ms", 1.0)], 1),
              ("peak memory (MB)", [("polyanya", "peak_mb", 1.0)], 2))
    for title, lines, bar_index in panels:
        ax = axes[bar_index]
        for label, key, scale in lines:
            x, y = series(key, scale)
            if len(x):
                ax.plot(x, y, "o-", label=label, markersize=4, linewidth=1.1)
        for size, bars in BARS.items():
            ax.plot([size], [bars[bar_index]], "r_", markersize=18, markeredgewidth=2)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("L-shaped obstacles (clearance 0.5, polygon model)")
        ax.set_title(title, fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"igpath bench navmesh (red: the bars); igpath {header.get('igpath', '?')}, "
                 f"numba {header.get('numba', '?')}, seed {header.get('seed', '?')}", fontsize=9)
    return save_small_png(fig, folder / "navmesh.png")
