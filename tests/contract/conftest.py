"""Print what the contract suite measured (rates that are reported, not hidden)."""

from __future__ import annotations


def pytest_terminal_summary(terminalreporter, exitstatus, config):  # noqa: ARG001
    from .test_planner_contract import MEASURED

    if MEASURED:
        terminalreporter.section("igpath contract measurements")
        for key, value in MEASURED.items():
            terminalreporter.write_line(f"{key}: {value}")
