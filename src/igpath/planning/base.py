"""What every planner shares: the status enum, result types, planner interface and deadline.

A planner is prepared once per workspace and obstacle model (it may build a graph or a grid)
and then answers many queries. It works in the workspace's local frame and returns a raw
:class:`PlannerOutput` (internal); :meth:`igpath.Environment.plan` checks that output
against the obstacles before it becomes a :class:`PlanResult` (what users see), so no
unchecked path reaches a user.

Adding a planner
----------------
One module in ``igpath/planning/`` and one import line in :mod:`igpath.planning.builtin`
(inside the package the imports are relative: ``from ..errors import ...``)::

    from dataclasses import dataclass

    import numpy as np

    from igpath.errors import PlanningFailure
    from igpath.options import OptionsBase, option
    from igpath.planning.base import (
        Capabilities, Deadline, Planner, PlannerOutput, PlanStatus)
    from igpath.planning.registry import register

    @register
    class StraightPlanner(Planner):
        '''Fly straight when nothing is in the way.'''

        name = "straight"                                  # the ``method=`` name
        capabilities = Capabilities(exact=False)           # see Capabilities

        @dataclass(frozen=True)
        class Options(OptionsBase):                        # declared once: type, range, default
            checks: int = option(1, "integer", minimum=1, doc="what it does")

        def __init__(self, workspace, obstacle_model, options=None):
            super().__init__(workspace, obstacle_model, options)
            # Prepare here, from self.workspace (bounds, clearance, to_local, ...),
            # self.obstacles (the ObstacleSet to avoid) and self.options. Raise
            # PlanningFailure("why") if it cannot be prepared for this workspace.

        def query(self, start, goal, deadline: Deadline) -> PlannerOutput:
            deadline.check()                               # raises PlanningTimeout
            stats = {"checks": self.options.checks}
            if not self.obstacles.is_free(start, goal):
                raise PlanningFailure("the straight line is blocked", stats)
            return PlannerOutput(PlanStatus.SUCCESS, np.vstack([start, goal]), "", stats)

The front converts the options (``env.plan(..., checks=2)``) with
:func:`igpath.options.convert` before the constructor runs, so the constructor trusts them.
A query returns SUCCESS (a path, local frame) or NO_PATH (proved: none exists in its model);
any other outcome is raised: :class:`PlanningFailure` (FAILED) or :class:`PlanningTimeout`
(TIMEOUT), each with the counters so far as ``stats`` (``raise err.with_stats(stats)`` for
one caught from an inner loop). The contract suite (tests/contract) runs every registered
planner on every model its capabilities list, from the day it is registered.
"""

from __future__ import annotations

import math
import time
from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from ..errors import InvalidInputError, PlanningFailure, PlanningTimeout
from ..kernels import switch as kernel_switch  # light: numba is imported only when used
from ..options import NoOptions, ObstacleModel, OptionsBase

if TYPE_CHECKING:
    from ..obstacles import ObstacleSet
    from ..workspace import Workspace

__all__ = [
    "PlanStatus",
    "PlanResult",
    "plan_result",
    "success_output",
    "options_key",
    "world_path",
    "PlannerOutput",
    "Planner",
    "Capabilities",
    "Deadline",
    "PlanningTimeout",
    "PlanningFailure",
    "optimal_length_of",
    "path_length",
]


class PlanStatus(StrEnum):
    """The outcome of a query.

    ``SUCCESS``: a checked path. ``NO_PATH``: the planner proved no path exists in its model.
    ``FAILED``: the planner gave up or produced an invalid path (the message says why).
    ``TIMEOUT``: the time limit was reached first.
    """

    SUCCESS = "success"
    NO_PATH = "no_path"
    FAILED = "failed"
    TIMEOUT = "timeout"


@dataclass(frozen=True)
class PlanResult:
    """A checked answer to one query (the result type users see).

    Attributes
    ----------
    status : PlanStatus
        The outcome.
    path : numpy.ndarray
        Waypoints from start to goal, shape (N, 2); shape (0, 2) unless SUCCESS.
    length : float
        Path length; ``math.inf`` unless SUCCESS.
    min_clearance : float
        Smallest distance from the path to an obstacle (``math.inf`` with no obstacles, nan
        unless SUCCESS).
    method : str
        The planner used.
    message : str
        Why a query did not succeed, or notes on a success.
    stats : dict
        ``seconds`` and planner-specific counters (iterations, replans, ...).
    optimal_length : float or None
        The exact shortest length on the same obstacles, when asked for (``compare=True``).
    cost : float
        What the planner minimised: ``length`` in 2-D (the default); in 3-D the horizontal
        length plus ``climb_cost`` x climb plus ``descent_cost`` x descent.
    climb, descent : float
        Total altitude gained and lost along the path (0 in 2-D).
    """

    status: PlanStatus
    path: np.ndarray
    length: float
    min_clearance: float
    method: str
    message: str = ""
    stats: dict[str, Any] = field(default_factory=dict)
    optimal_length: float | None = None
    cost: float = None  # type: ignore[assignment]  # None: the length (set below)
    climb: float = 0.0
    descent: float = 0.0

    def __post_init__(self) -> None:
        if self.cost is None:
            object.__setattr__(self, "cost", self.length)

    @property
    def success(self) -> bool:
        """True when status is SUCCESS."""
        return self.status is PlanStatus.SUCCESS

    @property
    def ratio_to_optimal(self) -> float | None:
        """``length / optimal_length`` (1.0 is optimal), or None when not compared."""
        if self.optimal_length is None:
            return None
        if not self.success or not math.isfinite(self.optimal_length):
            return math.inf if self.optimal_length != math.inf else None
        if self.optimal_length == 0.0:
            return 1.0
        return self.length / self.optimal_length


def plan_result(status: PlanStatus, path: np.ndarray, length: float, min_clearance: float,
                method: str, message: str, stats: dict[str, Any]) -> PlanResult:
    """Return ``PlanResult(status, path, length, min_clearance, method, message, stats)``.

    The same object, built without the frozen dataclass's per-field ``__setattr__`` calls
    (the front builds one per query, and they were microseconds of it); every other field
    takes its default, ``cost`` the length, as :meth:`PlanResult.__post_init__` sets it.
    """
    result = object.__new__(PlanResult)
    result.__dict__.update(status=status, path=path, length=length, min_clearance=min_clearance,
                           method=method, message=message, stats=stats, optimal_length=None,
                           cost=length, climb=0.0, descent=0.0)
    return result


def success_output(path: np.ndarray, stats: dict[str, Any]) -> PlannerOutput:
    """Return ``PlannerOutput(PlanStatus.SUCCESS, path, "", stats)``, built fast.

    As :func:`plan_result` builds a result: the planners return one per query.
    """
    out = object.__new__(PlannerOutput)
    out.__dict__.update(status=PlanStatus.SUCCESS, path=path, message="", stats=stats)
    return out


def path_length(path: np.ndarray) -> float:
    """Return a polyline's length, summed as NumPy sums it (compiled with the kernels on).

    Parameters
    ----------
    path : numpy.ndarray
        Waypoints, shape (N, 2), N >= 2.

    Returns
    -------
    float
        ``np.hypot(*np.diff(path, axis=0).T).sum()``, bit for bit.
    """
    if kernel_switch.enabled():
        compiled = kernel_switch.kernel_module("detours").polyline_length
        return float(compiled(np.ascontiguousarray(path, dtype=np.float64)))
    legs = np.diff(path, axis=0)
    return float(np.hypot(legs[:, 0], legs[:, 1]).sum())


def world_path(local: np.ndarray, origin: np.ndarray, first: np.ndarray, last: np.ndarray
               ) -> tuple[np.ndarray, float]:
    """Return a local path in world coordinates, its ends set exactly, and its length.

    Parameters
    ----------
    local : numpy.ndarray
        Waypoints, local frame, float64, shape (N, 2), N >= 2.
    origin : numpy.ndarray
        The frame's origin.
    first, last : numpy.ndarray
        The end points as given (world), written over the converted ends.

    Returns
    -------
    world : numpy.ndarray
        ``local + origin`` with ``world[0], world[-1] = first, last``.
    length : float
        :func:`path_length` of ``local``.
    """
    if kernel_switch.enabled() and _plain_point(origin) and _plain_point(first) \
            and _plain_point(last):
        compiled = kernel_switch.kernel_module("detours").world_path
        world, length = compiled(np.ascontiguousarray(local), origin, first, last)
        return world, float(length)
    world = local + origin
    world[0], world[-1] = first, last
    return world, path_length(local)


def _plain_point(p: np.ndarray) -> bool:
    return type(p) is np.ndarray and p.dtype == np.float64 and p.shape == (2,)


def options_key(method: str, model: ObstacleModel, options: Mapping[str, Any]) -> tuple | None:
    """Return a key for a method's set of options, or None when a value cannot be a key.

    Each value's type is part of it (1 == True, but only True is a flag).
    """
    key = (method, model, tuple(sorted((k, type(v), v) for k, v in options.items()))
           if options else ())
    try:
        hash(key)
    except TypeError:
        return None
    return key


def optimal_length_of(exact: PlanResult) -> float | None:
    """Return the optimum an exact result stands for: its length, inf if none, None if unknown.

    Parameters
    ----------
    exact : PlanResult
        A result of an exact planner (``Capabilities.exact``).

    Returns
    -------
    float or None
        The length on SUCCESS, ``inf`` on NO_PATH, None when it timed out or failed.
    """
    if exact.success:
        return exact.length
    if exact.status is PlanStatus.NO_PATH:
        return math.inf
    return None


@dataclass(frozen=True)
class PlannerOutput:
    """What a planner's query returns before checking (internal; users see PlanResult).

    Attributes
    ----------
    status : PlanStatus
        ``SUCCESS`` (with a local-frame path) or ``NO_PATH`` (the planner proved none
        exists in its model). Failures and timeouts are raised, not returned.
    path : numpy.ndarray or None
        Waypoints, shape (N, 2), local frame.
    message : str
        Notes, or why there is no path.
    stats : dict
        The planner's counters.
    """

    status: PlanStatus
    path: np.ndarray | None = None
    message: str = ""
    stats: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.status not in (PlanStatus.SUCCESS, PlanStatus.NO_PATH):
            raise TypeError(f"a planner returns SUCCESS or NO_PATH, not {self.status.name}; "
                            "raise PlanningFailure or PlanningTimeout instead")


@dataclass(frozen=True)
class Capabilities:
    """What a planner can do; the front and :func:`igpath.compare` choose by these.

    Attributes
    ----------
    exact : bool
        Its paths are the exact shortest among the obstacles of its model (the reference
        ``compare`` measures the others against).
    obstacle_models : tuple of ObstacleModel
        The obstacle models it plans among.
    needs_bounds : bool
        It refuses a workspace without bounds.
    three_d : bool
        It plans in 3-D (no built-in planner does yet).
    """

    exact: bool = False
    obstacle_models: tuple[ObstacleModel, ...] = (ObstacleModel.HULL,)
    needs_bounds: bool = False
    three_d: bool = False


class Deadline:
    """A wall-clock budget for one query.

    Parameters
    ----------
    seconds : float or None
        Time allowed; None for no limit.
    """

    __slots__ = ("limit", "_end")

    def __init__(self, seconds: float | None) -> None:
        self.limit = seconds
        self._end = math.inf if seconds is None else time.perf_counter() + seconds

    def check(self) -> None:
        """Raise :class:`PlanningTimeout` once the time is up."""
        if time.perf_counter() > self._end:
            raise PlanningTimeout(f"time limit of {self.limit} s reached")


class Planner(ABC):
    """Base class of every planner: prepared once per workspace, queried many times.

    Subclasses set ``name`` and ``capabilities``, declare their options as a nested frozen
    dataclass ``Options`` (see the module docstring), and implement :meth:`query`.

    Parameters
    ----------
    workspace : Workspace
        The obstacles, frame, clearance and bounds to plan in.
    obstacle_model : ObstacleModel
        Which obstacle shapes to plan around (one of ``capabilities.obstacle_models``).
    options : OptionsBase, optional
        An instance of the planner's ``Options`` (default: all defaults).
    """

    name: ClassVar[str]
    #: The planner's options; a planner without options keeps NoOptions.
    Options: ClassVar[type[OptionsBase]] = NoOptions
    capabilities: ClassVar[Capabilities] = Capabilities()
    #: The same as ``capabilities.obstacle_models`` (kept for callers that read it).
    obstacle_models: ClassVar[tuple[ObstacleModel, ...]] = Capabilities().obstacle_models

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        cls.obstacle_models = cls.capabilities.obstacle_models

    def __init__(self, workspace: Workspace, obstacle_model: ObstacleModel,
                 options: OptionsBase | None = None) -> None:
        # An Environment stands for its workspace (callers that built planners from one);
        # the planner keeps only the workspace.
        self.workspace = getattr(workspace, "workspace", workspace)
        self.obstacle_model = obstacle_model
        self.options = self.Options() if options is None else options

    @property
    def obstacles(self) -> ObstacleSet:
        """The obstacles this planner avoids (grown by the clearance in ``inflate`` mode)."""
        return self.workspace.grown_covers(self.obstacle_model)

    @classmethod
    def option_names(cls) -> list[str]:
        """Return the option names, in declaration order."""
        return cls.Options.names()

    @classmethod
    def check_model(cls, model: ObstacleModel) -> None:
        """Raise InvalidInputError unless the planner plans around ``model``'s obstacles."""
        if model not in cls.capabilities.obstacle_models:
            supported = ", ".join(repr(m.value) for m in cls.capabilities.obstacle_models)
            raise InvalidInputError(f"model: method {cls.name!r} supports only {supported}, "
                                    f"not {model.value!r}")

    @classmethod
    def parse_options(cls, options: Mapping[str, Any]) -> OptionsBase:
        """Return ``options`` converted to the planner's ``Options``, or raise naming the bad one.

        Parameters
        ----------
        options : mapping
            Option names to values, as a user gave them.

        Returns
        -------
        OptionsBase
            An instance of ``cls.Options``.

        Raises
        ------
        InvalidInputError
            On an unknown option (listing the valid ones) or a bad value.
        """
        return cls.Options.from_mapping(options, owner=f"method {cls.name!r}")

    @abstractmethod
    def query(self, start: np.ndarray, goal: np.ndarray, deadline: Deadline) -> PlannerOutput:
        """Plan from ``start`` to ``goal`` (local frame, both outside every obstacle).

        Parameters
        ----------
        start, goal : numpy.ndarray
            Shape (2,).
        deadline : Deadline
            Call ``deadline.check()`` inside loops.

        Returns
        -------
        PlannerOutput
            SUCCESS or NO_PATH.

        Raises
        ------
        PlanningFailure
            When the planner gives up (status FAILED).
        PlanningTimeout
            When the deadline passes (status TIMEOUT).
        """
