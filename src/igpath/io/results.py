"""Output writers chosen by file suffix; the native one writes plan results as JSON."""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from ..planning.base import PlanResult
from .atomic import write_atomic

__all__ = [
    "PlanOutput",
    "WRITERS",
    "register_writer",
    "check_output_path",
    "write_output",
    "result_to_dict",
]


@dataclass
class PlanOutput:
    """Everything an output writer may need: the results and what they were planned on."""

    results: Sequence[PlanResult]
    goals: Sequence[np.ndarray]
    start: np.ndarray
    obstacles: Sequence[np.ndarray]
    extra: dict[str, Any] = field(default_factory=dict)


Writer = Callable[[str | os.PathLike[str], PlanOutput], None]

#: File suffix → writer.
WRITERS: dict[str, Writer] = {}


def register_writer(suffix: str) -> Callable[[Writer], Writer]:
    """Decorator: register a writer for files ending in ``suffix`` (e.g. ``".json"``)."""

    def deco(fn: Writer) -> Writer:
        WRITERS[suffix] = fn
        return fn

    return deco


def check_output_path(path: str | os.PathLike[str]) -> None:
    """Raise InvalidInputError unless ``path`` has a known suffix and an existing directory.

    Called for every output before any is written, so a bad last output never leaves the
    earlier ones written.

    Parameters
    ----------
    path : path-like
        Destination.
    """
    suffix = Path(path).suffix.lower()
    if suffix not in WRITERS:
        listed = ", ".join(sorted(WRITERS))
        raise InvalidInputError(f"{path}: unknown output suffix {suffix!r}; choose one of {listed}")
    parent = Path(path).parent
    if not parent.is_dir():
        raise InvalidInputError(f"{path}: directory {str(parent)!r} does not exist")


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
    check_output_path(path)
    WRITERS[Path(path).suffix.lower()](path, output)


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
        "results": [result_to_dict(r, g) for r, g in zip(output.results, output.goals, strict=True)],
    }
    write_atomic(path, json.dumps(data, indent=1) + "\n")
