"""Importing this module registers the built-in planners (one import line per planner)."""

from . import igp, traditional, visgraph  # noqa: F401
