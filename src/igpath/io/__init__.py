"""Reading and writing: native JSON scenarios, and (elsewhere in this package) geographic files."""

from .scenario_json import read_scenario, write_scenario

__all__ = ["read_scenario", "write_scenario"]
