"""Fig. 10 purity over many seeds: unsupervised clusters of dynamic Barrett mug tables.

Run as a script::

    python benchmarks/section3_purity.py OUT.json --seeds 0-19 --samples 60 [--tables DIR]

For every seed it builds (or, when ``DIR/dynS`` exists, reads) the table
``table build --hand barrett --object mug --samples N --seed S`` and clusters it with
``localize clusters`` twice, in one run: on unit-variance encoders (the default) and in
radians as they are (the previous default). Per seed and per way it records each
cluster's dominant resting pose, size and purity, the outliers, and whether all three
resting classes dominate a cluster. Writes one JSON object (evidence, not a benchmark:
``benchmarks/runs/section3/``).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from _provenance import provenance


def _seeds(text: str) -> list[int]:
    lo, _, hi = text.partition("-")
    return list(range(int(lo), int(hi or lo) + 1))


def _table(seed: int, samples: int, root: Path) -> Any:
    from simplehands.hands.barrett import BarrettHandSpec
    from simplehands.tables.build import build_table
    from simplehands.tables.spec import TableSpec
    from simplehands.tables.storage import load

    path = root / f"dyn{seed}"
    if not path.exists():
        hand = BarrettHandSpec()
        spec = TableSpec(
            objects="mug",
            scene="table",
            generator="barrett-dynamic",
            samples=samples,
            seed=seed,
            chunk_size=-(-samples // 2),
            hand=hand.to_dict(),
            friction=hand.friction,
        )
        build_table(spec, path, workers=2, resume=True, progress=False)
    return load(path)[0]


def _summary(report: Any) -> dict[str, Any]:
    clusters = [c.to_dict() for c in report.clusters]
    return {
        "clusters": clusters,
        "outliers": len(report.outliers),
        "min_purity": min((c["purity"] for c in clusters), default=float("nan")),
        "classes_found": sorted({c["resting_pose"] for c in clusters}),
    }


def main(argv: list[str]) -> dict[str, Any]:
    from simplehands.localize.clusters import cluster_table

    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--seeds", default="0-9")
    ap.add_argument("--samples", type=int, default=60)
    ap.add_argument("--tables", default="section3_tables")
    args = ap.parse_args(argv)
    root = Path(args.tables)
    per_seed = []
    for seed in _seeds(args.seeds):
        table = _table(seed, args.samples, root)
        per_seed.append(
            {
                "seed": seed,
                "standardized": _summary(cluster_table(table)),
                "radians": _summary(cluster_table(table, standardize=False)),
            }
        )
    totals = {}
    for way in ("standardized", "radians"):
        rows = [s[way] for s in per_seed]
        totals[way] = {
            "seeds_all_clusters_at_least_90pct": sum(r["min_purity"] >= 0.9 for r in rows),
            "seeds_all_three_classes": sum(len(r["classes_found"]) == 3 for r in rows),
            "lowest_purity": min(r["min_purity"] for r in rows),
        }
    result = {
        "evidence": "section3_purity",
        "provenance": provenance(),
        "samples": args.samples,
        "seeds": len(per_seed),
        "totals": totals,
        "per_seed": per_seed,
    }
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(result, indent=2) + "\n", encoding="utf-8")
    return result


if __name__ == "__main__":
    res = main(sys.argv[1:])
    print(json.dumps(res["totals"], indent=2))
