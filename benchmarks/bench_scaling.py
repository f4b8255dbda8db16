"""Worker scaling of a bin-table build: 2 workers against 1; writes JSON.

Run as a script (``python benchmarks/bench_scaling.py --samples 1000 --out s.json``).
It builds the shake+sweep bin-picking table (10 cylinders, ``bin_hand()``, chunks of
20) into a temporary folder with ``workers=1`` (in process) and with ``workers=2``
(the process pool), alternately ``--repeats`` times, and reports wall times, their
ratio and the load average before and after each build: on a shared machine the
ratio means something only when the load stays well under the core count.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

from _provenance import provenance
from simplehands.hands.simple_hand import bin_hand
from simplehands.sim import BIN_FRICTION
from simplehands.tables.build import build_table
from simplehands.tasks.binpick.tables import table_spec


def build_seconds(samples: int, workers: int) -> dict[str, Any]:
    spec = table_spec(
        "shake+sweep",
        objects="cylinder:10",
        samples=samples,
        seed=0,
        hand=bin_hand().to_dict(),
        friction=BIN_FRICTION,
    )
    with tempfile.TemporaryDirectory() as tmp:
        load0 = os.getloadavg()
        t0 = time.perf_counter()
        build_table(spec, Path(tmp) / "t", workers=workers, progress=False)
        return {
            "workers": workers,
            "seconds": time.perf_counter() - t0,
            "load_before": load0,
            "load_after": os.getloadavg(),
        }


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=1000)
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument(
        "--out", default=str(Path(__file__).resolve().parent / "results" / "bench_scaling.json")
    )
    args = ap.parse_args(argv)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    runs = []
    for _ in range(args.repeats):
        for w in (1, 2):
            runs.append(build_seconds(args.samples, w))
            print(json.dumps(runs[-1]), flush=True)
    one = statistics.median(r["seconds"] for r in runs if r["workers"] == 1)
    two = statistics.median(r["seconds"] for r in runs if r["workers"] == 2)
    doc = {
        "benchmark": "bench_scaling",
        "provenance": provenance(),
        "samples": args.samples,
        "machine": {"platform": platform.platform(), "cpus": os.cpu_count()},
        "runs": runs,
        "speedup_2_over_1": one / two,
    }
    Path(args.out).write_text(json.dumps(doc, indent=2), encoding="utf-8")
    print(f"2 workers / 1 worker: {one / two:.2f}x")


if __name__ == "__main__":
    main()
