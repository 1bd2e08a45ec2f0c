"""An independent path check for the planner tests: Shapely only, nothing from igpath."""

from __future__ import annotations

import math

import numpy as np
import shapely

#: A leg may graze a hull's interior by this much (relative to the map's size) and no more.
INTERIOR_TOLERANCE = 1e-9


def hulls_of(raw_obstacles):
    """The convex cover of each raw obstacle, straight from Shapely."""
    return [o.convex_hull if isinstance(o, shapely.Geometry)
            else shapely.MultiPoint(np.asarray(o, float)).convex_hull for o in raw_obstacles]


def assert_valid_path(res, start, goal, raw_obstacles, clearance, *, scale=100.0, merged=False):
    """Check a SUCCESS result: ends exact, length right, no leg in a hull, clearance kept.

    ``clearance`` is what must hold (α in inflate mode, 0 otherwise). ``merged`` says the
    obstacles may touch (then the reported clearance is to their merged hulls).
    """
    path = res.path
    assert path.ndim == 2 and path.shape[1] == 2 and len(path) >= 2
    assert np.all(np.isfinite(path))
    assert np.array_equal(path[0], np.asarray(start, float))
    assert np.array_equal(path[-1], np.asarray(goal, float))
    legs = np.diff(path, axis=0)
    assert math.isclose(res.length, float(np.hypot(legs[:, 0], legs[:, 1]).sum()), rel_tol=1e-12)
    hulls = hulls_of(raw_obstacles)
    cores = [h.buffer(-INTERIOR_TOLERANCE * scale) for h in hulls]
    # Legs leaving (reaching) an end point that lies in a clearance margin keep less than the
    # clearance; only when the end point really lies within it (or in a merged cover).
    head = res.stats.get("margin_legs_start", 0)
    tail = res.stats.get("margin_legs_goal", 0)
    for role, end in (("start", start), ("goal", goal)):
        if f"reduced_clearance_{role}" in res.stats:
            near = min((h.distance(shapely.Point(end)) for h in hulls), default=math.inf)
            assert merged or near < 1.09 * clearance, f"{role} excused, {near} from obstacles"
    excused = set(range(head)) | set(range(len(path) - 1 - tail, len(path) - 1))
    for i in range(len(path) - 1):
        leg = (shapely.LineString(path[i : i + 2]) if not np.array_equal(path[i], path[i + 1])
               else shapely.Point(path[i]))
        for k, core in enumerate(cores):
            assert not core.intersects(leg), f"leg {i} enters obstacle {k}"
        if clearance > 0 and hulls and i not in excused:
            nearest = min(h.distance(leg) for h in hulls)
            assert nearest >= clearance * (1 - 1e-6), f"leg {i} is {nearest} from an obstacle"
    if hulls:
        moving = len(np.unique(path, axis=0)) > 1
        line = shapely.LineString(path) if moving else shapely.Point(start)
        true_clearance = min(h.distance(line) for h in hulls)
        if merged:  # measured to the hull of the merged group: never more than the truth
            assert res.min_clearance <= true_clearance * (1 + 1e-9) + 1e-12
        else:
            assert math.isclose(res.min_clearance, true_clearance, rel_tol=1e-9, abs_tol=1e-12)
