"""Give the baseline's schema-2 grasp-table parts the schema-3 ``record`` column.

``python convert.py SRC DST``: every part of SRC is written to DST with a ``record``
column of nulls (as this code writes for the simple hand), the columns in this code's
order and types, and the metadata's schema version and spec digest as this code
computes them (the digest is the baseline's own for these specs).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

from simplehands.tables.schema import METADATA_KEY, SCHEMA_VERSION, table_schema
from simplehands.tables.spec import TableSpec


def main() -> None:
    src, dst = Path(sys.argv[1]), Path(sys.argv[2])
    dst.mkdir(exist_ok=True)
    for part in sorted(src.glob("part-*.parquet")):
        t = pq.read_table(part)
        doc = json.loads((t.schema.metadata or {})[METADATA_KEY])
        doc["schema_version"] = SCHEMA_VERSION
        doc["spec_digest"] = TableSpec.from_dict(doc["spec"]).digest
        if "record" not in t.column_names:
            t = t.append_column("record", pa.nulls(t.num_rows, pa.string()))
        want = table_schema()
        t = t.select([f.name for f in want]).cast(want)
        meta = {METADATA_KEY: json.dumps(doc).encode()}
        pq.write_table(t.replace_schema_metadata(meta), dst / part.name)
    print("converted", src, "->", dst)


if __name__ == "__main__":
    main()
