"""Pose classes that overlap in encoder space (the paper's Fig. 12, right).

Two stable poses are ambiguous when grasps in one have encoder readings among those
of the other: the hand cannot tell them apart. For each ordered pair of classes
(a, b), the overlap is the fraction of a's training grasps whose nearest neighbours
in encoder space give b at least ``ambiguity_share`` of their votes; a pair is flagged
when either direction exceeds ``min_overlap``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from simplehands.localize.localizer import Localizer

#: Pairs whose overlap exceeds this fraction are flagged.
MIN_OVERLAP = 0.05


def class_overlaps(model: Localizer, *, min_overlap: float = MIN_OVERLAP) -> list[dict[str, Any]]:
    """Every pair of pose classes whose encoder regions overlap.

    Returns
    -------
    list of dict
        ``classes`` [a, b], ``overlap`` (max of both directions), ``overlap_ab``,
        ``overlap_ba``, ``flagged``, ``example`` (a training index of class a whose
        neighbourhood holds b), and the ``representatives`` of a and b; sorted by overlap,
        largest first. Pairs with no overlap at all are left out.
    """
    fit = model._fitted
    single = fit.single
    labels = fit.classes[single]
    k_classes = model.n_classes
    if single.size == 0 or k_classes < 2:
        return []
    k = min(model.settings.n_neighbors, single.size)
    _, idx = fit.trees.class_clf.tree_.query(fit.features[single], k=k)  # type: ignore[union-attr]
    idx = idx.reshape(single.size, -1)
    neigh = labels[idx]
    share = np.stack([(neigh == c).mean(axis=1) for c in range(k_classes)], axis=1)
    pairs = []
    for a in range(k_classes):
        in_a = labels == a
        for b in range(a + 1, k_classes):
            in_b = labels == b
            hit_ab = in_a & (share[:, b] >= model.settings.ambiguity_share)
            hit_ba = in_b & (share[:, a] >= model.settings.ambiguity_share)
            o_ab = float(hit_ab.sum() / max(in_a.sum(), 1))
            o_ba = float(hit_ba.sum() / max(in_b.sum(), 1))
            if o_ab == 0.0 and o_ba == 0.0:
                continue
            example = np.nonzero(hit_ab if o_ab >= o_ba else hit_ba)[0]
            pairs.append(
                {
                    "classes": [a, b],
                    "overlap": max(o_ab, o_ba),
                    "overlap_ab": o_ab,
                    "overlap_ba": o_ba,
                    "flagged": max(o_ab, o_ba) >= min_overlap,
                    "example": int(single[example[0]]),
                    "representatives": [
                        fit.representatives[a].tolist(),
                        fit.representatives[b].tolist(),
                    ],
                }
            )
    return sorted(pairs, key=lambda p: -p["overlap"])


def flagged_classes(model: Localizer, *, min_overlap: float = MIN_OVERLAP) -> set[int]:
    """Pose classes that belong to at least one flagged pair."""
    return {
        c
        for p in class_overlaps(model, min_overlap=min_overlap)
        if p["flagged"]
        for c in p["classes"]
    }
