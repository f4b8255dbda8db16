"""Input checks of a localizer: features, held counts, and the wrist-load unit.

These are the project's checks (one-line :class:`~simplehands.errors.ParameterError`
naming ``encoders`` or ``n_held``), cheap enough for the one-grasp hot path where
scikit-learn's ``validate_data`` would cost more than the query.
"""

from __future__ import annotations

import warnings

import numpy as np
from numpy.typing import ArrayLike, NDArray

from simplehands.errors import ParameterError, SimpleHandsWarning


def scale_load(
    X: NDArray[np.float64], counts: NDArray[np.int64]
) -> tuple[NDArray[np.float64], float]:
    """Divide the last (load, N) column by the median load of the single-object rows.

    A table with no single-object grasp, or whose single-object grasps weigh nothing,
    has no unit: the column is left as it is (unit 1 N).
    """
    loads = X[counts == 1, -1]
    if loads.size == 0:
        return X, 1.0  # ``fit`` warns: no single-object grasp, nothing to accept
    unit = float(np.median(loads))
    if not unit > 0.0:
        warnings.warn(
            f"use_load: the median wrist load of the table's single-object grasps is "
            f"{unit!r} N, not positive; the load is left in N",
            SimpleHandsWarning,
            stacklevel=3,
        )
        return X, 1.0
    X = X.copy()
    X[:, -1] /= unit
    return X, unit


def check_features(features: ArrayLike, n_features: int | None = None) -> NDArray[np.float64]:
    """Features as a finite (n, d) float array (a (d,) row is one grasp)."""
    X = np.asarray(features, dtype=np.float64)
    if X.ndim == 1:
        X = X[None, :]
    if X.ndim != 2 or X.shape[0] == 0:
        raise ParameterError("encoders", f"shape {X.shape}", "an (n, d) array with n >= 1")
    if n_features is not None and X.shape[1] != n_features:
        raise ParameterError(
            "encoders",
            f"{X.shape[1]} values",
            f"{n_features} values (what the model was fitted on)",
        )
    if not np.all(np.isfinite(X)):
        raise ParameterError("encoders", "NaN or inf", "finite angles in rad")
    return X


def check_counts(y: ArrayLike) -> NDArray[np.int64]:
    """Held counts as int64, 2 standing for two or more."""
    v = np.asarray(y)
    if v.dtype.kind not in "iuf":
        # sklearn's estimator checks expect "Unknown label type" for such a target.
        raise ParameterError("n_held", f"Unknown label type {v.dtype}", "integer counts >= 0")
    bad = (v < 0) | (v != np.round(v))
    if np.any(bad):
        raise ParameterError("n_held", v[bad][0].item(), "integer counts >= 0")
    return np.minimum(v.astype(np.int64), 2)
