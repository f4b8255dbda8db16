"""Worker scaling of a bin-table build (2 workers against 1) and pool start-up; JSON.

Run as a script, one command on a quiet machine::

    python benchmarks/bench_scaling.py --samples 1000 --strategy plain --out scaling.json

It builds one bin-picking table (10 cylinders, ``bin_hand()``, chunks of 20 rows) into
a temporary folder with ``workers=1`` (in this process) and with ``workers=2`` (the
process pool), alternately ``--repeats`` times, and reports for each build the wall
time, the CPU time of this process and of its (reaped) workers, and the load average
before and after. The speed-up is the ratio of the median wall times; ``cpu_efficiency``
(all CPU time over workers x wall) says how busy the workers were. On a shared machine
the ratio means something only when the load stays under the core count, so the JSON
says whether it did (``quiet``). Before the builds, the pool's start-up is timed: a
pool of 2 spawned workers, from the call to the first result of a job that imports the
table code, in a fresh interpreter.

Sizes: a row of the plain strategy costs about half a shake+sweep row (mean steps
2,250 against 4,000, ``docs/guide/performance.md``), so ``--samples 1000 --strategy
plain`` is the 1,000-grasp measurement that fits in about 6 minutes on 2 idle cores;
``--strategy shake+sweep`` doubles that. The chunks go to the workers one at a time
(dynamic), so the end of a build leaves at most part of one chunk on one worker: with
50 chunks that bounds the loss at about 2 %.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from _provenance import provenance
from simplehands.hands.simple_hand import bin_hand
from simplehands.sim import BIN_FRICTION
from simplehands.tables.build import build_table
from simplehands.tables.executor import cpu_count, map_jobs
from simplehands.tasks.binpick.tables import table_spec


def _cpu() -> tuple[float, float]:
    """CPU seconds (user + system) of this process and of its reaped children."""
    me = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime, kids.ru_utime + kids.ru_stime


def pool_startup(workers: int = 2) -> dict[str, float]:
    """Seconds from the call to the first result of ``workers`` jobs on a fresh pool:
    a bare one (``os.getpid``: the pool itself) and one that imports the table code
    (``cpu_count`` lives in ``simplehands.tables``), as a table worker's first chunk
    does; with the CPU seconds of the workers (the wall time on a loaded machine
    includes waiting for a core)."""
    out: dict[str, float] = {}
    for name, fn in (("bare", os.getpid), ("tables_imported", cpu_count)):
        marks: list[float] = []
        kids0 = _cpu()[1]
        t0 = time.perf_counter()
        kind = map_jobs(
            fn, [()] * workers, lambda _, m=marks: m.append(time.perf_counter()), workers=workers
        )
        if kind != "processes":
            raise RuntimeError(f"expected the process pool, got {kind}")
        out[f"{name}_first_result_s"] = marks[0] - t0
        out[f"{name}_worker_cpu_s"] = (_cpu()[1] - kids0) / workers
    return out


def pool_startup_fresh(workers: int = 2) -> dict[str, float]:
    """:func:`pool_startup` from a fresh interpreter with no main module to re-import
    (spawned workers import the parent's ``__main__``: this script would add its own
    imports to every worker's start-up, which a table build does not pay)."""
    code = (
        "import json, sys; sys.path.insert(0, sys.argv[1]); "
        "from bench_scaling import pool_startup; "
        f"print(json.dumps(pool_startup({workers})))"
    )
    here = str(Path(__file__).resolve().parent)
    out = subprocess.run(
        [sys.executable, "-c", code, here], capture_output=True, text=True, check=True
    )
    result: dict[str, float] = json.loads(out.stdout.strip().splitlines()[-1])
    return result


def build(samples: int, strategy: str, workers: int) -> dict[str, Any]:
    """Build the table once with ``workers`` and time it."""
    spec = table_spec(
        strategy,
        objects="cylinder:10",
        samples=samples,
        seed=0,
        hand=bin_hand().to_dict(),
        friction=BIN_FRICTION,
    )
    with tempfile.TemporaryDirectory() as tmp:
        load0 = os.getloadavg()
        me0, kids0 = _cpu()
        t0 = time.perf_counter()
        build_table(spec, Path(tmp) / "t", workers=workers, progress=False)
        wall = time.perf_counter() - t0
        me1, kids1 = _cpu()
    cpu = (me1 - me0) + (kids1 - kids0)
    return {
        "workers": workers,
        "seconds": wall,
        "cpu_self_s": me1 - me0,
        "cpu_workers_s": kids1 - kids0,
        "cpu_efficiency": cpu / (workers * wall),
        "load_before": load0,
        "load_after": os.getloadavg(),
    }


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=1000)
    ap.add_argument("--strategy", default="plain")
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument(
        "--out", default=str(Path(__file__).resolve().parent / "results" / "bench_scaling.json")
    )
    args = ap.parse_args(argv)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    t_start = time.perf_counter()
    startup = pool_startup_fresh(2)
    print(json.dumps({"pool_startup": startup}), flush=True)
    runs = []
    for _ in range(args.repeats):
        for w in (1, 2):
            runs.append(build(args.samples, args.strategy, w))
            print(json.dumps(runs[-1]), flush=True)
    one = statistics.median(r["seconds"] for r in runs if r["workers"] == 1)
    two = statistics.median(r["seconds"] for r in runs if r["workers"] == 2)
    peak_load = max(max(r["load_before"][0], r["load_after"][0]) for r in runs)
    cores = os.cpu_count() or 1
    doc = {
        "benchmark": "bench_scaling",
        "provenance": provenance(),
        "samples": args.samples,
        "strategy": args.strategy,
        "chunk_size": 20,
        "machine": {"platform": platform.platform(), "cpus": cores},
        "pool_startup": startup,
        "runs": runs,
        "speedup_2_over_1": one / two,
        "peak_load_1min": peak_load,
        # 2 busy workers make the load about 2 by themselves; more is someone else.
        "quiet": peak_load < cores + 0.5,
        "total_seconds": time.perf_counter() - t_start,
    }
    Path(args.out).write_text(json.dumps(doc, indent=2), encoding="utf-8")
    note = "" if doc["quiet"] else f" (load {peak_load:.1f} on {cores} cores: not a scaling figure)"
    print(
        f"pool start-up: first result {startup['bare_first_result_s']:.2f} s "
        f"({startup['tables_imported_first_result_s']:.2f} s with the table code); "
        f"2 workers / 1 worker: {one / two:.2f}x{note}"
    )


if __name__ == "__main__":
    main()
