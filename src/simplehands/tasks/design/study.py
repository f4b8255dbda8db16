"""The hand design study: optuna multi-objective search, resumable, in parallel.

:func:`run_study` keeps an optuna study in ``DIR/study.journal`` (a JournalStorage on a
file: no database; every worker appends to it under a file lock) and runs trials until
``trials`` of them are complete. A killed search resumes with ``resume=True``: trials
left running by the kill are marked failed and their parameters queued again, so the
study ends with the same number of complete trials.

The sampler is NSGA-II (``optuna.samplers.NSGAIISampler``) on five objectives:
maximize P(one held) plain and after shake+sweep, maximize recognizability from the
encoders and the actuator, minimize the number of distinct held poses and the hand
friction (:mod:`simplehands.tasks.design.evaluate`). Every trial is scored on the
same bins (``StudySpec.seeds``).

Workers are local processes (``workers``) or the workers of a running Dask scheduler
(``scheduler``); each runs trials one at a time against the shared journal.
"""

from __future__ import annotations

import json
import math
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Literal

from simplehands.errors import ParameterError, SimpleHandsError

#: (objective, direction) in the order optuna stores them.
#: Optuna's direction of each objective.
Direction = Literal["minimize", "maximize"]

OBJECTIVES: tuple[tuple[str, Direction], ...] = (
    ("p_one_plain", "maximize"),
    ("p_one_shake_sweep", "maximize"),
    ("recognizability", "maximize"),
    ("n_poses", "minimize"),
    ("friction", "minimize"),
)
STUDY_NAME = "hand-design"
JOURNAL = "study.journal"
SPEC_FILE = "study.json"


@dataclass(frozen=True, slots=True)
class StudySpec:
    """What a study's trials are scored on (fixed when the study is created).

    Parameters
    ----------
    seeds : int
        Bins per strategy; the bins of seeds ``first_seed ..`` (common to every trial).
    first_seed : int
    objects : str
        The bin's parts.
    scene_friction : float, optional
        Friction of the parts and the bin (``None``: ``sim.BIN_FRICTION``).
    sampler_seed : int
        Seed of NSGA-II's draws.
    population : int
        NSGA-II's population size.
    """

    seeds: int = 8
    first_seed: int = 0
    objects: str = "cylinder:10"
    scene_friction: float | None = None
    sampler_seed: int = 0
    population: int = 24

    def __post_init__(self) -> None:
        for name, low in (("seeds", 1), ("first_seed", 0), ("sampler_seed", 0), ("population", 2)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < low:
                raise ParameterError(f"--{name.replace('_', '-')}", v, f"an integer >= {low}")
        from simplehands.tasks.binpick import check_bin

        check_bin(self.objects, self.scene_friction)

    @property
    def seed_range(self) -> range:
        return range(self.first_seed, self.first_seed + self.seeds)

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def _storage(out: Path) -> Any:
    import optuna
    from optuna.storages.journal import JournalFileBackend

    return optuna.storages.JournalStorage(JournalFileBackend(str(out / JOURNAL)))


def load_study(out: Path, spec: StudySpec | None = None, worker: int = 0) -> Any:
    """The study in ``out`` (created with ``spec``'s sampler if it is not there).

    ``worker`` offsets the sampler's seed: workers with one seed would draw the same
    parameters at the same moment.
    """
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)  # one line a study, not a trial
    spec = spec or read_spec(out)
    sampler = optuna.samplers.NSGAIISampler(
        population_size=spec.population, seed=spec.sampler_seed + 7919 * worker
    )
    return optuna.create_study(
        study_name=STUDY_NAME,
        storage=_storage(out),
        directions=[d for _, d in OBJECTIVES],
        sampler=sampler,
        load_if_exists=True,
    )


def read_spec(out: Path) -> StudySpec:
    """The spec a study in ``out`` was created with."""
    path = out / SPEC_FILE
    if not path.is_file():
        raise SimpleHandsError(f"{out} holds no design study (no {SPEC_FILE})")
    return StudySpec(**json.loads(path.read_text(encoding="utf-8")))


def _requeue_running(study: Any) -> int:
    """Mark trials a kill left RUNNING as failed and queue their parameters again."""
    from optuna.trial import TrialState

    n = 0
    for t in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
        study._storage.set_trial_state_values(t._trial_id, TrialState.FAIL)
        study.enqueue_trial(t.params, skip_if_exists=False)
        n += 1
    return n


def _n_complete(study: Any) -> int:
    from optuna.trial import TrialState

    return len(study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)))


def objective_values(scores: dict[str, float]) -> list[float]:
    """The optuna objective vector of a design's scores (order of :data:`OBJECTIVES`)."""
    return [float(scores[name]) for name, _ in OBJECTIVES]


def _objective(spec: StudySpec) -> Any:
    from simplehands.tasks.design.evaluate import evaluate_design
    from simplehands.tasks.design.space import design_of, suggest

    def objective(trial: Any) -> list[float]:
        params = suggest(trial)
        design = design_of(params, name=f"trial-{trial.number}")
        scores = evaluate_design(
            design, spec.seed_range, objects=spec.objects, scene_friction=spec.scene_friction
        )
        for k, v in scores.items():
            trial.set_user_attr(k, v if math.isfinite(v) else None)
        return objective_values(scores)

    return objective


def work(out: str, trials: int, worker: int = 0) -> int:
    """One worker (number ``worker``): run trials one at a time until ``trials`` are
    complete.

    Returns
    -------
    int
        Trials this worker completed.
    """
    import warnings

    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    path = Path(out)
    spec = read_spec(path)
    study = load_study(path, spec, worker)
    objective = _objective(spec)
    done = 0
    with warnings.catch_warnings():
        # NSGA-II's and the journal's experimental-feature notes are not results.
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        while _n_complete(study) < trials:
            # A trial that raises is recorded as failed (its error in the journal), and
            # the study goes on: one bad corner of the box must not stop a long run.
            study.optimize(objective, n_trials=1, catch=(Exception,))
            done += 1
    return done


def run_study(
    out: Path,
    *,
    trials: int,
    spec: StudySpec | None = None,
    workers: int = 1,
    scheduler: str | None = None,
    resume: bool = False,
    on_complete: Callable[[int], None] | None = None,
) -> dict[str, Any]:
    """Run (or resume) the study in ``out`` until ``trials`` trials are complete.

    Parameters
    ----------
    out : Path
        The study folder (journal, spec, and what :func:`export_trials` writes).
    trials : int
        Complete trials to reach.
    spec : StudySpec, optional
        For a new study; a resumed one keeps its own (``None``: defaults).
    workers : int
        Local worker processes (0 or 1: in this process).
    scheduler : str, optional
        Address of a Dask scheduler whose workers run the trials instead.
    resume : bool
        Continue the study already in ``out`` (else ``out`` must hold none).
    on_complete : callable, optional
        Called with the number of complete trials whenever it changes (a progress
        bar), from a thread of this process that reads the study's storage.

    Returns
    -------
    dict
        ``complete``, ``requeued`` (trials a kill left running), ``out``.
    """
    if isinstance(trials, bool) or not isinstance(trials, int) or trials < 1:
        raise ParameterError("--trials", trials, "an integer >= 1")
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 0:
        raise ParameterError("--workers", workers, "an integer >= 0")
    exists = (out / SPEC_FILE).is_file()
    if exists and not resume:
        raise ParameterError("--out", str(out), "a folder without a study, or --resume")
    if resume and not exists:
        raise ParameterError("--resume", str(out), "a folder that holds a study")
    if resume:
        if spec is not None and spec != read_spec(out):
            raise ParameterError("--resume", str(out), "the study's own settings")
        spec = read_spec(out)
    else:
        from simplehands._atomic import write_text_atomic

        spec = spec or StudySpec()
        out.mkdir(parents=True, exist_ok=True)
        write_text_atomic(out / SPEC_FILE, json.dumps(spec.to_dict(), indent=1))
    study = load_study(out, spec)
    requeued = _requeue_running(study) if resume else 0
    with _watch(study, on_complete):
        _run_workers(out, trials, workers, scheduler)
    return {"complete": _n_complete(load_study(out, spec)), "requeued": requeued, "out": str(out)}


@contextmanager
def _watch(
    study: Any, on_complete: Callable[[int], None] | None, interval: float = 1.0
) -> Iterator[None]:
    """Call ``on_complete(n)`` as the study's count of complete trials changes; the
    trials may run in other processes, so the shared storage is read every ``interval``."""
    if on_complete is None:
        yield
        return
    stop = threading.Event()
    seen = [-1]

    def check() -> None:
        n = _n_complete(study)
        if n != seen[0]:
            seen[0] = n
            on_complete(n)

    def loop() -> None:
        while not stop.wait(interval):
            check()

    check()
    thread = threading.Thread(target=loop, name="design-progress", daemon=True)
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join()
        check()


def _run_workers(out: Path, trials: int, workers: int, scheduler: str | None) -> None:
    if scheduler is not None:
        from dask.distributed import Client

        # dask.distributed ships no type hints: Client is an untyped call.
        with Client(scheduler) as client:  # type: ignore[no-untyped-call]
            n = max(len(client.scheduler_info().get("workers", {})), 1)
            futures = [client.submit(work, str(out), trials, k, pure=False) for k in range(n)]
            client.gather(futures)
    elif workers <= 1:
        work(str(out), trials)
    else:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(workers) as pool:
            list(pool.map(work, [str(out)] * workers, [trials] * workers, range(workers)))
