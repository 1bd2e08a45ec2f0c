"""Planners behind one interface, their registry, and the shared path post-processing."""

from .base import Deadline, Planner, PlannerOutput, PlanResult, PlanStatus
from .registry import available_methods, planner_class, register

__all__ = [
    "Deadline",
    "Planner",
    "PlannerOutput",
    "PlanResult",
    "PlanStatus",
    "available_methods",
    "planner_class",
    "register",
]
