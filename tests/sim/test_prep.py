"""Preparatory actions: the drop fills the bin, the sweep heaps against a wall."""

from __future__ import annotations

import numpy as np
import pytest

from simplehands.geometry import make_object, parse_object_counts
from simplehands.hands import SimpleHandSpec
from simplehands.sim import Physics, SceneSpec
from simplehands.sim.prep import drop_objects, shake_bin, sweep_bin, sweep_reach
from simplehands.sim.runner import Runner


def test_drop_puts_every_object_in_the_bin_without_overlap() -> None:
    scene = SceneSpec(kind="bin", objects=parse_object_counts("cylinder:6,prism345:3"))
    physics = Physics(SimpleHandSpec(), scene)
    runner = Runner(physics)
    drop_objects(runner, rng=np.random.default_rng(4), settle_time=0.5)
    p = physics.object_positions()
    w = scene.bin_half_width
    assert np.all(np.abs(p[:, :2]) < w)
    assert np.all(p[:, 2] > 0.0)  # above the bin floor, none fell through
    assert not physics.any_warning()


@pytest.mark.parametrize("friction", [0.0, 0.3])
def test_sweep_pushes_an_object_on_its_path_to_the_far_wall(friction: float) -> None:
    """A sphere on the sweep's line, under the palm at the +x start, is carried
    between the open fingers to the -x side, past where the hand stops."""
    r, w = 0.02, 0.1
    scene = SceneSpec(
        kind="bin",
        objects=((make_object("sphere", radius=r), 1),),
        friction=friction,
        placements=((w - 0.05, 0.0, r, 1.0, 0.0, 0.0, 0.0),),
    )
    physics = Physics(SimpleHandSpec(), scene)
    runner = Runner(physics, chunk_steps=20)
    drop_objects(runner, rng=np.random.default_rng(0), settle_time=0.2)
    sweep_bin(runner)
    x = physics.object_positions()[0, 0]
    assert x < -sweep_reach(runner) - r
    assert abs(x) < w  # still in the bin
    # The grasp that follows is made over the heap.
    assert physics.wrist_position()[0] == pytest.approx(-sweep_reach(runner))


def test_shake_moves_the_objects_and_brings_the_bin_home() -> None:
    scene = SceneSpec(kind="bin", objects=parse_object_counts("cylinder:4"), friction=0.3)
    physics = Physics(SimpleHandSpec(), scene)
    runner = Runner(physics, chunk_steps=20)
    drop_objects(runner, rng=np.random.default_rng(2), settle_time=0.5)
    before = physics.object_positions()
    shake_bin(runner)
    after = physics.object_positions()
    assert np.max(np.linalg.norm(after - before, axis=1)) > 1e-3
    _model, data = physics._handles()
    np.testing.assert_allclose(data.mocap_pos[0, :2], 0.0)


def test_the_sweep_leaves_the_hand_grasp_offset_in_from_its_end() -> None:
    scene = SceneSpec(kind="bin", objects=parse_object_counts("cylinder:2"), friction=0.1)
    physics = Physics(SimpleHandSpec(), scene)
    runner = Runner(physics, chunk_steps=20)
    drop_objects(runner, rng=np.random.default_rng(1), settle_time=0.3)
    sweep_bin(runner, passes=1, grasp_offset=0.02)
    assert physics.wrist_position()[0] == pytest.approx(-sweep_reach(runner) + 0.02)
