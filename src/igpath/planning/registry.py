"""The planner registry: a method name maps to a Planner class; one line registers a planner."""

from __future__ import annotations

from ..options import ObstacleModel
from .base import Planner

__all__ = ["PLANNERS", "register", "planner_class", "available_methods", "exact_method",
           "exact_methods"]

PLANNERS: dict[str, type[Planner]] = {}


def register(cls: type[Planner]) -> type[Planner]:
    """Class decorator: make ``cls`` available as ``method=cls.name``."""
    PLANNERS[cls.name] = cls
    return cls


def available_methods() -> list[str]:
    """Return the registered method names, in registration order."""
    _load_builtin()
    return list(PLANNERS)


def planner_class(method: str) -> type[Planner]:
    """Return the planner class for ``method``, or raise an error listing the valid methods."""
    from ..options import check_choice

    _load_builtin()
    check_choice("method", method, list(PLANNERS))
    return PLANNERS[method]


def exact_method(model: ObstacleModel = ObstacleModel.HULL) -> str | None:
    """Return the first registered method whose paths are exact shortest paths in ``model``.

    Parameters
    ----------
    model : ObstacleModel
        The obstacle model the reference must plan among.

    Returns
    -------
    str or None
        The method name (``Capabilities.exact``), or None when no exact planner supports
        the model.

    Examples
    --------
    >>> exact_method()
    'visgraph'
    """
    _load_builtin()
    for name, cls in PLANNERS.items():
        if cls.capabilities.exact and model in cls.capabilities.obstacle_models:
            return name
    return None


def exact_methods(model: ObstacleModel = ObstacleModel.HULL) -> list[str]:
    """Return every registered exact method for ``model``, in registration order.

    The first is the reference; the next stand in where it cannot be prepared (``visgraph``
    refuses maps whose graph would not fit its memory limit, ``polyanya`` does not).

    Examples
    --------
    >>> exact_methods()
    ['visgraph', 'polyanya']
    """
    _load_builtin()
    return [name for name, cls in PLANNERS.items()
            if cls.capabilities.exact and model in cls.capabilities.obstacle_models]


def _load_builtin() -> None:
    # Importing the planner modules registers them; done lazily to keep imports acyclic.
    from . import builtin  # noqa: F401
