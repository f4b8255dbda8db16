"""Grasp-table builds: samples per second in process, on 1 and on 2 Dask workers.

Measured in one run, same spec, fresh folders: the ratio of 2 workers to 1 is the
scaling a cluster build can expect per added core (each task writes its own part and
returns only a summary); cluster start-up is left out (it is paid once per build).
Also reports bytes per row on disk, for sizing a 10^6-row table.
Run: ``python benchmarks/bench_tables.py [--samples N]``.
"""

from __future__ import annotations

import argparse
import os
import platform
import tempfile
import time
from pathlib import Path

from simplehands.tables import TableSpec, build_table


def timed(spec: TableSpec, out: Path, workers: int) -> float:
    """Wall time of the build alone: a Dask cluster is started (and warmed) first."""
    if workers == 0:
        t0 = time.perf_counter()
        build_table(spec, out, workers=0, progress=False)
        return time.perf_counter() - t0
    import logging

    from distributed import Client, LocalCluster

    with (
        LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            dashboard_address=":0",
            silence_logs=logging.ERROR,
        ) as cluster,
        Client(cluster) as client,
    ):
        # Import the generator stack in every worker before timing.
        client.run(lambda: __import__("simplehands.tables.generators.kinematic"))
        t0 = time.perf_counter()
        build_table(spec, out, scheduler=cluster.scheduler_address, progress=False)
        return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--samples", type=int, default=2000)
    args = parser.parse_args()
    print(f"machine: {platform.machine()} cpus={os.cpu_count()}")
    print(
        f"{'generator':<22}{'samples':>8}{'in process':>14}{'1 worker':>12}"
        f"{'2 workers':>12}{'2 / 1':>8}{'bytes/row':>11}"
    )
    for generator, objects, scene, n in (
        ("kinematic", "prism345", "palm", args.samples),
        ("dynamic", "sphere", "palm", args.samples // 4),
    ):
        spec = TableSpec(
            objects=objects, scene=scene, generator=generator, samples=n, chunk_size=50, seed=1
        )
        with tempfile.TemporaryDirectory() as tmp:
            root = Path(tmp)
            t0 = timed(spec, root / "serial", 0)
            t1 = timed(spec, root / "one", 1)
            t2 = timed(spec, root / "two", 2)
            size = sum(p.stat().st_size for p in (root / "two").glob("*.parquet"))
        print(
            f"{generator + ' ' + objects:<22}{n:>8}{n / t0:>11.0f}/s{n / t1:>10.0f}/s"
            f"{n / t2:>10.0f}/s{t1 / t2:>7.2f}x{size / n:>11.0f}"
        )


if __name__ == "__main__":
    main()
