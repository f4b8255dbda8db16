"""The marching-tetrahedra isosurface of a sphere lies on it and has its area."""

from __future__ import annotations

import math

import numpy as np

from simplehands.plots._marching import isosurface


def test_sphere_isosurface() -> None:
    x = np.linspace(-1.0, 1.0, 31)
    f = np.sum(np.stack(np.meshgrid(x, x, x, indexing="ij")) ** 2, axis=0)
    r = 0.7
    tris = isosurface((x, x, x), f, r * r)
    radii = np.linalg.norm(tris.reshape(-1, 3), axis=1)
    # Linear interpolation of f = |x|^2 along a tetrahedron edge of length L errs by
    # at most ~L^2 / (8 r) in radius; the longest edge is the cell diagonal sqrt(3) h.
    h = x[1] - x[0]
    assert np.max(np.abs(radii - r)) < 1.1 * 3 * h * h / (8 * r)
    area = 0.5 * np.linalg.norm(np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]), axis=1)
    # Inscribed facets are slightly smaller than the sphere: within 2 %.
    assert abs(area.sum() / (4 * math.pi * r * r) - 1) < 0.02


def test_nothing_where_level_is_missed() -> None:
    x = np.linspace(0.0, 1.0, 5)
    assert isosurface((x, x, x), np.ones((5, 5, 5)), 2.0).shape == (0, 3, 3)
