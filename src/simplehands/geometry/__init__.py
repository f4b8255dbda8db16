"""Shapes, poses, symmetry groups and convex sections (numpy/scipy only)."""

from simplehands.geometry.polygon import ConvexPolygon

__all__ = ["ConvexPolygon"]
