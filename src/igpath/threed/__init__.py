"""3-D planning: prisms with altitude bands, a layered planner, a single-level variant."""

from .front import Environment3D, plan_3d
from .prism import Prism
from .validation import check_path_3d

__all__ = ["Prism", "Environment3D", "plan_3d", "check_path_3d"]
