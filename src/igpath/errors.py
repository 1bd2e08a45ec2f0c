"""The igpath error tree: every error the library raises on purpose derives from IgpathError.

``InvalidInputError`` is the user's own bad input (exit status 2 on the command line). The two
planning errors travel from inside a planner to the front, which turns them into a result's
status: ``PlanningFailure`` → ``FAILED``, ``PlanningTimeout`` → ``TIMEOUT``. Each carries the
planner's counters so far (``stats``), given when it is raised.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

__all__ = ["IgpathError", "InvalidInputError", "PlanningError", "PlanningFailure",
           "PlanningTimeout"]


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


class PlanningError(IgpathError):
    """A planner could not answer; the front reports it as a status, never raises it on.

    Parameters
    ----------
    message : str
        Why, for the result's ``message``.
    stats : mapping, optional
        The planner's counters so far (iterations, ...), for the result's ``stats``.
    """

    def __init__(self, message: str, stats: Mapping[str, Any] | None = None) -> None:
        super().__init__(message)
        self.stats: dict[str, Any] = dict(stats or {})

    def with_stats(self, stats: Mapping[str, Any]) -> PlanningError:
        """Return the same error (same class and message) carrying ``stats`` as well.

        A planner catches the error its inner loop raised and raises this copy, so the
        counters travel with it without changing the caught object.

        Examples
        --------
        >>> err = PlanningTimeout("time limit of 1 s reached").with_stats({"iterations": 3})
        >>> type(err).__name__, str(err), err.stats
        ('PlanningTimeout', 'time limit of 1 s reached', {'iterations': 3})
        """
        return type(self)(str(self), {**self.stats, **stats})


class PlanningFailure(PlanningError):
    """The planner gave up (work bound, cycle, cannot be prepared here); status FAILED."""


class PlanningTimeout(PlanningError):
    """The query's deadline passed; status TIMEOUT."""
