"""``igpath bench geo``: geographic planning — projecting, preparing, planning, clearance kept.

Seeded random no-fly-zone fields (paper-like convex obstacles scaled to metres) at several
sizes (5 to 340 km across) and latitudes are turned into lon/lat zones and planned corner to
corner through :class:`igpath.io.geoenv.GeoEnvironment` with a 30 m clearance. Per case: the
projection's largest scale factor, the time to prepare (project, hull, grow, index) and to plan
(median of the repeats), the waypoints, and the geodesic clearance bound the result reports.
Bars: every case SUCCESS, and the clearance bound of every route at least the 30 m asked for.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from ..generate import random_obstacles
from ..io.geoenv import GeoEnvironment
from ..io.geojson import GeoScenario, NoFlyZone
from ..io.projection import LocalProjection
from .records import Progress, prepare_run, provenance
from .report import Bar, bar_limits, write_report

__all__ = ["run_geo", "geo_scenario", "BARS", "CASES"]

#: (extent km, centre latitude, zones).
CASES = ((5, 51.5, 30), (50, 51.5, 60), (50, 0.0, 60), (200, 60.0, 80), (340, 60.0, 80))
QUICK_CASES = ((5, 51.5, 30), (50, 0.0, 60))
CLEARANCE = 30.0
BARS = {"success_pct": 100.0, "clearance_margin_m": 0.0}


def geo_scenario(extent_km: float, lat: float, count: int, seed: int) -> GeoScenario:
    """Make a seeded field of ``count`` zones ``extent_km`` across, centred at (10, ``lat``).

    Parameters
    ----------
    extent_km : float
        Side of the field.
    lat : float
        Latitude of its centre.
    count : int
        Zones wanted.
    seed : int
        Seed of the obstacles.

    Returns
    -------
    GeoScenario
        The zones, with start and goal near opposite corners.
    """
    area = extent_km * 1000.0
    corner_a, corner_b = (0.03 * area, 0.03 * area), (0.97 * area, 0.97 * area)
    obstacles = random_obstacles(area, count, seed, gap=4 * CLEARANCE,
                                 keep_free=(corner_a, corner_b), free_radius=0.02 * area)
    proj = LocalProjection(10.0, lat)
    shift = np.array([area / 2, area / 2])
    zones = [NoFlyZone(i, [proj.inverse(o - shift)]) for i, o in enumerate(obstacles)]
    start, goal = (proj.inverse(np.array(p) - shift) for p in (corner_a, corner_b))
    return GeoScenario(zones, start, goal, 0, 1)


def _case(extent: float, lat: float, count: int, seed: int, repeats: int) -> dict[str, Any]:
    sc = geo_scenario(extent, lat, count, seed)
    prep, plan = [], []
    genv = res = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        genv = GeoEnvironment(sc, CLEARANCE)
        t1 = time.perf_counter()
        res = genv.plan()
        prep.append(t1 - t0)
        plan.append(time.perf_counter() - t1)
    assert genv is not None and res is not None
    return {"extent_km": extent, "lat": lat, "zones": len(sc.zones),
            "scale_minus_1": genv.scale - 1,
            "prepare_ms": 1e3 * statistics.median(prep), "plan_ms": 1e3 * statistics.median(plan),
            "planner_ms": 1e3 * float(res.result.stats.get("seconds", math.nan)),
            "status": res.result.status.value,
            "length_km": res.result.length / 1e3 if res.success else None,
            "waypoints": len(res.lonlat),
            "clearance_bound_m": res.clearance_m if res.success else None}


def run_geo(out: str | Path, *, quick: bool = False, seed: int = 11,
            repeats: int | None = None, bars: Sequence[str] | None = None,
            stream: TextIO | None = None) -> int:
    """Run the cases; write ``geo.json`` and ``summary-geo.md`` into ``out``.

    Parameters
    ----------
    out : path-like
        Output folder (created).
    quick : bool
        Two small cases, no repeats (seconds).
    seed : int
        Seed of the zone fields.
    repeats : int, optional
        Repeats per case, medians kept (default 3; 1 quick).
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
    folder, repeats = prepare_run(out, repeats, 1 if quick else 3)
    cases = QUICK_CASES if quick else CASES
    progress = Progress(len(cases), stream)
    rows = []
    for extent, lat, count in cases:
        rows.append(_case(extent, lat, count, seed, repeats))
        progress.step(f"{extent} km at latitude {lat:g}")
    header = provenance(benchmark="igpath bench geo", seed=seed, repeats=repeats, quick=quick,
                        clearance_m=f"{CLEARANCE:g}")
    ok = [r for r in rows if r["status"] == "success"]
    margins = [r["clearance_bound_m"] - CLEARANCE for r in ok]
    judged = [Bar("success_pct", "routes planned (SUCCESS)", 100.0 * len(ok) / len(rows),
                  limits["success_pct"], at_most=False, unit="%"),
              Bar("clearance_margin_m", "smallest geodesic clearance bound minus the 30 m asked",
                  min(margins) if margins else math.nan, limits["clearance_margin_m"],
                  at_most=False, unit="m")]
    return write_report(folder, "geo", header, rows, judged,
                        "Geographic planning: lon/lat zone fields from 5 to 340 km",
                        _summary(rows, repeats))


def _summary(rows: Sequence[dict], repeats: int) -> str:
    out = [f"Clearance {CLEARANCE:g} m, median of {repeats}; k − 1 is the projection's largest "
           "stretch, which igpath adds to the clearance.", "",
           "| extent | latitude | zones | k − 1 | prepare ms | plan ms | status | length | "
           "waypoints | clearance ≥ |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        length = f"{r['length_km']:.2f} km" if r["length_km"] is not None else "–"
        bound = (f"{r['clearance_bound_m']:.2f} m" if r["clearance_bound_m"] is not None
                 else "–")
        out.append(f"| {r['extent_km']} km | {r['lat']:g} | {r['zones']} | "
                   f"{r['scale_minus_1']:.2e} | {r['prepare_ms']:.1f} | {r['plan_ms']:.1f} | "
                   f"{r['status']} | {length} | {r['waypoints']} | {bound} |")
    return "\n".join(out)
