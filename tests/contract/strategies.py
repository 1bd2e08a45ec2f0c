"""Hypothesis strategies for planning scenarios that stress the geometry.

A scene is drawn in a unit frame (obstacles inside roughly [0, 20]²) and then mapped to the
world by ``world = offset + scale * unit``, so the same shapes are exercised near the origin,
at UTM-sized coordinates (offset (5e5, 4e6)) and at tiny and huge scales. The clearance
scales with the scene.

Obstacle kinds: random convex polygons, star-shaped concave polygons, axis-aligned rectangles
with collinear vertices along their edges, rows of boxes whose edges lie on one line, pairs
that nearly touch (gaps of 1e-9 to 1e-3 of the scale) and pairs that share a vertex. Start
and goal are random points, obstacle vertices or points on obstacle edges (pushed out by the
clearance, so they sit on the boundary of the clearance zone).

Enclosures (:func:`enclosures`, for the ``polygon`` model): a frame of two concave U-shaped
halves (overlapping, touching, or with two slits between their tips) or one C-shaped polygon
with a slit, and an end point inside it. Whether a path exists depends on the slit and the
clearance: slits are either clearly narrower than twice the clearance (no path) or clearly
wider, so :func:`enclosure_is_open` knows the answer by construction.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from hypothesis import strategies as st

from igpath.bench.large import grid_obstacles  # one copy, shared with `igpath bench large`

__all__ = [
    "Scene",
    "SCALES",
    "OFFSETS",
    "convex_polygons",
    "concave_polygons",
    "collinear_rectangles",
    "box_rows",
    "near_touching_pairs",
    "shared_vertex_pairs",
    "obstacle_groups",
    "scenes",
    "grid_obstacles",
    "enclosure_rings",
    "enclosure_is_open",
    "enclosure_scene",
    "enclosures",
    "ENCLOSURE_KINDS",
]

#: The world scales a unit scene is mapped to.
SCALES = (1e-3, 1.0, 1e3)
#: Offsets: near the origin and UTM-sized (easting 5e5, northing 4e6).
OFFSETS = ((0.0, 0.0), (-3.0e-7, 2.0e-7), (5.0e5, 4.0e6))

_SLOTS = 48  # angular slots for polygon vertices: distinct slots never make zero area


@dataclass
class Scene:
    """One drawn planning problem, in world coordinates.

    Attributes
    ----------
    obstacles : list of numpy.ndarray
        Raw obstacle rings (possibly concave, with collinear or shared vertices).
    start, goal : numpy.ndarray
        Query end points.
    clearance : float
        The safety threshold α, already scaled.
    bounds : tuple of 4 floats
        A box around everything.
    scale : float
        World units per unit-frame unit.
    offset : numpy.ndarray
        World position of the unit frame's origin.
    kinds : list of str
        What was drawn (for failure reports).
    """

    obstacles: list[np.ndarray]
    start: np.ndarray
    goal: np.ndarray
    clearance: float
    bounds: tuple[float, float, float, float]
    scale: float
    offset: np.ndarray
    kinds: list[str] = field(default_factory=list)

    def __repr__(self) -> str:  # hypothesis prints this for a falsifying example
        obs = [o.tolist() for o in self.obstacles]
        return (f"Scene(kinds={self.kinds}, scale={self.scale!r}, offset={self.offset.tolist()}, "
                f"clearance={self.clearance!r}, start={self.start.tolist()}, "
                f"goal={self.goal.tolist()}, obstacles={obs})")


def _coord(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


@st.composite
def convex_polygons(draw: st.DrawFn, lo: float = 1.0, hi: float = 19.0) -> np.ndarray:
    """A random convex polygon (counter-clockwise) in the unit frame."""
    r = draw(_coord(0.3, 3.0))
    cx, cy = draw(_coord(lo + r, hi - r)), draw(_coord(lo + r, hi - r))
    slots = draw(st.lists(st.integers(0, _SLOTS - 1), min_size=3, max_size=9, unique=True))
    slots.sort()
    # Distinct slots can still lie on one half circle; add the opposite slot to keep area.
    if max(np.diff(slots + [slots[0] + _SLOTS])) >= _SLOTS // 2:
        slots = sorted({*slots, (slots[0] + _SLOTS // 2 + 1) % _SLOTS})
    angles = np.array(slots) * (2 * math.pi / _SLOTS)
    radii = r * np.array(draw(st.lists(_coord(0.8, 1.0), min_size=len(slots),
                                       max_size=len(slots))))
    pts = np.column_stack([cx + radii * np.cos(angles), cy + radii * np.sin(angles)])
    return pts


@st.composite
def concave_polygons(draw: st.DrawFn, lo: float = 1.0, hi: float = 19.0) -> np.ndarray:
    """A star-shaped concave polygon: alternating outer and inner radii around a centre."""
    r = draw(_coord(0.5, 3.0))
    cx, cy = draw(_coord(lo + r, hi - r)), draw(_coord(lo + r, hi - r))
    points = draw(st.integers(3, 8))
    inner = draw(_coord(0.2, 0.6))
    twist = draw(_coord(0.0, 1.0))
    k = np.arange(2 * points)
    angles = (k + twist) * (math.pi / points)
    radii = np.where(k % 2 == 0, r, r * inner)
    return np.column_stack([cx + radii * np.cos(angles), cy + radii * np.sin(angles)])


@st.composite
def collinear_rectangles(draw: st.DrawFn) -> np.ndarray:
    """An axis-aligned rectangle with extra vertices along its edges (collinear rows)."""
    x0, y0 = draw(_coord(1.0, 15.0)), draw(_coord(1.0, 15.0))
    w, h = draw(_coord(0.2, 4.0)), draw(_coord(0.2, 4.0))
    extra = draw(st.integers(1, 4))
    xs = x0 + w * np.linspace(0.0, 1.0, extra + 2)
    bottom = np.column_stack([xs, np.full_like(xs, y0)])
    top = np.column_stack([xs[::-1], np.full_like(xs, y0 + h)])
    return np.vstack([bottom, top])


@st.composite
def box_rows(draw: st.DrawFn) -> list[np.ndarray]:
    """Axis-aligned boxes whose bottom edges lie on one horizontal line."""
    y0 = draw(_coord(2.0, 15.0))
    n = draw(st.integers(2, 4))
    x = draw(_coord(1.0, 4.0))
    boxes = []
    for _ in range(n):
        w, h = draw(_coord(0.3, 2.0)), draw(_coord(0.3, 3.0))
        boxes.append(np.array([[x, y0], [x + w, y0], [x + w, y0 + h], [x, y0 + h]]))
        x += w + draw(_coord(0.0, 2.0))  # a gap of 0 makes them share an edge
    return boxes


@st.composite
def near_touching_pairs(draw: st.DrawFn) -> list[np.ndarray]:
    """Two boxes separated by a gap of 1e-9 to 1e-3 (vertical or horizontal)."""
    gap = 10.0 ** draw(_coord(-9.0, -3.0))
    x0, y0 = draw(_coord(2.0, 12.0)), draw(_coord(2.0, 12.0))
    w, h = draw(_coord(0.5, 3.0)), draw(_coord(0.5, 3.0))
    a = np.array([[x0, y0], [x0 + w, y0], [x0 + w, y0 + h], [x0, y0 + h]])
    if draw(st.booleans()):
        b = a + np.array([w + gap, draw(_coord(-h / 2, h / 2))])
    else:
        b = a + np.array([draw(_coord(-w / 2, w / 2)), h + gap])
    return [a, b]


@st.composite
def shared_vertex_pairs(draw: st.DrawFn) -> list[np.ndarray]:
    """Two triangles that share exactly one vertex."""
    px, py = draw(_coord(4.0, 16.0)), draw(_coord(4.0, 16.0))
    p = np.array([px, py])
    a = np.array([p, p + [-2.0, -0.5], p + [-1.5, -2.0]])
    b = np.array([p, p + [2.0, 0.5], p + [1.5, 2.0]])
    return [a, b]


def obstacle_groups() -> st.SearchStrategy[tuple[str, list[np.ndarray]]]:
    """One group of obstacles of a named kind, in the unit frame."""
    return st.one_of(
        convex_polygons().map(lambda p: ("convex", [p])),
        concave_polygons().map(lambda p: ("concave", [p])),
        collinear_rectangles().map(lambda p: ("collinear", [p])),
        box_rows().map(lambda ps: ("row", ps)),
        near_touching_pairs().map(lambda ps: ("near-touching", ps)),
        shared_vertex_pairs().map(lambda ps: ("shared-vertex", ps)),
    )


def _outward_normal(ring: np.ndarray, i: int) -> np.ndarray:
    """Unit normal of edge i → i+1 pointing away from the ring's centroid."""
    a, b = ring[i], ring[(i + 1) % len(ring)]
    d = b - a
    n = np.array([d[1], -d[0]]) / math.hypot(d[0], d[1])
    mid = (a + b) / 2
    return n if np.dot(mid - ring.mean(axis=0), n) >= 0 else -n


@st.composite
def _endpoint(draw: st.DrawFn, obstacles: list[np.ndarray], push: float) -> tuple[str, np.ndarray]:
    kinds = ["random"] + (["vertex", "edge"] if obstacles else [])
    kind = draw(st.sampled_from(kinds))
    if kind == "random":
        return kind, np.array([draw(_coord(-1.0, 21.0)), draw(_coord(-1.0, 21.0))])
    ring = obstacles[draw(st.integers(0, len(obstacles) - 1))]
    i = draw(st.integers(0, len(ring) - 1))
    a, b = ring[i], ring[(i + 1) % len(ring)]
    if np.array_equal(a, b):
        return "vertex", a.copy()
    n = _outward_normal(ring, i)
    if kind == "vertex":
        return kind, a + push * n
    t = draw(st.sampled_from([0.5, 0.25])) if draw(st.booleans()) else draw(_coord(0.0, 1.0))
    return kind, a + t * (b - a) + push * n


@st.composite
def scenes(draw: st.DrawFn, max_groups: int = 6, clearances: tuple[float, ...] = (0.0, 0.1, 0.5),
           scales: tuple[float, ...] = SCALES,
           offsets: tuple[tuple[float, float], ...] = OFFSETS) -> Scene:
    """A whole scene: obstacle groups, a clearance, start and goal, mapped to the world.

    Parameters
    ----------
    max_groups : int
        Most obstacle groups drawn (0 groups is a scene without obstacles).
    clearances : tuple of float
        Unit-frame clearances to choose from.
    scales, offsets : tuple
        World mappings to choose from.
    """
    # Hypothesis favours boundary values, so the rare branches test a value in the middle.
    empty = draw(st.integers(0, 9)) == 5  # about one scene in ten has no obstacles
    groups = [] if empty else draw(st.lists(obstacle_groups(), min_size=1, max_size=max_groups))
    kinds = [k for k, _ in groups]
    unit_obstacles = [p for _, ps in groups for p in ps]
    clearance = draw(st.sampled_from(clearances))
    # Endpoints on a vertex or an edge are pushed out just past the clearance zone's edge.
    push = clearance * (1 + 1e-6)
    k_s, start = draw(_endpoint(unit_obstacles, push))
    k_g, goal = draw(_endpoint(unit_obstacles, push))
    if unit_obstacles and draw(st.integers(0, 3)) != 2:
        # Put the goal behind an obstacle, seen from the start, so the query needs detours.
        centre = unit_obstacles[draw(st.integers(0, len(unit_obstacles) - 1))].mean(axis=0)
        stretch = draw(st.sampled_from([1.0, 1.5, 3.0]))
        goal, k_g = centre + stretch * (centre - start), f"behind-obstacle-x{stretch:g}"
    if draw(st.integers(0, 19)) == 7:
        goal, k_g = start.copy(), "same-as-start"
    scale = draw(st.sampled_from(scales))
    offset = np.array(draw(st.sampled_from(offsets)))

    def world(p: np.ndarray) -> np.ndarray:
        return offset + scale * p

    everything = np.vstack([start, goal, *unit_obstacles])
    lo = world(np.minimum(everything.min(axis=0), 0.0) - 2.0)
    hi = world(np.maximum(everything.max(axis=0), 20.0) + 2.0)
    return Scene(
        obstacles=[world(p) for p in unit_obstacles],
        start=world(start),
        goal=world(goal),
        clearance=clearance * scale,
        bounds=(float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])),
        scale=scale,
        offset=offset,
        kinds=kinds + [f"start:{k_s}", f"goal:{k_g}"],
    )


#: Enclosure kinds and the slit widths (in units of the clearance α, plus a constant) they use.
ENCLOSURE_KINDS = ("two-u", "c-slit")
#: Slits as (multiple of α, constant): -0.4 overlaps the halves, 0 makes them touch, 0.8 α
#: (+ 1e-3 for the C, whose slit cannot be 0) is closed by any clearance above 0, 2 α + 1 is
#: open at any clearance.
SLITS = {"two-u": ((0.0, -0.4), (0.0, 0.0), (0.8, 0.0), (2.0, 1.0)),
         "c-slit": ((0.8, 1e-3), (2.0, 1.0))}


def enclosure_rings(kind: str, width: float, height: float, wall: float, slit: float,
                    angle: float = 0.0, centre: tuple[float, float] = (10.0, 10.0)
                    ) -> list[np.ndarray]:
    """The concave obstacles of one enclosure, in the unit frame.

    ``two-u``: two U-shaped halves of a rectangular frame (``width`` × ``height``, walls
    ``wall`` thick) whose tips are ``slit`` apart at the top and bottom walls (negative:
    they overlap; 0: they touch along the walls' cut). ``c-slit``: one C-shaped polygon, a
    frame whose right wall has a gap ``slit`` wide. Both rotated by ``angle`` about
    ``centre``.
    """
    w, h, t = width / 2, height / 2, wall
    if kind == "two-u":
        a = -slit / 2
        left = np.array([[-w, -h], [a, -h], [a, -h + t], [-w + t, -h + t], [-w + t, h - t],
                         [a, h - t], [a, h], [-w, h]])
        rings = [left, left * np.array([-1.0, 1.0])]
    elif kind == "c-slit":
        g = slit / 2
        rings = [np.array([[-w, -h], [w, -h], [w, -g], [w - t, -g], [w - t, -h + t],
                           [-w + t, -h + t], [-w + t, h - t], [w - t, h - t], [w - t, g],
                           [w, g], [w, h], [-w, h]])]
    else:
        raise ValueError(f"kind: {kind!r} is not one of {ENCLOSURE_KINDS}")
    c, s = math.cos(angle), math.sin(angle)
    rot = np.array([[c, -s], [s, c]])
    return [np.asarray(centre) + r @ rot.T for r in rings]


def enclosure_is_open(kind: str, slit: float, clearance: float) -> bool:
    """Whether the inside of an enclosure is reachable from outside, by construction."""
    del kind  # both kinds are open exactly when the slit is wider than twice the clearance
    return slit > 2 * clearance


def enclosure_scene(kind: str, slit_rule: tuple[float, float], clearance: float,
                    inside: tuple[float, float], outside_angle: float, flip: bool,
                    both_inside: bool, size: tuple[float, float, float], angle: float,
                    scale: float, offset: tuple[float, float]) -> tuple[Scene, bool]:
    """One enclosure scene in the world, and whether its query has a path (by construction).

    Parameters
    ----------
    kind : str
        One of :data:`ENCLOSURE_KINDS`.
    slit_rule : tuple of float
        (k, c): the slit is ``k * clearance + c`` (unit frame).
    clearance : float
        Unit-frame clearance.
    inside : tuple of float
        Where the inner end point lies, as fractions (-1 … 1) of the free inner half-size.
    outside_angle : float
        Direction of the outer end point from the centre.
    flip : bool
        Swap start and goal.
    both_inside : bool
        Put both end points inside (a path always exists then).
    size : tuple of float
        (width, height, wall): width and height 5 … 8, wall 0.5 … 1 (so that the inside has
        room for an end point and the C's slit fits in its wall).
    angle : float
        Rotation of the enclosure.
    scale, offset
        The world mapping.
    """
    width, height, wall = size
    slit = slit_rule[0] * clearance + slit_rule[1]
    centre = np.array([10.0, 10.0])
    rings = enclosure_rings(kind, width, height, wall, slit, angle, tuple(centre))
    c, s = math.cos(angle), math.sin(angle)
    rot = np.array([[c, -s], [s, c]])
    # Inside: in the inner box shrunk by the clearance and a margin, so it is never rejected.
    half = np.array([width / 2 - wall, height / 2 - wall]) - clearance - 0.2
    inner = centre + rot @ (np.asarray(inside) * half)
    if both_inside:
        other = centre + rot @ (-np.asarray(inside) * half)
    else:
        reach = math.hypot(width, height) / 2 + clearance + 1.0
        other = centre + reach * np.array([math.cos(outside_angle), math.sin(outside_angle)])
    start, goal = (other, inner) if not flip else (inner, other)
    exists = both_inside or enclosure_is_open(kind, slit, clearance)
    off = np.asarray(offset, dtype=float)
    lo, hi = off + scale * (centre - 12.0), off + scale * (centre + 12.0)
    scene = Scene(obstacles=[off + scale * r for r in rings], start=off + scale * start,
                  goal=off + scale * goal, clearance=clearance * scale,
                  bounds=(float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])), scale=scale,
                  offset=off, kinds=[f"enclosure:{kind}", f"slit:{slit:g}",
                                     "both-inside" if both_inside else "one-inside"])
    return scene, exists


@st.composite
def enclosures(draw: st.DrawFn, clearances: tuple[float, ...] = (0.0, 0.1, 0.5),
               scales: tuple[float, ...] = SCALES,
               offsets: tuple[tuple[float, float], ...] = OFFSETS) -> tuple[Scene, bool]:
    """An enclosure scene and whether its query has a path (see :func:`enclosure_scene`)."""
    kind = draw(st.sampled_from(ENCLOSURE_KINDS))
    return enclosure_scene(
        kind, draw(st.sampled_from(SLITS[kind])), draw(st.sampled_from(clearances)),
        (draw(_coord(-1.0, 1.0)), draw(_coord(-1.0, 1.0))), draw(_coord(0.0, 2 * math.pi)),
        draw(st.booleans()), draw(st.integers(0, 4)) == 2,
        (draw(_coord(5.0, 8.0)), draw(_coord(5.0, 8.0)), draw(_coord(0.5, 1.0))),
        draw(st.sampled_from([0.0, 0.3, math.pi / 4, 2.0])), draw(st.sampled_from(scales)),
        draw(st.sampled_from(offsets)))
