"""The igpath error tree: every error the library raises on purpose derives from IgpathError."""

from __future__ import annotations

__all__ = ["IgpathError", "InvalidInputError"]


class IgpathError(Exception):
    """Base class of every error igpath raises on purpose."""


class InvalidInputError(IgpathError, ValueError):
    """An input (obstacle, point, option, file) is malformed; the message names it and why.

    Examples
    --------
    >>> import igpath
    >>> try:
    ...     igpath.Environment([[(0, 0), (1, 1), (2, 2)]])
    ... except igpath.InvalidInputError as err:
    ...     print(err)
    obstacle 0: zero area (all vertices are collinear)
    """
