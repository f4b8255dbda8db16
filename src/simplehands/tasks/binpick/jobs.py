"""A campaign's bins as jobs, the models they decide with, and the worker pool that runs them.

Each bin is a :class:`BinJob`; the fitted localizer (and ``regrasp``'s capture
predictor) of a table are a :class:`Models`, loaded once per run in this process and
once per worker process (the pool's initializer gives every worker its own), never
a cache at module level shared by whichever code happens to ask.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from simplehands._sigint import ignore_sigint, workers_ignore_sigint
from simplehands.tasks.binpick.record import AttemptRecord
from simplehands.tasks.binpick.spec import CampaignSpec
from simplehands.tasks.binpick.tables import fit_localizer


@dataclass(frozen=True, slots=True)
class BinJob:
    """One bin of a campaign: ``n_trials`` trials from ``first_trial`` on bin ``index``."""

    spec: CampaignSpec
    table_path: str
    index: int
    first_trial: int
    n_trials: int


def localizer_settings(spec: CampaignSpec) -> Any:
    """The :class:`~simplehands.localize.LocalizerSettings` of a campaign."""
    from simplehands.localize import LocalizerSettings

    return LocalizerSettings(
        threshold=spec.threshold,
        position_tol=spec.class_position_tol,
        angle_tol=spec.class_angle_tol,
        min_class_size=spec.min_class_size,
        n_neighbors=spec.n_neighbors,
        use_load=spec.use_load,
    )


@dataclass
class Models:
    """The fitted models of one table and localizer settings, each fitted on first use.

    Parameters
    ----------
    table_path : str
        The training table's folder.
    settings : LocalizerSettings
    """

    table_path: str
    settings: Any
    _localizer: Any = field(default=None, repr=False)
    _capture: Any = field(default=None, repr=False)

    @classmethod
    def of(cls, spec: CampaignSpec, table_path: str | Path) -> Models:
        """The models of a campaign's table."""
        return cls(str(table_path), localizer_settings(spec))

    def serves(self, spec: CampaignSpec, table_path: str | Path) -> bool:
        """Whether these are the models of ``spec`` on ``table_path`` (a comparison's
        strategies share them when they share the table)."""
        return self.table_path == str(table_path) and self.settings == localizer_settings(spec)

    @property
    def localizer(self) -> Any:
        """The fitted :class:`~simplehands.localize.Localizer`."""
        if self._localizer is None:
            self._localizer = fit_localizer(Path(self.table_path), self.settings)
        return self._localizer

    @property
    def capture(self) -> Any:
        """``regrasp``'s :class:`~simplehands.localize.capture.CapturePredictor`."""
        if self._capture is None:
            from simplehands.localize.capture import CapturePredictor
            from simplehands.tables.storage import load

            # regrasp's attempts are shaken and swept: learn from such grasps only.
            table = load(Path(self.table_path))[0]
            self._capture = CapturePredictor.from_table(table, preparation="shake+sweep")
        return self._capture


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
    from simplehands.tasks.binpick.loop import run_bin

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
