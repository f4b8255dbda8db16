"""The monkey-saddle cubic term at the crossover: exact, 3-fold symmetric."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

from simplehands.stability.cubic import cubic_term, hessian_analytic, third_derivatives
from simplehands.stability.sphere import (
    SphereGrasp,
    crossover_ratio,
    hessian,
    potential,
)

#: Complex-step third derivatives vs sympy's symbolic ones: both exact, round-off only.
EXACT = 1e-10
#: Central differences of the exact Hessian with step 1e-5: truncation ~h^2 U'''''.
FD_STEP = 1e-5
FD_TOL = 1e-7


@pytest.fixture(scope="module")
def crossover_grasp() -> SphereGrasp:
    rc = crossover_ratio()
    assert rc is not None
    return SphereGrasp.large_offsets(rc)


def test_complex_hessian_equals_the_real_one() -> None:
    grasp = SphereGrasp.small_offsets(0.6, 0.2)
    for xy in ([0.0, 0.0], [0.03, -0.02], [-0.05, 0.04]):
        np.testing.assert_allclose(
            hessian_analytic(grasp, xy).real, hessian(grasp, np.array(xy)), atol=1e-13
        )


def test_third_derivatives_match_differences_of_the_hessian(crossover_grasp: SphereGrasp) -> None:
    t = third_derivatives(crossover_grasp)
    for k in range(2):
        e = np.zeros(2)
        e[k] = FD_STEP
        fd = (hessian(crossover_grasp, e) - hessian(crossover_grasp, -e)) / (2 * FD_STEP)
        np.testing.assert_allclose(t[:, :, k], fd, atol=FD_TOL)
    # Mixed partials commute: the tensor is fully symmetric.
    for perm in ((1, 0, 2), (0, 2, 1), (2, 1, 0)):
        np.testing.assert_allclose(t, np.transpose(t, perm), atol=1e-12)


def test_third_derivatives_match_sympy(crossover_grasp: SphereGrasp) -> None:
    # An independent derivation: the paper's formula typed in again for finger 0
    # (pivot on +x: a = 1 - x, b = y) and differentiated symbolically. Every finger
    # sees the centred sphere alike, so U's third-derivative tensor is the sum of
    # finger 0's tensor rotated by each finger's azimuth.
    x, y = sp.symbols("x y", real=True)
    r = sp.Float(crossover_grasp.radius, 30)
    a, b = 1 - x, y
    theta = sp.pi / 2 - sp.atan(r / a) - sp.atan(sp.sqrt(r**2 - b**2) / sp.sqrt(a**2 + b**2))
    f = (sp.pi / 2 - theta) ** 2 / 2
    t0 = np.zeros((2, 2, 2))
    for n_y in range(4):
        # y-derivatives first, then y = 0: far smaller expressions.
        expr = sp.diff(sp.diff(f, y, n_y).subs(y, 0), x, 3 - n_y)
        value = float(expr.subs(x, 0).evalf(20))
        idx = [0] * (3 - n_y) + [1] * n_y
        for perm in {(idx[0], idx[1], idx[2]), (idx[1], idx[2], idx[0]), (idx[2], idx[0], idx[1])}:
            t0[perm] = value
    expected = np.zeros((2, 2, 2))
    for phi in (0.0, 2 * math.pi / 3, 4 * math.pi / 3):
        # Finger i's coordinates are finger 0's rotated by -phi: x0 = Q x, Q = R(-phi).
        q = np.array([[math.cos(phi), math.sin(phi)], [-math.sin(phi), math.cos(phi)]])
        expected += np.einsum("abc,ai,bj,ck->ijk", t0, q, q, q)
    np.testing.assert_allclose(third_derivatives(crossover_grasp), expected, atol=EXACT)


def test_cubic_term_is_three_fold_symmetric(crossover_grasp: SphereGrasp) -> None:
    cubic = cubic_term(crossover_grasp)
    # D3 symmetry: no 1-fold part; the mirror y -> -y kills the sin(3 phi) part.
    scale = cubic.amplitude
    assert scale > 1.0
    assert abs(cubic.p) < 1e-12 * scale
    assert abs(cubic.q) < 1e-12 * scale
    assert abs(cubic.s) < 1e-12 * scale
    # U rises toward a finger (phi = 0) and falls toward the gap between two.
    assert cubic.c > 0.0 and cubic.phase == pytest.approx(0.0, abs=1e-12)
    # Rotating the hand's frame by 2 pi/3 leaves the term unchanged.
    phi = np.linspace(0.0, 2 * math.pi, 13)
    f = cubic.c * np.cos(3 * phi) + cubic.s * np.sin(3 * phi)
    g = cubic.c * np.cos(3 * (phi + 2 * math.pi / 3)) + cubic.s * np.sin(
        3 * (phi + 2 * math.pi / 3)
    )
    np.testing.assert_allclose(f, g, atol=1e-12)


def test_cubic_term_is_the_potential_near_the_crossover(crossover_grasp: SphereGrasp) -> None:
    # At the crossover the Hessian vanishes, so (U - U0) / rho^3 -> A cos 3(phi - phase)
    # with an O(rho) quartic remainder: halving rho halves the error.
    cubic = cubic_term(crossover_grasp)
    u0 = float(potential(crossover_grasp, np.zeros(2)))
    phi = np.linspace(0.0, 2 * math.pi, 24, endpoint=False)
    model = cubic.amplitude * np.cos(3 * (phi - cubic.phase))
    errs = []
    for rho in (4e-3, 2e-3, 1e-3):
        pts = rho * np.stack([np.cos(phi), np.sin(phi)], -1)
        ratio = (potential(crossover_grasp, pts) - u0) / rho**3
        errs.append(np.max(np.abs(ratio - model)))
    assert errs[0] < 0.05 * cubic.amplitude
    assert errs[2] < 0.6 * errs[1] < 0.36 * errs[0]
