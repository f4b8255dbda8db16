"""Convex polygon validation and basic measures."""

from __future__ import annotations

import numpy as np
import pytest

from simplehands.errors import ParameterError
from simplehands.geometry import ConvexPolygon


def test_345_triangle() -> None:
    tri = ConvexPolygon.triangle_345()
    assert tri.area == pytest.approx(6.0, abs=1e-12)
    np.testing.assert_allclose(tri.centroid, [0.0, 0.0], atol=1e-12)
    sides = np.linalg.norm(np.roll(tri.vertices, -1, axis=0) - tri.vertices, axis=1)
    np.testing.assert_allclose(sorted(sides), [3.0, 4.0, 5.0], atol=1e-12)


def test_clockwise_input_is_reordered() -> None:
    square = ConvexPolygon(np.array([[0, 0], [0, 1], [1, 1], [1, 0]], dtype=float))
    assert square.area == pytest.approx(1.0)
    assert square.mirrored().area == pytest.approx(1.0)


@pytest.mark.parametrize(
    "verts",
    [
        [[0, 0], [2, 0], [1, 0.2], [1, 2]],  # reflex vertex: not convex
        [[0, 0], [1, 0], [2, 0], [1, 1]],  # collinear vertices
        [[0, 0], [1, 1], [1, 0], [0, 1]],  # bow tie: self-intersecting
        [[0, 0], [1, 0]],  # too few vertices
        [[0, 0], [1, np.nan], [0, 1]],  # NaN
        # A pentagram: every turn is to the left but it winds twice.
        [[np.cos(a), np.sin(a)] for a in np.arange(5) * 4 * np.pi / 5],
    ],
)
def test_rejects_bad_polygons(verts: list[list[float]]) -> None:
    with pytest.raises(ParameterError, match="vertices"):
        ConvexPolygon(np.array(verts, dtype=float))


def test_rejects_impossible_triangle() -> None:
    with pytest.raises(ParameterError, match="triangle inequality"):
        ConvexPolygon.from_side_lengths(1, 2, 4)
