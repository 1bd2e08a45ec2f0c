"""igpath: improved geometric path planning for UAVs among polygon obstacles.

Implements "An Improved Geometrical Path Planning Algorithm for UAV in Irregular-obstacle
Environment" (convex obstacle model, Algorithms 1–3, safety threshold α) with the baselines
it is measured against.
"""

from .compare import compare
from .environment import Environment, plan
from .errors import IgpathError, InvalidInputError
from .options import ObstacleModel, Safety
from .planning import PlanResult, PlanStatus, available_methods
from .threed import Environment3D, Prism
from .workspace import Workspace

__version__ = "0.1.0"

__all__ = [
    "Environment",
    "Environment3D",
    "Prism",
    "Workspace",
    "plan",
    "compare",
    "IgpathError",
    "InvalidInputError",
    "ObstacleModel",
    "Safety",
    "PlanResult",
    "PlanStatus",
    "available_methods",
    "__version__",
]
