"""A planning problem as data: obstacles, start, goals, bounds and clearance, validated once."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .errors import InvalidInputError
from .geometry.coercion import as_point, as_vertices
from .options import WorkspaceOptions, convert_field
from .workspace import as_bounds

__all__ = ["Scenario"]

_KNOWN_KEYS = {"start", "goal", "goals", "obstacles", "bounds", "clearance", "name"}


@dataclass
class Scenario:
    """Obstacles with one start and one or more goals.

    Attributes
    ----------
    obstacles : list of numpy.ndarray
        Raw obstacle rings, shape (N, 2) each, as given (not yet convexified).
    start : numpy.ndarray
        Shape (2,).
    goals : list of numpy.ndarray
        One or more targets.
    bounds : tuple of 4 floats or None
        ``(xmin, ymin, xmax, ymax)``.
    clearance : float or None
        The scenario's safety threshold, if it names one.
    name : str
        A label.
    """

    obstacles: list[np.ndarray]
    start: np.ndarray
    goals: list[np.ndarray]
    bounds: tuple[float, float, float, float] | None = None
    clearance: float | None = None
    name: str = ""
    extra: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def from_dict(cls, data: Any) -> Scenario:
        """Validate a decoded JSON scenario.

        Parameters
        ----------
        data : dict
            ``{"start": [x, y], "goal": [x, y] | "goals": [[x, y], ...], "obstacles":
            [[[x, y], ...], ...], "bounds": [xmin, ymin, xmax, ymax], "clearance": a}``.

        Returns
        -------
        Scenario

        Raises
        ------
        InvalidInputError
            Naming the key (and obstacle or goal index) at fault.
        """
        if not isinstance(data, Mapping):
            raise InvalidInputError(f"scenario: expected a JSON object, got {type(data).__name__}")
        if "start" not in data:
            raise InvalidInputError("scenario: missing 'start'")
        start = as_point(data["start"], "start")
        if "goals" in data and "goal" in data:
            raise InvalidInputError("scenario: give either 'goal' or 'goals', not both")
        if "goals" in data:
            raw_goals = data["goals"]
            if not isinstance(raw_goals, list) or not raw_goals:
                raise InvalidInputError("goals: expected a non-empty list of [x, y] points")
            goals = [as_point(g, f"goal {i}") for i, g in enumerate(raw_goals)]
        elif "goal" in data:
            goals = [as_point(data["goal"], "goal")]
        else:
            raise InvalidInputError("scenario: missing 'goal' (or 'goals')")
        raw_obstacles = data.get("obstacles", [])
        if not isinstance(raw_obstacles, list):
            raise InvalidInputError("obstacles: expected a list of polygons")
        obstacles = [as_vertices(o, f"obstacle {i}") for i, o in enumerate(raw_obstacles)]
        bounds = None
        if data.get("bounds") is not None:
            if not isinstance(data["bounds"], list):
                raise InvalidInputError("bounds: expected [xmin, ymin, xmax, ymax]")
            bounds = as_bounds(data["bounds"])
        clearance = data.get("clearance")
        if clearance is not None:
            clearance = convert_field(WorkspaceOptions, "clearance", clearance)
        name = data.get("name", "")
        if not isinstance(name, str):
            raise InvalidInputError("name: expected a string")
        extra = {k: v for k, v in data.items() if k not in _KNOWN_KEYS}
        return cls(obstacles, start, goals, bounds, clearance, name, extra)

    def to_dict(self) -> dict[str, Any]:
        """Return the scenario as JSON-ready data (the inverse of :meth:`from_dict`)."""
        data: dict[str, Any] = {}
        if self.name:
            data["name"] = self.name
        data["start"] = self.start.tolist()
        if len(self.goals) == 1:
            data["goal"] = self.goals[0].tolist()
        else:
            data["goals"] = [g.tolist() for g in self.goals]
        if self.bounds is not None:
            data["bounds"] = list(self.bounds)
        if self.clearance is not None:
            data["clearance"] = self.clearance
        data["obstacles"] = [o.tolist() for o in self.obstacles]
        data.update(self.extra)
        return data
