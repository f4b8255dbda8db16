"""Symmetry groups: each element maps the object onto itself, and nothing else does."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from simplehands.errors import ParameterError
from simplehands.geometry import (
    Box,
    ConvexPolygon,
    Prism,
    SymmetryGroup,
    box_symmetry,
    make_object,
    prism_symmetry,
)
from simplehands.geometry.rotations import (
    quat_from_axis_angle,
    quat_rotate,
    quat_to_matrix,
    random_quat,
)
from simplehands.geometry.symmetry import _signed_permutations

#: Vertex sets compared after rotation by an exact symmetry agree to rounding (~1e-16 m
#: times a few operations); 1e-9 of the size separates them from real mismatches.
MATCH_RTOL = 1e-9


def _maps_onto_itself(points: np.ndarray, q: np.ndarray) -> bool:
    moved = quat_rotate(q, points)
    d = np.linalg.norm(moved[:, None, :] - points[None, :, :], axis=-1)
    return bool(np.all(d.min(axis=1) < MATCH_RTOL * np.abs(points).max()))


def _box_corners(size: tuple[float, float, float]) -> np.ndarray:
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    return 0.5 * signs * np.asarray(size)


@pytest.mark.parametrize(
    ("size", "order", "label"),
    [((0.04, 0.03, 0.02), 4, "D2"), ((0.02, 0.02, 0.05), 8, "D4"), ((0.03, 0.03, 0.03), 24, "O")],
)
def test_box_groups(size: tuple[float, float, float], order: int, label: str) -> None:
    g = Box(size=size).symmetry
    assert g.order == order and g.label == label
    corners = _box_corners(size)
    assert all(_maps_onto_itself(corners, q) for q in g.quats)
    # Any proper rotation mapping a box onto itself permutes its face normals, so it is
    # one of the 24 signed permutations; those outside the group must fail.
    from simplehands.geometry.rotations import matrix_to_quat

    others = [q for q in matrix_to_quat(_signed_permutations()) if not g.contains(q)]
    assert len(others) == 24 - order
    assert not any(_maps_onto_itself(corners, q) for q in others)


def _regular(n: int, r: float = 0.02, phase: float = 0.0) -> ConvexPolygon:
    t = phase + 2 * math.pi * np.arange(n) / n
    return ConvexPolygon(np.column_stack([r * np.cos(t), r * np.sin(t)]))


@pytest.mark.parametrize(
    ("polygon", "order"),
    [
        (ConvexPolygon.triangle_345(0.01), 1),  # scalene: identity only (the paper's prism)
        (ConvexPolygon(np.array([[-0.02, 0.0], [0.02, 0.0], [0.0, 0.03]])), 2),  # isosceles
        (ConvexPolygon(np.array([[0, 0], [0.04, 0], [0.04, 0.02], [0, 0.02]])), 4),  # rectangle
        (_regular(3), 6),
        (_regular(4, phase=0.3), 8),
        (_regular(6), 12),
        (
            ConvexPolygon(np.array([[0, 0], [0.03, 0], [0.04, 0.02], [0.01, 0.02]])),
            2,
        ),  # parallelogram: C2
    ],
)
def test_prism_groups(polygon: ConvexPolygon, order: int) -> None:
    prism = Prism(polygon, height=0.01)
    g = prism.symmetry
    assert g.order == order
    assert all(_maps_onto_itself(prism.vertices, q) for q in g.quats)


@pytest.mark.parametrize(
    ("side_a", "side_b", "height", "order"),
    [(0.02, 0.02, 0.02, 24), (0.02, 0.03, 0.02, 8), (0.02, 0.03, 0.03, 8), (0.02, 0.03, 0.01, 4)],
)
def test_prisms_that_are_boxes(side_a: float, side_b: float, height: float, order: int) -> None:
    # A rectangle extruded to a height equal to one of its edges is a box with a square
    # face: symmetries then also exchange a cap with a side. The rectangle is turned by
    # 0.4 rad in the plane to check the conjugation into its own axes.
    c, s = math.cos(0.4), math.sin(0.4)
    rect = np.array([[0, 0], [side_a, 0], [side_a, side_b], [0, side_b]]) @ np.array(
        [[c, s], [-s, c]]
    )
    prism = Prism(ConvexPolygon(rect), height=height)
    g = prism.symmetry
    assert g.order == order
    assert all(_maps_onto_itself(prism.vertices, q) for q in g.quats)


def test_345_prism_has_no_symmetry() -> None:
    assert make_object("prism345").symmetry.is_trivial


@settings(max_examples=40, deadline=None)
@given(
    n=st.integers(3, 9),
    phase=st.floats(0.0, 2 * math.pi),
    stretch=st.floats(1.05, 2.0),
)
def test_regular_polygon_prisms(n: int, phase: float, stretch: float) -> None:
    # A regular n-gon prism has the dihedral group D_n (2n elements); stretching it
    # along one of its mirror lines keeps at most the mirror (order 2, or 4 if n is even
    # and the perpendicular line is also a mirror).
    poly = _regular(n, phase=phase)
    assert Prism(poly, height=0.01).symmetry.order == 2 * n
    c, s = math.cos(phase), math.sin(phase)
    rot = np.array([[c, -s], [s, c]])
    stretched = poly.vertices @ rot @ np.diag([stretch, 1.0]) @ rot.T
    g = Prism(ConvexPolygon(stretched), height=0.01).symmetry
    assert g.order in (2, 4)
    verts = Prism(ConvexPolygon(stretched), height=0.01).vertices
    assert all(_maps_onto_itself(verts, q) for q in g.quats)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10_000))
def test_random_polygons_are_asymmetric(seed: int) -> None:
    # A polygon from random points has no symmetry with probability one.
    from scipy.spatial import ConvexHull

    pts = np.random.default_rng(seed).uniform(-0.02, 0.02, (12, 2))
    hull = pts[ConvexHull(pts).vertices]
    assert Prism(ConvexPolygon(hull), height=0.01).symmetry.is_trivial


def test_continuous_groups() -> None:
    cyl = make_object("cylinder").symmetry
    assert cyl.continuous == "so2" and cyl.has_flip and cyl.order == math.inf
    spin = quat_from_axis_angle(np.array([0.0, 0, 1]), 0.7)
    flip = quat_from_axis_angle(np.array([1.0, 1, 0]), math.pi)
    tilt = quat_from_axis_angle(np.array([1.0, 0, 0]), 0.3)
    assert cyl.contains(spin) and cyl.contains(flip) and not cyl.contains(tilt)
    no_flip = SymmetryGroup.so2((0, 0, 1), flip=False)
    assert no_flip.contains(spin) and not no_flip.contains(flip)
    assert (
        make_object("sphere").symmetry.contains(random_quat(5, rng=np.random.default_rng(0))).all()
    )
    # Sampled elements belong to the group.
    assert cyl.contains(cyl.sample(36)).all()
    assert cyl.sample(36).shape == (72, 4)


def test_round_trip_and_equality() -> None:
    for g in (
        box_symmetry((1.0, 1.0, 1.0)),
        prism_symmetry(_regular(5).vertices),
        SymmetryGroup.so2((0, 1, 0), flip=True),
        SymmetryGroup.so3(),
        SymmetryGroup.trivial(),
    ):
        assert SymmetryGroup.from_dict(g.to_dict()) == g
    assert box_symmetry((1.0, 2.0, 3.0)) != box_symmetry((1.0, 1.0, 1.0))


def test_invalid_groups() -> None:
    quarter = quat_from_axis_angle(np.array([0.0, 0, 1]), math.pi / 2)
    with pytest.raises(ParameterError, match="closed"):
        SymmetryGroup(np.array([[1.0, 0, 0, 0], quarter]))
    with pytest.raises(ParameterError, match="identity"):
        SymmetryGroup(np.array([quarter]))
    with pytest.raises(ParameterError):
        SymmetryGroup(continuous="so2")
    with pytest.raises(ParameterError):
        SymmetryGroup(continuous="so4")
    mats = quat_to_matrix(np.array([[1.0, 0, 0, 0], [0, 0, 0, 1.0]]))
    assert SymmetryGroup.from_matrices(mats).order == 2
