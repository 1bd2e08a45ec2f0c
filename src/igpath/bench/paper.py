"""The paper's simulation (§IV), reproduced: two environments, a sweep of targets, every method.

Environments (seeded, written to the output folder as scenario JSON):

- ``40x40``: a 40×40 area with many convex obstacles (the paper's dense environment);
- ``100x100``: a 100×100 area with fewer, larger ones (the paper's sparse environment);

each at every requested coverage (share of the area inside an obstacle, before the clearance
is added; default 20 % — our reading of the paper's figures — and a denser 30 %). Obstacles
come from :func:`igpath.generate.random_obstacles` with radius ranges chosen per area; the
count is the smallest prefix of the seeded sequence that reaches the coverage (the generator
packs at most about 25 % into 40×40 with the default 1.05 gap, so the dense 40×40 variant
reports the coverage it reached). ``gap`` (default 1.05, just above 2α) is the smallest
distance between two obstacles: grown by α they never touch, but may leave channels far
narrower than a grid cell.

Start (1, 1); targets along the diagonal at increasing distance, each moved to the nearest
point at least 1.5 from every grown obstacle (so no method is failed by its endpoint alone).
For each target and method: median query time over the repeats, length, ratio to the optimum
(``visgraph``, when registered), status, the path — one CSV row each, under a provenance
header. :mod:`igpath.bench.figures` draws Figs 7–9 from that CSV.
"""

from __future__ import annotations

import json
import math
import statistics
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

import numpy as np
import shapely

from ..environment import Environment
from ..generate import PAPER_START, random_obstacles
from ..io.scenario_json import write_scenario
from ..scenario import Scenario
from .records import (
    MethodSpec,
    Progress,
    benchmark_methods,
    path_to_text,
    prepare_run,
    provenance,
    time_method,
    write_csv,
)

__all__ = [
    "EnvSpec",
    "environment_specs",
    "make_environment",
    "pick_targets",
    "run_paper",
    "PAPER_COLUMNS",
    "DEFAULT_COVERAGES",
    "CLEARANCE",
]

#: The paper's safety threshold α.
CLEARANCE = 0.5
#: Coverages run by default: our reading of the paper's environments, and a denser variant.
DEFAULT_COVERAGES = (0.2, 0.3)
#: Smallest gap between generated obstacles: above 2α, so grown obstacles stay apart.
GAP = 1.05
#: Targets keep at least this distance from every grown obstacle.
TARGET_MARGIN = 1.5

PAPER_COLUMNS = [
    "environment", "area", "coverage_target", "coverage", "obstacles", "env_seed", "scenario",
    "target_index", "target_x", "target_y", "distance", "label", "method", "options",
    "status", "length", "optimal_length", "ratio_to_optimum", "median_query_s", "min_query_s",
    "max_query_s", "repeats", "prepare_s", "waypoints", "min_clearance", "message", "path",
]


@dataclass(frozen=True)
class EnvSpec:
    """One benchmark environment: a square area, its obstacle sizes, the coverage wanted."""

    kind: str
    area: float
    radius: tuple[float, float]
    coverage: float
    start: tuple[float, float] = PAPER_START
    gap: float = GAP

    @property
    def name(self) -> str:
        """E.g. ``40x40-c20``."""
        return f"{self.area:g}x{self.area:g}-c{round(self.coverage * 100):d}"


def environment_specs(coverages: Sequence[float] = DEFAULT_COVERAGES,
                      gap: float = GAP) -> list[EnvSpec]:
    """Return the paper's two environments at each coverage.

    Parameters
    ----------
    coverages : sequence of float
        Shares of the area to cover, each in (0, 0.6].
    gap : float
        Smallest distance between two obstacles (default :data:`GAP`: just above 2α, so
        grown obstacles never touch but can leave channels far narrower than a grid cell).

    Returns
    -------
    list of EnvSpec
    """
    from ..errors import InvalidInputError

    if not (math.isfinite(gap) and gap > 0):
        raise InvalidInputError(f"gap: must be a positive number, got {gap!r}")
    specs = []
    for c in coverages:
        if not (0 < c <= 0.6):
            raise InvalidInputError(f"coverage: must be in (0, 0.6], got {c!r}")
        specs.append(EnvSpec("dense", 40.0, (1.5, 6.0), float(c), gap=float(gap)))
        specs.append(EnvSpec("sparse", 100.0, (5.0, 18.0), float(c), gap=float(gap)))
    return specs


def _env_seed(spec: EnvSpec, seed: int) -> int:
    # A different, reproducible seed per environment (same seed, same maps).
    return int(seed) * 1000 + int(spec.area) + round(spec.coverage * 100) * 7


def make_environment(
    spec: EnvSpec, seed: int, n_targets: int, clearance: float = CLEARANCE
) -> tuple[Environment, Scenario, list[np.ndarray]]:
    """Build a seeded environment at the spec's coverage, and its targets.

    Parameters
    ----------
    spec : EnvSpec
        The environment.
    seed : int
        The run's seed.
    n_targets : int
        Targets along the diagonal.
    clearance : float
        The safety threshold α (``inflate`` mode).

    Returns
    -------
    env : Environment
    scenario : Scenario
        Obstacles, start, targets, bounds; ``extra`` records seed and coverage.
    targets : list of numpy.ndarray
    """
    env_seed = _env_seed(spec, seed)
    obstacles = _obstacles_for_coverage(spec, env_seed)
    areas = [shapely.Polygon(o).area for o in obstacles]
    coverage = float(sum(areas)) / spec.area ** 2
    bounds = (0.0, 0.0, spec.area, spec.area)
    env = Environment(obstacles, clearance=clearance, bounds=bounds)
    targets = pick_targets(env, spec, n_targets)
    scenario = Scenario(
        obstacles, np.asarray(spec.start, dtype=float), targets, bounds, clearance, spec.name,
        {"seed": env_seed, "coverage": coverage, "coverage_target": spec.coverage,
         "generator": f"igpath.generate.random_obstacles(radius={list(spec.radius)}, "
                      f"gap={spec.gap:g})"},
    )
    return env, scenario, targets


def _obstacles_for_coverage(spec: EnvSpec, env_seed: int) -> list[np.ndarray]:
    """Return the shortest prefix of the seeded obstacle sequence reaching the coverage.

    The generator places obstacles one by one from one random stream, so asking for more
    obstacles only appends to the same sequence.
    """
    r_lo, r_hi = spec.radius
    mean_area = (r_lo * r_lo + r_lo * r_hi + r_hi * r_hi) / 3.0  # E[r²]; polygon area ≈ r²
    wanted = spec.coverage * spec.area ** 2
    count = max(4, int(math.ceil(1.2 * wanted / mean_area)))
    while True:
        obstacles = random_obstacles(spec.area, count, env_seed, radius=spec.radius, gap=spec.gap,
                                     free_radius=2.0, max_tries=150)
        cumulative = np.cumsum([shapely.Polygon(o).area for o in obstacles])
        if len(cumulative) and cumulative[-1] >= wanted:
            return obstacles[: int(np.searchsorted(cumulative, wanted)) + 1]
        if len(obstacles) < 0.75 * count:  # a quarter of the asks did not fit: the area is full
            return obstacles
        count = int(count * 1.4) + 1


def pick_targets(env: Environment, spec: EnvSpec, n_targets: int) -> list[np.ndarray]:
    """Targets along the diagonal from the start, moved to the nearest well-clear point.

    Parameters
    ----------
    env : Environment
        The environment (its grown obstacles decide what is clear).
    spec : EnvSpec
        The area and start.
    n_targets : int
        How many; nominal points ``(a, a)`` for ``a`` evenly spaced from 15 % to 95 % of
        the side.

    Returns
    -------
    list of numpy.ndarray
        Distinct targets at least :data:`TARGET_MARGIN` from every grown obstacle and 1
        inside the area, in increasing nominal distance.
    """
    union = shapely.union_all([shapely.Polygon(c) for c in env.covers]) if env.covers else None
    step = 0.25
    offsets = np.arange(-spec.area / 4, spec.area / 4 + step / 2, step)
    dx, dy = np.meshgrid(offsets, offsets)
    ring = np.column_stack([dx.ravel(), dy.ravel()])
    ring = ring[np.argsort(np.hypot(ring[:, 0], ring[:, 1]), kind="stable")]
    targets: list[np.ndarray] = []
    for a in np.linspace(0.15 * spec.area, 0.95 * spec.area, n_targets):
        cand = np.array([a, a]) + ring
        inside = np.all((cand >= 1.0) & (cand <= spec.area - 1.0), axis=1)
        cand = cand[inside]
        if union is not None:
            clear = shapely.distance(shapely.points(cand), union) >= TARGET_MARGIN
            cand = cand[clear]
        for p in cand:
            if not any(np.array_equal(p, t) for t in targets):
                targets.append(p.copy())
                break
    return targets


def run_paper(out: str | Path, *, quick: bool = False,
              coverages: Sequence[float] = DEFAULT_COVERAGES, repeats: int | None = None,
              seed: int = 1, n_targets: int | None = None, gap: float = GAP,
              stream: TextIO | None = None) -> Path:
    """Run the sweep and write scenario JSONs, ``paper.csv`` and ``summary.md`` to ``out``.

    Parameters
    ----------
    out : path-like
        Output folder (created).
    quick : bool
        A small run (3 targets, 2 repeats) that finishes in well under a minute.
    coverages : sequence of float
        Coverages of the two environments.
    repeats : int, optional
        Repeats per query (default 7, or 2 when quick); the CSV keeps the median.
    seed : int
        The run's seed (the maps and targets follow from it).
    n_targets : int, optional
        Targets per environment (default 12, or 3 when quick).
    gap : float
        Smallest distance between generated obstacles (see :func:`environment_specs`).
    stream : file, optional
        Where the progress bar goes (default stderr).

    Returns
    -------
    pathlib.Path
        The CSV written.
    """
    out, repeats = prepare_run(out, repeats, 2 if quick else 7)
    n_targets = n_targets if n_targets is not None else (3 if quick else 12)
    methods, notes = benchmark_methods()
    specs = environment_specs(coverages, gap)
    built = []
    for spec in specs:
        env, scenario, targets = make_environment(spec, seed, n_targets)
        file = f"scenario-{spec.name}.json"
        write_scenario(scenario, out / file)
        built.append((spec, env, scenario, targets, file))
    progress = Progress(sum(len(b[3]) for b in built) * len(methods), stream)
    rows = []
    for spec, env, scenario, targets, file in built:
        prepare = _prepare_all(env, methods)
        for index, target in enumerate(targets):
            results = {}
            for m in methods:
                results[m.label] = time_method(env, m, scenario.start, target, repeats,
                                               time_limit=120.0)
                progress.step(f"{spec.name} target {index + 1} {m.label}")
            opt = results.get("visgraph")
            optimum = opt.result.length if opt is not None and opt.result.success else math.nan
            for m in methods:
                rows.append(_row(spec, scenario, file, index, target, m, results[m.label],
                                 prepare[m.label], optimum, repeats))
    header = provenance(benchmark="igpath bench paper", seed=seed, repeats=repeats,
                        quick=quick, coverages=",".join(f"{c:g}" for c in coverages),
                        gap=f"{gap:g}",
                        clearance=f"{CLEARANCE:g} (inflate)", targets=n_targets,
                        methods=",".join(m.label for m in methods),
                        timing="query only (planner prepared once per environment, "
                               "see prepare_s); median over repeats",
                        notes=" | ".join(notes) if notes else "none")
    csv_path = out / "paper.csv"
    write_csv(csv_path, header, rows, PAPER_COLUMNS)
    (out / "summary.md").write_text(summary_table(rows) + "\n", encoding="utf-8")
    return csv_path


def _prepare_all(env: Environment, methods: Sequence[MethodSpec]) -> dict[str, float]:
    """Build each method's planner once; return the seconds each took."""
    seconds = {}
    for m in methods:
        t0 = time.perf_counter()
        env.planner(m.method, **m.options)
        seconds[m.label] = time.perf_counter() - t0
    return seconds


def _row(spec: EnvSpec, scenario: Scenario, file: str, index: int, target: np.ndarray,
         m: MethodSpec, timed, prepare_s: float, optimum: float, repeats: int) -> dict:
    res = timed.result
    ratio = res.length / optimum if res.success and math.isfinite(optimum) and optimum > 0 \
        else math.nan
    return {
        "environment": spec.name, "area": spec.area, "coverage_target": spec.coverage,
        "coverage": float(scenario.extra["coverage"]), "obstacles": len(scenario.obstacles),
        "env_seed": scenario.extra["seed"], "scenario": file, "target_index": index,
        "target_x": float(target[0]), "target_y": float(target[1]),
        "distance": float(np.hypot(*(target - scenario.start))),
        "label": m.label, "method": m.method, "options": json.dumps(m.options, sort_keys=True),
        "status": res.status.value, "length": res.length if res.success else math.nan,
        "optimal_length": optimum, "ratio_to_optimum": ratio,
        "median_query_s": timed.median, "min_query_s": min(timed.seconds),
        "max_query_s": max(timed.seconds), "repeats": repeats, "prepare_s": prepare_s,
        "waypoints": len(res.path), "min_clearance": res.min_clearance,
        "message": res.message, "path": path_to_text(res.path) if res.success else "",
    }


def summary_table(rows: Sequence[dict]) -> str:
    """Return a Markdown table of medians per environment and method.

    Columns: successes out of targets, median query time (ms, over all targets), median
    ratio of length to the optimum and to IGP's length (over the targets both solved),
    prepare time (ms).
    Accepts the rows as written or as read back from the CSV (strings).
    """
    def num(v) -> float:
        try:
            return float(v)
        except (TypeError, ValueError):
            return math.nan

    def med(vals) -> float:
        vals = [v for v in vals if math.isfinite(v)]
        return statistics.median(vals) if vals else math.nan

    def cell(v: float, fmt: str) -> str:
        return "–" if math.isnan(v) else format(v, fmt)

    igp_length = {(str(r["environment"]), str(r["target_index"])): num(r["length"])
                  for r in rows if r["label"] == "igp"}

    def to_igp(r: dict) -> float:
        key = (str(r["environment"]), str(r["target_index"]))
        return num(r["length"]) / igp_length.get(key, math.nan)

    groups: dict[tuple[str, str], list[dict]] = {}
    for r in rows:
        groups.setdefault((str(r["environment"]), str(r["label"])), []).append(r)
    lines = ["| environment | coverage | obstacles | method | solved | median query ms | "
             "median ratio to optimum | median ratio to igp | prepare ms |",
             "|---|---|---|---|---|---|---|---|---|"]
    for (envname, label), rs in groups.items():
        solved = sum(1 for r in rs if r["status"] == "success")
        lines.append(
            f"| {envname} | {num(rs[0]['coverage']):.1%} | {rs[0]['obstacles']} | {label} | "
            f"{solved}/{len(rs)} | {cell(med(num(r['median_query_s']) * 1e3 for r in rs), '.3f')}"
            f" | {cell(med(num(r['ratio_to_optimum']) for r in rs), '.4f')} | "
            f"{cell(med(to_igp(r) for r in rs), '.4f')} | "
            f"{cell(num(rs[0]['prepare_s']) * 1e3, '.1f')} |")
    return "\n".join(lines)
