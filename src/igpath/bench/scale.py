"""Scaling: does IGP's time depend only on the obstacle count, and A*'s on the area (§IV-A).

Two sweeps, one query each from near (1, 1) to near the far corner, every method:

- ``count``: 10 … 1,000 obstacles at a fixed density (the area grows with the count so the
  covered share stays about 20 %);
- ``area``: a fixed count of 30 obstacles in squares of side 40 … 640 (density falls).

Obstacles: :func:`igpath.generate.random_obstacles` with radius 1.5–3 (gap 1.05). Query times
are medians over the repeats with prepared planners; ``prepare_s`` is recorded separately.
``scale.csv`` (provenance header) and ``scale.png`` (log-log, one panel per sweep).
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from pathlib import Path
from typing import TextIO

import numpy as np
import shapely

from ..environment import Environment
from ..generate import random_obstacles
from .paper import CLEARANCE, GAP, EnvSpec, pick_targets
from .records import (
    MethodSpec,
    Progress,
    benchmark_methods,
    provenance,
    read_csv,
    time_method,
    write_csv,
)

__all__ = ["run_scale", "plot_scale", "SCALE_COLUMNS", "FULL_COUNTS", "FULL_SIDES"]

RADIUS = (1.5, 3.0)
DENSITY = 0.2
FIXED_COUNT = 30
FULL_COUNTS = (10, 30, 100, 300, 1000)
FULL_SIDES = (40, 80, 160, 320, 640)
QUICK_COUNTS = (10, 30, 100)
QUICK_SIDES = (40, 80, 160)
#: Above this many obstacles the visibility graph is not built (its preparation is quadratic).
VISGRAPH_MAX_OBSTACLES = 300

SCALE_COLUMNS = [
    "sweep", "side", "area", "obstacles", "coverage", "label", "method", "status", "length",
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
    from ..errors import InvalidInputError

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    repeats = repeats if repeats is not None else (1 if quick else 3)
    if repeats < 1:
        raise InvalidInputError(f"repeats: must be >= 1, got {repeats!r}")
    methods, notes = benchmark_methods()
    counts = QUICK_COUNTS if quick else FULL_COUNTS
    sides = QUICK_SIDES if quick else FULL_SIDES
    cases = [("count", _side_for(n), n) for n in counts]
    cases += [("area", float(s), FIXED_COUNT) for s in sides]
    progress = Progress(len(cases) * len(methods), stream)
    rows = []
    for sweep, side, count in cases:
        obstacles = random_obstacles(side, count, seed, radius=RADIUS, gap=GAP, free_radius=2.0,
                                     max_tries=100)
        coverage = sum(shapely.Polygon(o).area for o in obstacles) / side ** 2
        env = Environment(obstacles, clearance=CLEARANCE, bounds=(0, 0, side, side))
        spec = EnvSpec(sweep, side, RADIUS, coverage)
        start = np.array(spec.start, dtype=float)
        goal = pick_targets(env, spec, 2)[-1]  # the far one, near 95 % of the side
        for m in methods:
            progress.step(f"{sweep} side {side:g}, {len(obstacles)} obstacles, {m.label}")
            rows.append(_measure(env, m, start, goal, repeats, sweep, side, len(obstacles),
                                 coverage))
    header = provenance(benchmark="igpath bench scale", seed=seed, repeats=repeats,
                        quick=quick, density=f"{DENSITY:g} (count sweep)",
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


def scale_table(rows: Sequence[dict]) -> str:
    """Markdown tables: median query time (ms) per case and method, one table per sweep."""
    def num(v) -> float:
        try:
            return float(v)
        except (TypeError, ValueError):
            return math.nan

    labels = list(dict.fromkeys(str(r["label"]) for r in rows))
    out = []
    for sweep, title in (("count", "obstacles (fixed density)"), ("area", "side (30 obstacles)")):
        rs = [r for r in rows if r["sweep"] == sweep]
        if not rs:
            continue
        cases = list(dict.fromkeys((num(r["side"]), int(num(r["obstacles"]))) for r in rs))
        out.append(f"| {title} | area | " + " | ".join(f"{lab} ms" for lab in labels) + " |")
        out.append("|---|---|" + "---|" * len(labels))
        for side, count in cases:
            cells = []
            for lab in labels:
                match = [r for r in rs if r["label"] == lab and num(r["side"]) == side
                         and int(num(r["obstacles"])) == count]
                if not match or match[0]["status"] == "skipped":
                    cells.append("–")
                    continue
                t = num(match[0]["median_query_s"]) * 1e3
                mark = "" if match[0]["status"] == "success" else f" ({match[0]['status']})"
                cells.append(f"{t:.3g}{mark}")
            key = count if sweep == "count" else f"{side:g}"
            out.append(f"| {key} | {side:g}² | " + " | ".join(cells) + " |")
        out.append("")
    return "\n".join(out).rstrip()


def plot_scale(folder: str | Path) -> Path:
    """Draw ``scale.png`` (log-log, one panel per sweep) from ``scale.csv`` in ``folder``."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    from .figures import METHOD_STYLE

    folder = Path(folder)
    header, rows = read_csv(folder / "scale.csv")
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    for ax, sweep, xcol, xlabel in ((axes[0], "count", "obstacles", "number of obstacles "
                                     "(fixed density)"),
                                    (axes[1], "area", "area", "area (30 obstacles)")):
        for label in dict.fromkeys(r["label"] for r in rows):
            rs = [r for r in rows if r["sweep"] == sweep and r["label"] == label
                  and r["status"] != "skipped"]
            if not rs:
                continue
            x = np.array([float(r[xcol]) for r in rs])
            y = np.array([float(r["median_query_s"]) for r in rs]) * 1e3
            ok = np.array([r["status"] == "success" for r in rs])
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
    fig.suptitle(f"query time vs obstacles and area (hollow: failed); igpath "
                 f"{header.get('igpath', '?')}, seed {header.get('seed', '?')}", fontsize=9)
    fig.tight_layout()
    path = folder / "scale.png"
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path
