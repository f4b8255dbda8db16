"""The ``dynamic`` generator: one MuJoCo grasp episode per sample (Sec. 1.1).

For the ``table`` and ``palm`` scenes the sample draws the object's initial pose
(:mod:`simplehands.tables.samplers`); for ``bin`` it draws a bin seed, from which the
episode drops the objects, and a blind grasp location in the bin. Everything else is
:func:`simplehands.sim.episode.run_grasp`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from simplehands.hands.simple_hand import SimpleHandSpec
from simplehands.sim.episode import EpisodeSpec, run_grasp
from simplehands.sim.outcome import GraspOutcome
from simplehands.sim.scene import SceneSpec
from simplehands.tables.energy import gravity_energy, spring_energy_at
from simplehands.tables.generators.common import base_row, hand_of, initial_pose, objects_of
from simplehands.tables.spec import TableSpec


def episode_of(spec: TableSpec) -> EpisodeSpec:
    """The episode settings of the table (defaults where the spec is silent)."""
    return EpisodeSpec(**spec.episode)


def sample(spec: TableSpec, sample_id: int, *, rng: np.random.Generator) -> dict[str, Any]:
    """One dynamic grasp-table row."""
    hand = hand_of(spec)
    row = base_row(spec, hand)
    objects = objects_of(spec)
    if spec.scene == "bin":
        bin_seed = int(rng.integers(0, 2**31 - 1))
        scene = SceneSpec(kind="bin", objects=objects, friction=spec.friction)
        episode_rng = np.random.default_rng(bin_seed)
        row |= {"bin_seed": bin_seed, "init_pose": None, "grasp_xy_yaw": [0.0, 0.0, 0.0]}
        outcome = run_grasp(hand, scene, rng=episode_rng, episode=episode_of(spec))
    else:
        init = initial_pose(spec, rng=rng)
        scene = SceneSpec(
            kind=spec.scene,
            objects=objects,
            offset_xy=init.offset_xy,
            object_quat=init.quat,
            friction=spec.friction,
        )
        row |= {"init_pose": init.as_pose(math.nan), "grasp_xy_yaw": [0.0, 0.0, 0.0]}
        outcome = run_grasp(hand, scene, rng=rng, episode=episode_of(spec))
    n_held = outcome.n_held
    poses = outcome.object_poses
    row |= {
        "encoders": [float(v) for v in outcome.encoders],
        "actuator": None if math.isnan(outcome.actuator) else float(outcome.actuator),
        "wrist_load": None if math.isnan(outcome.wrist_load) else float(outcome.wrist_load),
        "final_poses": [[float(v) for v in p] for p in poses],
        "held": [bool(h) for h in outcome.held],
        "n_held": n_held,
        "final_pose": [float(v) for v in poses[int(np.argmax(outcome.held))]]
        if n_held == 1
        else None,
        "contacts": [[float(v) for v in c] for c in outcome.contacts],
        "success": n_held == 1,
        "energy": _energy(hand, objects, outcome, up=1.0 if spec.scene == "palm" else -1.0),
        "status": outcome.status,
        "steps": int(outcome.steps),
        "sim_time": float(outcome.sim_time),
    }
    return row


def _energy(
    hand: SimpleHandSpec,
    objects: tuple[tuple[Any, int], ...],
    outcome: GraspOutcome,
    *,
    up: float,
) -> float | None:
    """Spring potential at the final state plus gravity of the held objects.

    Heights are measured in the hand frame along the world's up direction, which is
    +z for the palm-up hand and -z for the palm-down hand reaching into a table or bin.

    The encoders are quantized readings; the potential uses them as the finger angles
    (a 14-bit step changes it by well under a part in 10^3).
    """
    if outcome.status == "diverged" or not np.all(np.isfinite(outcome.encoders)):
        return None
    e = spring_energy_at(hand, outcome.encoders, outcome.actuator)
    masses = [o.mass for o, n in objects for _ in range(n)]
    for k in np.nonzero(outcome.held)[0]:
        e += gravity_energy(masses[k], up * float(outcome.object_poses[k, 2]))
    return float(e)
