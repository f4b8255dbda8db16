"""The ``kinematic`` generator: fingers close to first contact, the object held fixed.

The object rests on the palm (the palm-up hand of Sec. 2; for the ``table`` scene the
table plays the palm, as in the paper's experiment of Sec. 3.2) in its sampled initial
pose; each finger closes until it first touches it (:mod:`simplehands.sim.kinematic`,
MuJoCo's collision queries). The row holds those angles as encoders (with the hand's
encoder resolution and noise), the pose unchanged, the contact points and the hand's
spring energy plus gravity (:mod:`simplehands.tables.energy`). The object counts as held
when every finger touches it.
"""

from __future__ import annotations

import functools
from typing import Any

import mujoco
import numpy as np

from simplehands.hands.simple_hand import SimpleHandSpec
from simplehands.sim.kinematic import KinematicHand
from simplehands.sim.objects_mjcf import lowest_point
from simplehands.sim.scene import SceneSpec, scene_mjcf
from simplehands.tables.energy import gravity_energy, spring_equilibrium
from simplehands.tables.generators.common import base_row, hand_of, initial_pose, objects_of
from simplehands.tables.spec import TableSpec


@functools.lru_cache(maxsize=8)
def kinematic_hand(hand: SimpleHandSpec, objects: tuple[tuple[Any, int], ...]) -> KinematicHand:
    """A compiled palm scene of ``hand`` and the object, reused for every sample."""
    scene = SceneSpec(kind="palm", objects=objects)
    model = mujoco.MjModel.from_xml_string(scene_mjcf(hand, scene).xml)
    return KinematicHand(
        model,
        [f"finger_{i}" for i in range(hand.n_fingers)],
        "obj_0",
        open_angle=hand.open_angle,
        close_limit=hand.close_limit,
    )


def resting_pose_in_hand(obj: Any, offset_xy: tuple[float, float], quat: Any) -> np.ndarray:
    """``X_HO`` of the object lying on the palm at ``offset_xy`` with orientation ``quat``."""
    q = np.asarray(quat, dtype=np.float64)
    return np.array([offset_xy[0], offset_xy[1], -lowest_point(obj, q), *q])


def read_encoders(
    hand: SimpleHandSpec, angles: np.ndarray, *, rng: np.random.Generator
) -> list[float]:
    """Encoder readings of ``angles``: the hand's noise, then its quantization."""
    out = np.asarray(angles, dtype=np.float64)
    if hand.encoder_noise > 0:
        out = out + hand.encoder_noise * rng.normal(size=out.shape)
    if hand.encoder_resolution > 0:
        out = np.round(out / hand.encoder_resolution) * hand.encoder_resolution
    return [float(v) for v in out]


def grasp_row(
    spec: TableSpec, hand: SimpleHandSpec, pose: np.ndarray, *, rng: np.random.Generator
) -> dict[str, Any]:
    """The outcome columns of a kinematic grasp of the object at ``pose`` (hand frame)."""
    objects = objects_of(spec)
    obj = objects[0][0]
    kh = kinematic_hand(hand, objects)
    grasp = kh.close(pose)
    eq = spring_equilibrium(hand, grasp.angles)
    held = bool(np.all(grasp.touching))
    com_z = float(pose[2] + (np.asarray(obj.com) @ _rot(pose[3:]).T)[2])
    return {
        "encoders": read_encoders(hand, eq.angles, rng=rng),
        "actuator": None if np.isnan(eq.actuator) else eq.actuator,
        "final_poses": [[float(v) for v in pose]],
        "held": [held],
        "n_held": int(held),
        "final_pose": [float(v) for v in pose] if held else None,
        "contacts": [[float(v) for v in c] for c in grasp.contacts],
        "success": held,
        "energy": eq.energy + gravity_energy(obj.mass, com_z),
        "status": "ok",
        "steps": 0,
        "sim_time": 0.0,
    }


def sample(spec: TableSpec, sample_id: int, *, rng: np.random.Generator) -> dict[str, Any]:
    """One kinematic grasp-table row."""
    hand = hand_of(spec)
    init = initial_pose(spec, rng=rng)
    pose = resting_pose_in_hand(objects_of(spec)[0][0], init.offset_xy, init.quat)
    row = base_row(spec, hand)
    row |= {"init_pose": [float(v) for v in pose], "grasp_xy_yaw": [0.0, 0.0, 0.0]}
    return row | grasp_row(spec, hand, pose, rng=rng)


def _rot(q: Any) -> np.ndarray:
    m = np.zeros(9)
    mujoco.mju_quat2Mat(m, np.asarray(q, dtype=np.float64))
    return m.reshape(3, 3)
