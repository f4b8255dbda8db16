"""Registered designs scored like the study's trials, on the refine stage's fresh bins.

A measurement script (docs/guide/design.md): the reference numbers beside the
study's refined designs, on the same bins (seeds 1000.. of
``simplehands.tasks.design.evaluate``)::

    python benchmarks/design_reference.py --hands bin,paper-bin --seeds 10 --out ref.json
"""

from __future__ import annotations

import argparse
import json

from simplehands.hands.registry import resolve_hand
from simplehands.tasks.design.evaluate import evaluate_design


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hands", default="bin,paper-bin")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--first-seed", type=int, default=1000)
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    res = {}
    for name in args.hands.split(","):
        res[name] = evaluate_design(resolve_hand(name), seeds) | {
            "seeds": [seeds.start, seeds.stop]
        }
        print(name, json.dumps(res[name]), flush=True)
    with open(args.out, "w") as f:
        json.dump(res, f, indent=1)


if __name__ == "__main__":
    main()
