"""MuJoCo steps and CPU time of every phase of a shake+sweep bin grasp; writes JSON.

Run as a script (``python benchmarks/bench_phases.py --grasps 8 --out phases.json``).
Each grasp drops 10 cylinders into a fresh bin (seed = grasp index), shakes, sweeps,
reaches at the heap, closes and withdraws with ``bin_hand()`` and ``bin_episode()``,
as a bin-table row does without snapshots, and records the steps and the CPU time
(``time.process_time``) of each phase; a table with snapshots pays the first three
once per bin (``grasps_per_bin``).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path
from typing import Any

import numpy as np

from _provenance import provenance
from simplehands.geometry import parse_object_counts
from simplehands.hands.simple_hand import bin_hand
from simplehands.sim import BIN_FRICTION, SceneSpec, bin_episode, close, reach, withdraw
from simplehands.sim.prep import drop_objects, shake_bin, sweep_bin
from simplehands.sim.session import BinSession

PHASES = ("drop", "shake", "sweep", "reach", "close", "withdraw")


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grasps", type=int, default=8)
    ap.add_argument(
        "--out", default=str(Path(__file__).resolve().parent / "results" / "bench_phases.json")
    )
    ap.add_argument("--episode", default="{}", help="JSON: bin_episode() overrides")
    args = ap.parse_args(argv)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    hand, ep = bin_hand(), bin_episode(**json.loads(args.episode))
    scene = SceneSpec(kind="bin", objects=parse_object_counts("cylinder:10"), friction=BIN_FRICTION)
    speed, offset = ep.effective_sweep_speed, ep.sweep_grasp_offset
    steps = {p: 0 for p in PHASES}
    cpu = {p: 0.0 for p in PHASES}
    for seed in range(args.grasps):
        s = BinSession(hand, scene, episode=ep)
        r = s.runner
        rng = np.random.default_rng(seed)
        heap = (s.heap_x, 0.0)
        calls: dict[str, Any] = {
            "drop": lambda: drop_objects(r, rng=rng, settle_time=ep.bin_settle_time),  # noqa: B023
            "shake": lambda: shake_bin(r),  # noqa: B023
            "sweep": lambda: sweep_bin(r, speed=speed, grasp_offset=offset),  # noqa: B023
            "reach": lambda: reach(r, ep, xy=heap),  # noqa: B023
            "close": lambda: close(r, ep),  # noqa: B023
            "withdraw": lambda: withdraw(r, ep),  # noqa: B023
        }
        for p in PHASES:
            s0, c0 = r.steps, time.process_time()
            calls[p]()
            steps[p] += r.steps - s0
            cpu[p] += time.process_time() - c0
    total = sum(steps.values())
    doc = {
        "benchmark": "bench_phases",
        "provenance": provenance(),
        "grasps": args.grasps,
        "episode": json.loads(args.episode),
        "machine": {"platform": platform.platform(), "load_before": os.getloadavg()},
        "phases": {
            p: {
                "steps": steps[p] / args.grasps,
                "share": steps[p] / total,
                "cpu_ms": 1e3 * cpu[p] / args.grasps,
            }
            for p in PHASES
        },
        "steps_per_grasp": total / args.grasps,
    }
    with open(args.out, "w", encoding="utf-8") as f:
        json.dump(doc, f, indent=2)
    for p, v in doc["phases"].items():
        print(
            f"{p:9s} {v['steps']:7.0f} steps {100 * v['share']:5.1f} %  {v['cpu_ms']:7.1f} ms CPU"
        )


if __name__ == "__main__":
    main()
