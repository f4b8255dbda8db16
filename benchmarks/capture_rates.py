"""Capture rates of blind grasps in the bin: how often a grasp holds 0, 1 or 2+ parts.

A measurement script, not a test (``python benchmarks/capture_rates.py``): for every
object set and preparation (plain, shake, sweep, shake+sweep) it runs one blind grasp on
each of ``--seeds`` freshly dropped bins and prints the counts of grasps holding no
part, exactly one, and two or more, with timeouts and divergences, the seeds and the
settings. Hand, scene and episode settings can be overridden from the command line::

    python benchmarks/capture_rates.py --seeds 40          # the bin design
    python benchmarks/capture_rates.py --seeds 40 --design default   # SimpleHandSpec()
    python benchmarks/capture_rates.py --objects cylinder:10 --hand friction=0.5 \
        --scene friction=0.3 --episode reach_depth=0.03 --preps plain,sweep

The ``bin`` design is ``hands.bin_hand()``, ``sim.bin_episode()`` and bin friction
``sim.BIN_FRICTION``; ``default`` is the default hand, episode and a frictionless bin.
"""

from __future__ import annotations

import argparse
import ast
import sys
import time
from collections import Counter
from dataclasses import replace
from typing import Any

import numpy as np

from simplehands.geometry import parse_object_counts
from simplehands.hands import SimpleHandSpec, bin_hand
from simplehands.sim import BIN_FRICTION, EpisodeSpec, SceneSpec, bin_episode, run_grasp

PREPS = {
    "plain": (False, False),
    "shake": (True, False),
    "sweep": (False, True),
    "shake+sweep": (True, True),
}
DEFAULT_OBJECTS = ("cylinder:10", "sphere:12", "prism345:8")


def _overrides(items: list[str]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for item in items:
        key, _, value = item.partition("=")
        try:
            out[key] = ast.literal_eval(value)
        except (ValueError, SyntaxError):
            out[key] = value
    return out


def measure(
    hand: SimpleHandSpec,
    scene: SceneSpec,
    episode: EpisodeSpec,
    seeds: range,
) -> dict[str, Any]:
    """Counts of held parts over one grasp per seed."""
    counts: Counter[str] = Counter()
    t0 = time.perf_counter()
    sim = 0.0
    for seed in seeds:
        out = run_grasp(hand, scene, rng=np.random.default_rng(seed), episode=episode)
        sim += out.sim_time
        if out.status == "diverged":
            counts["diverged"] += 1
            continue
        if out.status == "timeout":
            counts["timeout"] += 1
        n = out.n_held
        counts["0" if n == 0 else "1" if n == 1 else "2+"] += 1
    wall = time.perf_counter() - t0
    return {"counts": counts, "wall": wall / len(seeds), "sim": sim / len(seeds)}


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=40, help="grasps (bins) per configuration")
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--objects", default=";".join(DEFAULT_OBJECTS), help="sets, ';'-separated")
    ap.add_argument("--preps", default=",".join(PREPS), help="plain,shake,sweep,shake+sweep")
    ap.add_argument("--design", choices=("bin", "default"), default="bin")
    ap.add_argument("--hand", nargs="*", default=[], help="SimpleHandSpec overrides k=v")
    ap.add_argument("--scene", nargs="*", default=[], help="SceneSpec overrides k=v")
    ap.add_argument("--episode", nargs="*", default=[], help="EpisodeSpec overrides k=v")
    args = ap.parse_args(argv)
    if args.design == "bin":
        hand = bin_hand(**_overrides(args.hand))
        scene_kw = {"friction": BIN_FRICTION, **_overrides(args.scene)}
        base_ep = bin_episode(**_overrides(args.episode))
    else:
        hand = SimpleHandSpec(**_overrides(args.hand))
        scene_kw = _overrides(args.scene)
        base_ep = EpisodeSpec(**_overrides(args.episode))
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    print(f"seeds {seeds.start}..{seeds.stop - 1}, one blind grasp per freshly dropped bin")
    print(f"design {args.design}; hand overrides {_overrides(args.hand)}; scene {scene_kw};")
    print(f"episode: reach_depth {base_ep.reach_depth}, press {base_ep.press}")
    first = parse_object_counts(args.objects.split(";")[0])
    print(
        f"hand friction {hand.friction:g}, "
        f"scene friction {SceneSpec(kind='bin', objects=first, **scene_kw).friction:g}"
    )
    print()
    print(
        f"{'objects':<14}{'prep':<13}{'held 0':>7}{'held 1':>7}{'2+':>5}{'timeout':>8}"
        f"{'diverged':>9}{'P(1)':>7}{'wall s':>8}{'sim s':>7}"
    )
    for objects in args.objects.split(";"):
        scene = SceneSpec(kind="bin", objects=parse_object_counts(objects), **scene_kw)
        for prep in args.preps.split(","):
            shake, sweep = PREPS[prep]
            ep = replace(base_ep, shake=shake, sweep=sweep)
            r = measure(hand, scene, ep, seeds)
            c = r["counts"]
            print(
                f"{objects:<14}{prep:<13}{c['0']:>7}{c['1']:>7}{c['2+']:>5}{c['timeout']:>8}"
                f"{c['diverged']:>9}{c['1'] / len(seeds):>7.2f}{r['wall']:>8.3f}{r['sim']:>7.2f}",
                flush=True,
            )
    sys.stdout.flush()


if __name__ == "__main__":
    main()
