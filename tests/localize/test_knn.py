"""The KD-tree classifier: scikit-learn's contract, and agreement with brute force."""

from __future__ import annotations

import numpy as np
import pytest
from sklearn.utils.estimator_checks import parametrize_with_checks

from simplehands.localize.calibration import ConfidenceMap, reliability_curve
from simplehands.localize.knn import KDTreeClassifier


@parametrize_with_checks([KDTreeClassifier(), KDTreeClassifier(n_neighbors=3, scale=True)])
def test_sklearn_contract(estimator: KDTreeClassifier, check) -> None:  # type: ignore[no-untyped-def]
    check(estimator)


def test_matches_brute_force_votes() -> None:
    rng = np.random.default_rng(0)
    X = rng.normal(size=(300, 3))
    y = (X[:, 0] + 0.3 * rng.normal(size=300) > 0).astype(int) + (X[:, 1] > 1)
    clf = KDTreeClassifier(n_neighbors=7, prior=0.0).fit(X, y)
    Q = rng.normal(size=(50, 3))
    d = np.linalg.norm(Q[:, None, :] - X[None, :, :], axis=2)
    nearest = np.argsort(d, axis=1)[:, :7]
    expected = np.stack([(y[nearest] == c).mean(axis=1) for c in clf.classes_], axis=1)
    np.testing.assert_allclose(clf.predict_proba(Q), expected)


def test_prior_keeps_probabilities_off_certainty() -> None:
    X = np.array([[0.0], [0.1], [0.2], [5.0], [5.1], [5.2]])
    y = np.array([0, 0, 0, 1, 1, 1])
    p = KDTreeClassifier(n_neighbors=3, prior=1.0).fit(X, y).predict_proba([[0.05]])
    assert p[0, 0] == pytest.approx((3 + 0.5) / 4)


def test_isotonic_map_is_calibrated_out_of_sample() -> None:
    # Raw scores whose true probability of being right is raw**2: the map must learn it.
    rng = np.random.default_rng(1)
    raw = rng.uniform(size=20000)
    correct = rng.uniform(size=raw.size) < raw**2
    cmap = ConfidenceMap.fit(raw[:10000], correct[:10000])
    p = cmap(raw[10000:])
    curve = reliability_curve(p, correct[10000:])
    assert curve["ece"][0] < 0.02
    assert np.all(np.diff(cmap.y) >= 0)


def test_large_batches_are_answered_in_the_callers_order() -> None:
    # Batches from PARALLEL_BATCH rows on are queried sorted (and threaded); the
    # neighbours must come back row for row as a full scan finds them.
    from simplehands.localize.knn import PARALLEL_BATCH

    rng = np.random.default_rng(3)
    X = rng.normal(size=(400, 3))
    y = (X[:, 0] > 0).astype(int)
    clf = KDTreeClassifier(n_neighbors=5, scale=True).fit(X, y)
    Q = rng.normal(size=(PARALLEL_BATCH + 100, 3))
    dist, idx = clf._neighbors(Q)
    Zx, Zq = X / clf.scale_, Q / clf.scale_
    d = np.linalg.norm(Zq[:, None, :] - Zx[None, :, :], axis=2)
    np.testing.assert_array_equal(idx, np.argsort(d, axis=1)[:, :5])
    # Same distances to rounding (the tree and the scan sum squares differently).
    np.testing.assert_allclose(dist, np.sort(d, axis=1)[:, :5], rtol=1e-12)
