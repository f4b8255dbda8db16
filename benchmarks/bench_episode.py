"""Episode loop cost against bare MuJoCo stepping, and episodes per second.

Run as a script (``python benchmarks/bench_episode.py``); every ratio is measured in
one run on the same model:

1. loop overhead: the wall time of ``run_grasp`` over bare ``mujoco.mj_step`` calls
   replaying the identical trajectory (state restored before each 10-step chunk, so
   the engine does exactly the same work; the bare loop has no settle detector, no
   divergence checks, no phase logic);
2. episodes per second on one core for the single sphere (table scene) and for the
   10-cylinder bin;
3. the settle detector against a fixed-length episode (each settle phase run to its
   full time limit).
"""

from __future__ import annotations

import os
import platform
import statistics
import time

import mujoco
import numpy as np

from simplehands.geometry import make_object, parse_object_counts
from simplehands.hands import SimpleHandSpec
from simplehands.sim import EpisodeSpec, SceneSpec, SettleCriteria, physics_for, run_grasp

REPEATS = int(os.environ.get("BENCH_REPEATS", "20"))


def replay_time(hand: SimpleHandSpec, scene: SceneSpec, trace: list[object], chunk: int) -> float:
    """Wall time of bare mj_step over the traced chunks (state set before each)."""
    ph = physics_for(hand, scene)
    model, data = ph._handles()
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    t0 = time.perf_counter()
    for state in trace:
        mujoco.mj_setState(model, data, state, spec)
        mujoco.mj_step(model, data, nstep=chunk)
    return time.perf_counter() - t0


def measure(name: str, hand: SimpleHandSpec, scene: SceneSpec, repeats: int) -> None:
    ep = EpisodeSpec()
    run_grasp(hand, scene, rng=np.random.default_rng(0))  # compile and warm up
    plain, replays, steps = [], [], []
    for seed in range(repeats):
        # Adjacent in time, so that load from other processes hits both alike.
        trace: list[object] = []
        out = run_grasp(hand, scene, rng=np.random.default_rng(seed), trace=trace)
        t0 = time.perf_counter()
        again = run_grasp(hand, scene, rng=np.random.default_rng(seed))
        plain.append(time.perf_counter() - t0)
        assert again.same_physics(out)
        steps.append(out.steps)
        replays.append(replay_time(hand, scene, trace, ep.steps_per_chunk(scene.timestep)))
    ratio = statistics.median(p / r for p, r in zip(plain, replays, strict=True))
    # The least-disturbed runs: on a shared machine the minima are the steadiest.
    best_ratio = min(plain) / min(replays)
    fixed = EpisodeSpec(settle=SettleCriteria(joint_speed=1e-12, linear_speed=1e-12, timeout=1.0))
    fixed_walls, fixed_steps = [], []
    for seed in range(repeats):
        t0 = time.perf_counter()
        out = run_grasp(hand, scene, rng=np.random.default_rng(seed), episode=fixed)
        fixed_walls.append(time.perf_counter() - t0)
        fixed_steps.append(out.steps)
    med = statistics.median
    rate = med(steps) / med(replays) / 1e3
    print(f"{name}: {med(steps):.0f} steps an episode, {rate:.0f} k steps/s bare")
    print(
        f"  episode loop / bare mj_step on the same trajectory: {best_ratio:.3f}x (best runs),"
        f" {ratio:.3f}x (median of per-episode ratios)"
    )
    print(f"  episodes per second (one core): {1.0 / med(plain):.1f}")
    print(
        f"  fixed-length episode ({med(fixed_steps):.0f} steps): {1.0 / med(fixed_walls):.1f}/s;"
        f" the settle detector is {med(fixed_walls) / med(plain):.2f}x faster"
    )


def main() -> None:
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, mujoco {mujoco.__version__}")
    hand = SimpleHandSpec()
    sphere = SceneSpec(kind="table", objects=((make_object("sphere"), 1),))
    bin10 = SceneSpec(kind="bin", objects=parse_object_counts("cylinder:10"))
    measure("single sphere (table)", hand, sphere, REPEATS)
    measure("10-cylinder bin", hand, bin10, max(REPEATS // 4, 3))


if __name__ == "__main__":
    main()
