"""Writer ``.waypoints``: the ``QGC WPL 110`` text of Mission Planner and ArduPilot."""

from __future__ import annotations

import math
import os

from ..atomic import write_atomic
from ..mission import MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL, GeoMission, mission_items
from ..registry import register_writer
from ..results import PlanOutput

__all__ = ["waypoints_text", "write_waypoints"]


def waypoints_text(mission: GeoMission) -> str:
    """Return the mission as ``QGC WPL 110`` text.

    Each row has 12 tab-separated columns: index, current, frame, command, param1–4,
    latitude, longitude, altitude, autocontinue. Row 0 is home (the start, frame 0, at
    ``home_altitude`` above sea level); the others are
    :func:`~igpath.io.mission.mission_items`, the same items as the ``.plan`` (a NaN yaw is
    written as 0).

    Parameters
    ----------
    mission : GeoMission
        The mission.

    Returns
    -------
    str
        The file's content.
    """
    home = mission.home
    rows = [(0, 1, MAV_FRAME_GLOBAL, MAV_CMD_NAV_WAYPOINT,
             (0.0, 0.0, 0.0, 0.0, float(home[1]), float(home[0]), mission.home_altitude))]
    for seq, item in enumerate(mission_items(mission), start=1):
        rows.append((seq, 0, item.frame, item.command,
                     tuple(0.0 if math.isnan(v) else v for v in item.params)))
    lines = ["QGC WPL 110"]
    for seq, current, frame, command, p in rows:
        cells = [str(seq), str(current), str(frame), str(command)]
        cells += [f"{v:.8f}" for v in p[:4]]
        cells += [f"{p[4]:.10f}", f"{p[5]:.10f}", f"{p[6]:.6f}", "1"]
        lines.append("\t".join(cells))
    return "\n".join(lines) + "\n"


@register_writer(".waypoints", geographic=True, description="QGC WPL 110 mission")
def write_waypoints(path: str | os.PathLike[str], output: PlanOutput) -> None:
    """Write a ``QGC WPL 110`` ``.waypoints`` file (see :func:`waypoints_text`)."""
    write_atomic(path, waypoints_text(output.mission(path)))
