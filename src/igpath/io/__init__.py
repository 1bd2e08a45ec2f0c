"""Reading and writing: scenario readers and output writers, found by suffix (see .registry)."""

from .registry import available_outputs, read_input, write_output
from .results import PlanOutput
from .scenario_json import read_scenario, write_scenario

__all__ = ["read_scenario", "write_scenario", "write_output", "read_input", "available_outputs",
           "PlanOutput"]
