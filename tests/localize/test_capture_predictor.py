"""The capture predictor: P(one part held) from the encoders when the close settled."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from simplehands.errors import ParameterError, SimpleHandsError
from simplehands.localize.capture import CapturePredictor, capture_features
from simplehands.tables.schema import rows_to_table


def _synthetic(n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Five readings in [0.2, 1.0] rad; one part held iff the mean reading is below 0.6
    (fingers stopped early on a part), the rule the predictor has to learn."""
    x = rng.uniform(0.2, 1.0, size=(n, 5))
    return x, x.mean(axis=1) < 0.6


def test_features_forget_which_finger_read_what() -> None:
    x = np.array([0.5, 0.1, 0.3, 0.9, 0.2])
    f = capture_features(x)
    assert np.all(np.diff(f) >= 0) and sorted(x) == list(f)
    for perm in itertools.islice(itertools.permutations(range(5)), 0, 120, 7):
        assert np.array_equal(capture_features(x[list(perm)]), f)
    assert capture_features(np.stack([x, x[::-1]])).shape == (2, 5)


def test_it_learns_a_capture_rule_and_is_order_invariant() -> None:
    rng = np.random.default_rng(0)
    x, y = _synthetic(3000, rng)
    cp = CapturePredictor.fit(x, y)
    assert cp.n_samples == 3000 and cp.base_rate == pytest.approx(y.mean())
    xt, yt = _synthetic(1000, np.random.default_rng(1))
    p = cp.p_one(xt)
    assert p.shape == (1000,) and np.all((p >= 0) & (p <= 1))
    # Far from the boundary (mean reading 0.1 rad away) the rule is learnt exactly.
    far = np.abs(xt.mean(axis=1) - 0.6) > 0.1
    assert np.array_equal(p[far] >= 0.5, yt[far])
    # Shuffling the fingers of every reading changes nothing.
    shuffled = np.array([rng.permutation(r) for r in xt])
    assert np.array_equal(cp.p_one(shuffled), p)
    # One reading or many give the same numbers; an unread (NaN) grasp gets 0.
    assert cp.p_one(xt[3])[0] == p[3]
    nan = xt[:2].copy()
    nan[0, 2] = np.nan
    assert cp.p_one(nan)[0] == 0.0 and cp.p_one(nan)[1] == p[1]


def test_small_and_one_sided_training_sets() -> None:
    rng = np.random.default_rng(2)
    x, y = _synthetic(6, rng)
    y[:3], y[3:] = True, False
    # Fewer grasps than neighbours: all of them vote.
    assert CapturePredictor.fit(x, y).p_one(x[0])[0] == pytest.approx(0.5)
    # Every grasp ended alike: that outcome everywhere.
    always = CapturePredictor.fit(x, np.ones(6, bool))
    assert always.model is None and always.p_one(x)[0] == 1.0
    never = CapturePredictor.fit(x, np.zeros(6, bool))
    assert never.p_one(x).max() == 0.0
    with pytest.raises(SimpleHandsError, match="no grasps"):
        CapturePredictor.fit(np.zeros((0, 5)), np.zeros(0, bool))
    with pytest.raises(SimpleHandsError, match="do not match"):
        CapturePredictor.fit(x, y[:4])
    with pytest.raises(ParameterError, match="n_neighbors"):
        CapturePredictor.fit(x, y, n_neighbors=0)


def _table(rows: list[dict[str, object]]):  # type: ignore[no-untyped-def]
    return rows_to_table(rows, {})


def test_from_table_keeps_the_preparation_asked_for_and_skips_diverged_rows() -> None:
    rng = np.random.default_rng(4)
    x, y = _synthetic(400, rng)
    rows = []
    for i, (r, one) in enumerate(zip(x, y, strict=True)):
        prep = "shake+sweep" if i % 2 else "none"
        # Grasps after no preparation follow the opposite rule: mixing them in would
        # teach the predictor nothing.
        held = int(one) if prep == "shake+sweep" else int(not one)
        rows.append(
            {
                "sample_id": i,
                "preparation": prep,
                "closed_encoders": [float(v) for v in r],
                "n_held": held,
                "status": "diverged" if i % 10 == 1 else "ok",
            }
        )
    table = _table(rows)
    cp = CapturePredictor.from_table(table, preparation="shake+sweep")
    # Every second row is shake+sweep, one in five of those diverged.
    assert cp.n_samples == 160
    xt, yt = _synthetic(500, np.random.default_rng(5))
    far = np.abs(xt.mean(axis=1) - 0.6) > 0.1
    assert np.mean((cp.p_one(xt[far]) >= 0.5) == yt[far]) > 0.97
    mixed = CapturePredictor.from_table(table)
    assert mixed.n_samples == 360
    with pytest.raises(SimpleHandsError, match="after preparation 'sweep'"):
        CapturePredictor.from_table(table, preparation="sweep")
    with pytest.raises(SimpleHandsError, match="closed_encoders"):
        CapturePredictor.from_table(table.drop(["closed_encoders"]))
