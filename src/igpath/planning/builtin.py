"""Importing this module registers the built-in planners (one import line per planner)."""

from . import astar, igp, traditional  # noqa: F401
