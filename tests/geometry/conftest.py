"""Small closed meshes for the geometry tests, built here (no files from elsewhere)."""

from __future__ import annotations

import numpy as np
import pytest

#: An L-shaped plate 20 x 20 mm with a 10 x 10 mm notch, 10 mm thick; vertex 0 is the
#: reflex corner.
L_SHAPE = [(0.01, 0.01), (0.01, 0.02), (0.0, 0.02), (0.0, 0.0), (0.02, 0.0), (0.02, 0.01)]
L_HEIGHT = 0.01


def extrude_star_polygon(
    poly: list[tuple[float, float]], height: float
) -> tuple[np.ndarray, np.ndarray]:
    """A closed prism over a CCW polygon star-shaped from its vertex 0, z in [0, h].

    The caps are fans from vertex 0, valid because every other vertex is visible from
    it (true of an L whose vertex 0 is the reflex corner).
    """
    p = np.asarray(poly, dtype=float)
    n = p.shape[0]
    v = np.vstack([np.column_stack([p, np.zeros(n)]), np.column_stack([p, np.full(n, height)])])
    faces = []
    for i in range(1, n - 1):
        faces.append([0, i + 1, i])  # bottom, outward normal -z
        faces.append([n, n + i, n + i + 1])  # top, outward normal +z
    for i in range(n):
        j = (i + 1) % n
        faces.append([i, j, n + j])
        faces.append([i, n + j, n + i])
    return v, np.array(faces)


@pytest.fixture
def l_mesh() -> tuple[np.ndarray, np.ndarray]:
    """Vertices (12, 3) m and triangles of the L-shaped plate."""
    return extrude_star_polygon(L_SHAPE, L_HEIGHT)
