"""Importing this module registers the built-in planners (one import line per planner)."""
# isort: skip_file
# The import order is the order ``available_methods()`` lists them in.

from . import igp  # noqa: F401
from . import traditional  # noqa: F401
from . import astar  # noqa: F401
from . import visgraph  # noqa: F401
from . import polyanya  # noqa: F401
