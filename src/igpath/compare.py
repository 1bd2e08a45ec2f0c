"""How far from the shortest possible: plan with several methods, measure each against the optimum.

The reference is the first registered planner whose capabilities say it is exact in the
obstacle model (``visgraph``): it finds the exact shortest path among the same obstacles
every other method sees, so ``length / optimal_length`` is a method's optimality gap (1.0 is
optimal).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from .environment import Environment, resolve_model
from .errors import InvalidInputError
from .options import DEFAULT_CLEARANCE, ObstacleModel, QueryOptions, Safety
from .planning.base import PlanResult, PlanStatus, optimal_length_of
from .planning.registry import exact_methods

__all__ = ["compare", "ratio_summary"]


def compare(
    start: Any,
    goal: Any,
    obstacles: Iterable[Any] | Environment = (),
    methods: Sequence[str] = ("igp", "traditional"),
    *,
    clearance: float = DEFAULT_CLEARANCE,
    safety: str | Safety = Safety.INFLATE,
    bounds: Sequence[float] | None = None,
    model: str | ObstacleModel = ObstacleModel.HULL,
    time_limit: float | None = None,
) -> dict[str, PlanResult]:
    """Plan one query with each method and report its length relative to the optimum.

    Parameters
    ----------
    start, goal : array_like
        (x, y) points.
    obstacles : iterable or Environment
        The obstacles (as :class:`Environment` takes them), or a prepared environment (then
        ``clearance``, ``safety`` and ``bounds`` are the environment's).
    methods : sequence of str
        The methods to measure.
    clearance, safety, bounds
        As for :class:`Environment`, when ``obstacles`` is not one.
    model : {"hull", "polygon"}
        The obstacle model of the optimum (and of the methods).
    time_limit : float, optional
        Seconds allowed per method.

    Returns
    -------
    dict of str to PlanResult
        One result per method, in order, plus the exact reference's (``"visgraph"``, the
        optimum itself) last; every
        result has ``optimal_length`` set (``inf`` when no path exists, None when the exact
        planner did not finish), so ``result.ratio_to_optimal`` is its gap.

    Examples
    --------
    >>> import igpath
    >>> box = [(4, -1), (6, -1), (6, 1), (4, 1)]
    >>> out = igpath.compare((0, 0), (10, 0.5), [box], clearance=0)
    >>> round(out["igp"].ratio_to_optimal, 6), round(out["visgraph"].length, 4)
    (1.0, 10.1542)
    """
    env = obstacles if isinstance(obstacles, Environment) else Environment(
        obstacles, clearance=clearance, safety=safety, bounds=bounds)
    chosen = resolve_model(model)
    time_limit = QueryOptions(time_limit=time_limit).time_limit
    references = exact_methods(chosen)
    if not references:
        raise InvalidInputError(f"model: no exact planner supports {chosen.value!r}")
    for reference in references:  # the next where one cannot be prepared (too big)
        exact = env.plan(start, goal, reference, model=chosen, time_limit=time_limit)
        if exact.status is not PlanStatus.FAILED:
            break
    optimal = optimal_length_of(exact)
    out: dict[str, PlanResult] = {}
    for method in methods:
        if method == reference:
            continue
        res = env.plan(start, goal, method, model=chosen, time_limit=time_limit)
        out[method] = dataclasses.replace(res, optimal_length=optimal)
    out[reference] = dataclasses.replace(exact, optimal_length=optimal)
    return out


def ratio_summary(ratios: Iterable[float]) -> dict[str, float]:
    """Summarise length ratios to the optimum: count, median, 95th percentile, max.

    Parameters
    ----------
    ratios : iterable of float
        ``length / optimal_length`` per query (non-finite values are dropped).

    Returns
    -------
    dict
        ``n``, ``median``, ``p95``, ``max`` (nan when there are none).

    Examples
    --------
    >>> ratio_summary([1.0, 1.0, 1.1, 1.2])["median"]
    1.05
    """
    arr = np.asarray([r for r in ratios if r is not None and math.isfinite(r)], dtype=float)
    if len(arr) == 0:
        return {"n": 0, "median": math.nan, "p95": math.nan, "max": math.nan}
    return {
        "n": len(arr),
        "median": float(np.median(arr)),
        "p95": float(np.percentile(arr, 95)),
        "max": float(arr.max()),
    }
