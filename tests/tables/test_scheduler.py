"""``--scheduler ADDR``: a build on a Dask cluster started apart from the build.

A ``dask scheduler`` and a ``dask worker`` run as separate processes on the loopback
interface, as a SLURM (dask-jobqueue) or SSH deployment would run them on other
machines; the build only knows the scheduler's address.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from simplehands.errors import SimpleHandsError
from simplehands.tables.build import build_table
from simplehands.tables.schema import NONDETERMINISTIC
from simplehands.tables.spec import TableSpec
from simplehands.tables.storage import load

HERE = Path(__file__).parent
#: Seconds to wait for the scheduler and the worker to come up on a loaded machine.
START_TIMEOUT = 120.0


def _dask(*args: str) -> list[str]:
    return [str(Path(sys.executable).with_name("dask")), *args]


def _spec() -> TableSpec:
    return TableSpec.from_dict(
        {"generator": "random_generator:sample", "samples": 30, "chunk_size": 10, "seed": 3}
    )


@pytest.fixture
def cluster(tmp_path: Path) -> Iterator[str]:
    env = dict(os.environ)
    # The worker imports the test generator; the build's own process has it already.
    env["PYTHONPATH"] = os.pathsep.join([str(HERE), env.get("PYTHONPATH", "")])
    sched_file = tmp_path / "scheduler.json"
    procs = [
        subprocess.Popen(
            _dask(
                "scheduler",
                "--host",
                "127.0.0.1",
                "--port",
                "0",
                "--dashboard-address",
                ":0",
                "--scheduler-file",
                str(sched_file),
            ),
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
    ]
    try:
        deadline = time.monotonic() + START_TIMEOUT
        while not sched_file.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        address = json.loads(sched_file.read_text())["address"]
        procs.append(
            subprocess.Popen(
                _dask(
                    "worker",
                    address,
                    "--nthreads",
                    "1",
                    "--nworkers",
                    "1",
                    "--host",
                    "127.0.0.1",
                    "--dashboard-address",
                    ":0",
                ),
                env=env,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
        )
        yield address
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()


def test_a_build_on_a_separately_started_cluster_equals_the_local_one(
    tmp_path: Path, cluster: str
) -> None:
    assert cluster.startswith("tcp://127.0.0.1:")
    remote, _ = load(
        build_table(_spec(), tmp_path / "r", scheduler=cluster, progress=False).out_dir
    )
    local, _ = load(build_table(_spec(), tmp_path / "l", workers=0, progress=False).out_dir)
    cols = list(NONDETERMINISTIC)
    assert (
        remote.drop_columns(cols)
        .sort_by("sample_id")
        .equals(local.drop_columns(cols).sort_by("sample_id"))
    )


def test_a_scheduler_that_does_not_answer_is_one_line(tmp_path: Path) -> None:
    with pytest.raises(SimpleHandsError, match="--scheduler"):
        build_table(_spec(), tmp_path / "x", scheduler="tcp://127.0.0.1:9", progress=False)
