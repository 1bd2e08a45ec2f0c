"""The 3-D model: prisms, a flight band, clearances, and the altitudes where anything changes.

A prism **blocks altitude h** iff ``bottom - β < h < top + β``; at h it is its footprint
grown by α, in one of the two 2-D obstacle models (:class:`~igpath.ObstacleModel`):
``hull``, its convex cover grown by α (the paper's model, the 2-D ``inflate`` model), or
``polygon``, its real shape (concave parts and holes kept, overlapping footprints unioned)
grown by α exactly as the 2-D polygon model grows it. The **levels** are the start and goal
altitudes and every ``top + β`` and ``bottom - β`` inside the band: between two adjacent
levels the set of blocking prisms does not change, and at a level it is no larger than on
either side, so a route never needs any other altitude.

:class:`PrismModel` holds that model once per 3-D environment and hands out, per set of
blocking prisms, the 2-D :class:`~igpath.Environment` of their footprints (built on first use
and kept; it holds both obstacle models, the polygon one built on first use) — the layered
planner, the single-level planner and the start/goal checks all plan and test in those.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely

from ..environment import Environment
from ..errors import InvalidInputError
from ..geometry.coercion import MAX_COORDINATE, _as_float_array, _check_magnitude
from ..geometry.inflation import DEFAULT_ARC_SEGMENTS
from ..obstacles import ObstacleSet, convex_covers
from ..options import ObstacleModel, OptionsBase, WorkspaceOptions, convert_field, option
from ..planning.validation import CLEARANCE_TOLERANCE
from .prism import Prism, as_altitude

__all__ = ["PrismModel", "SpaceOptions", "as_band", "as_point3"]


@dataclass(frozen=True)
class SpaceOptions(OptionsBase):
    """What 3-D adds to the workspace's options: the vertical clearance."""

    vertical_clearance: float | None = option(
        None, "number", minimum=0.0, maximum=MAX_COORDINATE,
        doc="the vertical clearance β above and below every prism (None: the clearance α)")


def as_band(value: Any) -> tuple[float, float]:
    """Return the flight band ``(lo, hi)``; None means unlimited, ``(-inf, inf)``.

    Parameters
    ----------
    value : sequence of 2 numbers or None
        Lowest and highest altitude allowed (``±inf`` allowed).

    Returns
    -------
    tuple of float

    Raises
    ------
    InvalidInputError
        If it is not two numbers, a number is NaN, or ``lo > hi``.
    """
    if value is None:
        return -math.inf, math.inf
    if isinstance(value, str | bytes) or not isinstance(value, Sequence | np.ndarray) or len(
            value) != 2:
        raise InvalidInputError(f"band: expected (lo, hi), got {value!r}")
    lo = as_altitude(value[0], "band: lo", allow_inf=True)
    hi = as_altitude(value[1], "band: hi", allow_inf=True)
    if lo > hi:
        raise InvalidInputError(f"band: lo ({lo:g}) must not be above hi ({hi:g})")
    return lo, hi


def as_point3(value: Any, what: str) -> np.ndarray:
    """Return ``value`` as a finite float64 point of shape (3,), or raise naming ``what``.

    Parameters
    ----------
    value : array_like
        ``(x, y, z)``.
    what : str
        ``"start"`` or ``"goal"``.

    Returns
    -------
    numpy.ndarray
    """
    arr = _as_float_array(value, what)
    if arr.shape != (3,):
        raise InvalidInputError(f"{what}: expected a 3-D point (x, y, z), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InvalidInputError(f"{what}: coordinates must be finite, got {arr.tolist()}")
    _check_magnitude(arr, what)
    return arr


class PrismModel:
    """Prisms with their clearances and band, and the 2-D environment of every level.

    Parameters
    ----------
    prisms : list of Prism
        Already checked (see :func:`igpath.threed.prism.as_prisms`).
    band : tuple of float
        ``(lo, hi)``, checked.
    clearance : float
        The horizontal clearance α.
    vertical_clearance : float or None
        The vertical clearance β; None means α.
    bounds : sequence of 4 floats, optional
        The flight area in plan view, as for :class:`igpath.Environment`.
    arc_segments : int
        Segments per quarter circle of a grown corner.
    """

    def __init__(self, prisms: list[Prism], band: tuple[float, float], clearance: float,
                 vertical_clearance: float | None = None,
                 bounds: Sequence[float] | None = None,
                 arc_segments: int = DEFAULT_ARC_SEGMENTS) -> None:
        self.prisms = prisms
        self.band = band
        self.alpha = convert_field(WorkspaceOptions, "clearance", clearance)
        beta = SpaceOptions(vertical_clearance=vertical_clearance).vertical_clearance
        self.beta = self.alpha if beta is None else beta
        self.bounds = bounds
        self.arc_segments = arc_segments
        bottom = np.array([p.bottom for p in prisms], dtype=np.float64)
        top = np.array([p.top for p in prisms], dtype=np.float64)
        #: The altitudes between which each prism blocks (open interval).
        self.lower, self.upper = bottom - self.beta, top + self.beta
        edges = np.concatenate([self.lower, self.upper])
        inside = np.isfinite(edges) & (edges >= band[0]) & (edges <= band[1])
        self.prism_levels = np.unique(edges[inside])
        hulls, owners = [], []
        for index, prism in enumerate(prisms):
            parts, _ = convex_covers([prism.footprint])
            hulls.extend(parts)
            owners.extend([index] * len(parts))
        #: One convex cover per footprint part, and the prism it belongs to.
        self.hulls = ObstacleSet.from_convex(hulls, [(o,) for o in owners])
        self.hull_owner = np.array(owners, dtype=np.intp)
        self._footprints: tuple[ObstacleSet, np.ndarray] | None = None
        self._cores: dict[ObstacleModel, tuple[ObstacleSet, np.ndarray]] = {}
        self._level_cores: dict[tuple[tuple[int, ...], ObstacleModel], ObstacleSet] = {}
        #: Names of the prisms for messages (None: "prism i").
        self.labels: list[str] | None = None
        self._envs: dict[tuple[int, ...], Environment] = {}
        # An empty 2-D environment reuses the 2-D checks (bounds) for points.
        self.bounds_env = Environment([], clearance=self.alpha, bounds=bounds)

    # -- the model ---------------------------------------------------------------------------
    def shapes(self, model: ObstacleModel = ObstacleModel.HULL) -> tuple[ObstacleSet, np.ndarray]:
        """Return every prism's footprint as the obstacle model has it, and the prism of each.

        ``hull``: one convex cover per footprint part (:attr:`hulls`). ``polygon``: the real
        footprint parts, holes kept (built on first use). World coordinates, not grown;
        parts of different prisms may overlap.

        Returns
        -------
        shapes : ObstacleSet
        owner : numpy.ndarray
            The prism of each shape.
        """
        if model is ObstacleModel.HULL:
            return self.hulls, self.hull_owner
        if self._footprints is None:
            from ..workspace import polygon_model

            geoms, owners = [], []
            for index, prism in enumerate(self.prisms):
                parts, _ = polygon_model([prism.footprint], np.zeros(2), 0.0)
                geoms.extend(parts.geoms.tolist())
                owners.extend([index] * len(parts))
            array = np.empty(len(geoms), dtype=object)
            array[:] = geoms
            self._footprints = (ObstacleSet(array, [(o,) for o in owners]),
                                np.array(owners, dtype=np.intp))
        return self._footprints

    @property
    def has_cores(self) -> bool:
        """True when some prism has a ``core`` (a solid part smaller than its footprint)."""
        return any(p.core is not None for p in self.prisms)

    def cores(self, model: ObstacleModel = ObstacleModel.HULL
               ) -> tuple[ObstacleSet, np.ndarray]:
        """Return every prism's core as the obstacle model has it, and the prism of each.

        A prism's ``core`` where it has one, else its footprint: what an end point may not
        lie in and a way out of a margin may not enter. As :meth:`shapes` (world
        coordinates, not grown); the same sets when no prism has a core.
        """
        if not self.has_cores:
            return self.shapes(model)
        if model not in self._cores:
            cored = [p if p.core is None else Prism(p.core, p.bottom, p.top) for p in self.prisms]
            inner = PrismModel(cored, self.band, self.alpha, self.beta, self.bounds,
                               self.arc_segments)
            self._cores[model] = inner.shapes(model)
        return self._cores[model]

    def level_cores(self, blocking: tuple[int, ...], model: ObstacleModel) -> ObstacleSet:
        """Return the cores of ``blocking`` prisms in that level's local frame.

        What a horizontal way out at that level may not enter: the level environment's
        reference obstacles when no prism has a core.
        """
        env = self.level_environment(blocking)
        if not self.has_cores:
            return env.reference_obstacles(model)
        key = (blocking, model)
        if key not in self._level_cores:
            shapes, owners = self.cores(model)
            index = np.flatnonzero(np.isin(owners, blocking))
            origin = env.origin
            local = np.empty(len(index), dtype=object)
            local[:] = [shapely.transform(g, lambda xy: xy - origin)
                        for g in shapes.geoms[index]]
            level = {prism: k for k, prism in enumerate(blocking)}  # as the level numbers them
            self._level_cores[key] = ObstacleSet(local, [(level[int(o)],) for o in owners[index]])
        return self._level_cores[key]

    def levels(self, z_start: float, z_goal: float) -> np.ndarray:
        """Return the sorted levels of a query: the prisms' levels and both end altitudes."""
        return np.unique(np.concatenate([self.prism_levels, [z_start, z_goal]]))

    def blocking(self, h: float) -> tuple[int, ...]:
        """Return the prisms that block altitude ``h`` (``bottom - β < h < top + β``)."""
        return tuple(np.flatnonzero((self.lower < h) & (h < self.upper)).tolist())

    def meeting(self, z1: float, z2: float) -> np.ndarray:
        """Return which prisms' bands ``[bottom - β, top + β]`` meet the open interval (z1, z2).

        Returns
        -------
        numpy.ndarray of bool
            One entry per prism.
        """
        lo, hi = min(z1, z2), max(z1, z2)
        return (self.lower < hi) & (self.upper > lo)

    def vertical_blocked(self, xy: np.ndarray, z1: float, z2: float,
                         model: ObstacleModel = ObstacleModel.HULL) -> np.ndarray:
        """Return, per point, whether a vertical leg there from ``z1`` to ``z2`` is blocked.

        It is blocked when the point lies within α of the footprint (as ``model`` has it:
        its convex cover, or its real shape) of a prism whose band meets (z1, z2) — inside
        its grown footprint (the footprint's disc offset; with α = 0, inside the footprint
        itself). Within the library's relative rounding slack on α
        (:data:`~igpath.planning.validation.CLEARANCE_TOLERANCE`), as for 2-D paths.

        Parameters
        ----------
        xy : numpy.ndarray
            Points, shape (K, 2).
        z1, z2 : float
            The leg's end altitudes.
        model : ObstacleModel
            The footprints' model.

        Returns
        -------
        numpy.ndarray of bool
            Shape (K,).
        """
        return self.vertical_blockers(xy, z1, z2, model) >= 0

    def vertical_blockers(self, xy: np.ndarray, z1: float, z2: float,
                          model: ObstacleModel = ObstacleModel.HULL) -> np.ndarray:
        """Return, per point, a prism that blocks a vertical leg there, or -1 if none does.

        See :meth:`vertical_blocked`.
        """
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        blocker = np.full(len(xy), -1, dtype=np.intp)
        if len(xy) == 0 or len(self.prisms) == 0 or z1 == z2:
            return blocker
        shapes, owners = self.shapes(model)
        points = shapely.points(xy)
        if self.alpha > 0:
            pi, hi = shapes.tree.query(points, predicate="dwithin", distance=self.alpha)
        else:
            pi, hi = shapes.tree.query(points, predicate="intersects")
        owner = owners[hi]
        keep = self.meeting(z1, z2)[owner]
        pi, hi, owner = pi[keep], hi[keep], owner[keep]
        if len(pi) == 0:
            return blocker
        if self.alpha > 0:
            dist = shapely.distance(points[pi], shapes.geoms[hi])
            bad = dist < self.alpha * (1 - CLEARANCE_TOLERANCE)
        else:
            bad = shapely.within(points[pi], shapes.geoms[hi])
        blocker[pi[bad]] = owner[bad]
        return blocker

    # -- the 2-D problem of each level -------------------------------------------------------
    def level_environment(self, blocking: tuple[int, ...]) -> Environment:
        """Return the 2-D environment of the footprints of ``blocking`` prisms (built once).

        Its obstacle ``k`` is prism ``blocking[k]``; the clearance is α, ``inflate`` mode.
        """
        env = self._envs.get(blocking)
        if env is None:
            env = Environment([self.prisms[i].footprint for i in blocking], clearance=self.alpha,
                              bounds=self.bounds, arc_segments=self.arc_segments)
            self._envs[blocking] = env
        return env

    def prism_names(self, blocking: tuple[int, ...], sources: tuple[int, ...]) -> str:
        """Name the prisms behind a level's obstacle (its ``sources``), for messages.

        With :attr:`labels` set (a caller's names per prism, e.g. geographic zones), the
        distinct labels, joined by " and ".
        """
        ids = [blocking[s] for s in sources]
        if self.labels is not None:
            return " and ".join(dict.fromkeys(self.labels[i] for i in ids))
        if len(ids) == 1:
            return f"prism {ids[0]}"
        if len(ids) > 8:  # keep a one-line message one line
            shown = "+".join(str(i) for i in ids[:4]) + "+...+" + str(ids[-1])
            return f"prisms {shown} ({len(ids)} merged)"
        return "prisms " + "+".join(str(i) for i in ids) + " (merged)"

    def check_endpoint(self, point: Any, what: str,
                       model: ObstacleModel = ObstacleModel.HULL) -> np.ndarray:
        """Return a start or goal as a (3,) array, or raise if it cannot be one.

        Raises
        ------
        InvalidInputError
            If it is not a finite 3-D point, lies outside the band or the bounds, or lies
            inside a prism or within its clearance (horizontal α, vertical β) at its altitude
            (see :func:`igpath.threed.ends.resolve_end`, which accepts the latter).
        """
        from .ends import resolve_end  # ends builds on this module

        return resolve_end(self, point, what, model, margin=False).point
