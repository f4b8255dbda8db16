"""The hyperparameters of a :class:`~simplehands.localize.Localizer` and its answers.

:class:`LocalizerSettings` is the validated, frozen form of the localizer's keyword
hyperparameters (what a model file stores, and what the CLI builds from its options);
:class:`Localization` holds the predictions for a batch of grasps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import NDArray

from simplehands.errors import Rule, check_fields, checked

#: Count classes: 0, 1, and 2 meaning "two or more".
COUNT_CLASSES = (0, 1, 2)

_SHARE = Rule("number", 0.0, 1.0)
_TOLERANCE = Rule("number", 0.0, low_open=True)


@dataclass(frozen=True, slots=True)
class LocalizerSettings:
    """Hyperparameters of a :class:`~simplehands.localize.Localizer`, validated.

    The fields are the localizer's keyword hyperparameters, with the same names,
    defaults and meaning (documented there); each bounded one carries its
    :class:`~simplehands.errors.Rule`, checked on construction, so a bad value is one
    :class:`~simplehands.errors.ParameterError` naming it. A model file stores them
    as this dict.
    """

    n_neighbors: int = checked(Rule("int", 1), 15, help="Neighbours that vote.")
    threshold: float = checked(
        _SHARE, 0.9, help="Accept when the calibrated confidence is at least this."
    )
    ambiguity_share: float = checked(_SHARE, 0.25)
    use_actuator: bool = True
    use_load: bool = checked(
        None, False, help="Read the wrist load (N, dynamic tables) as a feature too."
    )
    position_tol: float = checked(_TOLERANCE, 0.003, help="Pose-class tolerance on position")
    angle_tol: float = checked(
        _TOLERANCE, math.radians(10.0), help="Pose-class tolerance on orientation"
    )
    min_class_size: int = checked(
        Rule("int", 1), 5, help="Smallest pose class, in single-object grasps."
    )
    calibration_folds: int = checked(Rule("int", 2), 5)
    seed: int = 0

    def __post_init__(self) -> None:
        check_fields(self)


#: The hyperparameter names, in the order of :class:`LocalizerSettings`.
SETTINGS_FIELDS = tuple(f.name for f in fields(LocalizerSettings))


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
