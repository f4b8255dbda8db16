"""Does giving a grasp up before the lift raise capture? The ``regrasp`` rule measured.

A measurement script, not a test. Bin picking succeeds at most as often as a grasp
holds exactly one part (``capture_variations.py``: 65 % for a shake+sweep grasp of
the bin design, and no one-change variation does better). ``regrasp`` reads the
encoders when the close settles and, if a capture predictor gives that reading less
than a threshold probability of ending with one part held, opens on the pile, rises
and grasps again at another random spot along the heap (at most ``--max`` times),
then lifts. This script measures, on fresh bins of 6 to 10 cylinders (the same bins
as ``capture_variations.py``), the fraction of attempts that end with one part held
and the closes per attempt, for shake+sweep and for ``regrasp`` at several
thresholds::

    python benchmarks/regrasp_capture.py --train 400 --seeds 200 --workers 2

The predictor is fitted on ``--train`` shake+sweep grasps of other fresh bins (seeds
from 5000 on), one close each, as the campaign's table provides them. Every attempt
goes through :meth:`simplehands.sim.session.BinSession.attempt`, the campaign's own.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from typing import Any

import numpy as np

from capture_variations import fresh_bin, map_blocks  # this folder: the same bins
from simplehands.localize.capture import CapturePredictor
from simplehands.tasks.binpick.score import wilson_interval
from simplehands.tasks.binpick.strategy import (
    MAX_REGRASPS,
    REGRASP_THRESHOLD,
    heap_spot,
    regrasp_rule,
)

#: Seeds of the training bins (the measured bins start at ``--first-seed``, 1000).
TRAIN_SEED = 5000


def attempt(
    seed: int, predictor: CapturePredictor | None, threshold: float, max_regrasps: int
) -> tuple[int, int, list[float]]:
    """(parts held, closes, encoders of the last close) of one attempt on ``seed``'s bin.

    The bin is ``capture_variations.py``'s: 6 to 10 cylinders (drawn per seed).
    """
    made = fresh_bin(seed)
    if made is None:
        return -1, 0, []
    session, rng = made
    lim, hx = session.reach_limit, session.heap_x
    spot = heap_spot(lim, hx, rng)
    rule = regrasp_rule(predictor, lim, hx, rng, threshold) if predictor is not None else None
    att = session.attempt(
        spot, shake=True, sweep=True, rng=rng, regrasp=rule, max_regrasps=max_regrasps
    )
    if att.status == "diverged":
        return -1, att.closes, []
    return att.n_held, att.closes, [float(v) for v in att.closed_encoders]


def _job(args: tuple[int, int, Any, float, int]) -> list[tuple[int, int, list[float]]]:
    first, n, predictor, threshold, max_regrasps = args
    return [attempt(s, predictor, threshold, max_regrasps) for s in range(first, first + n)]


def _run(
    seeds: range, predictor: Any, threshold: float, max_regrasps: int, workers: int
) -> list[tuple[int, int, list[float]]]:
    # Blocks of 25 seeds a task, so that two workers share the work.
    jobs = [
        (s, min(25, seeds.stop - s), predictor, threshold, max_regrasps)
        for s in range(seeds.start, seeds.stop, 25)
    ]
    return map_blocks(_job, jobs, workers)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--train", type=int, default=400, help="Training grasps (fresh bins).")
    ap.add_argument("--seeds", type=int, default=200, help="Measured bins.")
    ap.add_argument("--first-seed", type=int, default=1000)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument(
        "--thresholds",
        default=f"0.5,{REGRASP_THRESHOLD}",
        help="Comma-separated P(one held) thresholds below which a grasp is given up.",
    )
    ap.add_argument("--max", type=int, default=MAX_REGRASPS, help="Regrasps per attempt.")
    args = ap.parse_args(argv)
    thresholds = [float(t) for t in args.thresholds.split(",") if t.strip()]
    for name, v in (("--train", args.train), ("--seeds", args.seeds)):
        if v < 1:
            ap.error(f"{name}: {v}; an integer >= 1")
    if not all(0.0 <= t <= 1.0 for t in thresholds) or args.max < 0:
        ap.error("--thresholds: numbers in [0, 1]; --max: an integer >= 0")
    t0 = time.perf_counter()
    train = _run(range(TRAIN_SEED, TRAIN_SEED + args.train), None, 0.0, 0, args.workers)
    ok = [(n, e) for n, _, e in train if n >= 0]
    predictor = CapturePredictor.fit(
        np.array([e for _, e in ok]), np.array([n == 1 for n, _ in ok])
    )
    print(
        f"predictor: {predictor.n_samples} training grasps, "
        f"{predictor.base_rate:.1%} holding one part",
        flush=True,
    )
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    variants = [("shake+sweep", None, 0.0, 0)] + [
        (f"regrasp p<{t:g}, max {args.max}", predictor, t, args.max) for t in thresholds
    ]
    print(
        f"{'variant':26s} {'attempts':>8s} {'none':>6s} {'one':>6s} {'95% CI':>15s} "
        f"{'2+':>6s} {'closes/attempt':>15s}"
    )
    for name, pred, t, m in variants:
        res = _run(seeds, pred, t, m, args.workers)
        held = np.array([r[0] for r in res if r[0] >= 0])
        closes = np.array([r[1] for r in res if r[0] >= 0])
        one = int(np.count_nonzero(held == 1))
        lo, hi = wilson_interval(one, held.size)
        row = {
            "variant": name,
            "attempts": int(held.size),
            "diverged": len(res) - int(held.size),
            "none": float(np.mean(held == 0)),
            "one": one / held.size,
            "ci95": [lo, hi],
            "two_or_more": float(np.mean(held >= 2)),
            "closes_per_attempt": float(closes.mean()),
        }
        print(
            f"{name:26s} {held.size:8d} {row['none']:6.1%} {row['one']:6.1%} "
            f"[{lo:5.1%}, {hi:5.1%}] {row['two_or_more']:6.1%} "
            f"{row['closes_per_attempt']:15.2f}   {json.dumps(row)}",
            flush=True,
        )
    print(f"{time.perf_counter() - t0:.0f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
