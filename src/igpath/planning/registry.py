"""The planner registry: a method name maps to a Planner class; one line registers a planner."""

from __future__ import annotations

from .base import Planner

__all__ = ["PLANNERS", "register", "planner_class", "available_methods"]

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


def _load_builtin() -> None:
    # Importing the planner modules registers them; done lazily to keep imports acyclic.
    from . import builtin  # noqa: F401
