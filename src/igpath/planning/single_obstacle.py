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


#: Shewchuk's error bound for the sign of a 2×2 orientation determinant in float64.
_ORIENT_BOUND = (3.0 + 16.0 * np.finfo(np.float64).eps) * np.finfo(np.float64).eps


def _certain_cross(u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Row-wise u × v, and whether its sign is certain despite rounding."""
    left, right = u[:, 0] * v[:, 1], u[:, 1] * v[:, 0]
    det = left - right
    return det, np.abs(det) > _ORIENT_BOUND * (np.abs(left) + np.abs(right))


def _visible_all(a: np.ndarray, vertices: np.ndarray, indices: np.ndarray,
                 polygon: shapely.Polygon, reverse: bool = False) -> np.ndarray:
    """For each vertex p = vertices[i], whether the segment a–p misses the interior.

    For a convex polygon and a vertex p on it, a–p enters the interior iff it does so right
    at p, i.e. iff a − p points strictly into the polygon's angle at p (if p + εd is not
    interior, no later point of the ray is: the open segment from p to an interior point is
    interior). That is two orientation tests per vertex, decided in floating point where the
    sign is certain (Shewchuk's bound); the rest — nearly collinear cases, or a vertex that
    is not certainly convex — go to the exact DE-9IM test, so the answer is always exact.
    ``reverse`` tests p–a instead (the same set of points).
    """
    del reverse  # a segment's interior does not depend on its direction
    n = len(vertices)
    p = vertices[indices]
    d = a - p
    e_next = vertices[(indices + 1) % n] - p
    e_prev = vertices[(indices - 1) % n] - p
    c1, ok1 = _certain_cross(e_next, d)
    c2, ok2 = _certain_cross(d, e_prev)
    convex, ok3 = _certain_cross(e_next, e_prev)
    same = np.all(d == 0, axis=1)  # a is this vertex: a Point enters nothing
    decided = same | ok3 & (convex > 0) & ((ok1 & (c1 <= 0)) | (ok2 & (c2 <= 0)) | (ok1 & ok2))
    visible = same | ~((c1 > 0) & (c2 > 0))
    unsure = ~decided
    if unsure.any():
        ends = np.broadcast_to(a, p[unsure].shape)
        lines = shapely.linestrings(np.stack([ends, p[unsure]], axis=1))
        visible[unsure] = ~shapely.relate_pattern(lines, polygon, INTERIORS_MEET)
    return visible


def _side_detour(
    s: np.ndarray, t: np.ndarray, vertices: np.ndarray, polygon: shapely.Polygon,
    chain: np.ndarray, side: Side,
) -> Detour | None:
    pts = vertices[chain]
    if len(pts) == 0:
        return None
    # The last vertex of the chain's leading run that S sees ...
    from_s = _visible_all(s, vertices, chain, polygon)
    first = int(np.argmin(from_s)) - 1 if not from_s.all() else len(pts) - 1
    if first < 0:
        return None  # S sees no vertex of this chain: S is inside the obstacle
    # ... then the first vertex from there that sees T.
    to_t = _visible_all(t, vertices, chain[first:], polygon, reverse=True)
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
