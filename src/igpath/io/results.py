"""What an output writer is given: the plan results and what they were planned on."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..planning.base import PlanResult

if TYPE_CHECKING:  # mission imports nothing from here
    from .mission import GeoMission

__all__ = ["PlanOutput", "result_to_dict"]


@dataclass
class PlanOutput:
    """Everything an output writer may need: the results and what they were planned on.

    ``geo`` is set for a geographic scenario: the route in lon/lat, the zones and the mission
    settings the mission and map writers (``.plan``, ``.waypoints``, ``.html``...) need.
    ``extra`` holds JSON-ready facts for the ``.json`` results (the projection, ...).
    """

    results: Sequence[PlanResult]
    goals: Sequence[np.ndarray]
    start: np.ndarray
    obstacles: Sequence[np.ndarray]
    extra: dict[str, Any] = field(default_factory=dict)
    geo: GeoMission | None = None

    def mission(self, path: Any = "output") -> GeoMission:
        """Return ``geo``, or raise naming ``path`` when the plan is not geographic."""
        if self.geo is None:
            from ..errors import InvalidInputError

            raise InvalidInputError(f"{path}: this format needs a geographic scenario "
                                    "(a .geojson input)")
        return self.geo


def _finite_or_none(x: float) -> float | None:
    return x if math.isfinite(x) else None


def result_to_dict(result: PlanResult, goal: np.ndarray) -> dict[str, Any]:
    """Return one result as JSON-ready data."""
    data: dict[str, Any] = {
        "goal": np.asarray(goal).tolist(),
        "status": result.status.value,
        "method": result.method,
        "length": _finite_or_none(result.length),
        "min_clearance": _finite_or_none(result.min_clearance),
        "seconds": result.stats.get("seconds"),
        "message": result.message,
        "path": result.path.tolist(),
    }
    if result.optimal_length is not None:
        data["optimal_length"] = _finite_or_none(result.optimal_length)
    return data
