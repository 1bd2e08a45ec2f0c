"""The workspace: everything a planner may know about the obstacles, prepared once, immutable.

A :class:`Workspace` holds the three obstacle sets, in the local frame, with their validity
checkers (:class:`~igpath.obstacles.ObstacleSet`):

* the **input polygons**, as given (``input_polygons``), checked when the workspace is built
  (all at once: :func:`~igpath.obstacle_input.read_obstacles`, the errors Algorithm 1 raises);
* the **hull model**: their **convex covers** (Algorithm 1), merged where they touch
  (``covers()``), and the **grown covers**: the convex covers grown by the clearance in
  ``inflate`` mode (``grown_covers()``), which is what the convex-model planners avoid (built
  on first use; see :func:`hull_model`);
* the **polygon model**: the union of the input polygons, holes kept, and that union grown
  by the clearance (built on first use; see :func:`polygon_model`).

A workspace used with one model never builds the other (at 1e5 obstacles each takes seconds).

It also holds the local frame (``origin``), the clearance, the safety mode and the bounds.
Planners are built from a workspace, an obstacle model and their own options, and see
nothing else; the front (:class:`igpath.Environment`) keeps the planner cache, checks the
end points and every returned path.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
import shapely

from .errors import InvalidInputError
from .geometry.coercion import MAX_COORDINATE
from .geometry.inflation import DEFAULT_ARC_SEGMENTS, inflate_all, inflate_polygon
from .obstacle_input import ObstacleInput, read_obstacles
from .obstacles import ObstacleSet, convex_covers, merge_touching
from .options import (
    DEFAULT_CLEARANCE,
    ObstacleModel,
    OptionSpec,
    Safety,
    WorkspaceOptions,
    convert,
)

__all__ = ["Workspace", "as_bounds", "hull_model", "local_origin", "polygon_model"]


def as_bounds(value: Any) -> tuple[float, float, float, float] | None:
    """Return ``[xmin, ymin, xmax, ymax]`` as four floats, None for None, or raise.

    Parameters
    ----------
    value : sequence of 4 numbers or None
        The flight area.

    Returns
    -------
    tuple of 4 floats or None

    Raises
    ------
    InvalidInputError
        Unless four finite numbers with ``xmin < xmax`` and ``ymin < ymax``.
    """
    if value is None:
        return None
    try:
        items = list(value)
    except TypeError:
        items = []
    if isinstance(value, str | bytes) or len(items) != 4:
        raise InvalidInputError(f"bounds: expected [xmin, ymin, xmax, ymax], got {value!r}")
    spec = OptionSpec("number", minimum=-MAX_COORDINATE, maximum=MAX_COORDINATE)
    arr = np.array([convert(f"bounds[{k}]", v, spec) for k, v in enumerate(items)])
    xmin, ymin, xmax, ymax = (float(v) for v in arr)
    if not (xmin < xmax and ymin < ymax):
        raise InvalidInputError(f"bounds: need xmin < xmax and ymin < ymax, got {arr.tolist()}")
    return xmin, ymin, xmax, ymax


def local_origin(vertices: Sequence[np.ndarray]) -> np.ndarray:
    """Return the local frame's origin: 0, or a whole number at the centre of far-off obstacles.

    Subtracting ``o`` from ``x`` is exact when ``o/2 <= x <= 2o`` (Sterbenz), so an axis is
    shifted only when every obstacle coordinate on it is that close to the origin: then
    UTM-sized inputs keep their full precision in the local frame and obstacles come back
    unchanged. Elsewhere (a map around 0) the axis is not shifted, which is exact too; a
    shift there would round vertices by an ulp and could move a point given exactly on an
    edge to just inside the obstacle.

    Parameters
    ----------
    vertices : sequence of numpy.ndarray
        Obstacle vertex arrays, world coordinates.

    Returns
    -------
    numpy.ndarray
        Shape (2,).
    """
    if not vertices:
        return np.zeros(2)
    stacked = np.concatenate(vertices)
    lo, hi = stacked.min(axis=0), stacked.max(axis=0)
    centre = np.round((lo + hi) / 2)
    near, far = np.minimum(np.abs(lo), np.abs(hi)), np.maximum(np.abs(lo), np.abs(hi))
    same_sign = (np.sign(lo) == np.sign(centre)) & (np.sign(hi) == np.sign(centre))
    exact = same_sign & (centre != 0) & (near >= np.abs(centre) / 2) & (far <= 2 * np.abs(centre))
    return np.where(exact, centre, 0.0)


def _frozen(arr: np.ndarray) -> np.ndarray:
    arr = np.array(arr, dtype=np.float64)
    arr.flags.writeable = False
    return arr


class Workspace:
    """The obstacles, the local frame, the clearance and the bounds: prepared once, read-only.

    Parameters
    ----------
    obstacles : iterable
        Point sequences, (N, 2) arrays, or Shapely (Multi)Polygons, in any winding.
    clearance : float
        The safety threshold α, in the obstacles' units.
    safety : {"inflate", "paper"}
        How α is applied (see :class:`~igpath.Safety`).
    bounds : sequence of 4 floats, optional
        ``[xmin, ymin, xmax, ymax]`` of the flight area (world coordinates).
    arc_segments : int
        Tangent segments per quarter circle in a grown convex cover's corners (the hull
        model; the polygon model cuts each corner by one tangent edge).

    Attributes
    ----------
    clearance : float
    safety : Safety
    bounds : tuple of 4 floats or None
        World coordinates.
    origin : numpy.ndarray
        The local frame's origin (world coordinates), read-only.
    input_polygons : tuple
        The obstacles as given.
    input_count : int
        How many input obstacles there are.

    Examples
    --------
    >>> ws = Workspace([[(2, -1), (4, -1), (4, 1), (2, 1)]], clearance=0.5)
    >>> len(ws.covers()), ws.promised_clearance
    (1, 0.5)
    >>> ws.clearance = 1.0
    Traceback (most recent call last):
    ...
    AttributeError: Workspace is immutable; build a new one
    """

    def __init__(
        self,
        obstacles: Iterable[Any] = (),
        *,
        clearance: float = DEFAULT_CLEARANCE,
        safety: str | Safety = Safety.INFLATE,
        bounds: Sequence[float] | None = None,
        arc_segments: int = DEFAULT_ARC_SEGMENTS,
    ) -> None:
        opts = WorkspaceOptions(clearance=clearance, safety=safety, arc_segments=arc_segments)
        init = object.__setattr__
        init(self, "options", opts)
        init(self, "clearance", opts.clearance)
        init(self, "safety", opts.safety)
        init(self, "arc_segments", opts.arc_segments)
        init(self, "bounds", as_bounds(bounds))
        # Anything but a non-string iterable goes through as is: read_obstacles names it.
        is_sequence = isinstance(obstacles, Iterable) and not isinstance(obstacles, str | bytes)
        raw = tuple(obstacles) if is_sequence else obstacles
        # Checked now (the errors convex_covers raises), built later: the convex covers only
        # when a planner of the hull model asks (seconds at 1e4 obstacles), see _hulls.
        checked = read_obstacles(raw)
        init(self, "input_polygons", raw)
        init(self, "_input", checked)
        # The covers' vertices are input vertices, the extreme ones among them: same origin.
        init(self, "origin", _frozen(local_origin([checked.exterior_coords])
                                     if checked.count else np.zeros(2)))
        init(self, "input_count", checked.count)
        init(self, "_hull_model", None)
        init(self, "_polygon_model", None)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("Workspace is immutable; build a new one")

    def __delattr__(self, name: str) -> None:
        raise AttributeError("Workspace is immutable; build a new one")

    # -- the obstacle sets (local frame) ---------------------------------------------------------
    def covers(self, model: ObstacleModel = ObstacleModel.HULL) -> ObstacleSet:
        """Return the obstacles as the model has them, not grown: what clearance is measured to.

        ``hull``: the convex covers, merged where they touch. ``polygon``: the union of the
        input polygons, holes kept as free space.
        """
        if model is ObstacleModel.HULL:
            return self._hulls()[0]
        return self._polygons()[0]

    def grown_covers(self, model: ObstacleModel = ObstacleModel.HULL) -> ObstacleSet:
        """Return what a path may not enter: :meth:`covers` grown by α in ``inflate`` mode."""
        if model is ObstacleModel.HULL:
            return self._hulls()[1]
        return self._polygons()[1]

    def _hulls(self) -> tuple[ObstacleSet, ObstacleSet]:
        """Return the hull model (covers, grown covers), built on first use."""
        if self._hull_model is None:
            built = hull_model(self.input_polygons, self.origin, self.clearance, self.safety,
                               self.arc_segments)
            object.__setattr__(self, "_hull_model", built)  # a cache: still logically immutable
        return self._hull_model

    def _polygons(self) -> tuple[ObstacleSet, ObstacleSet]:
        """Return the polygon model (covers, grown covers), built on first use."""
        if self._polygon_model is None:
            grow = self.clearance if self.safety is Safety.INFLATE else 0.0
            built = polygon_model(self._input, self.origin, grow)  # tangent corners
            object.__setattr__(self, "_polygon_model", built)  # a cache: still logically immutable
        return self._polygon_model

    @property
    def merged(self) -> list[tuple[int, ...]]:
        """Groups of input obstacle indices that were merged into one grown cover."""
        return [src for src in self.grown_covers().sources if len(src) > 1]

    @property
    def promised_clearance(self) -> float:
        """The clearance every path keeps: α in ``inflate`` mode, 0 in ``paper`` mode."""
        return self.clearance if self.safety is Safety.INFLATE else 0.0

    @property
    def detour_shift(self) -> float:
        """How far the paper's rule moves each detour point: α in ``paper`` mode, else 0."""
        return self.clearance if self.safety is Safety.PAPER else 0.0

    # -- the local frame ----------------------------------------------------------------------
    def to_local(self, points: np.ndarray) -> np.ndarray:
        """World coordinates → the local planning frame."""
        return np.asarray(points, dtype=np.float64) - self.origin

    def to_world(self, points: np.ndarray) -> np.ndarray:
        """Convert the local planning frame to world coordinates."""
        return np.asarray(points, dtype=np.float64) + self.origin

    def local_bounds(self) -> tuple[np.ndarray, np.ndarray] | None:
        """Return the bounds' lower-left and upper-right corners in the local frame, or None."""
        if self.bounds is None:
            return None
        xmin, ymin, xmax, ymax = self.bounds
        return self.to_local(np.array([xmin, ymin])), self.to_local(np.array([xmax, ymax]))


def hull_model(raw: Iterable[Any], origin: np.ndarray, clearance: float, safety: Safety,
               arc_segments: int = DEFAULT_ARC_SEGMENTS) -> tuple[ObstacleSet, ObstacleSet]:
    """Return the paper's obstacle model: convex covers merged where they touch, and grown.

    Parameters
    ----------
    raw : iterable
        The raw obstacles, as :class:`Workspace` takes them (already checked).
    origin : numpy.ndarray
        The local frame's origin, subtracted from every vertex.
    clearance : float
        The safety threshold α.
    safety : Safety
        In ``inflate`` mode (and α > 0) the covers are grown by α.
    arc_segments : int
        Segments per quarter circle of a grown cover's corners.

    Returns
    -------
    covers, grown : ObstacleSet
        The convex covers (Algorithm 1), merged where they touch, and what the convex-model
        planners avoid: those grown by α and merged again (the covers themselves in
        ``paper`` mode).
    """
    world_hulls, sources = convex_covers(raw)
    hulls, hull_sources = merge_touching([h - origin for h in world_hulls], sources)
    covers = ObstacleSet.from_convex(hulls, hull_sources)
    if safety is not Safety.INFLATE or clearance <= 0:
        return covers, covers
    grown = inflate_all(hulls, clearance, arc_segments)
    grown, grown_sources = merge_touching(grown, hull_sources)
    return covers, ObstacleSet.from_convex(grown, grown_sources)


def polygon_model(
    raw: Iterable[Any] | ObstacleInput, origin: np.ndarray, clearance: float,
    quad_segs: int | None = None
) -> tuple[ObstacleSet, ObstacleSet]:
    """Return the original polygons as obstacles: their union, holes kept, grown by α.

    Parameters
    ----------
    raw : iterable or ObstacleInput
        The raw obstacles, as :class:`Workspace` takes them, or as
        :func:`~igpath.obstacle_input.read_obstacles` has read them.
    origin : numpy.ndarray
        The local frame's origin, subtracted from every coordinate.
    clearance : float
        Growth (0 for none).
    quad_segs : int, optional
        None (default): each convex corner cut by one edge tangent to the clearance circle;
        an int: rounded corners with that many segments per quarter circle (see
        :func:`~igpath.geometry.inflation.inflate_polygon`).

    Returns
    -------
    covers, grown : ObstacleSet
        The union of the polygons (what clearance is measured to) and the union grown by
        ``clearance`` (what a path may not enter); each part (a polygon with its holes) is
        one obstacle, ``vertices`` is None.

    Raises
    ------
    InvalidInputError
        On bad obstacles (as :class:`Workspace`), or one whose repaired polygon has no area
        (a ring that folds onto itself).

    Notes
    -----
    An invalid polygon (a self-intersecting ring) is repaired with ``make_valid``; its
    polygonal parts, nested ones too, are the obstacle. The growth is
    :func:`~igpath.geometry.inflation.inflate_polygon`. Every step is one array call over all
    the obstacles (a Python loop over 1e5 of them took most of the time).
    """
    checked = raw if isinstance(raw, ObstacleInput) else read_obstacles(raw)
    geoms = checked.polygons(np.asarray(origin, dtype=np.float64))
    invalid = np.flatnonzero(~shapely.is_valid(geoms))
    if len(invalid):
        geoms[invalid] = shapely.make_valid(geoms[invalid])
    parts, owners = _polygonal_parts(geoms)
    area = np.bincount(owners, weights=shapely.area(parts), minlength=checked.count)
    flat = np.flatnonzero(~(area > 0))
    if len(flat):
        raise InvalidInputError(f"obstacle {int(flat[0])}: zero area")
    from .navmesh.clusters import union_by_cluster

    # Per overlapping cluster, not one union_all of everything (seconds vs. minutes at 1e5).
    union = union_by_cluster(parts) if len(parts) else shapely.Polygon()
    reference = _polygon_set(union, parts, owners)
    if clearance <= 0 or union.is_empty:
        return reference, reference
    try:
        grown = inflate_polygon(union, clearance, quad_segs)
    except ValueError:  # pragma: no cover - GEOS would have to change its buffer
        raise InvalidInputError(f"obstacles: GEOS could not grow the polygons by the clearance "
                                f"{clearance:g} and keep it (a needle-thin part at these "
                                "coordinates?)") from None
    return reference, _polygon_set(grown, parts, owners)


def _polygonal_parts(geoms: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return the Polygons inside ``geoms`` (collections opened, nested ones too), with owners.

    ``make_valid`` may return a GeometryCollection holding a MultiPolygon: its polygons are
    as much the obstacle as a top-level one.
    """
    parts, owners = shapely.get_parts(geoms, return_index=True)
    while True:
        kind = shapely.get_type_id(parts)
        nested = (kind == 6) | (kind == 7)
        if not nested.any():
            break
        inner, at = shapely.get_parts(parts[nested], return_index=True)
        keep = ~nested
        parts = np.concatenate([parts[keep], inner])
        owners = np.concatenate([owners[keep], owners[nested][at]])
    polygon = shapely.get_type_id(parts) == 3
    order = np.argsort(owners[polygon], kind="stable")
    return parts[polygon][order], owners[polygon][order]


def _polygon_set(union: shapely.Geometry, inputs: np.ndarray, owners: np.ndarray
                 ) -> ObstacleSet:
    """Return the parts of ``union`` as an ObstacleSet, each tagged with its inputs."""
    polys = shapely.get_parts(union)
    geoms = np.asarray(polys[shapely.get_type_id(polys) == 3], dtype=object)
    if len(geoms) == 0:
        return ObstacleSet(geoms, [])
    tree = shapely.STRtree(geoms)
    member, part = tree.query(np.asarray(inputs, dtype=object), predicate="intersects")
    # Distinct (part, input) pairs, sorted by part then input: one run of inputs per part.
    width = int(owners.max()) + 1 if len(owners) else 1
    pairs = np.unique(part.astype(np.int64) * width + owners[member])
    which, who = pairs // width, (pairs % width).tolist()
    cuts = np.searchsorted(which, np.arange(len(geoms) + 1)).tolist()
    sources = [tuple(who[a:b]) for a, b in zip(cuts[:-1], cuts[1:], strict=True)]
    return ObstacleSet(geoms, sources)
