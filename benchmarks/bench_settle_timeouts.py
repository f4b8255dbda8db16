"""Why settle phases run to their timeout: which speed stays above its threshold.

::

    python benchmarks/bench_settle_timeouts.py --bins 8 --grasps 4 --out timeouts.json

Grasps shake+swept snapshot bins (10 cylinders, ``bin_hand()``, ``bin_episode()``)
at random heap spots, with the settle test wrapped to record, every control chunk,
the largest hand-joint speed, the palm speed and the largest touching-object speed.
For each phase (close, lift) that times out it records, over its last second (25
chunks), the fraction of chunks where each speed was above its threshold and how far
the hand joints (fingers, shaft, wrist yaw) moved: a close whose fingers still creep
cannot end earlier without changing the encoder reading.
"""

from __future__ import annotations

import argparse
import json
import math
import os
from typing import Any

import numpy as np

import simplehands.sim.episode as episode_mod
from simplehands.geometry import parse_object_counts
from simplehands.hands.simple_hand import bin_hand
from simplehands.sim import BIN_FRICTION, SceneSpec, bin_episode
from simplehands.sim.snapshot import bin_session, bin_snapshot

LOG: list[tuple[bool, list[tuple[float, float, float, float, np.ndarray]]]] = []
_settle = episode_mod._settle


def _traced(runner: Any, ep: Any, start: float) -> bool:
    ph = runner.physics
    h = ph.n_hand_angles
    rec: list[tuple[float, float, float, float, np.ndarray]] = []
    state = {"x": ph.settle_sample(), "t": ph.time}
    det = episode_mod.SettleDetector(ep.settle, start)

    def done() -> bool:
        t = ph.time
        if t + runner.chunk_time < start:
            return False
        x1 = ph.settle_sample()
        dt = max(t - state["t"], 1e-12)
        st = x1 - state["x"]
        state["x"], state["t"] = x1, t
        joint = float(np.abs(st[:h]).max()) / dt
        palm = float(np.sqrt((st[h : h + 3] ** 2).sum())) / dt
        o = np.fmax(st[h + 3 :] * st[h + 3 :], 0.0).reshape(-1, 3).sum(axis=1)
        obj = math.sqrt(float(o.max())) / dt if o.size else 0.0
        rec.append((t, joint, palm, obj, x1[:h].copy()))
        return det.update(t, joint, max(palm, obj), palm)

    ok = runner.run_until(done, start - ph.time + ep.settle.timeout)
    LOG.append((ok, rec))
    return ok


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bins", type=int, default=8)
    ap.add_argument("--grasps", type=int, default=4)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    episode_mod._settle = _traced
    hand, ep = bin_hand(), bin_episode()
    c = ep.settle
    scene = SceneSpec(kind="bin", objects=parse_object_counts("cylinder:10"), friction=BIN_FRICTION)
    rng = np.random.default_rng(args.seed)
    phases: list[dict[str, Any]] = []
    for b in range(args.bins):
        snap = bin_snapshot(hand, scene, ep, bin_seed=100 + b, shake=True, sweep=True)
        session = bin_session(hand, scene, ep)
        for g in range(args.grasps):
            session.restore(snap)
            LOG.clear()
            y = float(rng.uniform(-0.03, 0.03))
            att = session.attempt((session.heap_x, y), rng=np.random.default_rng(g))
            for k, (ok, rec) in enumerate(LOG):
                entry: dict[str, Any] = {
                    "bin": b,
                    "grasp": g,
                    "phase": "close" if k == 0 else "lift",
                    "timed_out": not ok,
                    "chunks": len(rec),
                    "n_held": int(att.n_held),
                }
                if not ok:
                    tail = np.array([r[1:4] for r in rec[-25:]])
                    enc = np.array([r[4] for r in rec])
                    entry |= {
                        "frac_above_joint": float((tail[:, 0] > c.joint_speed).mean()),
                        "frac_above_palm": float((tail[:, 1] > c.linear_speed).mean()),
                        "frac_above_object": float((tail[:, 2] > c.linear_speed).mean()),
                        "hand_joint_motion_last_second_rad": (enc[-1] - enc[-25]).tolist(),
                    }
                phases.append(entry)
    summary = {
        p: {
            "phases": sum(e["phase"] == p for e in phases),
            "timed_out": sum(e["phase"] == p and e["timed_out"] for e in phases),
            "timed_out_with_hand_moving": sum(
                e["phase"] == p and e["timed_out"] and e["frac_above_joint"] > 0.5 for e in phases
            ),
        }
        for p in ("close", "lift")
    }
    doc = {"benchmark": "bench_settle_timeouts", "load": os.getloadavg(), "summary": summary}
    doc["phases"] = phases
    with open(args.out, "w", encoding="utf-8") as f:
        json.dump(doc, f, indent=2)
    print(json.dumps(summary, indent=2))


if __name__ == "__main__":
    main()
