"""How fast the dropped bin's objects still move, chunk by chunk; writes JSON.

Run as a script (``python benchmarks/bench_drop_rest.py --bins 3 --out drop_rest.json``):
drops 10 cylinders (``bin_hand()``, ``BIN_FRICTION``) as a bin table does, and records
after every control chunk of the settle (and 0.5 s past its ``bin_settle_time``) the
largest mean object speed over the chunk (displacement / chunk time). It tells whether
a velocity test could end the drop's settle before its fixed time.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from _provenance import provenance
from simplehands.geometry import parse_object_counts
from simplehands.hands.simple_hand import bin_hand
from simplehands.sim import BIN_FRICTION, SceneSpec, bin_episode
from simplehands.sim.prep import drop_objects
from simplehands.sim.session import BinSession


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bins", type=int, default=3)
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    hand, ep = bin_hand(), bin_episode()
    scene = SceneSpec(kind="bin", objects=parse_object_counts("cylinder:10"), friction=BIN_FRICTION)
    out = []
    for seed in range(args.bins):
        s = BinSession(hand, scene, episode=ep)
        r, ph = s.runner, s.physics
        drop_objects(r, rng=np.random.default_rng(seed), settle_time=0.0)  # placed, not run
        prev, speeds = ph.object_positions(), []
        for _ in range(round((ep.bin_settle_time + 0.5) / r.chunk_time)):
            r.chunk()
            cur = ph.object_positions()
            speeds.append(float(np.linalg.norm(cur - prev, axis=1).max() / r.chunk_time))
            prev = cur
        out.append({"seed": seed, "max_object_speed": speeds})
        print(seed, " ".join(f"{v:.3f}" for v in speeds))
    doc = {
        "benchmark": "bench_drop_rest",
        "provenance": provenance(),
        "chunk_time": r.chunk_time,
        "bin_settle_time": ep.bin_settle_time,
        "bins": out,
    }
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(doc, indent=2), encoding="utf-8")


if __name__ == "__main__":
    main()
