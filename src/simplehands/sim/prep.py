"""Setting up the bin, and the paper's preparatory actions (Sec. 1.1, Fig. 3).

``drop_objects``
    Scatter the bin's objects at random, non-overlapping poses above the bin floor
    (seeded) and let them fall and settle while the hand waits above.
``shake_bin``
    Shake the bin in a horizontal circle, loosening piles.
``sweep_bin``
    Sweep the bin floor with the open fingers from each wall toward the centre,
    heaping the objects up under the hand (Fig. 3: "the cylinders were heaped up by a
    blind sweeping operation prior to the grasp").
"""

from __future__ import annotations

import math

import numpy as np

from simplehands.sim.physics import random_quaternion
from simplehands.sim.runner import Runner

#: Gap kept between bounding spheres of dropped objects (m).
DROP_GAP = 0.005
#: Where the palm waits while objects fall (m above the bin floor).
PARK_HEIGHT = 1.0


def _tip_drop(runner: Runner) -> float:
    hand = runner.physics.hand
    return hand.finger_length * max(math.cos(hand.open_angle), 0.0) + hand.finger_radius


def drop_objects(runner: Runner, *, rng: np.random.Generator, settle_time: float) -> None:
    """Drop every object into the bin at a random pose and let them settle.

    Positions are drawn uniformly over the bin (kept a bounding radius from the
    walls), heights in layers so that bounding spheres never overlap; orientations
    uniformly. The hand is parked high meanwhile and then brought down to just above
    the pile, so the reach starts close to it.
    """
    ph = runner.physics
    scene = ph.scene
    w = scene.bin_half_width
    objs = scene.object_list()
    ph.teleport_wrist((0.0, 0.0, PARK_HEIGHT, 0.0))
    placed: list[tuple[np.ndarray, float]] = []
    if scene.placements is not None:
        for k, pose in enumerate(scene.placements):
            ph.set_object_pose(k, pose[:3], pose[3:])
        objs = ()
    for k, obj in enumerate(objs):
        br = float(obj.bounding_radius)
        half = max(w - br, 0.0)
        z_floor = br + DROP_GAP
        for attempt in range(1000):
            xy = rng.uniform(-half, half, size=2)
            z = z_floor + (attempt // 50) * (br + DROP_GAP)  # climb a layer every 50 tries
            p = np.array([xy[0], xy[1], z])
            if all(np.linalg.norm(p - q) >= br + rq + DROP_GAP for q, rq in placed):
                break
        placed.append((p, br))
        ph.set_object_pose(k, p, random_quaternion(rng))
    ph.forward()
    runner.run_for(settle_time)
    _hover_over_pile(runner)


def _hover_over_pile(runner: Runner) -> None:
    """Bring the parked hand down to just above the highest object (set-up only)."""
    ph = runner.physics
    top = max(
        (
            p[2] + float(o.bounding_radius)
            for p, o in zip(ph.object_positions(), ph.scene.object_list(), strict=True)
        ),
        default=0.0,
    )
    top = max(top, ph.scene.bin_wall_height)
    ph.teleport_wrist((0.0, 0.0, top + _tip_drop(runner) + 0.01, 0.0))


def shake_bin(
    runner: Runner,
    *,
    amplitude: float = 0.01,
    frequency: float = 3.0,
    duration: float = 1.0,
    settle_time: float = 0.5,
) -> None:
    """Move the bin in a horizontal circle (radius ``amplitude`` m, ``frequency`` Hz).

    The bin is a mocap body moved once per control chunk; then it returns home and
    the objects settle for ``settle_time``.
    """
    ph = runner.physics
    t0 = ph.time
    while ph.time - t0 < duration:
        phase = 2.0 * math.pi * frequency * (ph.time - t0)
        ph.set_bin_offset((amplitude * math.sin(phase), amplitude * (1.0 - math.cos(phase))))
        runner.chunk()
    ph.set_bin_offset((0.0, 0.0))
    runner.run_for(settle_time)
    _hover_over_pile(runner)


def sweep_bin(runner: Runner, *, speed: float = 0.2, clearance: float = 0.005) -> None:
    """Sweep from each of the four walls to the centre with the open fingertips.

    For each direction the hand is lifted clear, placed over the wall side, lowered
    until its fingertips are ``clearance`` above the floor (or it touches something),
    pushed to the centre, and lifted again.
    """
    ph = runner.physics
    w = ph.scene.bin_half_width
    reach = w - ph.hand.palm_radius - ph.hand.finger_radius
    sweep_z = _tip_drop(runner) + clearance
    for dx, dy in ((1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)):
        _hover_over_pile(runner)
        z_high = ph.wrist_position()[2]
        ph.teleport_wrist((dx * reach, dy * reach, z_high, 0.0))
        ph.set_wrist_velocity(vz=-speed)
        runner.run_until(lambda: ph.wrist_target()[2] <= sweep_z, 5.0)
        ph.set_wrist_velocity(vx=-dx * speed, vy=-dy * speed)
        runner.run_until(lambda: float(np.hypot(*ph.wrist_target()[:2])) <= 0.005, 5.0)
        ph.set_wrist_velocity(vz=speed)
        runner.run_until(lambda: bool(ph.wrist_target()[2] >= z_high), 5.0)  # noqa: B023
        ph.set_wrist_velocity()
    _hover_over_pile(runner)
