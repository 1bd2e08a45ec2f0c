"""Navigation meshes of the free space and the Polyanya search over them."""

from .locate import PointLocator
from .mesh import NavMesh, build_navmesh, free_box
from .search import SearchMesh, SearchResult, polyanya

__all__ = ["NavMesh", "build_navmesh", "free_box", "PointLocator", "SearchMesh",
           "SearchResult", "polyanya"]
