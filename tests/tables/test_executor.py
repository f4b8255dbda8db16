"""Where build jobs run: the choice of executor, and the same results on each."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from event_jobs import EVENTS_PER_JOB

from simplehands.errors import ParameterError
from simplehands.tables.executor import choose_executor, map_jobs

HERE = Path(__file__).parent


def test_the_choice_follows_jobs_workers_and_scheduler() -> None:
    assert choose_executor(1, None) == "inline"  # one chunk: no start-up at all
    assert choose_executor(5, 0) == "inline"
    assert choose_executor(5, 1) == "inline"
    assert choose_executor(5, 2) == "processes"
    assert choose_executor(5, 2, "tcp://127.0.0.1:8786") == "dask"
    assert choose_executor(5, 2, executor="dask") == "dask"
    assert choose_executor(5, 2, executor="inline") == "inline"
    with pytest.raises(ParameterError, match="executor"):
        choose_executor(5, 2, executor="threads")
    with pytest.raises(ParameterError, match="--workers"):
        choose_executor(5, -1)


def test_inline_and_a_process_pool_give_the_same_results() -> None:
    jobs = [(2, k) for k in range(6)]
    inline: list[int] = []
    pooled: list[int] = []
    assert map_jobs(pow, jobs, inline.append, workers=0) == "inline"
    assert map_jobs(pow, jobs, pooled.append, workers=2) == "processes"
    assert inline == [1, 2, 4, 8, 16, 32]
    assert sorted(pooled) == inline  # completion order may differ
    assert map_jobs(pow, [], inline.append, workers=2) == "inline"  # nothing to start


def test_a_worker_killed_while_it_posts_events_does_not_hang_the_pool(tmp_path: Path) -> None:
    # A worker that dies while it writes an event must cost only its job: every job
    # comes back (the dead one rerun) and the pool exits. Through one shared
    # multiprocessing.Queue this hung for ever: the dead worker kept the queue's write
    # lock and the other workers waited on it at exit. Run in a subprocess so that a
    # hang fails this test instead of the whole suite.
    marker = tmp_path / "died-once"
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(HERE), env.get("PYTHONPATH", "")])
    for _ in range(3):  # the lock is held only while a write is in flight: try thrice
        marker.unlink(missing_ok=True)
        done = subprocess.run(
            [sys.executable, str(HERE / "event_jobs.py"), str(marker)],
            env=env,
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert done.returncode == 0, done.stderr
        assert marker.exists(), "no worker died: the test tested nothing"
        kind, rest = done.stdout.split(" ", 1)
        assert kind == "processes"
        assert rest.strip().startswith(str(list(range(8))))
        # Events of the finished jobs arrive; the dead job's may be partly lost.
        assert int(rest.split()[-1]) >= 7 * EVENTS_PER_JOB
