"""Algorithm 2 of the paper: pass one convex obstacle on one side or the other.

With S–T crossing a convex obstacle, its vertices split by side of the S–T line. The right
chain is walked counter-clockwise and the left chain clockwise (both then run from the S end
to the T end); on each chain the detour is the last vertex visible from S, the chain after
it, and the first vertex from which T is visible. The shorter side is the shortest S→T path
around that obstacle.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum
from functools import lru_cache

import numpy as np

from ..geometry.predicates import vector_cross
from ..kernels import switch as kernel_switch  # light: numba is imported only when used

__all__ = ["Side", "Detour", "side_detours", "shortest_detour", "shorter_side", "sees_vertices"]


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


@lru_cache(maxsize=256)
def _neighbours(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Return each vertex's predecessor and successor indices in a ring of ``n``."""
    idx = np.arange(n)
    return (idx - 1) % n, (idx + 1) % n


def _chain(sides: np.ndarray, side: Side) -> np.ndarray:
    """Vertex indices strictly on ``side``, from the S end to the T end of the chain."""
    n = len(sides)
    previous, following = _neighbours(n)
    on_side = sides == side
    if side is Side.RIGHT:
        # Counter-clockwise run: starts where the previous vertex is not on the right.
        starts = np.flatnonzero(on_side & ~on_side[previous])
        step = 1
    else:
        # Clockwise run: starts where the next (counter-clockwise) vertex is not on the left.
        starts = np.flatnonzero(on_side & ~on_side[following])
        step = -1
    if len(starts) == 0:
        return starts
    count = int(np.count_nonzero(on_side))
    return (starts[0] + step * np.arange(count)) % n


def sees_vertices(p: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """For each vertex of a convex polygon, whether the segment from ``p`` to it stays outside.

    The polygon lies inside the cone its two edges span at a vertex, so the segment from a
    vertex towards ``p`` enters the interior exactly when it starts strictly inside that
    cone. This replaces one exact predicate call per vertex by a few vectorised cross
    products; the environment's exact checker still judges the final path.

    Parameters
    ----------
    p : numpy.ndarray
        The point, shape (2,).
    vertices : numpy.ndarray
        Convex polygon, counter-clockwise, shape (N, 2).

    Returns
    -------
    numpy.ndarray of bool
        Shape (N,).

    Examples
    --------
    >>> square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> sees_vertices(np.array([0.5, -1.0]), square).tolist()
    [True, True, False, False]
    """
    previous, following = _neighbours(len(vertices))
    return _sees(p, vertices, vertices[following] - vertices, vertices - vertices[previous])


def _sees(p: np.ndarray, vertices: np.ndarray, ahead: np.ndarray, behind: np.ndarray
          ) -> np.ndarray:
    d = p - vertices
    left_of_ahead = vector_cross(ahead, d) > 0
    left_of_behind = vector_cross(behind, d) > 0
    return ~(left_of_ahead & left_of_behind)


def _side_detour(
    s: np.ndarray,
    t: np.ndarray,
    vertices: np.ndarray,
    chain: np.ndarray,
    side: Side,
    seen_from_s: np.ndarray,
    sees_t: np.ndarray,
) -> Detour | None:
    if len(chain) == 0 or not seen_from_s[chain[0]]:
        return None  # S sees no vertex of this chain: S is inside the obstacle
    # Last vertex of the visible prefix seen from S, then the first from there that sees T.
    blocked = np.flatnonzero(~seen_from_s[chain])
    first = (int(blocked[0]) if len(blocked) else len(chain)) - 1
    later = np.flatnonzero(sees_t[chain[first:]])
    if len(later) == 0:
        return None
    last = first + int(later[0])
    detour = vertices[chain[first : last + 1]]
    legs = np.diff(np.vstack([s, detour, t]), axis=0)
    return Detour(side, detour, float(np.hypot(legs[:, 0], legs[:, 1]).sum()))


def side_detours(
    s: np.ndarray, t: np.ndarray, vertices: np.ndarray
) -> tuple[Detour | None, Detour | None]:
    """Return the (right, left) detours of S–T around one convex obstacle.

    Parameters
    ----------
    s, t : numpy.ndarray
        Start and target, shape (2,); S–T is assumed to enter the obstacle's interior.
    vertices : numpy.ndarray
        The obstacle, convex and counter-clockwise, shape (N, 2).

    Returns
    -------
    tuple of Detour or None
        The right and the left detour; None for a side with no feasible detour (S or T
        inside the obstacle).
    """
    if kernel_switch.enabled():
        return _side_detours_compiled(s, t, vertices)
    d = t - s
    cr = vector_cross(d, vertices - s)
    sides = np.sign(cr).astype(np.int8)
    previous, following = _neighbours(len(vertices))
    ahead, behind = vertices[following] - vertices, vertices - vertices[previous]
    seen_from_s = _sees(s, vertices, ahead, behind)
    sees_t = _sees(t, vertices, ahead, behind)
    return (
        _side_detour(s, t, vertices, _chain(sides, Side.RIGHT), Side.RIGHT, seen_from_s, sees_t),
        _side_detour(s, t, vertices, _chain(sides, Side.LEFT), Side.LEFT, seen_from_s, sees_t),
    )


def _side_detours_compiled(s: np.ndarray, t: np.ndarray, vertices: np.ndarray
                           ) -> tuple[Detour | None, Detour | None]:
    """:func:`side_detours` by the compiled kernel: the same operations, the same answer."""
    from ..kernels.detours import side_detour_indices

    v = vertices if vertices.flags.c_contiguous else np.ascontiguousarray(vertices)
    right, right_len, left, left_len = side_detour_indices(
        float(s[0]), float(s[1]), float(t[0]), float(t[1]), v)
    return (Detour(Side.RIGHT, vertices[right], float(right_len)) if len(right) else None,
            Detour(Side.LEFT, vertices[left], float(left_len)) if len(left) else None)


def shortest_detour(s: np.ndarray, t: np.ndarray, vertices: np.ndarray) -> Detour | None:
    """Return the shorter of the two detours around a convex obstacle (Algorithm 2).

    Parameters
    ----------
    s, t : numpy.ndarray
        Start and target, shape (2,).
    vertices : numpy.ndarray
        The obstacle, convex and counter-clockwise.

    Returns
    -------
    Detour or None
        The shorter side; None if neither side is feasible.

    Examples
    --------
    >>> square = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], float)
    >>> d = shortest_detour(np.array([-1., .5]), np.array([3., .5]), square)
    >>> d.side.name, d.points.tolist()
    ('RIGHT', [[0.0, 0.0], [2.0, 0.0]])
    """
    return shorter_side(s, t, *side_detours(s, t, vertices))


def shorter_side(
    s: np.ndarray, t: np.ndarray, right: Detour | None, left: Detour | None
) -> Detour | None:
    """Side chooser of Algorithm 2: the shorter feasible detour (None if neither is)."""
    options = [d for d in (right, left) if d is not None]
    return min(options, key=lambda d: d.length) if options else None
