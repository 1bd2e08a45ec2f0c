"""3-D end points: checked, and led out of a prism's clearance margin by the shortest way.

A start or goal may lie within a prism's clearance — horizontally within α of its footprint
at an altitude the prism blocks, or vertically within β below its bottom or above its top —
but outside the prism itself — or inside a footprint grown beyond the prism's ``core``
(a geographic zone's own larger clearance) but outside the core: a drone that drifted there
must still get a route (as in 2-D, :mod:`igpath.endpoints`). Only the core (the footprint
when there is none) refuses an end point and may not be entered by its way. The way out is
the shortest of

* **horizontal**: at the point's altitude, the 2-D way out of that level's grown footprints
  (:func:`igpath.endpoints.way_out`: the shortest polyline that enters no footprint), when
  the point lies outside every footprint there;
* **down** / **up**: straight down or up to the nearest level where the (x, y) is free,
  when that vertical leg enters no prism (a point under a zone's floor, within β of it,
  descends to ``bottom - β``).

Planning then starts (ends) at the way's free end; the 3-D checker excuses exactly these
legs from the clearance (they must still enter no prism) and the clearance they keep is
measured and reported. A point inside a prism is an error that names it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely

from ..endpoints import way_out
from ..errors import InvalidInputError
from ..options import ObstacleModel
from .model import PrismModel, as_point3

__all__ = ["End3D", "resolve_end", "margin_note_3d", "way_enters", "way_clearance"]


@dataclass(frozen=True)
class End3D:
    """A checked 3-D start or goal, with its way out of a clearance margin when it lies in one.

    Attributes
    ----------
    role : str
        ``"start"`` or ``"goal"``.
    point : numpy.ndarray
        The point as given, shape (3,).
    way : numpy.ndarray
        From the point to the first free point, shape (K, 3) (world coordinates); one row
        when the point is free.
    direction : str
        ``""`` (free), ``"horizontal"``, ``"down"`` or ``"up"``.
    cover : str
        The prisms whose clearance it lay within (``""`` when free).
    """

    role: str
    point: np.ndarray
    way: np.ndarray
    direction: str = ""
    cover: str = ""

    @property
    def in_margin(self) -> bool:
        """True when the point lies in a clearance margin and needs the way out."""
        return len(self.way) > 1

    @property
    def free(self) -> np.ndarray:
        """Where planning starts (or ends): the way's last point."""
        return self.way[-1]

    @property
    def way_length(self) -> float:
        """Length of the way out (0 when free)."""
        return float(np.linalg.norm(np.diff(self.way, axis=0), axis=1).sum())


def _under(model: PrismModel, xy: np.ndarray, obstacle_model: ObstacleModel) -> list[int]:
    """Prisms whose core (as the model has it) has (x, y) in its interior."""
    shapes, owners = model.cores(obstacle_model)
    if len(shapes) == 0:
        return []
    hits = shapes.tree.query(shapely.points(xy), predicate="within")
    return sorted(set(owners[hits].tolist()))


def _names(model: PrismModel, prisms: list[int]) -> str:
    """Name prisms for a message: ``prism 3``, ``prisms 3, 4``, or the model's labels."""
    if model.labels is not None:
        return " and ".join(dict.fromkeys(model.labels[i] for i in prisms))
    return ("prism " if len(prisms) == 1 else "prisms ") + ", ".join(map(str, prisms))


def _free_at(model: PrismModel, xy: np.ndarray, z: float,
             obstacle_model: ObstacleModel) -> bool:
    """Return True when (x, y) lies outside every grown footprint of the level at ``z``."""
    env = model.level_environment(model.blocking(z))
    return not len(env.planning_obstacles(obstacle_model).containing(env.to_local(xy)))


def resolve_end(model: PrismModel, point: Any, role: str,
                obstacle_model: ObstacleModel = ObstacleModel.HULL, *,
                margin: bool = True) -> End3D:
    """Check a 3-D start or goal and find its way out of a clearance margin.

    Parameters
    ----------
    model : PrismModel
        The prisms, band and clearances.
    point : array_like
        ``(x, y, z)``.
    role : str
        ``"start"`` or ``"goal"``, for messages.
    obstacle_model : ObstacleModel
        The footprints' model.
    margin : bool
        Whether a point in a clearance margin is accepted (with its way out); False refuses
        it.

    Returns
    -------
    End3D

    Raises
    ------
    InvalidInputError
        If it is not a finite 3-D point, lies outside the band or the bounds, inside a
        prism (naming it), or in a margin with no way out that enters no prism (or at all,
        with ``margin=False``).
    """
    p = as_point3(point, role)
    lo, hi = model.band
    if not lo <= p[2] <= hi:
        raise InvalidInputError(
            f"{role}: altitude {p[2]:g} lies outside the band [{lo:g}, {hi:g}]")
    model.bounds_env.check_endpoint(p[:2], role)
    z = float(p[2])
    blocking = model.blocking(z)
    env = model.level_environment(blocking)
    covers = env.planning_obstacles(obstacle_model)
    inside = covers.containing(env.to_local(p[:2]))
    if not len(inside):
        return End3D(role, p, p[None, :].copy())
    under = _under(model, p[:2], obstacle_model)
    solid = [i for i in under if model.prisms[i].bottom < z < model.prisms[i].top]
    if solid:
        raise InvalidInputError(f"{role}: {p.tolist()} lies inside "
                                f"{_names(model, solid)}")
    # Inside an obstacle of the level as the model has it (touching covers merged into one,
    # with no way between them), of a prism whose solid part is at this altitude. Prisms
    # with cores: the cores alone decide (``solid`` above); a way out may pass between them.
    reference = env.reference_obstacles(obstacle_model)
    hits = [] if model.has_cores else reference.containing(env.to_local(p[:2])).tolist()
    for k in hits:
        sources = tuple(s for s in reference.sources[k]
                        if model.prisms[blocking[s]].bottom < z < model.prisms[blocking[s]].top)
        if sources:
            raise InvalidInputError(f"{role}: {p.tolist()} lies inside "
                                    f"{model.prism_names(blocking, reference.sources[k])}")
    cover = model.prism_names(blocking, covers.sources[int(inside[0])])
    text = (f"{role}: {p.tolist()} lies within the clearance (horizontal {model.alpha:g}, "
            f"vertical {model.beta:g}) of {cover}")
    if not margin:
        raise InvalidInputError(text)
    ways = _candidate_ways(model, p, under, blocking, obstacle_model, text)
    if not ways:
        raise InvalidInputError(f"{text}, and every way out of it enters a prism or leaves "
                                "the band")
    length, direction, way = min(ways, key=lambda w: w[0])
    return End3D(role, p, way, direction, cover)


def _candidate_ways(model: PrismModel, p: np.ndarray, under: list[int],
                    blocking: tuple[int, ...], obstacle_model: ObstacleModel, text: str
                    ) -> list[tuple[float, str, np.ndarray]]:
    """Return the horizontal, downward and upward ways out that exist, with their lengths."""
    z = float(p[2])
    ways: list[tuple[float, str, np.ndarray]] = []
    if not set(under) & set(blocking):  # outside every footprint here: may move sideways
        env = model.level_environment(blocking)
        try:
            flat = way_out(env.to_local(p[:2]), env.planning_obstacles(obstacle_model),
                           model.level_cores(blocking, obstacle_model), origin=env.origin,
                           what=text)
        except InvalidInputError:
            flat = None
        if flat is not None:
            world = env.to_world(flat)
            world[0] = p[:2]
            way = np.column_stack([world, np.full(len(world), z)])
            ways.append((float(np.linalg.norm(np.diff(way, axis=0), axis=1).sum()),
                         "horizontal", way))
    levels = model.levels(z, z)
    for direction, candidates in (("down", levels[levels < z][::-1]),
                                  ("up", levels[levels > z])):
        for level in candidates.tolist():
            if _enters(model, under, z, level):
                break  # a prism above (below) the point closes this direction
            if _free_at(model, p[:2], level, obstacle_model):
                ways.append((abs(level - z), direction, np.array([p, [p[0], p[1], level]])))
                break
    return ways


def _enters(model: PrismModel, under: list[int], z1: float, z2: float) -> bool:
    """Return True when a vertical leg from z1 to z2 enters a prism ``under`` it."""
    lo, hi = min(z1, z2), max(z1, z2)
    return any(model.prisms[i].bottom < hi and model.prisms[i].top > lo for i in under)


def way_enters(model: PrismModel, way: np.ndarray, obstacle_model: ObstacleModel) -> str:
    """Return why a way out enters a prism (``""`` when it enters none).

    Horizontal legs may not enter a footprint of a prism that blocks their altitude with
    its solid part (``bottom < z < top``); vertical legs may not pass through a prism whose
    footprint holds their (x, y).
    """
    for a, b in zip(way[:-1], way[1:], strict=True):
        if a[2] != b[2]:
            if not np.array_equal(a[:2], b[:2]):
                return "a leg of the way out is neither horizontal nor vertical"
            if _enters(model, _under(model, a[:2], obstacle_model), float(a[2]), float(b[2])):
                return f"the way out at ({a[0]:.6g}, {a[1]:.6g}) passes through a prism"
            continue
        shapes, owners = model.cores(obstacle_model)
        z = float(a[2])
        leg = shapely.linestrings([a[:2], b[:2]]) if np.any(a[:2] != b[:2]) else \
            shapely.points(a[:2])
        for k in shapes.tree.query(leg, predicate="intersects").tolist():
            prism = model.prisms[int(owners[k])]
            if prism.bottom < z < prism.top and shapely.relate_pattern(
                    leg, shapes.geoms[k], "T********"):
                return f"the way out at altitude {z:g} enters {_names(model, [int(owners[k])])}"
    return ""


def way_clearance(model: PrismModel, way: np.ndarray, obstacle_model: ObstacleModel
                  ) -> tuple[float, float]:
    """Return the clearance a way out keeps: (horizontal, vertical) to the prisms it is near.

    Over the prisms whose margin the way enters (within α horizontally of the footprint and
    within β vertically of its solid part): the smallest vertical gap to those it passes
    under or over, and the smallest horizontal distance to those it passes beside (at their
    altitudes), measured to its core (see :meth:`PrismModel.cores`). Each is ``inf`` when no
    prism is that near.
    """
    shapes, owners = model.shapes(obstacle_model)
    cores, core_owners = model.cores(obstacle_model)
    horizontal = vertical = math.inf
    for a, b in zip(way[:-1], way[1:], strict=True):
        z1, z2 = float(a[2]), float(b[2])
        met = model.meeting(z1, z2) if z1 != z2 else np.array(
            [p.bottom - model.beta < z1 < p.top + model.beta for p in model.prisms], dtype=bool)
        leg = shapely.linestrings([a[:2], b[:2]]) if np.any(a[:2] != b[:2]) else \
            shapely.points(a[:2])
        for k in np.flatnonzero(met[owners]).tolist():
            d = float(shapely.distance(leg, shapes.geoms[k]))
            prism = model.prisms[int(owners[k])]
            gap = max(prism.bottom - max(z1, z2), min(z1, z2) - prism.top)
            if gap >= model.beta or d >= model.alpha:
                continue  # this prism's margin is not entered
            if gap > 0:
                vertical = min(vertical, gap)
            elif model.has_cores:
                own = cores.geoms[core_owners == owners[k]]
                horizontal = min(horizontal, float(shapely.distance(leg, own).min()))
            else:
                horizontal = min(horizontal, d)
    return horizontal, vertical


def margin_note_3d(end: End3D, kept: tuple[float, float]) -> str:
    """Say how a 3-D end point in a clearance margin was left (or reached).

    Parameters
    ----------
    end : End3D
        The end point, in a margin.
    kept : (float, float)
        The horizontal and vertical clearance its way keeps (:func:`way_clearance`).

    Returns
    -------
    str
    """
    how = "left" if end.role == "start" else "reached"
    direction = {"horizontal": "sideways", "down": "from below", "up": "from above"}
    if end.role == "start":
        direction = {"horizontal": "sideways", "down": "downwards", "up": "upwards"}
    parts = []
    if math.isfinite(kept[0]):
        parts.append(f"horizontal {kept[0]:.3g}")
    if math.isfinite(kept[1]):
        parts.append(f"vertical {kept[1]:.3g}")
    reduced = ", ".join(parts) if parts else "none lost"
    return (f"{end.role} lay within the clearance of {end.cover}; {how} by the shortest way "
            f"({end.way_length:.3g}, {direction[end.direction]}); clearance reduced to "
            f"{reduced}")
