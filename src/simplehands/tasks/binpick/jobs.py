"""A campaign's bins as jobs, and the worker pool that runs them.

Each bin is a :class:`~simplehands.tasks.binpick.models.BinJob`; the pool's
initializer gives every worker process its own
:class:`~simplehands.tasks.binpick.models.Models`, fitted on the worker's first bin.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from simplehands._sigint import ignore_sigint, workers_ignore_sigint
from simplehands.tasks.binpick.loop import run_bin
from simplehands.tasks.binpick.models import BinJob, Models
from simplehands.tasks.binpick.record import AttemptRecord
from simplehands.tasks.binpick.spec import CampaignSpec


def bin_jobs(spec: CampaignSpec, table_path: Path) -> list[BinJob]:
    """The campaign's bins: ``spec.bin_trials`` trials each (the last one fewer)."""
    per_bin = spec.bin_trials
    n_bins = -(-spec.trials // per_bin)
    return [
        BinJob(spec, str(table_path), b, b * per_bin, min(per_bin, spec.trials - b * per_bin))
        for b in range(n_bins)
    ]


#: This worker process's models, set by the pool's initializer (:func:`_init_worker`):
#: one per worker, loaded on its first bin.
_WORKER_MODELS: list[Models] = []


def _init_worker(table_path: str, settings: Any) -> None:
    ignore_sigint()
    _WORKER_MODELS[:] = [Models(table_path, settings)]


def _run_bin_job(job: BinJob) -> list[AttemptRecord]:
    return run_bin(job, _WORKER_MODELS[0])


def run_parallel(
    jobs: list[BinJob],
    workers: int,
    models: Models,
    on_bin: Callable[[BinJob, list[AttemptRecord]], None],
) -> None:
    """Run the bins on worker processes; ``on_bin`` gets each bin's records once.

    ``on_bin`` is called as each worker returns, so an interrupt keeps exactly the
    bins that finished; the workers still running are terminated rather than waited
    for, so a second Ctrl-C is never needed.
    """
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    ctx = multiprocessing.get_context("spawn")  # MuJoCo and threads do not fork well
    # No more workers than bins: each one only adds start-up.
    n = max(min(workers, len(jobs)), 1)
    pool = ProcessPoolExecutor(
        max_workers=n,
        mp_context=ctx,
        initializer=_init_worker,
        initargs=(models.table_path, models.settings),
    )
    clean = False
    try:
        with workers_ignore_sigint():  # the workers start on the first submits
            futures = {pool.submit(_run_bin_job, job): job for job in jobs}
        for f in as_completed(futures):
            on_bin(futures[f], f.result())
        clean = True
    finally:
        if clean:
            pool.shutdown(wait=True)
        else:
            # The running bins' records are lost anyway: stop them now, not at their end.
            procs = list((getattr(pool, "_processes", None) or {}).values())
            pool.shutdown(wait=False, cancel_futures=True)
            for proc in procs:
                proc.terminate()
