"""Ray entry into a posed convex polygon: brute force, finite differences, vertices."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from simplehands.geometry.polygon import ConvexPolygon
from simplehands.geometry.section import (
    contains,
    enclosing_radius,
    posed_vertices,
    ray_entry,
    support,
)

#: Entry distances from the closed form and from segment intersection agree to
#: round-off of a 2x2 solve on O(10) coordinates.
BRUTE_TOL = 1e-9
#: Central differences with step 1e-5 on O(1) smooth functions: truncation ~1e-10,
#: round-off ~1e-11 / 1e-5.
FD_STEP = 1e-5
#: Rays passing closer than this to a vertex are tie cases for round-off.
GRAZE_TOL = 1e-9
FD_TOL = 1e-7


def brute_entry(vertices: np.ndarray, p: np.ndarray, u: np.ndarray) -> tuple[float, float] | None:
    """Chord [s_lo, s_hi] of the line p + s u through the polygon, by intersecting
    the line with every edge segment (an independent method)."""
    params = []
    n = len(vertices)
    for k in range(n):
        a, b = vertices[k], vertices[(k + 1) % n]
        m = np.array([u, a - b]).T
        if abs(np.linalg.det(m)) < 1e-14:
            continue
        s, w = np.linalg.solve(m, a - p)
        if -1e-12 <= w <= 1 + 1e-12:
            params.append(s)
    if not params:
        return None
    lo, hi = min(params), max(params)
    return (lo, hi) if hi >= 0 else None


@st.composite
def convex_polygons(draw: st.DrawFn) -> ConvexPolygon:
    """Points on an ellipse at well-separated angles: strictly convex by construction."""
    n = draw(st.integers(3, 9))
    gaps = draw(st.lists(st.floats(0.3, 1.0), min_size=n, max_size=n))
    ang = np.cumsum(gaps) / np.sum(gaps) * 2 * math.pi
    a = draw(st.floats(0.3, 2.0))
    b = draw(st.floats(0.3, 2.0))
    tilt = draw(st.floats(-math.pi, math.pi))
    pts = np.stack([a * np.cos(ang), b * np.sin(ang)], axis=-1)
    c, s = math.cos(tilt), math.sin(tilt)
    return ConvexPolygon(pts @ np.array([[c, s], [-s, c]]))


@settings(max_examples=60, deadline=None)
@given(
    poly=convex_polygons(),
    pose=st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-math.pi, math.pi)),
    phi=st.floats(-math.pi, math.pi),
    aim=st.floats(-0.6, 0.6),
)
def test_entry_matches_brute_force(
    poly: ConvexPolygon, pose: tuple[float, float, float], phi: float, aim: float
) -> None:
    # A ray from outside (radius 4 > 2 + 1 + margin) aimed near the origin.
    p = 4.0 * np.array([math.cos(phi), math.sin(phi)])
    u = -np.array([math.cos(phi + aim), math.sin(phi + aim)])
    verts = posed_vertices(poly, pose)
    # Grazing a vertex is a hit/miss tie decided by round-off either way: skip it.
    rel = verts - p
    assume(np.min(np.abs(rel[:, 0] * u[1] - rel[:, 1] * u[0])) > GRAZE_TOL)
    res = ray_entry(poly, np.array(pose), p[None], u[None])
    chord = brute_entry(verts, p, u)
    if chord is None:
        assert not res.hit[0]
    else:
        assert res.hit[0]
        assert res.s[0] == pytest.approx(chord[0], abs=BRUTE_TOL)
        assert res.s_exit[0] == pytest.approx(chord[1], abs=BRUTE_TOL)


def test_derivatives_match_finite_differences() -> None:
    rng = np.random.default_rng(3)
    poly = ConvexPolygon.triangle_345()
    p = np.array([[4.0, 0.0], [-2.0, 2 * math.sqrt(3)], [-2.0, -2 * math.sqrt(3)]])
    u = -p / 4.0
    checked = 0
    for _ in range(40):
        q = np.array([*rng.uniform(-0.5, 0.5, 2), rng.uniform(-math.pi, math.pi)])
        res = ray_entry(poly, q, p, u)
        if not np.all(res.hit) or np.any(res.at_vertex):
            continue
        for k in range(3):
            e = np.zeros(3)
            e[k] = FD_STEP
            rp, rm = ray_entry(poly, q + e, p, u), ray_entry(poly, q - e, p, u)
            if not np.array_equal(rp.edge, res.edge) or not np.array_equal(rm.edge, res.edge):
                continue  # a vertex within one step: the one-sided branches differ
            np.testing.assert_allclose(res.grad[:, k], (rp.s - rm.s) / (2 * FD_STEP), atol=FD_TOL)
            np.testing.assert_allclose(
                res.hess[:, :, k], (rp.grad - rm.grad) / (2 * FD_STEP), atol=FD_TOL
            )
            checked += 1
    assert checked > 30


def test_translation_derivative_is_normal_over_cosine() -> None:
    # A unit square at the origin, ray along -x from (4, 0): enters x = 1 at s = 3.
    # Moving the square by dx moves the entry by -dx... i.e. ds/dx = n_x / (n . u) = -1,
    # and rotating about its centre tilts the edge: ds/dpsi = -(J n).(q - t) / (n . u)
    # = -(0, 1).(1, 0) / (-1) = 0 on the axis.
    sq = ConvexPolygon(np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]))
    res = ray_entry(sq, np.zeros(3), np.array([[4.0, 0.0]]), np.array([[-1.0, 0.0]]))
    assert res.s[0] == pytest.approx(3.0)
    np.testing.assert_allclose(res.grad[0], [-1.0, 0.0, 0.0], atol=1e-15)
    # d2s/dpsi2 by geometry: the edge line x cos(psi) + y sin(psi) = 1 meets y = 0 at
    # x = 1 / cos(psi), s = 4 - 1/cos(psi), s'' = -1 at psi = 0.
    assert res.hess[0, 2, 2] == pytest.approx(-1.0)


def test_vertex_is_flagged_and_entry_continuous() -> None:
    tri = ConvexPolygon(np.array([[0.0, 0.0], [-1.0, 1.0], [-1.0, -1.0]]))
    p, u = np.array([[4.0, 0.0]]), np.array([[-1.0, 0.0]])
    at = ray_entry(tri, np.zeros(3), p, u)
    assert at.at_vertex[0] and at.s[0] == pytest.approx(4.0)
    for dy in (1e-7, -1e-7):
        near = ray_entry(tri, np.array([0.0, dy, 0.0]), p, u)
        assert not near.at_vertex[0]
        assert near.s[0] == pytest.approx(4.0, abs=1e-6)


def test_parallel_miss_and_hit() -> None:
    sq = ConvexPolygon(np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]))
    u = np.array([[-1.0, 0.0]])
    miss = ray_entry(sq, np.zeros(3), np.array([[4.0, 1.5]]), u)
    assert not miss.hit[0] and np.isnan(miss.s[0]) and miss.edge[0] == -1
    behind = ray_entry(sq, np.zeros(3), np.array([[-4.0, 0.0]]), u)
    assert not behind.hit[0]


def test_vectorized_equals_loop() -> None:
    rng = np.random.default_rng(8)
    poly = ConvexPolygon.triangle_345()
    p = np.array([[4.0, 0.0], [-2.0, 3.0], [0.0, -4.0]])
    u = -p / np.linalg.norm(p, axis=1, keepdims=True)
    q = np.concatenate([rng.uniform(-1, 1, (5, 4, 2)), rng.uniform(-3, 3, (5, 4, 1))], axis=-1)
    batch = ray_entry(poly, q, p, u)
    for idx in np.ndindex(5, 4):
        one = ray_entry(poly, q[idx], p, u)
        np.testing.assert_array_equal(batch.s[idx], one.s)
        np.testing.assert_array_equal(batch.grad[idx], one.grad)
        np.testing.assert_array_equal(batch.hess[idx], one.hess)


def test_support_contains_and_enclosing_radius() -> None:
    tri = ConvexPolygon.triangle_345()
    # A right triangle's smallest enclosing circle has the hypotenuse as diameter.
    assert enclosing_radius(tri) == pytest.approx(2.5)
    eq = ConvexPolygon.from_side_lengths(1.0, 1.0, 1.0)
    assert enclosing_radius(eq) == pytest.approx(1.0 / math.sqrt(3.0))
    # An obtuse triangle: the longest side is the diameter, not the circumcircle.
    obt = ConvexPolygon(np.array([[0.0, 0.0], [4.0, 0.0], [2.0, 0.5]]))
    assert enclosing_radius(obt) == pytest.approx(2.0)
    d = np.array([[1.0, 0.0], [0.0, 1.0]])
    np.testing.assert_allclose(support(tri, d), tri.vertices.max(axis=0))
    assert contains(tri, np.zeros(3), tri.centroid[None])[0]
    assert not contains(tri, np.zeros(3), np.array([[10.0, 0.0]]))[0]
