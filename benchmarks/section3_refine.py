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

import json
import sys
import tempfile
from pathlib import Path
from typing import Any

from _provenance import provenance
from section3_purity import _seeds, cli_args, mug_table, write


def _one(seed: int, samples: int, root: Path, scratch: Path) -> dict[str, Any]:
    from simplehands.tasks.section3.refined import fig11, fig12

    dyn, _ = mug_table("dynamic", seed, samples, root)
    ref, ref_spec = mug_table("refine", seed, samples, root)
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
    args = cli_args(argv, "0-4")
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
    write(args.out, result)
    return result


if __name__ == "__main__":
    res = main(sys.argv[1:])
    for s in res["per_seed"]:
        print(s["seed"], json.dumps(s["shrink"]), f"between {s['between_basin_share']:.2f}")
