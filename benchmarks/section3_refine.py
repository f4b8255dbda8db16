"""Figs. 11-12 numbers over several seeds: every definition of the refinement's shrink
side by side, and the pose each table predicts for the dynamic grasps.

Run as a script::

    python benchmarks/section3_refine.py OUT.json --seeds 0-4 --samples 60 [--tables DIR]

For every seed it builds (or, when ``DIR/dynS`` and ``DIR/refS`` exist, reads) the
tables ``table build --hand barrett --object mug [--generator refine] --samples N
--seed S`` and runs ``tasks.section3``'s Fig. 11 and Fig. 12 computations on them (the
figures go to a scratch folder). Writes one JSON object (evidence, not a benchmark:
``benchmarks/runs/section3/``).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path
from typing import Any

from _provenance import provenance
from section3_purity import _seeds


def _table(kind: str, seed: int, samples: int, root: Path) -> tuple[Any, Any]:
    from simplehands.hands.barrett import BarrettHandSpec
    from simplehands.tables.build import build_table
    from simplehands.tables.spec import TableSpec
    from simplehands.tables.storage import load

    path = root / f"{kind[:3]}{seed}"
    if not path.exists():
        hand = BarrettHandSpec()
        spec = TableSpec(
            objects="mug",
            scene="table",
            generator=f"barrett-{kind}",
            samples=samples,
            seed=seed,
            chunk_size=-(-samples // 2),
            hand=hand.to_dict(),
            friction=hand.friction,
        )
        build_table(spec, path, workers=2, resume=True, progress=False)
    return load(path)


def _one(seed: int, samples: int, root: Path, scratch: Path) -> dict[str, Any]:
    from simplehands.tasks.section3.refined import fig11, fig12

    dyn, _ = _table("dynamic", seed, samples, root)
    ref, ref_spec = _table("refine", seed, samples, root)
    f11, kin = fig11(ref, scratch)
    f12 = fig12(dyn, ref_spec, kin, scratch)
    return {
        "seed": seed,
        "shrink": {
            "kinematic_clusters": f11["shrink"],
            "refined_clusters": f11["shrink_by_refined_cluster"],
            "resting_classes": f11["shrink_by_class"],
            "basins": f11["shrink_by_basin"]["shrink"],
        },
        "between_basin_share": f11["between_basin_share"],
        "energy_raised": f11["energy_raised"],
        "fig11": f11,
        "pose_error": f12["pose_error"],
        "ambiguity": f12["ambiguity"],
    }


def main(argv: list[str]) -> dict[str, Any]:
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--seeds", default="0-4")
    ap.add_argument("--samples", type=int, default=60)
    ap.add_argument("--tables", default="section3_tables")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as scratch:
        per_seed = [
            _one(s, args.samples, Path(args.tables), Path(scratch)) for s in _seeds(args.seeds)
        ]
    result = {
        "evidence": "section3_refine",
        "provenance": provenance(),
        "samples": args.samples,
        "per_seed": per_seed,
    }
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(result, indent=2, default=float) + "\n", "utf-8")
    return result


if __name__ == "__main__":
    res = main(sys.argv[1:])
    for s in res["per_seed"]:
        print(s["seed"], json.dumps(s["shrink"]), f"between {s['between_basin_share']:.2f}")
