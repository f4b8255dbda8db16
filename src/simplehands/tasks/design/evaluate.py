"""Scoring one hand design on common bins: capture, recognizability, stable poses.

:func:`evaluate_design` runs, for every seed, one blind grasp of each strategy
(``plain``: at a seeded random spot; ``shake+sweep``: over the heap after a shake and
a sweep) on a freshly dropped bin of that seed, so every design of a study sees the
same bins (common random numbers: the drop happens with the hand parked a metre
above the bin, so the settled bin does not depend on the hand).

The objectives (issue 12, item 1):

(a) ``p_one_<strategy>``: fraction of grasps holding exactly one part;
(b) recognizability from the encoders and the actuator only: a leave-one-out
    k-nearest-neighbour vote on the design's own grasps (its small table) says
    "one part" or not; ``precision`` = accepted grasps that hold one part,
    ``coverage`` = one-part grasps accepted. ``*_load`` repeats it with the wrist
    load as one more feature (the bin design's sensor);
(c) ``n_poses``: distinct held poses of single parts, the pose classes of
    :func:`~simplehands.localize.classes.find_pose_classes` at the campaign's
    tolerances (10 mm, 30 deg) with every straggler its own pose; fewer is better
    (the paper's criterion); a design that never holds one part gets
    :data:`NO_POSES`;
(d) ``friction``: the hand's friction (lower is closer to the paper).
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from simplehands.hands.registry import HandDesign

#: Spawn key of the study's bins, apart from the campaign's and the tables'.
DESIGN_KEY = 0x646573
STRATEGIES = ("plain", "shake+sweep")
#: n_poses of a design that holds no single part (worse than any that does).
NO_POSES = 20
#: Neighbours of the leave-one-out vote.
K_NEIGHBOURS = 3


def bin_seed_rngs(seed: int) -> tuple[np.random.Generator, np.random.Generator]:
    """Drop and action generators of study bin ``seed`` (the same for every design)."""
    drop, act = np.random.SeedSequence(seed, spawn_key=(DESIGN_KEY,)).spawn(2)
    return np.random.default_rng(drop), np.random.default_rng(act)


def run_grasps(
    design: HandDesign,
    seeds: Sequence[int],
    *,
    objects: str = "cylinder:10",
    scene_friction: float | None = None,
) -> list[dict[str, Any]]:
    """One grasp per (seed, strategy): readings and truth, one dict each."""
    from simplehands.sim.episode import bin_episode
    from simplehands.sim.session import BinSession
    from simplehands.tasks.binpick import check_bin

    scene = check_bin(objects, scene_friction)
    episode = bin_episode(**design.episode_overrides())
    rows = []
    for seed in seeds:
        for strategy in STRATEGIES:
            drop_rng, act_rng = bin_seed_rngs(seed)
            session = BinSession(design.hand, scene, episode=episode)
            ok = session.fill(rng=drop_rng)
            lim = session.reach_limit
            u = act_rng.uniform(-1.0, 1.0, size=2)  # the same draw for every design
            if strategy == "plain":
                xy = (float(u[0] * lim), float(u[1] * lim))
                att = session.attempt(xy, rng=act_rng)
            else:
                xy = (session.heap_x, float(u[1] * lim))
                att = session.attempt(xy, shake=True, sweep=True, rng=act_rng)
            n_held = int(att.n_held) if ok else 0
            single = int(np.argmax(att.held)) if n_held == 1 else -1
            rows.append(
                {
                    "seed": int(seed),
                    "strategy": strategy,
                    "status": att.status if ok else "diverged",
                    "n_held": n_held,
                    "encoders": np.asarray(att.encoders, dtype=float),
                    "actuator": float(att.actuator),
                    "wrist_load": float(att.wrist_load),
                    "pose": (
                        np.asarray(att.object_poses[single], dtype=float)
                        if single >= 0
                        else np.full(7, np.nan)
                    ),
                    "sim_time": float(att.sim_time),
                }
            )
    return rows


def loo_accepts(features: NDArray[np.float64], single: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """Leave-one-out k-NN vote: accept a grasp as "one part" when most of its
    :data:`K_NEIGHBOURS` nearest other grasps (Euclidean, rad and scaled N) held one.

    Parameters
    ----------
    features : (n, f) float
    single : (n,) bool
        Which grasps held exactly one part.

    Returns
    -------
    (n,) bool
        Accepted; never for a grasp with non-finite features, none if n <= k.
    """
    n = len(single)
    ok = np.all(np.isfinite(features), axis=1)
    accept = np.zeros(n, bool)
    idx = np.flatnonzero(ok)
    if len(idx) <= K_NEIGHBOURS:
        return accept
    x = features[idx]
    d = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=2)
    np.fill_diagonal(d, np.inf)
    near = np.argsort(d, axis=1)[:, :K_NEIGHBOURS]
    votes = single[idx][near].sum(axis=1)
    accept[idx] = votes * 2 > K_NEIGHBOURS
    return accept


def _precision_coverage(
    accept: NDArray[np.bool_], single: NDArray[np.bool_]
) -> tuple[float, float]:
    precision = float((accept & single).sum() / accept.sum()) if accept.any() else 0.0
    coverage = float((accept & single).sum() / single.sum()) if single.any() else 0.0
    return precision, coverage


def count_poses(poses: NDArray[np.float64], obj: Any) -> int:
    """Distinct held poses of single parts: pose classes (10 mm, 30 deg, modulo the
    part's symmetry), every pose that joins no class counted as its own."""
    from simplehands.localize.classes import find_pose_classes

    poses = poses[np.all(np.isfinite(poses), axis=1)]
    if len(poses) == 0:
        return NO_POSES
    classes = find_pose_classes(
        poses, obj.symmetry, position_tol=0.01, angle_tol=math.radians(30.0), min_size=1
    )
    return int(classes.n_classes + (classes.labels < 0).sum())


def score(rows: list[dict[str, Any]], obj: Any, friction: float) -> dict[str, float]:
    """The objectives and diagnostics of a design's grasps (module docstring)."""
    out: dict[str, float] = {}
    for strategy in STRATEGIES:
        mine = [r for r in rows if r["strategy"] == strategy]
        n = max(len(mine), 1)
        key = strategy.replace("+", "_")
        out[f"p_one_{key}"] = sum(r["n_held"] == 1 for r in mine) / n
        out[f"p_two_{key}"] = sum(r["n_held"] >= 2 for r in mine) / n
        out[f"timeouts_{key}"] = sum(r["status"] == "timeout" for r in mine) / n
    single = np.array([r["n_held"] == 1 for r in rows], bool)
    enc = np.array([np.append(r["encoders"], r["actuator"]) for r in rows], float)
    # The load in units of a part's weight scale: ~0.27 N a cylinder reads as ~0.3 rad.
    load = np.array([[r["wrist_load"]] for r in rows], float)
    for suffix, feats in (("", enc), ("_load", np.hstack([enc, load]))):
        precision, coverage = _precision_coverage(loo_accepts(feats, single), single)
        out[f"precision{suffix}"] = precision
        out[f"coverage{suffix}"] = coverage
        out[f"recognizability{suffix}"] = precision * coverage
        # Estimated success per attempt of the best strategy: held one and accepted.
        best = max(out["p_one_plain"], out["p_one_shake_sweep"])
        out[f"success_est{suffix}"] = best * coverage * precision
    out["n_poses"] = float(count_poses(np.array([r["pose"] for r in rows]), obj))
    out["friction"] = float(friction)
    out["diverged"] = sum(r["status"] == "diverged" for r in rows) / max(len(rows), 1)
    return out


def evaluate_design(
    design: HandDesign,
    seeds: Sequence[int],
    *,
    objects: str = "cylinder:10",
    scene_friction: float | None = None,
) -> dict[str, float]:
    """Run and score a design on the bins of ``seeds`` (module docstring).

    Returns
    -------
    dict
        ``p_one_plain``, ``p_one_shake_sweep``, ``precision``, ``coverage``,
        ``recognizability`` (their product), the same with ``_load``,
        ``success_est``(``_load``), ``n_poses``, ``friction``, ``p_two_*``,
        ``timeouts_*``, ``diverged``, ``grasps``, ``wall_s``.
    """
    from simplehands.tasks.binpick import check_bin

    t0 = time.perf_counter()
    rows = run_grasps(design, seeds, objects=objects, scene_friction=scene_friction)
    obj = check_bin(objects, scene_friction).objects[0][0]
    out = score(rows, obj, design.hand.friction)
    out["grasps"] = float(len(rows))
    out["wall_s"] = time.perf_counter() - t0
    return out
