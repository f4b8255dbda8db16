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
