"""The grasp episode: capture, held counts, determinism, statuses."""

from __future__ import annotations

import math

import numpy as np
import pytest

from simplehands.errors import ParameterError
from simplehands.geometry import make_object, parse_object_counts
from simplehands.hands import SimpleHandSpec
from simplehands.sim import EpisodeSpec, SceneSpec, SettleCriteria, physics_for, run_grasp
from simplehands.sim.episode import clear_caches
from simplehands.sim.physics import compile_model
from simplehands.sim.runner import Runner
from simplehands.sim.scene import PALM_SCENE_HEIGHT

#: A held sphere sits on the palm: its centre is r from the palm plane, within the
#: contact softness (tens of micrometres at the hand's solref/solimp).
SOFTNESS = 1e-4


def rng(seed: int = 0) -> np.random.Generator:
    return np.random.default_rng(seed)


def test_frictionless_sphere_is_captured_from_the_table() -> None:
    """Sec. 1.1 / Fig. 2: the default hand reaches from above, closes and lifts a
    frictionless sphere; it ends centred on the palm, touching it."""
    r = 0.03
    hand = SimpleHandSpec()
    scene = SceneSpec(kind="table", objects=((make_object("sphere", radius=r), 1),))
    out = run_grasp(hand, scene, rng=rng())
    assert out.status == "ok"
    assert out.held.tolist() == [True]
    pose = out.object_poses[0]
    np.testing.assert_allclose(pose[:3], [0.0, 0.0, r], atol=SOFTNESS)
    assert np.linalg.norm(pose[3:]) == pytest.approx(1.0)
    assert out.steps > 0 and out.sim_time == pytest.approx(out.steps * 0.002)


def test_a_missed_object_is_not_held() -> None:
    scene = SceneSpec(
        kind="table", objects=((make_object("sphere", radius=0.02), 1),), offset_xy=(0.3, 0.0)
    )
    out = run_grasp(SimpleHandSpec(), scene, rng=rng())
    assert out.status == "ok"
    assert out.n_held == 0


@pytest.mark.parametrize(
    ("n_on_palm", "expected"), [(2, [True, True]), (1, [True, False]), (0, [False, False])]
)
def test_held_counts_in_constructed_cases(n_on_palm: int, expected: list[bool]) -> None:
    """Two spheres in a cage of vertical fingers (close_limit 0) on the palm-up hand
    are both lifted; a sphere on the floor far away is not. The count comes from
    contacts and heights alone, so the cases test the bookkeeping exactly."""
    r, h = 0.015, PALM_SCENE_HEIGHT
    on = [(0.02, 0.0, h + r, 1.0, 0.0, 0.0, 0.0), (-0.02, 0.0, h + r, 1.0, 0.0, 0.0, 0.0)]
    off = [(0.5, 0.0, r, 1.0, 0.0, 0.0, 0.0), (-0.5, 0.0, r, 1.0, 0.0, 0.0, 0.0)]
    placements = tuple(on[:n_on_palm] + off[n_on_palm:])
    scene = SceneSpec(
        kind="palm", objects=((make_object("sphere", radius=r), 2),), placements=placements
    )
    out = run_grasp(SimpleHandSpec(close_limit=0.0), scene, rng=rng())
    assert out.status == "ok"
    assert out.held.tolist() == expected
    assert out.n_held == n_on_palm


def test_same_seed_same_outcome_and_batches_do_not_recompile() -> None:
    hand = SimpleHandSpec()
    scene = SceneSpec(kind="bin", objects=parse_object_counts("cylinder:3"))
    clear_caches()
    a = run_grasp(hand, scene, rng=rng(7))
    b = run_grasp(hand, scene, rng=rng(7))
    c = run_grasp(hand, scene, rng=rng(8))
    assert a.same_physics(b)
    assert not np.array_equal(a.object_poses, c.object_poses)
    assert compile_model.cache_info().misses == 1


def test_encoders_are_quantized_and_noisy_by_seed() -> None:
    res = 2 * math.pi / 2**12
    scene = SceneSpec(kind="palm", objects=((make_object("sphere", radius=0.035), 1),))
    out = run_grasp(SimpleHandSpec(encoder_resolution=res), scene, rng=rng())
    steps = out.encoders / res
    np.testing.assert_allclose(steps, np.round(steps), atol=1e-9)
    noisy = SimpleHandSpec(encoder_resolution=0.0, encoder_noise=0.01)
    a = run_grasp(noisy, scene, rng=rng(1)).encoders
    b = run_grasp(noisy, scene, rng=rng(2)).encoders
    assert not np.array_equal(a, b)
    assert np.max(np.abs(a - b)) < 0.1  # a few sigma of 0.01 rad


def test_divergence_is_a_status_not_an_exception() -> None:
    # Any resting contact is deeper than a nanometre: the checker must flag it.
    scene = SceneSpec(kind="palm", objects=((make_object("sphere"), 1),))
    out = run_grasp(SimpleHandSpec(), scene, rng=rng(), episode=EpisodeSpec(penetration_tol=1e-9))
    assert out.status == "diverged"
    assert "interpenetration" in out.detail
    assert np.all(np.isnan(out.encoders))
    assert out.n_held == 0


def test_a_grasp_that_never_settles_times_out() -> None:
    strict = SettleCriteria(joint_speed=1e-12, linear_speed=1e-12, dwell=0.1, timeout=0.2)
    scene = SceneSpec(kind="palm", objects=((make_object("sphere", radius=0.012), 1),))
    out = run_grasp(SimpleHandSpec(), scene, rng=rng(), episode=EpisodeSpec(settle=strict))
    assert out.status == "timeout"
    assert out.to_dict()["status"] == "timeout"


def test_bin_with_preparatory_actions_runs() -> None:
    scene = SceneSpec(kind="bin", objects=parse_object_counts("cylinder:4"))
    out = run_grasp(
        SimpleHandSpec(), scene, rng=rng(3), episode=EpisodeSpec(shake=True, sweep=True)
    )
    plain = run_grasp(SimpleHandSpec(), scene, rng=rng(3))
    assert out.status in ("ok", "timeout")
    assert out.steps > plain.steps  # shaking and sweeping took simulated time
    assert out.object_poses.shape == (4, 7)


def test_start_poses_do_not_recompile() -> None:
    """The grasp-table builder varies the initial pose thousands of times: the model
    must be compiled once per (hand, objects), not once per pose."""
    import dataclasses

    hand = SimpleHandSpec()
    base = SceneSpec(kind="table", objects=((make_object("sphere", radius=0.025), 1),))
    clear_caches()
    outs = [
        run_grasp(hand, dataclasses.replace(base, offset_xy=(dx, 0.0)), rng=rng())
        for dx in (0.0, 0.01)
    ]
    assert compile_model.cache_info().misses == 1
    assert all(o.status == "ok" for o in outs)


def test_reaching_to_a_depth_through_contact_still_captures() -> None:
    """With ``reach_depth`` the hand keeps descending after the first contact; the
    force-limited wrist stops it on the sphere, and the grasp ends the same."""
    scene = SceneSpec(kind="table", objects=((make_object("sphere", radius=0.03), 1),))
    first = run_grasp(SimpleHandSpec(), scene, rng=rng())
    deep = run_grasp(SimpleHandSpec(), scene, rng=rng(), episode=EpisodeSpec(reach_depth=0.0))
    assert deep.held.tolist() == [True]
    np.testing.assert_allclose(deep.encoders, first.encoders, atol=1e-3)
    with pytest.raises(ParameterError, match="reach_depth"):
        EpisodeSpec(reach_depth=-0.1)


def test_threads_get_their_own_state_and_the_same_answers() -> None:
    from concurrent.futures import ThreadPoolExecutor

    hand = SimpleHandSpec()
    scene = SceneSpec(kind="palm", objects=((make_object("sphere", radius=0.035), 1),))
    serial = run_grasp(hand, scene, rng=rng())
    with ThreadPoolExecutor(max_workers=2) as pool:
        outs = list(pool.map(lambda _: run_grasp(hand, scene, rng=rng()), range(4)))
    assert all(o.same_physics(serial) for o in outs)


def test_the_hand_dwell_only_ever_ends_a_phase_sooner() -> None:
    # The still-hand rule adds a way to end a settle phase; it never delays one, so a
    # grasp with it takes at most the steps of the same grasp without it (structure,
    # not a chaotic outcome: the two runs are identical until the rule first fires).
    scene = SceneSpec(kind="bin", objects=parse_object_counts("cylinder:4"))
    wait = EpisodeSpec(settle=SettleCriteria(hand_dwell=5.0))  # above the 2 s timeout
    for seed in (0, 1, 2):
        quick = run_grasp(SimpleHandSpec(), scene, rng=rng(seed))
        slow = run_grasp(SimpleHandSpec(), scene, rng=rng(seed), episode=wait)
        assert quick.steps <= slow.steps
        if quick.steps == slow.steps:
            assert np.array_equal(quick.encoders, slow.encoders)


def test_the_episode_settings_stay_importable_where_they_were() -> None:
    """``EpisodeSpec`` and ``bin_episode`` moved to ``sim.episode_spec``; every public
    name of ``sim.episode`` is still there, and the same object in ``simplehands.sim``."""
    import simplehands.sim as sim
    import simplehands.sim.episode as episode
    from simplehands.sim import episode_spec

    assert episode.EpisodeSpec is episode_spec.EpisodeSpec is sim.EpisodeSpec
    assert episode.bin_episode is episode_spec.bin_episode is sim.bin_episode
    for name in episode.__all__:
        assert getattr(episode, name) is not None
        if name in sim.__all__:
            assert getattr(sim, name) is getattr(episode, name)
    assert episode_spec.bin_episode(chunk_steps=40) == EpisodeSpec(
        reach_depth=0.02,
        sweep_grasp_offset=0.02,
        chunk_steps=40,
        reach_speed=0.4,
        sweep_speed=0.2,
        close_time=0.75,
        lift_height=0.07,
        lift_speed=0.4,
        settle=SettleCriteria(hand_dwell=0.2),
    )


def test_settle_criteria_come_from_a_dict_and_bad_ones_are_named() -> None:
    """A table spec's ``episode`` is JSON: its ``settle`` arrives as a dict."""
    ep = EpisodeSpec(settle={"timeout": 1.5, "hand_dwell": 0.3})
    assert ep.settle == SettleCriteria(timeout=1.5, hand_dwell=0.3)
    hash(ep)  # frozen and hashable: snapshots are cached by it
    with pytest.raises(ParameterError, match="settle"):
        EpisodeSpec(settle={"no_such_field": 1.0})
    with pytest.raises(ParameterError, match="settle"):
        EpisodeSpec(settle=2.0)  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="close_time"):
        EpisodeSpec(close_time=0.0)


def test_close_time_sets_the_ramp_and_the_default_is_the_hands() -> None:
    """The closing command reaches its final value ``close_time`` after the start
    (within a chunk), whatever the hand's own ``close_time``."""
    hand = SimpleHandSpec()
    scene = SceneSpec(kind="table", objects=((make_object("sphere"), 1),))
    for close_time in (None, 0.3):
        ph = physics_for(hand, scene)
        runner = Runner(ph)
        assert ph.start_close(close_time) == (hand.close_time if close_time is None else 0.3)
        ramp = hand.close_time if close_time is None else close_time
        runner.run_for(ramp - 2 * runner.chunk_time)
        assert not ph.close_done()
        runner.run_for(2 * runner.chunk_time + 1e-6)
        assert ph.close_done()
