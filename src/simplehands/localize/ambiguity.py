"""Pose classes that overlap in encoder space (the paper's Fig. 12, right).

Two stable poses are ambiguous when grasps in one have encoder readings among those
of the other: the hand cannot tell them apart. For each ordered pair of classes
(a, b), the overlap is the fraction of a's grasps whose nearest neighbours in encoder
space give b at least ``ambiguity_share`` of their votes; a pair is flagged when either
direction exceeds ``min_overlap``.

The neighbourhood of a grasp of class a holds at most ``|a|`` grasps
(:func:`label_overlaps`): with a fixed count, a class smaller than the count would find
other classes among its neighbours however far apart they are, and be flagged as 100 %
overlapping.

A continuous table (a kinematic table: every pose slightly different) has no discrete
pose classes for the localizer to find; :func:`pose_cluster_labels` first clusters its
poses, coarsely and without encoder information, and the overlaps are measured between
those clusters (:func:`table_overlaps`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from simplehands.localize.localizer import Localizer

#: Pairs whose overlap exceeds this fraction are flagged.
MIN_OVERLAP = 0.05


def label_overlaps(
    features: NDArray[np.float64],
    labels: NDArray[np.int64],
    *,
    n_neighbors: int,
    share: float,
    min_overlap: float = MIN_OVERLAP,
) -> list[dict[str, Any]]:
    """Overlaps of labelled groups in feature space (labels >= 0; -1 is ignored).

    Grasp i of class a votes with its ``min(n_neighbors, |a|)`` nearest grasps (itself
    included).

    Returns
    -------
    list of dict
        ``classes`` [a, b], ``overlap``, ``overlap_ab``, ``overlap_ba``, ``flagged``,
        ``example`` (an index into ``features`` of the larger direction); sorted by
        overlap, largest first; pairs with no overlap left out.
    """
    keep = np.nonzero(labels >= 0)[0]
    x, lab = features[keep], labels[keep]
    classes = np.unique(lab)
    if classes.size < 2:
        return []
    sizes = {int(c): int((lab == c).sum()) for c in classes}
    k = min(int(n_neighbors), len(lab))
    _, idx = cKDTree(x).query(x, k=k)
    idx = np.asarray(idx).reshape(len(lab), -1)
    k_own = np.array([min(k, sizes[int(c)]) for c in lab])
    cols = np.arange(idx.shape[1])[None, :]
    used = cols < k_own[:, None]
    neigh = lab[idx]
    vote = {int(c): ((neigh == c) & used).sum(axis=1) / k_own for c in classes}
    pairs = []
    for i, a in enumerate(classes):
        for b in classes[i + 1 :]:
            in_a, in_b = lab == a, lab == b
            hit_ab = in_a & (vote[int(b)] >= share)
            hit_ba = in_b & (vote[int(a)] >= share)
            o_ab = float(hit_ab.sum() / max(in_a.sum(), 1))
            o_ba = float(hit_ba.sum() / max(in_b.sum(), 1))
            if o_ab == 0.0 and o_ba == 0.0:
                continue
            example = np.nonzero(hit_ab if o_ab >= o_ba else hit_ba)[0]
            pairs.append(
                {
                    "classes": [int(a), int(b)],
                    "overlap": max(o_ab, o_ba),
                    "overlap_ab": o_ab,
                    "overlap_ba": o_ba,
                    "flagged": max(o_ab, o_ba) >= min_overlap,
                    "example": int(keep[example[0]]),
                }
            )
    return sorted(pairs, key=lambda p: -p["overlap"])


def class_overlaps(model: Localizer, *, min_overlap: float = MIN_OVERLAP) -> list[dict[str, Any]]:
    """Every pair of the model's pose classes whose encoder regions overlap.

    Returns
    -------
    list of dict
        As :func:`label_overlaps` (``example`` a training index), plus the
        ``representatives`` of a and b.
    """
    single = model.single
    if single.size == 0 or model.n_classes < 2:
        return []
    pairs = label_overlaps(
        model.features_[single],
        model.pose_classes_[single],
        n_neighbors=model.settings.n_neighbors,
        share=model.settings.ambiguity_share,
        min_overlap=min_overlap,
    )
    for p in pairs:
        a, b = p["classes"]
        p["example"] = int(single[p["example"]])
        reps = model.representatives_
        p["representatives"] = [reps[a].tolist(), reps[b].tolist()]
    return pairs


def flagged_classes(model: Localizer, *, min_overlap: float = MIN_OVERLAP) -> set[int]:
    """Pose classes that belong to at least one flagged pair."""
    return {
        c
        for p in class_overlaps(model, min_overlap=min_overlap)
        if p["flagged"]
        for c in p["classes"]
    }


def pose_features(
    poses: NDArray[np.float64], *, position_tol: float, angle_tol: float
) -> NDArray[np.float64]:
    """(n, 6): positions / ``position_tol`` and rotation vectors / ``angle_tol``, so one
    unit is one tolerance in either (quaternion sign fixed to w >= 0)."""
    from scipy.spatial.transform import Rotation

    q = np.asarray(poses[:, 3:], dtype=np.float64)
    q = np.where(q[:, :1] < 0.0, -q, q)
    rotvec = Rotation.from_quat(q[:, [1, 2, 3, 0]]).as_rotvec()
    return np.concatenate([poses[:, :3] / position_tol, rotvec / angle_tol], axis=1)


def pose_cluster_labels(
    poses: NDArray[np.float64],
    *,
    position_tol: float,
    angle_tol: float,
    min_cluster_size: int,
) -> NDArray[np.int64]:
    """Coarse pose clusters of a continuous table (HDBSCAN in tolerance units); -1 noise.

    Rows with NaN poses (not one object held) are -1.
    """
    from sklearn.cluster import HDBSCAN

    ok = np.all(np.isfinite(poses), axis=1)
    labels = np.full(len(poses), -1, dtype=np.int64)
    if ok.sum() >= max(2, min_cluster_size):
        feats = pose_features(poses[ok], position_tol=position_tol, angle_tol=angle_tol)
        labels[ok] = HDBSCAN(min_cluster_size=max(2, min_cluster_size), copy=True).fit_predict(
            feats
        )
    return labels


def table_overlaps(
    features: NDArray[np.float64],
    poses: NDArray[np.float64],
    *,
    n_neighbors: int,
    share: float,
    position_tol: float,
    angle_tol: float,
    min_cluster_size: int,
    min_overlap: float = MIN_OVERLAP,
) -> tuple[NDArray[np.int64], list[dict[str, Any]]]:
    """Cluster the poses first, then the clusters' overlaps in encoder space.

    Returns
    -------
    labels : (n,) int
        Each grasp's pose cluster (-1: noise or not one object held).
    pairs : list of dict
        :func:`label_overlaps` of those clusters.
    """
    labels = pose_cluster_labels(
        poses, position_tol=position_tol, angle_tol=angle_tol, min_cluster_size=min_cluster_size
    )
    pairs = label_overlaps(
        features, labels, n_neighbors=n_neighbors, share=share, min_overlap=min_overlap
    )
    return labels, pairs
