"""Pose-class overlaps in encoder space (Fig. 12, right) on constructed tables."""

from __future__ import annotations

import numpy as np

from simplehands.geometry.catalog import make_object
from simplehands.geometry.rotations import quat_from_axis_angle
from simplehands.localize.ambiguity import class_overlaps, flagged_classes
from simplehands.localize.localizer import Localizer, LocalizerSettings


def _model(encoder_centres: list[list[float]], n: int = 60) -> Localizer:
    """Three pose classes (poses far apart), each read at its own encoder centre."""
    rng = np.random.default_rng(2)
    angles = (0.0, 1.0, 2.0)  # rad about z: three distinct classes of the box
    poses, X = [], []
    for c, (a, centre) in enumerate(zip(angles, encoder_centres, strict=True)):
        q = quat_from_axis_angle(np.array([0.0, 0.0, 1.0]), a)
        for _ in range(n):
            poses.append([0.01 * c, 0.0, 0.05, *q])
            X.append(np.asarray(centre) + 0.01 * rng.normal(size=3))
    s = LocalizerSettings(n_neighbors=9, use_actuator=False)
    counts = np.ones(len(X), dtype=np.int64)
    return Localizer(s, make_object("box").symmetry).fit(np.array(X), counts, np.array(poses))


def test_classes_read_alike_are_flagged_and_apart_are_not() -> None:
    # Classes 0 and 1 share one encoder centre; class 2 is far from both.
    model = _model([[0.5, 0.5, 0.5], [0.5, 0.5, 0.5], [1.2, 1.2, 1.2]])
    assert model.n_classes == 3
    pairs = class_overlaps(model)
    assert len(pairs) == 1
    (pair,) = pairs
    # Identical readings: almost every grasp of either class has the other among its
    # 9 neighbours in at least the ambiguity share (binomial, p = 1/2, 9 draws).
    assert pair["flagged"] and pair["overlap"] > 0.8
    a, b = pair["classes"]
    assert {a, b} == set(flagged_classes(model))
    assert model._fitted.classes[pair["example"]] in (a, b)


def test_separated_classes_have_no_overlap() -> None:
    model = _model([[0.3, 0.3, 0.3], [0.8, 0.8, 0.8], [1.3, 1.3, 1.3]])
    assert model.n_classes == 3
    assert class_overlaps(model) == [] and flagged_classes(model) == set()
