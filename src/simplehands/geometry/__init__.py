"""Shapes, poses, symmetry groups and convex sections (numpy/scipy only)."""

from simplehands.geometry.polygon import ConvexPolygon
from simplehands.geometry.section import (
    RayEntry,
    edge_normals,
    enclosing_radius,
    ray_entry,
    support,
)

__all__ = ["ConvexPolygon", "RayEntry", "edge_normals", "enclosing_radius", "ray_entry", "support"]
