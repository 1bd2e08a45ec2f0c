"""Plan many queries: ``plan_many`` (rows, in Python) and ``plan_to_file`` (a results file).

Both check everything first (the method, its options, every query), then hand chunks of
queries to a back-end — a local process pool by default, a Dask cluster with ``scheduler=``
— and take rows back in the order they finish.
"""

from __future__ import annotations

import math
import os
import signal
import threading
import time
from collections import Counter
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ..errors import InvalidInputError
from .georecipe import GeoRecipe, geo_recipe
from .prepared import Recipe
from .queries import QueryTable, as_query_table
from .recipe import PlaneRecipe, SpaceRecipe
from .rows import BatchRow
from .settings import PlanSettings

if TYPE_CHECKING:
    pass

__all__ = ["plan_many", "plan_to_file", "BatchSummary", "make_recipe", "make_backend"]

#: Largest chunk of queries sent to a worker at once (~0.1 s of igp queries on a small map:
#: fewer round trips to the writer, still a fine-grained Ctrl-C and progress bar).
MAX_CHUNK = 256


@dataclass
class BatchSummary:
    """What a batch to a file did.

    Attributes
    ----------
    total : int
        Queries in the table.
    skipped : int
        Queries whose id was already in the results file (``resume``).
    written : int
        Rows written by this run.
    statuses : collections.Counter
        Rows written per status.
    earlier : collections.Counter
        Rows per status that were already in the file (``resume``).
    seconds : float
        Wall time of this run.
    interrupted : bool
        True if the run was stopped (Ctrl-C) before the end; the file holds the rows done.
    """

    total: int
    skipped: int = 0
    written: int = 0
    statuses: Counter = field(default_factory=Counter)
    earlier: Counter = field(default_factory=Counter)
    seconds: float = 0.0
    interrupted: bool = False

    @property
    def rows_per_second(self) -> float:
        """Rows written per second of wall time."""
        return self.written / self.seconds if self.seconds > 0 else math.nan


def make_recipe(env: Any, method: str | None = None, *, model: str | None = None,
                time_limit: float | None = None, clearance: float | None = None,
                **options: Any) -> Recipe:
    """Check the plan settings against ``env`` and return the recipe workers build from.

    Parameters
    ----------
    env : Environment, Environment3D, GeoScenario or ZoneFile
        A planar environment, prisms in 3-D (queries from (x, y, z) to (x, y, z)),
        geographic no-fly zones, or a geozone file's zones (ED-269 / ED-318, read by
        :func:`igpath.airspace.read_zones`; queries with altitudes). Geographic input takes
        ``clearance`` in metres (default 0.5) and, for queries with altitudes, ``band``,
        ``vertical_clearance``, and for geozone files ``at``, ``authorised`` and
        ``home_amsl_m`` (see :func:`igpath.batch.georecipe.geo_recipe`).
    method : str, optional
        The planner; default what ``igpath plan`` flies for this input: ``"igp"`` in the
        plane and in 3-D, ``"polyanya"`` (the zones' exact shapes) for geographic zones,
        ``"layered"`` for geographic queries with altitudes.
    model, time_limit, **options
        As for :meth:`igpath.Environment.plan` (:meth:`igpath.Environment3D.plan`: also
        ``"layered"``, ``climb_cost`` and ``descent_cost``).
    clearance : float, optional
        Geographic scenarios only.

    Returns
    -------
    PlaneRecipe, SpaceRecipe or GeoRecipe

    Raises
    ------
    InvalidInputError
        On an unknown method, option or model, or a bad time limit.
    """
    from ..airspace.zones import ZoneFile
    from ..environment import Environment
    from ..errors import PlanningFailure
    from ..io.geojson import GeoScenario
    from ..options import QueryOptions
    from ..threed.front import Environment3D

    if method is None and not isinstance(env, GeoScenario | ZoneFile):
        method = "igp"  # what igpath plan flies here (geographic: see geo_recipe)
    given = {"time_limit": time_limit} | ({} if model is None else {"model": model})
    query = QueryOptions.from_mapping(given)  # the one conversion every entry point uses
    settings = PlanSettings(method or "", None if model is None else query.model.value,
                            query.time_limit, tuple(sorted(options.items())))
    if isinstance(env, Environment):
        if clearance is not None:
            raise InvalidInputError("clearance: set it on the Environment, not the batch")
        extra = {"model": settings.model} if settings.model is not None else {}
        try:  # checks the method, model and every option exactly as env.plan would
            env.planner(method, **extra, **options)
        except PlanningFailure:
            pass  # the planner cannot be built here: every row will say so (FAILED)
        return PlaneRecipe.from_environment(env, settings)
    if isinstance(env, Environment3D):
        if clearance is not None:
            raise InvalidInputError("clearance: set it on the Environment3D, not the batch")
        _check_3d_settings(env, settings)
        return SpaceRecipe.from_environment(env, settings)
    if isinstance(env, GeoScenario | ZoneFile):
        return geo_recipe(env, method, settings, clearance, options)
    raise InvalidInputError(f"env: expected an igpath.Environment, an Environment3D, a "
                            f"GeoScenario or a geozone file's ZoneFile, got "
                            f"{type(env).__name__}")


def _check_3d_settings(env: Any, settings: PlanSettings) -> None:
    """Check a 3-D batch's method and options as :meth:`Environment3D.plan` would."""
    options = settings.plan_kwargs()
    options.pop("time_limit", None)  # already checked
    env.check_settings(settings.method, **options)


def _for_table(recipe: Recipe, table: QueryTable) -> Recipe:
    """Check the table against the recipe; give a geographic recipe the queries' extent.

    Refuses 2-D queries for a 3-D environment before anything is planned.
    """
    if isinstance(recipe, SpaceRecipe) and table.count and table.dim != 3:
        raise InvalidInputError("queries: a 3-D scenario (prisms) needs start_z and goal_z "
                                "columns")
    if isinstance(recipe, GeoRecipe):  # one projection for the zones and every query
        return recipe.for_table(table)
    return recipe


def make_backend(workers: int | None = None, scheduler: str | None = None) -> Any:
    """Return the back-end: a local process pool, or Dask when ``scheduler`` is given.

    Parameters
    ----------
    workers : int, optional
        Local worker processes (default: every core), or the workers of ``scheduler="local"``.
    scheduler : str, optional
        ``"local"`` or a ``dask.distributed`` scheduler address.

    Returns
    -------
    LocalBackend or DaskBackend
    """
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)
                                or workers < 1):
        raise InvalidInputError(f"workers: must be a whole number >= 1, got {workers!r}")
    if scheduler is not None:
        from .dask_backend import DaskBackend

        return DaskBackend(scheduler, workers)
    from .local import LocalBackend

    return LocalBackend(workers)


def _chunk_size(count: int, workers: int) -> int:
    # Small batches are spread over every worker; big ones go in chunks of MAX_CHUNK.
    return max(1, min(MAX_CHUNK, math.ceil(count / (max(workers, 1) * 4))))


def plan_many(env: Any, queries: Any, method: str | None = None, *, workers: int | None = None,
              scheduler: str | None = None, model: str | None = None,
              time_limit: float | None = None, clearance: float | None = None,
              **options: Any) -> Iterator[BatchRow]:
    """Plan many queries on every core (or a Dask cluster); yield a row as each finishes.

    Parameters
    ----------
    env : Environment, Environment3D or GeoScenario
        The obstacles or prisms (each worker rebuilds the environment once from its
        inputs), or geographic no-fly zones (queries in lon/lat; ``clearance`` in metres).
    queries : path-like, QueryTable or iterable
        A ``.csv``/``.parquet`` query file, or :class:`~igpath.batch.Query` objects, or
        ``(id, start, goal)`` tuples. Ids must be unique.
    method : str, optional
        The planner (default: as :func:`make_recipe`).
    workers : int, optional
        Worker processes (default: every core).
    scheduler : str, optional
        ``"local"`` (a Dask LocalCluster) or a ``dask.distributed`` scheduler address.
    model, time_limit, **options
        As for :meth:`igpath.Environment.plan`.
    clearance : float, optional
        Geographic scenarios only (metres, default 0.5).

    Yields
    ------
    BatchRow
        One per query, in the order they finish (not the input order). A query that fails
        is a row with its status and message.

    Raises
    ------
    InvalidInputError
        Before anything is planned, on a bad setting or query.

    Examples
    --------
    >>> import igpath
    >>> from igpath.batch import plan_many
    >>> env = igpath.Environment([[(2, -1), (4, -1), (4, 1), (2, 1)]], clearance=0.0)
    >>> rows = plan_many(env, [("a", (0, 0), (6, 0)), ("b", (3, 0), (6, 0))], workers=1)
    >>> sorted((r.id, r.status) for r in rows)
    [('a', 'success'), ('b', 'invalid')]
    """
    recipe = make_recipe(env, method, model=model, time_limit=time_limit, clearance=clearance,
                         **options)
    table = as_query_table(queries, geo=recipe.geo)
    recipe = _for_table(recipe, table)
    backend = make_backend(workers, scheduler)
    return _rows(backend, recipe, table)


def _rows(backend: Any, recipe: Recipe, table: QueryTable
          ) -> Iterator[BatchRow]:
    size = _chunk_size(table.count, backend.workers or 1)
    for _, _, rows in backend.run(recipe, table.chunks(size), None):
        yield from rows


@contextmanager
def _sigint_deferred() -> Iterator[None]:
    """Hold Ctrl-C while a chunk is written, so a file never holds half a chunk."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    received: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: received.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        if received and previous is not signal.SIG_IGN:
            raise KeyboardInterrupt


def plan_to_file(env: Any, queries: Any, out: str | os.PathLike[str],
                 method: str | None = None, *,
                 workers: int | None = None, scheduler: str | None = None,
                 resume: bool = False, progress: Any = None, model: str | None = None,
                 time_limit: float | None = None, clearance: float | None = None,
                 **options: Any) -> BatchSummary:
    """Plan many queries and stream the rows to a results file as they finish.

    Parameters
    ----------
    env, queries, method, workers, scheduler, model, time_limit, clearance, **options
        As for :func:`plan_many`.
    out : path-like
        The results file: ``.csv``, ``.parquet`` or (geographic scenarios) ``.geojson``.
    resume : bool
        Keep the rows already in ``out``, skip their ids, and add the rest.
    progress : BatchProgress, optional
        Told of every chunk written (:class:`~igpath.batch.progress.BatchProgress`); the
        CLI passes one that draws only on a terminal.

    Returns
    -------
    BatchSummary
        What was written. When interrupted (Ctrl-C), ``KeyboardInterrupt`` propagates after
        the file has been closed with the rows done; the summary is then attached to it as
        ``exc.summary``.
    """
    from .results import check_results_path, open_results

    recipe = make_recipe(env, method, model=model, time_limit=time_limit, clearance=clearance,
                         **options)
    suffix = check_results_path(out, recipe.geo)
    table = as_query_table(queries, geo=recipe.geo)
    recipe = _for_table(recipe, table)
    backend = make_backend(workers, scheduler)
    t0 = time.perf_counter()
    # A fresh results file is opened when the first rows arrive, so a batch that cannot start
    # (a scheduler that does not answer) leaves an existing file untouched.
    writer = open_results(out, resume=True) if resume else None
    done = writer.done if writer is not None else set()
    summary = BatchSummary(table.count,
                           earlier=writer.earlier if writer is not None else Counter())
    finished = False
    try:
        summary.skipped = sum(1 for _ in _ids_in(table, done)) if done else 0
        todo = table.count - summary.skipped
        if progress is not None:
            progress.total = todo
        chunks = table.chunks(_chunk_size(todo, backend.workers or 1), skip=done)
        for ids, statuses, payload in backend.run(recipe, chunks, suffix):
            with _sigint_deferred():
                if writer is None:
                    writer = open_results(out)
                writer.append(payload)
                summary.written += len(ids)
                summary.statuses.update(statuses)
            if progress is not None:
                progress.update(len(ids))
        finished = True
    except KeyboardInterrupt as exc:
        summary.interrupted = True
        exc.summary = summary  # type: ignore[attr-defined]
        raise
    finally:
        with _sigint_deferred():
            if writer is None and finished:
                writer = open_results(out)  # nothing to plan: still a valid (empty) file
            if writer is not None:
                writer.close()
        summary.seconds = time.perf_counter() - t0
        if progress is not None:
            progress.close()
    return summary


def _ids_in(table: QueryTable, done: set[str]) -> Iterator[str]:
    """Yield the ids of the table that are already done."""
    for chunk in table.chunks(4096):
        yield from (q for q in chunk.ids if q in done)
