"""Bin-table grasps per CPU-second and their outcome statistics, this code vs a baseline.

Run as a script; it writes one JSON object (``--out``)::

    python benchmarks/bench_bin_table.py --samples 200 --out ours.json
    PYTHONPATH=/path/to/baseline/src python benchmarks/bench_bin_table.py \\
        --samples 200 --out base.json --label baseline

For every strategy it makes ``--samples`` rows of the bin-picking training table
(``simplehands.tasks.binpick.tables``, 10 cylinders, ``bin_hand()``, friction
``BIN_FRICTION``) in this one process, exactly as a table build's chunk makes them,
and records each row's CPU time (``time.process_time``: less sensitive than wall time
to the other processes of a shared machine), MuJoCo steps, status and parts held.
Counts of 0, 1 and 2+ parts held come with 95 % Wilson intervals. Code that predates
``grasps_per_bin`` (the baseline) gets a fresh bin every row.

``benchmarks/compare_bin_tables.py`` puts two such files side by side.
"""

from __future__ import annotations

import argparse
import inspect
import json
import math
import os
import platform
import sys
import time
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

import simplehands
from _provenance import provenance
from simplehands.hands.simple_hand import bin_hand
from simplehands.sim import BIN_FRICTION
from simplehands.tables.chunk import resolve_generator, sample_rng

try:
    from simplehands.tasks.binpick import tables as binpick_tables
except ImportError:  # the baseline 6544049: one module
    from simplehands.tasks import binpick_tables  # type: ignore[no-redef]

Z95 = 1.959963984540054


def wilson(k: int, n: int) -> tuple[float, float]:
    """95 % Wilson score interval of a proportion k / n."""
    if n == 0:
        return (0.0, 1.0)
    p = k / n
    den = 1.0 + Z95**2 / n
    mid = (p + Z95**2 / (2 * n)) / den
    half = Z95 * math.sqrt(p * (1 - p) / n + Z95**2 / (4 * n * n)) / den
    return (max(mid - half, 0.0), min(mid + half, 1.0))


def run(
    strategy: str,
    samples: int,
    seed: int,
    grasps_per_bin: int = 0,
    episode: dict[str, Any] | None = None,
) -> dict[str, Any]:
    kwargs: dict[str, Any] = {
        "objects": "cylinder:10",
        "samples": samples,
        "seed": seed,
        "hand": bin_hand().to_dict(),
        "friction": BIN_FRICTION,
    }
    if (
        grasps_per_bin
        and "grasps_per_bin" in inspect.signature(binpick_tables.table_spec).parameters
    ):
        kwargs["grasps_per_bin"] = grasps_per_bin  # code that predates it: a fresh bin a row
    if episode:
        kwargs["episode"] = episode  # bin_episode() overrides
    spec = binpick_tables.table_spec(strategy, **kwargs)
    # The spec names its generator (bin_attempt here, a module:function in 6544049).
    fn = resolve_generator(spec.generator)
    cpu, steps, held, status, bins = [], [], [], [], []
    enc: list[Any] = []
    for i in range(samples):
        t0 = time.process_time()
        row = fn(spec, i, rng=sample_rng(spec.seed, i))
        cpu.append(time.process_time() - t0)
        steps.append(row["steps"])
        held.append(row["n_held"])
        status.append(row["status"])
        bins.append(row["bin_seed"])
        enc.append(row.get("encoders"))  # after the withdraw; None where not recorded
    h = np.minimum(np.array(held), 2)
    counts = {str(k): int(np.sum(h == k)) for k in range(3)}
    return {
        "strategy": strategy,
        "samples": samples,
        "grasps_per_bin": getattr(spec, "grasps_per_bin", 1),
        "episode": episode or {},
        "cpu_seconds": float(sum(cpu)),
        "grasps_per_cpu_second": samples / float(sum(cpu)),
        "mean_row_steps": float(np.mean(steps)),
        "held_counts": {"0": counts["0"], "1": counts["1"], "2+": counts["2"]},
        "held_intervals95": {
            name: wilson(counts[k], samples) for name, k in (("0", "0"), ("1", "1"), ("2+", "2"))
        },
        "status_counts": {s: status.count(s) for s in sorted(set(status))},
        "rows": {
            "bin_seed": bins,
            "n_held": held,
            "status": status,
            "steps": steps,
            "cpu": cpu,
            "encoders": enc,
        },
    }


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=200)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--strategies", default="shake+sweep,plain,shake,sweep")
    ap.add_argument("--label", default="this code")
    ap.add_argument("--episode", default="{}", help="JSON: bin_episode() overrides")
    ap.add_argument(
        "--grasps-per-bin", type=int, default=0, help="0: the table's default (GRASPS_PER_BIN)"
    )
    ap.add_argument(
        "--out", default=str(Path(__file__).resolve().parent / "results" / "bench_bin_table.json")
    )
    args = ap.parse_args(argv)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    results: list[dict[str, Any]] = []
    for strategy in args.strategies.split(","):
        results.append(
            run(strategy, args.samples, args.seed, args.grasps_per_bin, json.loads(args.episode))
        )
        _write(args, results, time.perf_counter() - t0)  # after each: a long run keeps its part
        r = results[-1]
        print(
            f"{args.label}: {r['strategy']}: {r['grasps_per_cpu_second']:.2f} grasps/CPU-s, "
            f"held {r['held_counts']}",
            flush=True,
        )


def _write(args: argparse.Namespace, results: list[dict[str, Any]], wall: float) -> None:
    doc = {
        "benchmark": "bench_bin_table",
        "provenance": provenance(),
        "label": args.label,
        "source": inspect.getsourcefile(simplehands),
        "machine": {
            "platform": platform.platform(),
            "cpus": os.cpu_count(),
            "python": sys.version.split()[0],
            "mujoco": mujoco.__version__,
            "load_before": os.getloadavg(),
        },
        "wall_seconds": wall,
        "results": results,
    }
    with open(args.out, "w", encoding="utf-8") as f:
        json.dump(doc, f, indent=2)


if __name__ == "__main__":
    main()
