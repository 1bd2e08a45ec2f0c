"""Writer ``.plan``: a QGroundControl plan (the mission, the zones as exclusion geofences)."""

from __future__ import annotations

import json
import math
import os
from typing import Any

from ..atomic import write_atomic
from ..mission import GeoMission, mission_items
from ..registry import register_writer
from ..results import PlanOutput

__all__ = ["plan_document", "write_plan"]

_MAV_TYPE_QUADROTOR = 2
_MAV_AUTOPILOT_GENERIC = 0
_ALTITUDE_MODE_RELATIVE = 1


def plan_document(mission: GeoMission) -> dict[str, Any]:
    """Return the QGroundControl ``.plan`` document (JSON-ready).

    Parameters
    ----------
    mission : GeoMission
        The mission.

    Returns
    -------
    dict
        ``fileType "Plan"``; ``mission.items``: the :func:`~igpath.io.mission.mission_items`
        as ``SimpleItem`` entries (a NaN param written as null; the items that fly to a place
        carry ``Altitude`` and ``AltitudeMode`` 1, relative to home);
        ``plannedHomePosition`` at the start; ``geoFence``: each fenced zone
        (:meth:`~igpath.io.mission.GeoMission.fenced_zones`) as exclusion polygons (one per
        part, [lat, lon]) or an exclusion circle; no rally points.
    """
    items = []
    for seq, item in enumerate(mission_items(mission), start=1):
        params = [None if math.isnan(p) else p for p in item.params]
        entry: dict[str, Any] = {"autoContinue": True, "command": item.command,
                                 "doJumpId": seq, "frame": item.frame, "params": params,
                                 "type": "SimpleItem"}
        if item.has_position:
            entry.update({"AMSLAltAboveTerrain": None, "Altitude": item.params[6],
                          "AltitudeMode": _ALTITUDE_MODE_RELATIVE})
        items.append(dict(sorted(entry.items())))
    polygons, circles = [], []
    for zone in mission.fenced_zones():
        if zone.circle is not None:
            lon, lat, radius = zone.circle
            circles.append({"circle": {"center": [lat, lon], "radius": radius},
                            "inclusion": False, "version": 1})
        else:
            polygons += [{"inclusion": False, "polygon": ring[:, ::-1].tolist(), "version": 1}
                         for ring in zone.rings]
    home = mission.home
    speed = mission.speed
    return {
        "fileType": "Plan",
        "geoFence": {"circles": circles, "polygons": polygons, "version": 2},
        "groundStation": "QGroundControl",
        "mission": {
            "cruiseSpeed": speed if speed is not None else 15.0,
            "firmwareType": _MAV_AUTOPILOT_GENERIC,
            "globalPlanAltitudeMode": _ALTITUDE_MODE_RELATIVE,
            "hoverSpeed": speed if speed is not None else 5.0,
            "items": items,
            "plannedHomePosition": [float(home[1]), float(home[0]), float(mission.home_altitude)],
            "vehicleType": _MAV_TYPE_QUADROTOR,
            "version": 2,
        },
        "rallyPoints": {"points": [], "version": 2},
        "version": 1,
    }


@register_writer(".plan", geographic=True, description="QGroundControl mission plan")
def write_plan(path: str | os.PathLike[str], output: PlanOutput) -> None:
    """Write a QGroundControl ``.plan`` file (see :func:`plan_document`)."""
    text = json.dumps(plan_document(output.mission(path)), indent=4, allow_nan=False)
    write_atomic(path, text + "\n")
