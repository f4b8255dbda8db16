"""The bin-picking campaign of Sec. 1.1 and Figs. 2-3: reach, grasp, withdraw, classify, retry.

For a hand and a part set, :func:`run_campaign` builds (or reuses from the cache) the
strategy's bin grasp table, fits the localizer on it, and runs trials. A trial
repeats attempts — the strategy's preparation, a blind grasp, withdraw, classify from
the encoders — until the localizer accepts (one part, a recognized pose, confident)
or the attempt budget is spent. An accepted part leaves the bin and the next trial
starts on the bin as it is; a rejected grasp drops its parts back in.

Trials run in *bins*: bin ``b`` is dropped from ``SeedSequence(seed, spawn_key=(B, b))``
and serves ``picks_per_bin`` trials (by default half its parts; then a new bin is
dropped, as a half-empty tote is swapped for a full one), so the same
seed gives the same bins for every strategy (:func:`run_comparison` relies on it) and
the same results however many worker processes share the bins.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from simplehands.sim.engine import engine_info
from simplehands.tables.progress import Progress
from simplehands.tasks.binpick.jobs import bin_jobs, run_parallel
from simplehands.tasks.binpick.journal import Journal, critical
from simplehands.tasks.binpick.loop import run_bin
from simplehands.tasks.binpick.models import BinJob, Models
from simplehands.tasks.binpick.record import AttemptRecord
from simplehands.tasks.binpick.score import summarize
from simplehands.tasks.binpick.spec import (
    CampaignSpec,
    bin_friction,
    campaign_episode,
    hand_dict,
)
from simplehands.tasks.binpick.tables import ensure_table, table_spec


@dataclass(frozen=True, slots=True)
class CampaignResult:
    """A campaign's spec, attempt records (as saved: dicts) and summary numbers."""

    spec: CampaignSpec
    records: tuple[dict[str, Any], ...]
    summary: dict[str, Any]
    table: dict[str, Any]
    interrupted: bool = False
    wall_seconds: float = 0.0

    @property
    def attempt_records(self) -> tuple[AttemptRecord, ...]:
        """The records as frozen :class:`AttemptRecord` objects."""
        return tuple(AttemptRecord.from_dict(r) for r in self.records)

    def to_dict(self) -> dict[str, Any]:
        """The spec, the summary numbers and the table (the records apart)."""
        return {
            "spec": self.spec.to_dict(),
            **self.summary,
            "table": self.table,
            "interrupted": self.interrupted,
            "wall_seconds": self.wall_seconds,
            "environment": engine_info(),
        }


def prepare_table(
    spec: CampaignSpec,
    cache: str | Path | None,
    *,
    workers: int | None = None,
    progress: bool | None = None,
    models: Models | None = None,
) -> tuple[Path, dict[str, Any], Models]:
    """Build or reuse the strategy's table; its folder, a description, its models
    (``models`` reused when they are this table's)."""
    tspec = table_spec(
        spec.strategy if spec.table_kind == "strategy" else "mixed",
        objects=spec.objects,
        samples=spec.table_samples,
        seed=spec.table_seed,
        hand=hand_dict(spec),
        friction=bin_friction(spec),
        episode=campaign_episode(spec),
    )
    path, built = ensure_table(tspec, cache, workers=workers, progress=progress)
    if models is None or built or not models.serves(spec, path):
        models = Models.of(spec, path)
    return (
        path,
        {
            "path": str(path),
            "digest": tspec.digest,
            "samples": tspec.samples,
            "built_now": built,
            "pose_classes": models.localizer.n_classes,
        },
        models,
    )


def run_campaign(
    spec: CampaignSpec,
    *,
    cache: str | Path | None = None,
    workers: int | None = None,
    progress: bool | None = None,
    on_record: Callable[[dict[str, Any]], None] | None = None,
    journal: Journal | None = None,
    models: Models | None = None,
) -> CampaignResult:
    """Run ``spec``'s campaign (building its table first if it is not cached).

    Parameters
    ----------
    workers : int, optional
        Worker processes for the table build and the bins (0 or 1: this process).
    on_record : callable, optional
        Called with every attempt record (its dict) as it is made (serial runs only).
    journal : Journal, optional
        Append every record to it as it is made (serial runs; a whole bin's as the bin
        returns with workers); the bins it already holds done are not rerun.
    models : Models, optional
        The fitted models of an earlier campaign, reused if they are this table's.

    Returns
    -------
    CampaignResult
        With ``interrupted=True`` and the trials so far if Ctrl-C stopped it; every
        finished record appears once.
    """
    return _run(spec, cache, workers, progress, on_record, journal, models)[0]


def _run(
    spec: CampaignSpec,
    cache: str | Path | None,
    workers: int | None,
    progress: bool | None,
    on_record: Callable[[dict[str, Any]], None] | None,
    journal: Journal | None,
    models: Models | None,
) -> tuple[CampaignResult, Models]:
    t0 = time.perf_counter()
    path, table, models = prepare_table(
        spec, cache, workers=workers or 0, progress=progress, models=models
    )
    done = journal.done if journal is not None else {}
    records: list[dict[str, Any]] = []
    bar = Progress(spec.trials, f"{spec.strategy} trials", enabled=progress)
    todo = []
    for job in bin_jobs(spec, path):
        kept = done.get((spec.strategy, job.index))
        if kept is None:
            todo.append(job)
        else:
            records.extend(kept)
            bar.update(job.n_trials)

    def keep(rec: AttemptRecord) -> None:
        d = rec.to_dict()
        with critical():  # in memory and in the journal, or in neither
            records.append(d)
            if journal is not None:
                journal.record(d)
        if rec.accept or rec.attempt == spec.attempts:
            bar.update(1)
        if on_record is not None:
            on_record(d)

    def keep_bin(job: BinJob, recs: list[AttemptRecord]) -> None:
        dicts = [r.to_dict() for r in recs]
        with critical():  # in memory and in the journal, or in neither
            records.extend(dicts)
            if journal is not None:
                journal.start(job.spec.strategy, job.index)
                for d in dicts:
                    journal.record(d)
                journal.finish(job.spec.strategy, job.index)
        bar.update(job.n_trials)

    interrupted = False
    try:
        if workers is None or workers <= 1 or len(todo) <= 1:
            # Records reach ``records`` as they are made, so Ctrl-C keeps them all.
            for job in todo:
                if journal is not None:
                    journal.start(spec.strategy, job.index)
                run_bin(job, models, on_record=keep)
                if journal is not None:
                    journal.finish(spec.strategy, job.index)
        else:
            run_parallel(todo, workers, models, keep_bin)
    except KeyboardInterrupt:
        interrupted = True  # SIGINT, or SIGTERM under ``stop_on_signals``
    finally:
        bar.close()
    records.sort(key=lambda r: (r["trial"], r["attempt"]))
    trials = len({r["trial"] for r in records}) if interrupted else spec.trials
    result = CampaignResult(spec=spec, records=tuple(records), summary=summarize(records, trials),
                            table=table, interrupted=interrupted,
                            wall_seconds=time.perf_counter() - t0)  # fmt: skip
    return result, models


def run_comparison(
    spec: CampaignSpec,
    strategies: tuple[str, ...],
    *,
    cache: str | Path | None = None,
    workers: int | None = None,
    progress: bool | None = None,
    journal: Journal | None = None,
) -> dict[str, CampaignResult]:
    """Run ``spec`` once per strategy on the same bins (same seeds), side by side.

    Strategies that share a table (``table_kind="mixed"``) share its fitted models.
    """
    out: dict[str, CampaignResult] = {}
    models: Models | None = None
    for s in strategies:
        res, models = _run(replace(spec, strategy=s), cache, workers, progress, None,
                           journal, models)  # fmt: skip
        out[s] = res
        if res.interrupted:
            break
    return out
