"""Episode-loop overhead over bare ``mj_step`` on the same step sequence; writes JSON.

Run as a script (``python benchmarks/bench_overhead.py --out overhead.json``; with
``PYTHONPATH=<baseline>/src`` for the baseline). For each seed it runs a grasp once
recording the state before every control chunk, runs it again timed (the same
trajectory: the outcome is checked to be identical), and replays the recorded chunks
with bare ``mujoco.mj_step`` (state set before each chunk, so the engine does exactly
the same work with no Python in between but a loop). The ratio of the episode's time
to the replay's is the loop's overhead: settle detection, divergence checks and phase
logic. Times are CPU times (``time.process_time``: on a shared machine the time a
process waits for a core is not counted) and the runs of a seed are adjacent, so
load from other processes hits both alike; the JSON gives the ratio of the summed
times and the median of per-seed ratios.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from _provenance import provenance
from simplehands.geometry import make_object, parse_object_counts
from simplehands.hands import SimpleHandSpec
from simplehands.sim import SceneSpec, physics_for, run_grasp


def replay(hand: SimpleHandSpec, scene: SceneSpec, trace: list[Any], chunk: int) -> float:
    model, data = physics_for(hand, scene)._handles()
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    t0 = time.process_time()
    for state in trace:
        mujoco.mj_setState(model, data, state, spec)
        mujoco.mj_step(model, data, nstep=chunk)
    return time.process_time() - t0


def measure(hand: SimpleHandSpec, scene: SceneSpec, seeds: int) -> dict[str, Any]:
    run_grasp(hand, scene, rng=np.random.default_rng(0))  # compile and warm up
    loops, bares, steps = [], [], []
    for seed in range(seeds):
        trace: list[Any] = []
        ref = run_grasp(hand, scene, rng=np.random.default_rng(seed), trace=trace)
        t0 = time.process_time()
        out = run_grasp(hand, scene, rng=np.random.default_rng(seed))
        loops.append(time.process_time() - t0)
        if not out.same_physics(ref):
            raise RuntimeError("the timed episode differs from the traced one")
        bares.append(replay(hand, scene, trace, 20))
        steps.append(out.steps)
    return {
        "episodes": seeds,
        "mean_steps": float(np.mean(steps)),
        "loop_over_bare": sum(loops) / sum(bares),
        "median_per_episode": statistics.median(a / b for a, b in zip(loops, bares, strict=True)),
        "best_over_best": min(loops) / min(bares),
    }


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--out", default=str(Path(__file__).resolve().parent / "results" / "bench_overhead.json")
    )
    ap.add_argument("--label", default="this code")
    ap.add_argument("--seeds", type=int, default=20)
    args = ap.parse_args(argv)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    hand = SimpleHandSpec()
    sphere = SceneSpec(kind="table", objects=((make_object("sphere"), 1),))
    bin10 = SceneSpec(kind="bin", objects=parse_object_counts("cylinder:10"))
    doc = {
        "benchmark": "bench_overhead",
        "provenance": provenance(),
        "label": args.label,
        "machine": {
            "platform": platform.platform(),
            "cpus": os.cpu_count(),
            "mujoco": mujoco.__version__,
            "load_before": os.getloadavg(),
        },
        "sphere": measure(hand, sphere, args.seeds),
        "bin": measure(hand, bin10, max(args.seeds // 4, 3)),
    }
    doc["machine"]["load_after"] = os.getloadavg()
    with open(args.out, "w", encoding="utf-8") as f:
        json.dump(doc, f, indent=2)
    for k in ("sphere", "bin"):
        r = doc[k]
        print(
            f"{args.label}: {k}: loop/bare {r['loop_over_bare']:.3f} (sums), "
            f"{r['median_per_episode']:.3f} (median), {r['best_over_best']:.3f} (best)"
        )


if __name__ == "__main__":
    main()
