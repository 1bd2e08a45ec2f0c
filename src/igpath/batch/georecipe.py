"""Geographic batches: no-fly zones (GeoJSON) or geozone files (ED-269 / ED-318), in lon/lat.

The zones are projected and prepared once per worker, in one projection that holds the zones
and the recipe's ``extent`` (the box of every query's end points): the first query builds
the environment, every later one shares it (``for_ends``). A row therefore equals a single
plan made with that extent (``GeoEnvironment(..., extent=corners)``) bit for bit. Where no
single projection holds the zones and the queries accurately, or without an extent, each
query gets its own projection, as ``igpath plan`` does.

Queries with altitudes (``start_z``, ``goal_z``: metres above home) are planned in 3-D among
the zones' prisms (:class:`~igpath.threed.geo.GeoEnvironment3D`); a geozone file's zones are
first decided for the flight (time, authorisations, home's altitude, the band:
:class:`~igpath.airspace.planning.AirspaceEnvironment`), once per worker.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from datetime import datetime
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InvalidInputError
from ..threed.front import LAYERED
from .queries import QueryTable
from .rows import BatchRow, row_from_result
from .settings import PlanSettings, new_key

if TYPE_CHECKING:
    from ..io.geoenv import GeoEnvironment

__all__ = ["GeoRecipe", "GeoSpace", "GeoQueries", "geo_recipe"]

#: The 3-D settings of a geographic batch (GeoSpace fields), and the costs (plan options).
_SPACE = ("band", "vertical_clearance", "at", "authorised", "home_amsl_m")
_COSTS = ("climb_cost", "descent_cost")


@dataclass(frozen=True)
class GeoSpace:
    """How a geographic batch flies in 3-D: the band and β, and a geozone file's selection.

    Attributes
    ----------
    band : (float, float) or None
        The flight band, metres above home; None: unlimited (GeoJSON zones), or from the
        ground to the highest end point (geozone files).
    vertical_clearance : float or None
        β, metres; None: the horizontal clearance.
    at, authorised, home_amsl_m
        A geozone file's time of flight, the zones the flight may enter, home's altitude
        above mean sea level (see :class:`~igpath.airspace.planning.AirspaceEnvironment`).
    """

    band: tuple[float, float] | None = None
    vertical_clearance: float | None = None
    at: datetime | None = None
    authorised: tuple[str, ...] = ()
    home_amsl_m: float | None = None


@dataclass(frozen=True)
class GeoRecipe:
    """Geographic zones, their clearance (metres) and the plan settings (module docstring).

    ``scenario`` is a :class:`~igpath.io.geojson.GeoScenario` or a geozone file's
    :class:`~igpath.airspace.zones.ZoneFile`; ``space`` says how queries with altitudes
    (``dim`` 3) fly; 2-D queries fly among zones of unlimited height.
    """

    scenario: Any
    clearance: float
    settings: PlanSettings
    key: str = field(default_factory=new_key)
    extent: tuple[float, float, float, float] | None = None
    space: GeoSpace = field(default_factory=GeoSpace)
    method_given: bool = True
    dim: int = 2  # 3: the queries have altitudes (set by for_table)
    geo = True

    def for_table(self, table: QueryTable) -> GeoRecipe:
        """Return the recipe for these queries: their extent, and 3-D when they have altitudes.

        Raises
        ------
        InvalidInputError
            On 2-D queries for a geozone file, 3-D settings for 2-D queries, or a 3-D
            setting the planner refuses.
        """
        given = self.space
        costs = [k for k in _COSTS if k in dict(self.settings.options)]
        if table.dim == 2:
            if self.geozones:
                raise InvalidInputError("queries: a geozone file (ED-269 / ED-318) is planned "
                                        "in 3-D: give start_z and goal_z (metres above home)")
            if given != GeoSpace() or costs or self.settings.method == LAYERED:
                raise InvalidInputError("band, vertical clearance, climb and descent costs, "
                                        "method 'layered': only for queries with altitudes "
                                        "(start_z, goal_z)")
            return replace(self, extent=table.bounds, dim=2)
        method = self.settings.method if self.method_given else LAYERED
        band = given.band
        if band is None and self.geozones:  # from the ground to the highest end point
            band = (0.0, max(table.altitudes[1], 0.0))
        space = replace(given, band=band)
        settings = replace(self.settings, method=method)
        _check_3d(settings, space)
        return replace(self, extent=table.bounds, space=space, settings=settings, dim=3)

    @property
    def geozones(self) -> bool:
        """True for a geozone file (ED-269 / ED-318), False for GeoJSON no-fly zones."""
        from ..io.geojson import GeoScenario

        return not isinstance(self.scenario, GeoScenario)

    def corners(self) -> np.ndarray | None:
        """Return the extent's four (lon, lat) corners, or None to project query by query."""
        if self.extent is None:
            return None
        from ..io.geojson import GeoScenario, check_extent

        w, s, e, n = self.extent
        corners = np.array([[w, s], [w, n], [e, s], [e, n]])
        # A geozone file's zones are its decided volumes; all of them are a safe measure.
        zones = self.scenario if not self.geozones else GeoScenario(
            [z for zone in self.scenario.zones for z in _zone_outlines(zone)])
        try:
            check_extent(zones, [("the queries", corners)], endpoints=False)
        except InvalidInputError:
            return None  # too wide for one projection: one per query, as igpath plan
        return corners

    def environment(self, start: np.ndarray, goal: np.ndarray, corners: np.ndarray | None
                    ) -> GeoEnvironment:
        """Build the environment of one query (with ``corners`` as its extent).

        Raises
        ------
        InvalidInputError
            On an end point the environment refuses (inside a zone, out of the band, ...).
        """
        model = self.settings.model
        if self.dim == 2:
            from ..io.geoenv import GeoEnvironment

            return GeoEnvironment(self.scenario, self.clearance, start=start, goal=goal,
                                  extent=corners)
        sp = self.space
        ends = {"start": start[:2], "goal": goal[:2], "start_altitude": float(start[2]),
                "goal_altitude": float(goal[2]), "vertical_clearance": sp.vertical_clearance,
                "model": model or "polygon", "extent": corners}
        if self.geozones:
            from ..airspace.planning import AirspaceEnvironment

            return AirspaceEnvironment(self.scenario.zones, self.clearance, at=sp.at,
                                       authorised=sp.authorised, home_amsl_m=sp.home_amsl_m,
                                       band=sp.band, **ends)
        from ..threed.geo import GeoEnvironment3D

        return GeoEnvironment3D(self.scenario, self.clearance, band=sp.band, **ends)


def _zone_outlines(zone: Any) -> list[Any]:
    """Return a geozone's volumes as plain no-fly zones (for measuring the projection)."""
    from ..io.geojson import NoFlyZone

    return [NoFlyZone(k, [v.footprint()[0]], name=zone.label)
            for k, v in enumerate(zone.volumes)]


class GeoQueries:
    """Plans a geographic recipe's queries in one worker, sharing what the first prepared.

    Parameters
    ----------
    recipe : GeoRecipe
        The batch's recipe.
    """

    def __init__(self, recipe: GeoRecipe) -> None:
        self.recipe = recipe
        self._corners = recipe.corners()
        self._shared: GeoEnvironment | None = None
        kwargs = recipe.settings.plan_kwargs()
        kwargs.pop("model", None)  # the environment's own model argument
        self._kwargs = kwargs

    def _environment(self, start: np.ndarray, goal: np.ndarray) -> GeoEnvironment:
        if self._shared is None:
            genv = self.recipe.environment(start, goal, self._corners)
            if self._corners is not None:
                self._shared = genv  # later queries share its projection and zone models
            return genv
        if self.recipe.dim == 2:
            return self._shared.for_ends(start, goal)
        return self._shared.for_ends(start[:2], goal[:2],  # type: ignore[call-arg]
                                     start_altitude=float(start[2]),
                                     goal_altitude=float(goal[2]))

    def plan(self, qid: str, start: np.ndarray, goal: np.ndarray, t0: float) -> BatchRow:
        """Plan one query; an end point the zones refuse raises InvalidInputError."""
        genv = self._environment(start, goal)
        settings = self.recipe.settings
        res = genv.plan(settings.method, model=settings.model, **self._kwargs)
        path = None
        if res.success:
            path = res.lonlat if self.recipe.dim == 2 else \
                np.column_stack([res.lonlat, res.altitudes_m])
        return row_from_result(qid, res.result, time.perf_counter() - t0, path=path)


def geo_recipe(zones: Any, method: str | None, settings: PlanSettings,
               clearance: float | None, options: dict[str, Any]) -> GeoRecipe:
    """Check a geographic batch's settings and return its recipe (before the queries are read).

    Parameters
    ----------
    zones : GeoScenario or ZoneFile
        GeoJSON no-fly zones, or a geozone file's zones (ED-269 / ED-318).
    method : str or None
        As given; None: ``polyanya`` for 2-D queries, ``layered`` for 3-D ones (set by
        :meth:`GeoRecipe.for_table`).
    settings : PlanSettings
        The model, time limit and options (``settings.method`` is ignored).
    clearance : float or None
        Metres; default 0.5.
    options : dict
        The planner's options, the costs (``climb_cost``, ``descent_cost``) and the 3-D
        settings: ``band``, ``vertical_clearance``, and for a geozone file ``at``,
        ``authorised``, ``home_amsl_m``.

    Returns
    -------
    GeoRecipe

    Raises
    ------
    InvalidInputError
        Naming the setting at fault.
    """
    from ..io.geojson import GeoScenario
    from ..options import QueryOptions, convert_field
    from ..planning.registry import planner_class

    options = dict(options)
    space = GeoSpace(**{k: options.pop(k) for k in _SPACE if k in options})
    space = replace(space, authorised=tuple(space.authorised or ()))
    geozones = not isinstance(zones, GeoScenario)
    if not geozones and (space.at is not None or space.authorised or
                         space.home_amsl_m is not None):
        raise InvalidInputError("at, authorised, home altitude: only for geozone files "
                                "(ED-269 / ED-318)")
    value = 0.5 if clearance is None else clearance
    if isinstance(value, bool) or not isinstance(value, int | float) or \
            not math.isfinite(value) or value < 0:
        raise InvalidInputError(f"clearance: must be a finite number >= 0 metres, got "
                                f"{value!r}")
    plain = {k: v for k, v in options.items() if k not in _COSTS}
    chosen = method or (LAYERED if geozones else "polyanya")
    if chosen != LAYERED:  # a 2-D method's options are checked now (3-D ones by for_table)
        if settings.model is not None:
            planner_class(chosen).check_model(convert_field(QueryOptions, "model",
                                                            settings.model))
        planner_class(chosen).parse_options(plain)
    settings = replace(settings, method=chosen, options=tuple(sorted(options.items())))
    return GeoRecipe(zones, float(value), settings, space=space, method_given=method is not None)


def _check_3d(settings: PlanSettings, space: GeoSpace) -> None:
    """Check a 3-D geographic batch's method, model, costs, band and β as a plan would."""
    from ..threed.front import Environment3D

    options = dict(settings.options)
    sky = Environment3D([], band=space.band, vertical_clearance=space.vertical_clearance)
    sky.check_settings(settings.method, settings.model or "polygon", **options)
