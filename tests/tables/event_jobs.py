"""Pool jobs for the executor tests: they post progress events, and one dies hard.

Importable by spawned pool workers, which get the parent's ``sys.path``.
"""

from __future__ import annotations

import os
from pathlib import Path

from simplehands.tables.executor import post_event

#: Events a job posts, each large enough that its write to the parent takes a while.
EVENTS_PER_JOB = 40
PAYLOAD = "x" * 65536


def chatty(job: int, marker: str) -> int:
    """Post events; the first job to see no ``marker`` file creates it and dies hard
    right after posting (mid-write, if the events travel through a shared queue)."""
    for i in range(EVENTS_PER_JOB):
        post_event("test-progress", {"job": job, "i": i, "pad": PAYLOAD})
    if not Path(marker).exists():
        Path(marker).touch()
        os._exit(17)  # no cleanup, no exception: as a killed worker
    return job


def main(marker: str) -> None:
    """Map 8 chatty jobs on 2 workers; print the results and the event count."""
    from simplehands.tables.executor import map_jobs

    events: list[object] = []
    results: list[int] = []
    kind = map_jobs(
        chatty,
        [(j, marker) for j in range(8)],
        results.append,
        workers=2,
        events=("test-progress", events.append),
    )
    print(kind, sorted(results), len(events))


if __name__ == "__main__":
    import sys

    main(sys.argv[1])
