"""Give the baseline's schema-2 parts the schema-3 `record` column (all null)."""
import json, sys
from pathlib import Path
import pyarrow as pa, pyarrow.parquet as pq
from simplehands.tables.schema import METADATA_KEY, SCHEMA_VERSION, table_schema
from simplehands.tables.spec import TableSpec
src, dst = Path(sys.argv[1]), Path(sys.argv[2]); dst.mkdir(exist_ok=True)
for part in sorted(src.glob("part-*.parquet")):
    t = pq.read_table(part)
    md = dict(t.schema.metadata or {})
    doc = json.loads(md[METADATA_KEY])
    doc["schema_version"] = SCHEMA_VERSION
    spec = TableSpec.from_dict(doc["spec"]); doc["spec"] = spec.to_dict() if hasattr(spec, "to_dict") else doc["spec"]
    doc["spec_digest"] = spec.digest
    if "record" not in t.column_names:
        t = t.append_column("record", pa.nulls(t.num_rows, pa.string()))
    want = table_schema()
    try:
        t = t.select([f.name for f in want]).cast(want)
    except Exception as exc:
        print("schema align skipped:", exc)
    md = dict(t.schema.metadata or {}); md[METADATA_KEY] = json.dumps(doc).encode()
    pq.write_table(t.replace_schema_metadata(md), dst / part.name)
print("converted", src, "->", dst)
