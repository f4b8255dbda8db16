"""Random search over the bin design: which hand captures exactly one part most often.

A measurement script, not a test. It is how ``hands.bin_hand()`` and
``sim.bin_episode()`` were chosen (docs/derivations/capture.md)::

    python benchmarks/capture_search.py search --designs 100 --seeds 12 --out s.jsonl
    python benchmarks/capture_search.py refine s.jsonl --top 10 --seeds 40

``search`` draws designs uniformly from the box :data:`SPACE` (``--seed`` fixes the
draws) and scores each by one blind grasp per freshly dropped bin, at a uniformly
random spot where the open hand fits (``plain``) and over the heap after a shake and a
sweep (``shake+sweep``): the score is the sum of the two fractions of grasps holding
exactly one part. ``refine`` re-measures the best designs on more, different seeds
(the first stage's best are biased upward by its noise: with 12 seeds a fraction has a
standard error of about 0.14). Lines of JSON, one a design.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Iterator
from typing import Any

import numpy as np

from simplehands.geometry import parse_object_counts
from simplehands.hands import bin_hand
from simplehands.sim import BIN_FRICTION, SceneSpec, bin_episode, run_grasp

#: The search box: hand fields (``bin_hand`` overrides), then episode fields.
SPACE: dict[str, tuple[float, float]] = {
    "palm_radius": (0.04, 0.07),
    "finger_length": (0.045, 0.09),
    "open_angle": (-0.35, 0.15),
    "close_time": (0.5, 2.0),
    "friction": (0.2, 1.2),
    "wrist_force": (1.0, 5.0),
    "reach_depth": (0.0, 0.045),
    "sweep_grasp_offset": (0.0, 0.04),
}
FINGERS = (3, 4, 5, 6)
EPISODE_FIELDS = ("reach_depth", "sweep_grasp_offset")


def sample_designs(
    n: int, rng: np.random.Generator
) -> Iterator[tuple[dict[str, Any], dict[str, Any]]]:
    """``n`` (hand overrides, episode overrides) drawn uniformly from :data:`SPACE`."""
    for _ in range(n):
        draw = {k: float(rng.uniform(lo, hi)) for k, (lo, hi) in SPACE.items()}
        hand = {k: v for k, v in draw.items() if k not in EPISODE_FIELDS}
        hand["n_fingers"] = int(rng.choice(FINGERS))
        yield hand, {k: draw[k] for k in EPISODE_FIELDS}


def capture(
    hand_kw: dict[str, Any], ep_kw: dict[str, Any], objects: str, prep: str, seeds: range
) -> dict[str, Any]:
    """Fractions of grasps holding 0, 1 and 2+ parts, and of settle timeouts."""
    hand = bin_hand(**hand_kw)
    scene = SceneSpec(kind="bin", objects=parse_object_counts(objects), friction=BIN_FRICTION)
    # Where the open hand fits: the fingertip circle kept 5 mm inside the walls.
    tip_r = (
        hand.palm_radius
        + hand.finger_length * max(math.sin(-hand.open_angle), 0.0)
        + hand.finger_radius
    )
    limit = max(scene.bin_half_width - tip_r - 0.005, 0.0)
    counts = np.zeros(3)
    timeouts = 0
    for s in seeds:
        rng = np.random.default_rng([s, 7])
        if prep == "plain":
            xy = (float(rng.uniform(-limit, limit)), float(rng.uniform(-limit, limit)))
            ep = bin_episode(**ep_kw, grasp_xy=xy)
        else:
            ep = bin_episode(**ep_kw, shake=True, sweep=True)
        out = run_grasp(hand, scene, rng=rng, episode=ep)
        counts[min(int(out.held.sum()), 2)] += 1
        timeouts += out.status != "ok"
    n = len(seeds)
    return {"held": (counts / n).round(4).tolist(), "timeouts": timeouts / n}


def evaluate(
    hand: dict[str, Any], ep: dict[str, Any], objects: str, seeds: range
) -> dict[str, Any]:
    res = {p: capture(hand, ep, objects, p, seeds) for p in ("plain", "shake+sweep")}
    score = res["plain"]["held"][1] + res["shake+sweep"]["held"][1]
    return {
        "hand": hand,
        "episode": ep,
        "seeds": [seeds.start, seeds.stop],
        "res": res,
        "score": score,
    }


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="stage", required=True)
    s = sub.add_parser("search")
    s.add_argument("--designs", type=int, default=100)
    s.add_argument("--seeds", type=int, default=12)
    s.add_argument("--seed", type=int, default=0, help="Seed of the design draws.")
    s.add_argument("--objects", default="cylinder:10")
    s.add_argument("--out", required=True)
    r = sub.add_parser("refine")
    r.add_argument("found")
    r.add_argument("--top", type=int, default=10)
    r.add_argument("--seeds", type=int, default=40)
    r.add_argument("--objects", default="cylinder:10")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    if args.stage == "search":
        designs = list(sample_designs(args.designs, np.random.default_rng(args.seed)))
        with open(args.out, "a") as f:
            for hand, ep in [({}, {}), *designs]:  # the current design first
                row = evaluate(hand, ep, args.objects, range(args.seeds))
                f.write(json.dumps(row) + "\n")
                f.flush()
                print(f"{row['score']:.2f} {hand} {ep}", flush=True)
    else:
        with open(args.found) as f:
            rows = [json.loads(line) for line in f]
        rows.sort(key=lambda row: -row["score"])
        # Fresh seeds, disjoint from the search's 0..N-1.
        seeds = range(1000, 1000 + args.seeds)
        for row in rows[: args.top]:
            again = evaluate(row["hand"], row["episode"], args.objects, seeds)
            print(json.dumps(again | {"search_score": row["score"]}), flush=True)
    print(f"{time.perf_counter() - t0:.0f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
