"""Settled-bin snapshots: a grasp from a restored snapshot is the grasp it replaces."""

from __future__ import annotations

import numpy as np
import pytest

from simplehands.errors import ParameterError
from simplehands.geometry import parse_object_counts
from simplehands.hands.simple_hand import bin_hand
from simplehands.sim import BIN_FRICTION, SceneSpec, bin_episode
from simplehands.sim.session import Attempt, BinSession
from simplehands.sim.snapshot import bin_session, bin_snapshot, clear_snapshots

HAND = bin_hand()
EP = bin_episode()
SCENE = SceneSpec(kind="bin", objects=parse_object_counts("cylinder:4"), friction=BIN_FRICTION)


def _same(a: Attempt, b: Attempt) -> bool:
    return (
        np.array_equal(a.encoders, b.encoders, equal_nan=True)
        and np.array_equal(a.object_poses, b.object_poses, equal_nan=True)
        and np.array_equal(a.held, b.held)
        and (a.status, a.steps, a.sim_time, a.wrist_load)
        == (b.status, b.steps, b.sim_time, b.wrist_load)
    )


@pytest.mark.parametrize(("shake", "sweep"), [(False, False), (True, True)])
def test_a_grasp_from_a_snapshot_is_bit_identical_to_the_grasp_run_straight_on(
    shake: bool, sweep: bool
) -> None:
    clear_snapshots()
    xy = (-0.01, 0.015)
    direct = BinSession(HAND, SCENE, episode=EP)
    assert direct.fill(rng=np.random.default_rng(11))
    assert direct.prepare(shake=shake, sweep=sweep) == (True, "")
    prep_steps = direct.runner.steps
    a = direct.attempt(xy, rng=np.random.default_rng(5))

    snap = bin_snapshot(HAND, SCENE, EP, bin_seed=11, shake=shake, sweep=sweep)
    assert snap.ok and snap.steps == prep_steps
    assert not snap.state.flags.writeable
    session = bin_session(HAND, SCENE, EP)
    session.restore(snap)
    b = session.attempt(xy, rng=np.random.default_rng(5))
    assert _same(a, b)
    # Restored again after a grasp: nothing of that grasp carries over.
    session.restore(snap)
    assert _same(a, session.attempt(xy, rng=np.random.default_rng(5)))


def test_snapshots_are_cached_and_a_prepared_one_reuses_the_drop() -> None:
    clear_snapshots()
    drop = bin_snapshot(HAND, SCENE, EP, bin_seed=3)
    swept = bin_snapshot(HAND, SCENE, EP, bin_seed=3, sweep=True)
    assert bin_snapshot(HAND, SCENE, EP, bin_seed=3) is drop
    assert swept.steps > drop.steps and swept.sim_time > drop.sim_time
    other = bin_snapshot(HAND, SCENE, EP, bin_seed=4)
    assert not np.array_equal(other.state, drop.state)


def test_bad_snapshot_requests_name_the_parameter() -> None:
    with pytest.raises(ParameterError, match="bin_seed"):
        bin_snapshot(HAND, SCENE, EP, bin_seed=-1)
    table = SceneSpec(kind="table", objects=parse_object_counts("cylinder"))
    with pytest.raises(ParameterError, match="scene"):
        bin_snapshot(HAND, table, EP, bin_seed=1)
