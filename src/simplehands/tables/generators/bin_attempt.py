"""The ``bin_attempt`` generator: one blind attempt on a freshly dropped bin (Sec. 1.1).

Every sample drops a bin of the spec's objects (a fresh one, or with
``grasps_per_bin > 1`` a snapshot shared by that many samples), prepares it with one of the
spec's ``preparations`` (``none``, ``shake``, ``sweep`` or ``shake+sweep``, drawn
evenly; a single entry draws nothing, a repeated entry weighs more) and makes one
blind attempt (``sim.BinSession.attempt``) as a bin-picking campaign does: at a
uniformly random spot the open hand fits, or, after a sweep, at a random spot along
the heap the sweep leaves. The episode is :func:`simplehands.sim.episode.bin_episode`
with the spec's ``episode`` settings over it.

These are the grasps a bin-picking localizer learns from
(:mod:`simplehands.tasks.binpick.tables` says which preparations each strategy's
table holds); the mix is data in the spec, so the spec digest tells tables apart.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from simplehands.tables.generators.common import base_row, hand_of, objects_of
from simplehands.tables.spec import TableSpec


def draw_spot(
    preparation: str, limit: float, heap_x: float, *, rng: np.random.Generator
) -> tuple[float, float]:
    """Where a blind grasp after ``preparation`` goes (world xy, m).

    Parameters
    ----------
    preparation : str
        ``none``, ``shake``, ``sweep`` or ``shake+sweep``.
    limit : float, m
        The open hand fits anywhere in ``[-limit, limit]^2`` (bin centre at the origin).
    heap_x : float, m
        Where a sweep leaves the hand over the heap.
    rng : numpy.random.Generator
    """
    if "sweep" in preparation:
        # The heap runs along the wall the sweep pushed the parts to: only y is blind.
        return (heap_x, float(rng.uniform(-limit, limit)))
    x, y = rng.uniform(-limit, limit, size=2)
    return (float(x), float(y))


def draw_preparation(preparations: tuple[str, ...], *, rng: np.random.Generator) -> str:
    """One of ``preparations``, evenly; a single one draws nothing from ``rng``."""
    if len(preparations) == 1:
        return preparations[0]
    return preparations[int(rng.integers(len(preparations)))]


#: Second spawn-key entry of the bins' seed streams (samples' keys have one entry).
BIN_STREAM = 0xB1


def table_bin_seed(seed: int, bin_index: int) -> int:
    """Drop seed of bin ``bin_index`` of a table with root ``seed`` (grasps_per_bin > 1):
    its own stream, apart from every sample's ``SeedSequence(seed, spawn_key=(i,))``."""
    ss = np.random.SeedSequence(seed, spawn_key=(bin_index, BIN_STREAM))
    return int(ss.generate_state(1)[0] & 0x7FFFFFFF)


def sample(spec: TableSpec, sample_id: int, *, rng: np.random.Generator) -> dict[str, Any]:
    """One bin-attempt row: a bin, a preparation and a spot, one attempt.

    With ``spec.grasps_per_bin == 1`` every sample drops a fresh bin; otherwise bin
    ``sample_id // grasps_per_bin`` of the table is dropped and prepared once per
    process (a snapshot, :mod:`simplehands.sim.snapshot`) and each of its samples
    grasps it at its own spot.
    """
    from simplehands.sim.episode import bin_episode
    from simplehands.sim.scene import SceneSpec
    from simplehands.sim.session import BinSession
    from simplehands.sim.snapshot import bin_session, bin_snapshot

    hand = hand_of(spec)
    row = base_row(spec, hand)
    scene = SceneSpec(kind="bin", objects=objects_of(spec), friction=spec.friction)
    episode = bin_episode(**spec.episode)
    extra_steps, extra_time = 0, 0.0
    if spec.grasps_per_bin == 1:
        # A fresh bin every sample; its seed also drives the attempt's encoder noise.
        bin_seed = int(rng.integers(0, 2**31 - 1))
        session = BinSession(hand, scene, episode=episode)
        episode_rng = np.random.default_rng(bin_seed)
        ok = session.fill(rng=episode_rng)
        preparation = draw_preparation(spec.preparations, rng=rng)
        xy = draw_spot(preparation, session.reach_limit, session.heap_x, rng=rng)
        att = session.attempt(
            xy, shake="shake" in preparation, sweep="sweep" in preparation, rng=episode_rng
        )
    else:
        bin_seed = table_bin_seed(spec.seed, sample_id // spec.grasps_per_bin)
        session = bin_session(hand, scene, episode)
        preparation = draw_preparation(spec.preparations, rng=rng)
        xy = draw_spot(preparation, session.reach_limit, session.heap_x, rng=rng)
        shake, sweep = "shake" in preparation, "sweep" in preparation
        snap = bin_snapshot(hand, scene, episode, bin_seed=bin_seed, shake=shake, sweep=sweep)
        session.restore(snap)
        ok = snap.ok
        att = session.attempt(xy, rng=rng)
        # A row's steps and time are its attempt's, preparation included (as with a
        # fresh bin), though the preparation ran once for the bin.
        drop = bin_snapshot(hand, scene, episode, bin_seed=bin_seed)
        extra_steps, extra_time = snap.steps - drop.steps, snap.sim_time - drop.sim_time
    n_held = att.n_held
    poses = att.object_poses
    single = int(np.argmax(att.held)) if n_held == 1 else -1
    row |= {
        "bin_seed": bin_seed,
        "init_pose": None,
        "grasp_xy_yaw": [att.xy[0], att.xy[1], 0.0],
        "encoders": [float(v) for v in att.encoders],
        "preparation": preparation,
        "closed_encoders": [float(v) for v in att.closed_encoders],
        "actuator": None if math.isnan(att.actuator) else float(att.actuator),
        "wrist_load": None if math.isnan(att.wrist_load) else float(att.wrist_load),
        "final_poses": [[float(v) for v in p] for p in poses],
        "held": [bool(h) for h in att.held],
        "n_held": n_held,
        "final_pose": [float(v) for v in poses[single]] if single >= 0 else None,
        "contacts": [],
        "success": n_held == 1,
        "energy": None,
        "status": att.status if ok else "diverged",
        "steps": int(att.steps) + extra_steps,
        "sim_time": float(att.sim_time) + extra_time,
    }
    return row
