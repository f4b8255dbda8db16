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


def mug_table(kind: str, seed: int, samples: int, root: Path) -> tuple[Any, Any]:
    """The table ``root/{dyn,ref}SEED``, built first when it is not there."""
    from simplehands.tables.storage import load
    from simplehands.tasks.section3 import build_mug_table

    path = root / f"{kind[:3]}{seed}"
    if not path.exists():
        return build_mug_table(kind, path, samples=samples, seed=seed, workers=2)
    return load(path)


def cli_args(argv: list[str], seeds: str) -> argparse.Namespace:
    """``OUT --seeds A-B --samples N --tables DIR``."""
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--seeds", default=seeds)
    ap.add_argument("--samples", type=int, default=60)
    ap.add_argument("--tables", default="section3_tables")
    return ap.parse_args(argv)


def write(out: str, result: dict[str, Any]) -> None:
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    Path(out).write_text(json.dumps(result, indent=2, default=float) + "\n", "utf-8")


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

    args = cli_args(argv, "0-9")
    root = Path(args.tables)
    per_seed = []
    for seed in _seeds(args.seeds):
        table, _ = mug_table("dynamic", seed, args.samples, root)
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
    write(args.out, result)
    return result


if __name__ == "__main__":
    res = main(sys.argv[1:])
    print(json.dumps(res["totals"], indent=2))
