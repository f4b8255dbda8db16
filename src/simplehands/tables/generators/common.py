"""What every generator shares: the hand, the objects and the initial pose of a sample."""

from __future__ import annotations

import functools
import hashlib
import json
from typing import Any

import numpy as np

from simplehands.hands.simple_hand import SimpleHandSpec
from simplehands.tables.samplers import InitialPose, draw_initial_pose
from simplehands.tables.spec import TableSpec


@functools.lru_cache(maxsize=16)
def _hand(hand_json: str) -> SimpleHandSpec:
    data = json.loads(hand_json)
    return SimpleHandSpec.from_dict(data) if data else SimpleHandSpec()


def hand_of(spec: TableSpec) -> SimpleHandSpec:
    """The table's hand (defaults where the spec's ``hand`` dict is silent)."""
    return _hand(json.dumps(spec.hand, sort_keys=True))


def hand_digest(hand: SimpleHandSpec) -> str:
    """SHA-256 (16 hex chars) of the hand spec's canonical JSON."""
    text = json.dumps(hand.to_dict(), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def objects_of(spec: TableSpec) -> tuple[tuple[Any, int], ...]:
    """The table's objects and counts (:meth:`TableSpec.objects_spec`, parsed once)."""
    return spec.objects_spec()


def initial_pose(spec: TableSpec, *, rng: np.random.Generator) -> InitialPose:
    """The sample's initial object pose relative to the hand (single-object scenes)."""
    return draw_initial_pose(objects_of(spec)[0][0], spec.sampler, rng=rng)


def base_row(spec: TableSpec, hand: SimpleHandSpec) -> dict[str, Any]:
    """The input columns every row shares."""
    objs = objects_of(spec)
    return {
        "hand_digest": hand_digest(hand),
        "object": spec.objects,
        "friction": float(spec.friction),
        "object_count": int(sum(n for _, n in objs)),
        "bin_seed": None,
    }
