"""Algorithm 2 of the paper: pass one convex obstacle on one side or the other.

With S–T crossing a convex obstacle, its vertices split by side of the S–T line. The right
chain is walked counter-clockwise and the left chain clockwise (both then run from the S end
to the T end); on each chain the detour is the last vertex visible from S, the chain after
it, and the first vertex from which T is visible. The shorter side is the shortest S→T path
around that obstacle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum

import numpy as np
import shapely

from ..geometry.predicates import INTERIORS_MEET

__all__ = ["Side", "Detour", "side_detours", "shortest_detour"]


class Side(IntEnum):
    """Side of the directed S–T line a detour passes on."""

    RIGHT = -1
    LEFT = 1


@dataclass(frozen=True)
class Detour:
    """A path segment around one obstacle: its waypoints (S and T excluded) and length."""

    side: Side
    points: np.ndarray
    length: float


def _chain(sides: np.ndarray, side: Side) -> np.ndarray:
    """Vertex indices strictly on ``side``, from the S end to the T end of the chain."""
    n = len(sides)
    on_side = sides == side
    idx = np.arange(n)
    if side is Side.RIGHT:
        # Counter-clockwise run: starts where the previous vertex is not on the right.
        starts = idx[on_side & ~np.roll(on_side, 1)]
        step = 1
    else:
        # Clockwise run: starts where the next (counter-clockwise) vertex is not on the left.
        starts = idx[on_side & ~np.roll(on_side, -1)]
        step = -1
    if len(starts) == 0:
        return np.empty(0, dtype=np.intp)
    count = int(on_side.sum())
    return (starts[0] + step * np.arange(count)) % n


def _visible_all(a: np.ndarray, points: np.ndarray, polygon: shapely.Polygon,
                 reverse: bool = False) -> np.ndarray:
    """For each point p, whether segment a–p (p–a if ``reverse``) misses the interior.

    One vectorised exact DE-9IM test for the whole chain instead of one call per vertex.
    """
    visible = np.ones(len(points), dtype=bool)
    other = np.any(points != a, axis=1)  # a point equal to a is a Point: it enters nothing
    if other.any():
        ends = np.broadcast_to(a, points[other].shape)
        pairs = np.stack([points[other], ends] if reverse else [ends, points[other]], axis=1)
        lines = shapely.linestrings(pairs)
        visible[other] = ~shapely.relate_pattern(lines, polygon, INTERIORS_MEET)
    return visible


def _side_detour(
    s: np.ndarray, t: np.ndarray, vertices: np.ndarray, polygon: shapely.Polygon,
    chain: np.ndarray, side: Side,
) -> Detour | None:
    pts = vertices[chain]
    if len(pts) == 0:
        return None
    # The last vertex of the chain's leading run that S sees ...
    from_s = _visible_all(s, pts, polygon)
    first = int(np.argmin(from_s)) - 1 if not from_s.all() else len(pts) - 1
    if first < 0:
        return None  # S sees no vertex of this chain: S is inside the obstacle
    # ... then the first vertex from there that sees T.
    to_t = _visible_all(t, pts[first:], polygon, reverse=True)
    if not to_t.any():
        return None
    last = first + int(np.argmax(to_t))
    detour = pts[first : last + 1]
    legs = np.diff(np.vstack([s, detour, t]), axis=0)
    return Detour(side, detour, float(np.hypot(legs[:, 0], legs[:, 1]).sum()))


def side_detours(
    s: np.ndarray, t: np.ndarray, vertices: np.ndarray, polygon: shapely.Polygon
) -> tuple[Detour | None, Detour | None]:
    """Return the (right, left) detours of S–T around one convex obstacle.

    Parameters
    ----------
    s, t : numpy.ndarray
        Start and target, shape (2,); S–T is assumed to enter the obstacle's interior.
    vertices : numpy.ndarray
        The obstacle, convex and counter-clockwise, shape (N, 2).
    polygon : shapely.Polygon
        The same obstacle as a (prepared) Shapely polygon, for the visibility tests.

    Returns
    -------
    tuple of Detour or None
        The right and the left detour; None for a side with no feasible detour (S or T
        inside the obstacle).
    """
    d = t - s
    cr = d[0] * (vertices[:, 1] - s[1]) - d[1] * (vertices[:, 0] - s[0])
    sides = np.sign(cr).astype(np.int8)
    return (
        _side_detour(s, t, vertices, polygon, _chain(sides, Side.RIGHT), Side.RIGHT),
        _side_detour(s, t, vertices, polygon, _chain(sides, Side.LEFT), Side.LEFT),
    )


def shortest_detour(
    s: np.ndarray, t: np.ndarray, vertices: np.ndarray, polygon: shapely.Polygon
) -> Detour | None:
    """Return the shorter of the two detours around a convex obstacle (Algorithm 2).

    Parameters
    ----------
    s, t : numpy.ndarray
        Start and target, shape (2,).
    vertices : numpy.ndarray
        The obstacle, convex and counter-clockwise.
    polygon : shapely.Polygon
        The same obstacle as a Shapely polygon.

    Returns
    -------
    Detour or None
        The shorter side; None if neither side is feasible.

    Examples
    --------
    >>> square = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], float)
    >>> d = shortest_detour(np.array([-1., .5]), np.array([3., .5]), square,
    ...                     shapely.Polygon(square))
    >>> d.side.name, d.points.tolist()
    ('RIGHT', [[0.0, 0.0], [2.0, 0.0]])
    """
    right, left = side_detours(s, t, vertices, polygon)
    options = [d for d in (right, left) if d is not None]
    if not options:
        return None
    return min(options, key=lambda d: d.length)


def detour_length(detour: Detour | None) -> float:
    """Length of a detour, inf for None."""
    return math.inf if detour is None else detour.length
