"""From finger encoders to (count held, pose class, pose), with calibrated confidence."""

from simplehands.localize.ambiguity import class_overlaps, flagged_classes
from simplehands.localize.classes import PoseClasses, find_pose_classes
from simplehands.localize.evaluate import evaluate
from simplehands.localize.from_table import fit_table, load_model
from simplehands.localize.knn import KDTreeClassifier
from simplehands.localize.localizer import (
    Localization,
    Localizer,
    LocalizerSettings,
    NotFittedLocalizerError,
)

__all__ = [
    "KDTreeClassifier",
    "Localization",
    "Localizer",
    "LocalizerSettings",
    "NotFittedLocalizerError",
    "PoseClasses",
    "class_overlaps",
    "evaluate",
    "find_pose_classes",
    "fit_table",
    "flagged_classes",
    "load_model",
]
