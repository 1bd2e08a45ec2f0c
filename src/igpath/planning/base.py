"""What every planner shares: the status enum, the result, the planner interface, the deadline.

A planner is prepared once per environment (it may build a graph or a grid) and then answers
many queries. It works in the environment's local frame and returns a raw
:class:`PlannerOutput`; :meth:`igpath.Environment.plan` checks that output against the
obstacles before it becomes a :class:`PlanResult`, so no unchecked path reaches a user.
"""

from __future__ import annotations

import inspect
import math
import time
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from enum import StrEnum
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from ..errors import IgpathError, InvalidInputError
from ..options import ObstacleModel

if TYPE_CHECKING:
    from ..environment import Environment
    from ..obstacles import ObstacleSet

__all__ = [
    "PlanStatus",
    "PlanResult",
    "PlannerOutput",
    "Planner",
    "Deadline",
    "PlanningTimeout",
    "PlanningFailure",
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
    """A checked answer to one query.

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


@dataclass
class PlannerOutput:
    """What a planner returns before checking: local-frame waypoints or a failure status."""

    status: PlanStatus
    path: np.ndarray | None = None
    message: str = ""
    stats: dict[str, Any] = field(default_factory=dict)


class PlanningTimeout(IgpathError):
    """Raised inside a planner when its deadline passes; becomes status TIMEOUT.

    A planner may fill ``stats`` (its counters so far) before the error leaves ``query``;
    they become the TIMEOUT result's stats.
    """

    def __init__(self, *args: object) -> None:
        super().__init__(*args)
        self.stats: dict[str, Any] = {}


class PlanningFailure(IgpathError):
    """Raised inside a planner that gives up (work bound, cycle); becomes status FAILED."""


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
    """Base class of every planner: prepared once per environment, queried many times.

    Subclasses set ``name``, take their options as keyword-only constructor arguments (the
    option names are what the benchmark sweeps), and implement :meth:`query`.

    Parameters
    ----------
    env : Environment
        The environment to plan in.
    obstacle_model : ObstacleModel
        Which obstacle shapes to plan around.
    """

    name: ClassVar[str]
    #: Obstacle models the planner supports.
    obstacle_models: ClassVar[tuple[ObstacleModel, ...]] = (ObstacleModel.HULL,)

    def __init__(self, env: Environment, obstacle_model: ObstacleModel) -> None:
        self.env = env
        self.obstacle_model = obstacle_model

    @property
    def obstacles(self) -> ObstacleSet:
        """The obstacles this planner avoids (grown by the clearance in ``inflate`` mode)."""
        return self.env.planning_obstacles(self.obstacle_model)

    @classmethod
    def option_names(cls) -> list[str]:
        """Return the option names: the constructor's keyword-only arguments."""
        params = inspect.signature(cls.__init__).parameters.values()
        return [p.name for p in params if p.kind is inspect.Parameter.KEYWORD_ONLY]

    @classmethod
    def check_options(cls, options: dict[str, Any]) -> None:
        """Raise InvalidInputError naming any option the planner does not take."""
        valid = cls.option_names()
        for key in options:
            if key not in valid:
                listed = ", ".join(valid) if valid else "none"
                raise InvalidInputError(
                    f"method {cls.name!r}: unknown option {key!r}; valid options: {listed}"
                )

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
        """
