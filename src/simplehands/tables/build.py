"""Building a grasp table: plan the chunks, map them over workers, keep what is done.

:func:`simplehands.tables.executor.map_jobs` runs the chunks: in this process for one
chunk, one worker or ``workers=0``; otherwise on a pool of worker processes that
starts in well under a second; ``scheduler`` joins an existing Dask cluster instead
(its workers must see ``out_dir``, e.g. on a shared filesystem). Each task writes its
own part and returns only a summary. With ``resume`` the parts already complete are
kept and only the missing chunks are built; a worker killed mid-chunk has its chunk
recomputed.
"""

from __future__ import annotations

import functools
import threading
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from simplehands.errors import ParameterError, SimpleHandsError
from simplehands.tables.chunk import PROGRESS_TOPIC, run_chunk
from simplehands.tables.executor import choose_executor, map_jobs
from simplehands.tables.progress import Progress
from simplehands.tables.spec import TableSpec
from simplehands.tables.storage import exclusive_out_dir, inspect_out_dir, staging_dir


@dataclass(frozen=True, slots=True)
class BuildReport:
    """What a build did.

    Attributes
    ----------
    samples : int
        Rows in the finished table.
    chunks_built, chunks_kept : int
        Parts written by this build, and parts kept from an earlier one.
    status_counts, held_counts : dict
        Counts over the chunks built now.
    seconds : float
        Wall time of the build.
    """

    out_dir: str
    samples: int
    chunks_built: int
    chunks_kept: int
    status_counts: dict[str, int] = field(default_factory=dict)
    held_counts: dict[int, int] = field(default_factory=dict)
    seconds: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return {
            "out_dir": self.out_dir,
            "samples": self.samples,
            "chunks_built": self.chunks_built,
            "chunks_kept": self.chunks_kept,
            "status_counts": dict(self.status_counts),
            "held_counts": {str(k): v for k, v in sorted(self.held_counts.items())},
            "seconds": round(self.seconds, 3),
        }


def _exclusive(fn: Any) -> Any:
    """Run ``fn(spec, out_dir, ...)`` holding ``out_dir``'s lock (one writer at a time)."""

    @functools.wraps(fn)
    def locked(spec: TableSpec, out_dir: str | Path, **kwargs: Any) -> BuildReport:
        with exclusive_out_dir(Path(out_dir)):
            return fn(spec, out_dir, **kwargs)  # type: ignore[no-any-return]

    return locked


@_exclusive
def build_table(
    spec: TableSpec,
    out_dir: str | Path,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    progress: bool | None = None,
) -> BuildReport:
    """Build (or finish, with ``resume``) the table of ``spec`` into ``out_dir``.

    Parameters
    ----------
    spec : TableSpec
    out_dir : path
        Table folder; refused if it holds anything but parts of this spec's table, or
        if another build holds its lock (``.OUT.lock`` beside it).
    workers : int, optional
        Local worker processes (default: the CPU count); 0 = in this process.
    scheduler : str, optional
        Address of an existing Dask scheduler (``tcp://host:8786``).
    resume : bool
        Keep complete parts already in ``out_dir`` and build the rest.
    progress : bool, optional
        Show progress on stderr (default on).
    """
    out = Path(out_dir)
    if workers is not None and (isinstance(workers, bool) or workers < 0):
        raise ParameterError("--workers", workers, "an integer >= 0")
    validate_spec(spec)
    state = inspect_out_dir(out, spec)
    if state.complete and not resume:
        raise SimpleHandsError(
            f"--out={str(out)!r} already holds {len(state.complete)} part(s) of this table; "
            "pass --resume to finish it, or choose a new folder"
        )
    out.mkdir(parents=True, exist_ok=True)
    todo = [c for c in range(spec.n_chunks) if c not in state.complete]
    bar = Progress(sum(len(spec.chunk_range(c)) for c in todo), "grasps", enabled=progress)
    tally = _Tally(spec, bar)
    t0 = time.perf_counter()
    try:
        _run_chunks(spec, out, todo, tally, workers=workers, scheduler=scheduler)
    finally:
        bar.close()
        _remove_empty(staging_dir(out))
    return BuildReport(
        out_dir=str(out),
        samples=spec.samples,
        chunks_built=len(todo),
        chunks_kept=len(state.complete),
        status_counts=dict(tally.statuses),
        held_counts=dict(tally.held),
        seconds=time.perf_counter() - t0,
    )


class _Tally:
    """Statuses and held counts of the chunks built, and the progress bar's grasps.

    Grasps of each chunk the bar has counted (per-sample events) are remembered, so a
    chunk's summary adds only the rest; a rerun chunk (killed worker) is not counted
    twice. Events and summaries may arrive on different threads, hence the lock.
    """

    def __init__(self, spec: TableSpec, bar: Progress) -> None:
        self.spec, self.bar = spec, bar
        self.statuses: Counter[str] = Counter()
        self.held: Counter[int] = Counter()
        self.counted: Counter[int] = Counter()
        self.finished: set[int] = set()
        self.lock = threading.Lock()

    def on_sample(self, chunk: int) -> None:
        """One grasp of ``chunk`` finished."""
        with self.lock:
            if chunk in self.finished or self.counted[chunk] >= len(self.spec.chunk_range(chunk)):
                return
            self.counted[chunk] += 1
        self.bar.update(1)

    def account(self, summary: dict[str, Any]) -> None:
        """A chunk finished, with the summary ``run_chunk`` returns."""
        self.statuses.update(summary["status_counts"])
        self.held.update({int(k): v for k, v in summary["held_counts"].items()})
        with self.lock:
            self.finished.add(summary["chunk"])
            rest = summary["rows"] - self.counted[summary["chunk"]]
        self.bar.update(max(rest, 0))


def _run_chunks(
    spec: TableSpec,
    out: Path,
    todo: list[int],
    tally: _Tally,
    *,
    workers: int | None,
    scheduler: str | None,
) -> None:
    """Build the chunks ``todo`` inline, on a local pool, or on a Dask scheduler."""
    spec_dict, where = spec.to_dict(), str(out.resolve())
    kind = choose_executor(len(todo), workers, scheduler)
    if kind == "inline":
        # In this process the bar moves grasp by grasp through ``on_sample``.
        for chunk in todo:
            summary = run_chunk(
                spec_dict, chunk, where, on_sample=functools.partial(tally.on_sample, chunk)
            )
            tally.account(summary)
        return
    map_jobs(
        run_chunk,
        [(spec_dict, chunk, where) for chunk in todo],
        tally.account,
        workers=workers,
        scheduler=scheduler,
        executor=kind,
        keys=[f"chunk-{spec.digest}-{chunk}" for chunk in todo],
        # Workers (pool or Dask) post one event per finished grasp (PROGRESS_TOPIC).
        events=(PROGRESS_TOPIC, lambda event: tally.on_sample(int(event[1]["chunk"]))),
    )


def validate_spec(spec: TableSpec) -> None:
    """Check everything a worker will need, before any work starts.

    The objects and the hand are built once here, so an unknown object, a bad size or
    an invalid hand setting is reported in one line instead of failing every task.
    """
    from simplehands.tables.chunk import resolve_generator

    try:
        resolve_generator(spec.generator)
    except (ImportError, AttributeError) as exc:
        raise ParameterError(
            "generator", spec.generator, f"an importable generator ({exc})"
        ) from None
    if spec.generator in ("dynamic", "kinematic", "refine", "bin_attempt"):
        from simplehands.tables.generators.common import hand_of, objects_of

        hand_of(spec)
        objects = objects_of(spec)
        if spec.generator in ("dynamic", "bin_attempt"):
            from simplehands.sim.episode import EpisodeSpec

            try:
                EpisodeSpec(**spec.episode)
            except TypeError as exc:
                raise ParameterError(
                    "episode", spec.episode, f"EpisodeSpec fields ({exc})"
                ) from None
        if spec.scene != "bin" and sum(n for _, n in objects) != 1:
            raise ParameterError(
                "objects", spec.objects, f"exactly one object for the {spec.scene} scene"
            )


def _remove_empty(path: Path) -> None:
    try:
        for leftover in path.glob("*.tmp"):
            leftover.unlink(missing_ok=True)
        path.rmdir()
    except OSError:
        pass
