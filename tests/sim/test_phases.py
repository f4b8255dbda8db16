"""The public phases of a grasp episode, run one after another on one bin state."""

from __future__ import annotations

import math

import numpy as np
import pytest

from simplehands.errors import ParameterError
from simplehands.geometry import make_object
from simplehands.hands import SimpleHandSpec
from simplehands.sim import (
    EpisodeSpec,
    Physics,
    SceneSpec,
    close,
    held_objects,
    physics_for,
    reach,
    release,
    reopen,
    run_grasp,
    withdraw,
)
from simplehands.sim.prep import drop_objects, hover_height, sweep_bin
from simplehands.sim.runner import Runner

R = 0.03  # sphere radius, m
#: A sphere resting on the bin floor has its centre r up, within the contact softness
#: of the environment (tens of micrometres) and a little bounce left after the fall.
REST_TOL = 1e-3
#: The wrist-yaw servo (kp 20 N m/rad) holds its target within this under contact torques.
YAW_TOL = 0.02


def _sphere_bin(*xy: tuple[float, float]) -> SceneSpec:
    return SceneSpec(
        kind="bin",
        objects=((make_object("sphere", radius=R), len(xy)),),
        placements=tuple((x, y, R, 1.0, 0.0, 0.0, 0.0) for x, y in xy),
    )


def _ready(scene: SceneSpec, ep: EpisodeSpec) -> tuple[Physics, Runner]:
    physics = physics_for(SimpleHandSpec(), scene)
    runner = Runner(physics, ep.steps_per_chunk(physics.timestep), ep.penetration_tol)
    drop_objects(runner, rng=np.random.default_rng(0), settle_time=0.3)
    return physics, runner


def _attempt(runner: Runner, ep: EpisodeSpec, xy: tuple[float, float]) -> np.ndarray:
    ph = runner.physics
    reach(runner, ep, xy=xy)
    assert close(runner, ep)
    z_before = ph.object_positions()[:, 2].copy()
    assert withdraw(runner, ep)
    return held_objects(ph, z_before, ep)


def test_release_drops_a_held_object_back_into_the_bin() -> None:
    """Grasp, lift, release: the sphere is back on the bin floor, the open hand above
    the bin centre, and a second grasp on the same bin state holds it again."""
    ep = EpisodeSpec()
    scene = _sphere_bin((0.0, 0.0))
    physics, runner = _ready(scene, ep)
    for _ in range(2):
        held = _attempt(runner, ep, (0.0, 0.0))
        assert held.tolist() == [True]
        assert physics.object_positions()[0, 2] > R + 0.5 * ep.lift_height
        release(runner, ep)
        p = physics.object_positions()[0]
        assert np.all(np.abs(p[:2]) < scene.bin_half_width - R)
        assert p[2] == pytest.approx(R, abs=REST_TOL)
        touch_hand, touch_floor = physics.contacts()
        assert touch_floor.tolist() == [True] and touch_hand.tolist() == [False]
        np.testing.assert_allclose(physics.joint_angles(), SimpleHandSpec().open_angle)
        assert physics.wrist_position()[:2].tolist() == [0.0, 0.0]


def test_reopen_gives_a_grasp_up_before_the_withdraw() -> None:
    """Close on the sphere, then give the grasp up: the sphere stays on the floor, the
    hand is open, clear of it at the hover height, and can grasp it again."""
    ep = EpisodeSpec()
    scene = _sphere_bin((0.0, 0.0))
    physics, runner = _ready(scene, ep)
    reach(runner, ep, xy=(0.0, 0.0))
    assert close(runner, ep)
    assert physics.contacts()[0].tolist() == [True]
    reopen(runner, ep)
    touch_hand, touch_floor = physics.contacts()
    assert touch_hand.tolist() == [False] and touch_floor.tolist() == [True]
    assert physics.object_positions()[0, 2] == pytest.approx(R, abs=REST_TOL)
    assert np.allclose(physics.joint_angles(), SimpleHandSpec().open_angle)
    # At least as high as a fresh hover over what is left (fingertips 10 mm clear).
    assert physics.wrist_position()[2] >= hover_height(runner) - 2e-3
    assert _attempt(runner, ep, (0.0, 0.0)).tolist() == [True]


def test_a_removed_object_never_touches_the_hand_again() -> None:
    """Remove the sphere under the hand, then sweep and grasp right where it was: in
    no control chunk does it touch the hand, and no grasp counts it as held."""
    ep = EpisodeSpec()
    scene = _sphere_bin((0.0, 0.0), (0.06, 0.06))
    physics, runner = _ready(scene, ep)
    physics.remove_object(0)
    assert physics.removed.tolist() == [True, False]
    touched: list[bool] = []
    runner.recorder = lambda ph: touched.append(bool(ph.contacts()[0][0]))
    sweep_bin(runner, speed=ep.reach_speed)
    held = _attempt(runner, ep, (0.0, 0.0))
    release(runner, ep)
    assert touched and not any(touched)
    assert not held[0]
    assert np.linalg.norm(physics.object_positions()[0, :2]) > 5.0
    physics.reset()
    assert physics.removed.tolist() == [False, False]


def test_remove_object_rejects_a_bad_index() -> None:
    physics = Physics(SimpleHandSpec(), _sphere_bin((0.0, 0.0)))
    with pytest.raises(ParameterError):
        physics.remove_object(1)


def test_grasp_xy_aims_the_blind_grasp() -> None:
    """A sphere 0.3 m from the hand's start is missed by the default grasp and held
    when ``grasp_xy`` puts the palm over it."""
    scene = SceneSpec(
        kind="table", objects=((make_object("sphere", radius=R), 1),), offset_xy=(0.3, 0.0)
    )
    rng = np.random.default_rng(0)
    assert run_grasp(SimpleHandSpec(), scene, rng=rng).n_held == 0
    out = run_grasp(SimpleHandSpec(), scene, rng=rng, episode=EpisodeSpec(grasp_xy=(0.3, 0.0)))
    assert out.status == "ok" and out.held.tolist() == [True]


def test_reach_turns_the_wrist_to_the_yaw() -> None:
    ep = EpisodeSpec()
    physics, runner = _ready(_sphere_bin((0.0, 0.0)), ep)
    yaw = math.pi / 6
    reach(runner, ep, xy=(0.0, 0.0), yaw=yaw)
    assert physics.wrist_position()[3] == pytest.approx(yaw, abs=YAW_TOL)
    assert physics.hand_in_contact()


@pytest.mark.parametrize(
    ("name", "value"),
    [("grasp_xy", (0.0,)), ("grasp_xy", (math.nan, 0.0)), ("grasp_yaw", math.inf)],
)
def test_episode_spec_rejects_bad_grasp_points(name: str, value: object) -> None:
    with pytest.raises(ParameterError):
        EpisodeSpec(**{name: value})  # type: ignore[arg-type]
