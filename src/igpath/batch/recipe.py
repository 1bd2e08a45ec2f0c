"""What a worker needs to plan: a small picklable recipe, built into a prepared planner once.

A recipe holds the inputs an environment is built from (the raw obstacles, clearance, safety,
bounds) and the query settings (method, obstacle model, options, time limit), not the built
environment: it is sent once to each worker (a pool initializer, or a Dask scatter), and each
worker builds the same environment from it exactly as the caller did, once. Building is
deterministic, so a worker's answers equal the caller's own ``env.plan`` calls bit for bit.
"""

from __future__ import annotations

import threading
import time
import uuid
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InvalidInputError
from .queries import QueryChunk
from .rows import ERROR, INVALID, BatchRow, failed_row, row_from_result

if TYPE_CHECKING:
    from ..environment import Environment
    from ..io.geoenv import GeoEnvironment
    from ..io.geojson import GeoScenario
    from ..threed.front import Environment3D

__all__ = ["PlanSettings", "PlaneRecipe", "SpaceRecipe", "GeoRecipe", "Prepared",
           "prepared_for", "plan_chunk", "Recipe"]


@dataclass(frozen=True)
class PlanSettings:
    """How every query of a batch is planned: the method, its options, the time limit."""

    method: str = "igp"
    model: str | None = None  # the obstacle model; None: the method's default
    time_limit: float | None = None
    options: tuple[tuple[str, Any], ...] = ()

    def plan_kwargs(self) -> dict[str, Any]:
        """Return the keyword arguments of ``Environment.plan`` (besides start and goal)."""
        kwargs: dict[str, Any] = dict(self.options)
        if self.model is not None:
            kwargs["model"] = self.model
        if self.time_limit is not None:
            kwargs["time_limit"] = self.time_limit
        return kwargs


def _new_key() -> str:
    return uuid.uuid4().hex


@dataclass(frozen=True)
class PlaneRecipe:
    """The inputs of an :class:`~igpath.Environment` and the batch's plan settings."""

    obstacles: tuple[Any, ...]
    clearance: float
    safety: str
    bounds: tuple[float, float, float, float] | None
    arc_segments: int
    settings: PlanSettings
    key: str = field(default_factory=_new_key)
    geo = False

    @classmethod
    def from_environment(cls, env: Environment, settings: PlanSettings) -> PlaneRecipe:
        """Return the recipe an environment was built from.

        Parameters
        ----------
        env : Environment
            The environment (its constructor's inputs are kept, not its prepared state).
        settings : PlanSettings
            How the queries are planned.

        Returns
        -------
        PlaneRecipe
        """
        ws = env.workspace  # immutable, and it keeps its inputs as given
        return cls(tuple(ws.input_polygons), ws.clearance, str(ws.safety.value), ws.bounds,
                   ws.arc_segments, settings)

    def build(self) -> Prepared:
        """Build the environment (and prepare the method's planner) in this process."""
        from ..environment import Environment

        env = Environment(list(self.obstacles), clearance=self.clearance, safety=self.safety,
                          bounds=self.bounds, arc_segments=self.arc_segments)
        return Prepared(self, env)


@dataclass(frozen=True)
class SpaceRecipe:
    """The inputs of an :class:`~igpath.Environment3D` and the batch's plan settings.

    The prisms, band and clearances as the environment checked them; every query is from
    (x, y, z) to (x, y, z).
    """

    prisms: tuple[Any, ...]
    band: tuple[float, float]
    clearance: float
    vertical_clearance: float
    bounds: tuple[float, float, float, float] | None
    arc_segments: int
    settings: PlanSettings
    key: str = field(default_factory=_new_key)
    geo = False
    dim = 3

    @classmethod
    def from_environment(cls, env: Environment3D, settings: PlanSettings) -> SpaceRecipe:
        """Return the recipe a 3-D environment was built from (its checked inputs)."""
        m = env.model
        bounds = None if m.bounds is None else tuple(float(b) for b in m.bounds)
        return cls(tuple(m.prisms), m.band, m.alpha, m.beta, bounds, m.arc_segments, settings)

    def build(self) -> Prepared:
        """Build the 3-D environment in this process."""
        from ..threed.front import Environment3D

        env = Environment3D(list(self.prisms), band=self.band, clearance=self.clearance,
                            vertical_clearance=self.vertical_clearance, bounds=self.bounds,
                            arc_segments=self.arc_segments)
        return Prepared(self, env)


@dataclass(frozen=True)
class GeoRecipe:
    """A geographic scenario (no-fly zones in lon/lat), its clearance and the plan settings.

    The zones are projected and prepared once per worker, in one projection that holds the
    zones and ``extent`` (the box of every query's end points): a row equals
    ``GeoEnvironment(scenario, clearance, start=..., goal=..., extent=corners).plan(...)``.
    Where no single projection holds them all accurately (zones and queries too far apart),
    or without an ``extent``, each query gets its own projection, as ``igpath plan`` does.
    """

    scenario: GeoScenario
    clearance: float
    settings: PlanSettings
    key: str = field(default_factory=_new_key)
    extent: tuple[float, float, float, float] | None = None
    geo = True

    def corners(self) -> np.ndarray | None:
        """Return the extent's four (lon, lat) corners, or None to project query by query."""
        if self.extent is None:
            return None
        from ..io.geojson import check_extent

        w, s, e, n = self.extent
        corners = np.array([[w, s], [w, n], [e, s], [e, n]])
        try:
            check_extent(self.scenario, [("the queries", corners)], endpoints=False)
        except InvalidInputError:
            return None  # too wide for one projection: one per query, as igpath plan
        return corners

    def build(self) -> Prepared:
        """Return the planner of this recipe (the zones are prepared on the first query)."""
        return Prepared(self, None)


#: Whatever a worker builds a batch's planner from.
Recipe = PlaneRecipe | SpaceRecipe | GeoRecipe


class Prepared:
    """A recipe built in this process: answers chunks of queries as rows.

    Parameters
    ----------
    recipe : PlaneRecipe or GeoRecipe
        What was built.
    env : Environment or None
        The environment (planar recipes).
    """

    def __init__(self, recipe: Recipe,
                 env: Environment | Environment3D | None) -> None:
        self.recipe = recipe
        self.env = env
        self._kwargs = recipe.settings.plan_kwargs()
        # Geographic recipes: the corners every projection holds, and the zones prepared in
        # that projection (by the first query that builds them).
        self._corners = recipe.corners() if isinstance(recipe, GeoRecipe) else None
        self._geo: GeoEnvironment | None = None
        # Planners keep per-query scratch state (Polyanya's pools, caches): a Dask worker
        # running tasks in several threads takes turns on one prepared recipe.
        self._lock = threading.Lock()
        if env is not None:
            self._prepare_planner(env)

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
            return self._plan_geo(qid, start, goal, t0)
        except InvalidInputError as exc:
            return failed_row(qid, INVALID, str(exc), time.perf_counter() - t0)
        except Exception as exc:  # noqa: BLE001 - a batch reports a planner's bug as a row
            return failed_row(qid, ERROR, f"{type(exc).__name__}: {exc}",
                              time.perf_counter() - t0)

    def _plan_geo(self, qid: str, start: np.ndarray, goal: np.ndarray, t0: float) -> BatchRow:
        from ..io.geoenv import GeoEnvironment

        recipe = self.recipe
        assert isinstance(recipe, GeoRecipe)
        kwargs = {k: v for k, v in self._kwargs.items() if k != "model"}
        if self._geo is not None:
            genv = self._geo.for_ends(start, goal)
        else:
            genv = GeoEnvironment(recipe.scenario, recipe.clearance, start=start, goal=goal,
                                  extent=self._corners)
            if self._corners is not None:
                self._geo = genv  # later queries share its projection and zone models
        # No model given: the zones' exact shapes where the method has them (as igpath plan).
        res = genv.plan(recipe.settings.method, model=recipe.settings.model, **kwargs)
        return row_from_result(qid, res.result, time.perf_counter() - t0,
                               path=res.lonlat if res.success else None)

    def plan_chunk(self, chunk: QueryChunk) -> list[BatchRow]:
        """Plan every query of a chunk, in order (one chunk at a time per prepared recipe)."""
        d = chunk.dim
        with self._lock:
            return [self.plan(qid, row[:d], row[d:])
                    for qid, row in zip(chunk.ids, chunk.coords, strict=True)]


# One prepared recipe per worker process, found by the recipe's key (a pool initializer or the
# first Dask task on a worker builds it; later chunks reuse it).
_PREPARED: dict[str, Prepared] = {}
_BUILDING = threading.Lock()


def prepared_for(recipe: Recipe) -> Prepared:
    """Return this process's prepared planner for ``recipe``, building it on first use."""
    with _BUILDING:  # threads of one worker build a recipe once, not once each
        found = _PREPARED.get(recipe.key)
        if found is None:
            _PREPARED.clear()  # one batch at a time per worker: drop the previous one
            found = _PREPARED[recipe.key] = recipe.build()
    return found


def plan_chunk(recipe: Recipe, chunk: QueryChunk,
               encoding: str | None = None) -> tuple[list[str], list[str], Any]:
    """Plan a chunk in this process; return its ids, statuses and rows (or encoded rows).

    Parameters
    ----------
    recipe : PlaneRecipe or GeoRecipe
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
