"""Four-spring hand (Fig. 8): enumeration against a bounded least-squares solver,
exact derivatives, symmetry, and the stabilized medium sphere."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import lsq_linear

from simplehands.errors import ParameterError
from simplehands.stability import FingerLayout
from simplehands.stability.four_spring import (
    FourSpringHand,
    center_stability,
    equilibrium,
    finger_bounds,
    potential,
    potential_derivatives,
    solve_bounds,
    subset_masks,
)
from simplehands.stability.sphere import SphereGrasp, center_eigenvalues, crossover_ratio

#: The brief's agreement with a general solver: energies to 1e-9, angles to 1e-6.
ENERGY_TOL = 1e-9
ANGLE_TOL = 1e-6
#: Central differences, step 1e-6 on O(1) curvatures: error ~1e-10 on gradients,
#: ~1e-8 on Hessians taken as differences of exact gradients.
FD_STEP = 1e-6
FD_GRAD_TOL = 1e-7
FD_HESS_TOL = 1e-5
ROUNDOFF = 1e-12


def reference_solve(b: np.ndarray, kf: float, km: float, phi0: float) -> tuple[float, np.ndarray]:
    """min E s.t. theta <= b as a bounded least-squares problem, by scipy's BVLS.

    E = 1/2 ||A z - d||^2 with z = (theta, phi): rows sqrt(kf) (theta_i - phi) and
    sqrt(km) (phi - phi0). A different algorithm from the subset enumeration.
    """
    n = b.size
    a = np.zeros((n + 1, n + 1))
    a[:n, :n] = math.sqrt(kf) * np.eye(n)
    a[:n, n] = -math.sqrt(kf)
    a[n, n] = math.sqrt(km)
    d = np.zeros(n + 1)
    d[n] = math.sqrt(km) * phi0
    lower = np.full(n + 1, -np.inf)
    upper = np.append(b, np.inf)
    res = lsq_linear(a, d, bounds=(lower, upper), method="bvls", tol=1e-14)
    z = res.x
    energy = 0.5 * float(np.sum((a @ z - d) ** 2))
    return energy, z


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5])
def test_enumeration_equals_bounded_least_squares(n: int) -> None:
    rng = np.random.default_rng(10 + n)
    for _ in range(40):
        kf, km = rng.uniform(0.5, 20.0), rng.uniform(0.1, 5.0)
        phi0 = rng.uniform(0.0, 2.0)
        b = rng.uniform(0.0, 1.6, size=n)
        eq = solve_bounds(b, kf, km, phi0)
        e_ref, z = reference_solve(b, kf, km, phi0)
        assert float(eq.energy) == pytest.approx(e_ref, abs=ENERGY_TOL)
        np.testing.assert_allclose(eq.theta, z[:n], atol=ANGLE_TOL)
        assert float(eq.phi) == pytest.approx(z[n], abs=ANGLE_TOL)


def test_hand_equilibrium_equals_bounded_least_squares_at_sphere_positions() -> None:
    rng = np.random.default_rng(20)
    for _ in range(30):
        n = int(rng.integers(2, 6))
        r = rng.uniform(0.2, 1.0)
        hand = FourSpringHand.equally_spaced(
            r,
            1.0,
            n,
            finger_stiffness=rng.uniform(1.0, 20.0),
            motor_stiffness=rng.uniform(0.2, 2.0),
            motor_offset=rng.uniform(0.3, 0.5 * math.pi),
        )
        xy = rng.uniform(-0.5, 0.5, size=2) * (1.0 - r)
        eq = equilibrium(hand, xy)
        e_ref, z = reference_solve(
            finger_bounds(hand, xy),
            hand.finger_stiffness,
            hand.motor_stiffness,
            hand.motor_offset,
        )
        assert float(eq.energy) == pytest.approx(e_ref, abs=ENERGY_TOL)
        np.testing.assert_allclose(eq.theta, z[:n], atol=ANGLE_TOL)


def test_exactly_one_subset_is_strictly_kkt() -> None:
    # Recount here, independently of the solver's bookkeeping, with generic bounds.
    rng = np.random.default_rng(30)
    masks = subset_masks(4)
    for _ in range(200):
        b = rng.uniform(0.0, 1.6, size=4)
        kf, km, phi0 = rng.uniform(1, 10), rng.uniform(0.1, 2), rng.uniform(0.0, 2.0)
        n_ok = 0
        for m in masks:
            phi = (kf * b[m].sum() + km * phi0) / (kf * m.sum() + km)
            if np.all(phi > b[m]) and np.all(phi <= b[~m]):
                n_ok += 1
        assert n_ok == 1


def test_vectorized_equals_loop() -> None:
    hand = FourSpringHand.equally_spaced(0.6, 1.0)
    xy = np.random.default_rng(40).uniform(-0.3, 0.3, size=(3, 4, 2))
    v, g, h = potential_derivatives(hand, xy)
    for idx in np.ndindex(3, 4):
        vi, gi, hi = potential_derivatives(hand, xy[idx])
        assert v[idx] == pytest.approx(float(vi), rel=ROUNDOFF)
        np.testing.assert_allclose(g[idx], gi, rtol=ROUNDOFF, atol=ROUNDOFF)
        np.testing.assert_allclose(h[idx], hi, rtol=ROUNDOFF, atol=ROUNDOFF)


def test_derivatives_match_finite_differences() -> None:
    rng = np.random.default_rng(50)
    checked = 0
    for _ in range(40):
        n = int(rng.integers(2, 6))
        r = rng.uniform(0.3, 1.0)
        hand = FourSpringHand.equally_spaced(
            r,
            1.0,
            n,
            finger_stiffness=rng.uniform(1.0, 20.0),
            motor_stiffness=rng.uniform(0.2, 2.0),
            motor_offset=rng.uniform(0.5, 0.5 * math.pi),
        )
        xy = rng.uniform(-0.4, 0.4, size=2) * (1.0 - r)
        steps = xy + FD_STEP * np.array([[0, 0], [1, 0], [-1, 0], [0, 1], [0, -1]])
        contacts = equilibrium(hand, steps).contact
        if not np.all(contacts == contacts[0]):
            continue  # a finger switching between free and touching: V is only C^1
        checked += 1
        _, grad, hess = potential_derivatives(hand, xy)
        for j in range(2):
            e = np.zeros(2)
            e[j] = FD_STEP
            fd = (potential(hand, xy + e) - potential(hand, xy - e)) / (2 * FD_STEP)
            assert grad[j] == pytest.approx(float(fd), abs=FD_GRAD_TOL)
            gp = potential_derivatives(hand, xy + e)[1]
            gm = potential_derivatives(hand, xy - e)[1]
            np.testing.assert_allclose(hess[:, j], (gp - gm) / (2 * FD_STEP), atol=FD_HESS_TOL)
    assert checked >= 30


@pytest.mark.parametrize("n", [3, 4, 5])
def test_centre_is_equilibrium_with_equal_eigenvalues(n: int) -> None:
    hand = FourSpringHand.equally_spaced(0.5, 1.0, n)
    _, grad, _ = potential_derivatives(hand, np.zeros(2))
    np.testing.assert_allclose(grad, 0.0, atol=ROUNDOFF)
    c = center_stability(hand)
    assert c.eigenvalues[1] - c.eigenvalues[0] == pytest.approx(0.0, abs=1e-10)
    assert c.contact_subset == tuple(range(n))


def test_medium_sphere_is_stabilized_by_the_fourth_spring() -> None:
    # At the crossover r/R of Fig. 5 the three-spring large-offset grasp has zero
    # stiffness: k sum grad c grad c^T = k (pi/2 - c) sum Hess c. With four springs
    # the finger deflection is only phi - c = k_m (phi_0 - c) / (N k_f + k_m), so
    # Hess V = k_f [G - (phi - c) Hc] = k_f G (1 - k_m / (N k_f + k_m)), where
    # G = (N/2) (d c / d inward)^2 I and d c / d inward = 2 r / (R^2 + r^2) at the centre.
    ratio = crossover_ratio()
    assert ratio is not None
    palm = 1.0 / ratio
    kf, km, n = 10.0, 1.0, 3
    hand = FourSpringHand.equally_spaced(1.0, palm, n, finger_stiffness=kf, motor_stiffness=km)
    c = center_stability(hand)
    slope = 2.0 / (palm**2 + 1.0)
    expected = kf * (n / 2) * slope**2 * (1.0 - km / (n * kf + km))
    np.testing.assert_allclose(c.eigenvalues, expected, rtol=1e-9)
    assert c.stable
    lam3 = center_eigenvalues(SphereGrasp.large_offsets(1.0, hand.layout, stiffness=kf))
    np.testing.assert_allclose(lam3, 0.0, atol=1e-9)


def test_motor_offset_short_of_the_sphere_leaves_it_free() -> None:
    hand = FourSpringHand.equally_spaced(0.5, 1.0, motor_offset=0.1)
    c = center_stability(hand)
    assert c.contact_subset == ()
    assert c.potential_center == 0.0
    assert not c.stable
    np.testing.assert_allclose(c.theta, 0.1)


def test_free_finger_follows_the_actuator() -> None:
    hand = FourSpringHand.equally_spaced(0.5, 1.0)
    eq = equilibrium(hand, np.array([0.3, 0.0]))  # toward finger 0: the others lose contact
    assert eq.contact.tolist() == [True, False, False]
    np.testing.assert_allclose(eq.theta[1:], eq.phi)
    assert np.all(eq.theta <= eq.bound + ROUNDOFF)
    assert np.all(eq.force >= 0.0)


def test_validation() -> None:
    with pytest.raises(ParameterError, match="radius"):
        FourSpringHand.equally_spaced(1.5, 1.0)
    with pytest.raises(ParameterError, match="radius"):
        FourSpringHand.equally_spaced(float("nan"), 1.0)
    with pytest.raises(ParameterError, match="finger_stiffness"):
        FourSpringHand.equally_spaced(0.5, finger_stiffness=0.0)
    with pytest.raises(ParameterError, match="motor_stiffness"):
        FourSpringHand.equally_spaced(0.5, motor_stiffness=-1.0)
    with pytest.raises(ParameterError, match="motor_offset"):
        FourSpringHand.equally_spaced(0.5, motor_offset=math.inf)
    with pytest.raises(ParameterError, match="fingers"):
        FourSpringHand(0.5, FingerLayout.equally_spaced(17))


@pytest.mark.parametrize("phi0", [2.7, 0.5, 0.7])
def test_degenerate_ties_are_resolved(phi0: float) -> None:
    # phi0 = 2.7 puts phi_{finger 0} = (10 * 0.5 + 2.7) / 11 = 0.7 exactly on the other
    # fingers' bounds; phi0 = 0.5 or 0.7 puts a free actuator on a bound. Round-off
    # may then make zero or two subsets strictly KKT; the result must still be the
    # minimum.
    b = np.array([0.5, 0.7, 0.7])
    eq = solve_bounds(b, 10.0, 1.0, phi0)
    e_ref, z = reference_solve(b, 10.0, 1.0, phi0)
    assert float(eq.energy) == pytest.approx(e_ref, abs=ENERGY_TOL)
    np.testing.assert_allclose(eq.theta, z[:3], atol=ANGLE_TOL)
    assert np.all(eq.force >= 0.0)
