"""Measured grasp tables: rows from a CSV file (Sec. 3.2, "an experimentally produced
grasp table"), validated, as a grasp table with provenance ``measured``.

The CSV has a header row. Columns (any order):

``enc_1`` ... ``enc_N`` (required)
    The encoder readings, rad, in the hand's encoder order (the simple hand: its
    fingers; the Barrett: spread, then proximal and distal of fingers 1-3). N must be
    the hand's encoder count.
``actuator`` (optional)
    The actuator coordinate, rad.
``n_held`` (optional, default 1)
    How many objects the hand held (0, 1, 2 ...).
``x, y, z, qw, qx, qy, qz`` (optional, all seven or none)
    The labelled pose of the held object in the hand frame (m; unit quaternion wxyz).
``resting_pose`` (optional)
    A label of how the object started (``upright``, ``inverted``, ``side`` for a mug).

Every value is checked before anything is written: a missing or unknown column, a value
that is not a number, NaN or infinity, or a wrong number of encoder columns is one
:class:`~simplehands.errors.ParameterError` naming the file, the row and the column.
The table is written as one part, so ``localize fit`` can read it, alone or merged with
simulated tables of the same hand and object (:func:`merge_tables`).
"""

from __future__ import annotations

import csv
import hashlib
import json
import math
import shutil
from pathlib import Path
from typing import Any

import pyarrow as pa

from simplehands.errors import ParameterError, SimpleHandsError
from simplehands.tables.schema import rows_to_table
from simplehands.tables.spec import TableSpec
from simplehands.tables.storage import staging_dir, table_metadata, write_part

POSE_COLUMNS = ("x", "y", "z", "qw", "qx", "qy", "qz")
OPTIONAL = ("actuator", "n_held", "resting_pose", *POSE_COLUMNS)
#: A labelled quaternion may be off unit norm by this (typed to 4-6 digits).
QUAT_NORM_TOL = 1e-3


def hand_of(hand: str | Path) -> Any:
    """The hand spec named ``simple`` / ``barrett`` or read from a TOML file."""
    from simplehands.hands import SimpleHandSpec
    from simplehands.hands.barrett import BarrettHandSpec

    if str(hand) == "barrett":
        return BarrettHandSpec()
    if str(hand) == "simple":
        return SimpleHandSpec()
    path = Path(hand)
    if path.suffix != ".toml":
        raise ParameterError("--hand", str(hand), "simple, barrett or a hand .toml file")
    return SimpleHandSpec.from_toml(path)


def encoder_count(hand: Any) -> int:
    names = getattr(hand, "encoder_names", None)
    return len(names) if names is not None else int(hand.n_fingers)


def _digest(hand: Any) -> str:
    text = json.dumps(hand.to_dict(), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def read_measured_csv(path: str | Path, n_encoders: int) -> list[dict[str, Any]]:
    """Validated rows of a measured CSV (module docstring); raises on the first problem."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8-sig")
    except OSError as exc:
        raise ParameterError("FILE", str(p), f"a readable CSV file ({exc.strerror})") from None
    reader = csv.DictReader(text.splitlines())
    header = [h.strip() for h in (reader.fieldnames or [])]
    if not header:
        raise ParameterError(f"{p.name}", "no header", "a header row naming the columns")
    enc_cols = [f"enc_{i + 1}" for i in range(n_encoders)]
    given_enc = sorted((h for h in header if h.startswith("enc_")), key=_enc_key)
    if given_enc != enc_cols:
        raise ParameterError(
            f"{p.name} encoder columns",
            ",".join(given_enc) or "none",
            f"{n_encoders} columns {enc_cols[0]}..{enc_cols[-1]} for this hand",
        )
    unknown = [h for h in header if h not in enc_cols and h not in OPTIONAL]
    if unknown:
        raise ParameterError(
            f"{p.name} column", unknown[0], f"enc_1..enc_{n_encoders} or one of {list(OPTIONAL)}"
        )
    pose_given = [c for c in POSE_COLUMNS if c in header]
    if pose_given and len(pose_given) != len(POSE_COLUMNS):
        missing = [c for c in POSE_COLUMNS if c not in header]
        raise ParameterError(f"{p.name} pose columns", missing, "all of x,y,z,qw,qx,qy,qz or none")
    rows = []
    for line, raw in enumerate(reader, start=2):
        raw = {(k or "").strip(): v for k, v in raw.items()}
        if None in raw.values() or "" in raw:
            raise ParameterError(f"{p.name} row {line}", "wrong field count", "one value a column")
        row: dict[str, Any] = {
            "encoders": [_number(p, line, c, raw[c]) for c in enc_cols],
            "actuator": _number(p, line, "actuator", raw["actuator"])
            if "actuator" in raw
            else None,
            "n_held": _count(p, line, raw["n_held"]) if "n_held" in raw else 1,
            "resting_pose": raw.get("resting_pose", "").strip() or None,
            "pose": None,
        }
        if pose_given:
            pose = [_number(p, line, c, raw[c]) for c in POSE_COLUMNS]
            norm = math.sqrt(sum(v * v for v in pose[3:]))
            if abs(norm - 1.0) > QUAT_NORM_TOL:
                raise ParameterError(
                    f"{p.name} row {line} qw..qz", pose[3:], "a unit quaternion (w, x, y, z)"
                )
            row["pose"] = pose[:3] + [v / norm for v in pose[3:]]
        rows.append(row)
    if not rows:
        raise ParameterError(p.name, "no data rows", "at least one measured grasp")
    return rows


def _enc_key(name: str) -> tuple[int, str]:
    tail = name[4:]
    return (int(tail), name) if tail.isdigit() else (10**9, name)


def _number(p: Path, line: int, col: str, text: str) -> float:
    try:
        v = float(text)
    except (TypeError, ValueError):
        raise ParameterError(f"{p.name} row {line} column {col}", text, "a number") from None
    if not math.isfinite(v):
        raise ParameterError(f"{p.name} row {line} column {col}", text, "a finite number (no NaN)")
    return v


def _count(p: Path, line: int, text: str) -> int:
    v = _number(p, line, "n_held", text)
    if v != int(v) or v < 0:
        raise ParameterError(f"{p.name} row {line} column n_held", text, "an integer >= 0")
    return int(v)


def measured_table(
    path: str | Path, *, hand: Any, objects: str, friction: float = 0.0
) -> tuple[pa.Table, TableSpec]:
    """The grasp table of a measured CSV (nothing written).

    Returns
    -------
    table : pyarrow.Table
        The schema's columns; ``record`` holds ``{"provenance": "measured", ...}``.
    spec : TableSpec
        ``generator="measured"``, the hand, the object and the row count.
    """
    from simplehands.geometry.catalog import parse_object_counts

    objs = parse_object_counts(objects)  # validates the name
    rows_in = read_measured_csv(path, encoder_count(hand))
    spec = TableSpec(
        objects=objects,
        scene="table",
        generator="measured",
        samples=len(rows_in),
        chunk_size=max(1, min(len(rows_in), 100_000)),
        hand=hand.to_dict(),
        friction=float(friction),
    )
    digest = _digest(hand)
    rows = []
    for i, r in enumerate(rows_in):
        record = {"provenance": "measured", "source": Path(path).name}
        if r["resting_pose"] is not None:
            record["resting_pose"] = r["resting_pose"]
        rows.append(
            {
                "sample_id": i,
                "hand_digest": digest,
                "object": objects,
                "friction": float(friction),
                "object_count": int(sum(n for _, n in objs)),
                "encoders": r["encoders"],
                "actuator": r["actuator"],
                "n_held": r["n_held"],
                "held": [r["n_held"] >= 1],
                "final_pose": r["pose"] if r["n_held"] == 1 else None,
                "final_poses": [r["pose"]] if r["pose"] is not None else [],
                "success": r["n_held"] == 1,
                "status": "ok",
                "steps": 0,
                "sim_time": 0.0,
                "record": json.dumps(record, sort_keys=True),
            }
        )
    return rows_to_table(rows, table_metadata(spec)), spec


def import_measured(
    path: str | Path, out_dir: str | Path, *, hand: Any, objects: str, friction: float = 0.0
) -> tuple[pa.Table, TableSpec]:
    """Validate a measured CSV and write it as a grasp-table folder ``out_dir``.

    ``out_dir`` must not exist or be empty; nothing is written if any row is invalid.
    """
    table, spec = measured_table(path, hand=hand, objects=objects, friction=friction)
    out = Path(out_dir)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise ParameterError("--out", str(out), "a new or empty folder")
    out.mkdir(parents=True, exist_ok=True)
    try:
        write_part(out, 0, table)
    finally:
        shutil.rmtree(staging_dir(out), ignore_errors=True)
    return table, spec


def merge_tables(tables: list[tuple[pa.Table, TableSpec]]) -> tuple[pa.Table, TableSpec]:
    """One table of several of the same hand and object (measured and simulated).

    Sample ids are renumbered in order; the first table's spec describes the result.
    """
    if not tables:
        raise ParameterError("tables", 0, "at least one table")
    if len(tables) == 1:
        return tables[0]  # nothing to merge: the table as stored
    first_t, first_s = tables[0]
    digests = {d for t, _ in tables for d in t.column("hand_digest").to_pylist()}
    if len(digests) != 1:
        raise SimpleHandsError(f"the tables are of different hands ({', '.join(sorted(digests))})")
    objects = {s.objects for _, s in tables}
    if len(objects) != 1:
        raise SimpleHandsError(
            f"the tables are of different objects ({', '.join(sorted(objects))})"
        )
    schema = first_t.schema
    parts = [t.select(schema.names).cast(schema) for t, _ in tables]
    merged = pa.concat_tables(parts)
    merged = merged.set_column(
        merged.schema.get_field_index("sample_id"),
        schema.field("sample_id"),
        pa.array(range(merged.num_rows), pa.int64()),
    )
    return merged, first_s
