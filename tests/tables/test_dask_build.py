"""Building on Dask: the same data whatever the worker count; killed workers and builds."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from simplehands.tables.build import build_table
from simplehands.tables.schema import NONDETERMINISTIC
from simplehands.tables.spec import TableSpec
from simplehands.tables.storage import load

HERE = Path(__file__).parent
GEN = "random_generator:sample"

pytestmark = pytest.mark.integration  # Dask clusters and subprocess builds


def spec(**kw: object) -> TableSpec:
    base = {"generator": GEN, "samples": 60, "chunk_size": 10, "seed": 11}
    base.update(kw)
    return TableSpec.from_dict(base)


def test_one_and_two_workers_give_identical_data(tmp_path: Path) -> None:
    one, _ = load(build_table(spec(), tmp_path / "one", workers=1, progress=False).out_dir)
    two, _ = load(build_table(spec(), tmp_path / "two", workers=2, progress=False).out_dir)
    serial, _ = load(build_table(spec(), tmp_path / "s", workers=0, progress=False).out_dir)
    cols = list(NONDETERMINISTIC)
    assert one.drop_columns(cols).equals(two.drop_columns(cols))
    assert one.drop_columns(cols).equals(serial.drop_columns(cols))
    assert sorted(one.column("sample_id").to_pylist()) == list(range(60))


def test_killed_worker_chunk_is_recomputed(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # The worker that draws sample 25 dies hard once (marker file); Dask must rerun
    # that chunk elsewhere and the table still holds exactly the requested samples.
    marker = tmp_path / "died-once"
    monkeypatch.setenv("SIMPLEHANDS_TEST_DIE_ONCE", str(marker))
    report = build_table(spec(), tmp_path / "t", workers=2, progress=False)
    assert marker.exists(), "the worker was never killed: the test tested nothing"
    table, _ = load(report.out_dir)
    assert sorted(table.column("sample_id").to_pylist()) == list(range(60))


def test_resume_after_killing_the_build(tmp_path: Path) -> None:
    out = tmp_path / "t"
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(HERE), env.get("PYTHONPATH", "")])
    env["SIMPLEHANDS_TEST_SLOW"] = "0.02"  # seconds per sample, so the kill lands mid-build
    cmd = [
        sys.executable,
        "-m",
        "simplehands.cli.main",
        "table",
        "build",
        "--out",
        str(out),
        "--generator",
        GEN,
        "--samples",
        "200",
        "--chunk-size",
        "10",
        "--seed",
        "5",
        "--workers",
        "0",
        "--quiet",
    ]
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and len(list(out.glob("part-*.parquet"))) < 3:
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    partial = len(list(out.glob("part-*.parquet")))
    assert 3 <= partial < 20, "the kill did not land mid-build"
    done = subprocess.run([*cmd, "--resume", "--json"], env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    table, _ = load(out)
    ids = table.column("sample_id").to_pylist()
    assert sorted(ids) == list(range(200))
    assert len(set(ids)) == 200


def test_build_on_an_existing_scheduler(tmp_path: Path) -> None:
    # --scheduler joins a running cluster (here a local one, as a SLURM or SSH
    # deployment would provide); the data equal the in-process build's.
    import logging

    from distributed import LocalCluster

    with LocalCluster(
        n_workers=1, threads_per_worker=1, dashboard_address=":0", silence_logs=logging.ERROR
    ) as cluster:
        report = build_table(
            spec(), tmp_path / "c", scheduler=cluster.scheduler_address, progress=False
        )
    remote, _ = load(report.out_dir)
    local, _ = load(build_table(spec(), tmp_path / "l", workers=0, progress=False).out_dir)
    cols = list(NONDETERMINISTIC)
    assert remote.drop_columns(cols).equals(local.drop_columns(cols))
