"""Generality (issue 12, item 4): singulation and pose from the encoders, per part and hand.

For each bin (``prism345:8``, ``box:8``, ``capsule:8`` and a mixed bin) and each hand
design (``paper-bin``, ``bin``) this builds a small shake+sweep training table of that
design (the campaign's ``bin_attempt`` tables, :mod:`simplehands.tasks.binpick.tables`),
fits the localizer with a campaign's settings on the **encoders and actuator only** (no
wrist load, whatever the design's own sensing), and scores it on a held-out table of
fresh bins (another seed)::

    python benchmarks/generality.py --train 60 --test 40 --workers 1

Per (bin, design), on the held-out grasps: capture = P(exactly one part held);
accept = the fraction of grasps the localizer accepts (one part, confident);
class-right = accepted grasps holding one part in the predicted pose class;
accepted-and-right = accepted grasps holding one part in the right class or within the
class tolerances of the true pose (``localize.evaluate``). Wilson 95 % intervals on each.
JSON to ``benchmarks/results/generality.json``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from _provenance import provenance
from simplehands.hands.registry import resolve_hand
from simplehands.localize import LocalizerSettings
from simplehands.localize.evaluate import evaluate
from simplehands.sim.episode import bin_episode
from simplehands.tables.storage import load
from simplehands.tasks.binpick import CampaignSpec, check_bin
from simplehands.tasks.binpick.score import wilson_interval
from simplehands.tasks.binpick.tables import ensure_table, fit_localizer, table_spec

BINS = ("prism345:8", "box:8", "capsule:8", "prism345:2,box:2,capsule:2,cylinder:2")
DESIGNS = ("paper-bin", "bin")
OUT = Path(__file__).resolve().parent / "results" / "generality.json"


def _episode(design: Any) -> dict[str, Any]:
    """The design's episode settings that differ from ``bin_episode()`` (as campaigns)."""
    base = bin_episode()
    return {k: v for k, v in design.episode_overrides().items() if getattr(base, k) != v}


def _settings() -> LocalizerSettings:
    """A campaign's localizer settings (``CampaignSpec``'s defaults), encoders only."""
    c = CampaignSpec()
    return LocalizerSettings(
        threshold=c.threshold,
        position_tol=c.class_position_tol,
        angle_tol=c.class_angle_tol,
        min_class_size=c.min_class_size,
        n_neighbors=c.n_neighbors,
        use_load=False,
    )


def _rate(k: int, n: int) -> dict[str, Any]:
    lo, hi = wilson_interval(k, n) if n else (0.0, 1.0)
    return {"k": k, "n": n, "rate": k / n if n else None, "wilson95": [lo, hi]}


def measure(objects: str, name: str, args: argparse.Namespace) -> dict[str, Any]:
    """Train on one table of ``name``'s grasps of ``objects``, score on another."""
    design = resolve_hand(name)
    friction = float(check_bin(objects).friction)
    paths = []
    for samples, seed in ((args.train, args.seed), (args.test, args.seed + 1000)):
        spec = table_spec(
            "shake+sweep",
            objects=objects,
            samples=samples,
            seed=seed,
            hand=dict(design.hand.to_dict()),
            friction=friction,
            episode=_episode(design),
            chunk_size=10,
        )
        paths.append(ensure_table(spec, args.cache, workers=args.workers, progress=False)[0])
    model = fit_localizer(paths[0], _settings())
    test, _spec = load(paths[1])
    m = evaluate(model, test, rng=np.random.default_rng(args.seed))
    n = m["samples"]
    single = int(np.sum(np.minimum(np.asarray(test.column("n_held").to_pylist()), 2) == 1))
    accepted = round((m["coverage"] or 0.0) * n)
    right = round((m["accept_precision"] or 0.0) * accepted)
    class_right = round((m["accept_precision_class"] or 0.0) * accepted)
    return {
        "objects": objects,
        "design": name,
        "pose_classes": model.n_classes,
        "capture": _rate(single, n),
        "accept": _rate(accepted, n),
        "class_right_of_accepted": _rate(class_right, accepted),
        "right_of_accepted": _rate(right, accepted),
        "singulation_accuracy": m["singulation_accuracy"],
        "confusion": m["confusion"],
        "pose_error_mm_p50": m["pose_error_mm_p50"],
    }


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
            rows.append(measure(objects, name, args))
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
