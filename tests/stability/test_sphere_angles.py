"""The paper's finger-angle formula for a sphere, against independent geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

from simplehands.stability import FingerLayout, center_contact_angle, finger_angles

#: Agreement between two closed forms of the same angle (round-off only).
EXACT = 1e-12


def tangent_angle_by_bisection(center: np.ndarray, pivot: np.ndarray, rho: float) -> float:
    """Rotate a line about the pivot until its distance to the centre equals rho."""
    inward = -pivot / np.linalg.norm(pivot)
    lo, hi = -0.5 * math.pi, 0.5 * math.pi

    def gap(theta: float) -> float:
        direction = np.array(
            [inward[0] * math.sin(theta), inward[1] * math.sin(theta), math.cos(theta)]
        )
        rel = center - np.array([pivot[0], pivot[1], 0.0])
        along = rel @ direction
        return float(np.linalg.norm(rel - along * direction) - rho)

    # The line starts clear of the sphere (pointing up/out) and sweeps toward it.
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if gap(mid) > 0.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def test_center_closed_form_line_fingers() -> None:
    for ratio in (0.1, 0.5, 1.0):
        assert center_contact_angle(ratio, 1.0) == pytest.approx(
            math.pi / 2 - 2 * math.atan(ratio), abs=EXACT
        )
    # r = R: the fingers stand exactly vertical (Sec. 2.2).
    assert center_contact_angle(1.0, 1.0) == pytest.approx(0.0, abs=EXACT)


def test_matches_bisection_off_center() -> None:
    layout = FingerLayout.equally_spaced(3, 1.0)
    rng = np.random.default_rng(7)
    for _ in range(20):
        r = rng.uniform(0.1, 0.9)
        rho_extra = rng.uniform(0.0, 0.05)
        xy = rng.uniform(-0.05, 0.05, size=2)
        theta = finger_angles(xy, r, layout, finger_radius=rho_extra)
        center = np.array([xy[0], xy[1], r])
        for i, pivot in enumerate(layout.pivots):
            expected = tangent_angle_by_bisection(center, pivot, r + rho_extra)
            assert theta[i] == pytest.approx(expected, abs=1e-9)


def test_vectorized_equals_loop_and_nan_when_missing() -> None:
    layout = FingerLayout.equally_spaced(4, 1.0)
    pts = np.random.default_rng(3).uniform(-0.3, 0.3, size=(5, 7, 2))
    batch = finger_angles(pts, 0.4, layout)
    loop = np.array([[finger_angles(p, 0.4, layout) for p in row] for row in pts])
    np.testing.assert_array_equal(batch, loop)
    # A tiny sphere far from finger 0's plane: that finger cannot touch it.
    far = finger_angles(np.array([0.0, 0.5]), 0.05, layout)
    assert math.isnan(far[0])


#: Central differences with step H have truncation error O(H^2) ~ 1e-10 here, and
#: round-off O(eps / H^2) ~ 1e-6 for second differences: the bounds below sit above both.
FD_STEP = 1e-5
FD_GRAD_TOL = 1e-8
FD_HESS_TOL = 2e-5


def test_derivatives_match_finite_differences() -> None:
    from simplehands.stability import finger_angle_derivatives

    rng = np.random.default_rng(11)
    layout = FingerLayout.equally_spaced(3, 1.0)
    for _ in range(25):
        r = rng.uniform(0.1, 1.0)
        rho = rng.uniform(0.0, 0.05)
        xy = rng.uniform(-0.05, 0.05, size=2)
        _, grad, hess = finger_angle_derivatives(xy, r, layout, finger_radius=rho)
        for k in range(2):
            e = np.zeros(2)
            e[k] = FD_STEP
            tp = finger_angles(xy + e, r, layout, finger_radius=rho)
            tm = finger_angles(xy - e, r, layout, finger_radius=rho)
            np.testing.assert_allclose(grad[:, k], (tp - tm) / (2 * FD_STEP), atol=FD_GRAD_TOL)
            _, gp, _ = finger_angle_derivatives(xy + e, r, layout, finger_radius=rho)
            _, gm, _ = finger_angle_derivatives(xy - e, r, layout, finger_radius=rho)
            np.testing.assert_allclose(hess[:, :, k], (gp - gm) / (2 * FD_STEP), atol=FD_HESS_TOL)


def test_derivatives_match_symbolic() -> None:
    sympy = pytest.importorskip("sympy")
    from simplehands.stability import finger_angle_derivatives

    x, y = sympy.symbols("x y", real=True)
    r, rho_extra, R, phi = 0.37, 0.02, 1.0, 2 * sympy.pi / 3
    a = R - (x * sympy.cos(phi) + y * sympy.sin(phi))
    b = -x * sympy.sin(phi) + y * sympy.cos(phi)
    rho = r + rho_extra
    theta = (
        sympy.pi / 2
        - sympy.atan2(r, a)
        - sympy.atan(sympy.sqrt(rho**2 - b**2) / sympy.sqrt(a**2 + b**2 + r**2 - rho**2))
    )
    point = {x: 0.031, y: -0.017}
    layout = FingerLayout.equally_spaced(3, R)
    _, grad, hess = finger_angle_derivatives(
        np.array([0.031, -0.017]), r, layout, finger_radius=rho_extra
    )
    for i, vi in enumerate((x, y)):
        assert grad[1, i] == pytest.approx(float(sympy.diff(theta, vi).subs(point)), abs=EXACT)
        for j, vj in enumerate((x, y)):
            expected = float(sympy.diff(theta, vi, vj).subs(point))
            assert hess[1, i, j] == pytest.approx(expected, abs=1e-11)
