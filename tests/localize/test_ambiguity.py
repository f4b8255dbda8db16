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
    return Localizer.from_settings(s, make_object("box").symmetry).fit(
        np.array(X), counts, np.array(poses)
    )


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
    assert model.pose_classes_[pair["example"]] in (a, b)


def test_separated_classes_have_no_overlap() -> None:
    model = _model([[0.3, 0.3, 0.3], [0.8, 0.8, 0.8], [1.3, 1.3, 1.3]])
    assert model.n_classes == 3
    assert class_overlaps(model) == [] and flagged_classes(model) == set()


def test_a_class_smaller_than_the_neighbour_count_is_not_flagged() -> None:
    """The issue's bug: a 4-grasp class far from a 40-grasp class read 100 % overlap
    with 15 neighbours. Neighbourhoods bounded by the class size find none."""
    from simplehands.localize.ambiguity import label_overlaps

    rng = np.random.default_rng(0)
    x = np.concatenate([rng.normal(0.0, 0.01, (40, 3)), rng.normal(1.0, 0.01, (4, 3))])
    labels = np.array([0] * 40 + [1] * 4)
    assert label_overlaps(x, labels, n_neighbors=15, share=0.25) == []
    # Mixed readings still overlap, whatever the class sizes.
    y = np.concatenate([x[:40], rng.normal(0.0, 0.01, (4, 3))])
    (pair,) = label_overlaps(y, labels, n_neighbors=15, share=0.25)
    assert pair["flagged"] and pair["overlap_ba"] > 0.5


def test_a_continuous_table_is_clustered_in_pose_space_first() -> None:
    from simplehands.localize.ambiguity import table_overlaps

    rng = np.random.default_rng(1)
    n = 30
    # Two pose clusters, each a continuum of small pose changes (no discrete classes);
    # cluster 0 and 1 read the same encoders, so they must be found ambiguous.
    q0 = quat_from_axis_angle(np.array([0.0, 0.0, 1.0]), 0.0)
    q1 = quat_from_axis_angle(np.array([1.0, 0.0, 0.0]), np.pi)
    poses = np.array(
        [[*rng.uniform(-0.002, 0.002, 2), 0.05, *q0] for _ in range(n)]
        + [[*rng.uniform(-0.002, 0.002, 2), 0.05, *q1] for _ in range(n)]
    )
    feats = rng.normal(0.3, 0.01, (2 * n, 7))
    labels, pairs = table_overlaps(
        feats,
        poses,
        n_neighbors=9,
        share=0.25,
        position_tol=0.003,
        angle_tol=0.2,
        min_cluster_size=5,
    )
    assert len(set(labels[labels >= 0].tolist())) == 2
    assert pairs and pairs[0]["flagged"]
    feats[n:] += 1.0  # now the two clusters read apart
    _, pairs = table_overlaps(
        feats,
        poses,
        n_neighbors=9,
        share=0.25,
        position_tol=0.003,
        angle_tol=0.2,
        min_cluster_size=5,
    )
    assert pairs == []
