"""The two KD-trees of a localizer and the one shared query that answers both (issue 5).

One query of the count tree answers the count, the pose class and the pose where the
nearest grasps include enough single-object ones (they are then exactly the nearest of
those); the single-object tree is asked only for the remaining one-object queries (the
argument is in docs/derivations/localize-perf.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from simplehands.localize.knn import KDTreeClassifier
from simplehands.localize.settings import COUNT_CLASSES


@dataclass
class Trees:
    """The two KD-trees of one training set, and how their rows relate.

    ``count_clf`` holds the table rows ``rows``; ``class_clf`` holds the single-object
    rows ``single`` among them (``None`` if there are none), in the same order.
    ``to_single`` maps a row of ``count_clf`` to its row in ``class_clf`` (-1 when it
    is not a single-object grasp), so one query of the count tree also yields the
    nearest single-object grasps.
    """

    count_clf: KDTreeClassifier = field(repr=False)
    rows: NDArray[np.intp] = field(repr=False)
    class_clf: KDTreeClassifier | None = field(repr=False)
    single: NDArray[np.intp] = field(repr=False)
    to_single: NDArray[np.intp] = field(repr=False)


def build_trees(
    X: NDArray[np.float64],
    counts: NDArray[np.int64],
    classes: NDArray[np.int64],
    rows: NDArray[np.intp],
    n_neighbors: int,
) -> Trees:
    """KD-trees over the table rows ``rows`` (all of them, or one fold's training)."""
    count_clf = KDTreeClassifier(n_neighbors=n_neighbors).fit(X[rows], counts[rows])
    is_single = counts[rows] == 1
    single = rows[is_single]
    to_single = np.full(rows.size, -1, dtype=np.intp)
    to_single[is_single] = np.arange(single.size)
    class_clf = None
    if single.size:
        class_clf = KDTreeClassifier(n_neighbors=n_neighbors).fit(X[single], classes[single])
    return Trees(count_clf, rows, class_clf, single, to_single)


def class_neighbors(
    X: NDArray[np.float64], count_idx: NDArray[np.intp], trees: Trees
) -> NDArray[np.intp]:
    """The k nearest single-object grasps (rows of ``class_clf``) of each query.

    Taken from the count tree's neighbours ``count_idx`` (sorted by distance) where
    they hold at least k single-object grasps: the first k of those are then the k
    nearest of all single-object grasps (any nearer one would be among them). The
    other queries ask ``class_clf`` itself. Same answer as always asking
    ``class_clf``, up to the order of exact distance ties.
    """
    assert trees.class_clf is not None
    k = min(int(trees.class_clf.n_neighbors), trees.single.size)
    local = trees.to_single[count_idx]  # (m, k_count), -1: not single
    is_single = local >= 0
    enough = np.count_nonzero(is_single, axis=1) >= k
    out = np.empty((X.shape[0], k), dtype=np.intp)
    if np.any(enough):
        sub, sub_single = local[enough], is_single[enough]
        if not np.all(sub_single[:, :k]):
            # A stable sort keeps the distance order among the single-object rows.
            order = np.argsort(~sub_single, axis=1, kind="stable")
            sub = np.take_along_axis(sub, order, axis=1)
        out[enough] = sub[:, :k]
    if not np.all(enough):
        out[~enough] = trees.class_clf._neighbors(X[~enough])[1]
    return out


def raw_predict(X: NDArray[np.float64], trees: Trees) -> dict[str, NDArray[Any]]:
    """Uncalibrated votes of the queries ``X`` (n, d): count, pose class and shares.

    Returns
    -------
    dict
        ``count`` (n,), ``count_share`` (n,), ``pose_class`` (n,), ``accept_raw`` (n,),
        ``second_share`` (n,) and ``class_neighbors`` (n, k) table rows (meaningful
        where ``pose_class >= 0``).
    """
    n = X.shape[0]
    count_clf, class_clf = trees.count_clf, trees.class_clf
    _, count_idx = count_clf._neighbors(X)
    p_count = np.zeros((n, len(COUNT_CLASSES)))
    p_count[:, count_clf.classes_] = count_clf.proba_from_neighbors(count_idx)
    count = np.argmax(p_count, axis=1)
    pose_class = np.full(n, -1, dtype=np.int64)
    share = np.zeros(n)
    second = np.zeros(n)
    k_class = 0 if class_clf is None else min(int(class_clf.n_neighbors), trees.single.size)
    class_rows = np.zeros((n, k_class), dtype=np.intp)
    # The pose class only matters where one object is predicted (elsewhere it is
    # -1 and the acceptance score 0), so only those queries vote on it.
    one = np.nonzero(count == 1)[0]
    if class_clf is not None and one.size:
        class_idx = class_neighbors(X[one], count_idx[one], trees)
        p = class_clf.proba_from_neighbors(class_idx)
        labels = class_clf.classes_
        best = np.argmax(p, axis=1)
        pose_class[one] = labels[best]
        share[one] = p[np.arange(one.size), best]
        real = np.where(labels[None, :] >= 0, p, 0.0)
        real[np.arange(one.size), best] = 0.0
        if real.shape[1]:
            second[one] = real.max(axis=1)
        class_rows[one] = trees.single[class_idx]
    return {
        "class_neighbors": class_rows,
        "count": count,
        "count_share": p_count[np.arange(n), count],
        "pose_class": pose_class,
        "accept_raw": p_count[:, 1] * share * (pose_class >= 0),
        "second_share": second,
    }
