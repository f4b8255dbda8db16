"""The lean per-chunk reads (issue 14) give what the plain reads give."""

from __future__ import annotations

import math

import numpy as np

from simplehands.geometry import parse_object_counts
from simplehands.hands.simple_hand import bin_hand
from simplehands.sim import BIN_FRICTION, SceneSpec, bin_episode, physics_for
from simplehands.sim.episode import reach
from simplehands.sim.prep import drop_objects
from simplehands.sim.runner import Runner

SCENE = SceneSpec(kind="bin", objects=parse_object_counts("cylinder:6"), friction=BIN_FRICTION)


def _reference_speeds(x0: np.ndarray, x1: np.ndarray, h: int, dt: float) -> tuple[float, ...]:
    """The settle speeds as the episode computed them before the lean loop."""
    step = x1 - x0
    joint = float(np.abs(step[:h]).max(initial=0.0)) / dt
    r2 = np.fmax(step[h:] * step[h:], 0.0).reshape(-1, 3).sum(axis=1)
    return joint, math.sqrt(float(r2.max())) / dt, math.sqrt(float(r2[0])) / dt


def test_the_settle_probe_matches_the_nan_masked_samples_exactly() -> None:
    hand, ep = bin_hand(), bin_episode()
    ph = physics_for(hand, SCENE)
    runner = Runner(ph)
    drop_objects(runner, rng=np.random.default_rng(3), settle_time=0.4)
    reach(runner, ep, xy=(0.0, 0.0))  # the palm now presses on the pile
    ph.start_close()
    probe = ph.settle_probe()
    h, compared, touching = ph.n_hand_angles, 0, 0
    x0 = ph.settle_sample()
    for _ in range(30):
        runner.chunk()
        x1 = ph.settle_sample()
        touch, _ = ph.contacts()
        # NaN exactly where an object does not touch the hand.
        assert np.array_equal(np.isnan(x1[h + 3 :].reshape(-1, 3)).all(axis=1), ~touch)
        touching += int(touch.sum())
        got = probe.speeds(runner.chunk_time, math.inf)  # inf: always the full test
        assert got == _reference_speeds(x0, x1, h, runner.chunk_time)
        x0, compared = x1, compared + 1
    assert compared == 30 and touching > 0  # the objects' part of the test was used


def test_a_fast_joint_skips_the_object_speeds() -> None:
    ph = physics_for(bin_hand(), SCENE)
    runner = Runner(ph)
    probe = ph.settle_probe()
    ph.start_close()
    runner.chunk()
    joint, linear, hand = probe.speeds(runner.chunk_time, 1e-6)
    assert joint > 1e-6 and linear == hand == math.inf


def _reference_spot(
    rng: np.random.Generator, half: float, br: float, placed: list[tuple[np.ndarray, float]]
) -> np.ndarray:
    """The drop spot as it was drawn before issue 14: one try at a time."""
    from simplehands.sim.prep import DROP_GAP

    for attempt in range(1000):
        xy = rng.uniform(-half, half, size=2)
        z = br + DROP_GAP + (attempt // 50) * (br + DROP_GAP)
        p = np.array([xy[0], xy[1], z])
        if all(np.linalg.norm(p - q) >= br + rq + DROP_GAP for q, rq in placed):
            break
    return p


def test_batched_drop_tries_pick_the_same_spots_and_leave_the_rng_alike() -> None:
    from simplehands.sim.prep import _drop_spot

    layers = 0
    for seed in range(40):
        a, b = np.random.default_rng(seed), np.random.default_rng(seed)
        placed: list[tuple[np.ndarray, float]] = []
        for _ in range(14):  # more than fit in one layer of a 5 cm half-width bin
            br = float(a.uniform(0.012, 0.03))
            assert br == float(b.uniform(0.012, 0.03))
            got, ref = (
                _drop_spot(a, 0.05 - br, br, placed),
                _reference_spot(b, 0.05 - br, br, placed),
            )
            assert np.array_equal(got, ref)
            layers += int(ref[2] > br + 0.006)
            placed.append((ref, br))
        assert a.random() == b.random()  # the generator ends in the same state
    assert layers > 0  # higher layers (many rejected tries) were exercised


def test_the_penetration_test_on_efc_rows_decides_as_the_contact_distances() -> None:
    """``Physics.penetrates`` reads the contact rows of ``efc_pos``; every chunk of a
    drop, a press and a close decides as the contacts' own ``dist`` does, at several
    tolerances (0 included: any contact at all in penetration)."""
    hand, ep = bin_hand(), bin_episode()
    ph = physics_for(hand, SCENE)
    runner = Runner(ph)
    d = ph._handles()[1]
    checked = deep = 0
    drop_objects(runner, rng=np.random.default_rng(5), settle_time=0.2)
    reach(runner, ep, xy=(0.0, 0.0))
    ph.start_close()
    for _ in range(40):
        runner.chunk()
        for tol in (0.0, 1e-5, 1e-4, 1e-3):
            want = bool(d.ncon) and bool(np.any(d.contact.dist < -tol))
            assert ph.penetrates(tol) == want
            checked += 1
            deep += want
    assert checked == 160 and deep > 0  # some contacts penetrate (soft contacts)
