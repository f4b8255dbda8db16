"""Measured tables: CSV import with validation, merge with simulated tables, batch predict."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from simplehands.cli.main import cli
from simplehands.errors import ParameterError
from simplehands.hands.barrett import BarrettHandSpec
from simplehands.tables.importer import import_measured, measured_table, merge_tables
from simplehands.tables.storage import load

HEADER = [f"enc_{i + 1}" for i in range(7)] + ["n_held", "resting_pose"]


def _write(path: Path, header: list[str], rows: list[list[object]]) -> Path:
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    return path


def _rows(n: int, *, seed: int = 0) -> list[list[object]]:
    rng = np.random.default_rng(seed)
    out: list[list[object]] = []
    for i in range(n):
        centre = 0.1 if i % 2 == 0 else 0.4
        out.append([*(rng.normal(centre, 0.005, 7).round(5)), 1, "upright" if i % 2 else "side"])
    return out


def test_import_writes_a_measured_table_that_loads(tmp_path: Path) -> None:
    src = _write(tmp_path / "m.csv", HEADER, _rows(6))
    _table, spec = import_measured(src, tmp_path / "t", hand=BarrettHandSpec(), objects="mug")
    loaded, spec2 = load(tmp_path / "t")
    assert loaded.num_rows == 6 and spec2.generator == "measured" and spec2 == spec
    rec = json.loads(loaded.column("record")[0].as_py())
    assert rec["provenance"] == "measured" and rec["resting_pose"] == "side"
    np.testing.assert_allclose(loaded.column("encoders")[1].as_py(), _rows(6)[1][:7])


@pytest.mark.parametrize(
    ("header", "row", "match"),
    [
        ([*HEADER[:6], "n_held"], [0.1] * 6 + [1], "encoder columns"),  # missing enc_7
        ([*HEADER[:7], "enc_8"], [0.1] * 8, "encoder columns"),  # wrong count
        (HEADER, [0.1] * 6 + ["abc", 1, "side"], "column enc_7"),  # not a number
        (HEADER, [0.1] * 6 + ["nan", 1, "side"], "no NaN"),
        ([*HEADER, "colour"], [0.1] * 7 + [1, "side", "red"], "colour"),
        ([*HEADER[:7], "x", "y"], [0.1] * 9, "pose columns"),
        (HEADER, [0.1] * 7 + [1.5, "side"], "n_held"),
    ],
)
def test_bad_rows_are_one_error_and_nothing_is_written(
    tmp_path: Path, header: list[str], row: list[object], match: str
) -> None:
    src = _write(tmp_path / "bad.csv", header, [row])
    with pytest.raises(ParameterError, match=match):
        import_measured(src, tmp_path / "t", hand=BarrettHandSpec(), objects="mug")
    assert not (tmp_path / "t").exists()


def test_cli_import_bad_file_exits_2_with_one_line(tmp_path: Path) -> None:
    src = _write(tmp_path / "bad.csv", HEADER, [[0.1] * 6 + ["x", 1, "side"]])
    res = subprocess.run(
        [
            sys.executable,
            "-m",
            "simplehands.cli.main",
            "table",
            "import",
            str(src),
            "--hand",
            "barrett",
            "--object",
            "mug",
            "--out",
            str(tmp_path / "t"),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert res.returncode == 2
    assert len(res.stderr.strip().splitlines()) == 1 and "enc_7" in res.stderr
    assert "Traceback" not in res.stderr
    assert not (tmp_path / "t").exists()


def test_merge_refuses_other_hands_and_renumbers(tmp_path: Path) -> None:
    a = measured_table(
        _write(tmp_path / "a.csv", HEADER, _rows(4)), hand=BarrettHandSpec(), objects="mug"
    )
    b = measured_table(
        _write(tmp_path / "b.csv", HEADER, _rows(3, seed=1)), hand=BarrettHandSpec(), objects="mug"
    )
    merged, _ = merge_tables([a, b])
    assert merged.column("sample_id").to_pylist() == list(range(7))
    other = measured_table(
        _write(tmp_path / "c.csv", HEADER, _rows(3)),
        hand=BarrettHandSpec(friction=0.9),
        objects="mug",
    )
    with pytest.raises(Exception, match="different hands"):
        merge_tables([a, other])


def test_fit_on_merged_tables_and_batch_predict(tmp_path: Path) -> None:
    pose_header = [*HEADER[:7], "n_held", "x", "y", "z", "qw", "qx", "qy", "qz"]
    rng = np.random.default_rng(3)
    rows = []
    for i in range(40):
        up = i % 2 == 0
        enc = rng.normal(0.1 if up else 0.4, 0.003, 7).round(5)
        quat = [1.0, 0.0, 0.0, 0.0] if up else [0.0, 1.0, 0.0, 0.0]
        rows.append([*enc, 1, 0.0, 0.0, 0.05, *quat])
    _write(tmp_path / "a.csv", pose_header, rows[:20])
    _write(tmp_path / "b.csv", pose_header, rows[20:])
    runner = CliRunner()
    for name in ("a", "b"):
        res = runner.invoke(
            cli,
            [
                "table",
                "import",
                str(tmp_path / f"{name}.csv"),
                "--hand",
                "barrett",
                "--object",
                "mug",
                "--out",
                str(tmp_path / name),
            ],
        )
        assert res.exit_code == 0, res.output
    res = runner.invoke(
        cli,
        [
            "localize",
            "fit",
            str(tmp_path / "a"),
            str(tmp_path / "b"),
            "--out",
            str(tmp_path / "m.npz"),
            "--min-class-size",
            "3",
            "--json",
        ],
    )
    assert res.exit_code == 0, res.output
    fit = json.loads(res.output)
    assert fit["samples"] == 40 and fit["pose_classes"] == 2
    query = _write(tmp_path / "q.csv", HEADER[:7], [[0.1] * 7, [0.4] * 7, [0.1] * 7])
    res = runner.invoke(
        cli,
        [
            "localize",
            "predict",
            str(tmp_path / "m.npz"),
            "--batch",
            str(query),
            "--out",
            str(tmp_path / "p.csv"),
            "--json",
        ],
    )
    assert res.exit_code == 0, res.output
    with (tmp_path / "p.csv").open() as f:
        pred = list(csv.DictReader(f))
    assert len(pred) == 3
    # The two encoder blobs are the two labelled poses: rows 0 and 2 alike, row 1 apart.
    assert pred[0]["pose_class"] == pred[2]["pose_class"] != pred[1]["pose_class"]
    assert float(pred[1]["qx"]) == pytest.approx(1.0, abs=1e-6) or float(
        pred[1]["qw"]
    ) == pytest.approx(0.0, abs=1e-6)
