"""Steps per grasp phase and parts held for variants of the bin episode; writes JSON.

Run as a script::

    python benchmarks/bench_grasp_variants.py --bins 6 --grasps 5 \\
        --variants "base;reach_speed=0.4;close_time=1.0" --out variants.json

Every variant grasps the same shaken and swept bins (10 cylinders, ``bin_hand()``,
snapshots made with ``bin_episode()``) at the same spots along the heap, so the steps
of the reach, close and withdraw and the parts held are paired across variants; a
variant is ``name=value`` overrides of :func:`~simplehands.sim.bin_episode`, joined
with ``,`` (``base``: none). A pilot: outcome statistics need ``bench_bin_table.py``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import time
from pathlib import Path
from typing import Any

import numpy as np

from _provenance import provenance
from simplehands.geometry import parse_object_counts
from simplehands.hands.simple_hand import bin_hand
from simplehands.sim import BIN_FRICTION, SceneSpec, bin_episode, close, reach, withdraw
from simplehands.sim.episode import held_objects
from simplehands.sim.snapshot import bin_session, bin_snapshot

PHASES = ("reach", "close", "withdraw")


def parse_variant(text: str) -> dict[str, Any]:
    """``"a=1,b=2"`` -> ``{"a": 1.0, "b": 2.0}`` (``base``: no override)."""
    if text.strip() in ("", "base"):
        return {}
    out: dict[str, Any] = {}
    for item in text.split(","):
        k, v = item.split("=")
        out[k.strip()] = float(v)
    return out


def episode_of(overrides: dict[str, Any]) -> Any:
    """``bin_episode()`` with the overrides; ``settle.NAME`` keys change its settle
    criteria (the rest of them as ``bin_episode()`` has them)."""
    over = {k: v for k, v in overrides.items() if not k.startswith("settle.")}
    settle = {k[7:]: v for k, v in overrides.items() if k.startswith("settle.")}
    if settle:
        over["settle"] = dataclasses.replace(bin_episode().settle, **settle)
    return bin_episode(**over)


def run_variant(name: str, bins: int, grasps: int) -> dict[str, Any]:
    hand, base = bin_hand(), bin_episode()
    scene = SceneSpec(kind="bin", objects=parse_object_counts("cylinder:10"), friction=BIN_FRICTION)
    ep = episode_of(parse_variant(name))
    steps = {p: 0 for p in PHASES}
    cpu = 0.0
    held: list[int] = []
    timeouts = 0
    for b in range(bins):
        snap = bin_snapshot(hand, scene, base, bin_seed=1000 + b, shake=True, sweep=True)
        session = bin_session(hand, scene, ep)
        spots = np.random.default_rng(b).uniform(-1.0, 1.0, size=grasps)
        for u in spots:
            session.restore(snap)
            r, ph = session.runner, session.physics
            at = (session.heap_x, float(u) * session.reach_limit)
            c0 = time.process_time()
            s0 = r.steps
            reach(r, ep, xy=at)
            steps["reach"] += r.steps - s0
            s0 = r.steps
            ok = close(r, ep)
            steps["close"] += r.steps - s0
            z = ph.object_positions()[:, 2].copy()
            s0 = r.steps
            ok = withdraw(r, ep) and ok
            steps["withdraw"] += r.steps - s0
            cpu += time.process_time() - c0
            held.append(int(np.count_nonzero(held_objects(ph, z, ep))))
            timeouts += not ok
    n = bins * grasps
    h = np.minimum(held, 2)
    return {
        "variant": name,
        "grasps": n,
        "steps": {p: steps[p] / n for p in PHASES},
        "grasp_steps": sum(steps.values()) / n,
        "cpu_ms": 1e3 * cpu / n,
        "held_counts": {k: int(np.sum(h == i)) for i, k in enumerate(("0", "1", "2+"))},
        "held": held,
        "timeouts": timeouts,
    }


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bins", type=int, default=6)
    ap.add_argument("--grasps", type=int, default=5)
    ap.add_argument("--variants", default="base")
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    doc: dict[str, Any] = {
        "benchmark": "bench_grasp_variants",
        "provenance": provenance(),
        "load_before": os.getloadavg(),
        "bins": args.bins,
        "grasps_per_bin": args.grasps,
        "results": [],
    }
    for name in args.variants.split(";"):
        r = run_variant(name, args.bins, args.grasps)
        doc["results"].append(r)
        with open(args.out, "w", encoding="utf-8") as f:
            json.dump(doc, f, indent=2)
        s = r["steps"]
        print(
            f"{name:40s} reach {s['reach']:5.0f} close {s['close']:5.0f} "
            f"withdraw {s['withdraw']:5.0f} total {r['grasp_steps']:5.0f} "
            f"{r['cpu_ms']:6.1f} ms held {r['held_counts']} timeouts {r['timeouts']}",
            flush=True,
        )


if __name__ == "__main__":
    main()
