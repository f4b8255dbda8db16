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
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa

from simplehands.tables.schema import rows_to_table
from simplehands.tables.spec import TableSpec
from simplehands.tables.storage import table_metadata, write_part

#: Generator name -> "module:function" of ``sample(spec, sample_id, *, rng) -> row``.
GENERATOR_FUNCTIONS: dict[str, str] = {
    "dynamic": "simplehands.tables.generators.dynamic:sample",
    "kinematic": "simplehands.tables.generators.kinematic:sample",
    "refine": "simplehands.tables.generators.refine:sample",
    "barrett-dynamic": "simplehands.tables.generators.barrett_dynamic:sample",
    "barrett-kinematic": "simplehands.tables.generators.barrett_kinematic:sample",
    "barrett-refine": "simplehands.tables.generators.barrett_refine:sample",
}

SampleFunction = Callable[..., dict[str, Any]]


def sample_rng(seed: int, sample_id: int) -> np.random.Generator:
    """The random generator of one sample: a child of the root seed keyed by its id."""
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(sample_id,)))


def resolve_generator(name: str) -> SampleFunction:
    """The sample function of generator ``name`` (a built-in or ``module:function``)."""
    if name == "measured":
        from simplehands.errors import ParameterError

        raise ParameterError(
            "generator", name, "a simulating generator (measured tables are imported)"
        )
    module_name, attr = GENERATOR_FUNCTIONS.get(name, name).split(":")
    fn: SampleFunction = getattr(importlib.import_module(module_name), attr)
    return fn


def generate_chunk(spec: TableSpec, chunk: int) -> pa.Table:
    """All rows of chunk ``chunk``, as an Arrow table with the spec in its metadata."""
    sample = resolve_generator(spec.generator)
    rows = []
    for sample_id in spec.chunk_range(chunk):
        t0 = time.perf_counter()
        row = sample(spec, sample_id, rng=sample_rng(spec.seed, sample_id))
        row["sample_id"] = sample_id
        row.setdefault("wall_time", time.perf_counter() - t0)
        rows.append(row)
    return rows_to_table(rows, table_metadata(spec))


def run_chunk(spec_dict: dict[str, Any], chunk: int, out_dir: str) -> dict[str, Any]:
    """The task Dask maps: build chunk ``chunk``, write its part, return a summary.

    Only the summary travels back to the client; the rows stay in the part file.
    """
    spec = TableSpec.from_dict(spec_dict)
    t0 = time.perf_counter()
    table = generate_chunk(spec, chunk)
    write_part(Path(out_dir), chunk, table)
    return {
        "chunk": chunk,
        "rows": table.num_rows,
        "status_counts": dict(Counter(table.column("status").to_pylist())),
        "held_counts": dict(Counter(table.column("n_held").to_pylist())),
        "seconds": time.perf_counter() - t0,
    }
