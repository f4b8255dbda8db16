"""The Barrett ``dynamic`` generator (Sec. 3.2, Fig. 10): a MuJoCo grasp per sample.

"The initial mug position was fixed, while several stable orientations were sampled":
each sample draws a pose class (the rests' labels: upright, inverted, side for a mug)
uniformly, then one rest of that class by its quasi-static probability, and a uniform
yaw about the vertical (redrawn, up to ``MAX_TRIES`` times, until the open hand is
clear of the object: the experimenter sets the mug down between the open fingers),
rests the object so under the palm axis, and runs
:func:`simplehands.sim.barrett_episode.run_barrett_grasp`. The table's ``hand`` is a
:class:`~simplehands.hands.barrett.BarrettHandSpec` dict; its ``friction`` is the
object's and the table's.

Besides the schema's columns a row carries ``record``: a JSON object of what the
simulator saw (the resting pose's label, the links on the object, which object parts
they touch and what those parts are, the TorqueSwitch trips), from which
``localize clusters`` explains its outliers.
"""

from __future__ import annotations

import functools
import hashlib
import json
from typing import Any

import numpy as np

from simplehands.geometry.resting import RestingPose, resting_poses, sample_resting_poses
from simplehands.hands.barrett import BarrettHandSpec
from simplehands.sim.barrett_episode import BarrettOutcome, BarrettPhysics, run_barrett_grasp
from simplehands.sim.barrett_scene import BarrettScene, object_start_pose
from simplehands.tables.generators.common import objects_of
from simplehands.tables.spec import TableSpec


@functools.lru_cache(maxsize=8)
def _hand(hand_json: str) -> BarrettHandSpec:
    return BarrettHandSpec.from_dict(json.loads(hand_json))


def barrett_of(spec: TableSpec) -> BarrettHandSpec:
    """The table's Barrett hand."""
    return _hand(json.dumps(spec.hand, sort_keys=True))


def barrett_digest(hand: BarrettHandSpec) -> str:
    text = json.dumps(hand.to_dict(), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


#: Draws of the yaw (and offset) before a start that touches the open hand is kept; such
#: a sample is recorded with ``start_contact`` true.
MAX_TRIES = 50


@functools.lru_cache(maxsize=8)
def _rests(obj: Any) -> tuple[RestingPose, ...]:
    return resting_poses(obj)


@functools.lru_cache(maxsize=4)
def _physics(hand: BarrettHandSpec, obj: Any, friction: float) -> BarrettPhysics:
    return BarrettPhysics(hand, BarrettScene(obj, friction=friction))


def object_of(spec: TableSpec) -> Any:
    objs = objects_of(spec)
    return objs[0][0]


def part_kind(obj: Any, index: int) -> str:
    """What part ``index`` of the object is (``handle``, ``wall``...; ``part`` if unknown)."""
    kind = getattr(obj, "part_kind", None)
    return str(kind(index)) if callable(kind) else "part"


def rest_class(rest: RestingPose) -> str:
    """The pose class of a rest: its label if it is a mug class, else the class of its
    orientation (a ``mesh:PATH`` mug's rests are labelled by hull face; its axis is
    taken to be the mesh's z, as for the catalog mug)."""
    from simplehands.geometry.mug import MUG_CLASSES, mug_class

    return rest.label if rest.label in MUG_CLASSES else mug_class(rest.quat)


def draw_start(
    spec: TableSpec, *, rng: np.random.Generator, offset_radius: float = 0.0
) -> tuple[np.ndarray, str, bool]:
    """The sample's start: world pose ``[x, y, z, qw, qx, qy, qz]`` resting on the
    table, the rest's label, and whether the open hand is clear of it.

    Classes are drawn alike (an experimenter places the mug each way, Sec. 3.2): the
    quasi-static probabilities would give a mug on its side five grasps in six. Within
    the class a rest is drawn by its probability, then a uniform yaw and (kinematic
    tables) a uniform offset in a disk of ``offset_radius``, redrawn until clear.
    """
    obj = object_of(spec)
    rests = _rests(obj)
    classes = [rest_class(r) for r in rests]
    labels = sorted(set(classes))
    label = labels[int(rng.integers(len(labels)))]
    members = tuple(r for r, c in zip(rests, classes, strict=True) if c == label)
    closer = _closer(barrett_of(spec), obj, float(spec.friction))
    clear = False
    for _ in range(MAX_TRIES):
        poses, _ = sample_resting_poses(obj, 1, rng=rng, poses=members)
        pose = np.array(object_start_pose(obj, poses[0, 3:]))
        if offset_radius > 0.0:
            r, phi = offset_radius * np.sqrt(rng.uniform()), rng.uniform(0.0, 2.0 * np.pi)
            pose[:2] += (r * np.cos(phi), r * np.sin(phi))
        if clear := closer.clear(pose):
            break
    return pose, label, bool(clear)


@functools.lru_cache(maxsize=4)
def _closer(hand: BarrettHandSpec, obj: Any, friction: float) -> Any:
    from simplehands.sim.barrett_kinematic import KinematicCloser

    return KinematicCloser(_physics(hand, obj, friction))


def outcome_row(
    spec: TableSpec,
    hand: BarrettHandSpec,
    pose: Any,
    label: str,
    clear: bool,
    out: BarrettOutcome,
) -> dict[str, Any]:
    """A grasp-table row from a Barrett outcome."""
    obj = object_of(spec)
    record = {
        "hand": "barrett",
        "resting_pose": label,
        "start_contact": not clear,
        "links_on_object": list(out.links_on_object),
        "parts_touched": [part_kind(obj, i) for i in out.touched_parts],
        "broke_away": [bool(b) for b in out.broke_away],
    }
    return barrett_row(
        spec,
        hand,
        pose,
        out.encoders,
        [float(v) for v in out.final_pose],
        bool(out.captured),
        record,
        energy=None,
        status=out.status,
        steps=int(out.steps),
        sim_time=float(out.sim_time),
    )


def barrett_row(
    spec: TableSpec,
    hand: BarrettHandSpec,
    pose: Any,
    encoders: Any,
    final: list[float],
    held: bool,
    record: dict[str, Any],
    *,
    energy: float | None,
    status: str,
    steps: int,
    sim_time: float,
) -> dict[str, Any]:
    """The grasp-table row of one Barrett grasp of the mug at world pose ``pose``
    (dynamic, kinematic and refined tables alike); ``record`` is what the simulator saw."""
    return {
        "hand_digest": barrett_digest(hand),
        "object": spec.objects,
        "friction": float(spec.friction),
        "object_count": 1,
        "bin_seed": None,
        "init_pose": [float(v) for v in pose],
        "grasp_xy_yaw": [0.0, 0.0, 0.0],
        "encoders": [float(v) for v in encoders],
        "actuator": None,
        "wrist_load": None,
        "final_poses": [final],
        "held": [held],
        "n_held": int(held),
        "final_pose": final if held else None,
        "contacts": [],
        "success": held,
        "energy": energy,
        "status": status,
        "steps": steps,
        "sim_time": sim_time,
        "record": json.dumps(record, sort_keys=True),
    }


def sample(spec: TableSpec, sample_id: int, *, rng: np.random.Generator) -> dict[str, Any]:
    """One dynamic Barrett grasp-table row."""
    hand = barrett_of(spec)
    obj = object_of(spec)
    pose, label, clear = draw_start(spec, rng=rng)
    ph = _physics(hand, obj, float(spec.friction))
    out = run_barrett_grasp(hand, ph.scene, pose[3:], physics=ph)
    return outcome_row(spec, hand, pose, label, clear, out)
