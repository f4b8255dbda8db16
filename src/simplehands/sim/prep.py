"""Setting up the bin, and the paper's preparatory actions (Sec. 1.1, Fig. 3).

``drop_objects``
    Scatter the bin's objects at random, non-overlapping poses above the bin floor
    (seeded) and let them fall and settle while the hand waits above.
``shake_bin``
    Shake the bin in a horizontal circle, loosening piles.
``sweep_bin``
    Sweep the bin floor with the open fingers, heaping the objects up against a wall
    where the grasp follows (Fig. 3: "the cylinders were heaped up by a blind
    sweeping operation prior to the grasp").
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
        p = _drop_spot(rng, max(w - br, 0.0), br, placed)
        placed.append((p, br))
        ph.set_object_pose(k, p, random_quaternion(rng))
    ph.forward()
    runner.run_for(settle_time)
    hover_over_pile(runner)


def _drop_spot(
    rng: np.random.Generator, half: float, br: float, placed: list[tuple[np.ndarray, float]]
) -> np.ndarray:
    """Where an object of bounding radius ``br`` drops from: up to 50 uniform tries
    per layer over the bin (``half`` from its centre), 20 layers, the first one whose
    bounding sphere keeps ``DROP_GAP`` from every placed one (the last try if none).

    The 50 tries of a layer are drawn and tested at once; the generator is then put
    back and advanced by exactly the tries used, so it ends where one-at-a-time tries
    would leave it. Only a distance within 1e-9 (relative) of its limit, where two
    ways of rounding could disagree, is decided by the per-pair test
    ``norm(p - q) >= br + rq + DROP_GAP``.
    """
    centres = np.array([q for q, _ in placed]).reshape(-1, 3)
    lim2 = np.square(np.array([rq for _, rq in placed]) + (br + DROP_GAP))
    for layer in range(20):
        z = br + DROP_GAP + layer * (br + DROP_GAP)  # climb a layer every 50 tries
        saved = rng.bit_generator.state
        xy = rng.uniform(-half, half, size=(50, 2))
        tries = np.column_stack([xy, np.full(50, z)])
        d2 = np.square(tries[:, None, :] - centres[None, :, :]).sum(axis=2)
        apart = np.all(d2 >= lim2 * (1.0 + 1e-9), axis=1)
        for i in np.flatnonzero(~np.any(d2 < lim2 * (1.0 - 1e-9), axis=1)):
            p = tries[i]
            if apart[i] or all(np.linalg.norm(p - q) >= br + rq + DROP_GAP for q, rq in placed):
                rng.bit_generator.state = saved
                rng.uniform(-half, half, size=(i + 1, 2))  # the tries used, no more
                return np.array([xy[i, 0], xy[i, 1], z])
    return np.array([xy[-1, 0], xy[-1, 1], z])


def hover_height(runner: Runner) -> float:
    """Palm height (world z, m) that puts the open fingertips 10 mm above the highest
    object still in the scene and above the bin wall."""
    ph = runner.physics
    top = max(
        (
            p[2] + float(o.bounding_radius)
            for p, o, gone in zip(
                ph.object_positions(), ph.scene.object_list(), ph.removed, strict=True
            )
            if not gone
        ),
        default=0.0,
    )
    top = max(top, ph.scene.bin_wall_height)
    return top + _tip_drop(runner) + 0.01


def hover_over_pile(runner: Runner, xy: tuple[float, float] = (0.0, 0.0), yaw: float = 0.0) -> None:
    """Put the hand at ``xy`` just above the highest object (set-up only: it moves
    through free space above the bin, so teleporting changes no contact)."""
    runner.physics.teleport_wrist((xy[0], xy[1], hover_height(runner), yaw))


def shake_bin(
    runner: Runner,
    *,
    amplitude: float = 0.01,
    frequency: float = 3.0,
    duration: float = 1.0,
    settle_time: float = 0.5,
    move_period: float | None = None,
) -> None:
    """Move the bin in a horizontal circle (radius ``amplitude`` m, ``frequency`` Hz).

    The bin is a mocap body, put on its circle every ``move_period`` s (the runner's
    chunk shortened to it during the shake; default: the scene's
    ``shake_move_period``, once per control chunk in a ``soft`` scene); then it
    returns home and the objects settle for ``settle_time``.
    """
    ph = runner.physics
    t0 = ph.time
    chunk = runner.chunk_steps
    period = ph.scene.shake_move_period if move_period is None else move_period
    if period is not None:
        runner.chunk_steps = max(1, round(period / ph.timestep))
    try:
        while ph.time - t0 < duration:
            phase = 2.0 * math.pi * frequency * (ph.time - t0)
            ph.set_bin_offset((amplitude * math.sin(phase), amplitude * (1.0 - math.cos(phase))))
            runner.chunk()
    finally:
        runner.chunk_steps = chunk
    ph.set_bin_offset((0.0, 0.0))
    runner.run_for(settle_time)
    hover_over_pile(runner)


def sweep_reach(runner: Runner, margin: float = 0.005) -> float:
    """How far from the bin centre the open hand can go along x and keep every
    fingertip ``margin`` inside the walls (m; 0 if the hand barely fits)."""
    hand = runner.physics.hand
    tip_r = (
        hand.palm_radius + hand.finger_length * max(math.sin(-hand.open_angle), 0.0)
    ) + hand.finger_radius
    return max(runner.physics.scene.bin_half_width - tip_r - margin, 0.0)


def sweep_bin(
    runner: Runner,
    *,
    speed: float = 0.2,
    clearance: float = 0.005,
    passes: int = 2,
    grasp_offset: float = 0.0,
) -> None:
    """Heap the objects against the -x wall with the open fingertips (Fig. 3).

    The hand is placed over the +x side (fingertips clear of the walls), lowered
    until its fingertips are ``clearance`` above the floor (or it touches something;
    the wrist is compliant), pushed along -x as far as the walls allow, and lifted;
    ``passes`` times. The hand is left over the heap for the grasp that follows:
    ``grasp_offset`` m from the end of the sweep toward the bin centre.
    """
    ph = runner.physics
    reach = sweep_reach(runner)
    sweep_z = _tip_drop(runner) + clearance
    for _ in range(passes):
        hover_over_pile(runner, (reach, 0.0))
        z_high = ph.wrist_position()[2]
        ph.set_wrist_velocity(vz=-speed)
        runner.run_until(lambda: ph.wrist_target()[2] <= sweep_z, 5.0)
        ph.set_wrist_velocity(vx=-speed)
        runner.run_until(lambda: ph.wrist_target()[0] <= -reach, 5.0)
        ph.set_wrist_velocity(vz=speed)
        runner.run_until(lambda: bool(ph.wrist_target()[2] >= z_high), 5.0)  # noqa: B023
        ph.set_wrist_velocity()
    hover_over_pile(runner, (-reach + grasp_offset, 0.0))
