"""The Barrett ``kinematic`` generator (Sec. 3.3, Fig. 11 (a)-(b)): geometry only.

Each sample draws a start as the dynamic generator does (a resting pose class alike, a
rest by probability, a uniform yaw) plus a uniform offset in a disk of
``spec.sampler.position_radius`` about the palm axis (the input samples of Fig. 11 (a)
cover a region of poses, not one position), redrawn until the open hand is clear; the
object then stays where it is and the fingers close to first contact with the
TorqueSwitch (:class:`simplehands.sim.barrett_kinematic.KinematicCloser`). ``energy`` is
the configuration's motor-plus-gravity potential, the quantity the refine generator
lowers.
"""

from __future__ import annotations

import functools
import json
from typing import Any

import numpy as np

from simplehands.sim.barrett_kinematic import KinematicCloser, KinematicGrasp
from simplehands.tables.generators.barrett_dynamic import (
    _closer,
    barrett_of,
    barrett_row,
    draw_start,
    object_of,
)
from simplehands.tables.spec import TableSpec


def closer_of(spec: TableSpec) -> KinematicCloser:
    closer: KinematicCloser = _closer(barrett_of(spec), object_of(spec), float(spec.friction))
    return closer


@functools.lru_cache(maxsize=4)
def _palm_frame(spec_json: str) -> tuple[np.ndarray, np.ndarray]:
    from simplehands.tables.spec import TableSpec

    spec = TableSpec.from_dict(json.loads(spec_json))
    ph = closer_of(spec).ph
    ph.reset((1.0, 0.0, 0.0, 0.0))
    p, _ = ph.palm_pose()
    r = np.array(ph._handles()[1].xmat[ph._palm]).reshape(3, 3)
    return p, r


def pose_in_hand(spec: TableSpec, pose: Any) -> list[float]:
    """A world pose of the object in the hand frame (the palm at its start)."""
    from simplehands.geometry.rotations import matrix_to_quat, quat_multiply

    p_wh, r_wh = _palm_frame(json.dumps(spec.to_dict(), sort_keys=True))
    pose = np.asarray(pose, dtype=np.float64)
    pos = r_wh.T @ (pose[:3] - p_wh)
    q_wh = matrix_to_quat(r_wh)
    q = quat_multiply(q_wh * np.array([1.0, -1.0, -1.0, -1.0]), pose[3:])
    q = q / np.linalg.norm(q)
    return [float(v) for v in (*pos, *q)]


def kinematic_row(
    spec: TableSpec, pose: Any, label: str, clear: bool, grasp: KinematicGrasp
) -> dict[str, Any]:
    """A grasp-table row of a kinematic Barrett grasp at world pose ``pose``."""
    hand = barrett_of(spec)
    held = clear and not grasp.start_contact and any(t != "none" for t in grasp.touching)
    final = pose_in_hand(spec, pose)
    record = {
        "hand": "barrett",
        "resting_pose": label,
        "start_contact": not clear,
        "touching": list(grasp.touching),
        "broke_away": [bool(b) for b in grasp.broke_away],
        "object_pose_world": [float(v) for v in pose],
    }
    res = hand.encoder_resolution
    enc = np.round(grasp.encoders / res) * res if res > 0 else grasp.encoders
    return barrett_row(
        spec,
        hand,
        pose,
        enc,
        final,
        bool(held),
        record,
        energy=float(grasp.energy),
        status="ok",
        steps=0,
        sim_time=0.0,
    )


def sample(spec: TableSpec, sample_id: int, *, rng: np.random.Generator) -> dict[str, Any]:
    """One kinematic Barrett grasp-table row."""
    pose, label, clear = draw_start(spec, rng=rng, offset_radius=spec.sampler.position_radius)
    grasp = closer_of(spec).close(pose)
    return kinematic_row(spec, pose, label, clear, grasp)
