"""Time from ``simplehands table build`` to its first grasp, this code vs a baseline.

Run as a script; it writes one JSON object (``--out``)::

    python benchmarks/bench_startup.py --baseline /path/to/baseline/src --out startup.json

Each repeat launches ``python -m simplehands.cli.main table build`` of a 10-cylinder
bin (``--design bin --shake --sweep --samples 40``, so one chunk) with this
interpreter, alternately on this code and on the baseline's source tree
(``PYTHONPATH``), and measures the wall time from the launch to the first call of the
sample function (``_first_grasp.py`` wraps the ``dynamic`` generator to note it); the
build is then stopped. Everything before that call is start-up: imports, spec
checks, and the worker pool or Dask cluster.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from _provenance import provenance

HERE = Path(__file__).resolve().parent
SRC = HERE.parent / "src"


def _cpu_seconds(pid: int) -> float:
    """User + system CPU of process ``pid`` so far (Linux ``/proc``), s."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def first_grasp_seconds(
    src: Path, workers: int | None, timeout: float = 120.0
) -> tuple[float, float]:
    """Wall seconds from launch to the first grasp, and the CPU seconds the build's
    main process had used by then (Dask's or the pool's workers not counted)."""
    with tempfile.TemporaryDirectory() as tmp:
        marker = Path(tmp) / "first"
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join([str(src), str(HERE)])
        env["SIMPLEHANDS_FIRST_GRASP"] = str(marker)
        cmd = [
            sys.executable,
            "-m",
            "simplehands.cli.main",
            "table",
            "build",
            "--scene",
            "bin",
            "--objects",
            "cylinder:10",
            "--design",
            "bin",
            "--shake",
            "--sweep",
            "--samples",
            "40",
            "--generator",
            "_first_grasp:sample",
            "--out",
            str(Path(tmp) / "t"),
            "--quiet",
        ]
        if workers is not None:
            cmd += ["--workers", str(workers)]
        t0 = time.time()
        proc = subprocess.Popen(
            cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True
        )
        try:
            while not marker.exists():
                if proc.poll() is not None:
                    raise RuntimeError(f"build ended first: {proc.stderr.read().decode()[-500:]}")
                if time.time() - t0 > timeout:
                    raise RuntimeError("no grasp within the timeout")
                time.sleep(0.005)
            cpu = _cpu_seconds(proc.pid)
            time.sleep(0.01)  # the marker's text is written just after it is created
            return float(marker.read_text()) - t0, cpu
        finally:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", type=Path, default=None, help="baseline's src folder")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument(
        "--out", default=str(Path(__file__).resolve().parent / "results" / "bench_startup.json")
    )
    args = ap.parse_args(argv)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    times: dict[str, list[float]] = {"this code": [], "baseline": []}
    cpus: dict[str, list[float]] = {"this code": [], "baseline": []}
    for _ in range(args.repeats):  # interleaved, so that load hits both alike
        for name, src in (("this code", SRC), ("baseline", args.baseline)):
            if src is None:
                continue
            wall, cpu = first_grasp_seconds(src, None)
            times[name].append(wall)
            cpus[name].append(cpu)
    doc: dict[str, Any] = {
        "benchmark": "bench_startup",
        "provenance": provenance(),
        "command": "table build --scene bin --objects cylinder:10 --design bin --shake "
        "--sweep --samples 40 (default workers)",
        "machine": {
            "platform": platform.platform(),
            "cpus": os.cpu_count(),
            "load_before": os.getloadavg(),
        },
        "seconds_to_first_grasp": times,
        "main_process_cpu_seconds_by_then": cpus,
        "median": {k: statistics.median(v) for k, v in times.items() if v},
    }
    Path(args.out).write_text(json.dumps(doc, indent=2), encoding="utf-8")
    for k, v in doc["median"].items():  # the baseline only when given
        print(
            f"{k}: {v:.2f} s to the first grasp (median of {args.repeats}), "
            f"{statistics.median(cpus[k]):.2f} CPU-s in the main process"
        )


if __name__ == "__main__":
    main()
