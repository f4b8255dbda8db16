"""From finger encoders to (how many held, which stable pose, where): Sec. 1.1, 3.3.

A :class:`Localizer` is a scikit-learn estimator fitted on a grasp table. Three
questions, each answered by nearest neighbours in encoder space (KD-trees,
:mod:`~simplehands.localize.trees`):

1. *Singulation*: 0, 1 or "2 or more" objects held (``count``).
2. *Pose class*: for single-object grasps, which stable pose (classes found by
   clustering the table's final poses modulo symmetry, :mod:`classes`; -1 means
   "not a recognized pose").
3. *Pose*: the mean pose, modulo symmetry, of the neighbours in that class.

Every prediction carries a calibrated confidence — the probability, learned from
out-of-fold predictions on the training table (:mod:`~simplehands.localize.truth`),
that "one object in this pose class" is right — and an ambiguity flag where two pose
classes share the neighbourhood. A prediction is *accepted* only if it is one object,
a recognized class, not ambiguous, and confident beyond the threshold: the basis of
abort-and-retry.

As an estimator, its target ``y`` is the number of objects held: ``predict`` returns
the count (0, 1, 2 = two or more) and ``score`` its accuracy; the final poses of the
grasps are a sample-aligned ``fit`` argument, and :meth:`Localizer.localize` gives the
whole answer (:class:`~simplehands.localize.settings.Localization`).
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from sklearn.base import BaseEstimator
from sklearn.exceptions import NotFittedError
from sklearn.utils import Tags
from sklearn.utils.validation import validate_data

from simplehands.errors import SimpleHandsError, SimpleHandsWarning
from simplehands.geometry.symmetry import SymmetryGroup
from simplehands.localize.calibration import ConfidenceMap
from simplehands.localize.classes import find_pose_classes
from simplehands.localize.inputs import check_counts, check_features, scale_load
from simplehands.localize.poses import canonical_quats, mean_class_poses
from simplehands.localize.settings import (
    COUNT_CLASSES,
    SETTINGS_FIELDS,
    Localization,
    LocalizerSettings,
)
from simplehands.localize.trees import Trees, build_trees, raw_predict
from simplehands.localize.truth import TRUTH_RADIUS, assign_classes, out_of_fold

__all__ = [
    "COUNT_CLASSES",
    "TRUTH_RADIUS",
    "Localization",
    "Localizer",
    "LocalizerSettings",
    "NotFittedLocalizerError",
    "assign_classes",
]


class NotFittedLocalizerError(SimpleHandsError, NotFittedError):  # type: ignore[misc]
    """A localizer asked to predict before ``fit`` (both the project's and sklearn's)."""


class Localizer(BaseEstimator):  # type: ignore[misc]
    """Singulation, pose class and pose from finger encoders.

    Parameters
    ----------
    n_neighbors : int
        Neighbours that vote, for the count and for the pose class.
    threshold : float
        Accept a prediction when its calibrated confidence is at least this.
    ambiguity_share : float
        Flag a prediction ambiguous when a second class holds this share of the votes.
    use_actuator : bool
        The actuator coordinate is a feature (after the encoders).
    use_load : bool
        Use the wrist's vertical load after the withdraw (a wrist force sensor: the
        weight held) as a last feature, in units of the median load of the table's
        single-object grasps, so that one part weighs about 1 and two about 2: the
        count then separates grasps the encoders cannot (a second part stacked inside
        the hand touches no finger). Off by default: the paper's hand has encoders
        only, and kinematic or refined tables have no load.
    position_tol : float
        Pose-class clustering tolerance in position, m.
    angle_tol : float
        Pose-class clustering tolerance in angle, rad.
    min_class_size : int
        Smallest pose class (DBSCAN ``min_samples``).
    calibration_folds : int
        Folds of the out-of-fold predictions that calibrate the confidence.
    seed : int
        Seed of the fold assignment.
    symmetry : SymmetryGroup or None
        The object's symmetry (poses are compared and averaged modulo it); ``None``:
        an asymmetric object.
    meta : dict or None
        What the model was fitted on (hand digest, object, table spec); saved with it.

    Notes
    -----
    The hyperparameters are those of :class:`LocalizerSettings`, which ``fit``
    validates (``__init__`` only stores them, as scikit-learn requires).

    Attributes
    ----------
    n_features_in_ : int
        Features d of a query.
    features_ : (n, d) float
        Training features (the load column in units of ``load_unit_``).
    counts_ : (n,) int
        Objects held, 2 meaning two or more.
    pose_classes_ : (n,) int
        Pose class of each training grasp, -1 unless one object in a recognized pose.
    poses_ : (n, 7) float
        Final poses in the hand frame (NaN where not one object held).
    representatives_ : (K, 7) float
        The representative pose of each class.
    count_map_, accept_map_ : ConfidenceMap
        Calibration of the count and of the acceptance.
    load_unit_ : float
        N per feature unit of the wrist-load column (``use_load``); 1 without it.
    """

    def __init__(
        self,
        *,
        n_neighbors: int = 15,
        threshold: float = 0.9,
        ambiguity_share: float = 0.25,
        use_actuator: bool = True,
        use_load: bool = False,
        position_tol: float = 0.003,
        angle_tol: float = math.radians(10.0),
        min_class_size: int = 5,
        calibration_folds: int = 5,
        seed: int = 0,
        symmetry: SymmetryGroup | None = None,
        meta: dict[str, Any] | None = None,
    ) -> None:
        self.n_neighbors = n_neighbors
        self.threshold = threshold
        self.ambiguity_share = ambiguity_share
        self.use_actuator = use_actuator
        self.use_load = use_load
        self.position_tol = position_tol
        self.angle_tol = angle_tol
        self.min_class_size = min_class_size
        self.calibration_folds = calibration_folds
        self.seed = seed
        self.symmetry = symmetry
        self.meta = meta

    @classmethod
    def from_settings(
        cls,
        settings: LocalizerSettings,
        symmetry: SymmetryGroup | None = None,
        meta: dict[str, Any] | None = None,
    ) -> Localizer:
        """An unfitted localizer with the hyperparameters of ``settings``."""
        return cls(**_settings_dict(settings), symmetry=symmetry, meta=meta)

    @property
    def settings(self) -> LocalizerSettings:
        """The hyperparameters, validated (:class:`ParameterError` for a bad one)."""
        return LocalizerSettings(**{name: getattr(self, name) for name in SETTINGS_FIELDS})

    @property
    def group(self) -> SymmetryGroup:
        """The symmetry group poses are taken modulo (the trivial one for ``None``)."""
        return SymmetryGroup.trivial() if self.symmetry is None else self.symmetry

    def __sklearn_tags__(self) -> Tags:
        tags = super().__sklearn_tags__()
        # y (objects held) is required; it is a count, not a class label of any type
        # (hence no ClassifierMixin: its checks feed string and arbitrary labels).
        tags.target_tags.required = True
        return tags

    # ------------------------------------------------------------------ fitting
    def fit(self, X: ArrayLike, y: ArrayLike, poses: ArrayLike | None = None) -> Localizer:
        """Fit on a table's features, held counts and final poses; returns ``self``.

        Parameters
        ----------
        X : (n, d) float
            Features: encoders, rad [+ actuator] [+ wrist load, N].
        y : (n,) int
            Objects held (>= 0; 2 and more are one class).
        poses : (n, 7) float or None
            Final poses in the hand frame; rows of grasps that did not hold exactly
            one object are ignored (may be NaN). ``None``: no pose classes (the model
            counts, and never accepts).
        """
        s = self.settings
        X, y = validate_data(self, X, y, dtype=np.float64, ensure_all_finite=False)
        X = check_features(X)
        counts = check_counts(y)
        n = X.shape[0]
        load_unit = 1.0
        if s.use_load:
            X, load_unit = scale_load(X, counts)
        final = np.full((n, 7), np.nan) if poses is None else np.asarray(poses, dtype=np.float64)
        final = final.reshape(-1, 7)
        if final.shape[0] != n:
            raise SimpleHandsError("features, n_held and final_poses must have equal lengths")
        single = np.nonzero(counts == 1)[0]
        if single.size == 0:
            # A small bin table can hold no single-object grasp (chaotic trajectories
            # differ across CPUs): still a valid model, one that never accepts.
            warnings.warn(
                "the table holds no single-object grasp: the localizer has no pose "
                "class and will never accept a grasp (build a larger table)",
                SimpleHandsWarning,
                stacklevel=2,
            )
        classes = np.full(n, -1, dtype=np.int64)
        representatives = np.zeros((0, 7))
        if poses is not None:
            found = find_pose_classes(
                final[single],
                self.group,
                position_tol=s.position_tol,
                angle_tol=s.angle_tol,
                min_size=s.min_class_size,
            )
            classes[single] = found.labels
            representatives = found.representatives
        canonical = canonical_quats(final, self.group)
        raw_c, ok_c, raw_a, ok_a = out_of_fold(X, counts, classes, final, canonical, self.group, s)
        self._set_fitted(X, counts, classes, final, representatives, load_unit, canonical=canonical)
        self.count_map_ = ConfidenceMap.fit(raw_c, ok_c)
        self.accept_map_ = ConfidenceMap.fit(raw_a, ok_a)
        return self

    def _set_fitted(
        self,
        X: NDArray[np.float64],
        counts: NDArray[np.int64],
        classes: NDArray[np.int64],
        poses: NDArray[np.float64],
        representatives: NDArray[np.float64],
        load_unit: float,
        *,
        canonical: NDArray[np.float64] | None = None,
    ) -> None:
        """Set the fitted attributes shared by ``fit`` and ``load`` (and the trees)."""
        self.n_features_in_ = int(X.shape[1])
        self.features_ = X
        self.counts_ = counts
        self.pose_classes_ = classes
        self.poses_ = poses
        self.representatives_ = representatives
        self.load_unit_ = float(load_unit)
        self._canonical = canonical_quats(poses, self.group) if canonical is None else canonical
        # A contiguous copy of poses[:, :3]: gathering rows from a strided view copies
        # the whole array first (0.3 ms at 10^5 rows, more than a one-grasp predict).
        self._positions = np.ascontiguousarray(poses[:, :3])
        self._trees = build_trees(
            X, counts, classes, np.arange(X.shape[0]), int(self.settings.n_neighbors)
        )

    # --------------------------------------------------------------- prediction
    def _check_fitted(self) -> None:
        if not hasattr(self, "count_map_"):
            raise NotFittedLocalizerError("the localizer is not fitted")

    @property
    def n_features(self) -> int:
        """Features d a query must have."""
        self._check_fitted()
        return self.n_features_in_

    @property
    def n_classes(self) -> int:
        """Pose classes found."""
        self._check_fitted()
        return int(self.representatives_.shape[0])

    @property
    def representatives(self) -> NDArray[np.float64]:
        """(K, 7) float: the representative pose of each class."""
        self._check_fitted()
        return self.representatives_

    @property
    def trees(self) -> Trees:
        """The fitted KD-trees (for the shared-query tests and the ambiguity map)."""
        self._check_fitted()
        return self._trees

    @property
    def single(self) -> NDArray[np.intp]:
        """Table rows of the single-object grasps."""
        return self.trees.single

    def _scaled(self, X: NDArray[np.float64]) -> NDArray[np.float64]:
        if self.use_load:
            X = X.copy()
            X[:, -1] /= self.load_unit_
        return X

    def predict(self, X: ArrayLike) -> NDArray[np.int64]:
        """Objects held (0, 1, 2 = two or more) of every row of ``X`` (n, d)."""
        self._check_fitted()
        Z = validate_data(self, X, dtype=np.float64, reset=False)
        return np.asarray(raw_predict(self._scaled(Z), self._trees)["count"], dtype=np.int64)

    def score(self, X: ArrayLike, y: ArrayLike, sample_weight: ArrayLike | None = None) -> float:
        """Accuracy of :meth:`predict` against the held counts ``y`` (2 = two or more)."""
        counts = np.minimum(np.asarray(y), 2)
        right = (self.predict(X) == counts).astype(np.float64)
        weights = None if sample_weight is None else np.asarray(sample_weight, dtype=np.float64)
        return float(np.average(right, weights=weights))

    def localize(self, features: ArrayLike) -> Localization:
        """Localize grasps from their features (n, d) (encoders [+ actuator], rad).

        The hot path (about 0.1 ms a grasp): the input checks are the project's, with
        one-line errors naming ``encoders``; a single row may be given as (d,).
        """
        self._check_fitted()
        X = self._scaled(check_features(features, self.n_features_in_))
        raw = raw_predict(X, self._trees)
        has_class = raw["pose_class"] >= 0
        ambiguous = has_class & (raw["second_share"] >= self.ambiguity_share)
        confidence = self.accept_map_(raw["accept_raw"])
        accept = (raw["count"] == 1) & has_class & ~ambiguous & (confidence >= self.threshold)
        pose = np.full((X.shape[0], 7), np.nan)
        # Only a recognized class has a pose (mean_class_poses gives NaN elsewhere):
        # average just those rows.
        has = np.nonzero(has_class)[0]
        if has.size:
            pose[has] = mean_class_poses(
                self._positions,
                self._canonical,
                self.pose_classes_,
                raw["class_neighbors"][has],
                raw["pose_class"][has],
            )
        return Localization(
            count=raw["count"].astype(np.int64),
            count_confidence=self.count_map_(raw["count_share"]),
            pose_class=raw["pose_class"],
            confidence=confidence,
            ambiguous=ambiguous,
            accept=accept,
            pose=pose,
        )

    # ------------------------------------------------------------ persistence
    def save(self, path: str | Path) -> Path:
        """Save as one ``.npz`` of arrays plus JSON settings (no pickle) and a digest.

        See :mod:`~simplehands.localize.model_file` for what :meth:`load` checks.
        """
        from simplehands.localize.model_file import model_arrays, write_model_file

        self._check_fitted()
        doc = {"settings": _settings_dict(self.settings), "meta": dict(self.meta or {})}
        # The format-2 document: {"format_version", "settings", "meta"}, in that order.
        return write_model_file(Path(path), model_arrays(self), doc)

    @classmethod
    def load(cls, path: str | Path, symmetry_from_meta: Any) -> Localizer:
        """Load a saved model; ``symmetry_from_meta(meta)`` rebuilds the symmetry group.

        Raises
        ------
        SimpleHandsError
            One line naming the file and the fault, for a file that is not an intact
            model of this format (see :func:`~simplehands.localize.model_file.read_model_file`).
        """
        from simplehands.localize.model_file import read_localizer

        arrays, settings, meta, symmetry = read_localizer(Path(path), symmetry_from_meta)
        model = cls.from_settings(settings, symmetry, meta)
        model._set_fitted(
            arrays["features"].astype(np.float64),
            arrays["counts"].astype(np.int64),
            arrays["classes"].astype(np.int64),
            arrays["poses"].astype(np.float64),
            arrays["representatives"].astype(np.float64),
            float(arrays["load_unit"][0]),
        )
        model.count_map_ = ConfidenceMap(arrays["count_map_x"], arrays["count_map_y"])
        model.accept_map_ = ConfidenceMap(arrays["accept_map_x"], arrays["accept_map_y"])
        return model


def _settings_dict(settings: LocalizerSettings) -> dict[str, Any]:
    return {name: getattr(settings, name) for name in SETTINGS_FIELDS}
