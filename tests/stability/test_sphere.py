"""Sphere potential: exact derivatives, symmetry, and the crossover of Fig. 5."""

from __future__ import annotations

import math

import numpy as np
import pytest

from simplehands.errors import ParameterError
from simplehands.stability import FingerLayout
from simplehands.stability.sphere import (
    SphereGrasp,
    center_eigenvalues,
    crossover_ratio,
    potential,
    potential_derivatives,
)

#: Central-difference step and the bounds its truncation/round-off errors stay under.
FD_STEP = 1e-5
FD_TOL = 1e-7
#: Equal eigenvalues by N-fold symmetry hold to round-off.
SYMMETRY_TOL = 1e-10


@pytest.mark.parametrize("offset", ["large", "small"])
def test_gradient_and_hessian_match_finite_differences(offset: str) -> None:
    rng = np.random.default_rng(5)
    for _ in range(10):
        r = rng.uniform(0.15, 1.0)
        grasp = (
            SphereGrasp.large_offsets(r)
            if offset == "large"
            else SphereGrasp.small_offsets(r, rng.uniform(0.05, 0.5))
        )
        xy = rng.uniform(-0.03, 0.03, size=2)
        _, grad, hess = potential_derivatives(grasp, xy)
        for k in range(2):
            e = np.zeros(2)
            e[k] = FD_STEP
            fd = (potential(grasp, xy + e) - potential(grasp, xy - e)) / (2 * FD_STEP)
            assert grad[k] == pytest.approx(float(fd), abs=FD_TOL)
            gp = potential_derivatives(grasp, xy + e)[1]
            gm = potential_derivatives(grasp, xy - e)[1]
            np.testing.assert_allclose(hess[:, k], (gp - gm) / (2 * FD_STEP), atol=1e-6)


@pytest.mark.parametrize("n", [3, 4, 5, 6])
def test_center_is_equilibrium_with_equal_eigenvalues(n: int) -> None:
    grasp = SphereGrasp.large_offsets(0.4, FingerLayout.equally_spaced(n))
    _, grad, _ = potential_derivatives(grasp, np.zeros(2))
    np.testing.assert_allclose(grad, 0.0, atol=SYMMETRY_TOL)
    lam = center_eigenvalues(grasp)
    assert lam[1] - lam[0] == pytest.approx(0.0, abs=SYMMETRY_TOL)


def test_crossover_small_unstable_large_stable() -> None:
    rc = crossover_ratio()
    assert rc is not None and 0.0 < rc < 1.0
    assert center_eigenvalues(SphereGrasp.large_offsets(rc))[0] == pytest.approx(0.0, abs=1e-9)
    assert center_eigenvalues(SphereGrasp.large_offsets(0.5 * rc))[1] < 0.0
    assert center_eigenvalues(SphereGrasp.large_offsets(min(1.0, 1.5 * rc)))[0] > 0.0


def test_tiny_offsets_stabilize_small_spheres() -> None:
    # Fig. 7: deflection pi/10000 for the small sphere; the stiffness then is
    # k sum grad theta grad theta^T, positive definite.
    grasp = SphereGrasp.small_offsets(0.2, math.pi / 10000)
    assert center_eigenvalues(grasp)[0] > 0.0


def test_rejects_sphere_larger_than_palm() -> None:
    with pytest.raises(ParameterError, match="radius"):
        SphereGrasp.large_offsets(1.2)
