"""The bin session: one bin across attempts, parts taken out, divergence as a status."""

from __future__ import annotations

import numpy as np
import pytest

from simplehands.errors import ParameterError
from simplehands.geometry.catalog import parse_object_counts
from simplehands.hands.simple_hand import SimpleHandSpec
from simplehands.sim.episode import EpisodeSpec
from simplehands.sim.scene import SceneSpec
from simplehands.sim.session import BinSession

SCENE = SceneSpec(kind="bin", objects=parse_object_counts("cylinder:3"))


def test_attempts_carry_the_bin_over_and_report_their_time() -> None:
    s = BinSession(SimpleHandSpec(), SCENE)
    rng = np.random.default_rng(3)
    assert s.fill(rng=rng)
    a = s.attempt((1.0, -1.0), rng=rng)  # far outside: clipped to where the hand fits
    assert a.xy == (s.reach_limit, -s.reach_limit)
    assert a.status in ("ok", "timeout")
    assert a.encoders.shape == (3,) and a.features.shape == (4,)
    assert a.held.shape == (3,) and a.object_poses.shape == (3, 7)
    assert a.sim_time > 0 and a.steps > 0
    t = s.physics.time
    back = s.put_back()
    assert back == pytest.approx(s.physics.time - t)
    assert s.remaining == 3
    b = s.attempt((0.0, 0.0), shake=True, rng=rng)
    # The shake alone takes a simulated second (sim.prep.shake_bin).
    assert b.sim_time > a.sim_time


def test_taking_a_held_part_removes_it_for_good() -> None:
    s = BinSession(SimpleHandSpec(), SCENE)
    rng = np.random.default_rng(0)
    s.fill(rng=rng)
    a = s.attempt((0.0, 0.0), rng=rng)
    # Pretend object 1 was held: taking it leaves two parts, and it is never held again.
    faked = type(a)(
        a.encoders, a.actuator, np.array([False, True, False]), a.object_poses,
        a.status, a.detail, a.xy, a.sim_time, a.steps,
    )  # fmt: skip
    s.take(faked)
    assert s.remaining == 2 and s.removed == [1]
    assert bool(s.physics.removed[1])
    assert not s.attempt((0.0, 0.0), rng=rng).held[1]


def test_divergence_is_a_status_never_an_exception() -> None:
    # An impossible penetration tolerance makes the first resting contact "diverge".
    s = BinSession(SimpleHandSpec(), SCENE, episode=EpisodeSpec(penetration_tol=1e-9))
    rng = np.random.default_rng(0)
    s.fill(rng=rng)
    a = s.attempt((0.0, 0.0), rng=rng)
    assert a.status == "diverged" and s.broken
    assert np.all(np.isnan(a.encoders)) and not a.held.any()
    assert s.put_back() == 0.0


def test_only_bins() -> None:
    table = SceneSpec(kind="table", objects=parse_object_counts("cylinder"))
    with pytest.raises(ParameterError):
        BinSession(SimpleHandSpec(), table)


def test_a_grasp_given_up_before_the_withdraw_is_made_again_where_asked() -> None:
    s = BinSession(SimpleHandSpec(), SCENE)
    rng = np.random.default_rng(3)
    assert s.fill(rng=rng)
    lim = s.reach_limit
    seen: list[np.ndarray] = []

    def again(enc: np.ndarray) -> tuple[float, float] | None:
        seen.append(np.array(enc))
        return (0.5 * lim, 1.0) if len(seen) == 1 else None  # once; y clipped

    a = s.attempt((0.0, 0.0), rng=rng, regrasp=again, max_regrasps=3)
    assert a.closes == 2 and len(seen) == 2
    # The attempt ends where the second grasp was made, and reports its close.
    assert a.xy == (0.5 * lim, lim)
    assert np.array_equal(a.closed_encoders, seen[-1])
    assert a.closed_encoders.shape == (3,) and np.all(np.isfinite(a.closed_encoders))
    # The given-up grasp's reopen and second reach take simulated time.
    s.put_back()
    b = s.attempt((0.0, 0.0), rng=rng)
    assert b.closes == 1 and a.sim_time > b.sim_time


def test_regrasps_stop_at_the_limit() -> None:
    s = BinSession(SimpleHandSpec(), SCENE)
    rng = np.random.default_rng(4)
    s.fill(rng=rng)
    calls = []

    def always(enc: np.ndarray) -> tuple[float, float]:
        calls.append(1)
        return (0.0, 0.0)

    assert s.attempt((0.0, 0.0), rng=rng, regrasp=always, max_regrasps=2).closes == 3
    # The last close is never offered for a regrasp beyond the limit.
    assert len(calls) == 2
    s.put_back()
    assert s.attempt((0.0, 0.0), rng=rng, regrasp=always, max_regrasps=0).closes == 1
    assert len(calls) == 2
