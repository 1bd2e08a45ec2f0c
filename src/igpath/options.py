"""String options checked against a fixed set of choices, with errors that list the choices."""

from __future__ import annotations

from enum import StrEnum
from typing import TypeVar

import numpy as np

from .errors import InvalidInputError

__all__ = ["Safety", "ObstacleModel", "parse_option", "check_choice", "check_flag", "check_count"]

E = TypeVar("E", bound=StrEnum)


class Safety(StrEnum):
    """How the safety threshold (clearance) α is applied.

    ``inflate`` grows every obstacle by α before planning, so every path keeps at least α
    from every obstacle. ``paper`` is the paper's rule: each detour's points are moved by α
    away from the obstacle, perpendicular to the current S–T line; the clearance achieved is
    reported, not guaranteed.
    """

    INFLATE = "inflate"
    PAPER = "paper"


class ObstacleModel(StrEnum):
    """Which shape stands for an obstacle: its convex cover (the paper's model) or itself."""

    HULL = "hull"
    POLYGON = "polygon"


def check_choice(name: str, value: object, choices: list[str] | tuple[str, ...]) -> str:
    """Return ``value`` if it is one of ``choices``, else raise an error listing them.

    Parameters
    ----------
    name : str
        The option's name, used in the message.
    value : object
        The value given.
    choices : sequence of str
        The valid values.

    Returns
    -------
    str
        ``value``, as given.

    Raises
    ------
    InvalidInputError
        If ``value`` is not a valid choice.
    """
    if not isinstance(value, str) or value not in choices:
        listed = ", ".join(repr(c) for c in choices)
        raise InvalidInputError(f"{name}: {value!r} is not valid; choose one of {listed}")
    return value


def parse_option(name: str, value: object, enum: type[E]) -> E:
    """Convert a string option to its enum member, or raise an error that lists the choices.

    Parameters
    ----------
    name : str
        The option's name, used in the message.
    value : object
        A member of ``enum`` or its string value.
    enum : type
        The ``StrEnum`` of valid choices.

    Returns
    -------
    StrEnum
        The matching member.

    Examples
    --------
    >>> parse_option("safety", "paper", Safety)
    <Safety.PAPER: 'paper'>
    """
    if isinstance(value, enum):
        return value
    check_choice(name, value, [m.value for m in enum])
    return enum(value)


def check_flag(name: str, value: object) -> bool:
    """Return a yes/no option as a bool, or raise an error naming it.

    Parameters
    ----------
    name : str
        The option's name, used in the message.
    value : object
        ``True`` or ``False`` (NumPy bools too); anything else is an error, so that a
        string such as ``"no"`` is not silently taken as true.

    Returns
    -------
    bool

    Examples
    --------
    >>> check_flag("shortcut", False)
    False
    """
    if not isinstance(value, bool | np.bool_):
        raise InvalidInputError(f"{name}: expected True or False, got {value!r}")
    return bool(value)


def check_count(name: str, value: object, minimum: int) -> int:
    """Return a whole-number option, or raise an error naming it and its lower bound.

    Parameters
    ----------
    name : str
        The option's name, used in the message.
    value : object
        An int (NumPy integers too; not a bool or a float).
    minimum : int
        The smallest value allowed.

    Returns
    -------
    int

    Examples
    --------
    >>> check_count("max_depth", 3, 0)
    3
    """
    if isinstance(value, bool | np.bool_) or not isinstance(value, int | np.integer):
        raise InvalidInputError(f"{name}: expected a whole number >= {minimum}, got {value!r}")
    if value < minimum:
        raise InvalidInputError(f"{name}: must be >= {minimum}, got {value!r}")
    return int(value)
