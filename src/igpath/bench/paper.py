"""The paper's simulation (§IV), reproduced: two environments, a sweep of targets, every method.

Environments (seeded, written to the output folder as scenario JSON):

- ``40x40``: a 40×40 area with many convex obstacles (the paper's dense environment);
- ``100x100``: a 100×100 area with fewer, larger ones (the paper's sparse environment);

each at every requested coverage (share of the area inside an obstacle, before the clearance
is added; default 20 % — our reading of the paper's figures — and a denser 30 %). Obstacles
come from :func:`igpath.generate.random_obstacles` with radius ranges chosen per area; the
count is the smallest prefix of the seeded sequence that reaches the coverage (the area may
fill up first: the 40×40 variants report the coverage they reached). ``gap`` is the smallest
distance between two obstacles. The default, :data:`GAP` (3.0), is the setup the paper
evidently had: its unit-grid A* found paths in its 40×40 area (Fig. 7), and at this gap ours
reaches every target there (measured: 240 of 240 over seeds 1–10 at 20 % and 30 % asked,
against 219 of 240 at 2.5). The tight gap, :data:`TIGHT_GAP` (1.05, just above 2α: grown
obstacles never touch but leave channels 5 cm wide), runs too, as the variant named
``-tight`` in the summary and figures.

``seeds=N`` runs the study on N seeded sets of maps, each (environment, seed) a task on a
local process pool or a Dask cluster (:mod:`igpath.batch`), and the summary gives the
medians and spreads over seeds.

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
from ..io.atomic import write_atomic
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
    "run_environment",
    "PAPER_COLUMNS",
    "DEFAULT_COVERAGES",
    "CLEARANCE",
    "GAP",
    "TIGHT_GAP",
    "DEFAULT_GAPS",
]

#: The paper's safety threshold α.
CLEARANCE = 0.5
#: Coverages run by default: our reading of the paper's environments, and a denser variant.
DEFAULT_COVERAGES = (0.2, 0.3)
#: Smallest gap between generated obstacles: the paper's setup, where the unit-grid A* reaches
#: every target (grown by α the channels are 2 wide, two grid cells).
GAP = 3.0
#: The tight variant: just above 2α, so grown obstacles stay apart by 5 cm.
TIGHT_GAP = 1.05
#: Gaps run by default: the paper's setup, and the tight variant.
DEFAULT_GAPS = (GAP, TIGHT_GAP)
#: Targets keep at least this distance from every grown obstacle.
TARGET_MARGIN = 1.5

PAPER_COLUMNS = [
    "environment", "area", "coverage_target", "coverage", "obstacles", "seed", "env_seed",
    "gap", "scenario",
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
        """E.g. ``40x40-c20``; ``40x40-c20-tight`` at the tight gap, ``-gap2.5`` at others."""
        base = f"{self.area:g}x{self.area:g}-c{round(self.coverage * 100):d}"
        if self.gap == GAP:
            return base
        return base + ("-tight" if self.gap == TIGHT_GAP else f"-gap{self.gap:g}")


def environment_specs(coverages: Sequence[float] = DEFAULT_COVERAGES,
                      gap: float = GAP) -> list[EnvSpec]:
    """Return the paper's two environments at each coverage.

    Parameters
    ----------
    coverages : sequence of float
        Shares of the area to cover, each in (0, 0.6].
    gap : float
        Smallest distance between two obstacles (default :data:`GAP`, the paper's setup;
        :data:`TIGHT_GAP` leaves channels far narrower than a grid cell).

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
              seed: int = 1, n_targets: int | None = None,
              gaps: Sequence[float] = DEFAULT_GAPS, seeds: int = 1,
              workers: int | None = None, scheduler: str | None = None,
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
        The run's (first) seed (the maps and targets follow from it).
    n_targets : int, optional
        Targets per environment (default 12, or 3 when quick).
    gaps : sequence of float
        Smallest distances between generated obstacles, one set of environments each
        (default: the paper's setup :data:`GAP` and the tight variant :data:`TIGHT_GAP`).
    seeds : int
        Seeds ``seed, seed + 1, ...`` to run. With more than one (or with ``workers`` or
        ``scheduler``) every (environment, seed) is a task on :mod:`igpath.batch`'s
        back-ends, ``paper.csv`` keeps the first seed (for the figures), ``seeds.csv``
        every seed, and ``summary.md`` adds medians and spreads over seeds.
    workers : int, optional
        Local worker processes (default: every core when run in parallel).
    scheduler : str, optional
        ``"local"`` or a ``dask.distributed`` scheduler address.
    stream : file, optional
        Where the progress bar goes (default stderr).

    Returns
    -------
    pathlib.Path
        The CSV written.
    """
    from ..errors import InvalidInputError

    out, repeats = prepare_run(out, repeats, 2 if quick else 7)
    n_targets = n_targets if n_targets is not None else (3 if quick else 12)
    if isinstance(seeds, bool) or not isinstance(seeds, int) or seeds < 1:
        raise InvalidInputError(f"seeds: must be a whole number >= 1, got {seeds!r}")
    methods, notes = benchmark_methods()
    specs = [spec for gap in gaps for spec in environment_specs(coverages, gap)]
    tasks = [(spec, s, n_targets, repeats) for s in range(seed, seed + seeds) for spec in specs]
    parallel = seeds > 1 or workers is not None or scheduler is not None
    rows: list[dict] = []
    if not parallel:
        progress = Progress(len(specs) * n_targets * len(methods), stream)
        outcomes = (run_environment(*task, progress=progress) for task in tasks)
        timing = "query only (planner prepared once per environment, see prepare_s); " \
                 "median over repeats"
    else:
        from ..batch.runner import make_backend

        backend = make_backend(workers, scheduler)
        progress = Progress(len(tasks), stream)
        outcomes = backend.map(run_environment, tasks)
        timing = (f"query only (planner prepared once per environment, see prepare_s); "
                  f"median over repeats; environments run in parallel on {backend.name} "
                  f"workers ({backend.workers or 'cluster'}), so times include their "
                  "contention")
    for spec, s, scenario, env_rows in outcomes:
        file = f"scenario-{spec.name}.json" if s == seed else f"scenario-{spec.name}-s{s}.json"
        write_scenario(scenario, out / file)
        for r in env_rows:
            r["scenario"] = file
        rows.extend(env_rows)
        if parallel:
            progress.step(f"{spec.name} seed {s}")
    order = {(spec.name, s): k for k, (spec, s, _, _) in enumerate(tasks)}
    rows.sort(key=lambda r: (order[(r["environment"], r["seed"])], r["target_index"]))
    header = provenance(benchmark="igpath bench paper", seed=seed, seeds=seeds, repeats=repeats,
                        quick=quick, coverages=",".join(f"{c:g}" for c in coverages),
                        gap=",".join(f"{g:g}" for g in gaps),
                        clearance=f"{CLEARANCE:g} (inflate)", targets=n_targets,
                        methods=",".join(m.label for m in methods), timing=timing,
                        notes=" | ".join(notes) if notes else "none")
    csv_path = out / "paper.csv"
    first = [r for r in rows if r["seed"] == seed]
    write_csv(csv_path, header, first, PAPER_COLUMNS)
    summary = summary_table(first)
    if parallel and seeds > 1:
        from .paper_seeds import seeds_summary_table

        write_csv(out / "seeds.csv", header, rows, PAPER_COLUMNS)
        summary = (f"Seed {seed} (paper.csv, the figures):\n\n{summary}\n\n"
                   f"Over seeds {seed}..{seed + seeds - 1} (seeds.csv):\n\n"
                   f"{seeds_summary_table(rows)}")
    write_atomic(out / "summary.md", summary + "\n")
    return csv_path


def run_environment(spec: EnvSpec, seed: int, n_targets: int, repeats: int,
                    progress: Progress | None = None) -> tuple[EnvSpec, int, Scenario, list]:
    """Build one seeded environment and time every method on its targets.

    Parameters
    ----------
    spec : EnvSpec
        The environment.
    seed : int
        The seed its map and targets follow from.
    n_targets : int
        Targets.
    repeats : int
        Repeats per query.
    progress : Progress, optional
        Told of every query timed.

    Returns
    -------
    spec, seed, scenario, rows
        The rows (one per target and method; ``scenario`` is filled in by the caller).
    """
    methods, _ = benchmark_methods()
    env, scenario, targets = make_environment(spec, seed, n_targets)
    prepare = _prepare_all(env, methods)
    rows = []
    for index, target in enumerate(targets):
        results = {}
        for m in methods:
            results[m.label] = time_method(env, m, scenario.start, target, repeats,
                                           time_limit=120.0)
            if progress is not None:
                progress.step(f"{spec.name} target {index + 1} {m.label}")
        opt = results.get("visgraph")
        optimum = opt.result.length if opt is not None and opt.result.success else math.nan
        for m in methods:
            row = _row(spec, scenario, "", index, target, m, results[m.label],
                       prepare[m.label], optimum, repeats)
            row["seed"] = seed
            rows.append(row)
    return spec, seed, scenario, rows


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
        "env_seed": scenario.extra["seed"], "gap": spec.gap, "scenario": file,
        "target_index": index,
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
