"""A grasp's true pose class, and the out-of-fold predictions that calibrate confidence.

Evaluation, the bin-picking score and the calibration of a localizer's confidence all
judge a prediction against the same truth: a single-object grasp's own pose cluster,
or, for a pose the clustering left out (noise), the class of the nearest clustered pose
within :data:`TRUTH_RADIUS` tolerance units (:func:`nearest_class`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from simplehands.geometry.symmetry import SymmetryGroup
from simplehands.localize.poses import mean_class_poses, within_tolerance
from simplehands.localize.settings import LocalizerSettings
from simplehands.localize.trees import build_trees, raw_predict

#: A pose within this many tolerance units of a classified training pose is in that
#: pose's class (``assign_classes``), the truth that evaluation scores against.
TRUTH_RADIUS = 2.0

Scores = tuple[NDArray[np.float64], NDArray[np.bool_], NDArray[np.float64], NDArray[np.bool_]]


def nearest_class(
    known_poses: NDArray[np.float64],
    known_labels: NDArray[np.int64],
    poses: NDArray[np.float64],
    symmetry: SymmetryGroup,
    position_tol: float,
    angle_tol: float,
    radius: float,
) -> NDArray[np.int64]:
    """The label of the nearest of ``known_poses`` within ``radius`` units, else -1."""
    from scipy.spatial import cKDTree

    from simplehands.localize.classes import pose_features

    out = np.full(poses.shape[0], -1, dtype=np.int64)
    ok = np.all(np.isfinite(poses), axis=1)
    if known_poses.shape[0] == 0 or not np.any(ok):
        return out
    kw: dict[str, Any] = {"position_tol": position_tol, "angle_tol": angle_tol}
    tree = cKDTree(pose_features(known_poses, symmetry, **kw))
    dist, idx = tree.query(pose_features(poses[ok], symmetry, **kw), k=1)
    out[ok] = np.where(dist <= radius, known_labels[idx], -1)
    return out


def true_classes(
    counts: NDArray[np.int64],
    classes: NDArray[np.int64],
    poses: NDArray[np.float64],
    symmetry: SymmetryGroup,
    s: LocalizerSettings,
) -> NDArray[np.int64]:
    """Each training grasp's true class as evaluation names it (``assign_classes``)."""
    truth = classes.copy()
    labelled = np.nonzero((counts == 1) & (classes >= 0))[0]
    noise = np.nonzero((counts == 1) & (classes < 0))[0]
    if noise.size:
        truth[noise] = nearest_class(
            poses[labelled],
            classes[labelled],
            poses[noise],
            symmetry,
            s.position_tol,
            s.angle_tol,
            TRUTH_RADIUS,
        )
    return truth


def out_of_fold(
    X: NDArray[np.float64],
    counts: NDArray[np.int64],
    classes: NDArray[np.int64],
    poses: NDArray[np.float64],
    canonical: NDArray[np.float64],
    symmetry: SymmetryGroup,
    s: LocalizerSettings,
) -> Scores:
    """Out-of-fold raw scores and whether each was right, for the calibration maps.

    An acceptance is right when one object is held and either its true class (as
    :func:`true_classes` names it) is predicted or the pose estimate is within the
    class tolerances of its pose (modulo symmetry): the criterion ``localize.evaluate``
    and the bin-picking score apply, so the calibrated confidence is the probability
    of exactly that.

    Returns
    -------
    raw_count, count_right, raw_accept, accept_right : (n,) arrays
    """
    n = X.shape[0]
    positions = np.ascontiguousarray(poses[:, :3])
    truth = true_classes(counts, classes, poses, symmetry, s)
    folds = np.random.default_rng(s.seed).permutation(n) % min(s.calibration_folds, max(n, 2))
    raw_c, ok_c = np.zeros(n), np.zeros(n, dtype=bool)
    raw_a, ok_a = np.zeros(n), np.zeros(n, dtype=bool)
    for f in np.unique(folds):
        test = folds == f
        train = np.nonzero(~test)[0]
        if not train.size:
            continue
        # Both trees hold this fold's training rows only, so the count vote is out
        # of fold too, and predict's shared query is reproduced exactly.
        pred = raw_predict(X[test], build_trees(X, counts, classes, train, s.n_neighbors))
        raw_c[test] = pred["count_share"]
        ok_c[test] = pred["count"] == counts[test]
        raw_a[test] = pred["accept_raw"]
        rows = np.nonzero(test)[0]
        one = counts[rows] == 1
        right = one & (pred["pose_class"] == truth[rows]) & (truth[rows] >= 0)
        has = np.nonzero(one & (pred["pose_class"] >= 0) & ~right)[0]
        if has.size:
            est = mean_class_poses(
                positions, canonical, classes, pred["class_neighbors"][has], pred["pose_class"][has]
            )
            right[has] = within_tolerance(
                est, poses[rows[has]], symmetry, s.position_tol, s.angle_tol
            )
        ok_a[test] = right
    return raw_c, ok_c, raw_a, ok_a


def assign_classes(
    model: Any, poses: ArrayLike, *, radius: float = TRUTH_RADIUS
) -> NDArray[np.int64]:
    """True pose class of poses (n, 7) by the nearest training pose (modulo symmetry).

    A pose farther than ``radius`` tolerance units (see :mod:`classes`) from every
    classified training pose is "not a recognized pose" (-1); NaN rows give -1.
    ``model`` is a fitted :class:`~simplehands.localize.Localizer`.
    """
    single = model.single
    known = single[model.pose_classes_[single] >= 0]
    return nearest_class(
        model.poses_[known],
        model.pose_classes_[known],
        np.asarray(poses, dtype=np.float64).reshape(-1, 7),
        model.group,
        float(model.position_tol),
        float(model.angle_tol),
        radius,
    )
