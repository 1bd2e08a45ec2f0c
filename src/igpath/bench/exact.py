"""``igpath bench exact``: the exact planner (``visgraph``) — speed, memory, and other planners.

Seeded random convex maps of 10–500 obstacles at the density of the paper's 40×40 maps, plus
the 40×40/~25 and 100×100/~15 anchor maps; start (1, 1) and a grid sweep of targets outside
every grown obstacle; clearance 0.5 inflate. Per map: the planner's preparation (the reduced
visibility graph, on a fresh ``Environment`` each repeat; median and min), the query time of
the planner alone (``stats["seconds"]``; median and p95), the whole ``env.plan`` call
(endpoint checks and the path checker added), and the peak traced memory of preparing and
querying. Where installed (``pip install 'igpath[bench]'``), extremitypathfinder and
pyvisgraph plan among the same polygons in the same run (the grown covers, in the
environment's local frame): their time ratios to ours, and their lengths wherever their path
passes the independent check (:mod:`igpath.bench.oracle`).

Bars: every query of the sweep SUCCESS; median query ≤ 1 ms on the 40×40 anchor map; and,
for each other planner that ran, no valid path of theirs shorter than our optimum and lengths
equal to 1e-9 relative.
"""

from __future__ import annotations

import gc
import math
import statistics
import time
import tracemalloc
from collections.abc import Sequence
from importlib import metadata
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from ..environment import Environment
from ..errors import InvalidInputError
from ..generate import PAPER_START, random_obstacles
from .oracle import Reference, check_path
from .records import Progress, prepare_run, provenance
from .report import Bar, bar_limits, write_report

__all__ = ["run_exact", "maps", "target_sweep", "agreement", "BARS"]

SEED = 2024
CLEARANCE = 0.5
SIZES = (10, 50, 100, 200, 500)
QUICK_SIZES = (10,)
ANCHOR = "40x40/25"
BARS = {"success_pct": 100.0, "anchor_query_ms": 1.0, "agreement_rel": 1e-9,
        "shorter_than_ours": 0.0}
#: Largest maps the other planners get (pyvisgraph is pure Python, and slow).
OTHERS_MAX = {"extremitypathfinder": 100, "pyvisgraph": 50}
#: ... and in a quick run.
QUICK_OTHERS_MAX = 10


def density_side(count: int) -> float:
    """Side of the square that holds ``count`` obstacles at the density of 25 in 40×40."""
    return 40.0 * math.sqrt(count / 25.0)


def maps(quick: bool) -> list[tuple[str, float, int]]:
    """(label, side, obstacle count) of every map of the run."""
    anchors = [(ANCHOR, 40.0, 25)] + ([] if quick else [("100x100/15", 100.0, 15)])
    return anchors + [(f"n={n}", density_side(n), n) for n in (QUICK_SIZES if quick else SIZES)]


def target_sweep(env: Environment, side: float, per_side: int) -> list[np.ndarray]:
    """Return a grid of targets over the map: those outside every (grown) obstacle."""
    ticks = np.linspace(0.12 * side, 0.97 * side, per_side)
    goals = []
    for x in ticks:
        for y in ticks:
            try:
                goals.append(env.check_endpoint(np.array([x, y]), "goal"))
            except InvalidInputError:
                continue
    return goals


def _ours(obstacles: list[np.ndarray], goals: list[np.ndarray], repeats: int
          ) -> tuple[Environment, dict[str, Any]]:
    """Prepare on a fresh environment ``repeats`` times, then answer every goal."""
    prepare = []
    env = None
    for _ in range(repeats):
        env = Environment(obstacles, clearance=CLEARANCE)
        gc.collect()
        t0 = time.perf_counter()
        env.planner("visgraph")
        prepare.append(time.perf_counter() - t0)
    assert env is not None
    planner = env.planner("visgraph")
    query, plan, lengths, statuses = [], [], [], []
    for goal in goals:
        t0 = time.perf_counter()
        res = env.plan(PAPER_START, goal, "visgraph")
        plan.append(time.perf_counter() - t0)
        query.append(float(res.stats.get("seconds", math.nan)))
        lengths.append(res.length if res.success else math.inf)
        statuses.append(res.status.value)
    return env, {
        "prepare_ms": 1e3 * statistics.median(prepare), "prepare_min_ms": 1e3 * min(prepare),
        "query_ms": 1e3 * statistics.median(query),
        "query_p95_ms": 1e3 * float(np.percentile(query, 95)),
        "plan_ms": 1e3 * statistics.median(plan),
        "nodes": len(getattr(planner, "nodes", ())), "edges": getattr(planner, "edge_count", None),
        "success": statuses.count("success"), "lengths": lengths}


def _peak_memory_mb(obstacles: list[np.ndarray], goals: list[np.ndarray]) -> float:
    """Peak traced memory of preparing the planner and answering the queries, in MB."""
    env = Environment(obstacles, clearance=CLEARANCE)
    gc.collect()
    tracemalloc.start()
    try:
        env.planner("visgraph")
        for goal in goals:
            env.plan(PAPER_START, goal, "visgraph")
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    return peak / 2**20


def _installed(name: str) -> str | None:
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return None


def _local_problem(env: Environment, goals: list[np.ndarray]
                   ) -> tuple[list[np.ndarray], np.ndarray, list[np.ndarray]]:
    """Covers, start and goals in the local frame: exactly the polygons ours plans among.

    World coordinates would round differently on the way back and make exact tangent paths
    graze the obstacles.
    """
    covers = env.planning_obstacles().vertices
    assert covers is not None
    start = env.to_local(np.asarray(PAPER_START, float))
    return list(covers), start, [env.to_local(g) for g in goals]


def _valid_length(reference: Reference, path: Any, start: np.ndarray, end: np.ndarray
                  ) -> float | None:
    """Return the length of another planner's path if the independent check accepts it."""
    if path is None or len(path) < 2:
        return None
    local = np.asarray(path, dtype=float)
    local[0], local[-1] = start, end
    if check_path(local, start, end, reference, 0.0) is not None:
        return None
    return float(np.hypot(*np.diff(local, axis=0).T).sum())


def _extremitypathfinder(covers: list[np.ndarray], start: np.ndarray,
                         goals: list[np.ndarray]) -> tuple[float, list[float], list]:
    from extremitypathfinder import PolygonEnvironment

    ends = np.vstack([start, *goals, *covers])
    lo, hi = ends.min(axis=0) - 5.0, ends.max(axis=0) + 5.0
    boundary = [(lo[0], lo[1]), (hi[0], lo[1]), (hi[0], hi[1]), (lo[0], hi[1])]
    t0 = time.perf_counter()
    epf = PolygonEnvironment()
    epf.store(boundary, [c[::-1] for c in covers], validate=False)  # holes: clockwise
    prepare = time.perf_counter() - t0
    query, paths = [], []
    for goal in goals:
        t0 = time.perf_counter()
        path, _ = epf.find_shortest_path(tuple(start), tuple(goal), verify=False)
        query.append(time.perf_counter() - t0)
        paths.append(path)
    return prepare, query, paths


def _pyvisgraph(covers: list[np.ndarray], start: np.ndarray, goals: list[np.ndarray]
                ) -> tuple[float, list[float], list]:
    import pyvisgraph as vg

    polys = [[vg.Point(float(x), float(y)) for x, y in c] for c in covers]
    t0 = time.perf_counter()
    graph = vg.VisGraph()
    graph.build(polys, workers=1, status=False)
    prepare = time.perf_counter() - t0
    query, paths = [], []
    for goal in goals:
        t0 = time.perf_counter()
        path = graph.shortest_path(vg.Point(float(start[0]), float(start[1])),
                                   vg.Point(float(goal[0]), float(goal[1])))
        query.append(time.perf_counter() - t0)
        paths.append([(p.x, p.y) for p in path])
    return prepare, query, paths


def agreement(ours: Sequence[float], theirs: Sequence[float | None]) -> dict[str, Any]:
    """Length agreement with another planner, over the queries where its path is valid.

    Examples
    --------
    >>> agreement([2.0, 3.0], [2.0, None])["valid"]
    1
    """
    rel, shorter = [], 0
    for a, b in zip(ours, theirs, strict=True):
        if b is None or not math.isfinite(a):
            continue
        rel.append(abs(b - a) / a if a > 0 else abs(b - a))
        shorter += b < a * (1 - 1e-9)  # a valid path shorter than "the optimum": our bug
    return {"valid": len(rel), "invalid": sum(b is None for b in theirs),
            "max_rel_diff": max(rel) if rel else math.nan, "shorter_than_ours": shorter}


def _others(env: Environment, goals: list[np.ndarray], count: int, ours: dict[str, Any],
            largest: int | None = None) -> dict[str, Any]:
    """Run every installed other planner that takes maps of this size."""
    runners = {"extremitypathfinder": _extremitypathfinder, "pyvisgraph": _pyvisgraph}
    covers, start, local_goals = _local_problem(env, goals)
    reference = Reference(covers, "hull")
    out = {}
    for name, run in runners.items():
        if not _installed(name) or count > min(OTHERS_MAX[name], largest or count):
            continue
        prepare, query, paths = run(covers, start, local_goals)
        lengths = [_valid_length(reference, p, start, g)
                   for p, g in zip(paths, local_goals, strict=True)]
        out[name] = {"prepare_ms": 1e3 * prepare, "query_ms": 1e3 * statistics.median(query),
                     "lengths": lengths, "agreement": agreement(ours["lengths"], lengths)}
    return out


def run_exact(out: str | Path, *, quick: bool = False, repeats: int | None = None,
              per_side: int | None = None, others: bool = True,
              bars: Sequence[str] | None = None, stream: TextIO | None = None) -> int:
    """Run the benchmark; write ``exact.json`` and ``summary-exact.md`` into ``out``.

    Parameters
    ----------
    out : path-like
        Output folder (created).
    quick : bool
        The 40×40 anchor map and 10 obstacles only, no repeats, a 3×3 sweep, the other
        planners on the small map only (seconds).
    repeats : int, optional
        Preparations per map (median kept; default 5, half of that at 500 obstacles).
    per_side : int, optional
        Targets per side of the sweep (default 6; 3 quick).
    others : bool
        Run the other planners where installed.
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
    folder, repeats = prepare_run(out, repeats, 1 if quick else 5)
    _, per_side = prepare_run(folder, per_side, 3 if quick else 6)
    cases = maps(quick)
    progress = Progress(len(cases), stream)
    rows = []
    for label, side, count in cases:
        obstacles = random_obstacles(side, count, SEED)
        goals = target_sweep(Environment(obstacles, clearance=CLEARANCE), side, per_side)
        env, ours = _ours(obstacles, goals, repeats if count < 500 else max(1, repeats // 2))
        row = {"map": label, "side": side, "obstacles": len(obstacles), "goals": len(goals),
               "visgraph": ours, "peak_mb": _peak_memory_mb(obstacles, goals),
               "others": (_others(env, goals, count, ours, QUICK_OTHERS_MAX if quick else None)
                          if others else {})}
        rows.append(row)
        progress.step(label)
    versions = {n: _installed(n) or "not installed" for n in OTHERS_MAX}
    header = provenance(benchmark="igpath bench exact", seed=SEED, repeats=repeats,
                        per_side=per_side, quick=quick, clearance=f"{CLEARANCE:g} (inflate)",
                        **versions)
    judged = _bars(rows, limits)
    return write_report(folder, "exact", header, rows, judged,
                        "The exact planner (visgraph): speed, memory, other exact planners",
                        _summary(rows, versions))


def _bars(rows: Sequence[dict], limits: dict[str, float]) -> list[Bar]:
    goals = sum(r["goals"] for r in rows)
    solved = sum(r["visgraph"]["success"] for r in rows)
    anchor = next((r for r in rows if r["map"] == ANCHOR), None)
    judged = [Bar("success_pct", "visgraph SUCCESS over every target of every map",
                  100.0 * solved / goals if goals else math.nan, limits["success_pct"],
                  at_most=False, unit="%"),
              Bar("anchor_query_ms", f"visgraph median query time on {ANCHOR}",
                  anchor["visgraph"]["query_ms"] if anchor else math.nan,
                  limits["anchor_query_ms"], unit="ms")]
    for name in OTHERS_MAX:
        ran = [r["others"][name]["agreement"] for r in rows if name in r["others"]]
        if not ran:
            continue
        worst = max((a["max_rel_diff"] for a in ran if a["valid"]), default=math.nan)
        judged += [Bar("agreement_rel", f"largest relative length difference to {name}",
                       worst, limits["agreement_rel"]),
                   Bar("shorter_than_ours", f"valid {name} paths shorter than our optimum",
                       float(sum(a["shorter_than_ours"] for a in ran)),
                       limits["shorter_than_ours"])]
    return judged


def _summary(rows: Sequence[dict], versions: dict[str, str]) -> str:
    out = ["| map | obstacles | nodes | edges | goals | prepare ms | (min) | query ms | "
           "query p95 ms | plan ms | peak MB |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        v = r["visgraph"]
        out.append(f"| {r['map']} | {r['obstacles']} | {v['nodes']} | {v['edges']} | "
                   f"{r['goals']} | {v['prepare_ms']:.1f} | {v['prepare_min_ms']:.1f} | "
                   f"{v['query_ms']:.2f} | {v['query_p95_ms']:.2f} | {v['plan_ms']:.2f} | "
                   f"{r['peak_mb']:.1f} |")
    out += ["", "\"prepare\" builds the planner on top of an `Environment` (covers, inflation, "
            "STRtree) that every method shares; \"query\" is the planner alone; \"plan\" is "
            "`env.plan`, with the endpoint checks and the path checker."]
    for name, version in versions.items():
        ran = [r for r in rows if name in r["others"]]
        if not ran:
            out += ["", f"{name}: {version} — not run (`pip install 'igpath[bench]'`)."
                    if version == "not installed" else f"{name} {version}: not run."]
            continue
        out += ["", f"**{name} {version}** on the same polygons (theirs / ours):", "",
                "| map | prepare ms | × | query ms | × | valid | invalid | max rel diff | "
                "shorter |", "|---|---|---|---|---|---|---|---|---|"]
        for r in ran:
            t, v = r["others"][name], r["visgraph"]
            a = t["agreement"]
            out.append(f"| {r['map']} | {t['prepare_ms']:.1f} | "
                       f"{t['prepare_ms'] / v['prepare_ms']:.1f} | {t['query_ms']:.2f} | "
                       f"{t['query_ms'] / v['query_ms']:.1f} | {a['valid']} | {a['invalid']} | "
                       f"{a['max_rel_diff']:.2e} | {a['shorter_than_ours']} |")
    return "\n".join(out)
