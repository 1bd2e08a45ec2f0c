"""Turn user coordinates into float64 arrays once, at the boundary, with errors that name them."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..errors import InvalidInputError

__all__ = ["as_point", "as_vertices", "plain_point", "two_numbers", "MAX_COORDINATE"]

#: Largest coordinate magnitude accepted. Beyond it the products in the geometry overflow
#: or lose all precision; no map needs more (the Earth's circumference is 4e7 m).
MAX_COORDINATE = 1e12


def _as_float_array(value: Any, what: str) -> np.ndarray:
    if isinstance(value, str | bytes):
        raise InvalidInputError(f"{what}: expected numbers, got a string {value!r}")
    if _has_bool(value):
        raise InvalidInputError(f"{what}: coordinates are not numeric (got True/False)")
    try:
        raw = np.asarray(value)
        # Strings ("0", "NaN") and booleans are not coordinates, even where NumPy casts them.
        if raw.dtype.kind in "USb":
            kind = "booleans" if raw.dtype.kind == "b" else "strings"
            raise InvalidInputError(f"{what}: coordinates are not numeric (got {kind})")
        arr = raw.astype(np.float64) if raw.dtype != np.float64 else raw
    except InvalidInputError:
        raise
    except (TypeError, ValueError) as exc:
        if "inhomogeneous" in str(exc):
            # NumPy's words for ragged nesting: a shape problem, not a numeric one.
            raise InvalidInputError(
                f"{what}: wrong shape, ragged coordinates (points of different lengths)"
            ) from None
        raise InvalidInputError(f"{what}: coordinates are not numeric ({exc})") from None
    except OverflowError:
        raise InvalidInputError(f"{what}: a coordinate is too large for a float") from None
    return arr


def _check_magnitude(arr: np.ndarray, what: str) -> None:
    biggest = float(np.abs(arr).max()) if arr.size else 0.0
    if biggest > MAX_COORDINATE:
        raise InvalidInputError(
            f"{what}: coordinates must be within ±{MAX_COORDINATE:g}, got {biggest:g}"
        )


def _has_bool(value: Any, depth: int = 2) -> bool:
    """Return True if ``value`` is or nests (``depth`` levels) a bool: JSON true is no number."""
    if isinstance(value, bool | np.bool_):
        return True
    if isinstance(value, np.ndarray):
        return value.dtype.kind == "b"
    if depth > 0 and isinstance(value, list | tuple):
        return any(_has_bool(v, depth - 1) for v in value)
    return False


def _plain_point(value: Any) -> np.ndarray | None:
    """Return the common valid point (two plain numbers, or a float64 array) at once, else None.

    Only what the full checks of :func:`as_point` would accept, converted as they convert it
    (a float64 array is returned itself); anything else (None) goes through those checks.
    """
    if type(value) is tuple or type(value) is list:
        if len(value) != 2:
            return None
        x, y = value
        if (type(x) is float or type(x) is int) and (type(y) is float or type(y) is int) \
                and abs(x) <= MAX_COORDINATE and abs(y) <= MAX_COORDINATE:  # NaN fails too
            return np.array((x, y), dtype=np.float64)
        return None
    if type(value) is np.ndarray and value.dtype == np.float64 and value.shape == (2,):
        x, y = float(value[0]), float(value[1])
        if abs(x) <= MAX_COORDINATE and abs(y) <= MAX_COORDINATE:
            return value
    return None


#: The fast path of :func:`as_point`, for callers that check a point's other properties
#: themselves: the point as ``as_point`` returns it, or None (then call ``as_point``).
plain_point = _plain_point


def two_numbers(value: Any) -> bool:
    """Return True for a 2-tuple, 2-list or shape-(2,) array: never a 3-D point.

    A quick test, not a check: what it accepts may still be refused by :func:`as_point`.
    """
    kind = type(value)
    return (len(value) == 2 if kind is tuple or kind is list
            else kind is np.ndarray and value.shape == (2,))


def as_point(value: Any, what: str) -> np.ndarray:
    """Return ``value`` as a finite float64 array of shape (2,).

    Parameters
    ----------
    value : array_like
        An (x, y) pair.
    what : str
        How to name the input in an error message, e.g. ``"start"``.

    Returns
    -------
    numpy.ndarray
        The point, shape (2,).

    Raises
    ------
    InvalidInputError
        If the value is not two finite numbers within ±:data:`MAX_COORDINATE`.

    Examples
    --------
    >>> as_point((1, 2), "start")
    array([1., 2.])
    """
    fast = _plain_point(value)
    if fast is not None:
        return fast
    if hasattr(value, "geom_type") and getattr(value, "geom_type", None) == "Point":
        value = (value.x, value.y)
    arr = _as_float_array(value, what)
    if arr.shape != (2,):
        raise InvalidInputError(f"{what}: expected a 2-D point (x, y), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InvalidInputError(f"{what}: coordinates must be finite, got {arr.tolist()}")
    _check_magnitude(arr, what)
    return arr


def as_vertices(value: Any, what: str) -> np.ndarray:
    """Return a ring of vertices as a finite float64 array of shape (N, 2).

    A repeated closing vertex is kept here; hull computation removes it.

    Parameters
    ----------
    value : array_like
        A sequence of (x, y) points.
    what : str
        How to name the input in an error message, e.g. ``"obstacle 3"``.

    Returns
    -------
    numpy.ndarray
        The vertices, shape (N, 2).

    Raises
    ------
    InvalidInputError
        On a wrong shape or non-finite, non-numeric or too large coordinates.
    """
    if isinstance(value, Sequence) and not isinstance(value, str | bytes) and len(value) == 0:
        raise InvalidInputError(f"{what}: no vertices")
    arr = _as_float_array(value, what)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise InvalidInputError(
            f"{what}: expected a sequence of (x, y) points (shape (N, 2)), got shape {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        bad = int(np.flatnonzero(~np.all(np.isfinite(arr), axis=1))[0])
        raise InvalidInputError(f"{what}: vertex {bad} is not finite: {arr[bad].tolist()}")
    _check_magnitude(arr, what)
    return arr
