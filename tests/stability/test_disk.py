"""Disk between point fingers (Fig. 4): closed forms, symmetry, exact derivatives."""

from __future__ import annotations

import math

import numpy as np
import pytest

from simplehands.errors import ParameterError
from simplehands.stability.disk import (
    DiskGrasp,
    analytic_bounds,
    center_eigenvalues,
    center_eigenvalues_closed_form,
    contact_distances,
    potential,
    potential_derivatives,
    potential_range,
    touching,
)

#: Round-off of sums of a few O(k a^2) terms.
ROUNDOFF = 1e-12
#: Central differences with step 1e-5 on O(1) curvatures: truncation ~1e-10, round-off
#: ~1e-16 / 1e-5 = 1e-11 on gradients and ~1e-11 / 1e-5 on Hessians from gradients.
FD_STEP = 1e-5
FD_TOL = 1e-7


def random_in_disk(rng: np.random.Generator, a: float, n: int, frac: float = 0.999) -> np.ndarray:
    rho = frac * a * np.sqrt(rng.uniform(size=n))
    beta = rng.uniform(0.0, 2.0 * math.pi, size=n)
    return np.stack([rho * np.cos(beta), rho * np.sin(beta)], axis=-1)


def test_contact_point_is_where_the_line_enters_the_disk() -> None:
    # Independent of the formula: the fingertip lies on the circle, and moving it a
    # little further out along its line leaves the disk (it is the outer crossing).
    rng = np.random.default_rng(1)
    grasp = DiskGrasp.equally_spaced(5, 0.8)
    p = random_in_disk(rng, 0.8, 200)
    s = contact_distances(grasp, p)
    tips = s[..., None] * grasp.directions  # (200, 5, 2)
    np.testing.assert_allclose(np.linalg.norm(tips - p[:, None, :], axis=-1), 0.8, atol=1e-12)
    out = (s + 1e-6)[..., None] * grasp.directions
    assert np.all(np.linalg.norm(out - p[:, None, :], axis=-1) > 0.8)


def test_two_fingers_potential_is_the_closed_form_saddle() -> None:
    # Sum of (x + h)^2 + (h - x)^2 with h^2 = a^2 - y^2 is 2 (x^2 + a^2 - y^2).
    rng = np.random.default_rng(2)
    for _ in range(5):
        a, k = rng.uniform(0.1, 3.0), rng.uniform(0.1, 10.0)
        grasp = DiskGrasp.equally_spaced(2, a, stiffness=k)
        p = random_in_disk(rng, a, 500)
        expected = k * (p[:, 0] ** 2 + a * a - p[:, 1] ** 2)
        np.testing.assert_allclose(potential(grasp, p), expected, rtol=ROUNDOFF, atol=ROUNDOFF)
        _, grad, hess = potential_derivatives(grasp, p)
        np.testing.assert_allclose(grad, 2 * k * p * [1.0, -1.0], atol=1e-10 * k * a)
        np.testing.assert_allclose(
            hess, np.broadcast_to(np.diag([2 * k, -2 * k]), hess.shape), atol=1e-8 * k
        )


@pytest.mark.parametrize("k", [0.5, 1.0, 7.0])
def test_two_finger_eigenvalues_at_the_centre(k: float) -> None:
    grasp = DiskGrasp.equally_spaced(2, 0.37, stiffness=k)
    lam = center_eigenvalues(grasp)
    np.testing.assert_allclose(lam, [-2 * k, 2 * k], rtol=ROUNDOFF)
    np.testing.assert_allclose(center_eigenvalues_closed_form(grasp), lam, rtol=ROUNDOFF)
    # A saddle: symmetric about zero (the Hessian is traceless).
    assert lam[0] == pytest.approx(-lam[1], abs=ROUNDOFF)


def test_four_fingers_constant_potential() -> None:
    rng = np.random.default_rng(3)
    for _ in range(5):
        a, k = rng.uniform(0.1, 3.0), rng.uniform(0.1, 10.0)
        grasp = DiskGrasp.equally_spaced(4, a, stiffness=k)
        p = random_in_disk(rng, a, 2000)
        assert np.all(touching(grasp, p))
        u = potential(grasp, p)
        # U = 2 k a^2 (four springs, each 1/2 k s^2, summing to 4 k a^2 / 2).
        np.testing.assert_allclose(u, 2 * k * a * a, rtol=ROUNDOFF)
        _, grad, hess = potential_derivatives(grasp, p)
        np.testing.assert_allclose(grad, 0.0, atol=1e-10 * k * a)
        # Zero stiffness everywhere; the terms cancelled grow like a^3 / h^3 near the rim.
        inner = np.hypot(p[:, 0], p[:, 1]) < 0.9 * a
        np.testing.assert_allclose(hess[inner], 0.0, atol=1e-9 * k)


@pytest.mark.parametrize("n", [6, 8])
def test_even_fingers_constant_potential(n: int) -> None:
    rng = np.random.default_rng(n)
    grasp = DiskGrasp.equally_spaced(n, 1.3, stiffness=2.0)
    u = potential(grasp, random_in_disk(rng, 1.3, 500))
    np.testing.assert_allclose(u, 0.5 * n * 2.0 * 1.3**2, rtol=ROUNDOFF)


@pytest.mark.parametrize("n", [2, 3, 4, 5, 7])
def test_centre_is_an_equilibrium(n: int) -> None:
    _, grad, _ = potential_derivatives(DiskGrasp.equally_spaced(n, 0.9), np.zeros(2))
    np.testing.assert_allclose(grad, 0.0, atol=ROUNDOFF)


def test_closed_form_eigenvalues_for_arbitrary_directions() -> None:
    rng = np.random.default_rng(4)
    for _ in range(20):
        n = int(rng.integers(3, 7))
        # Random directions jittered about equal spacing, so they surround the disk.
        angles = 2 * math.pi * np.arange(n) / n + rng.uniform(-0.4, 0.4, n) * math.pi / n
        grasp = DiskGrasp(rng.uniform(0.2, 2.0), tuple(angles), rng.uniform(0.5, 3.0))
        np.testing.assert_allclose(
            center_eigenvalues(grasp), center_eigenvalues_closed_form(grasp), atol=1e-10
        )


def test_derivatives_match_finite_differences() -> None:
    rng = np.random.default_rng(5)
    checked = 0
    for _ in range(30):
        n = int(rng.integers(2, 6))
        a = rng.uniform(0.3, 2.0)
        grasp = DiskGrasp.equally_spaced(n, a, stiffness=rng.uniform(0.5, 3.0))
        # Inside and outside the all-touch region (some fingers then leave the disk).
        p = rng.uniform(-1.3 * a, 1.3 * a, size=2)
        v = p[0] * grasp.directions[:, 1] - p[1] * grasp.directions[:, 0]
        s = np.nan_to_num(contact_distances(grasp, p), nan=1.0)
        if np.min(np.abs(np.abs(v) - a)) < 0.05 * a or np.min(np.abs(s)) < 1e-3 * a:
            # Near a tangent line (curvature a^2 / h^3 blows up, U jumps at it) or a
            # finger just leaving the disk (U only C^1): central differences fail.
            continue
        checked += 1
        _, grad, hess = potential_derivatives(grasp, p)
        for j in range(2):
            e = np.zeros(2)
            e[j] = FD_STEP
            fd = (potential(grasp, p + e) - potential(grasp, p - e)) / (2 * FD_STEP)
            assert grad[j] == pytest.approx(float(fd), abs=FD_TOL)
            gp = potential_derivatives(grasp, p + e)[1]
            gm = potential_derivatives(grasp, p - e)[1]
            np.testing.assert_allclose(hess[:, j], (gp - gm) / (2 * FD_STEP), atol=1e-6)
    assert checked >= 15


def test_vectorized_equals_loop() -> None:
    rng = np.random.default_rng(6)
    grasp = DiskGrasp.equally_spaced(3, 1.0)
    p = rng.uniform(-1.2, 1.2, size=(4, 5, 2))
    u, g, h = potential_derivatives(grasp, p)
    for idx in np.ndindex(4, 5):
        ui, gi, hi = potential_derivatives(grasp, p[idx])
        # Same formulas; einsum may sum in another order, so equal to round-off.
        assert u[idx] == pytest.approx(float(ui), rel=ROUNDOFF)
        np.testing.assert_allclose(g[idx], gi, rtol=ROUNDOFF, atol=ROUNDOFF)
        np.testing.assert_allclose(h[idx], hi, rtol=ROUNDOFF, atol=ROUNDOFF)


def test_all_fingers_touch_exactly_inside_the_disk() -> None:
    rng = np.random.default_rng(7)
    for n in (2, 3, 4, 5):
        grasp = DiskGrasp.equally_spaced(n, 1.0)
        p = rng.uniform(-2.0, 2.0, size=(4000, 2))
        all_touch = np.all(touching(grasp, p), axis=-1)
        np.testing.assert_array_equal(all_touch, np.hypot(p[:, 0], p[:, 1]) < 1.0)


def test_potential_range_two_and_four_fingers() -> None:
    two = potential_range(DiskGrasp.equally_spaced(2, 1.5, stiffness=2.0))
    # k (x^2 + a^2 - y^2) on the closed disk: 0 at (0, +-a), 2 k a^2 at (+-a, 0).
    assert two.potential_min == pytest.approx(0.0, abs=ROUNDOFF)
    assert two.potential_max == pytest.approx(2 * 2.0 * 1.5**2, rel=ROUNDOFF)
    assert abs(two.argmin[0]) < ROUNDOFF and abs(two.argmax[1]) < ROUNDOFF
    assert (two.bound_low, two.bound_high) == pytest.approx((0.0, 9.0))
    four = potential_range(DiskGrasp.equally_spaced(4, 1.5, stiffness=2.0))
    assert four.potential_min == pytest.approx(9.0, rel=ROUNDOFF)
    assert four.potential_max == pytest.approx(9.0, rel=ROUNDOFF)


def test_samples_respect_analytic_bounds() -> None:
    rng = np.random.default_rng(8)
    for _ in range(20):
        n = int(rng.integers(3, 8))
        angles = 2 * math.pi * np.arange(n) / n + rng.uniform(-0.3, 0.3, n) * math.pi / n
        grasp = DiskGrasp(rng.uniform(0.2, 2.0), tuple(angles), rng.uniform(0.5, 3.0))
        lo, hi = analytic_bounds(grasp)
        u = potential(grasp, random_in_disk(rng, grasp.radius, 3000, frac=1.0))
        scale = grasp.stiffness * grasp.radius**2
        assert np.all(u >= lo - ROUNDOFF * scale)
        assert np.all(u <= hi + ROUNDOFF * scale)


def test_three_fingers_are_flat_to_second_order() -> None:
    # Equal spacing with N = 3: sum u u^T = sum n n^T = 3/2 I, so the centred Hessian
    # vanishes; U - 3 k a^2 / 2 is a cubic (a monkey saddle), O(|p|^3).
    grasp = DiskGrasp.equally_spaced(3, 1.0)
    np.testing.assert_allclose(center_eigenvalues(grasp), 0.0, atol=ROUNDOFF)
    for eps in (1e-2, 1e-3):
        p = eps * np.array([[1.0, 0.0], [-1.0, 0.0]])
        du = potential(grasp, p) - 1.5
        assert np.all(np.abs(du) < 2 * eps**3)
        assert du[0] == pytest.approx(-du[1], rel=1e-3)  # odd in p


def test_validation() -> None:
    with pytest.raises(ParameterError, match="radius"):
        DiskGrasp(radius=0.0)
    with pytest.raises(ParameterError, match="radius"):
        DiskGrasp(radius=float("nan"))
    with pytest.raises(ParameterError, match="stiffness"):
        DiskGrasp(stiffness=-1.0)
    with pytest.raises(ParameterError, match="angles"):
        DiskGrasp(angles=(0.0, 0.5, 1.0))  # all on one side: no grasp
    with pytest.raises(ParameterError, match="fingers"):
        DiskGrasp.equally_spaced(1)
