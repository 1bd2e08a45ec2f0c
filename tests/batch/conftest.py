"""Shared scenes for the batch tests: a seeded dense 40x40 map and random queries on it."""

import pytest

import igpath
from igpath.generate import random_scenario


@pytest.fixture(scope="session")
def dense_scenario():
    return random_scenario(40, 30, seed=1)


@pytest.fixture(scope="session")
def dense_env(dense_scenario):
    return igpath.Environment(dense_scenario.obstacles, clearance=0.5,
                              bounds=dense_scenario.bounds)
