"""``igpath bench soak``: many random scenarios × many queries per method, every answer checked.

Each scenario is seeded: paper-like random convex obstacles, some replaced by star-shaped
concave ones, sometimes packed closely (they merge), at a random clearance, placed near the
origin or at UTM-sized coordinates and at a random scale. Every registered method answers the
same queries (random free start/goal pairs) with a time limit. Every SUCCESS path is
re-checked by :mod:`igpath.bench.oracle` (plain Shapely on the raw obstacles), and a
brute-force visibility graph on the covers says which queries are solvable, so FAILED and
NO_PATH answers on solvable queries are counted per method. (Among disjoint convex covers a
path always exists in the plane, so "unsolvable" stays 0 in the hull model.)

Bars: no invalid path, no exception, and no FAILED answer of ``igp`` or ``visgraph`` on a
solvable query; and a full-size run (100,000 queries on 200 scenarios) at least 5x faster
than the run recorded when issue 14 was filed (:data:`BASELINE`: 345.7 s at revision
8e89e04, so at most 69.1 s). The time is the loop over the scenarios (set-up, queries,
checks and the oracle; not the imports, nor a warm-up of one uncounted query per method that
compiles or loads the kernels), the span the baseline measured. Runs of another
size are not judged on time unless ``--bar seconds=...`` is given. ``soak.json`` holds the
counts and the first invalid paths and exceptions.
"""

from __future__ import annotations

import math
import time
import traceback
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple, TextIO

import numpy as np
import shapely

from ..environment import Environment
from ..errors import InvalidInputError
from ..generate import random_obstacles
from ..planning.base import PlanStatus
from ..planning.registry import available_methods, planner_class
from .oracle import Reference, VisibilityOracle, check_paths, tolerance
from .records import Progress, prepare_run, provenance
from .report import Bar, bar_limits, write_report

__all__ = ["run_soak", "make_scenario", "BARS", "BASELINE", "FULL_SIZE", "QUICK_SIZE"]

#: The full soak's run time when issue 14 was filed: ``python benchmarks/soak.py`` at
#: revision 8e89e04 (100,000 queries, 200 scenarios, idle 2-core machine).
BASELINE = {"seconds": 345.7, "revision": "8e89e04", "queries": 100_000}
#: How much faster than :data:`BASELINE` a full run must be (issue 14).
SPEEDUP = 5.0
#: Bar keys and limits (counts, and the full run's seconds, at or below the limit).
BARS = {"invalid_paths": 0.0, "exceptions": 0.0, "igp_failed_on_solvable": 0.0,
        "visgraph_failed_on_solvable": 0.0,
        "seconds": round(BASELINE["seconds"] / SPEEDUP, 1)}
#: (queries in total, scenarios) of a full and of a quick run.
FULL_SIZE = (100_000, 200)
QUICK_SIZE = (1_000, 10)
#: Invalid paths and exceptions kept in the JSON record (all are counted).
KEEP = 50


def _star(centre: np.ndarray, radius: float, rng: np.random.Generator) -> np.ndarray:
    """Draw a star-shaped concave polygon around ``centre``."""
    points = int(rng.integers(3, 8))
    k = np.arange(2 * points)
    angles = (k + rng.uniform()) * math.pi / points
    radii = np.where(k % 2 == 0, radius, radius * rng.uniform(0.25, 0.6))
    return centre + np.column_stack([radii * np.cos(angles), radii * np.sin(angles)])


def make_scenario(index: int, seed: int) -> dict[str, Any]:
    """Scenario ``index`` of a run: obstacles, clearance and bounds, in world coordinates.

    Parameters
    ----------
    index : int
        The scenario's number in the run.
    seed : int
        The run's seed.

    Returns
    -------
    dict
        ``obstacles``, ``clearance``, ``bounds``, ``scale``, ``offset``, ``count``, ``area``.
    """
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
            obstacles.append(_star(centre, float(np.abs(ring - centre).max()), rng))
        else:
            obstacles.append(ring)
    scale = float(rng.choice([1e-3, 1.0, 1.0, 1e3]))
    offset = np.array([5.0e5, 4.0e6]) if rng.uniform() < 0.3 else np.zeros(2)
    world = [offset + scale * o for o in obstacles]
    lo, hi = offset + scale * -1.0, offset + scale * (area + 1.0)
    return {"index": index, "obstacles": world, "clearance": clearance * scale,
            "bounds": (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])),
            "scale": scale, "offset": offset.tolist(), "count": len(world), "area": area}


def _free_pairs(env: Environment, bounds: tuple, count: int, rng: np.random.Generator,
                obstacles: Sequence[np.ndarray] = ()) -> list[tuple[np.ndarray, np.ndarray]]:
    """``count`` random start/goal pairs outside every obstacle's clearance zone.

    ``env.check_endpoint`` decides each point. A point well inside one of ``obstacles``
    (the raw rings, world coordinates: inside its hull, so refused) is skipped without
    asking, which changes no answer (refusing a point costs more than accepting one).
    """
    lo, hi = np.array(bounds[:2]), np.array(bounds[2:])
    hulls = [shapely.convex_hull(shapely.Polygon(o)) for o in obstacles]
    # Well inside: farther in than any rounding of the world → local frame shift.
    cores = [h.buffer(-tolerance(list(obstacles), lo, hi)) for h in hulls]
    inside = shapely.union_all(cores) if cores else shapely.Polygon()
    shapely.prepare(inside)
    points: list[np.ndarray] = []
    tries = 0
    while len(points) < 2 * count and tries < 200 * count:
        # The same stream as one uniform(size=2) per try.
        batch = lo + rng.uniform(size=(min(4 * count, 200 * count - tries), 2)) * (hi - lo)
        refused = shapely.contains_xy(inside, batch[:, 0], batch[:, 1])
        for p, skip in zip(batch, refused.tolist(), strict=True):
            if len(points) >= 2 * count:
                break
            tries += 1
            if skip:
                continue
            try:
                points.append(env.check_endpoint(p, "point"))
            except InvalidInputError:
                continue
    return list(zip(points[::2], points[1::2], strict=False))


class _Where(NamedTuple):
    """Which query, said only when something is reported (most queries never are)."""

    index: int
    seed: int
    method: str
    start: np.ndarray
    goal: np.ndarray

    def text(self) -> str:
        return (f"scenario {self.index} (seed {self.seed}) {self.method} "
                f"{self.start.tolist()} -> {self.goal.tolist()}")


@dataclass
class _Tally:
    """What the soak counted, per method where it differs by method."""

    methods: Sequence[str]
    statuses: dict[str, dict[str, int]] = field(default_factory=dict)
    failed_solvable: dict[str, int] = field(default_factory=dict)
    no_path_solvable: dict[str, int] = field(default_factory=dict)
    seconds: dict[str, float] = field(default_factory=dict)
    invalid: list[str] = field(default_factory=list)
    crashes: list[str] = field(default_factory=list)
    refused: list[str] = field(default_factory=list)
    solvable: int = 0
    unsolvable: int = 0
    run: int = 0
    slowest: tuple[float, str] = (0.0, "")

    def __post_init__(self) -> None:
        for m in self.methods:
            self.statuses[m] = {}
            self.failed_solvable[m] = self.no_path_solvable[m] = 0
            self.seconds[m] = 0.0


def _query(env: Environment, sc: dict, method: str, options: dict, s: np.ndarray,
           g: np.ndarray, exists: bool | None, time_limit: float, tally: _Tally, where: _Where,
           to_check: list[tuple[np.ndarray, np.ndarray, np.ndarray, _Where, bool | None]]
           ) -> None:
    """Plan one query with one method and count what came back.

    A SUCCESS path goes to ``to_check``: the scenario checks all its paths in one batch.
    """
    tally.run += 1
    t0 = time.perf_counter()
    try:
        res = env.plan(s, g, method, time_limit=time_limit, **options)
    except Exception:  # noqa: BLE001 - counting every escape is the point
        tally.crashes.append(f"{where.text()}: {traceback.format_exc(limit=3)}")
        return
    dt = time.perf_counter() - t0
    tally.seconds[method] += dt
    if dt > tally.slowest[0]:
        tally.slowest = (dt, f"{where.text()}: {res.status.value}, {sc['count']} obstacles, "
                             f"scale {sc['scale']:g}")
    st = res.status.value
    tally.statuses[method][st] = tally.statuses[method].get(st, 0) + 1
    if res.status is PlanStatus.SUCCESS:
        to_check.append((res.path, s, g, where, exists))
    elif res.status is PlanStatus.FAILED and exists:
        tally.failed_solvable[method] += 1
    elif res.status is PlanStatus.NO_PATH and exists:
        tally.no_path_solvable[method] += 1


def _scenario(index: int, seed: int, per: int, methods: Sequence[str], time_limit: float,
              use_oracle: bool, tally: _Tally) -> None:
    """Run every query of scenario ``index`` with every method."""
    sc = make_scenario(index, seed)
    try:
        env = Environment(sc["obstacles"], clearance=sc["clearance"], bounds=sc["bounds"])
    except InvalidInputError as exc:
        tally.refused.append(f"scenario {index}: {exc}")
        return
    reference = Reference(sc["obstacles"], "hull")
    # A grid planner's cell follows the scenario's scale (about 4 cells per unit).
    options = {m: ({"resolution": 0.25 * sc["scale"]}
                   if "resolution" in planner_class(m).option_names() else {})
               for m in methods}
    rng = np.random.default_rng([seed, index, 1])
    pairs = _free_pairs(env, sc["bounds"], per, rng, sc["obstacles"])
    solvable: list[bool | None] = [None] * len(pairs)
    if use_oracle and pairs:
        # Every query's answer in one batch: the oracle decides all their legs together.
        oracle = VisibilityOracle(env.planning_obstacles().vertices)
        solvable = oracle.solvable_many(np.array([env.to_local(s) for s, _ in pairs]),
                                        np.array([env.to_local(g) for _, g in pairs])).tolist()
        tally.solvable += sum(solvable)
        tally.unsolvable += len(solvable) - sum(solvable)
    to_check: list[tuple[np.ndarray, np.ndarray, np.ndarray, _Where, bool | None]] = []
    for (s, g), exists in zip(pairs, solvable, strict=True):
        for method in methods:
            where = _Where(index, seed, method, s, g)
            _query(env, sc, method, options[method], s, g, exists, time_limit, tally, where,
                   to_check)
    # Every SUCCESS path re-checked on the raw obstacles, in query order.
    breaches = check_paths([c[0] for c in to_check], [c[1] for c in to_check],
                           [c[2] for c in to_check], reference, sc["clearance"])
    for (_, _, _, where, exists), breach in zip(to_check, breaches, strict=True):
        if breach is not None:
            tally.invalid.append(f"{where.text()}: {breach}")
        if exists is False:
            tally.invalid.append(f"{where.text()}: SUCCESS where the oracle finds no path")


def run_soak(out: str | Path, *, quick: bool = False, queries: int | None = None,
             scenarios: int | None = None, seed: int = 0, time_limit: float = 5.0,
             oracle: bool = True, bars: Sequence[str] | None = None,
             stream: TextIO | None = None) -> int:
    """Run the soak; write ``soak.json`` and ``summary-soak.md`` into ``out``.

    Parameters
    ----------
    out : path-like
        Output folder (created).
    quick : bool
        1,000 queries on 10 scenarios instead of 100,000 on 200 (unless given below).
    queries, scenarios : int, optional
        Queries in total (over all methods) and scenarios.
    seed : int
        Seed of the scenarios and queries.
    time_limit : float
        Seconds per query.
    oracle : bool
        Count FAILED/NO_PATH on solvable queries (brute-force visibility graph).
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
    default_q, default_s = QUICK_SIZE if quick else FULL_SIZE
    queries = default_q if queries is None else queries
    folder, scenarios = prepare_run(out, scenarios, default_s)
    if queries < 1:
        raise InvalidInputError(f"queries: must be >= 1, got {queries!r}")
    methods = list(available_methods())
    per = max(1, math.ceil(queries / (scenarios * len(methods))))
    tally = _Tally(methods)
    progress = Progress(scenarios, stream)
    # One query per method first, uncounted: the kernels compile (or load from numba's
    # cache) on first use, a one-off cost like the imports, which the baseline never had.
    t_warm = time.perf_counter()
    _scenario(0, seed, 1, methods, time_limit, oracle, _Tally(methods))
    warm_up = time.perf_counter() - t_warm
    t_start = time.perf_counter()
    for index in range(scenarios):
        _scenario(index, seed, per, methods, time_limit, oracle, tally)
        progress.step(f"scenario {index}")
    total = time.perf_counter() - t_start
    full = (queries, scenarios) == FULL_SIZE
    header = provenance(benchmark="igpath bench soak", seed=seed, quick=quick,
                        scenarios=scenarios, queries_per_scenario_and_method=per,
                        time_limit_s=time_limit, oracle=oracle, methods=",".join(methods))
    results = {"queries_run": tally.run, "seconds": total, "warm_up_seconds": warm_up,
               "baseline": BASELINE,
               "speedup_vs_baseline": BASELINE["seconds"] / total if full else None,
               "solvable": tally.solvable,
               "unsolvable": tally.unsolvable, "statuses": tally.statuses,
               "failed_on_solvable": tally.failed_solvable,
               "no_path_on_solvable": tally.no_path_solvable,
               "mean_ms": {m: 1e3 * tally.seconds[m] / max(sum(tally.statuses[m].values()), 1)
                           for m in methods},
               "invalid_count": len(tally.invalid), "invalid": tally.invalid[:KEEP],
               "exception_count": len(tally.crashes), "exceptions": tally.crashes[:KEEP],
               "refused_scenarios": tally.refused,
               "slowest": {"seconds": tally.slowest[0], "query": tally.slowest[1]}}
    judged = [Bar("invalid_paths", "SUCCESS paths the independent check rejects",
                  float(len(tally.invalid)), limits["invalid_paths"]),
              Bar("exceptions", "exceptions escaping env.plan", float(len(tally.crashes)),
                  limits["exceptions"])]
    for m in ("igp", "visgraph"):
        key = f"{m}_failed_on_solvable"
        value = float(tally.failed_solvable[m]) if m in methods and oracle else math.nan
        judged.append(Bar(key, f"{m} FAILED on solvable queries", value, limits[key]))
    if full or any(b.partition("=")[0].strip() == "seconds" for b in bars or ()):
        judged.append(Bar("seconds", f"run time ({'full run' if full else 'this run'}; "
                          f"{BASELINE['seconds']:g} s at {BASELINE['revision']} for "
                          f"{BASELINE['queries']:,} queries, {SPEEDUP:g}x faster)", total,
                          limits["seconds"], unit="s"))
    return write_report(folder, "soak", header, results, judged,
                        "Soak: every answer of every method checked", _summary(results, methods))


def _summary(r: dict[str, Any], methods: Sequence[str]) -> str:
    lines = [f"{r['queries_run']:,} queries in {r['seconds']:.1f} s; solvable (brute-force "
             f"visibility graph) {r['solvable']:,}, unsolvable {r['unsolvable']:,}; invalid "
             f"paths {r['invalid_count']}, exceptions {r['exception_count']}.", "",
             "| method | statuses | mean ms | FAILED on solvable | NO_PATH on solvable |",
             "|---|---|---|---|---|"]
    for m in methods:
        counts = ", ".join(f"{k} {v:,}" for k, v in sorted(r["statuses"][m].items()))
        rate = 100 * r["failed_on_solvable"][m] / max(r["solvable"], 1)
        lines.append(f"| {m} | {counts} | {r['mean_ms'][m]:.2f} | "
                     f"{r['failed_on_solvable'][m]:,} ({rate:.2f} %) | "
                     f"{r['no_path_on_solvable'][m]:,} |")
    lines += ["", f"Slowest query: {1e3 * r['slowest']['seconds']:.1f} ms, "
                  f"{r['slowest']['query']}."]
    base = r["baseline"]
    if r["speedup_vs_baseline"] is not None:
        lines += ["", f"Run time {r['seconds']:.1f} s against {base['seconds']:g} s at "
                      f"{base['revision']} (issue 14's baseline): "
                      f"{r['speedup_vs_baseline']:.2f}x faster. Both times span the loop over "
                      "the scenarios (set-up, every query, the oracle and every path check; "
                      "not the imports, nor the warm-up below); the baseline is "
                      "`python benchmarks/soak.py` at "
                      f"{base['revision']} on an idle 2-core machine (4 methods x 125 pairs "
                      "then, 5 x 100 now; 100,000 queries both). Compare the load average "
                      "above."]
    else:
        lines += ["", f"Run time {r['seconds']:.1f} s; the time bar ({base['seconds']:g} s at "
                      f"{base['revision']}, {SPEEDUP:g}x faster) judges the full run "
                      f"({FULL_SIZE[0]:,} queries on {FULL_SIZE[1]} scenarios) only."]
    lines += ["", f"Warm-up before the timed loop: one query per method on scenario 0 "
                  f"({r['warm_up_seconds']:.1f} s: the kernels compile, or load from numba's "
                  "cache, on first use)."]
    for what in ("invalid", "exceptions"):
        if r[what]:
            lines += ["", f"First {what}:", "", *(f"- `{x.splitlines()[0]}`" for x in r[what][:5])]
    if r["refused_scenarios"]:
        lines += ["", "Refused scenarios:", "", *(f"- {x}" for x in r["refused_scenarios"])]
    return "\n".join(lines)
