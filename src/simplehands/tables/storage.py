"""Grasp tables on disk: a Parquet dataset, one part file per chunk.

Layout of a table folder ``DIR``: only ``part-NNNNNN.parquet`` files, each holding the
samples of one chunk and, in its schema metadata, the whole generating spec as JSON.
A part is written under a staging folder beside ``DIR`` (``.DIR.staging``, outside
the dataset, because a stray file inside it breaks some readers) and moved into place
with :func:`os.replace`, so a crash or kill never leaves a part a reader can see
half-written. pandas, polars, duckdb and pyarrow read ``DIR`` as it is.
"""

from __future__ import annotations

import json
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from simplehands.errors import SimpleHandsError
from simplehands.tables.schema import METADATA_KEY, SCHEMA_VERSION
from simplehands.tables.spec import TableSpec

PART_RE = re.compile(r"^part-(\d{6})\.parquet$")


def part_name(chunk: int) -> str:
    """File name of chunk ``chunk``'s part."""
    return f"part-{chunk:06d}.parquet"


def staging_dir(out_dir: Path) -> Path:
    """The staging folder beside ``out_dir`` where parts are written before the move."""
    return out_dir.parent / f".{out_dir.name}.staging"


def table_metadata(spec: TableSpec) -> dict[bytes, bytes]:
    """Schema metadata: the spec, its digest, and the versions that made the table."""
    import mujoco

    import simplehands

    doc = {
        "schema_version": SCHEMA_VERSION,
        "spec": spec.to_dict(),
        "spec_digest": spec.digest,
        "simplehands_version": simplehands.__version__,
        "mujoco_version": mujoco.__version__,
        "pyarrow_version": pa.__version__,
    }
    return {METADATA_KEY: json.dumps(doc, sort_keys=True).encode()}


def write_part(out_dir: Path, chunk: int, table: pa.Table) -> Path:
    """Write one chunk's part: staging folder first, then an atomic rename."""
    stage = staging_dir(out_dir)
    stage.mkdir(parents=True, exist_ok=True)
    tmp = stage / f"{part_name(chunk)}.{os.getpid()}.tmp"
    pq.write_table(table, tmp, compression="zstd")
    final = out_dir / part_name(chunk)
    os.replace(tmp, final)
    return final


def read_metadata(path: Path) -> dict[str, Any]:
    """The simplehands metadata document of one part file."""
    try:
        schema = pq.read_schema(path)
    except (pa.ArrowInvalid, OSError) as exc:
        raise SimpleHandsError(f"{path} is not a readable Parquet file: {exc}") from None
    raw = (schema.metadata or {}).get(METADATA_KEY)
    if raw is None:
        raise SimpleHandsError(f"{path} is not a simplehands grasp-table part (no metadata)")
    doc: dict[str, Any] = json.loads(raw)
    return doc


@dataclass(frozen=True, slots=True)
class TableState:
    """What a table folder already holds.

    Attributes
    ----------
    complete : frozenset of int
        Chunks whose part is present with the right number of rows.
    """

    complete: frozenset[int]


def inspect_out_dir(out_dir: Path, spec: TableSpec) -> TableState:
    """Check that ``out_dir`` holds nothing but parts of this spec's table.

    Raises
    ------
    SimpleHandsError
        If it holds files that are not ours, or parts of a table of another spec.
    """
    if not out_dir.exists():
        return TableState(frozenset())
    if not out_dir.is_dir():
        raise SimpleHandsError(f"--out={str(out_dir)!r} exists and is not a folder")
    done: set[int] = set()
    for entry in sorted(out_dir.iterdir()):
        match = PART_RE.match(entry.name)
        if match is None:
            raise SimpleHandsError(
                f"--out={str(out_dir)!r} holds {entry.name!r}, which is not a grasp-table "
                "part; refusing to write there (choose an empty or new folder)"
            )
        doc = read_metadata(entry)
        if doc.get("spec_digest") != spec.digest:
            raise SimpleHandsError(
                f"--out={str(out_dir)!r} holds a table of another spec (digest "
                f"{doc.get('spec_digest')}, this one {spec.digest}); refusing to overwrite it"
            )
        chunk = int(match.group(1))
        expected = len(spec.chunk_range(chunk)) if chunk < spec.n_chunks else -1
        if pq.read_metadata(entry).num_rows == expected:
            done.add(chunk)
        else:
            raise SimpleHandsError(
                f"{entry} has an unexpected number of rows for this spec; remove it to rebuild"
            )
    return TableState(frozenset(done))


def load(table_dir: str | Path) -> tuple[pa.Table, TableSpec]:
    """Read a grasp table and its spec.

    Returns
    -------
    table : pyarrow.Table
        All rows, sorted by ``sample_id``.
    spec : TableSpec
        The spec that generated it.
    """
    path = Path(table_dir)
    parts = sorted(p for p in path.glob("part-*.parquet") if PART_RE.match(p.name))
    if not path.is_dir() or not parts:
        raise SimpleHandsError(f"table={str(path)!r} is not a grasp-table folder (no parts)")
    doc = read_metadata(parts[0])
    spec = TableSpec.from_dict(doc["spec"])
    table = pq.read_table(parts)
    table = table.sort_by("sample_id")
    return table, spec


def load_metadata(table_dir: str | Path) -> dict[str, Any]:
    """The metadata document (spec, digest, versions) of a table folder."""
    path = Path(table_dir)
    parts = sorted(p for p in path.glob("part-*.parquet") if PART_RE.match(p.name))
    if not parts:
        raise SimpleHandsError(f"table={str(path)!r} is not a grasp-table folder (no parts)")
    return read_metadata(parts[0])
