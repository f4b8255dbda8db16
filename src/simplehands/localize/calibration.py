"""Calibrated confidence: the probability that a prediction is right.

Vote fractions of nearest neighbours are not probabilities of being right. The raw
confidence (the top class's smoothed vote share) is mapped through an isotonic
(monotone) regression fitted on *out-of-fold* predictions — each training sample
predicted by a model that never saw it — so the map learns how often predictions of a
given raw confidence were right. The fitted map is two arrays, saved without pickle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray


@dataclass(frozen=True, slots=True)
class ConfidenceMap:
    """A monotone map from raw confidence to the probability of being right.

    Attributes
    ----------
    x : (m,) float
        Raw-confidence knots, increasing.
    y : (m,) float
        Calibrated probability at each knot, non-decreasing in [0, 1].
    """

    x: NDArray[np.float64]
    y: NDArray[np.float64]

    @classmethod
    def fit(cls, raw: ArrayLike, correct: ArrayLike) -> ConfidenceMap:
        """Fit by isotonic regression of ``correct`` (0/1) on ``raw``."""
        from sklearn.isotonic import IsotonicRegression

        r = np.asarray(raw, dtype=np.float64)
        c = np.asarray(correct, dtype=np.float64)
        if r.size == 0:
            return cls(np.array([0.0, 1.0]), np.array([0.0, 1.0]))
        iso = IsotonicRegression(y_min=0.0, y_max=1.0, out_of_bounds="clip").fit(r, c)
        return cls(np.asarray(iso.X_thresholds_, float), np.asarray(iso.y_thresholds_, float))

    def __call__(self, raw: ArrayLike) -> NDArray[np.float64]:
        """Calibrated probabilities of ``raw`` (piecewise linear between knots)."""
        return np.asarray(np.interp(np.asarray(raw, dtype=np.float64), self.x, self.y))


def reliability_curve(
    confidence: ArrayLike, correct: ArrayLike, n_bins: int = 10
) -> dict[str, list[float]]:
    """Mean confidence against observed accuracy in equal-width bins.

    Returns
    -------
    dict
        ``bin_confidence``, ``bin_accuracy``, ``bin_count`` (bins with samples only) and
        ``ece``, the expected calibration error (count-weighted mean gap).
    """
    p = np.asarray(confidence, dtype=np.float64)
    c = np.asarray(correct, dtype=np.float64)
    bins = np.clip((p * n_bins).astype(int), 0, n_bins - 1)
    conf, acc, count = [], [], []
    ece = 0.0
    for b in range(n_bins):
        sel = bins == b
        if not np.any(sel):
            continue
        conf.append(float(p[sel].mean()))
        acc.append(float(c[sel].mean()))
        count.append(float(sel.sum()))
        ece += sel.sum() * abs(conf[-1] - acc[-1])
    return {
        "bin_confidence": conf,
        "bin_accuracy": acc,
        "bin_count": count,
        "ece": [ece / max(p.size, 1)],
    }
