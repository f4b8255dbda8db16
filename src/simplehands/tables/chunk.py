"""One chunk of a grasp table: a pure function of the spec and the chunk index.

Sample ``i`` draws all its randomness from ``SeedSequence(seed, spawn_key=(i,))``, so
its row depends only on the spec and ``i`` — not on the chunk size, the number of
workers, or the order in which chunks run. Dask only maps :func:`run_chunk`.
"""

from __future__ import annotations

import importlib
import time
from collections import Counter
from collections.abc import Callable
from importlib.metadata import entry_points
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa

from simplehands.errors import ParameterError
from simplehands.tables.schema import rows_to_table
from simplehands.tables.spec import GENERATOR_GROUP, TableSpec
from simplehands.tables.storage import table_metadata, write_part

#: Built-in generator name -> "module:function" of ``sample(spec, sample_id, *, rng) -> row``.
GENERATOR_FUNCTIONS: dict[str, str] = {
    "dynamic": "simplehands.tables.generators.dynamic:sample",
    "kinematic": "simplehands.tables.generators.kinematic:sample",
    "refine": "simplehands.tables.generators.refine:sample",
    "barrett-dynamic": "simplehands.tables.generators.barrett_dynamic:sample",
    "barrett-kinematic": "simplehands.tables.generators.barrett_kinematic:sample",
    "barrett-refine": "simplehands.tables.generators.barrett_refine:sample",
    "bin_attempt": "simplehands.tables.generators.bin_attempt:sample",
}

ENTRY_POINT_GROUP = GENERATOR_GROUP

SampleFunction = Callable[..., dict[str, Any]]


def sample_rng(seed: int, sample_id: int) -> np.random.Generator:
    """The random generator of one sample: a child of the root seed keyed by its id."""
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(sample_id,)))


def resolve_generator(name: str) -> SampleFunction:
    """The sample function of generator ``name``.

    ``name`` is a built-in (:data:`GENERATOR_FUNCTIONS`) or a custom generator that an
    installed package registers as an entry point of the group ``simplehands.generators``
    (in its ``pyproject.toml``: ``[project.entry-points."simplehands.generators"]``
    ``mine = "mypkg.gen:sample"``), named by the entry point's name (``mine``) or its
    value (``mypkg.gen:sample``). A table config is data: it never makes this import
    a module that no installed package registered.

    Raises
    ------
    ParameterError
        ``name`` is neither a built-in nor registered, or is ``measured`` (measured
        tables are imported, not generated).
    """
    if name == "measured":
        raise ParameterError(
            "generator", name, "a simulating generator (measured tables are imported)"
        )
    if name in GENERATOR_FUNCTIONS:
        module_name, attr = GENERATOR_FUNCTIONS[name].split(":")
        fn: SampleFunction = getattr(importlib.import_module(module_name), attr)
        return fn
    registered = entry_points(group=ENTRY_POINT_GROUP)
    for ep in registered:
        if name in (ep.name, ep.value):
            loaded: SampleFunction = ep.load()
            return loaded
    names = sorted({*GENERATOR_FUNCTIONS, *(ep.name for ep in registered)})
    raise ParameterError(
        "generator",
        name,
        f"one of {', '.join(names)} (custom generators must be registered by an installed "
        f"package under the entry-point group {ENTRY_POINT_GROUP!r})",
    )


#: Dask event topic of per-sample progress: ``{"chunk": c}`` once per finished sample.
PROGRESS_TOPIC = "simplehands-table-progress"


def generate_chunk(
    spec: TableSpec, chunk: int, *, on_sample: Callable[[], None] | None = None
) -> pa.Table:
    """All rows of chunk ``chunk``, as an Arrow table with the spec in its metadata.

    ``on_sample`` is called after each sample (progress); it does not touch the data.
    """
    sample = resolve_generator(spec.generator)
    rows = []
    for sample_id in spec.chunk_range(chunk):
        t0 = time.perf_counter()
        row = sample(spec, sample_id, rng=sample_rng(spec.seed, sample_id))
        row["sample_id"] = sample_id
        row.setdefault("wall_time", time.perf_counter() - t0)
        rows.append(row)
        if on_sample is not None:
            on_sample()
    return rows_to_table(rows, table_metadata(spec))


def _reporter(chunk: int) -> Callable[[], None] | None:
    """In a worker (pool or Dask): a callback that posts one progress event a sample."""
    from simplehands.tables.executor import in_worker, post_event

    if not in_worker():
        return None

    def report() -> None:
        post_event(PROGRESS_TOPIC, {"chunk": chunk})

    return report


def run_chunk(
    spec_dict: dict[str, Any],
    chunk: int,
    out_dir: str,
    *,
    on_sample: Callable[[], None] | None = None,
) -> dict[str, Any]:
    """The task Dask maps: build chunk ``chunk``, write its part, return a summary.

    Only the summary travels back to the client; the rows stay in the part file. In a
    worker (pool or Dask) each finished sample also posts a :data:`PROGRESS_TOPIC`
    event (:func:`~simplehands.tables.executor.post_event`), so the client's progress
    moves grasp by grasp; ``on_sample`` does that in-process.
    """
    spec = TableSpec.from_dict(spec_dict)
    t0 = time.perf_counter()
    table = generate_chunk(spec, chunk, on_sample=on_sample or _reporter(chunk))
    write_part(Path(out_dir), chunk, table)
    return {
        "chunk": chunk,
        "rows": table.num_rows,
        "status_counts": dict(Counter(table.column("status").to_pylist())),
        "held_counts": dict(Counter(table.column("n_held").to_pylist())),
        "seconds": time.perf_counter() - t0,
    }
