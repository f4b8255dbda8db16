"""Where build jobs run: the choice of executor, and the same results on each."""

from __future__ import annotations

import pytest

from simplehands.errors import ParameterError
from simplehands.tables.executor import choose_executor, map_jobs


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
