"""Is the bin design at a plateau? One-change variations of a shake+sweep grasp.

A measurement script, not a test. Bin picking succeeds at most as often as a grasp
holds exactly one part, so a strategy beyond the paper that is to beat shake+sweep
by much must raise that capture rate. This script measures it for the bin design and
for variations that change one thing each: a hand field, an episode field, the shake
or the sweep, the wrist yaw of the grasp (``yaw`` in degrees; at 36 deg one of the five fingers
points at the heap, at 0 the heap meets a gap between two), or where along the heap
the hand grasps (``y`` in mm; by default uniformly at random along it)::

    python benchmarks/capture_variations.py --seeds 200 --workers 2
    python benchmarks/capture_variations.py --seeds 200 --only base,yaw36

Every grasp is the campaign's first attempt on a bin: a fresh drop of 6 to 10
cylinders (the count drawn per seed, as a campaign's bin goes from full to half
full), a shake, a sweep, a blind grasp over the heap at a random spot along it,
close, withdraw. Seed ``s`` gives the same bin in every variation, but a grasp is
chaotic (the same bin grasped 1 mm apart can end with zero parts or one), so read
the differences against the Wilson 95 % intervals printed, not as paired.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import mujoco
import numpy as np

from simplehands.geometry import parse_object_counts
from simplehands.hands import bin_hand
from simplehands.sim import BIN_FRICTION, SceneSpec, bin_episode
from simplehands.sim.episode import close, held_objects, reach, withdraw
from simplehands.sim.prep import shake_bin, sweep_bin
from simplehands.sim.runner import Diverged
from simplehands.sim.session import BinSession
from simplehands.tasks.binpick.score import wilson_interval

#: name -> overrides: ``hand`` (bin_hand fields), ``episode`` (bin_episode fields),
#: ``shake`` / ``sweep`` (keyword arguments of sim.prep's functions), ``yaw`` (deg),
#: ``y`` (mm, the grasp's spot along the heap).
VARIATIONS: dict[str, dict[str, Any]] = {
    "base": {},
    "yaw36": {"yaw": 36.0},
    "heap y = 0": {"y": 0.0},
    "heap y = -15 mm": {"y": -15.0},
    "heap y = +15 mm": {"y": 15.0},
    "sweep 1 pass": {"sweep": {"passes": 1}},
    "sweep 3 passes": {"sweep": {"passes": 3}},
    "sweep clearance 15 mm": {"sweep": {"clearance": 0.015}},
    "shake 20 mm": {"shake": {"amplitude": 0.02}},
    "shake 2 s at 5 Hz": {"shake": {"duration": 2.0, "frequency": 5.0}},
    "reach depth 10 mm": {"episode": {"reach_depth": 0.01}},
    "reach depth 35 mm": {"episode": {"reach_depth": 0.035}},
    "grasp offset 0": {"episode": {"sweep_grasp_offset": 0.0}},
    "grasp offset 35 mm": {"episode": {"sweep_grasp_offset": 0.035}},
    "close 1.0 s": {"hand": {"close_time": 1.0}},
    "close 2.5 s": {"hand": {"close_time": 2.5}},
    "motor 2x stiffer": {"hand": {"motor_stiffness": 0.04}},
    "6 fingers": {"hand": {"n_fingers": 6}},
    "fingers 90 mm": {"hand": {"finger_length": 0.09}},
    "friction 1.0": {"hand": {"friction": 1.0}},
}


def fresh_bin(
    seed: int, hand: dict[str, Any] | None = None, episode: dict[str, Any] | None = None
) -> tuple[BinSession, np.random.Generator] | None:
    """The bin of ``seed`` (6 to 10 cylinders, the count drawn per seed), dropped, and
    the generator that goes on drawing its blind spots; None if the drop diverged.

    ``hand`` and ``episode`` override fields of ``bin_hand()`` and ``bin_episode()``.
    """
    rng = np.random.default_rng([seed, 11])
    n_parts = int(rng.integers(6, 11))
    scene = SceneSpec(
        kind="bin", objects=parse_object_counts(f"cylinder:{n_parts}"), friction=BIN_FRICTION
    )
    ep = bin_episode(**(episode or {}))
    session = BinSession(bin_hand(**(hand or {})), scene, episode=ep)
    return (session, rng) if session.fill(rng=rng) else None


def map_blocks(job: Callable[[Any], list[Any]], jobs: list[Any], workers: int) -> list[Any]:
    """``job`` over ``jobs`` (in a spawned process pool when ``workers`` > 1), its
    lists of results concatenated in the order of ``jobs``."""
    out: list[Any] = []
    if workers > 1:
        import multiprocessing

        ctx = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(workers, mp_context=ctx) as pool:
            for r in pool.map(job, jobs):
                out.extend(r)
    else:
        for j in jobs:
            out.extend(job(j))
    return out


def grasp(variation: dict[str, Any], seed: int) -> int:
    """Parts held after one shake+sweep grasp on the bin of ``seed``."""
    made = fresh_bin(seed, variation.get("hand"), variation.get("episode"))
    if made is None:
        return -1
    session, rng = made
    ep = session.episode
    runner = session.runner
    try:
        shake_bin(runner, **variation.get("shake", {}))
        sweep = {"speed": ep.reach_speed, "grasp_offset": ep.sweep_grasp_offset}
        sweep_bin(runner, **(sweep | variation.get("sweep", {})))
        lim = session.reach_limit
        y = float(rng.uniform(-lim, lim))  # drawn always: the same stream either way
        xy = (session.heap_x, 1e-3 * variation["y"] if "y" in variation else y)
        reach(runner, ep, xy=xy, yaw=math.radians(variation.get("yaw", 0.0)))
        close(runner, ep)
        z_before = session.physics.object_positions()[:, 2].copy()
        withdraw(runner, ep)
    except (Diverged, mujoco.FatalError):  # a diverged grasp: counted apart
        return -1
    return int(np.count_nonzero(held_objects(session.physics, z_before, ep)))


def _job(args: tuple[str, int, int]) -> list[tuple[str, int]]:
    name, first, n = args
    return [(name, grasp(VARIATIONS[name], s)) for s in range(first, first + n)]


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=200)
    ap.add_argument("--first-seed", type=int, default=1000)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--only", default="", help="Comma-separated variation names.")
    args = ap.parse_args(argv)
    names = [n.strip() for n in args.only.split(",") if n.strip()] or list(VARIATIONS)
    for n in names:
        if n not in VARIATIONS:
            ap.error(f"--only: unknown variation {n!r}; known: {', '.join(VARIATIONS)}")
    t0 = time.perf_counter()
    # Blocks of 25 seeds a task, so that two workers share every variation's work.
    jobs = [
        (n, s, min(25, args.first_seed + args.seeds - s))
        for n in names
        for s in range(args.first_seed, args.first_seed + args.seeds, 25)
    ]
    held: dict[str, list[int]] = {n: [] for n in names}
    for name, h in map_blocks(_job, jobs, args.workers):
        held[name].append(h)
    print(f"{'variation':24s} {'grasps':>6s} {'none':>6s} {'one':>6s} {'95% CI':>15s} {'2+':>6s}")
    for name in names:
        h = np.array(held[name])
        ok = h[h >= 0]
        one = int(np.count_nonzero(ok == 1))
        lo, hi = wilson_interval(one, ok.size)
        row = {
            "variation": name,
            "overrides": VARIATIONS[name],
            "grasps": int(ok.size),
            "diverged": int(np.count_nonzero(h < 0)),
            "none": float(np.mean(ok == 0)),
            "one": one / ok.size,
            "ci95": [lo, hi],
            "two_or_more": float(np.mean(ok >= 2)),
        }
        print(
            f"{name:24s} {ok.size:6d} {row['none']:6.1%} {row['one']:6.1%} "
            f"[{lo:5.1%}, {hi:5.1%}] {row['two_or_more']:6.1%}   {json.dumps(row['overrides'])}",
            flush=True,
        )
    print(f"{time.perf_counter() - t0:.0f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
