"""Grasp tables on disk: a Parquet dataset, one part file per chunk.

Layout of a table folder ``DIR``: only ``part-NNNNNN.parquet`` files, each holding the
samples of one chunk and, in its schema metadata, the whole generating spec as JSON.
A part is written under a staging folder beside ``DIR`` (``.DIR.staging``, outside
the dataset, because a stray file inside it breaks some readers) and moved into place
with :func:`os.replace`, so a crash or kill never leaves a part a reader can see
half-written. pandas, polars, duckdb and pyarrow read ``DIR`` as it is.

Every reader here (:func:`load`, :func:`load_metadata`, :func:`inspect_out_dir` for a
resumed build) checks every part: its name, its metadata against one spec, its row
count and sample ids against its chunk, and its data pages against their CRC-32
checksums; a part that fails is one :class:`SimpleHandsError` naming the file.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import socket
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from simplehands.errors import SimpleHandsError
from simplehands.tables.schema import METADATA_KEY, SCHEMA_VERSION, table_schema
from simplehands.tables.spec import TableSpec

PART_RE = re.compile(r"^part-(\d{6})\.parquet$")
#: What pyarrow raises on a damaged file: besides ArrowException and OSError, a flipped
#: byte in the footer gives UnicodeDecodeError (a ValueError) or NotImplementedError.
_DAMAGED = (pa.ArrowException, OSError, ValueError, KeyError, IndexError, NotImplementedError)


def part_name(chunk: int) -> str:
    """File name of chunk ``chunk``'s part."""
    return f"part-{chunk:06d}.parquet"


def staging_dir(out_dir: Path) -> Path:
    """The staging folder beside ``out_dir`` where parts are written before the move."""
    return out_dir.parent / f".{out_dir.name}.staging"


def lock_path(out_dir: Path) -> Path:
    """The lock file beside ``out_dir`` (outside the dataset, like the staging folder)."""
    return out_dir.parent / f".{out_dir.name}.lock"


@contextlib.contextmanager
def exclusive_out_dir(
    out_dir: Path, *, option: str = "--out", who: str = "build", tidy: bool = False
) -> Iterator[None]:
    """Hold ``out_dir``'s lock for the whole block; refuse at once if another holds it.

    The lock is an OS file lock (``filelock``), released by the OS if the holder dies
    (kill -9 included), so a stale lock never blocks a later build. Who holds it
    (pid, host, start time) is written to ``<lock>.holder`` so that a refused writer
    can name it: the lock file itself is truncated by every attempt to take it.

    Raises
    ------
    SimpleHandsError
        If another process holds the lock, naming it.
    """
    from filelock import FileLock, Timeout

    path = lock_path(out_dir)
    holder = path.with_name(path.name + ".holder")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        lock = FileLock(str(path), timeout=0)
        lock.acquire()
    except Timeout:
        try:
            holder_text = holder.read_text(encoding="utf-8").strip() or "an unknown process"
        except OSError:
            holder_text = "an unknown process"
        raise SimpleHandsError(
            f"{option}={str(out_dir)!r} is being written by another {who} ({holder_text}; "
            f"lock {path}); wait for it to finish or choose another folder"
        ) from None
    except OSError as exc:
        raise SimpleHandsError(
            f"{option}={str(out_dir)!r} cannot be locked for writing: {_one_line(exc)}"
        ) from None
    try:
        stamp = time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime())
        with contextlib.suppress(OSError):
            holder.write_text(f"pid {os.getpid()} on {socket.gethostname()} since {stamp}\n")
        yield
    finally:
        with contextlib.suppress(OSError):
            holder.unlink()
        lock.release()
        if tidy:
            # Leaves no lock file behind (in a user's working folder, say). A writer
            # that opened the file before this unlink and locks it now races one that
            # creates a new file; both must start within this instant, so it is rare.
            with contextlib.suppress(OSError):
                path.unlink()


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
    """Write one chunk's part: staging folder first, then an atomic rename.

    Every data page carries a CRC-32 checksum (``write_page_checksum``), which every
    reader verifies, so a flipped byte is an error rather than a wrong number.
    """
    stage = staging_dir(out_dir)
    tmp = stage / f"{part_name(chunk)}.{os.getpid()}.tmp"
    final = out_dir / part_name(chunk)
    try:
        stage.mkdir(parents=True, exist_ok=True)
        pq.write_table(table, tmp, compression="zstd", write_page_checksum=True)
        os.replace(tmp, final)
    except OSError as exc:
        # A full disk or a vanished folder: the parts already written stay valid.
        with contextlib.suppress(OSError):
            tmp.unlink(missing_ok=True)
        raise SimpleHandsError(
            f"{final} could not be written ({exc.strerror or _one_line(exc)}); the parts "
            "written before are kept: free the space and run again with --resume"
        ) from None
    return final


def read_metadata(path: Path) -> dict[str, Any]:
    """The simplehands metadata document of one part file.

    Raises
    ------
    SimpleHandsError
        Naming the file, if it is not Parquet, has no simplehands metadata, or its
        metadata is not a document of this schema whose spec matches its digest.
    """
    try:
        schema = pq.read_schema(path)
    except _DAMAGED as exc:
        raise SimpleHandsError(f"{path} is not a readable Parquet file: {_one_line(exc)}") from None
    raw = (schema.metadata or {}).get(METADATA_KEY)
    if raw is None:
        raise SimpleHandsError(f"{path} is not a simplehands grasp-table part (no metadata)")
    try:
        doc = json.loads(raw)
        spec = TableSpec.from_dict(doc["spec"])
    except (ValueError, KeyError, TypeError) as exc:
        raise SimpleHandsError(
            f"{path} has unreadable grasp-table metadata ({_one_line(exc)})"
        ) from None
    if not isinstance(doc, dict) or doc.get("schema_version") != SCHEMA_VERSION:
        version = doc.get("schema_version") if isinstance(doc, dict) else None
        raise SimpleHandsError(
            f"{path} has grasp-table schema version {version!r}, expected {SCHEMA_VERSION}"
        )
    if doc.get("spec_digest") != spec.digest:
        raise SimpleHandsError(
            f"{path} has metadata whose spec does not match its digest "
            f"({doc.get('spec_digest')!r} recorded, {spec.digest} computed)"
        )
    return dict(doc)


def _one_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return text[0] if text else type(exc).__name__


def _part_chunk(entry: Path, what: str) -> int:
    match = PART_RE.match(entry.name)
    if match is None or not entry.is_file():
        raise SimpleHandsError(
            f"{what} holds {entry.name!r}, which is not a grasp-table part "
            "(a table folder holds only part-NNNNNN.parquet files)"
        )
    return int(match.group(1))


def check_part(entry: Path, spec: TableSpec | None, what: str) -> tuple[int, TableSpec]:
    """Check one part's name, metadata and row count against ``spec`` (or its own).

    Returns the chunk number and the spec. Nothing but the footer is read.
    """
    chunk = _part_chunk(entry, what)
    doc = read_metadata(entry)
    own = TableSpec.from_dict(doc["spec"])
    if spec is not None and own.digest != spec.digest:
        raise SimpleHandsError(
            f"{entry} is a part of another table (spec digest {own.digest}, this table's "
            f"{spec.digest}); remove it"
        )
    spec = own
    if chunk >= spec.n_chunks:
        raise SimpleHandsError(
            f"{entry} is chunk {chunk}, but this table has chunks 0 to {spec.n_chunks - 1}"
        )
    try:
        rows = pq.read_metadata(entry).num_rows
    except _DAMAGED as exc:
        raise SimpleHandsError(f"{entry} has an unreadable footer: {_one_line(exc)}") from None
    expected = len(spec.chunk_range(chunk))
    if rows != expected:
        raise SimpleHandsError(
            f"{entry} has {rows} rows, expected {expected} for chunk {chunk} of this spec; "
            "remove it to rebuild it"
        )
    return chunk, spec


def read_part(entry: Path, spec: TableSpec, chunk: int) -> pa.Table:
    """Read one part, verifying its page checksums and that it holds its chunk's samples."""
    try:
        table = pq.read_table(entry, page_checksum_verification=True)
    except _DAMAGED as exc:
        raise SimpleHandsError(f"{entry} is corrupt: {_one_line(exc)}") from None
    expected = table_schema()
    if not table.schema.remove_metadata().equals(expected):
        wrong = [
            f.name
            for f in expected
            if f.name not in table.schema.names or table.schema.field(f.name).type != f.type
        ]
        raise SimpleHandsError(
            f"{entry} does not have the grasp-table schema (columns {wrong[:3] or 'added'} "
            "differ); remove it"
        )
    ids = table.column("sample_id").to_pylist()
    if ids != list(spec.chunk_range(chunk)):
        raise SimpleHandsError(
            f"{entry} does not hold the samples of chunk {chunk} (a duplicate or renamed "
            "part?); remove it"
        )
    return table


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
    """Check that ``out_dir`` holds nothing but intact parts of this spec's table.

    Every part is read in full (page checksums, its chunk's sample ids), so that a
    resumed build never keeps a damaged part.

    Raises
    ------
    SimpleHandsError
        If it holds files that are not ours, parts of a table of another spec, or a
        damaged part.
    """
    if not out_dir.exists():
        return TableState(frozenset())
    if not out_dir.is_dir():
        raise SimpleHandsError(f"--out={str(out_dir)!r} exists and is not a folder")
    what = f"--out={str(out_dir)!r}"
    done: set[int] = set()
    for entry in sorted(out_dir.iterdir()):
        if PART_RE.match(entry.name) is None:
            raise SimpleHandsError(
                f"{what} holds {entry.name!r}, which is not a grasp-table "
                "part; refusing to write there (choose an empty or new folder)"
            )
        doc = read_metadata(entry)
        if doc.get("spec_digest") != spec.digest:
            raise SimpleHandsError(
                f"{what} holds a table of another spec (digest "
                f"{doc.get('spec_digest')}, this one {spec.digest}); refusing to overwrite it"
            )
        chunk, _ = check_part(entry, spec, what)
        read_part(entry, spec, chunk)
        done.add(chunk)
    return TableState(frozenset(done))


def _parts(path: Path) -> tuple[list[tuple[int, Path]], TableSpec, dict[str, Any]]:
    """Every part of a complete table folder, checked against one spec."""
    what = f"table={str(path)!r}"
    if not path.is_dir():
        raise SimpleHandsError(f"{what} is not a grasp-table folder (not a folder)")
    try:
        entries = sorted(path.iterdir())
    except OSError as exc:
        raise SimpleHandsError(f"{what} cannot be listed: {_one_line(exc)}") from None
    if not entries:
        raise SimpleHandsError(f"{what} is not a grasp-table folder (no parts)")
    spec: TableSpec | None = None
    doc: dict[str, Any] = {}
    parts: list[tuple[int, Path]] = []
    for entry in entries:
        _part_chunk(entry, what)
        if spec is None:
            doc = read_metadata(entry)
        chunk, spec = check_part(entry, spec, what)
        parts.append((chunk, entry))
    assert spec is not None
    missing = sorted(set(range(spec.n_chunks)) - {c for c, _ in parts})
    if missing:
        raise SimpleHandsError(
            f"{what} is incomplete: {len(missing)} of {spec.n_chunks} parts missing "
            f"(first: {part_name(missing[0])}); finish it with 'table build --resume'"
        )
    return parts, spec, doc


def load(table_dir: str | Path) -> tuple[pa.Table, TableSpec]:
    """Read a grasp table and its spec, checking every part.

    Every part must carry the metadata of one spec, the rows and sample ids of its
    chunk and intact page checksums, and no chunk may be missing.

    Returns
    -------
    table : pyarrow.Table
        All rows, sorted by ``sample_id``.
    spec : TableSpec
        The spec that generated it.

    Raises
    ------
    SimpleHandsError
        One line naming the file and the fault.
    """
    path = Path(table_dir)
    parts, spec, _ = _parts(path)
    tables = [read_part(entry, spec, chunk) for chunk, entry in parts]
    try:
        table = pa.concat_tables(tables)
    except pa.ArrowException as exc:
        raise SimpleHandsError(
            f"table={str(path)!r} has parts of different schemas: {_one_line(exc)}"
        ) from None
    table = table.sort_by("sample_id")
    return table, spec


def load_metadata(table_dir: str | Path) -> dict[str, Any]:
    """The metadata document (spec, digest, versions) of a table folder.

    Every part's metadata and row count is checked (not the data: see :func:`load`).
    """
    return _parts(Path(table_dir))[2]
