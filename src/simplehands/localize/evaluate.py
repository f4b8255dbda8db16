"""Scoring a localizer on a held-out grasp table (issue 5's metrics).

Every number is measured against the table's ground truth: the count held, and the
true pose class of each single-object grasp (:func:`assign_classes`). Pose errors
are modulo the object's symmetry.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pyarrow as pa
from numpy.typing import NDArray

from simplehands.geometry.poses import pose_error
from simplehands.localize.ambiguity import flagged_classes
from simplehands.localize.calibration import reliability_curve
from simplehands.localize.features import check_columns, perturb, table_features, table_poses
from simplehands.localize.localizer import Localizer, assign_classes
from simplehands.localize.poses import within_tolerance
from simplehands.localize.settings import Localization
from simplehands.tables.enums import Status

#: Thresholds of the accuracy-against-coverage curve.
CURVE_THRESHOLDS = tuple(float(t) for t in np.round(np.linspace(0.0, 0.99, 34), 3))


def evaluate(
    model: Localizer,
    table: pa.Table,
    *,
    threshold: float | None = None,
    noise: float = 0.0,
    resolution: float = 0.0,
    rng: np.random.Generator,
) -> dict[str, Any]:
    """Metrics of ``model`` on ``table`` (every row whose simulation did not diverge).

    Returns
    -------
    dict
        ``singulation_accuracy``, ``confusion`` (3x3, rows true 0/1/2+, columns
        predicted), ``pose_class_accuracy`` (single-object grasps whose true class is
        not flagged ambiguous), ``pose_class_accuracy_all``, ``accept_precision``
        (accepted grasps that are one object in the right class or within the class
        tolerances of the true pose), ``accept_precision_class`` (right class only),
        ``coverage``, ``pose_error_mm_p50``/``p90``, ``pose_error_deg_p50``/``p90``,
        ``curve`` (threshold, coverage, precision), ``reliability``, ``samples``.
    """
    check_columns(table)
    # Diverged rows have no readings; a settle timeout still leaves encoders to read.
    ok = np.asarray(table.column("status").to_pylist()) != Status.DIVERGED
    table = table.filter(pa.array(ok))
    X = table_features(
        table, use_actuator=model.settings.use_actuator, use_load=model.settings.use_load
    )
    # Encoder noise and quantization apply to the angles, not to the load (N).
    angles = X.shape[1] - (1 if model.settings.use_load else 0)
    X[:, :angles] = perturb(X[:, :angles], noise=noise, resolution=resolution, rng=rng)
    counts = np.minimum(np.asarray(table.column("n_held").to_pylist(), dtype=np.int64), 2)
    poses = table_poses(table)
    truth = np.where(counts == 1, assign_classes(model, poses), -1)
    pred = model.localize(X)
    thr = model.settings.threshold if threshold is None else float(threshold)
    accept = _accept(pred, thr)
    class_right = (counts == 1) & (truth >= 0) & (pred.pose_class == truth)
    # A grasp whose true pose lies just outside every training class (an unusual
    # settle) is still localized right when the estimate is within the class
    # tolerances of the truth; the strict class-only rate is reported too.
    s = model.settings
    close = (counts == 1) & within_tolerance(
        pred.pose, poses, model.group, s.position_tol, s.angle_tol
    )
    right = class_right | close

    confusion = np.zeros((3, 3), dtype=np.int64)
    np.add.at(confusion, (counts, pred.count), 1)
    flagged = flagged_classes(model)
    single = counts == 1
    clear = single & (truth >= 0) & ~np.isin(truth, list(flagged))
    err_mm, err_deg = _pose_errors(model, pred.pose, poses, accept & single)
    return {
        "samples": int(counts.size),
        "threshold": thr,
        "singulation_accuracy": _mean(pred.count == counts),
        "confusion": confusion.tolist(),
        "pose_class_accuracy": _mean(pred.pose_class[clear] == truth[clear]),
        "pose_class_accuracy_all": _mean(pred.pose_class[single] == truth[single]),
        "flagged_classes": sorted(int(c) for c in flagged),
        "accept_precision": _mean(right[accept]),
        "accept_precision_class": _mean(class_right[accept]),
        "coverage": _mean(accept),
        "false_accepts": int(np.sum(accept & ~right)),
        "pose_error_mm_p50": _pct(err_mm, 50),
        "pose_error_mm_p90": _pct(err_mm, 90),
        "pose_error_deg_p50": _pct(err_deg, 50),
        "pose_error_deg_p90": _pct(err_deg, 90),
        "curve": _curve(pred, right),
        "reliability": reliability_curve(pred.confidence, right),
    }


def _curve(pred: Localization, right: NDArray[np.bool_]) -> list[dict[str, Any]]:
    """Coverage and precision of the acceptances at every threshold of the curve."""
    curve = []
    for t in CURVE_THRESHOLDS:
        a = _accept(pred, t)
        curve.append(
            {
                "threshold": t,
                "coverage": float(a.mean()) if a.size else 0.0,
                "precision": float(right[a].mean()) if np.any(a) else None,
            }
        )
    return curve


def _accept(pred: Localization, threshold: float) -> NDArray[np.bool_]:
    return np.asarray(
        (pred.count == 1)
        & (pred.pose_class >= 0)
        & ~pred.ambiguous
        & (pred.confidence >= threshold)
    )


def _pose_errors(
    model: Localizer, est: NDArray[np.float64], true: NDArray[np.float64], sel: NDArray[np.bool_]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    sel = sel & np.all(np.isfinite(est), axis=1) & np.all(np.isfinite(true), axis=1)
    if not np.any(sel):
        return np.zeros(0), np.zeros(0)
    dist, ang = pose_error(est[sel], true[sel], model.group)
    return 1e3 * dist, np.degrees(ang)


def _mean(x: NDArray[Any]) -> float | None:
    return float(np.mean(x)) if x.size else None


def _pct(x: NDArray[np.float64], q: float) -> float | None:
    return float(np.percentile(x, q)) if x.size else None
