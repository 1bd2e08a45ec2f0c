"""Geometry core: coercion of raw coordinates, convex hulls, inflation and segment predicates."""

from .coercion import as_point, as_vertices
from .hull import convex_hull, signed_area
from .inflation import inflate_all, inflate_convex, inflate_polygon
from .predicates import cross, cross_xy, segment_enters_interior, segment_geometry, vector_cross

__all__ = [
    "as_point",
    "as_vertices",
    "convex_hull",
    "signed_area",
    "inflate_convex",
    "inflate_all",
    "inflate_polygon",
    "cross",
    "cross_xy",
    "vector_cross",
    "segment_enters_interior",
    "segment_geometry",
]
