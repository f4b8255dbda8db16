"""The certified power iteration that averages quaternions, against numpy's eigh."""

from __future__ import annotations

import numpy as np

from simplehands.localize.poses import EIGEN_TOL, EIGH_BELOW, principal_eigenvectors

#: The certificate bounds sin(angle) to the principal eigenvector by EIGEN_TOL; eigh is
#: itself accurate to ~1e-15 for these well-separated eigenvalues. The distance of two
#: unit vectors is 2 sin(angle / 2) <= sin(angle) * (1 + tiny), so 2 EIGEN_TOL covers both.
VECTOR_TOL = 2 * EIGEN_TOL
#: A principal eigenvector is only defined (for comparison) with a clear top gap.
MIN_RELATIVE_GAP = 1e-3


def _scatter(q: np.ndarray) -> np.ndarray:
    return np.einsum("nki,nkj->nij", q, q)


def _distance_up_to_sign(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.minimum(np.linalg.norm(a - b, axis=1), np.linalg.norm(a + b, axis=1))


def _clusters(rng: np.random.Generator, n: int, k: int, spread: float) -> np.ndarray:
    """n sets of k unit quaternions around random centres, each with a random sign."""
    q = rng.normal(size=(n, 1, 4)) + spread * rng.normal(size=(n, k, 4))
    q /= np.linalg.norm(q, axis=2, keepdims=True)
    return q * np.where(rng.uniform(size=(n, k, 1)) < 0.5, -1.0, 1.0)


def test_tight_classes_match_eigh() -> None:
    rng = np.random.default_rng(0)
    q = _clusters(rng, 2000, 15, 0.03)
    S = _scatter(q)
    # Start from the members sign-aligned to the first one, as mean_class_poses does.
    sign = np.where(np.einsum("nki,ni->nk", q, q[:, 0]) < 0, -1.0, 1.0)
    got = principal_eigenvectors(S, np.einsum("nk,nki->ni", sign, q))
    expected = np.linalg.eigh(S)[1][:, :, -1]
    np.testing.assert_allclose(np.linalg.norm(got, axis=1), 1.0, atol=1e-15 * 10)
    assert np.max(_distance_up_to_sign(got, expected)) < VECTOR_TOL


def test_spread_sets_and_bad_starts_fall_back_to_eigh() -> None:
    # Uniformly random orientations: no dominant eigenvalue, the certificate mostly
    # fails, and the rows that fail must still come out as eigh's answer. A zero start
    # and a start orthogonal to the answer must not leak NaN or a wrong vector.
    rng = np.random.default_rng(1)
    q = _clusters(rng, 500, 6, 10.0)
    S = _scatter(q)
    start = rng.normal(size=(500, 4))
    start[:10] = 0.0
    got = principal_eigenvectors(S, start)
    vals, vecs = np.linalg.eigh(S)
    defined = (vals[:, -1] - vals[:, -2]) > MIN_RELATIVE_GAP * vals[:, -1]
    assert np.all(np.isfinite(got))
    assert np.max(_distance_up_to_sign(got[defined], vecs[defined, :, -1])) < VECTOR_TOL
    # Exactly rank-one scatters started orthogonally: S v = 0, so NaN, so eigh.
    n = 2 * EIGH_BELOW  # a batch large enough to take the power-iteration path
    e = np.tile([1.0, 0.0, 0.0, 0.0], (n, 1))
    got1 = principal_eigenvectors(_scatter(e[:, None, :]), np.tile([0.0, 1.0, 0.0, 0.0], (n, 1)))
    assert np.max(_distance_up_to_sign(got1, e)) < VECTOR_TOL


def test_small_batches_are_eigh_exactly() -> None:
    rng = np.random.default_rng(2)
    S = _scatter(_clusters(rng, EIGH_BELOW - 1, 15, 0.03))
    got = principal_eigenvectors(S, np.ones((S.shape[0], 4)))
    np.testing.assert_array_equal(got, np.linalg.eigh(S)[1][:, :, -1])


def test_within_tolerance_is_a_box_modulo_symmetry_and_nan_is_never_within() -> None:
    from simplehands.geometry.catalog import make_object
    from simplehands.geometry.rotations import quat_from_axis_angle
    from simplehands.localize.poses import within_tolerance

    sym = make_object("box").symmetry  # D2: half turns about the box axes
    z = np.array([0.0, 0.0, 1.0])
    true = np.array([[0.0, 0.0, 0.05, 1.0, 0.0, 0.0, 0.0]] * 5)
    est = true.copy()
    est[0, :3] += (0.009, 0.0, 0.0)  # 9 mm: inside 10 mm
    est[1, :3] += (0.011, 0.0, 0.0)  # 11 mm: outside
    est[2, 3:] = quat_from_axis_angle(z, np.pi + 0.1)  # a half turn (a symmetry) + 0.1 rad
    est[3, 3:] = quat_from_axis_angle(z, 0.3)  # 0.3 rad: outside 0.2
    est[4, 0] = np.nan
    got = within_tolerance(est, true, sym, 0.01, 0.2)
    assert got.tolist() == [True, False, True, False, False]
