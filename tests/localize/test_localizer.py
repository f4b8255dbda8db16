"""The localizer on synthetic grasp tables whose truth is known by construction."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from simplehands.errors import ParameterError
from simplehands.geometry.catalog import make_object
from simplehands.geometry.poses import pose_error
from simplehands.geometry.rotations import quat_from_axis_angle, quat_multiply
from simplehands.localize.classes import find_pose_classes
from simplehands.localize.localizer import Localizer, LocalizerSettings, assign_classes
from simplehands.localize.truth import out_of_fold

BOX = make_object("box")


def synthetic_table(n: int, *, rng: np.random.Generator, overlap: bool = False):  # type: ignore[no-untyped-def]
    """Grasps of a box: 0 held, 2 held, or 1 held in one of three stable poses.

    Each outcome has its own encoder signature plus noise; with ``overlap`` classes 1
    and 2 share the same signature, so they cannot be told apart from the encoders.
    """
    signatures = {
        "empty": [1.4, 1.4, 1.4],
        "two": [0.5, 0.6, 0.5],
        0: [0.9, 0.9, 0.9],
        1: [0.8, 1.1, 0.9],
        2: [0.8, 1.1, 0.9] if overlap else [1.1, 0.8, 0.9],
    }
    poses = {
        0: np.array([0.0, 0.0, 0.01, 1.0, 0.0, 0.0, 0.0]),
        1: np.array([0.004, 0.0, 0.015, *quat_from_axis_angle([1.0, 0, 0], np.pi / 2)]),
        2: np.array([0.0, 0.004, 0.02, *quat_from_axis_angle([0, 1.0, 0], np.pi / 2)]),
    }
    kinds = rng.choice(["empty", "two", 0, 1, 2], size=n, p=[0.15, 0.15, 0.3, 0.2, 0.2])
    enc = np.zeros((n, 3))
    held = np.zeros(n, dtype=int)
    final = np.full((n, 7), np.nan)
    truth = np.full(n, -1)
    for i, kind in enumerate(kinds):
        key = kind if kind in ("empty", "two") else int(kind)
        enc[i] = np.asarray(signatures[key]) + 0.01 * rng.normal(size=3)
        if key == "empty":
            continue
        if key == "two":
            held[i] = 2
            continue
        held[i] = 1
        truth[i] = key
        jitter = quat_from_axis_angle(rng.normal(size=3), 0.02 * rng.uniform())
        q = quat_multiply(poses[key][3:], jitter)
        final[i] = np.concatenate([poses[key][:3] + 0.0005 * rng.normal(size=3), q])
    return enc, held, final, truth


def test_pose_classes_are_found_modulo_symmetry() -> None:
    rng = np.random.default_rng(0)
    _, held, final, truth = synthetic_table(600, rng=rng)
    single = held == 1
    # Replace half the orientations by a symmetric equivalent (a box half-turn):
    # the classes must not change.
    flip = quat_from_axis_angle([0, 0, 1.0], np.pi)
    final_sym = final.copy()
    final_sym[single & (np.arange(600) % 2 == 0), 3:] = quat_multiply(
        final[single & (np.arange(600) % 2 == 0), 3:], flip
    )
    found = find_pose_classes(final_sym[single], BOX.symmetry)
    assert found.n_classes == 3
    # Each found class is one true class.
    for c in range(3):
        assert len(set(truth[single][found.labels == c])) == 1


def test_localizer_accuracy_calibration_and_round_trip(tmp_path: Path) -> None:
    rng = np.random.default_rng(1)
    enc, held, final, _ = synthetic_table(3000, rng=rng)
    model = Localizer.from_settings(LocalizerSettings(use_actuator=False), BOX.symmetry).fit(
        enc, held, final
    )
    assert model.n_classes == 3
    enc_t, held_t, final_t, _ = synthetic_table(1000, rng=rng)
    pred = model.localize(enc_t)
    assert np.mean(pred.count == np.minimum(held_t, 2)) > 0.99
    accepted = pred.accept
    assert accepted.mean() > 0.5
    # Accepted predictions are right: one object, and the pose within tolerance.
    assert np.all(held_t[accepted] == 1)
    dist, ang = pose_error(pred.pose[accepted], final_t[accepted], BOX.symmetry)
    assert np.percentile(dist, 95) < 0.003 and np.percentile(ang, 95) < np.radians(5)
    saved = model.save(tmp_path / "model.npz")
    again = Localizer.load(saved, lambda meta: BOX.symmetry).localize(enc_t)
    np.testing.assert_array_equal(again.accept, pred.accept)
    np.testing.assert_allclose(again.confidence, pred.confidence)


def test_overlapping_classes_are_flagged_not_guessed() -> None:
    rng = np.random.default_rng(2)
    enc, held, final, _ = synthetic_table(3000, rng=rng, overlap=True)
    model = Localizer.from_settings(LocalizerSettings(use_actuator=False), BOX.symmetry).fit(
        enc, held, final
    )
    enc_t, _, _, truth_t = synthetic_table(1000, rng=rng, overlap=True)
    pred = model.localize(enc_t)
    shared = (truth_t == 1) | (truth_t == 2)
    assert pred.ambiguous[shared].mean() > 0.9
    assert not np.any(pred.accept[shared])
    assert pred.accept[truth_t == 0].mean() > 0.9


def test_bad_queries() -> None:
    rng = np.random.default_rng(3)
    enc, held, final, _ = synthetic_table(300, rng=rng)
    model = Localizer.from_settings(LocalizerSettings(use_actuator=False), BOX.symmetry).fit(
        enc, held, final
    )
    with pytest.raises(ParameterError, match="encoders"):
        model.localize([0.1, 0.2])
    with pytest.raises(ParameterError, match="NaN"):
        model.localize([0.1, np.nan, 0.3])


def test_subsampled_clustering_gives_the_same_classes() -> None:
    rng = np.random.default_rng(5)
    _, held, final, _ = synthetic_table(2000, rng=rng)
    single = held == 1
    full = find_pose_classes(final[single], BOX.symmetry)
    sub = find_pose_classes(final[single], BOX.symmetry, max_cluster=300)
    assert sub.n_classes == full.n_classes == 3
    # Same partition (labels are numbered by size, which may reorder equal classes).
    pairs = set(zip(full.labels.tolist(), sub.labels.tolist(), strict=True))
    assert len(pairs) == 3


def test_vectorized_pose_means_equal_the_loop() -> None:
    from simplehands.localize.poses import canonical_quats, mean_class_poses, mean_pose

    rng = np.random.default_rng(8)
    _, held, final, truth = synthetic_table(500, rng=rng)
    single = np.nonzero(held == 1)[0]
    poses, classes = final[single], truth[single]
    neighbours = rng.integers(0, single.size, size=(40, 9))
    predicted = rng.integers(-1, 3, size=40)
    got = mean_class_poses(
        poses[:, :3], canonical_quats(poses, BOX.symmetry), classes, neighbours, predicted
    )
    for i in range(40):
        members = neighbours[i][classes[neighbours[i]] == predicted[i]]
        expected = (
            mean_pose(poses[members], BOX.symmetry) if predicted[i] >= 0 else np.full(7, np.nan)
        )
        np.testing.assert_allclose(got[i], expected, atol=1e-12)


def test_confidence_is_calibrated_on_a_held_out_table() -> None:
    # Noisy encoders make classes 1 and 2 partly overlap, so confidences spread over
    # (0, 1); on a table the model never saw, grasps of confidence p must be right a
    # fraction ~p of the time (the reliability curve).
    from simplehands.localize.calibration import reliability_curve
    from simplehands.localize.localizer import assign_classes

    rng = np.random.default_rng(9)

    def noisy(n: int):  # type: ignore[no-untyped-def]
        enc, held, final, truth = synthetic_table(n, rng=rng)
        return enc + 0.06 * rng.normal(size=enc.shape), held, final, truth

    enc, held, final, _ = noisy(6000)
    model = Localizer.from_settings(
        LocalizerSettings(use_actuator=False, n_neighbors=25), BOX.symmetry
    )
    model.fit(enc, held, final)
    enc_t, held_t, final_t, _ = noisy(4000)
    pred = model.localize(enc_t)
    truth = np.where(held_t == 1, assign_classes(model, final_t), -1)
    right = (held_t == 1) & (pred.pose_class == truth) & (truth >= 0)
    assert 0.2 < pred.confidence.mean() < 0.95  # not a trivial, all-certain case
    curve = reliability_curve(pred.confidence, right)
    assert curve["ece"][0] < 0.05


def test_calibration_scores_what_evaluation_scores() -> None:
    """The acceptance confidence is calibrated on what evaluation scores as right: one
    object held and its true class predicted, the true class being the one
    ``assign_classes`` names (a pose clustering left out takes the class of the
    nearest clustered pose within TRUTH_RADIUS tolerance units). Poses 0.8 units off
    in position and angle (1.13 units: outside DBSCAN's unit ball, a noise point)
    and 1.5 units off in position are read as the core's class and are right; one
    2.5 units off is of no class and wrong."""
    s = LocalizerSettings(n_neighbors=7, use_actuator=False, min_class_size=5)
    sym = make_object("box").symmetry
    rng = np.random.default_rng(4)
    n_core = 40
    poses = np.zeros((n_core + 3, 7))
    poses[:, 3] = 1.0
    poses[:n_core, :3] = 1e-5 * rng.normal(size=(n_core, 3))
    poses[n_core, :3] = (0.8 * s.position_tol, 0.0, 0.0)
    poses[n_core, 3:] = quat_from_axis_angle(np.array([0.0, 0.0, 1.0]), 0.8 * s.angle_tol)
    poses[n_core + 1, :3] = (1.5 * s.position_tol, 0.0, 0.0)
    poses[n_core + 2, :3] = (2.5 * s.position_tol, 0.0, 0.0)
    # The same encoder readings for all: the outliers are read as the core's class.
    X = 0.5 + 1e-4 * rng.normal(size=(n_core + 3, 3))
    model = Localizer.from_settings(s, sym).fit(X, np.ones(n_core + 3, dtype=np.int64), poses)
    assert np.all(model.pose_classes_[n_core:] == -1)  # noise points of the clustering
    assert assign_classes(model, poses[n_core:]).tolist() == [0, 0, -1]
    _, _, raw_a, ok_a = out_of_fold(
        X, model.counts_, model.pose_classes_, poses, model._canonical, model.group, model.settings
    )
    assert np.all(raw_a > 0)  # every row is read as one object of the core class
    assert ok_a.tolist() == [True] * (n_core + 2) + [False]


def test_the_wrist_load_tells_a_stacked_pair_from_one_part() -> None:
    """A second part stacked inside the hand touches no finger: singles and pairs give
    the same encoder readings (drawn from one distribution here), and only the load
    (about m g per part) tells them apart. Without it the count of those grasps is a
    coin toss; with it every one is counted right."""
    rng = np.random.default_rng(5)
    n = 300
    counts = rng.integers(0, 3, size=n)
    enc = np.where(counts[:, None] == 0, 1.5, 0.6) + 0.05 * rng.normal(size=(n, 3))
    weight = 0.27  # N, a 27 g part
    load = counts * weight + 0.005 * rng.normal(size=n)
    poses = np.zeros((n, 7))
    poses[:, 3] = 1.0
    sym = make_object("box").symmetry
    plain = Localizer.from_settings(LocalizerSettings(use_actuator=False), sym).fit(
        enc, counts, poses
    )
    loaded = Localizer.from_settings(LocalizerSettings(use_actuator=False, use_load=True), sym).fit(
        np.column_stack([enc, load]), counts, poses
    )
    assert loaded.load_unit_ == pytest.approx(weight, rel=0.05)
    test_counts = np.repeat([1, 2], 100)
    t_enc = 0.6 + 0.05 * rng.normal(size=(200, 3))
    t_load = test_counts * weight + 0.005 * rng.normal(size=200)
    acc_plain = np.mean(plain.localize(t_enc).count == test_counts)
    acc_load = np.mean(loaded.localize(np.column_stack([t_enc, t_load])).count == test_counts)
    assert acc_load == 1.0
    assert 0.3 < acc_plain < 0.7  # chance between one and two


def test_load_unit_survives_a_round_trip(tmp_path: Path) -> None:
    rng = np.random.default_rng(6)
    counts = np.array([0, 1, 1, 2] * 20)
    X = np.column_stack([rng.normal(size=(80, 3)), 0.3 * counts + 0.01 * rng.normal(size=80)])
    poses = np.zeros((80, 7))
    poses[:, 3] = 1.0
    sym = make_object("box").symmetry
    model = Localizer.from_settings(LocalizerSettings(use_actuator=False, use_load=True), sym).fit(
        X, counts, poses
    )
    model.save(tmp_path / "m.npz")
    again = Localizer.load(tmp_path / "m.npz", lambda meta: sym)
    assert again.load_unit_ == model.load_unit_
    assert np.array_equal(again.localize(X).count, model.localize(X).count)


@pytest.mark.parametrize("use_load", [False, True])
def test_a_table_with_no_single_grasp_gives_a_model_that_never_accepts(use_load: bool) -> None:
    """A small bin table can hold no single-object grasp (on another CPU, another
    trajectory): the fit is still a valid model, with a warning, and accepts nothing."""
    from simplehands.errors import SimpleHandsWarning

    rng = np.random.default_rng(7)
    enc, held, final, _ = synthetic_table(120, rng=rng)
    keep = held != 1
    enc, held, final = enc[keep], held[keep], final[keep]
    if use_load:
        enc = np.column_stack([enc, 0.27 * held])  # N: the weight held
    model = Localizer.from_settings(
        LocalizerSettings(use_actuator=False, use_load=use_load), BOX.symmetry
    )
    with pytest.warns(SimpleHandsWarning, match="no single-object grasp"):
        model.fit(enc, held, final)
    test_enc, test_held, _, _ = synthetic_table(200, rng=rng)
    if use_load:
        test_enc = np.column_stack([test_enc, 0.27 * test_held])
    pred = model.localize(test_enc)
    assert not np.any(pred.accept)
    assert np.all(pred.pose_class == -1)
    # The count is still learned: empty and two-part grasps are told apart.
    assert np.mean(pred.count[test_held == 0] == 0) > 0.9
