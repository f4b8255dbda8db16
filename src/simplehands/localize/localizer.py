"""From finger encoders to (how many held, which stable pose, where): Sec. 1.1, 3.3.

A :class:`Localizer` is fitted on a grasp table. Three questions, each answered by
nearest neighbours in encoder space (KD-trees):

1. *Singulation*: 0, 1 or "2 or more" objects held (``count``).
2. *Pose class*: for single-object grasps, which stable pose (classes found by
   clustering the table's final poses modulo symmetry, :mod:`classes`; -1 means
   "not a recognized pose").
3. *Pose*: the mean pose, modulo symmetry, of the neighbours in that class.

One query of the count tree answers all three where the nearest grasps include enough
single-object ones (they are then exactly the nearest of those); the single-object tree
is asked only for the remaining one-object queries (issue 5; the argument is in
docs/derivations/localize-perf.md).

Every prediction carries a calibrated confidence — the probability, learned from
out-of-fold predictions on the training table, that "one object in this pose class"
is right — and an ambiguity flag where two pose classes share the neighbourhood. A
prediction is *accepted* only if it is one object, a recognized class, not ambiguous,
and confident beyond the threshold: the basis of abort-and-retry.
"""

from __future__ import annotations

import json
import math
import warnings
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from simplehands._atomic import atomic_path
from simplehands.errors import ParameterError, SimpleHandsError, SimpleHandsWarning
from simplehands.localize.calibration import ConfidenceMap
from simplehands.localize.classes import find_pose_classes
from simplehands.localize.knn import KDTreeClassifier
from simplehands.localize.poses import canonical_quats, mean_class_poses, within_tolerance

#: Count classes: 0, 1, and 2 meaning "two or more".
COUNT_CLASSES = (0, 1, 2)
FORMAT_VERSION = 2  # 2: a content digest, checked on load


@dataclass(frozen=True, slots=True)
class LocalizerSettings:
    """Hyperparameters of a :class:`Localizer`.

    Parameters
    ----------
    n_neighbors : int
        Neighbours that vote, for the count and for the pose class.
    threshold : float
        Accept a prediction when its calibrated confidence is at least this.
    ambiguity_share : float
        Flag a prediction ambiguous when a second pose class holds at least this share
        of the neighbours' votes.
    use_actuator : bool
        Use the actuator coordinate (which a real hand knows) as a feature too.
    use_load : bool
        Use the wrist's vertical load after the withdraw (a wrist force sensor: the
        weight held) as a last feature, in units of the median load of the table's
        single-object grasps, so that one part weighs about 1 and two about 2: the
        count then separates grasps the encoders cannot (a second part stacked inside
        the hand touches no finger). Off by default: the paper's hand has encoders
        only, and kinematic or refined tables have no load.
    position_tol, angle_tol : float
        Pose-class clustering tolerances (m, rad).
    min_class_size : int
        Smallest pose class (DBSCAN ``min_samples``).
    calibration_folds : int
        Folds of the out-of-fold predictions that calibrate the confidence.
    seed : int
        Seed of the fold assignment.
    """

    n_neighbors: int = 15
    threshold: float = 0.9
    ambiguity_share: float = 0.25
    use_actuator: bool = True
    use_load: bool = False
    position_tol: float = 0.003
    angle_tol: float = math.radians(10.0)
    min_class_size: int = 5
    calibration_folds: int = 5
    seed: int = 0

    def __post_init__(self) -> None:
        if not (isinstance(self.n_neighbors, int) and self.n_neighbors >= 1):
            raise ParameterError("n_neighbors", self.n_neighbors, "an integer >= 1")
        for name in ("threshold", "ambiguity_share"):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and 0.0 <= v <= 1.0):
                raise ParameterError(name, v, "a number in [0, 1]")
        for name in ("position_tol", "angle_tol"):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise ParameterError(name, v, "a finite number > 0")
        if not (isinstance(self.min_class_size, int) and self.min_class_size >= 1):
            raise ParameterError("min_class_size", self.min_class_size, "an integer >= 1")
        if not (isinstance(self.calibration_folds, int) and self.calibration_folds >= 2):
            raise ParameterError("calibration_folds", self.calibration_folds, "an integer >= 2")


@dataclass(frozen=True, slots=True)
class Localization:
    """Predictions for n grasps (arrays of length n).

    Attributes
    ----------
    count : (n,) int
        0, 1 or 2 (= two or more) objects held.
    count_confidence : (n,) float
        Calibrated probability that ``count`` is right.
    pose_class : (n,) int
        Predicted pose class, -1 when not one object or not a recognized pose.
    confidence : (n,) float
        Calibrated probability that "one object, in ``pose_class``" is right: one
        object held, and in that class or estimated within the class tolerances of
        its pose (the criterion of ``localize.evaluate``).
    ambiguous : (n,) bool
        Two pose classes overlap here.
    accept : (n,) bool
        One object, a recognized class, not ambiguous, confidence >= threshold.
    pose : (n, 7) float
        Estimated pose in the hand frame (canonical modulo symmetry); NaN if none.
    """

    count: NDArray[np.int64]
    count_confidence: NDArray[np.float64]
    pose_class: NDArray[np.int64]
    confidence: NDArray[np.float64]
    ambiguous: NDArray[np.bool_]
    accept: NDArray[np.bool_]
    pose: NDArray[np.float64]

    def row(self, i: int) -> dict[str, Any]:
        """One prediction as a JSON-able dict."""
        return {
            "count": int(self.count[i]),
            "count_confidence": float(self.count_confidence[i]),
            "pose_class": int(self.pose_class[i]),
            "confidence": float(self.confidence[i]),
            "ambiguous": bool(self.ambiguous[i]),
            "accept": bool(self.accept[i]),
            "pose": [None if math.isnan(v) else float(v) for v in self.pose[i]],
        }


@dataclass
class _Trees:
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


@dataclass
class _Fitted:
    features: NDArray[np.float64]
    counts: NDArray[np.int64]
    classes: NDArray[np.int64]
    poses: NDArray[np.float64]
    canonical: NDArray[np.float64]
    representatives: NDArray[np.float64]
    count_map: ConfidenceMap
    accept_map: ConfidenceMap
    trees: _Trees = field(repr=False)
    # N per feature unit of the wrist-load column (use_load); 1 without it.
    load_unit: float = 1.0
    # A contiguous copy of poses[:, :3]: gathering rows from a strided view copies
    # the whole array first (0.3 ms at 10^5 rows, more than a one-grasp predict).
    positions: NDArray[np.float64] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.positions = np.ascontiguousarray(self.poses[:, :3])

    @property
    def single(self) -> NDArray[np.intp]:
        """Table rows of the single-object grasps."""
        return self.trees.single


class Localizer:
    """Singulation, pose class and pose from finger encoders.

    Parameters
    ----------
    settings : LocalizerSettings
    symmetry : SymmetryGroup
        The object's symmetry (poses are compared and averaged modulo it).
    meta : dict
        What the model was fitted on (hand digest, object, table spec); saved with it.
    """

    def __init__(
        self, settings: LocalizerSettings, symmetry: Any, meta: dict[str, Any] | None = None
    ) -> None:
        self.settings = settings
        self.symmetry = symmetry
        self.meta = dict(meta or {})
        self._fit: _Fitted | None = None

    # ------------------------------------------------------------------ fitting
    def fit(self, features: ArrayLike, n_held: ArrayLike, final_poses: ArrayLike) -> Localizer:
        """Fit on a table's features (n, d), held counts (n,) and final poses (n, 7).

        ``final_poses`` rows of grasps that did not hold exactly one object are
        ignored (may be NaN).
        """
        X = _check_features(features)
        counts = np.minimum(np.asarray(n_held, dtype=np.int64), 2)
        load_unit = 1.0
        if self.settings.use_load:
            X, load_unit = _scale_load(X, counts)
        poses = np.asarray(final_poses, dtype=np.float64).reshape(-1, 7)
        if counts.shape[0] != X.shape[0] or poses.shape[0] != X.shape[0]:
            raise SimpleHandsError("features, n_held and final_poses must have equal lengths")
        s = self.settings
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
        found = find_pose_classes(
            poses[single],
            self.symmetry,
            position_tol=s.position_tol,
            angle_tol=s.angle_tol,
            min_size=s.min_class_size,
        )
        classes = np.full(X.shape[0], -1, dtype=np.int64)
        classes[single] = found.labels
        canonical = canonical_quats(poses, self.symmetry)
        raw_c, ok_c, raw_a, ok_a = self._out_of_fold(X, counts, classes, poses, canonical)
        self._fit = _Fitted(
            features=X,
            counts=counts,
            classes=classes,
            poses=poses,
            canonical=canonical,
            representatives=found.representatives,
            count_map=ConfidenceMap.fit(raw_c, ok_c),
            accept_map=ConfidenceMap.fit(raw_a, ok_a),
            trees=self._trees(X, counts, classes, np.arange(X.shape[0])),
            load_unit=load_unit,
        )
        return self

    def _trees(
        self,
        X: NDArray[np.float64],
        counts: NDArray[np.int64],
        classes: NDArray[np.int64],
        rows: NDArray[np.intp],
    ) -> _Trees:
        """KD-trees over the table rows ``rows`` (all of them, or one fold's training)."""
        k = self.settings.n_neighbors
        count_clf = KDTreeClassifier(n_neighbors=k).fit(X[rows], counts[rows])
        is_single = counts[rows] == 1
        single = rows[is_single]
        to_single = np.full(rows.size, -1, dtype=np.intp)
        to_single[is_single] = np.arange(single.size)
        class_clf = None
        if single.size:
            class_clf = KDTreeClassifier(n_neighbors=k).fit(X[single], classes[single])
        return _Trees(count_clf, rows, class_clf, single, to_single)

    def _out_of_fold(
        self,
        X: NDArray[np.float64],
        counts: NDArray[np.int64],
        classes: NDArray[np.int64],
        poses: NDArray[np.float64],
        canonical: NDArray[np.float64],
    ) -> tuple[NDArray[np.float64], NDArray[np.bool_], NDArray[np.float64], NDArray[np.bool_]]:
        """Out-of-fold raw scores and whether each was right, for the calibration maps.

        An acceptance is right when one object is held and either its true class (as
        :func:`assign_classes` names it) is predicted or the pose estimate is within
        the class tolerances of its pose (modulo symmetry): the criterion
        ``localize.evaluate`` and the bin-picking score apply, so the calibrated
        confidence is the probability of exactly that.
        """
        n = X.shape[0]
        positions = np.ascontiguousarray(poses[:, :3])
        # Each grasp's true class as evaluation names it (``assign_classes``): its own
        # cluster, or, for a pose clustering left out (noise), the class of the
        # nearest clustered pose within TRUTH_RADIUS tolerance units.
        truth = classes.copy()
        s = self.settings
        labelled = np.nonzero((counts == 1) & (classes >= 0))[0]
        noise = np.nonzero((counts == 1) & (classes < 0))[0]
        if noise.size:
            truth[noise] = _nearest_class(
                poses[labelled],
                classes[labelled],
                poses[noise],
                self.symmetry,
                s.position_tol,
                s.angle_tol,
                TRUTH_RADIUS,
            )
        folds = np.random.default_rng(self.settings.seed).permutation(n) % min(
            self.settings.calibration_folds, max(n, 2)
        )
        raw_c = np.zeros(n)
        ok_c = np.zeros(n, dtype=bool)
        raw_a = np.zeros(n)
        ok_a = np.zeros(n, dtype=bool)
        for f in np.unique(folds):
            test = folds == f
            train = np.nonzero(~test)[0]
            if not train.size:
                continue
            # Both trees hold this fold's training rows only, so the count vote is out
            # of fold too, and predict's shared query is reproduced exactly.
            pred = self._raw_predict(X[test], self._trees(X, counts, classes, train))
            raw_c[test] = pred["count_share"]
            ok_c[test] = pred["count"] == counts[test]
            raw_a[test] = pred["accept_raw"]
            rows = np.nonzero(test)[0]
            one = counts[rows] == 1
            right = one & (pred["pose_class"] == truth[rows]) & (truth[rows] >= 0)
            has = np.nonzero(one & (pred["pose_class"] >= 0) & ~right)[0]
            if has.size:
                est = mean_class_poses(
                    positions,
                    canonical,
                    classes,
                    pred["class_neighbors"][has],
                    pred["pose_class"][has],
                )
                right[has] = within_tolerance(
                    est, poses[rows[has]], self.symmetry, s.position_tol, s.angle_tol
                )
            ok_a[test] = right
        return raw_c, ok_c, raw_a, ok_a

    @staticmethod
    def _class_neighbors(
        X: NDArray[np.float64], count_idx: NDArray[np.intp], trees: _Trees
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

    def _raw_predict(self, X: NDArray[np.float64], trees: _Trees) -> dict[str, NDArray[Any]]:
        n = X.shape[0]
        count_clf, class_clf = trees.count_clf, trees.class_clf
        _, count_idx = count_clf._neighbors(X)
        p_count = np.zeros((n, 3))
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
            class_idx = self._class_neighbors(X[one], count_idx[one], trees)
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
            "class_neighbors": class_rows,  # table rows; meaningful where pose_class >= 0
            "count": count,
            "count_share": p_count[np.arange(n), count],
            "pose_class": pose_class,
            "accept_raw": p_count[:, 1] * share * (pose_class >= 0),
            "second_share": second,
        }

    # --------------------------------------------------------------- prediction
    @property
    def n_features(self) -> int:
        """Features d a query must have."""
        return int(self._fitted.features.shape[1])

    @property
    def n_classes(self) -> int:
        """Pose classes found."""
        return int(self._fitted.representatives.shape[0])

    @property
    def representatives(self) -> NDArray[np.float64]:
        """(K, 7) float: the representative pose of each class."""
        return self._fitted.representatives

    @property
    def _fitted(self) -> _Fitted:
        if self._fit is None:
            raise SimpleHandsError("the localizer is not fitted")
        return self._fit

    def predict(self, features: ArrayLike) -> Localization:
        """Localize grasps from their features (n, d) (encoders [+ actuator], rad)."""
        fit = self._fitted
        X = _check_features(features, self.n_features)
        if self.settings.use_load:
            X = X.copy()
            X[:, -1] /= fit.load_unit
        raw = self._raw_predict(X, fit.trees)
        ambiguous = (raw["pose_class"] >= 0) & (
            raw["second_share"] >= self.settings.ambiguity_share
        )
        confidence = fit.accept_map(raw["accept_raw"])
        accept = (
            (raw["count"] == 1)
            & (raw["pose_class"] >= 0)
            & ~ambiguous
            & (confidence >= self.settings.threshold)
        )
        pose = np.full((X.shape[0], 7), np.nan)
        # Only a recognized class has a pose (mean_class_poses gives NaN elsewhere):
        # average just those rows.
        has = np.nonzero(raw["pose_class"] >= 0)[0]
        if has.size:
            pose[has] = mean_class_poses(
                fit.positions,
                fit.canonical,
                fit.classes,
                raw["class_neighbors"][has],
                raw["pose_class"][has],
            )
        return Localization(
            count=raw["count"].astype(np.int64),
            count_confidence=fit.count_map(raw["count_share"]),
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
        from simplehands.localize.model_file import digest_array

        fit = self._fitted
        settings = {
            "format_version": FORMAT_VERSION,
            "settings": asdict(self.settings),
            "meta": self.meta,
        }
        arrays = {
            "features": fit.features,
            "counts": fit.counts,
            "classes": fit.classes,
            "poses": fit.poses,
            "representatives": fit.representatives,
            "count_map_x": fit.count_map.x,
            "count_map_y": fit.count_map.y,
            "accept_map_x": fit.accept_map.x,
            "accept_map_y": fit.accept_map.y,
            "load_unit": np.array([fit.load_unit]),
            "settings_json": np.frombuffer(json.dumps(settings).encode(), dtype=np.uint8),
        }
        arrays = {k: np.ascontiguousarray(v) for k, v in arrays.items()}
        final = Path(path)
        with atomic_path(final) as tmp, open(tmp, "wb") as fh:
            np.savez_compressed(fh, digest=digest_array(arrays), **arrays)
        return final

    @classmethod
    def load(cls, path: str | Path, symmetry_from_meta: Any) -> Localizer:
        """Load a saved model; ``symmetry_from_meta(meta)`` rebuilds the symmetry group.

        Raises
        ------
        SimpleHandsError
            One line naming the file and the fault, for a file that is not an intact
            model of this format (see :func:`~simplehands.localize.model_file.read_model_file`).
        """
        from simplehands.localize.model_file import read_model_file

        p = Path(path)
        arrays, doc = read_model_file(p)
        if doc.get("format_version") != FORMAT_VERSION:
            raise SimpleHandsError(
                f"model={str(p)!r} has format {doc.get('format_version')!r}, expected "
                f"{FORMAT_VERSION} (refit it with 'localize fit')"
            )
        meta = doc["meta"]
        try:
            settings = LocalizerSettings(**doc["settings"])
            symmetry = symmetry_from_meta(meta)
        except (TypeError, KeyError, ValueError) as exc:
            lines = str(exc).strip().splitlines()
            raise SimpleHandsError(
                f"model={str(p)!r} is not a valid simplehands model: bad settings or meta "
                f"({lines[0] if lines else type(exc).__name__})"
            ) from None
        model = cls(settings, symmetry, meta)
        X = arrays["features"].astype(np.float64)
        counts = arrays["counts"].astype(np.int64)
        classes = arrays["classes"].astype(np.int64)
        poses = arrays["poses"].astype(np.float64)
        model._fit = _Fitted(
            features=X,
            counts=counts,
            classes=classes,
            poses=poses,
            canonical=canonical_quats(poses, model.symmetry),
            representatives=arrays["representatives"].astype(np.float64),
            count_map=ConfidenceMap(arrays["count_map_x"], arrays["count_map_y"]),
            accept_map=ConfidenceMap(arrays["accept_map_x"], arrays["accept_map_y"]),
            trees=model._trees(X, counts, classes, np.arange(X.shape[0])),
            load_unit=float(arrays["load_unit"][0]),
        )
        return model


def _scale_load(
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


def _check_features(features: ArrayLike, n_features: int | None = None) -> NDArray[np.float64]:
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


#: A pose within this many tolerance units of a classified training pose is in that
#: pose's class (``assign_classes``), the truth that evaluation scores against.
TRUTH_RADIUS = 2.0


def assign_classes(
    model: Localizer, poses: ArrayLike, *, radius: float = TRUTH_RADIUS
) -> NDArray[np.int64]:
    """True pose class of poses (n, 7) by the nearest training pose (modulo symmetry).

    A pose farther than ``radius`` tolerance units (see :mod:`classes`) from every
    classified training pose is "not a recognized pose" (-1); NaN rows give -1.
    """
    fit = model._fitted
    s = model.settings
    known = fit.single[fit.classes[fit.single] >= 0]
    return _nearest_class(
        fit.poses[known],
        fit.classes[known],
        np.asarray(poses, dtype=np.float64).reshape(-1, 7),
        model.symmetry,
        s.position_tol,
        s.angle_tol,
        radius,
    )


def _nearest_class(
    known_poses: NDArray[np.float64],
    known_labels: NDArray[np.int64],
    poses: NDArray[np.float64],
    symmetry: Any,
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
    kw = {"position_tol": position_tol, "angle_tol": angle_tol}
    tree = cKDTree(pose_features(known_poses, symmetry, **kw))
    dist, idx = tree.query(pose_features(poses[ok], symmetry, **kw), k=1)
    out[ok] = np.where(dist <= radius, known_labels[idx], -1)
    return out
