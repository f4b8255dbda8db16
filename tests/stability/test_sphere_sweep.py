"""Fig. 5: the centred stiffness against r/R, the crossover root, and its accuracy."""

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
    hessian,
    potential,
)
from simplehands.stability.sphere_sweep import (
    center_hessians,
    crossover_by_bisection,
    sphere_sweep,
)

#: Closed form vs the per-grasp Hessian: the same algebra, so round-off only.
ROUNDOFF = 1e-12
#: Second differences of U with step 1e-4: truncation ~h^2 |U''''|, round-off
#: ~eps |U| / h^2 ~ 1e-8; both well below this.
FD2_STEP = 1e-4
FD2_TOL = 1e-6
#: The crossover must be accurate to 1e-10 relative (the brief); Brent and bisection
#: to 1e-14 must agree that well.
ROOT_RTOL = 1e-10


def fd_hessian(grasp: SphereGrasp, h: float = FD2_STEP) -> np.ndarray:
    """Central second differences of the potential alone (no derivative formulas)."""
    u = lambda x, y: float(potential(grasp, np.array([x, y])))  # noqa: E731
    hxx = (u(h, 0) - 2 * u(0, 0) + u(-h, 0)) / h**2
    hyy = (u(0, h) - 2 * u(0, 0) + u(0, -h)) / h**2
    hxy = (u(h, h) - u(h, -h) - u(-h, h) + u(-h, -h)) / (4 * h**2)
    return np.array([[hxx, hxy], [hxy, hyy]])


@pytest.mark.parametrize("delta", [None, 0.3, math.pi / 10000])
def test_vectorized_equals_scalar_loop(delta: float | None) -> None:
    ratios = np.linspace(0.05, 1.0, 17)
    batch = center_hessians(ratios, offset_delta=delta)
    for r, h in zip(ratios, batch, strict=True):
        grasp = (
            SphereGrasp.large_offsets(float(r))
            if delta is None
            else SphereGrasp.small_offsets(float(r), delta)
        )
        np.testing.assert_allclose(h, hessian(grasp, np.zeros(2)), atol=ROUNDOFF)


@pytest.mark.parametrize("ratio", [0.15, 0.5, 0.9])
def test_matches_second_differences_of_the_potential(ratio: float) -> None:
    grasp = SphereGrasp.large_offsets(ratio)
    np.testing.assert_allclose(center_hessians([ratio])[0], fd_hessian(grasp), atol=FD2_TOL)


@pytest.mark.parametrize("n", [3, 4, 5, 7])
def test_n_fold_symmetry_gives_equal_eigenvalues(n: int) -> None:
    sweep = sphere_sweep(n_fingers=n)
    lam = sweep.eigenvalues
    np.testing.assert_allclose(lam[:, 0], lam[:, 1], atol=ROUNDOFF * np.abs(lam).max())
    # The Hessian is a multiple of the identity: no off-diagonal stiffness.
    h = center_hessians(sweep.ratios, layout=FingerLayout.equally_spaced(n))
    np.testing.assert_allclose(h[:, 0, 1], 0.0, atol=ROUNDOFF)


def test_sphere_as_large_as_the_palm_has_the_planar_free_stiffness() -> None:
    # At r = R: C = T = R^2, q = 1, so theta_a = 1/R, theta_aa = -1/R^2 and
    # theta_bb = 1/R^2. The curvature terms cancel and lambda = N k / (2 R^2)
    # whatever the offsets (derivation in docs/derivations/sphere.md).
    for n in (3, 4, 6):
        for delta in (None, 0.1, 1.0):
            lam = center_hessians([1.0], layout=FingerLayout.equally_spaced(n), offset_delta=delta)
            np.testing.assert_allclose(np.linalg.eigvalsh(lam[0]), n / 2, rtol=1e-12)


def test_point_sphere_limit() -> None:
    # r -> 0 with large offsets (R = 1): theta_a = (r + q)/S with q = r, so
    # theta_a ~ 2r -> 0 and theta_aa ~ -4r -> 0, while d = 2 atan r ~ 2r and
    # theta_bb = 1/(r R). Hence lambda -> N/2 (0 - 2r / r) = -N: the curvature of a
    # tiny sphere across each finger's plane dominates.
    lam = center_hessians([1e-7])[0]
    np.testing.assert_allclose(np.linalg.eigvalsh(lam), -3.0, rtol=1e-6)


@pytest.mark.parametrize("delta", [None, math.pi / 10, math.pi / 10000])
def test_crossover_root_is_accurate(delta: float | None) -> None:
    rc = crossover_ratio(offset_delta=delta)
    rb = crossover_by_bisection(offset_delta=delta, xtol=1e-14)
    assert rc is not None and rb is not None
    assert rc == pytest.approx(rb, rel=ROOT_RTOL)
    lam = np.linalg.eigvalsh(center_hessians([rc], offset_delta=delta)[0])
    # Eigenvalue slope is O(1-10) per unit ratio, so a root accurate to 1e-10
    # relative leaves |lambda| <~ 1e-9.
    assert np.max(np.abs(lam)) < 1e-9
    # Unstable below, stable above.
    below = np.linalg.eigvalsh(center_hessians([rc * (1 - 1e-6)], offset_delta=delta)[0])
    above = np.linalg.eigvalsh(center_hessians([rc * (1 + 1e-6)], offset_delta=delta)[0])
    assert below.max() < 0.0 < above.min()


def test_small_offsets_move_the_crossover_down() -> None:
    # Sec. 2.2: small offsets stabilize the medium sphere (the large-offset crossover)
    # and, with deflection pi/10000, even a small one.
    large = crossover_ratio()
    small_10 = crossover_ratio(offset_delta=math.pi / 10)
    small_10000 = crossover_ratio(offset_delta=math.pi / 10000)
    assert large is not None and small_10 is not None and small_10000 is not None
    assert small_10000 < 0.2 < small_10 < large
    assert center_eigenvalues(SphereGrasp.small_offsets(large, math.pi / 10))[0] > 0.0


@pytest.mark.parametrize("delta", [1e-6, math.pi / 10000])
def test_tiny_deflection_crossover_asymptote(delta: float) -> None:
    # For small r (R = 1): theta_a ~ 2r, theta_bb ~ 1/r and theta_aa ~ -4r, so
    # lambda ~ N/2 (4 r^2 - delta / r) vanishes at r = (delta / 4)^(1/3); the
    # neglected terms are O(r^2) relative.
    rc = crossover_ratio(offset_delta=delta)
    assert rc is not None
    predicted = (delta / 4) ** (1 / 3)
    assert rc == pytest.approx(predicted, rel=3 * predicted**2)


def test_sweep_matches_center_eigenvalues_and_sign_change() -> None:
    sweep = sphere_sweep()
    assert sweep.crossover_ratio is not None
    for i in (0, 57, 199):
        r = float(sweep.ratios[i])
        np.testing.assert_allclose(
            sweep.eigenvalues[i], center_eigenvalues(SphereGrasp.large_offsets(r)), atol=1e-12
        )
    below = sweep.ratios < sweep.crossover_ratio
    assert np.all(sweep.eigenvalues[below] < 0.0)
    assert np.all(sweep.eigenvalues[~below] > 0.0)
    d = sweep.to_dict()
    assert set(d) >= {"ratios", "eigenvalues", "crossover_ratio"}


@pytest.mark.parametrize("bad", [0.0, -0.1, 1.01, math.nan, math.inf])
def test_rejects_bad_ratios(bad: float) -> None:
    with pytest.raises(ParameterError, match="ratio"):
        center_hessians([0.5, bad])


def test_rejects_too_few_fingers() -> None:
    with pytest.raises(ParameterError, match="fingers"):
        sphere_sweep(n_fingers=2)
