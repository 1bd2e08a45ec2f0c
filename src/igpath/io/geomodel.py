"""The zones as one obstacle model flies them: their map shapes and the planning obstacles.

:class:`~igpath.io.geoenv.GeoEnvironment` projects the zones once; each obstacle model
then has its own shapes in map metres (see :mod:`igpath.io.geoenv` for the guarantee they
serve):

* ``hull`` (the paper's model): each zone polygon is the convex hull of its projected,
  densified exterior ring;
* ``polygon`` (the zones' exact shapes): the projected, densified polygon itself, concave,
  holes kept as free airspace (a ring that crosses itself is repaired: its shells unioned,
  its holes taken out).

Either way zone *i*'s true edges lie within ``bulge[i]`` of its map shape (an edge's image
bows off its chord by at most that), the shape is grown by ``m_i − α`` — with
:func:`~igpath.geometry.inflate_convex` for a hull, :func:`~igpath.geometry.inflation.
inflate_polygon` for a polygon, each keeping at least that distance — and the grown shapes
are the obstacles of one :class:`~igpath.Environment` with clearance α, whose model grows
them by α once more.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import shapely

from ..environment import Environment
from ..errors import InvalidInputError
from ..geometry.hull import convex_hull
from ..geometry.inflation import inflate_convex, inflate_polygon
from ..geometry.predicates import vector_cross
from ..obstacles import ObstacleSet
from ..options import ObstacleModel, Safety
from .geojson import NoFlyZone
from .projection import LocalProjection

__all__ = ["ZoneModel", "build_zone_model", "densify_ring", "lonlat_shape", "EDGE_ALLOWANCE_M",
           "EDGE_PIECE_BOW_M"]

#: Absolute allowance (metres) added to every map clearance: edge curvature and rounding.
EDGE_ALLOWANCE_M = 0.01

#: Zone edges are split until each piece's curved image bows about this much (metres) off its
#: chord; what is left (measured) is added to that zone's clearance.
EDGE_PIECE_BOW_M = 0.01

#: ``densify(ring) -> (xy, bulge)``: a lon/lat ring projected with its edges split, and how
#: far the true edges may lie off the pieces' chords (metres).
Densify = Callable[[np.ndarray], tuple[np.ndarray, float]]


@dataclass(frozen=True, eq=False)
class ZoneModel:
    """The zones prepared for one obstacle model.

    Attributes
    ----------
    model : ObstacleModel
        ``hull`` or ``polygon``.
    env : Environment
        The planning obstacles (each zone polygon grown by ``map_clearance[i] − α``) with
        clearance α; plan on it with ``model=model``.
    zone_geoms : list of shapely.Geometry
        Per zone, its map shape (metres, the projection's frame): what every route is
        checked against.
    zone_set : ObstacleSet
        The same shapes, one obstacle per zone polygon (sources ``(zone,)``), in the
        environment's local frame: what a way out of a clearance margin may not enter.
    part_zone : list of int
        The zone behind each input obstacle of ``env``.
    bulge : list of float
        Per zone, how far its true edges may lie outside its map shape (metres).
    map_clearance : list of float
        Per zone, the clearance kept in the map: ``c_i·k + ε + bulge[i]``.
    """

    model: ObstacleModel
    env: Environment
    zone_geoms: list[shapely.Geometry]
    zone_set: ObstacleSet
    part_zone: list[int]
    bulge: list[float]
    map_clearance: list[float]

    def zone_of(self, obstacle_sources: Sequence[int]) -> list[int]:
        """Return the zones (indices) behind an obstacle's sources (several if merged)."""
        return sorted({self.part_zone[i] for i in obstacle_sources})

    def outlines(self) -> list[np.ndarray]:
        """Return the rings a route keeps outside (the grown zones), map metres."""
        ws = self.env.workspace
        rings = shapely.get_rings(np.asarray(ws.grown_covers(self.model).geoms, dtype=object))
        return [np.asarray(r.coords)[:-1] + ws.origin for r in rings]


def build_zone_model(model: ObstacleModel, zones: Sequence[NoFlyZone],
                     zone_clearance: Sequence[float], scale: float, global_clearance: float,
                     densify: Densify) -> ZoneModel:
    """Return the zones as ``model`` flies them.

    Parameters
    ----------
    model : ObstacleModel
        ``hull`` or ``polygon``.
    zones : sequence of NoFlyZone
        The zones (lon/lat).
    zone_clearance : sequence of float
        Each zone's clearance, metres.
    scale : float
        The projection's largest scale factor ``k`` over the scenario.
    global_clearance : float
        The clearance without zones (sets α when there are none).
    densify : callable
        Projects a lon/lat ring, edges split (see :data:`Densify`).

    Returns
    -------
    ZoneModel

    Raises
    ------
    InvalidInputError
        On a degenerate zone polygon (naming the zone, and the polygon of a MultiPolygon).
    """
    shapes: list[np.ndarray | shapely.Geometry] = []
    part_zone: list[int] = []
    bulge = [0.0] * len(zones)
    for z, zone in enumerate(zones):
        for k, ring in enumerate(zone.rings):
            what = zone.label if len(zone.rings) == 1 else f"{zone.label} (polygon {k})"
            xy, edge_bulge = densify(ring)
            hull = convex_hull(xy, what)  # both models refuse a degenerate zone alike
            bulge[z] = max(bulge[z], edge_bulge)
            if model is ObstacleModel.HULL:
                shapes.append(hull)
            else:
                holes = [densify(h) for h in (zone.holes[k] if k < len(zone.holes) else [])]
                bulge[z] = max([bulge[z]] + [b for _, b in holes])
                shapes.append(_exact_shape(xy, [h for h, _ in holes], what))
            part_zone.append(z)
    map_clearance = [c * scale + EDGE_ALLOWANCE_M + b
                     for c, b in zip(zone_clearance, bulge, strict=True)]
    alpha = min(map_clearance, default=global_clearance * scale + EDGE_ALLOWANCE_M)
    grown = [_grown(shape, map_clearance[z] - alpha)
             for shape, z in zip(shapes, part_zone, strict=True)]
    env = Environment(grown, clearance=alpha, safety=Safety.INFLATE)
    origin = env.workspace.origin
    parts_of: list[list[int]] = [[] for _ in zones]
    for p, z in enumerate(part_zone):
        parts_of[z].append(p)
    if model is ObstacleModel.HULL:
        geoms = [shapely.MultiPolygon([shapely.Polygon(shapes[p]) for p in parts])
                 for parts in parts_of]
        zone_set = ObstacleSet.from_convex([h - origin for h in shapes],
                                           [(z,) for z in part_zone])
    else:
        geoms = [shapely.union_all([shapes[p] for p in parts]) for parts in parts_of]
        local = np.fromiter((shapely.transform(s, lambda xy: xy - origin) for s in shapes),
                            dtype=object, count=len(shapes))
        zone_set = ObstacleSet(local, [(z,) for z in part_zone])
    return ZoneModel(model, env, geoms, zone_set, part_zone, bulge, map_clearance)


def _exact_shape(shell: np.ndarray, holes: list[np.ndarray], what: str) -> shapely.Geometry:
    """Return a zone polygon as it is (valid), or repaired: shells unioned, holes taken out."""
    poly = shapely.Polygon(shell, holes)
    if not poly.is_valid:
        poly = shapely.make_valid(poly, method="structure", keep_collapsed=False)
    parts = shapely.get_parts(poly)
    parts = parts[shapely.get_type_id(parts) == 3]
    if len(parts) == 0 or float(shapely.area(poly)) <= 0.0:
        raise InvalidInputError(f"{what}: zero area")
    return parts[0] if len(parts) == 1 else shapely.multipolygons(parts)


def _grown(shape: np.ndarray | shapely.Geometry, extra: float) -> np.ndarray | shapely.Geometry:
    """Return a zone polygon grown by ``extra`` metres (keeping at least that), or as it is."""
    if extra <= 0:
        return shape
    if isinstance(shape, np.ndarray):
        return inflate_convex(shape, extra)
    return inflate_polygon(shape, extra)  # tangent corners: every edge at exactly ``extra``


def densify_ring(projection: LocalProjection, ring: np.ndarray) -> tuple[np.ndarray, float]:
    """Project a lon/lat ring, splitting edges whose curved image bows off its chord.

    A lon/lat-straight edge maps to a gently curved line (a 4 km east-west edge at 51° N
    bows ~0.35 m); the bow grows as the square of the length, so an edge whose midpoint
    bows ``b`` is cut into ``ceil(sqrt(b / EDGE_PIECE_BOW_M))`` equal pieces (in lon/lat).

    Parameters
    ----------
    projection : LocalProjection
        The scenario's projection.
    ring : numpy.ndarray
        (lon, lat) degrees, shape (N, 2), without the closing position.

    Returns
    -------
    xy : numpy.ndarray
        The piece end points, metres.
    bulge : float
        How far the true edges may lie outside the pieces' chords: 1.5 times the largest
        midpoint bow of a piece (a short piece bows like a parabola, most at its middle).
    """
    closed = np.vstack([ring, ring[:1]])
    p, q = closed[:-1], closed[1:]
    bow = _bow(projection, p, q)
    pieces = np.maximum(1, np.ceil(np.sqrt(bow / EDGE_PIECE_BOW_M))).astype(int)
    if np.any(pieces > 1):
        t = [np.arange(n)[:, None] / n for n in pieces.tolist()]
        p = np.concatenate([p[i] + ti * (q[i] - p[i]) for i, ti in enumerate(t)])
        q = np.vstack([p[1:], p[:1]])
        bow = _bow(projection, p, q)
    return projection.forward(p), 1.5 * float(bow.max())


def _bow(projection: LocalProjection, p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Map distance from the projected midpoint of each lon/lat edge p–q to its chord."""
    a, b, m = np.split(projection.forward(np.concatenate([p, q, (p + q) / 2])), 3)
    chord = b - a
    norm = np.maximum(np.hypot(chord[:, 0], chord[:, 1]), 1e-300)
    return np.abs(vector_cross(chord, m - a)) / norm


def lonlat_shape(zone: NoFlyZone) -> shapely.Geometry:
    """Return a zone as its lon/lat polygons, holes free: the zone itself (RFC 7946 edges)."""
    polys = [shapely.Polygon(ring, zone.holes[k] if k < len(zone.holes) else None)
             for k, ring in enumerate(zone.rings)]
    return shapely.MultiPolygon(polys) if len(polys) > 1 else polys[0]
