"""Generality (issue 12, item 4): singulation and pose from the encoders, per part and hand.

For each bin (``prism345:8``, ``box:8``, ``capsule:8`` and a mixed bin) and each hand
design (``paper-bin``, ``bin``), :func:`simplehands.tasks.design.generality.measure_generality`
trains the localizer on a shake+sweep table of that design, encoders and actuator only,
and scores it on a held-out table of fresh bins (the same as ``simplehands design
generality``)::

    python benchmarks/generality.py --train 60 --test 40 --workers 1

JSON to ``benchmarks/results/generality.json``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from _provenance import provenance
from simplehands.tasks.design.generality import BINS, DESIGNS, GeneralitySpec, measure_generality

OUT = Path(__file__).resolve().parent / "results" / "generality.json"


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--train", type=int, default=40, help="Training grasps per bin and design.")
    ap.add_argument("--test", type=int, default=30, help="Held-out grasps per bin and design.")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--cache", default=None, help="Table cache (default: binpick's).")
    ap.add_argument("--bins", nargs="+", default=list(BINS))
    ap.add_argument("--designs", nargs="+", default=list(DESIGNS))
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args(argv)
    t0 = time.process_time()
    rows = []
    for objects in args.bins:
        for name in args.designs:
            spec = GeneralitySpec(objects, name, train=args.train, test=args.test, seed=args.seed)
            rows.append(measure_generality(spec, cache=args.cache, workers=args.workers))
            r = rows[-1]
            print(
                f"{objects:40s} {name:9s} capture {r['capture']['rate']:.2f} "
                f"accept {r['accept']['rate']:.2f} right {r['right_of_accepted']['rate']}",
                file=sys.stderr,
            )
    result = {
        "benchmark": "generality",
        "sizes": {"train": args.train, "test": args.test, "seed": args.seed},
        "sensing": "encoders + actuator (no wrist load)",
        "rows": rows,
        "cpu_s_main_process": round(time.process_time() - t0, 1),
        "provenance": provenance(),
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=1), encoding="utf-8")


if __name__ == "__main__":
    main()
