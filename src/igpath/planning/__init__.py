"""Planners behind one interface, their registry, and the shared path post-processing."""

from .base import Capabilities, Deadline, Planner, PlannerOutput, PlanResult, PlanStatus
from .registry import available_methods, exact_method, planner_class, register

__all__ = [
    "Capabilities",
    "Deadline",
    "Planner",
    "PlannerOutput",
    "PlanResult",
    "PlanStatus",
    "available_methods",
    "exact_method",
    "planner_class",
    "register",
]
