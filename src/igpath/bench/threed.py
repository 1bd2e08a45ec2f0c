"""``igpath bench threed``: the layered planner and the single-level variant on a city map.

A city of square lots (40 m) separated by streets, with a building of mixed height on most
lots (1,000 prisms in the full run, 10 to 90 m, most of them low), clearance α = β = 5 m,
flight band 0–120 m. Queries go between street corners far apart, each end at its own
altitude (5–30 m). Every query is planned by

- ``2d-igp`` and ``2d-visgraph``: the 2-D problem (every building an obstacle of unlimited
  height, the end altitudes ignored) — the baseline a 3-D query is compared against;
- ``single-igp`` and ``single-visgraph``: the best single cruise level with that 2-D method;
- ``layered``: the layered planner.

Side by side in one run, each query repeated and its median kept; the first query of each
method is timed apart (it builds the method's graphs). "Climbing over wins" counts the
queries whose layered route climbs higher than its ends need, i.e. flies over a building
rather than around it. Bars (exit status 1 when one is missed): every 3-D query succeeds;
the layered cost is never above the single-level (``visgraph``) cost, as the model promises;
the single-level ``igp`` variant's median query stays within 5x the 2-D ``igp`` median.
Writes ``threed.csv`` (provenance header, one row per query and method) and ``threed.md``.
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
from ..io.atomic import write_atomic
from ..threed import Environment3D, Prism
from .records import Progress, prepare_run, provenance, write_csv

__all__ = ["run_threed", "city_prisms", "THREED_COLUMNS"]

LOT = 40.0
#: Buildings stand at least this far inside their lot: streets are twice as wide, more than
#: 2α, so grown footprints never touch (the 2-D model would merge them across the street).
SETBACK = 6.0
HEIGHTS = (10.0, 15.0, 20.0, 30.0, 45.0, 60.0, 90.0)
HEIGHT_SHARES = (0.25, 0.2, 0.2, 0.15, 0.1, 0.06, 0.04)
CLEARANCE = 5.0
BAND = (0.0, 120.0)
#: Bar: the single-level igp variant's median query within this factor of 2-D igp's.
SINGLE_LEVEL_FACTOR = 5.0
LABELS = ("2d-igp", "2d-visgraph", "single-igp", "single-visgraph", "layered")

THREED_COLUMNS = ["query", "start_x", "start_y", "start_z", "goal_x", "goal_y", "goal_z",
                  "label", "status", "cost", "length", "climb", "descent", "climbs_over",
                  "median_query_s", "first_query_s", "repeats", "message"]


def city_prisms(count: int, seed: int) -> tuple[list[Prism], int]:
    """Return ``count`` buildings on a square grid of lots, and the lots per side.

    Parameters
    ----------
    count : int
        Buildings (about 98 % of the lots are built on).
    seed : int
        Seed of the footprints and heights.

    Returns
    -------
    list of Prism, int
    """
    rng = np.random.default_rng(seed)
    lots = math.ceil(math.sqrt(count / 0.98))
    cells = [(i, j) for i in range(lots) for j in range(lots)]
    order = rng.permutation(len(cells))[:count]
    prisms = []
    for index in order.tolist():
        i, j = cells[index]
        w, h = rng.uniform(12.0, LOT - 2 * SETBACK, 2)
        x = i * LOT + SETBACK + rng.uniform(0.0, LOT - 2 * SETBACK - w)
        y = j * LOT + SETBACK + rng.uniform(0.0, LOT - 2 * SETBACK - h)
        top = float(rng.choice(HEIGHTS, p=HEIGHT_SHARES))
        prisms.append(Prism(shapely.box(x, y, x + w, y + h), top=top))
    return prisms, lots


def _queries(lots: int, n: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Street corners at least a third of the city apart, each end at its own altitude."""
    rng = np.random.default_rng(seed + 1)
    out = []
    while len(out) < n:
        a, b = rng.integers(0, lots + 1, 2) * LOT, rng.integers(0, lots + 1, 2) * LOT
        if np.hypot(*(a - b)) < lots * LOT / 3:
            continue
        za, zb = (float(z) for z in rng.integers(5, 31, 2))
        out.append((np.array([a[0], a[1], za]), np.array([b[0], b[1], zb])))
    return out


def run_threed(out: str | Path, *, quick: bool = False, queries: int | None = None,
               repeats: int | None = None, seed: int = 1,
               stream: TextIO | None = None) -> tuple[Path, bool]:
    """Run the benchmark; write ``threed.csv`` and ``threed.md`` into ``out``.

    Parameters
    ----------
    out : path-like
        Output folder (created).
    quick : bool
        120 buildings and 4 queries (seconds) instead of 1,000 and 30.
    queries : int, optional
        Queries to plan.
    repeats : int, optional
        Repeats per query (default 3; 1 when quick).
    seed : int
        Seed of the city and the queries.
    stream : file, optional
        Where the progress bar goes.

    Returns
    -------
    pathlib.Path, bool
        The CSV written, and whether every bar was met.
    """
    folder, repeats = prepare_run(out, repeats, 1 if quick else 3)
    count = 120 if quick else 1000
    n = queries if queries is not None else (4 if quick else 30)
    prisms, lots = city_prisms(count, seed)
    flat = Environment([p.footprint for p in prisms], clearance=CLEARANCE)
    env = Environment3D(prisms, band=BAND, clearance=CLEARANCE)
    jobs = _queries(lots, n, seed)
    progress = Progress(n * len(LABELS), stream)
    rows: list[dict] = []
    first: dict[str, float] = {}
    for q, (s, g) in enumerate(jobs):
        for label in LABELS:
            progress.step(f"query {q}, {label}")
            rows.append(_measure(label, flat, env, s, g, repeats, first))
            rows[-1].update(query=q, start_x=s[0], start_y=s[1], start_z=s[2], goal_x=g[0],
                            goal_y=g[1], goal_z=g[2], repeats=repeats)
    header = provenance(benchmark="igpath bench threed", seed=seed, repeats=repeats,
                        quick=quick, prisms=count, lots=f"{lots}x{lots} of {LOT:g} m",
                        heights=",".join(f"{h:g}" for h in HEIGHTS),
                        clearance=f"{CLEARANCE:g} m horizontal and vertical",
                        band=f"{BAND[0]:g}-{BAND[1]:g} m")
    csv_path = folder / "threed.csv"
    write_csv(csv_path, header, rows, THREED_COLUMNS)
    text, ok = summary(rows, header)
    write_atomic(folder / "threed.md", text + "\n")
    return csv_path, ok


def _measure(label: str, flat: Environment, env: Environment3D, s: np.ndarray, g: np.ndarray,
             repeats: int, first: dict[str, float]) -> dict:
    seconds = []
    res = None
    for _ in range(repeats + (0 if label in first else 1)):
        t0 = time.perf_counter()
        if label.startswith("2d-"):
            r = flat.plan(s[:2], g[:2], label[3:])
        else:
            r = env.plan(s, g, "layered" if label == "layered" else label.split("-")[1])
        took = time.perf_counter() - t0
        if label not in first:
            first[label] = took  # builds the method's graphs: kept apart from the median
            continue
        seconds.append(took)
        res = res or r
    assert res is not None
    needed = max(0.0, g[2] - s[2])
    over = res.success and not label.startswith("2d-") and res.climb > needed + 1e-9
    cost = res.cost
    if label.startswith("2d-") and res.success:  # the same flight with the ends' altitudes
        cost = res.length + abs(g[2] - s[2])
    return {"label": label, "status": res.status.value, "cost": cost, "length": res.length,
            "climb": res.climb, "descent": res.descent, "climbs_over": int(over),
            "median_query_s": statistics.median(seconds), "first_query_s": first[label],
            "message": res.message}


def summary(rows: Sequence[dict], header: dict[str, str]) -> tuple[str, bool]:
    """Return the Markdown summary of a run and whether every bar was met."""
    by = {lab: [r for r in rows if r["label"] == lab] for lab in LABELS}
    med = {lab: statistics.median(float(r["median_query_s"]) for r in rs) * 1e3
           for lab, rs in by.items() if rs}
    lines = ["# igpath bench threed", "", f"`{header.get('command', 'igpath bench threed')}`",
             "",
             f"igpath {header['igpath']}, shapely {header['shapely']}, python "
             f"{header['python']}, {header['processor']}, {header['cpus']} cpus; revision "
             f"{header['revision']}; seed {header['seed']}, {header['prisms']} prisms "
             f"({header['lots']}), {len(by['layered'])} queries, {header['repeats']} repeats",
             "", "| method | success | median ms | p90 ms | x 2-D igp | first query s |",
             "|---|---|---|---|---|---|"]
    for lab, rs in by.items():
        times = sorted(float(r["median_query_s"]) * 1e3 for r in rs)
        p90 = times[min(len(times) - 1, int(0.9 * len(times)))]
        ok = sum(r["status"] == "success" for r in rs)
        lines.append(f"| {lab} | {ok}/{len(rs)} | {med[lab]:.3g} | {p90:.3g} | "
                     f"{med[lab] / med['2d-igp']:.2f} | {float(rs[0]['first_query_s']):.3g} |")
    layered, single = by["layered"], by["single-visgraph"]
    over = sum(int(r["climbs_over"]) for r in layered)
    pairs = [(float(a["cost"]), float(b["cost"])) for a, b in zip(layered, single, strict=True)
             if a["status"] == b["status"] == "success"]
    flat = [(float(a["cost"]), float(b["cost"])) for a, b in zip(layered, by["2d-visgraph"],
                                                                   strict=True)
            if a["status"] == b["status"] == "success"]
    lines += ["", f"Climbing over wins in {over} of {len(layered)} queries (the layered route "
                  "climbs higher than its ends need).",
              f"Layered cost / single-level (visgraph) cost: median "
              f"{statistics.median(a / b for a, b in pairs):.4f}, min "
              f"{min(a / b for a, b in pairs):.4f}.",
              f"Layered cost / 2-D shortest route (plus the ends' altitude change): median "
              f"{statistics.median(a / b for a, b in flat):.4f}, min "
              f"{min(a / b for a, b in flat):.4f}.", ""]
    bars = [("every 3-D query succeeds",
             all(r["status"] == "success" for lab in LABELS[2:] for r in by[lab])),
            ("layered cost <= single-level (visgraph) cost on every query",
             len(pairs) == len(layered) and all(a <= b * (1 + 1e-9) for a, b in pairs)),
            (f"single-igp median <= {SINGLE_LEVEL_FACTOR:g} x 2d-igp median",
             med["single-igp"] <= SINGLE_LEVEL_FACTOR * med["2d-igp"])]
    lines += [f"- bar: {name}: {'met' if met else 'MISSED'}" for name, met in bars]
    return "\n".join(lines), all(met for _, met in bars)
