"""Shapes, poses, symmetry groups and convex sections (numpy/scipy only).

trimesh and coacd are imported lazily inside :mod:`simplehands.geometry.mesh`.
"""

from simplehands.geometry.catalog import make_object, parse_object_counts
from simplehands.geometry.objects import (
    PLASTIC_DENSITY,
    Box,
    Capsule,
    Cylinder,
    ObjectSpec,
    Prism,
    Sphere,
    object_from_dict,
)
from simplehands.geometry.polygon import ConvexPolygon
from simplehands.geometry.shapes import Shape
from simplehands.geometry.symmetry import SymmetryGroup, box_symmetry, prism_symmetry

__all__ = [
    "PLASTIC_DENSITY",
    "Box",
    "Capsule",
    "ConvexPolygon",
    "Cylinder",
    "ObjectSpec",
    "Prism",
    "Shape",
    "Sphere",
    "SymmetryGroup",
    "box_symmetry",
    "make_object",
    "object_from_dict",
    "parse_object_counts",
    "prism_symmetry",
]
