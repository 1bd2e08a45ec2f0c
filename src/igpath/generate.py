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

__all__ = ["random_convex_polygon", "random_obstacles", "random_scenario", "PAPER_START"]

#: Most obstacles random_obstacles places (its placement test is quadratic in the count).
MAX_RANDOM_OBSTACLES = 5000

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
