"""The 3-D obstacle: a footprint extruded between a bottom and a top altitude.

A :class:`Prism` is what a building (ground to its height), an airspace volume (its lower to
its upper limit) or an unlimited no-fly zone (``-inf`` to ``inf``) becomes. Its footprint is
anything the 2-D API takes as an obstacle; the planners see its convex cover, grown by the
clearance α, at every altitude the prism blocks (see :class:`igpath.threed.model.PrismModel`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from ..geometry.coercion import MAX_COORDINATE

__all__ = ["Prism", "as_prisms", "as_altitude"]


def as_altitude(value: Any, what: str, *, allow_inf: bool) -> float:
    """Return ``value`` as a float altitude, or raise an error naming ``what``.

    Parameters
    ----------
    value : object
        A real number (not a bool, not NaN).
    what : str
        How to name it in a message, e.g. ``"prism 3: top"``.
    allow_inf : bool
        Whether ``±inf`` (unlimited) is accepted.

    Returns
    -------
    float
    """
    if isinstance(value, bool | np.bool_) or not isinstance(
            value, int | float | np.integer | np.floating):
        raise InvalidInputError(f"{what}: expected a number, got {value!r}")
    try:
        z = float(value)
    except OverflowError:
        raise InvalidInputError(f"{what}: too large for a float, got {value!r}") from None
    if math.isnan(z):
        raise InvalidInputError(f"{what}: must be a number, got nan")
    if math.isinf(z) and not allow_inf:
        raise InvalidInputError(f"{what}: must be finite, got {z}")
    if math.isfinite(z) and abs(z) > MAX_COORDINATE:
        raise InvalidInputError(f"{what}: must be within ±{MAX_COORDINATE:g}, got {z:g}")
    return z


@dataclass(frozen=True)
class Prism:
    """A footprint extruded from ``bottom`` to ``top`` (metres, or the map's units).

    Parameters
    ----------
    footprint : object
        Any obstacle the 2-D API accepts: a sequence of (x, y) points, an (N, 2) array, a
        Shapely Polygon or MultiPolygon. Planned around as its convex cover.
    bottom : float
        Lower altitude; ``-inf`` (the default) for "from the ground".
    top : float
        Upper altitude; ``inf`` (the default) for "unlimited". Must be above ``bottom``.
    core : object, optional
        The solid part, when the footprint already holds an extra clearance around it (a
        geographic zone with its own, larger ``clearance_m``): any obstacle the 2-D API
        accepts, lying within the footprint. Routes keep α outside the footprint as
        always; an end point inside the footprint but outside the core is then led out of
        it like one within the clearance (:mod:`igpath.threed.ends`), and only the core
        refuses it. Default: the footprint itself.

    Raises
    ------
    InvalidInputError
        If ``bottom`` or ``top`` is not a number (NaN included) or ``bottom >= top``. The
        footprint is checked when a planning environment is built, where the prism's index
        names it.

    Examples
    --------
    >>> from igpath import Prism
    >>> tower = Prism([(0, 0), (10, 0), (10, 10), (0, 10)], bottom=0, top=60)
    >>> tower.top - tower.bottom
    60.0
    """

    footprint: Any
    bottom: float = -math.inf
    top: float = math.inf
    core: Any = None

    def __post_init__(self) -> None:
        bottom, top = _heights(self.bottom, self.top, "prism")
        object.__setattr__(self, "bottom", bottom)
        object.__setattr__(self, "top", top)


def _heights(bottom: Any, top: Any, what: str) -> tuple[float, float]:
    lo = as_altitude(bottom, f"{what}: bottom", allow_inf=True)
    hi = as_altitude(top, f"{what}: top", allow_inf=True)
    if not lo < hi:
        raise InvalidInputError(f"{what}: bottom ({lo:g}) must be below top ({hi:g})")
    return lo, hi


def as_prisms(items: Iterable[Any]) -> list[Prism]:
    """Return the obstacles of a 3-D problem as prisms, checked, each named by its index.

    Parameters
    ----------
    items : iterable
        :class:`Prism` objects, ``(footprint, bottom, top)`` triples, or plain 2-D obstacles
        (which become prisms of unlimited height, ``-inf`` to ``inf``).

    Returns
    -------
    list of Prism
        Prisms whose footprints are valid polygons.

    Raises
    ------
    InvalidInputError
        Naming ``prism i`` and the field (``footprint``, ``bottom``, ``top``) at fault.
    """
    from ..obstacles import convex_covers

    if isinstance(items, str | bytes) or not isinstance(items, Iterable):
        raise InvalidInputError("prisms: expected a sequence of prisms or polygons")
    out = []
    for index, item in enumerate(items):
        what = f"prism {index}"
        if isinstance(item, Prism):
            prism = item
        elif isinstance(item, tuple) and len(item) == 3 and not _is_point(item[0]):
            bottom, top = _heights(item[1], item[2], what)
            prism = Prism(item[0], bottom, top)
        else:
            prism = Prism(item)
        for field, shape in (("footprint", prism.footprint), ("core", prism.core)):
            if shape is None and field == "core":
                continue
            try:
                convex_covers([shape])
            except InvalidInputError as exc:
                text = str(exc)
                if text.startswith("obstacle 0"):
                    text = f"{what}: {field}" + text[len("obstacle 0"):]
                raise InvalidInputError(text) from None
        if prism.core is not None:
            _check_core(prism, what)
        out.append(prism)
    return out


def _check_core(prism: Prism, what: str) -> None:
    """Refuse a core that reaches outside its prism's footprint."""
    import shapely

    from ..obstacle_input import read_obstacles

    footprint, core = shapely.make_valid(
        read_obstacles([prism.footprint, prism.core]).polygons(np.zeros(2)))
    if not shapely.covers(footprint, core):
        raise InvalidInputError(f"{what}: core must lie within the footprint")


def _is_point(value: Any) -> bool:
    """Return True if ``value`` looks like one (x, y) pair: a vertex, not a footprint."""
    if hasattr(value, "geom_type"):
        return False
    try:
        return np.ndim(value) == 1
    except ValueError:  # ragged nesting: not one point; the footprint check names it
        return False
