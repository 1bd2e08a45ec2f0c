"""Seeded random scenarios like the paper's: convex obstacles scattered over a square area."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import shapely

from .errors import InvalidInputError
from .geometry.hull import convex_hull
from .options import DEFAULT_CLEARANCE, OptionSpec, WorkspaceOptions, convert, convert_field
from .scenario import Scenario

__all__ = [
    "random_convex_polygon", "random_obstacles", "random_scenario", "PAPER_START",
    "BUILDING_SHAPES", "building_obstacles", "building_scenario",
]

#: Most obstacles random_obstacles places (its placement test is quadratic in the count).
MAX_RANDOM_OBSTACLES = 5000

#: Most obstacles building_obstacles places (it is linear in the count).
MAX_BUILDINGS = 1_000_000

#: Footprint shapes of building_obstacles.
BUILDING_SHAPES = ("lshape", "convex", "mixed")

#: Vertices of a convex footprint (points on an ellipse, in angular order).
_CONVEX_VERTICES = 8

#: The paper's start point.
PAPER_START = (1.0, 1.0)


def random_convex_polygon(
    rng: np.random.Generator, centre: Sequence[float], radius: float, vertices: int = 7
) -> np.ndarray:
    """Return a random convex polygon around ``centre`` with vertices within ``radius``.

    Parameters
    ----------
    rng : numpy.random.Generator
        The random source.
    centre : (float, float)
        Where the polygon sits.
    radius : float
        The largest distance of a vertex from the centre.
    vertices : int
        How many random points the hull is taken of (the polygon may have fewer).

    Returns
    -------
    numpy.ndarray
        Counter-clockwise vertices, shape (M, 2), M >= 3.
    """
    angles = np.sort(rng.uniform(0, 2 * math.pi, vertices))
    radii = radius * rng.uniform(0.55, 1.0, vertices)
    pts = np.column_stack([np.cos(angles), np.sin(angles)]) * radii[:, None] + np.asarray(centre)
    try:
        return convex_hull(pts)
    except InvalidInputError:  # vanishingly rare: all random points collinear
        return random_convex_polygon(rng, centre, radius, vertices + 1)


def random_obstacles(
    area: float,
    count: int,
    seed: int,
    *,
    radius: tuple[float, float] | None = None,
    gap: float = 1.2,
    keep_free: Sequence[Sequence[float]] = (PAPER_START,),
    free_radius: float = 1.5,
    max_tries: int = 200,
) -> list[np.ndarray]:
    """Scatter up to ``count`` non-overlapping random convex obstacles over [0, area]².

    Parameters
    ----------
    area : float
        Side of the square area.
    count : int
        Obstacles wanted; fewer are returned if they do not fit after ``max_tries`` per
        obstacle.
    seed : int
        Random seed: the same arguments always give the same obstacles.
    radius : (float, float), optional
        Range of obstacle radii; by default scaled so that ``count`` obstacles cover about a
        quarter of the area.
    gap : float
        Smallest distance between two obstacles (keep it above twice the clearance you plan
        with, or the obstacles merge once grown).
    keep_free : sequence of points
        Points no obstacle may come within ``free_radius`` of (the paper's start (1, 1)).
    free_radius : float
        See ``keep_free``.
    max_tries : int
        Placement attempts per obstacle.

    Returns
    -------
    list of numpy.ndarray
        Counter-clockwise convex polygons.
    """
    area = convert("area", area, _AREA)
    count = convert("obstacles", count, _COUNT)
    if count > MAX_RANDOM_OBSTACLES:
        # Placement tests every new obstacle against all placed ones: quadratic.
        raise InvalidInputError(
            f"obstacles: at most {MAX_RANDOM_OBSTACLES} random obstacles, got {count!r}")
    _check_seed(seed)
    rng = np.random.default_rng(seed)
    if radius is None:
        typical = math.sqrt(0.25 * area * area / max(count, 1) / math.pi) * 1.15
        radius = (0.6 * typical, 1.4 * typical)
    free = [shapely.Point(p).buffer(free_radius) for p in keep_free]
    placed: list[np.ndarray] = []
    shapes: list[shapely.Polygon] = []
    for _ in range(count):
        for _ in range(max_tries):
            r = rng.uniform(*radius)
            centre = rng.uniform(r, area - r, 2) if area > 2 * r else np.full(2, area / 2)
            poly = random_convex_polygon(rng, centre, r, int(rng.integers(4, 9)))
            candidate = shapely.Polygon(poly)
            if any(candidate.intersects(f) for f in free):
                continue
            if any(candidate.distance(s) < gap for s in shapes):
                continue
            placed.append(poly)
            shapes.append(candidate)
            break
    return placed


# The generator's numbers, checked by the one conversion rule. area² must stay finite: the
# default radii come from it.
_AREA = OptionSpec("number", minimum=0.0, exclusive_minimum=True, maximum=1e150)
_COUNT = OptionSpec("integer", minimum=0)
_SEED = OptionSpec("integer", minimum=0)
_GOALS = OptionSpec("integer", minimum=1)


def _check_seed(seed: object) -> None:
    convert("seed", seed, _SEED)


def random_scenario(
    area: float,
    count: int,
    seed: int,
    *,
    goals: int = 1,
    clearance: float = DEFAULT_CLEARANCE,
    **kwargs: object,
) -> Scenario:
    """Return a seeded random scenario: obstacles, start (1, 1), goals outside every obstacle.

    Parameters
    ----------
    area : float
        Side of the square area.
    count : int
        Obstacles wanted.
    seed : int
        Random seed.
    goals : int
        Number of random goal points, each at least ``clearance`` from every obstacle.
    clearance : float
        Recorded in the scenario, and kept between goals and obstacles.
    **kwargs
        Passed to :func:`random_obstacles`.

    Returns
    -------
    Scenario
    """
    goals = convert("goals", goals, _GOALS)
    clearance = convert_field(WorkspaceOptions, "clearance", clearance)
    obstacles = random_obstacles(area, count, seed, **kwargs)  # type: ignore[arg-type]
    rng = np.random.default_rng([seed, 1])
    union = shapely.union_all([shapely.Polygon(o) for o in obstacles]) if obstacles else None
    picked: list[np.ndarray] = []
    for _ in range(1000 * max(goals, 1)):
        if len(picked) == goals:
            break
        g = rng.uniform(0, area, 2)
        if union is None or union.distance(shapely.Point(g)) > clearance * 1.01 + 1e-9:
            picked.append(g)
    if len(picked) < goals:
        raise InvalidInputError("goals: no free point found; the area is too crowded")
    return Scenario(
        obstacles, np.array(PAPER_START), picked, (0.0, 0.0, float(area), float(area)),
        clearance, f"random-{area:g}-{count}-seed{seed}",
    )


def _l_shapes(rng: np.random.Generator, lo: np.ndarray, w: np.ndarray, h: np.ndarray
              ) -> np.ndarray:
    """L-shaped footprints: a w×h rectangle at ``lo`` with one random corner cut away."""
    n = len(lo)
    fw, fh = rng.uniform(0.3, 0.7, n) * w, rng.uniform(0.3, 0.7, n) * h
    # The L with the top-right corner cut, counter-clockwise, in a unit frame [0, w]×[0, h].
    x = np.column_stack([np.zeros(n), w, w, w - fw, w - fw, np.zeros(n)])
    y = np.column_stack([np.zeros(n), np.zeros(n), h - fh, h - fh, h, h])
    # Mirror to cut another corner; a mirror reverses the winding, so reverse those rings.
    flip_x, flip_y = rng.integers(0, 2, n).astype(bool), rng.integers(0, 2, n).astype(bool)
    x = np.where(flip_x[:, None], w[:, None] - x, x)
    y = np.where(flip_y[:, None], h[:, None] - y, y)
    rings = np.stack([x + lo[:, :1], y + lo[:, 1:]], axis=2)
    reverse = flip_x ^ flip_y
    rings[reverse] = rings[reverse, ::-1]
    return rings


def _convex_shapes(rng: np.random.Generator, lo: np.ndarray, w: np.ndarray, h: np.ndarray
                   ) -> np.ndarray:
    """Convex footprints: points on the ellipse inscribed in the w×h box, in angular order."""
    n = len(lo)
    k = _CONVEX_VERTICES
    gaps = rng.uniform(0.4, 1.0, (n, k))
    angles = rng.uniform(0, 2 * math.pi, (n, 1)) + np.cumsum(gaps, axis=1) / gaps.sum(
        axis=1, keepdims=True) * 2 * math.pi
    cx, cy = lo[:, :1] + w[:, None] / 2, lo[:, 1:] + h[:, None] / 2
    return np.stack([cx + w[:, None] / 2 * np.cos(angles),
                     cy + h[:, None] / 2 * np.sin(angles)], axis=2)


def building_obstacles(count: int, seed: int, *, shape: str = "lshape", block: float = 10.0,
                       street: float = 2.0) -> tuple[list[np.ndarray], float, float]:
    """Place ``count`` building-like footprints on a grid of city blocks (linear time).

    Each block of side ``block`` holds one footprint of random size and position that keeps
    at least ``street / 2`` from the block's sides, so footprints never overlap and any two
    stay at least ``street`` apart (plan with a clearance below ``street / 2`` to keep every
    street open).

    Parameters
    ----------
    count : int
        Footprints wanted (exactly this many are returned).
    seed : int
        Random seed: the same arguments always give the same map.
    shape : {"lshape", "convex", "mixed"}
        L-shaped (concave, six vertices), convex (eight points on an ellipse), or a random
        mix of both.
    block : float
        Side of a city block.
    street : float
        The least distance between two footprints.

    Returns
    -------
    obstacles : list of numpy.ndarray
        Counter-clockwise rings.
    width, height : float
        The map's extent, ``[0, width] × [0, height]``.
    """
    from .options import check_choice

    check_choice("shape", shape, list(BUILDING_SHAPES))
    if isinstance(count, bool) or not isinstance(count, int | np.integer) or count < 0:
        raise InvalidInputError(f"obstacles: must be a whole number >= 0, got {count!r}")
    if count > MAX_BUILDINGS:
        raise InvalidInputError(f"obstacles: at most {MAX_BUILDINGS} buildings, got {count!r}")
    if not (math.isfinite(block) and math.isfinite(street) and 0 <= street < block / 2):
        raise InvalidInputError(
            f"block, street: need 0 <= street < block / 2, got block={block!r}, "
            f"street={street!r}")
    _check_seed(seed)
    rng = np.random.default_rng([seed, 2])
    cols = max(1, math.ceil(math.sqrt(count)))
    rows = max(1, math.ceil(count / cols))
    cells = rng.permutation(rows * cols)[:count]
    origin = np.column_stack([cells % cols, cells // cols]).astype(np.float64) * block
    room = block - street
    w, h = rng.uniform(0.45, 1.0, count) * room, rng.uniform(0.45, 1.0, count) * room
    lo = origin + street / 2 + rng.uniform(0, 1, (count, 2)) * np.column_stack([room - w,
                                                                                room - h])
    kinds = {"lshape": np.zeros(count, bool), "convex": np.ones(count, bool),
             "mixed": rng.integers(0, 2, count).astype(bool)}[shape]
    out: list[np.ndarray] = [np.empty((0, 2))] * count
    for convex, make in ((False, _l_shapes), (True, _convex_shapes)):
        idx = np.flatnonzero(kinds == convex)
        if len(idx):
            rings = make(rng, lo[idx], w[idx], h[idx])
            for i, ring in zip(idx.tolist(), rings, strict=True):
                out[i] = ring
    return out, cols * block, rows * block


def building_scenario(count: int, seed: int, *, shape: str = "lshape", goals: int = 1,
                      clearance: float = 0.5, block: float = 10.0) -> Scenario:
    """Return a seeded city-like scenario: footprints on blocks, start at a street corner.

    Parameters
    ----------
    count : int
        Footprints (see :func:`building_obstacles`).
    seed : int
        Random seed.
    shape : {"lshape", "convex", "mixed"}
        The footprints' shape.
    goals : int
        Random goal points, each more than ``clearance`` from every footprint.
    clearance : float
        Recorded in the scenario (keep it below 1, half the street width).
    block : float
        Side of a city block.

    Returns
    -------
    Scenario
        Start ``(0.5, 0.5)`` (in the corner street), bounds ``[0, width] × [0, height]``.
    """
    if isinstance(goals, bool) or not isinstance(goals, int | np.integer) or goals < 1:
        raise InvalidInputError(f"goals: must be a whole number >= 1, got {goals!r}")
    if not (math.isfinite(clearance) and clearance >= 0):
        raise InvalidInputError(f"clearance: must be finite and >= 0, got {clearance!r}")
    obstacles, width, height = building_obstacles(count, seed, shape=shape, block=block)
    tree = None
    if obstacles:  # rings of different lengths: one vectorised construction with indices
        sizes = [len(o) for o in obstacles]
        rings = shapely.linearrings(np.concatenate(obstacles),
                                    indices=np.repeat(np.arange(len(obstacles)), sizes))
        tree = shapely.STRtree(shapely.polygons(rings))
    rng = np.random.default_rng([seed, 3])
    picked: list[np.ndarray] = []
    for _ in range(100):
        pts = rng.uniform(0, 1, (4 * goals, 2)) * [width, height]
        if tree is None:
            picked.extend(pts)
        else:
            near, _ = tree.query(shapely.points(pts), predicate="dwithin",
                                 distance=clearance * 1.01 + 1e-9)
            picked.extend(np.delete(pts, np.unique(near), axis=0))
        if len(picked) >= goals:
            break
    if len(picked) < goals:  # pragma: no cover - streets always leave room
        raise InvalidInputError("goals: no free point found")
    return Scenario(obstacles, np.array([0.5, 0.5]), picked[:goals],
                    (0.0, 0.0, float(width), float(height)), clearance,
                    f"buildings-{shape}-{count}-seed{seed}")
