"""Scaling: does IGP's time depend only on the obstacle count, and A*'s on the area (§IV-A).

Two sweeps; in each case three queries from (1, 1) to goals along the diagonal (about 42 %,
68 % and 95 % of the side, each clear of the obstacles), every method:

- ``count``: 10 … 1,000 obstacles at a fixed density (the area grows with the count so the
  covered share stays about 9 %);
- ``area``: one map of 30 obstacles in 40×40 and its three queries, scaled up to sides
  80 … 640 together with the clearance — the same count, covered share and geometry, only
  the area (in grid cells: the resolution stays) growing.

Obstacles: :func:`igpath.generate.random_obstacles` with radius 1.5–3 and gap 2.6 (wider than
the paper sweep's, so the unit grid stays connected). Query times
are medians over the repeats with prepared planners (``prepare_s`` is recorded separately);
the tables and the plot show, per case, the median over the three goals. ``scale.csv``
(provenance header, one row per goal) and ``scale.png`` (log-log, one panel per sweep).
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Sequence
from pathlib import Path
from typing import TextIO

import numpy as np
import shapely

from ..environment import Environment
from ..generate import random_obstacles
from ..planning.registry import available_methods
from .paper import CLEARANCE, EnvSpec, pick_targets
from .records import (
    MethodSpec,
    Progress,
    benchmark_methods,
    prepare_run,
    provenance,
    read_csv,
    time_method,
    write_csv,
)

__all__ = [
    "run_scale", "plot_scale", "aggregate", "scale_table", "SCALE_COLUMNS", "FULL_COUNTS",
    "FULL_SIDES",
]

RADIUS = (1.5, 3.0)
#: Nominal covered share in the count sweep (the generator reaches about 9 %).
DENSITY = 0.1
#: Obstacle spacing: grown by α = 0.5 they stay 1.6 apart, so the unit grid keeps its channels
#: and A* at resolution 1 measures a search, not a quick NO_PATH.
SCALE_GAP = 2.6
FIXED_COUNT = 30
FULL_COUNTS = (10, 30, 100, 300, 1000)
FULL_SIDES = (40, 80, 160, 320, 640)
QUICK_COUNTS = (10, 30, 100)
QUICK_SIDES = (40, 80, 160)
#: Above this many obstacles the visibility graph is not built (its preparation grows fastest).
VISGRAPH_MAX_OBSTACLES = 1000

SCALE_COLUMNS = [
    "sweep", "side", "area", "obstacles", "coverage", "start_x", "start_y", "goal_index",
    "goal_x", "goal_y",
    "label", "method", "status", "length",
    "median_query_s", "min_query_s", "repeats", "prepare_s", "expanded", "message",
]


def _side_for(count: int) -> float:
    mean_area = (RADIUS[0] ** 2 + RADIUS[0] * RADIUS[1] + RADIUS[1] ** 2) / 3.0
    return float(math.ceil(math.sqrt(count * mean_area / DENSITY)))


def run_scale(out: str | Path, *, quick: bool = False, repeats: int | None = None,
              seed: int = 1, stream: TextIO | None = None) -> Path:
    """Run both sweeps; write ``scale.csv`` and ``summary-scale.md`` into ``out``.

    Parameters
    ----------
    out : path-like
        Output folder (created).
    quick : bool
        Small sweeps (up to 100 obstacles, side 160), a few seconds.
    repeats : int, optional
        Repeats per query (default 3, or 1 when quick).
    seed : int
        Seed of the maps.
    stream : file, optional
        Where the progress bar goes (default stderr).

    Returns
    -------
    pathlib.Path
        The CSV written.
    """
    out, repeats = prepare_run(out, repeats, 1 if quick else 3)
    methods, notes = benchmark_methods()
    if "polyanya" in available_methods():  # the exact planner that scales
        methods.append(MethodSpec("polyanya", "polyanya"))
    counts = QUICK_COUNTS if quick else FULL_COUNTS
    sides = QUICK_SIDES if quick else FULL_SIDES
    cases = [("count", _side_for(n), n) for n in counts]
    cases += [("area", float(s), FIXED_COUNT) for s in sides]
    progress = Progress(len(cases) * len(methods), stream)
    rows = []
    base_side = float(sides[0])
    base = random_obstacles(base_side, FIXED_COUNT, seed, radius=RADIUS, gap=SCALE_GAP,
                            free_radius=2.0, max_tries=100)
    base_env = Environment(base, clearance=CLEARANCE, bounds=(0, 0, base_side, base_side))
    base_spec = EnvSpec("area", base_side, RADIUS, 0.0)
    # Three goals, from the middle of the area to near its far corner.
    base_goals = pick_targets(base_env, base_spec, 4)[1:]
    for sweep, side, count in cases:
        if sweep == "count":
            obstacles = random_obstacles(side, count, seed, radius=RADIUS, gap=SCALE_GAP,
                                         free_radius=2.0, max_tries=100)
            env = Environment(obstacles, clearance=CLEARANCE, bounds=(0, 0, side, side))
            start = np.array(base_spec.start, dtype=float)
            goals = pick_targets(env, EnvSpec(sweep, side, RADIUS, 0.0), 4)[1:]
        else:
            # The same map, clearance and queries scaled up: the count, the covered share and
            # the geometry stay, only the area (in grid cells) grows.
            k = side / base_side
            obstacles = [o * k for o in base]
            env = Environment(obstacles, clearance=CLEARANCE * k, bounds=(0, 0, side, side))
            start = np.array(base_spec.start, dtype=float) * k
            goals = [g * k for g in base_goals]
        coverage = sum(shapely.Polygon(o).area for o in obstacles) / side ** 2
        for m in methods:
            progress.step(f"{sweep} side {side:g}, {len(obstacles)} obstacles, {m.label}")
            for index, goal in enumerate(goals):
                row = _measure(env, m, start, goal, repeats, sweep, side, len(obstacles),
                               coverage)
                row.update(goal_index=index, goal_x=float(goal[0]), goal_y=float(goal[1]),
                           start_x=float(start[0]), start_y=float(start[1]))
                rows.append(row)
    header = provenance(benchmark="igpath bench scale", seed=seed, repeats=repeats,
                        quick=quick, density=f"{DENSITY:g} nominal (count sweep)",
                        gap=f"{SCALE_GAP:g}",
                        fixed_count=f"{FIXED_COUNT} (area sweep)", radius=list(RADIUS),
                        clearance=f"{CLEARANCE:g} (inflate)",
                        methods=",".join(m.label for m in methods),
                        visgraph=f"skipped above {VISGRAPH_MAX_OBSTACLES} obstacles",
                        notes=" | ".join(notes) if notes else "none")
    csv_path = out / "scale.csv"
    write_csv(csv_path, header, rows, SCALE_COLUMNS)
    (out / "summary-scale.md").write_text(scale_table(rows) + "\n", encoding="utf-8")
    return csv_path


def _measure(env: Environment, m: MethodSpec, start: np.ndarray, goal: np.ndarray,
             repeats: int, sweep: str, side: float, count: int, coverage: float) -> dict:
    row = {"sweep": sweep, "side": side, "area": side * side, "obstacles": count,
           "coverage": coverage, "label": m.label, "method": m.method, "repeats": repeats}
    if m.method == "visgraph" and count > VISGRAPH_MAX_OBSTACLES:
        row.update(status="skipped", message=f"more than {VISGRAPH_MAX_OBSTACLES} obstacles")
        return row
    t0 = time.perf_counter()
    env.planner(m.method, **m.options)
    prepare = time.perf_counter() - t0
    timed = time_method(env, m, start, goal, repeats, time_limit=300.0)
    res = timed.result
    row.update(status=res.status.value, length=res.length if res.success else math.nan,
               median_query_s=timed.median, min_query_s=min(timed.seconds), prepare_s=prepare,
               expanded=res.stats.get("expanded", ""), message=res.message)
    return row


def _num(v) -> float:
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def aggregate(rows: Sequence[dict]) -> list[dict]:
    """One record per (sweep, side, obstacles, label): median time over goals, solved count.

    Parameters
    ----------
    rows : sequence of dict
        Rows as written to (or read from) ``scale.csv``.

    Returns
    -------
    list of dict
        Keys ``sweep``, ``side``, ``area``, ``obstacles``, ``label``, ``median_ms`` (nan when
        skipped), ``prepare_ms`` (building the planner), ``solved``, ``goals``, ``skipped``.
    """
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        key = (str(r["sweep"]), _num(r["side"]), int(_num(r["obstacles"])), str(r["label"]))
        groups.setdefault(key, []).append(r)
    out = []
    for (sweep, side, count, label), rs in groups.items():
        timed = [_num(r["median_query_s"]) * 1e3 for r in rs if r["status"] != "skipped"]
        prep = [_num(r["prepare_s"]) * 1e3 for r in rs if r["status"] != "skipped"]
        out.append({"sweep": sweep, "side": side, "area": side * side, "obstacles": count,
                    "coverage": _num(rs[0]["coverage"]),
                    "label": label, "goals": len(rs),
                    "median_ms": statistics.median(timed) if timed else math.nan,
                    "prepare_ms": max(prep) if prep else math.nan,
                    "solved": sum(1 for r in rs if r["status"] == "success"),
                    "skipped": not timed})
    return out


def scale_table(rows: Sequence[dict]) -> str:
    """Markdown tables: median query time (ms) per case and method, one table per sweep."""
    num = _num

    agg = aggregate(rows)
    labels = list(dict.fromkeys(a["label"] for a in agg))
    out = []
    for sweep, title in (("count", "obstacles (fixed density)"),
                         ("area", "side (30 obstacles, scaled map)")):
        rs = [a for a in agg if a["sweep"] == sweep]
        if not rs:
            continue
        cases = list(dict.fromkeys((a["side"], a["obstacles"]) for a in rs))
        prepared = [lab for lab in labels if lab not in ("traditional", "igp")]
        out.append(f"| {title} | area | covered | " + " | ".join(f"{lab} ms" for lab in labels)
                   + " | " + " | ".join(f"{lab} prepare ms" for lab in prepared) + " |")
        out.append("|---|---|---|" + "---|" * (len(labels) + len(prepared)))
        for side, count in cases:
            cells = []
            for lab in labels:
                match = [a for a in rs if a["label"] == lab and a["side"] == side
                         and a["obstacles"] == count]
                if not match or match[0]["skipped"]:
                    cells.append("–")
                    continue
                a = match[0]
                mark = "" if a["solved"] == a["goals"] else f" ({a['solved']}/{a['goals']} solved)"
                cells.append(f"{a['median_ms']:.3g}{mark}")
            for lab in prepared:
                match = [a for a in rs if a["label"] == lab and a["side"] == side
                         and a["obstacles"] == count and not a["skipped"]]
                cells.append(f"{match[0]['prepare_ms']:.3g}" if match else "–")
            key = count if sweep == "count" else f"{side:g}"
            cov = next(a["coverage"] for a in rs if a["side"] == side and a["obstacles"] == count)
            out.append(f"| {key} | {side:g}² | {cov:.1%} | " + " | ".join(cells) + " |")
        out.append("")
    out.append(f"Query: median over the goals of each query's median time; prepare: building "
               f"the planner once (A*: rasterising the grid); {num(len(rows)):.0f} queries.")
    return "\n".join(out).rstrip()


def plot_scale(folder: str | Path) -> Path:
    """Draw ``scale.png`` (log-log, one panel per sweep) from ``scale.csv`` in ``folder``."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    from .figures import METHOD_STYLE, save_small_png

    folder = Path(folder)
    header, rows = read_csv(folder / "scale.csv")
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    for ax, sweep, xcol, xlabel in ((axes[0], "count", "obstacles", "number of obstacles "
                                     "(fixed density)"),
                                    (axes[1], "area", "area",
                                     "area (the same 30 obstacles, scaled)")):
        agg = [a for a in aggregate(rows) if a["sweep"] == sweep and not a["skipped"]]
        for label in dict.fromkeys(a["label"] for a in agg):
            rs = [a for a in agg if a["label"] == label]
            x = np.array([float(a[xcol]) for a in rs])
            y = np.array([a["median_ms"] for a in rs])
            ok = np.array([a["solved"] == a["goals"] for a in rs])
            colour, marker = METHOD_STYLE.get(label, (None, "x"))
            ax.plot(x, y, "-", color=colour, label=label, linewidth=1.1)
            ax.plot(x[ok], y[ok], marker, color=colour, markersize=4)
            ax.plot(x[~ok], y[~ok], marker, color=colour, markersize=5, markerfacecolor="none")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("median query time (ms)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"median query time over 3 goals (hollow: not all solved); igpath "
                 f"{header.get('igpath', '?')}, seed {header.get('seed', '?')}", fontsize=9)
    return save_small_png(fig, folder / "scale.png")
