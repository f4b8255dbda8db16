"""The quasi-static detector's logic, without MuJoCo."""

from __future__ import annotations

import pytest

from simplehands.errors import ParameterError
from simplehands.sim.settle import SettleCriteria, SettleDetector


def test_settles_only_after_the_dwell() -> None:
    c = SettleCriteria(joint_speed=0.1, linear_speed=0.01, dwell=0.1, timeout=1.0)
    det = SettleDetector(c, start=0.0)
    assert not det.update(0.00, 0.05, 0.001)
    assert not det.update(0.06, 0.05, 0.001)
    assert det.update(0.10, 0.05, 0.001)


def test_motion_restarts_the_dwell_and_nothing_counts_before_start() -> None:
    c = SettleCriteria(joint_speed=0.1, linear_speed=0.01, dwell=0.1, timeout=1.0)
    det = SettleDetector(c, start=0.5)
    assert not det.update(0.2, 0.0, 0.0)  # before the window opens
    assert not det.update(0.5, 0.0, 0.0)
    assert not det.update(0.58, 0.0, 0.02)  # the object moved: restart
    assert not det.update(0.62, 0.0, 0.0)
    assert not det.update(0.70, 0.0, 0.0)
    assert det.update(0.72, 0.0, 0.0)
    assert not det.timed_out(1.5)
    assert det.timed_out(1.51)


def test_criteria_are_validated() -> None:
    with pytest.raises(ParameterError, match="dwell"):
        SettleCriteria(dwell=0.0)


def test_a_still_hand_ends_the_wait_after_the_hand_dwell() -> None:
    # A touching object keeps moving (e.g. a held part spinning in a still hand).
    c = SettleCriteria(joint_speed=0.1, linear_speed=0.01, dwell=0.1, timeout=1.0, hand_dwell=0.3)
    det = SettleDetector(c, start=0.0)
    times = [0.04 * k for k in range(8)]  # 0.00 ... 0.28: not yet 0.3 s of a still hand
    assert not any(det.update(t, 0.05, 0.5, 0.001) for t in times)
    assert det.update(0.32, 0.05, 0.5, 0.001)


def test_hand_motion_restarts_the_hand_dwell() -> None:
    c = SettleCriteria(joint_speed=0.1, linear_speed=0.01, dwell=0.1, timeout=1.0, hand_dwell=0.3)
    det = SettleDetector(c, start=0.0)
    assert not det.update(0.0, 0.05, 0.5, 0.001)
    assert not det.update(0.2, 0.05, 0.5, 0.001)
    assert not det.update(0.24, 0.2, 0.5, 0.001)  # a finger moved
    assert not det.update(0.28, 0.05, 0.5, 0.02)  # then the wrist
    assert not det.update(0.32, 0.05, 0.5, 0.001)
    assert not det.update(0.60, 0.05, 0.5, 0.001)
    assert det.update(0.62, 0.05, 0.5, 0.001)


def test_hand_dwell_above_the_timeout_waits_for_the_objects() -> None:
    c = SettleCriteria(joint_speed=0.1, linear_speed=0.01, dwell=0.1, timeout=1.0, hand_dwell=5.0)
    det = SettleDetector(c, start=0.0)
    assert not any(det.update(0.04 * k, 0.0, 0.5, 0.0) for k in range(26))
    assert det.timed_out(1.04)


def test_hand_dwell_is_validated() -> None:
    with pytest.raises(ParameterError, match="hand_dwell"):
        SettleCriteria(hand_dwell=0.0)
    with pytest.raises(
        ParameterError, match=r"hand_dwell=0\.05 is invalid: expected at least dwell=0\.12"
    ):
        SettleCriteria(dwell=0.12, hand_dwell=0.05)
