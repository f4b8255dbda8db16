"""The declared schema of a grasp table: columns, types and units.

Every column carries its unit and meaning in the Arrow field metadata (keys ``unit``
and ``doc``), so any Parquet reader can tell what it holds. Poses are
``[x, y, z, qw, qx, qy, qz]`` in the hand frame (m; quaternion w first), angles rad.
"""

from __future__ import annotations

from typing import Any

import pyarrow as pa

from simplehands.tables.enums import Status

SCHEMA_VERSION = 3  # 2: preparation, closed_encoders; 3: record

#: Key of the JSON document (spec, versions) in the schema metadata.
METADATA_KEY = b"simplehands"

_POSE = pa.list_(pa.float64(), 7)
_POINT = pa.list_(pa.float64(), 3)

#: (name, type, unit, doc) of every column, in order.
COLUMNS: tuple[tuple[str, pa.DataType, str, str], ...] = (
    ("sample_id", pa.int64(), "1", "unique id of the sample; the same for the same spec"),
    ("hand_digest", pa.string(), "1", "digest of the hand spec (full spec in metadata)"),
    ("object", pa.string(), "1", "object id (catalog name) of the grasped object(s)"),
    ("init_pose", _POSE, "m, 1", "initial pose of the object relative to the hand (hand frame)"),
    ("grasp_xy_yaw", _POINT, "m, m, rad", "wrist position and yaw of the blind grasp (world)"),
    ("friction", pa.float64(), "1", "sliding friction coefficient of every contact"),
    ("bin_seed", pa.int64(), "1", "seed of the bin's random drop (null without clutter)"),
    ("object_count", pa.int32(), "1", "number of objects in the scene"),
    ("encoders", pa.list_(pa.float64()), "rad", "finger joint encoder values, one per finger"),
    ("actuator", pa.float64(), "rad", "actuator coordinate at the end of the grasp"),
    (
        "wrist_load",
        pa.float64(),
        "N",
        "vertical load on the wrist after the withdraw (the weight held; dynamic only)",
    ),
    (
        "encoders_before",
        pa.list_(pa.float64()),
        "rad",
        "refine generator: the kinematic encoders before refinement",
    ),
    (
        "preparation",
        pa.string(),
        "1",
        "bin tables: what came before the grasp: none, shake, sweep or shake+sweep",
    ),
    (
        "closed_encoders",
        pa.list_(pa.float64()),
        "rad",
        "bin tables: the encoders when the close settled, before the withdraw",
    ),
    ("final_poses", pa.list_(_POSE), "m, 1", "final pose of every object in the hand frame"),
    ("held", pa.list_(pa.bool_()), "1", "per object: lifted with the hand and touching it"),
    ("n_held", pa.int32(), "1", "number of objects held"),
    ("final_pose", _POSE, "m, 1", "pose of the held object when exactly one is held"),
    ("contacts", pa.list_(_POINT), "m", "hand-object contact points in the hand frame"),
    ("success", pa.bool_(), "1", "exactly one object held"),
    ("energy", pa.float64(), "J", "spring potential energy of the hand at the end"),
    ("status", pa.string(), "1", "ok, diverged or timeout"),
    ("steps", pa.int64(), "1", "simulation steps (0 for kinematic samples)"),
    ("sim_time", pa.float64(), "s", "simulated time"),
    ("wall_time", pa.float64(), "s", "wall-clock time of the sample (not reproducible)"),
    (
        "record",
        pa.string(),
        "1",
        "JSON of generator-specific facts from the simulator (Barrett: resting pose, links "
        "and object parts touched, TorqueSwitch trips); null for the simple hand",
    ),
)

#: Columns whose values depend on the machine, not the spec.
NONDETERMINISTIC = ("wall_time",)

#: The values of the ``status`` column.
STATUSES = tuple(s.value for s in Status)


def table_schema(metadata: dict[bytes, bytes] | None = None) -> pa.Schema:
    """The Arrow schema of a grasp table, with units in the field metadata."""
    return pa.schema(
        [
            pa.field(name, typ, metadata={"unit": unit, "doc": doc})
            for name, typ, unit, doc in COLUMNS
        ],
        metadata=metadata,
    )


def column_names() -> tuple[str, ...]:
    """Names of the columns, in order."""
    return tuple(c[0] for c in COLUMNS)


def rows_to_table(rows: list[dict[str, Any]], metadata: dict[bytes, bytes]) -> pa.Table:
    """Build a table from row dicts (missing optional values as ``None``)."""
    names = column_names()
    for row in rows:
        extra = set(row) - set(names)
        if extra:
            raise KeyError(f"unknown grasp-table columns {sorted(extra)}")
    columns = {name: [row.get(name) for row in rows] for name in names}
    return pa.Table.from_pydict(columns, schema=table_schema(metadata))
