"""Geographic planning: cost of projecting, preparing and planning, and the clearance kept.

Seeded random no-fly-zone fields (paper-like convex obstacles scaled to metres) are placed at
several sizes and latitudes, turned into lon/lat zones, and planned through
igpath.io.geoenv.GeoEnvironment. Printed: the projection's largest scale factor, the time to
prepare (project, hull, grow, index) and to plan, waypoints (and how many were added by
splitting long legs), and the geodesic clearance bound against the one asked for.

    python benchmarks/bench_geo.py [--reps 3] [--out results.json]
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time

import numpy as np

import igpath
from igpath.generate import random_obstacles
from igpath.io.geoenv import GeoEnvironment
from igpath.io.geojson import GeoScenario, NoFlyZone
from igpath.io.projection import LocalProjection

CASES = [  # (extent km, centre latitude, zones)
    (5, 51.5, 30), (50, 51.5, 60), (50, 0.0, 60), (200, 60.0, 80), (340, 60.0, 80),
]
CLEARANCE = 30.0
SEED = 11


def scenario(extent_km: float, lat: float, count: int, seed: int) -> GeoScenario:
    area = extent_km * 1000.0
    corner_a, corner_b = (0.03 * area, 0.03 * area), (0.97 * area, 0.97 * area)
    obstacles = random_obstacles(area, count, seed, gap=4 * CLEARANCE,
                                 keep_free=(corner_a, corner_b), free_radius=0.02 * area)
    proj = LocalProjection(10.0, lat)
    shift = np.array([area / 2, area / 2])
    zones = [NoFlyZone(i, [proj.inverse(o - shift)]) for i, o in enumerate(obstacles)]
    start, goal = (proj.inverse(np.array(p) - shift) for p in (corner_a, corner_b))
    return GeoScenario(zones, start, goal, 0, 1)


def run(reps: int) -> list[dict]:
    rows = []
    for extent, lat, count in CASES:
        sc = scenario(extent, lat, count, SEED)
        prep, plan = [], []
        for _ in range(reps):
            t0 = time.perf_counter()
            genv = GeoEnvironment(sc, CLEARANCE)
            t1 = time.perf_counter()
            res = genv.plan()
            t2 = time.perf_counter()
            prep.append(t1 - t0)
            plan.append(t2 - t1)
        raw = res.result.stats.get("seconds", float("nan"))
        rows.append({
            "extent_km": extent, "lat": lat, "zones": len(sc.zones),
            "scale_minus_1": genv.scale - 1,
            "prepare_ms": statistics.median(prep) * 1e3, "plan_ms": statistics.median(plan) * 1e3,
            "planner_ms": raw * 1e3, "status": res.result.status.value,
            "length_km": res.result.length / 1e3 if res.success else None,
            "waypoints": len(res.lonlat), "clearance_bound_m": res.clearance_m,
        })
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reps", type=int, default=3)
    parser.add_argument("--out", help="write the raw results as JSON")
    args = parser.parse_args()
    rows = run(args.reps)
    print(f"igpath {igpath.__version__}, python {platform.python_version()}, seed {SEED}, "
          f"clearance {CLEARANCE:g} m, median of {args.reps}")
    print(f"{'extent':>7} {'lat':>5} {'zones':>5} {'k-1':>9} {'prepare':>9} {'plan':>9} "
          f"{'status':>8} {'length':>9} {'wps':>4} {'clear>=':>8}")
    for r in rows:
        length = f"{r['length_km']:.2f} km" if r["length_km"] is not None else "-"
        print(f"{r['extent_km']:>4} km {r['lat']:>5.1f} {r['zones']:>5} {r['scale_minus_1']:>9.2e} "
              f"{r['prepare_ms']:>6.1f} ms {r['plan_ms']:>6.1f} ms {r['status']:>8} {length:>9} "
              f"{r['waypoints']:>4} {r['clearance_bound_m']:>6.2f} m")
    if args.out:
        meta = {"igpath": igpath.__version__, "python": platform.python_version(),
                "host": platform.node(), "seed": SEED, "reps": args.reps}
        with open(args.out, "w", encoding="utf-8") as fh:
            json.dump({"meta": meta, "rows": rows}, fh, indent=1)


if __name__ == "__main__":
    main()
