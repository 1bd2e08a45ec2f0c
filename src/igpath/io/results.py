"""Output writers chosen by file suffix; the native one writes plan results as JSON."""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InvalidInputError
from ..planning.base import PlanResult
from .atomic import write_atomic

if TYPE_CHECKING:
    from .mission import GeoMission

__all__ = ["PlanOutput", "WRITERS", "register_writer", "write_output", "result_to_dict"]


@dataclass
class PlanOutput:
    """Everything an output writer may need: the results and what they were planned on.

    ``geo`` is set for a geographic (GeoJSON) scenario: the route in lon/lat, the zones and
    the mission settings the mission writers (``.plan``, ``.waypoints``, ...) need.
    """

    results: Sequence[PlanResult]
    goals: Sequence[np.ndarray]
    start: np.ndarray
    obstacles: Sequence[np.ndarray]
    extra: dict[str, Any] = field(default_factory=dict)
    geo: GeoMission | None = None


Writer = Callable[[str | os.PathLike[str], PlanOutput], None]

#: File suffix → writer.
WRITERS: dict[str, Writer] = {}


def register_writer(suffix: str) -> Callable[[Writer], Writer]:
    """Register the decorated function as the writer of files ending in ``suffix``."""

    def deco(fn: Writer) -> Writer:
        WRITERS[suffix] = fn
        return fn

    return deco


def write_output(path: str | os.PathLike[str], output: PlanOutput) -> None:
    """Write ``output`` in the format its suffix names.

    Parameters
    ----------
    path : path-like
        Destination; its suffix picks the writer.
    output : PlanOutput
        What to write.

    Raises
    ------
    InvalidInputError
        If no writer is registered for the suffix.
    """
    suffix = Path(path).suffix.lower()
    if suffix not in WRITERS:
        listed = ", ".join(sorted(WRITERS))
        raise InvalidInputError(f"{path}: unknown output suffix {suffix!r}; choose one of {listed}")
    WRITERS[suffix](path, output)


def _finite_or_none(x: float) -> float | None:
    return x if math.isfinite(x) else None


def result_to_dict(result: PlanResult, goal: np.ndarray) -> dict[str, Any]:
    """Return one result as JSON-ready data."""
    data: dict[str, Any] = {
        "goal": goal.tolist(),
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


@register_writer(".json")
def write_results_json(path: str | os.PathLike[str], output: PlanOutput) -> None:
    """Write the plan results as JSON: one entry per goal."""
    data = {
        "start": output.start.tolist(),
        "results": [
            result_to_dict(r, g) for r, g in zip(output.results, output.goals, strict=True)
        ],
    }
    write_atomic(path, json.dumps(data, indent=1) + "\n")
