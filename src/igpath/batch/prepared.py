"""A recipe built in a worker: its environment prepared once, answering chunks of queries.

One prepared recipe per worker process, found by the recipe's key (a pool initializer or the
first Dask task on a worker builds it; later chunks reuse it).
"""

from __future__ import annotations

import threading
import time
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InvalidInputError
from .georecipe import GeoQueries, GeoRecipe
from .queries import QueryChunk
from .recipe import PlaneRecipe, SpaceRecipe
from .rows import ERROR, INVALID, BatchRow, failed_row, row_from_result

if TYPE_CHECKING:
    from ..environment import Environment
    from ..threed.front import Environment3D

__all__ = ["Prepared", "prepared_for", "plan_chunk", "Recipe"]


#: Whatever a worker builds a batch's planner from.
Recipe = PlaneRecipe | SpaceRecipe | GeoRecipe


class Prepared:
    """A recipe built in this process: answers chunks of queries as rows.

    Parameters
    ----------
    recipe : PlaneRecipe, SpaceRecipe or GeoRecipe
        What was built.
    env : Environment, Environment3D or None
        The environment (None for a geographic recipe: see :class:`GeoQueries`).
    """

    def __init__(self, recipe: Recipe,
                 env: Environment | Environment3D | None) -> None:
        self.recipe = recipe
        self.env = env
        self._kwargs = recipe.settings.plan_kwargs()
        self._geo = GeoQueries(recipe) if isinstance(recipe, GeoRecipe) else None
        # Planners keep per-query scratch state (Polyanya's pools, caches): a Dask worker
        # running tasks in several threads takes turns on one prepared recipe.
        self._lock = threading.Lock()
        if env is not None:
            self._prepare_planner(env)

    @classmethod
    def build(cls, recipe: Recipe) -> Prepared:
        """Build ``recipe`` in this process (a geographic one prepares on its first query)."""
        return cls(recipe, None if isinstance(recipe, GeoRecipe) else recipe.environment())

    def _prepare_planner(self, env: Environment) -> None:
        """Prepare the method's planner now, once, rather than on the first query."""
        from ..errors import PlanningFailure

        settings = self.recipe.settings
        model = {"model": settings.model} if settings.model is not None else {}
        if isinstance(self.recipe, SpaceRecipe):
            return  # a 3-D environment builds each level's planner on first use
        try:
            env.planner(settings.method, **model, **dict(settings.options))
        except (PlanningFailure, InvalidInputError):
            pass  # every query reports it as its row, exactly as env.plan does

    def plan(self, qid: str, start: np.ndarray, goal: np.ndarray) -> BatchRow:
        """Plan one query; every failure, even an unexpected one, becomes a row."""
        t0 = time.perf_counter()
        try:
            if self.env is not None:
                res = self.env.plan(start, goal, self.recipe.settings.method, **self._kwargs)
                return row_from_result(qid, res, time.perf_counter() - t0)
            assert self._geo is not None
            return self._geo.plan(qid, start, goal, t0)
        except InvalidInputError as exc:
            return failed_row(qid, INVALID, str(exc), time.perf_counter() - t0)
        except Exception as exc:  # noqa: BLE001 - a batch reports a planner's bug as a row
            return failed_row(qid, ERROR, f"{type(exc).__name__}: {exc}",
                              time.perf_counter() - t0)

    def plan_chunk(self, chunk: QueryChunk) -> list[BatchRow]:
        """Plan every query of a chunk, in order (one chunk at a time per prepared recipe)."""
        d = chunk.dim
        with self._lock:
            return [self.plan(qid, row[:d], row[d:])
                    for qid, row in zip(chunk.ids, chunk.coords, strict=True)]


_PREPARED: dict[str, Prepared] = {}
_BUILDING = threading.Lock()


def prepared_for(recipe: Recipe) -> Prepared:
    """Return this process's prepared planner for ``recipe``, building it on first use."""
    with _BUILDING:  # threads of one worker build a recipe once, not once each
        found = _PREPARED.get(recipe.key)
        if found is None:
            _PREPARED.clear()  # one batch at a time per worker: drop the previous one
            found = _PREPARED[recipe.key] = Prepared.build(recipe)
    return found


def plan_chunk(recipe: Recipe, chunk: QueryChunk,
               encoding: str | None = None) -> tuple[list[str], list[str], Any]:
    """Plan a chunk in this process; return its ids, statuses and rows (or encoded rows).

    Parameters
    ----------
    recipe : PlaneRecipe, SpaceRecipe or GeoRecipe
        The batch's recipe (built here once, then reused).
    chunk : QueryChunk
        The queries.
    encoding : str, optional
        A results-file suffix (``.csv``, ...): encode the rows for that file here, in the
        worker, so the process writing the file only writes. None: return the rows.

    Returns
    -------
    ids, statuses : list of str
    payload : list of BatchRow, or the encoded rows
    """
    rows = prepared_for(recipe).plan_chunk(chunk)
    ids = [r.id for r in rows]
    statuses = [r.status for r in rows]
    if encoding is None:
        return ids, statuses, rows
    from .results import encoder_for

    return ids, statuses, encoder_for(encoding)(rows)
