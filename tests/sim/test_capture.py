"""Capture in the bin: the bin design holds a lying cylinder, the reach goes deep."""

from __future__ import annotations

import math

import numpy as np
import pytest

from simplehands.geometry import make_object
from simplehands.geometry.rotations import quat_multiply as quat_mul
from simplehands.hands import SimpleHandSpec, bin_hand
from simplehands.sim import BIN_FRICTION, EpisodeSpec, SceneSpec, bin_episode, run_grasp

#: The force-limited wrist servo stops within this of its target when nothing blocks
#: the palm (kp 1000 N/m against the servo's own damping; a few 40 ms chunks).
DEPTH_TOL = 2e-3
#: MuJoCo's default gravity (m/s^2), which the scenes keep.
GRAVITY = 9.81
#: The settled wrist force equals the held weight up to the settle detector's residual
#: motion (< 2 mm/s) and the servo's damping: a few percent.
LOAD_RTOL = 0.05


def _lying(yaw: float) -> tuple[float, float, float, float]:
    """A cylinder (axis along its z) turned onto its side, its axis at ``yaw``."""
    side = np.array([math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0])
    turn = np.array([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])
    q = quat_mul(turn, side)
    return (float(q[0]), float(q[1]), float(q[2]), float(q[3]))


@pytest.mark.parametrize("yaw_deg", [12, 60, 96])
def test_bin_design_captures_a_lying_cylinder_in_the_bin(yaw_deg: int) -> None:
    """Fig. 3's part, lying at the bin centre: the bin design's blind grasp lifts
    exactly it, inside the closed fingers (between the palm and the fingertips).

    Not every yaw captures an isolated cylinder (of 0, 12, ..., 168 degrees, 0, 36 and
    144 do not with the five-finger design): these are yaws that do, kept as a
    regression guard of the design; the rates in clutter are measured by
    ``benchmarks/capture_rates.py``."""
    cyl = make_object("cylinder")
    r = cyl.radius
    scene = SceneSpec(
        kind="bin",
        objects=((cyl, 1),),
        placements=((0.0, 0.0, r, *_lying(math.radians(yaw_deg))),),
        friction=BIN_FRICTION,
    )
    out = run_grasp(bin_hand(), scene, rng=np.random.default_rng(0), episode=bin_episode())
    assert out.status == "ok"
    assert out.held.tolist() == [True]
    # The wrist (at gravity compensation) carries the part's weight once settled.
    assert out.wrist_load == pytest.approx(cyl.mass * GRAVITY, rel=LOAD_RTOL)
    # Inside the hand: on the palm side (hand z > 0), no farther than the fingertips.
    assert r * 0.5 < out.object_poses[0, 2] < bin_hand().finger_length


def test_reach_depth_is_reached_where_nothing_blocks() -> None:
    """With ``reach_depth`` the wrist keeps aiming at it after the first contact: over
    an empty spot the palm comes down to it once the fingers have closed."""
    scene = SceneSpec(
        kind="table", objects=((make_object("sphere", radius=0.02), 1),), offset_xy=(0.3, 0.0)
    )
    lowest = [math.inf]

    def record(ph) -> None:  # type: ignore[no-untyped-def]
        lowest[0] = min(lowest[0], float(ph.wrist_position()[2]))

    ep = bin_episode()
    out = run_grasp(bin_hand(), scene, rng=np.random.default_rng(0), episode=ep, recorder=record)
    assert out.n_held == 0
    assert ep.reach_depth is not None
    assert lowest[0] == pytest.approx(ep.reach_depth, abs=DEPTH_TOL)


def test_bin_hand_is_a_validated_spec_with_overrides() -> None:
    hand = bin_hand(friction=0.5)
    assert isinstance(hand, SimpleHandSpec)
    assert hand.friction == 0.5 and hand.n_fingers == 5
    assert SimpleHandSpec.from_dict(hand.to_dict()) == hand
    ep = bin_episode(press=0.0)
    assert ep.press == 0.0 and ep.reach_depth == bin_episode().reach_depth is not None
    assert ep.sweep_grasp_offset > 0.0 and EpisodeSpec().sweep_grasp_offset == 0.0
