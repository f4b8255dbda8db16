"""Nearest-neighbour classification over a grasp table, with a KD-tree (scipy).

scikit-learn's ``KNeighborsClassifier`` spends about a millisecond per single call on
input checks (measured; scipy's ``cKDTree`` answers one query in 0.02-0.12 ms);
:class:`KDTreeClassifier` keeps scikit-learn's estimator contract (checked with
``parametrize_with_checks``) but queries scipy's ``cKDTree`` directly, and offers
:meth:`KDTreeClassifier.predict_proba_fast` for trusted inputs on the hot path.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_is_fitted, validate_data

#: Batches at least this large are queried on all cores.
PARALLEL_BATCH = 512


class KDTreeClassifier(ClassifierMixin, BaseEstimator):  # type: ignore[misc]
    """k-nearest-neighbour classifier with smoothed vote probabilities.

    Parameters
    ----------
    n_neighbors : int
        Neighbours k that vote (fewer if the training set is smaller).
    prior : float
        Dirichlet smoothing of the votes: ``p_c = (votes_c + prior / K) / (k + prior)``
        for K classes, so that k unanimous neighbours give ``(k + prior/K)/(k + prior)``
        rather than a certainty the data cannot support.
    scale : bool
        Divide every feature by its training standard deviation (use when features
        have different units, e.g. encoders and an actuator coordinate).

    Attributes
    ----------
    classes_ : (K,) array
        Class labels.
    tree_ : scipy.spatial.cKDTree
        Tree over the (scaled) training features.
    labels_ : (n,) int
        Index into ``classes_`` of every training sample.
    scale_ : (d,) float
        Feature scales (ones unless ``scale``).
    """

    def __init__(self, n_neighbors: int = 10, prior: float = 1.0, scale: bool = False) -> None:
        self.n_neighbors = n_neighbors
        self.prior = prior
        self.scale = scale

    def fit(self, X: ArrayLike, y: ArrayLike) -> KDTreeClassifier:
        """Store the training set and build the tree; returns ``self``."""
        Xa: NDArray[np.float64]
        Xa, y = validate_data(self, X, y, dtype=np.float64)
        check_classification_targets(y)
        if not (isinstance(self.n_neighbors, int | np.integer) and self.n_neighbors >= 1):
            raise ValueError(f"n_neighbors={self.n_neighbors!r}: expected an integer >= 1")
        if not (np.isfinite(self.prior) and self.prior >= 0):
            raise ValueError(f"prior={self.prior!r}: expected a finite number >= 0")
        self.classes_, self.labels_ = np.unique(y, return_inverse=True)
        if self.scale:
            std = Xa.std(axis=0)
            self.scale_ = np.where(std > 0, std, 1.0)
        else:
            self.scale_ = np.ones(Xa.shape[1])
        self.tree_ = cKDTree(Xa / self.scale_)
        return self

    def _neighbors(self, Z: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
        k = min(int(self.n_neighbors), self.labels_.shape[0])
        Zs = Z / self.scale_
        if Z.shape[0] < PARALLEL_BATCH:
            dist, idx = self.tree_.query(Zs, k=k)
        else:
            # Large batches use every core (threads inside scipy), and are queried in
            # order of the first feature: consecutive queries then walk the same tree
            # nodes, which measured 20-25 % faster on 10^4 queries (bench_localize.py).
            # The answers are put back in the caller's order, so they are identical.
            order = np.argsort(Zs[:, 0], kind="stable")
            d_sorted, i_sorted = self.tree_.query(Zs[order], k=k, workers=-1)
            dist, idx = np.empty_like(d_sorted), np.empty_like(i_sorted)
            dist[order], idx[order] = d_sorted, i_sorted
        if k == 1:
            dist, idx = dist[:, None], idx[:, None]
        return dist, idx

    def predict_proba_fast(self, X: NDArray[np.float64]) -> NDArray[np.float64]:
        """:meth:`predict_proba` without input validation: X must be (n, d) float64."""
        _, idx = self._neighbors(X)
        return self.proba_from_neighbors(idx)

    def proba_from_neighbors(self, idx: NDArray[np.intp]) -> NDArray[np.float64]:
        """Smoothed vote shares (n, K) of the training neighbours ``idx`` (n, k)."""
        n_classes = self.classes_.shape[0]
        n = idx.shape[0]
        # bincount over (row, class) pairs: one pass, no Python loop, no np.add.at.
        flat = (np.arange(n)[:, None] * n_classes + self.labels_[idx]).ravel()
        votes = np.bincount(flat, minlength=n * n_classes).reshape(n, n_classes).astype(float)
        prior = float(self.prior)
        return np.asarray((votes + prior / n_classes) / (idx.shape[1] + prior))

    def predict_proba(self, X: ArrayLike) -> NDArray[np.float64]:
        """Class probabilities, (n, K), columns in the order of ``classes_``."""
        check_is_fitted(self)
        Z = validate_data(self, X, dtype=np.float64, reset=False)
        return self.predict_proba_fast(Z)

    def predict(self, X: ArrayLike) -> NDArray[Any]:
        """Most probable class of every row."""
        proba = self.predict_proba(X)
        return np.asarray(self.classes_[np.argmax(proba, axis=1)])

    def kneighbors(
        self, X: ArrayLike, n_neighbors: int | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
        """Distances (in scaled features) and training indices of the nearest neighbours."""
        check_is_fitted(self)
        Z = validate_data(self, X, dtype=np.float64, reset=False)
        k = min(int(n_neighbors or self.n_neighbors), self.labels_.shape[0])
        dist, idx = self.tree_.query(Z / self.scale_, k=k)
        if k == 1:
            dist, idx = dist[:, None], idx[:, None]
        return dist, idx
