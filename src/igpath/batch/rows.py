"""One result row per query: what a batch writes, and how a plan result becomes one."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..planning.base import PlanResult, PlanStatus

__all__ = ["BatchRow", "ROW_COLUMNS", "INVALID", "ERROR", "ROW_STATUSES", "row_from_result",
           "failed_row"]

#: The status of a query refused before planning (a start inside an obstacle, say).
INVALID = "invalid"
#: The status of a query whose planner raised something unexpected (a bug, reported as a row).
ERROR = "error"
#: Every status a row may have.
ROW_STATUSES = tuple(s.value for s in PlanStatus) + (INVALID, ERROR)

#: The columns of every results file, in order.
ROW_COLUMNS = ("id", "status", "length", "cost", "waypoints", "seconds", "message", "path")


@dataclass(frozen=True)
class BatchRow:
    """The outcome of one batch query.

    Attributes
    ----------
    id : str
        The query's id.
    status : str
        A :class:`~igpath.PlanStatus` value, ``"invalid"`` (the query was refused: the
        message says why) or ``"error"`` (the planner raised; the message names the error).
    length : float
        The path length (metres for geographic scenarios); ``inf`` unless success.
    cost : float
        The path's cost (its length, unless the planner reports a cost); ``inf`` unless
        success.
    waypoints : int
        Number of waypoints (0 unless success).
    seconds : float
        Time the query took in the worker (the whole ``plan`` call).
    message : str
        Why it failed, or the planner's note; one line.
    path : numpy.ndarray
        The waypoints, shape (N, 2) or (N, 3); (lon, lat) for geographic scenarios.
    """

    id: str
    status: str
    length: float
    cost: float
    waypoints: int
    seconds: float
    message: str
    path: np.ndarray

    @property
    def success(self) -> bool:
        """True when the status is success."""
        return self.status == PlanStatus.SUCCESS.value


def _one_line(text: str) -> str:
    # Each row is one physical line of a CSV or GeoJSON results file (so a resume can tell
    # complete rows from a torn last line).
    return " ".join(str(text).split())


def row_from_result(qid: str, result: PlanResult, seconds: float,
                    path: np.ndarray | None = None) -> BatchRow:
    """Return the row for a plan result.

    Parameters
    ----------
    qid : str
        The query's id.
    result : PlanResult
        What ``plan`` returned.
    seconds : float
        Time the call took.
    path : numpy.ndarray, optional
        The path to record instead of ``result.path`` (the lon/lat route of a geographic plan).

    Returns
    -------
    BatchRow
    """
    path = result.path if path is None else path
    cost = getattr(result, "cost", result.length)  # a planner with costs (3-D) reports one
    ok = result.status is PlanStatus.SUCCESS
    return BatchRow(qid, result.status.value, float(result.length),
                    float(cost) if cost is not None else math.inf,
                    len(path) if ok else 0, float(seconds), _one_line(result.message),
                    np.asarray(path, dtype=np.float64) if ok else np.empty((0, 2)))


def failed_row(qid: str, status: str, message: str, seconds: float) -> BatchRow:
    """Return the row of a query that did not plan (``invalid`` or ``error``)."""
    return BatchRow(qid, status, math.inf, math.inf, 0, float(seconds), _one_line(message),
                    np.empty((0, 2)))
