"""Compare bench_bin_table.py runs: speed, parts held, and the encoders of 1-part grasps.

::

    python benchmarks/compare_settle.py --base base.json --ours ours.json \\
        [--paired main.json] --out compare.json

``--base``: the baseline run (its Wilson 95 % intervals of 0 / 1 / 2+ parts held are
the test); ``--ours``: this code; ``--paired``: optionally a run of other code on the
*same* bins and spots (e.g. the commit before a settle change), compared row by row.
Encoder distributions of rows that hold exactly one part are compared per finger and
for their sum with a two-sample Kolmogorov-Smirnov test.
"""

from __future__ import annotations

import argparse
import json
from typing import Any

import numpy as np
from scipy import stats


def _by_strategy(path: str) -> dict[str, dict[str, Any]]:
    with open(path, encoding="utf-8") as f:
        doc = json.load(f)
    return {r["strategy"]: r for r in doc["results"]}


def _one_part_encoders(r: dict[str, Any]) -> np.ndarray:
    rows = r["rows"]
    enc = [e for e, n in zip(rows["encoders"], rows["n_held"], strict=True) if n == 1]
    return np.array(enc, dtype=float)


def compare(base: dict[str, Any], ours: dict[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {
        "cpu_ratio": ours["grasps_per_cpu_second"] / base["grasps_per_cpu_second"],
        "base_grasps_per_cpu_second": base["grasps_per_cpu_second"],
        "ours_grasps_per_cpu_second": ours["grasps_per_cpu_second"],
        "base_mean_row_steps": base["mean_row_steps"],
        "ours_mean_row_steps": ours["mean_row_steps"],
        "base_status": base["status_counts"],
        "ours_status": ours["status_counts"],
        "held": {},
    }
    n = ours["samples"]
    for k, (lo, hi) in base["held_intervals95"].items():
        p = ours["held_counts"][k] / n
        out["held"][k] = {
            "base": base["held_counts"][k] / base["samples"],
            "base_interval95": [lo, hi],
            "ours": p,
            "inside": lo <= p <= hi,
        }
    eb, eo = _one_part_encoders(base), _one_part_encoders(ours)
    if eb.size and eo.size:
        ks = [stats.ks_2samp(eb[:, j], eo[:, j]) for j in range(eb.shape[1])]
        ks_sum = stats.ks_2samp(eb.sum(axis=1), eo.sum(axis=1))
        out["one_part_encoders"] = {
            "n_base": len(eb),
            "n_ours": len(eo),
            "mean_base": eb.mean(axis=0).tolist(),
            "mean_ours": eo.mean(axis=0).tolist(),
            "ks_p_per_finger": [float(k.pvalue) for k in ks],
            "ks_p_sum": float(ks_sum.pvalue),
            "mean_sum_base": float(eb.sum(axis=1).mean()),
            "mean_sum_ours": float(eo.sum(axis=1).mean()),
        }
    return out


def paired(prev: dict[str, Any], ours: dict[str, Any]) -> dict[str, Any]:
    a, b = prev["rows"], ours["rows"]
    ea, eb = np.array(a["encoders"], dtype=float), np.array(b["encoders"], dtype=float)
    same_enc = np.all(ea == eb, axis=1)
    diff = np.abs(ea - eb).max(axis=1)
    changed = ~same_enc
    held_a, held_b = np.minimum(a["n_held"], 2), np.minimum(b["n_held"], 2)
    sa, sb = np.array(a["steps"]), np.array(b["steps"])
    return {
        "rows": len(ea),
        "rows_with_identical_encoders": int(same_enc.sum()),
        "rows_with_fewer_steps": int(np.sum(sb < sa)),
        "mean_steps_prev": float(sa.mean()),
        "mean_steps_ours": float(sb.mean()),
        "held_class_changed": int(np.sum(held_a != held_b)),
        "changed_rows_max_abs_encoder_diff_rad": float(diff[changed].max(initial=0.0)),
        "changed_rows_median_abs_encoder_diff_rad": (
            float(np.median(diff[changed])) if changed.any() else 0.0
        ),
    }


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", required=True)
    ap.add_argument("--ours", required=True)
    ap.add_argument("--paired")
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    base, ours = _by_strategy(args.base), _by_strategy(args.ours)
    prev = _by_strategy(args.paired) if args.paired else {}
    doc: dict[str, Any] = {}
    for s, r in ours.items():
        doc[s] = compare(base[s], r) if s in base else {}
        if s in prev:
            doc[s]["paired"] = paired(prev[s], r)
    with open(args.out, "w", encoding="utf-8") as f:
        json.dump(doc, f, indent=2)
    print(json.dumps(doc, indent=2))


if __name__ == "__main__":
    main()
