"""The built-in demonstration: a dense 40×40 map like the paper's, planned by every method."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .environment import Environment
from .generate import random_scenario
from .planning.base import PlanResult
from .planning.registry import available_methods
from .scenario import Scenario

__all__ = ["DEMO_SEED", "demo_scenario", "DemoRun", "run_demo"]

DEMO_SEED = 7
_DEMO_GOAL = np.array([30.0, 38.0])


def demo_scenario() -> Scenario:
    """Return the demo's seeded 40×40 scenario: 30 convex obstacles, start (1, 1), goal (30, 38)."""
    scenario = random_scenario(40, 30, DEMO_SEED, goals=1, clearance=0.5)
    env = Environment(scenario.obstacles, clearance=0.5)
    try:
        env.check_endpoint(_DEMO_GOAL, "goal")
        scenario.goals = [_DEMO_GOAL.copy()]
    except ValueError:
        pass  # keep the generator's free goal
    return scenario


@dataclass
class DemoRun:
    """The demo's environment and one result per method."""

    env: Environment
    scenario: Scenario
    results: list[PlanResult]


def run_demo() -> DemoRun:
    """Plan the demo scenario with every registered method."""
    scenario = demo_scenario()
    env = Environment(scenario.obstacles, clearance=0.5, bounds=scenario.bounds)
    results = [env.plan(scenario.start, scenario.goals[0], m) for m in available_methods()]
    return DemoRun(env, scenario, results)
