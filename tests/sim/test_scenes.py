"""Every scene compiles and steps 1 s without a MuJoCo warning (STYLE.md, habit 9)."""

from __future__ import annotations

import numpy as np
import pytest

from simplehands.geometry import make_object, parse_object_counts
from simplehands.hands import COUPLINGS, SimpleHandSpec
from simplehands.sim import Physics, SceneSpec
from simplehands.sim.prep import drop_objects
from simplehands.sim.runner import Runner
from simplehands.sim.scene import PALM_SCENE_HEIGHT

#: One chunk of MuJoCo steps per control period; 1 s of simulated time.
ONE_SECOND = 1.0


def _scenes() -> list[SceneSpec]:
    return [
        SceneSpec(kind="table", objects=((make_object("sphere"), 1),)),
        SceneSpec(kind="table", objects=((make_object("prism345"), 1),)),
        SceneSpec(kind="palm", objects=((make_object("box"), 1),), offset_xy=(0.005, 0.0)),
        SceneSpec(kind="bin", objects=parse_object_counts("cylinder:4,capsule:2")),
    ]


@pytest.mark.parametrize("coupling", COUPLINGS)
@pytest.mark.parametrize("scene", _scenes(), ids=lambda s: s.kind)
def test_scene_steps_one_second_without_warning(scene: SceneSpec, coupling: str) -> None:
    physics = Physics(SimpleHandSpec(coupling=coupling), scene)
    runner = Runner(physics)
    if scene.kind == "bin":
        drop_objects(runner, rng=np.random.default_rng(0), settle_time=0.2)
    physics.start_close()
    runner.run_for(ONE_SECOND)
    assert not physics.any_warning()
    assert np.all(np.isfinite(physics.joint_angles()))


def test_objects_start_where_the_scene_says() -> None:
    r = 0.03
    sphere = make_object("sphere", radius=r)
    palm = Physics(
        SimpleHandSpec(), SceneSpec(kind="palm", objects=((sphere, 1),), offset_xy=(0.01, -0.004))
    )
    np.testing.assert_allclose(palm.object_poses_in_hand()[0, :3], [0.01, -0.004, r], atol=1e-12)
    assert palm.palm_pose()[0][2] == pytest.approx(PALM_SCENE_HEIGHT)
    table = Physics(SimpleHandSpec(), SceneSpec(kind="table", objects=((sphere, 1),)))
    # Resting on the table (z = r in the world), below the palm-down hand.
    assert table.object_positions()[0, 2] == pytest.approx(r)
    pose = table.object_poses_in_hand()[0]
    assert pose[2] > r  # in front of the palm: hand z points down to the table
