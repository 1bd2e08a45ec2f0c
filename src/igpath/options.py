"""Options as data: every option is declared once (type, range, default), checked by one function.

An option lives in a frozen dataclass; its field is made with :func:`option`, which records
the kind (a number, a whole number, a flag or a choice), the range and the default.
:func:`convert` is the one conversion function: every boundary (the Python API, scenario
files, GeoJSON, the command line, the benchmarks) passes a value through it, so the same
value is accepted or refused the same way everywhere. NumPy scalars count as numbers;
``True``/``False`` and strings do not (``clearance="0.5"`` is refused, so is
``resolution=True``).

The options of a planner are its ``Options`` dataclass (see :mod:`igpath.planning.base`);
the workspace's are :class:`WorkspaceOptions`, a query's are :class:`QueryOptions`.

Examples
--------
>>> WorkspaceOptions.from_mapping({"clearance": 1}).clearance
1.0
>>> try:
...     WorkspaceOptions.from_mapping({"clearance": "0.5"})
... except InvalidInputError as err:
...     print(err)
clearance: expected a number, got '0.5'
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from enum import StrEnum
from types import MappingProxyType
from typing import Any, ClassVar, Literal, TypeVar

import numpy as np

from .errors import InvalidInputError
from .geometry.coercion import MAX_COORDINATE
from .geometry.inflation import DEFAULT_ARC_SEGMENTS

__all__ = [
    "Safety",
    "ObstacleModel",
    "OptionSpec",
    "option",
    "convert",
    "convert_field",
    "option_fields",
    "OptionsBase",
    "NoOptions",
    "WorkspaceOptions",
    "QueryOptions",
    "DEFAULT_CLEARANCE",
    "parse_option",
    "check_choice",
    "check_flag",
    "check_count",
]

E = TypeVar("E", bound=StrEnum)
O = TypeVar("O", bound="OptionsBase")  # noqa: E741

#: The safety threshold α the paper uses, the default clearance everywhere.
DEFAULT_CLEARANCE = 0.5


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


Kind = Literal["number", "integer", "flag", "choice"]


@dataclass(frozen=True)
class OptionSpec:
    """What values one option takes.

    Attributes
    ----------
    kind : {"number", "integer", "flag", "choice"}
        A real number, a whole number, True/False, or one of an enum's values.
    minimum, maximum : float or None
        The range (numbers and whole numbers); None for no bound.
    exclusive_minimum : bool
        The value must be strictly greater than ``minimum``.
    finite : bool
        Refuse infinities (NaN is always refused). False for limits where ``inf`` means
        "no limit".
    choices : type of StrEnum or None
        The valid choices of a ``choice``.
    optional : bool
        None is a valid value (it means "the default rule", documented with the option).
    doc : str
        One line on what the option does.
    """

    kind: Kind
    minimum: float | None = None
    maximum: float | None = None
    exclusive_minimum: bool = False
    finite: bool = True
    choices: type[StrEnum] | None = None
    optional: bool = False
    doc: str = ""

    def range_text(self) -> str:
        """Return the range in words (``"> 0"``, ``">= 0 and <= 1e+12"``), or ``""``."""
        parts = []
        if self.minimum is not None:
            parts.append(f"{'>' if self.exclusive_minimum else '>='} {self.minimum:g}")
        if self.maximum is not None:
            parts.append(f"<= {self.maximum:g}")
        return " and ".join(parts)

    def describe(self) -> str:
        """Return the valid values in words, for messages and ``--help``."""
        if self.kind == "flag":
            return "True or False"
        if self.kind == "choice":
            assert self.choices is not None
            return "one of " + ", ".join(repr(m.value) for m in self.choices)
        noun = "a whole number" if self.kind == "integer" else "a number"
        return f"{noun} {self.range_text()}".rstrip()


def option(default: Any, kind: Kind, *, minimum: float | None = None,
           maximum: float | None = None, exclusive_minimum: bool = False, finite: bool = True,
           choices: type[StrEnum] | None = None, doc: str = "") -> Any:
    """Declare one option as a dataclass field: its default and its :class:`OptionSpec`.

    A default of None makes the option optional (None is then a valid value).

    Parameters
    ----------
    default : object
        The default value (an enum member for a choice).
    kind : {"number", "integer", "flag", "choice"}
        See :class:`OptionSpec`.
    minimum, maximum, exclusive_minimum, finite, choices, doc
        See :class:`OptionSpec`.

    Returns
    -------
    dataclasses.Field
    """
    spec = OptionSpec(kind, minimum, maximum, exclusive_minimum, finite, choices,
                      default is None, doc)
    return dataclasses.field(default=default, metadata={"igpath_option": spec})


def _is_number(value: object) -> bool:
    return (isinstance(value, int | float | np.integer | np.floating)
            and not isinstance(value, bool | np.bool_))


def _check_range(name: str, number: float | int, value: object, spec: OptionSpec) -> None:
    below = spec.minimum is not None and (
        number <= spec.minimum if spec.exclusive_minimum else number < spec.minimum)
    above = spec.maximum is not None and number > spec.maximum
    if below or above or number != number:  # NaN is in no range
        raise InvalidInputError(f"{name}: must be {spec.range_text()}, got {value!r}")


def convert(name: str, value: object, spec: OptionSpec) -> Any:
    """Return ``value`` as the option ``name`` takes it, or raise an error naming the option.

    This is the one place an option's value is checked: numbers (NumPy scalars too; not
    bools, not strings) within the range, whole numbers, True/False (NumPy bools too), and
    choices (an enum member or its string value).

    Parameters
    ----------
    name : str
        The option's name, for the message.
    value : object
        The value given.
    spec : OptionSpec
        What the option takes.

    Returns
    -------
    float, int, bool, StrEnum or None
        A Python float for numbers, int for whole numbers, bool for flags, the enum member
        for choices; None when the option is optional and ``value`` is None.

    Raises
    ------
    InvalidInputError
        If the value is of the wrong kind or out of range.

    Examples
    --------
    >>> convert("max_depth", np.int64(3), OptionSpec("integer", minimum=0))
    3
    >>> convert("safety", "paper", OptionSpec("choice", choices=Safety))
    <Safety.PAPER: 'paper'>
    """
    if value is None and spec.optional:
        return None
    if spec.kind == "flag":
        if not isinstance(value, bool | np.bool_):
            raise InvalidInputError(f"{name}: expected True or False, got {value!r}")
        return bool(value)
    if spec.kind == "choice":
        assert spec.choices is not None
        if isinstance(value, spec.choices):
            return value
        if isinstance(value, str) and value in spec.choices._value2member_map_:
            return spec.choices(value)
        check_choice(name, value, [m.value for m in spec.choices])  # raises, listing them
    if spec.kind == "integer":
        if not isinstance(value, int | np.integer) or isinstance(value, bool | np.bool_):
            raise InvalidInputError(f"{name}: expected {spec.describe()}, got {value!r}")
        whole = int(value)
        _check_range(name, whole, value, spec)
        return whole
    if not _is_number(value):
        raise InvalidInputError(f"{name}: expected a number, got {value!r}")
    try:
        number = float(value)  # type: ignore[arg-type]
    except OverflowError:  # a huge Python int
        raise InvalidInputError(f"{name}: too large for a float, got {value!r}") from None
    if math.isnan(number) and spec.range_text():
        _check_range(name, number, value, spec)
    if not math.isfinite(number) and (spec.finite or math.isnan(number)):
        raise InvalidInputError(f"{name}: must be finite, got {value!r}")
    _check_range(name, number, value, spec)
    return number


@functools.cache
def option_fields(options_class: type) -> Mapping[str, OptionSpec]:
    """Return the options an options dataclass declares, by name, in declaration order.

    Parameters
    ----------
    options_class : type
        A dataclass whose fields were made with :func:`option`.

    Returns
    -------
    mapping of str to OptionSpec
        Read-only (computed once per class: every query converts its options).
    """
    return MappingProxyType({f.name: f.metadata["igpath_option"]
                             for f in dataclasses.fields(options_class)
                             if "igpath_option" in f.metadata})


def convert_field(options_class: type, name: str, value: object, label: str | None = None
                  ) -> Any:
    """Convert one value by the rule of option ``name`` of ``options_class``.

    Parameters
    ----------
    options_class : type
        The options dataclass that declares the option.
    name : str
        The option.
    value : object
        The value given.
    label : str, optional
        The name used in messages (default ``name``), e.g. ``"clearance_m"`` in a file.

    Returns
    -------
    object
        See :func:`convert`.

    Examples
    --------
    >>> convert_field(WorkspaceOptions, "clearance", 2)
    2.0
    """
    return convert(label or name, value, option_fields(options_class)[name])


class OptionsBase:
    """Mixin of every options dataclass: conversion on construction, building from a mapping.

    Subclasses are frozen dataclasses whose fields are made with :func:`option`. Building
    one (directly or with :meth:`from_mapping`) converts every field with :func:`convert`.
    """

    #: Prefix for "unknown option" messages, e.g. "method 'igp': ".
    owner: ClassVar[str] = ""

    def __post_init__(self) -> None:
        for name, spec in option_fields(type(self)).items():
            object.__setattr__(self, name, convert(name, getattr(self, name), spec))

    @classmethod
    def names(cls) -> list[str]:
        """Return the option names, in declaration order."""
        return list(option_fields(cls))

    @classmethod
    def from_mapping(cls: type[O], values: Mapping[str, Any], owner: str | None = None) -> O:
        """Build the options from ``values``, refusing names the class does not declare.

        Parameters
        ----------
        values : mapping
            Option names to values; missing ones take their defaults.
        owner : str, optional
            Who takes the options, for messages (e.g. ``"method 'igp'"``).

        Returns
        -------
        OptionsBase
            An instance of ``cls``.

        Raises
        ------
        InvalidInputError
            On an unknown name (listing the valid ones) or a bad value (naming it).
        """
        valid = cls.names()
        for key in values:
            if key not in valid:
                listed = ", ".join(valid) if valid else "none"
                who = owner if owner is not None else cls.owner
                prefix = f"{who}: " if who else ""
                raise InvalidInputError(
                    f"{prefix}unknown option {key!r}; valid options: {listed}")
        return cls(**values)

    def as_dict(self) -> dict[str, Any]:
        """Return the options as a plain dict (enum members as their values)."""
        out = {}
        for name in self.names():
            value = getattr(self, name)
            out[name] = value.value if isinstance(value, StrEnum) else value
        return out


@dataclass(frozen=True)
class NoOptions(OptionsBase):
    """The options of a planner that takes none."""


@dataclass(frozen=True)
class WorkspaceOptions(OptionsBase):
    """How the obstacles are prepared: the clearance α, how it is applied, corner rounding."""

    clearance: float = option(
        DEFAULT_CLEARANCE, "number", minimum=0.0, maximum=MAX_COORDINATE,
        doc="the safety threshold α, in the obstacles' units (the paper's 0.5)")
    safety: Safety = option(
        Safety.INFLATE, "choice", choices=Safety,
        doc="inflate: grow obstacles by α (guaranteed); paper: shift detours by α (reported)")
    arc_segments: int = option(
        DEFAULT_ARC_SEGMENTS, "integer", minimum=1,
        doc="segments per quarter circle in an inflated obstacle's rounded corners")


@dataclass(frozen=True)
class QueryOptions(OptionsBase):
    """How one query runs: the obstacle model, the time limit, and whether to compare."""

    model: ObstacleModel = option(
        ObstacleModel.HULL, "choice", choices=ObstacleModel,
        doc="hull: convex covers (the paper's model); polygon: the polygons themselves")
    time_limit: float | None = option(
        None, "number", minimum=0.0, exclusive_minimum=True, finite=False,
        doc="seconds allowed per query; past it the status is TIMEOUT")
    compare: bool = option(
        False, "flag", doc="also compute the exact optimum on the same obstacles")


_PLAIN_QUERY: dict[ObstacleModel, QueryOptions] = {}


def query_options(model: ObstacleModel, time_limit: Any, compare: Any) -> QueryOptions:
    """Return the QueryOptions; a plain query's is built once per model and shared (frozen)."""
    if time_limit is not None or compare is not False:
        return QueryOptions(model=model, time_limit=time_limit, compare=compare)
    if model not in _PLAIN_QUERY:
        _PLAIN_QUERY[model] = QueryOptions(model=model)
    return _PLAIN_QUERY[model]


# -- thin forms of convert, for single values --------------------------------------------------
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
    return convert(name, value, OptionSpec("choice", choices=enum))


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
    return convert(name, value, OptionSpec("flag"))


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
    return convert(name, value, OptionSpec("integer", minimum=minimum))
