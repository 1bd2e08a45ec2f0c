"""The result of a geographic plan: the route in map metres and in lon/lat, with its bound."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..options import ObstacleModel
from ..planning.base import PlanResult, PlanStatus

__all__ = ["GeoPlanResult"]


@dataclass(frozen=True)
class GeoPlanResult:
    """A checked plan in both frames.

    Attributes
    ----------
    result : PlanResult
        The plan in the local frame (metres); its path includes any split waypoints.
    lonlat : numpy.ndarray
        The waypoints, (lon, lat) degrees, shape (N, 2); empty unless SUCCESS. The first and
        last are the start and goal exactly as given.
    clearance_m : float
        A lower bound on the geodesic clearance of the route to the nearest zone (metres).
    zone_clearance_m : list of float
        The same bound per zone (``inf`` with no path).
    model : ObstacleModel
        The obstacle model the zones were flown in.
    """

    result: PlanResult
    lonlat: np.ndarray
    clearance_m: float
    zone_clearance_m: list[float]
    model: ObstacleModel = ObstacleModel.HULL

    @property
    def success(self) -> bool:
        """True if a checked path was found."""
        return self.result.status is PlanStatus.SUCCESS
