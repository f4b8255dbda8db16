"""Where the jobs of a build run: in this process, on a process pool, or on Dask.

A grasp-table build (and a bin-picking campaign) is a list of independent jobs whose
results come back as small summaries. Three executors run them:

``inline``
    In this process, one after the other: no start-up at all. Chosen for one job, for
    one worker, and for ``workers=0``.
``processes``
    A pool of spawned worker processes (``concurrent.futures``), one job at a time
    each; it starts in well under a second, since each worker only imports the
    library (in parallel with the others). Chosen for several jobs and workers on
    this machine. A worker that dies (killed, out of memory) loses only its job:
    the pool is restarted and every unfinished job submitted again, up to
    :data:`MAX_RESTARTS` times.
``dask``
    Dask distributed: ``scheduler`` joins an existing cluster (``tcp://host:8786``,
    e.g. started by dask-jobqueue on SLURM) whose workers see the output folder; with
    no scheduler, ``executor="dask"`` starts a local cluster. On one machine a local
    cluster only adds its start-up (seconds) to what a process pool does, so ``auto``
    never picks it; it pays where the work spreads over machines.

A job may report progress from inside with :func:`post_event`: on a pool the event
travels back over the worker's own connection to a listener in this process, on Dask
through the worker's event log; either way the ``events`` handler of :func:`map_jobs`
receives ``(time, payload)`` in this process. Each pool worker has a connection of its
own, not a share of one ``multiprocessing.Queue``: a worker killed while it writes to
a shared queue dies holding the queue's write lock, and every other worker then hangs
at exit waiting for it (seen as a build that never ends after a worker was killed).

Jobs are pure functions of their arguments (a table chunk depends only on the spec
and its index), so the executor never changes a result, only where it is computed.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
import secrets
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from multiprocessing.connection import Client, Connection, Listener
from typing import Any

from simplehands._sigint import ignore_sigint, workers_ignore_sigint
from simplehands.errors import ParameterError, SimpleHandsError

EXECUTORS = ("auto", "inline", "processes", "dask")
#: Pool restarts after dead workers before a build gives up.
MAX_RESTARTS = 3

#: In a pool worker started with an event channel: its connection to the parent.
_EVENT_CONN: Connection | None = None


def _init_worker(events: tuple[Any, bytes] | None) -> None:
    """Pool worker initializer: Ctrl-C is the parent's; events go to the listener at
    ``events`` (address, authkey), over a connection of this worker's own."""
    global _EVENT_CONN
    ignore_sigint()
    _EVENT_CONN = None if events is None else Client(events[0], authkey=events[1])


class EventChannel:
    """A listener in this process that hands pool workers' events to ``handler``.

    Every worker connects once (:func:`_init_worker`) and sends ``(topic, time,
    payload)`` tuples; one thread per connection reads them until the worker exits,
    and the handler receives ``(time, payload)`` for events of ``topic``, one call at
    a time. A worker that dies only ends its own connection.
    """

    def __init__(self, topic: str, handler: Callable[[Any], None]) -> None:
        self._topic = topic
        self._handler = handler
        self._lock = threading.Lock()
        self.authkey = secrets.token_bytes(16)
        self._listener = Listener(authkey=self.authkey)
        self.address = self._listener.address
        self._closed = False
        self._readers: list[threading.Thread] = []
        threading.Thread(target=self._accept, name="simplehands-events", daemon=True).start()

    def _accept(self) -> None:
        while True:
            try:
                conn = self._listener.accept()
            except (OSError, EOFError, multiprocessing.AuthenticationError):
                if self._closed:
                    return
                continue  # a failed handshake: keep listening for the others
            reader = threading.Thread(target=self._read, args=(conn,), daemon=True)
            self._readers.append(reader)
            reader.start()

    def _read(self, conn: Connection) -> None:
        with conn:
            while True:
                try:
                    topic, when, payload = conn.recv()
                except (EOFError, OSError):
                    return  # the worker exited (or died)
                if topic == self._topic and not self._closed:
                    with self._lock:
                        self._handler((when, payload))

    def close(self, wait: float = 2.0) -> None:
        """Stop listening; wait up to ``wait`` seconds for the events of workers that
        have exited (their connections end), then drop whatever still arrives."""
        self._listener.close()
        deadline = time.monotonic() + wait
        for reader in list(self._readers):
            reader.join(timeout=max(deadline - time.monotonic(), 0.0))
        self._closed = True


def post_event(topic: str, payload: dict[str, Any]) -> bool:
    """From inside a job, send ``payload`` under ``topic`` to the process that maps it.

    Returns whether there was anyone to send it to (a pool started with ``events``,
    or a Dask worker); in this process (``inline``) it does nothing.
    """
    if _EVENT_CONN is not None:
        try:
            _EVENT_CONN.send((topic, time.time(), payload))
        except OSError:  # the parent stopped listening: progress is not worth a failure
            return False
        return True
    if "distributed" in sys.modules:
        from distributed import get_worker

        try:
            worker = get_worker()
        except ValueError:  # not running in a worker
            return False
        worker.log_event(topic, payload)
        return True
    return False


def in_worker() -> bool:
    """Whether :func:`post_event` would reach a parent (a pool or Dask worker)."""
    if _EVENT_CONN is not None:
        return True
    if "distributed" not in sys.modules:
        return False
    from distributed import get_worker

    try:
        get_worker()
    except ValueError:
        return False
    return True


def cpu_count() -> int:
    """CPUs this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def choose_executor(
    n_jobs: int, workers: int | None, scheduler: str | None = None, executor: str = "auto"
) -> str:
    """The executor that runs ``n_jobs`` jobs (see the module docstring).

    Parameters
    ----------
    n_jobs : int
    workers : int, optional
        Worker processes; ``None`` = one per CPU; 0 = in this process.
    scheduler : str, optional
        A Dask scheduler address: always ``dask``.
    executor : str
        ``auto`` or one of the executors, to force it.
    """
    if executor not in EXECUTORS:
        raise ParameterError("executor", executor, f"one of {', '.join(EXECUTORS)}")
    if workers is not None and (isinstance(workers, bool) or workers < 0):
        raise ParameterError("--workers", workers, "an integer >= 0")
    if scheduler is not None:
        return "dask"
    if executor != "auto":
        return executor
    n = cpu_count() if workers is None else workers
    return "inline" if n <= 1 or n_jobs <= 1 else "processes"


@contextmanager
def process_pool(workers: int, events: EventChannel | None = None) -> Iterator[ProcessPoolExecutor]:
    """A pool of ``workers`` spawned processes (MuJoCo and threads do not fork well);
    their :func:`post_event` calls go to the channel ``events``."""
    ctx = multiprocessing.get_context("spawn")
    pool = ProcessPoolExecutor(
        max_workers=max(workers, 1),
        mp_context=ctx,
        initializer=_init_worker,
        initargs=(None if events is None else (events.address, events.authkey),),
    )
    try:
        yield pool
    except BaseException:
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)


def map_jobs(
    fn: Callable[..., Any],
    jobs: Sequence[tuple[Any, ...]],
    on_result: Callable[[Any], None],
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    executor: str = "auto",
    keys: Sequence[str] | None = None,
    events: tuple[str, Callable[[Any], None]] | None = None,
) -> str:
    """Run ``fn(*job)`` for every job; ``on_result(result)`` as each one finishes.

    Parameters
    ----------
    fn : callable
        Importable by worker processes (a module-level function).
    jobs : sequence of tuple
        Arguments of each call.
    on_result : callable
        Called in this process, in completion order.
    workers, scheduler, executor
        As in :func:`choose_executor`.
    keys : sequence of str, optional
        Dask task keys (unique per job), so that a resubmitted build reuses them.
    events : (topic, handler), optional
        ``handler((time, payload))`` in this process for every :func:`post_event` of
        ``topic`` from a job on the pool or on Dask (progress within a job); inline
        jobs post nothing.

    Returns
    -------
    str
        The executor that ran the jobs.
    """
    kind = choose_executor(len(jobs), workers, scheduler, executor)
    if not jobs:
        return kind
    if kind == "inline":
        for job in jobs:
            on_result(fn(*job))
    elif kind == "processes":
        n = cpu_count() if workers is None else workers
        _run_processes(fn, list(jobs), on_result, max(min(n, len(jobs)), 1), events)
    else:
        _run_dask(fn, list(jobs), on_result, workers, scheduler, keys, events)
    return kind


def _run_processes(
    fn: Callable[..., Any],
    jobs: list[tuple[Any, ...]],
    on_result: Callable[[Any], None],
    workers: int,
    events: tuple[str, Callable[[Any], None]] | None = None,
) -> None:
    channel = None if events is None else EventChannel(*events)
    try:
        _run_pools(fn, jobs, on_result, workers, channel)
    finally:
        if channel is not None:
            channel.close()


def _run_pools(
    fn: Callable[..., Any],
    jobs: list[tuple[Any, ...]],
    on_result: Callable[[Any], None],
    workers: int,
    channel: EventChannel | None,
) -> None:
    todo = dict(enumerate(jobs))
    for _ in range(MAX_RESTARTS + 1):
        with process_pool(min(workers, len(todo)), channel) as pool:
            futures: dict[Future[Any], int] = {pool.submit(fn, *job): i for i, job in todo.items()}
            broken = False
            pending = set(futures)
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for f in done:
                    try:
                        result = f.result()
                    except BrokenProcessPool:
                        broken = True  # a worker died: its job (and the queued ones) again
                        continue
                    on_result(result)
                    del todo[futures[f]]
            if not broken:
                return
    raise SimpleHandsError(
        f"worker processes died {MAX_RESTARTS + 1} times; {len(todo)} job(s) not done"
    )


def _run_dask(
    fn: Callable[..., Any],
    jobs: list[tuple[Any, ...]],
    on_result: Callable[[Any], None],
    workers: int | None,
    scheduler: str | None,
    keys: Sequence[str] | None,
    events: tuple[str, Callable[[Any], None]] | None = None,
) -> None:
    from distributed import Client, LocalCluster, as_completed

    cluster = None
    if scheduler is None:
        with workers_ignore_sigint():  # Ctrl-C is the client's: no worker tracebacks
            cluster = LocalCluster(
                n_workers=workers or cpu_count(),
                threads_per_worker=1,  # MuJoCo episodes hold the GIL between steps
                processes=True,
                # A random port: a fixed one collides with any other cluster on the machine.
                dashboard_address=":0",
                # A task error is raised again here, as one line: the worker need not log it.
                silence_logs=logging.CRITICAL,
            )
        client = Client(cluster)
    else:
        try:
            client = Client(scheduler, timeout="10s")
        except OSError as exc:
            raise SimpleHandsError(
                f"--scheduler={scheduler!r}: no Dask scheduler answers there ({exc})"
            ) from None
    try:
        if events is not None:
            client.subscribe_topic(*events)
        futures = [
            client.submit(fn, *job, **({"key": keys[i]} if keys is not None else {}))
            for i, job in enumerate(jobs)
        ]
        try:
            for future in as_completed(futures):
                on_result(future.result())
        except BaseException:
            client.cancel(futures)
            raise
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
