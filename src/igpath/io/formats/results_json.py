"""Writer ``.json``: the plan results, one entry per goal (and lon/lat for a geographic plan)."""

from __future__ import annotations

import json
import os
from typing import Any

from ..atomic import write_atomic
from ..registry import register_writer
from ..results import PlanOutput, result_to_dict

__all__ = ["results_document", "write_results_json"]


def results_document(output: PlanOutput) -> dict[str, Any]:
    """Return the results as JSON-ready data.

    For a geographic plan the route is also given in lon/lat (``path_lonlat``, with the
    altitude above home as a third value), with ``start_lonlat``, ``goal_lonlat`` and the
    ``extra`` facts (the local projection).

    Parameters
    ----------
    output : PlanOutput
        What was planned.

    Returns
    -------
    dict
    """
    data: dict[str, Any] = {
        "start": output.start.tolist(),
        "results": [
            result_to_dict(r, g) for r, g in zip(output.results, output.goals, strict=True)
        ],
    }
    geo = output.geo
    if geo is not None:
        data["start_lonlat"] = geo.route[0].tolist()
        data["goal_lonlat"] = geo.route[-1].tolist()
        for entry in data["results"]:
            entry["path_lonlat"] = geo.route3d.tolist() if entry["status"] == "success" else []
    data.update(output.extra)
    return data


@register_writer(".json", description="plan results (JSON)")
def write_results_json(path: str | os.PathLike[str], output: PlanOutput) -> None:
    """Write the plan results as JSON (see :func:`results_document`)."""
    write_atomic(path, json.dumps(results_document(output), indent=1) + "\n")
