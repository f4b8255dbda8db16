"""Grasp-table spec, schema round trip, storage safety and resume."""

from __future__ import annotations

import json
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from simplehands.errors import ParameterError, SimpleHandsError
from simplehands.tables.build import build_table
from simplehands.tables.schema import METADATA_KEY, NONDETERMINISTIC, column_names
from simplehands.tables.spec import TableSpec
from simplehands.tables.storage import load, staging_dir

GEN = "random_generator:sample"


def spec(**kw: object) -> TableSpec:
    base = {"generator": GEN, "samples": 23, "chunk_size": 5, "seed": 3}
    base.update(kw)
    return TableSpec.from_dict(base)


def data(table: pa.Table) -> pa.Table:
    return table.drop_columns(list(NONDETERMINISTIC))


def test_spec_round_trip_and_digest() -> None:
    s = spec(sampler={"kind": "uniform", "position_radius": 0.02})
    assert TableSpec.from_dict(json.loads(json.dumps(s.to_dict()))) == s
    assert s.digest == TableSpec.from_dict(s.to_dict()).digest
    assert s.digest != spec(seed=4).digest
    assert s.n_chunks == 5 and list(s.chunk_range(4)) == [20, 21, 22]


@pytest.mark.parametrize(
    ("bad", "name"),
    [
        ({"samplez": 3}, "config key"),
        ({"samples": "many"}, "samples"),
        ({"samples": 0}, "samples"),
        ({"scene": "moon"}, "scene"),
        ({"generator": "magic"}, "generator"),
        ({"sampler": {"kind": "uniform", "radius": 1}}, "sampler.radius"),
        ({"friction": -1.0}, "friction"),
    ],
)
def test_bad_config_names_the_key(bad: dict[str, object], name: str) -> None:
    with pytest.raises(ParameterError, match=name):
        TableSpec.from_dict({"generator": GEN, **bad})


def test_toml(tmp_path: Path) -> None:
    path = tmp_path / "t.toml"
    path.write_text('generator = "kinematic"\nsamples = 10\n[sampler]\nkind = "disk"\n')
    s = TableSpec.from_toml(path)
    assert s.samples == 10 and s.sampler.kind == "disk"
    path.write_text("samples = [")
    with pytest.raises(SimpleHandsError, match="not valid TOML"):
        TableSpec.from_toml(path)


def test_build_load_round_trip(tmp_path: Path) -> None:
    s = spec()
    report = build_table(s, tmp_path / "t", workers=0, progress=False)
    assert report.chunks_built == 5 and report.samples == 23
    table, loaded = load(tmp_path / "t")
    assert loaded == s
    assert table.column_names == list(column_names())
    assert table.column("sample_id").to_pylist() == list(range(23))
    field = table.schema.field("encoders")
    assert field.metadata[b"unit"] == b"rad"
    doc = json.loads(pq.read_schema(next((tmp_path / "t").iterdir())).metadata[METADATA_KEY])
    assert doc["spec"]["seed"] == 3 and "mujoco_version" in doc
    assert not staging_dir(tmp_path / "t").exists()


def test_same_data_whatever_the_chunking(tmp_path: Path) -> None:
    a, _ = load(build_table(spec(chunk_size=5), tmp_path / "a", workers=0, progress=False).out_dir)
    b, _ = load(build_table(spec(chunk_size=7), tmp_path / "b", workers=0, progress=False).out_dir)
    assert data(a).equals(data(b))


def test_refuses_foreign_files_and_other_specs(tmp_path: Path) -> None:
    out = tmp_path / "t"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    with pytest.raises(SimpleHandsError, match="not a grasp-table part"):
        build_table(spec(), out, workers=0, progress=False)
    assert (out / "notes.txt").read_text() == "mine"
    other = tmp_path / "o"
    build_table(spec(), other, workers=0, progress=False)
    with pytest.raises(SimpleHandsError, match="another spec"):
        build_table(spec(seed=9), other, workers=0, progress=False)
    with pytest.raises(SimpleHandsError, match="--resume"):
        build_table(spec(), other, workers=0, progress=False)


def test_resume_builds_only_missing_parts(tmp_path: Path) -> None:
    out = tmp_path / "t"
    s = spec()
    build_table(s, out, workers=0, progress=False)
    full, _ = load(out)
    for name in ("part-000001.parquet", "part-000004.parquet"):
        (out / name).unlink()
    kept = {p.name: p.stat().st_mtime_ns for p in out.iterdir()}
    report = build_table(s, out, workers=0, resume=True, progress=False)
    assert report.chunks_built == 2 and report.chunks_kept == 3
    assert all((out / n).stat().st_mtime_ns == t for n, t in kept.items())
    again, _ = load(out)
    assert data(again).equals(data(full))


def test_other_readers_read_the_folder_as_it_is(tmp_path: Path) -> None:
    out = tmp_path / "t"
    build_table(spec(), out, workers=0, progress=False)
    table, _ = load(out)
    ids = sorted(table.column("sample_id").to_pylist())
    pd = pytest.importorskip("pandas")
    assert sorted(pd.read_parquet(out)["sample_id"].tolist()) == ids
    pl = pytest.importorskip("polars")
    assert sorted(pl.scan_parquet(out).collect()["sample_id"].to_list()) == ids
    duckdb = pytest.importorskip("duckdb")
    rows = duckdb.sql(f"SELECT sample_id FROM read_parquet('{out}/*.parquet')").fetchall()
    assert sorted(r[0] for r in rows) == ids


def test_example_configs_are_valid() -> None:
    examples = sorted((Path(__file__).parents[2] / "examples").glob("*.toml"))
    assert examples
    for path in examples:
        TableSpec.from_toml(path)
