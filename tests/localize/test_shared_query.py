"""predict's single shared neighbour query against a brute-force second method.

The localizer asks the count tree once and takes the class vote from the
single-object grasps among those neighbours, asking the class tree only where there
are too few (issue 5). Here every vote is recomputed from the full distance matrix,
with no tree, and must agree.
"""

from __future__ import annotations

import numpy as np
import pytest
from test_localizer import BOX, synthetic_table

from simplehands.localize.localizer import Localizer, LocalizerSettings
from simplehands.localize.poses import mean_pose
from simplehands.localize.trees import raw_predict

#: Vote shares are ratios of small integers computed the same way: equal to rounding.
SHARE_TOL = 1e-12
#: Pose means: same members, different summation order and eigensolver (the certified
#: power iteration against eigh, both within ~1e-12 of the true eigenvector).
POSE_TOL = 1e-10


def brute_force(model: Localizer, Q: np.ndarray) -> dict[str, np.ndarray]:
    """The localizer's raw votes from a full scan of the table (no KD-tree)."""
    X, counts, classes = model.features_, model.counts_, model.pose_classes_
    k = model.settings.n_neighbors
    d = np.linalg.norm(Q[:, None, :] - X[None, :, :], axis=2)
    nearest = np.argsort(d, axis=1)[:, : min(k, X.shape[0])]
    count_labels = np.unique(counts)
    votes = (counts[nearest][:, :, None] == count_labels).sum(axis=1)
    p = np.zeros((Q.shape[0], 3))
    p[:, count_labels] = (votes + 1.0 / count_labels.size) / (nearest.shape[1] + 1.0)
    count = np.argmax(p, axis=1)
    single = np.nonzero(counts == 1)[0]
    near_single = single[np.argsort(d[:, single], axis=1)[:, : min(k, single.size)]]
    labels = np.unique(classes[single])
    cvotes = (classes[near_single][:, :, None] == labels).sum(axis=1)
    pc = (cvotes + 1.0 / labels.size) / (near_single.shape[1] + 1.0)
    best = np.argmax(pc, axis=1)
    rows = np.arange(Q.shape[0])
    pose_class = np.where(count == 1, labels[best], -1)
    share = pc[rows, best]
    real = np.where(labels >= 0, pc, 0.0)
    real[rows, best] = 0.0
    pose = np.full((Q.shape[0], 7), np.nan)
    for i in np.nonzero(pose_class >= 0)[0]:
        members = near_single[i][classes[near_single[i]] == pose_class[i]]
        pose[i] = mean_pose(model.poses_[members], model.symmetry)
    return {
        "count": count,
        "count_share": p[rows, count],
        "pose_class": pose_class,
        "accept_raw": p[:, 1] * share * (pose_class >= 0),
        "second_share": real.max(axis=1),
        "pose": pose,
        "all_single": np.all(counts[nearest] == 1, axis=1),
    }


def _compare(model: Localizer, Q: np.ndarray) -> dict[str, np.ndarray]:
    raw = raw_predict(Q, model.trees)
    ref = brute_force(model, Q)
    np.testing.assert_array_equal(raw["count"], ref["count"])
    np.testing.assert_array_equal(raw["pose_class"], ref["pose_class"])
    np.testing.assert_allclose(raw["count_share"], ref["count_share"], atol=SHARE_TOL)
    np.testing.assert_allclose(raw["accept_raw"], ref["accept_raw"], atol=SHARE_TOL)
    # The runner-up share is only used where a class is predicted.
    has = ref["pose_class"] >= 0
    np.testing.assert_allclose(raw["second_share"][has], ref["second_share"][has], atol=SHARE_TOL)
    np.testing.assert_allclose(model.localize(Q).pose, ref["pose"], atol=POSE_TOL)
    return ref


def test_shared_query_and_fallback_match_a_full_scan() -> None:
    # Noisy encoders mix the outcomes: some one-object queries have all k nearest
    # grasps single (the shared query answers), others not (the class tree answers).
    rng = np.random.default_rng(20)
    enc, held, final, _ = synthetic_table(1500, rng=rng)
    enc = enc + 0.25 * rng.normal(size=enc.shape)
    model = Localizer.from_settings(
        LocalizerSettings(use_actuator=False, n_neighbors=9), BOX.symmetry
    )
    model.fit(enc, held, final)
    Q = enc[:400] + 0.05 * rng.normal(size=(400, 3))
    ref = _compare(model, Q)
    one = ref["count"] == 1
    assert 0.1 < ref["all_single"][one].mean() < 0.9  # both paths are exercised


def test_fewer_single_grasps_than_neighbours() -> None:
    # 6 single-object grasps (one pose) on a line, interleaved with 4 empty and double
    # grasps, plus far empty ones; k = 10. A query on the line has all six among its
    # 10 nearest, mixed with the others: the class vote must pick out the six, in
    # distance order, from the count neighbours.
    rng = np.random.default_rng(21)
    _, _, final, truth = synthetic_table(400, rng=rng)
    x = np.concatenate([np.arange(0.0, 11.0, 2.0), [1.0, 3.0, 5.0, 7.0], 100.0 + np.arange(20)])
    enc = np.stack([x, np.zeros_like(x), np.zeros_like(x)], axis=1) * 0.01
    held = np.array([1] * 6 + [0, 2, 0, 2] + [0] * 20)
    poses = np.full((x.size, 7), np.nan)
    poses[:6] = final[truth == 0][:6]
    settings = LocalizerSettings(use_actuator=False, n_neighbors=10, min_class_size=1)
    model = Localizer.from_settings(settings, BOX.symmetry).fit(enc, held, poses)
    Q = np.zeros((100, 3))
    Q[:, 0] = 0.01 * rng.uniform(-2.0, 14.0, size=100)
    ref = _compare(model, Q)
    assert np.mean(ref["count"] == 1) > 0.5  # the taken-from-count-neighbours path


@pytest.mark.parametrize("n_query", [1, 700])
def test_batch_equals_one_by_one(n_query: int) -> None:
    # 700 is above knn.PARALLEL_BATCH, so the batch is queried on all cores.
    rng = np.random.default_rng(22)
    enc, held, final, _ = synthetic_table(1200, rng=rng)
    model = Localizer.from_settings(LocalizerSettings(use_actuator=False), BOX.symmetry).fit(
        enc, held, final
    )
    Q = enc[:n_query] + 0.03 * rng.normal(size=(n_query, 3))
    batch = model.localize(Q)
    for i in range(0, n_query, 50):
        one, row = model.localize(Q[i]).row(0), batch.row(i)
        pose_one, pose_row = one.pop("pose"), row.pop("pose")
        assert one == row
        # Large batches average poses by the certified power iteration, one grasp by
        # eigh: equal to POSE_TOL, not bit for bit.
        np.testing.assert_allclose(
            np.array(pose_one, dtype=float), np.array(pose_row, dtype=float), atol=POSE_TOL
        )


def test_count_confidence_is_calibrated_out_of_fold() -> None:
    # With k = 5 and overlapping outcomes, a count vote that includes the grasp
    # itself (an in-sample calibration) is overconfident: measured ECE 0.034-0.040 on
    # held-out tables. With both fold trees out of fold it was 0.003-0.006.
    from simplehands.localize.calibration import reliability_curve

    rng = np.random.default_rng(4)

    def noisy(n: int):  # type: ignore[no-untyped-def]
        enc, held, final, _ = synthetic_table(n, rng=rng)
        return enc + 0.25 * rng.normal(size=enc.shape), held, final

    enc, held, final = noisy(6000)
    model = Localizer.from_settings(
        LocalizerSettings(use_actuator=False, n_neighbors=5), BOX.symmetry
    )
    model.fit(enc, held, final)
    enc_t, held_t, _ = noisy(4000)
    pred = model.localize(enc_t)
    right = pred.count == np.minimum(held_t, 2)
    assert 0.8 < right.mean() < 0.97  # overlapping, not a trivial case
    assert reliability_curve(pred.count_confidence, right)["ece"][0] < 0.02
