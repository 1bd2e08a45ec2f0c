"""Geometry core: coercion of raw coordinates, convex hulls, inflation and segment predicates."""

from .coercion import as_point, as_vertices
from .hull import convex_hull, signed_area
from .inflation import inflate_convex
from .predicates import cross, segment_enters_interior, segment_geometry

__all__ = [
    "as_point",
    "as_vertices",
    "convex_hull",
    "signed_area",
    "inflate_convex",
    "cross",
    "segment_enters_interior",
    "segment_geometry",
]
