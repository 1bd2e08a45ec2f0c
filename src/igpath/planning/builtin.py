"""Importing this module registers the built-in planners (one import line per planner)."""

from . import igp, traditional  # noqa: F401
from . import visgraph  # noqa: F401, I001
