"""Bin tables whose bins are grasped several times (settled-bin snapshots)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from simplehands.errors import ParameterError
from simplehands.hands.simple_hand import bin_hand
from simplehands.sim import BIN_FRICTION
from simplehands.tables.build import build_table
from simplehands.tables.generators.bin_attempt import table_bin_seed
from simplehands.tables.schema import NONDETERMINISTIC
from simplehands.tables.spec import TableSpec
from simplehands.tables.storage import load
from simplehands.tasks.binpick.tables import table_spec


def _spec(chunk_size: int) -> TableSpec:
    return table_spec(
        "shake+sweep",
        objects="cylinder:3",
        samples=4,
        seed=5,
        hand=bin_hand().to_dict(),
        friction=BIN_FRICTION,
        chunk_size=chunk_size,
        grasps_per_bin=2,
    )


def test_rows_share_their_bin_and_do_not_depend_on_chunks_or_workers(tmp_path: Path) -> None:
    whole, _ = load(build_table(_spec(4), tmp_path / "a", workers=0, progress=False).out_dir)
    # One row a chunk on two worker processes: each settles its own copy of a bin.
    split, _ = load(build_table(_spec(1), tmp_path / "b", workers=2, progress=False).out_dir)
    cols = [c for c in NONDETERMINISTIC if c in whole.column_names]
    a = whole.drop_columns(cols).sort_by("sample_id").to_pylist()
    b = split.drop_columns(cols).sort_by("sample_id").to_pylist()
    assert a == b
    seeds = [r["bin_seed"] for r in a]
    assert seeds[0] == seeds[1] == table_bin_seed(5, 0)
    assert seeds[2] == seeds[3] == table_bin_seed(5, 1) != seeds[0]
    # The two grasps of one bin go to different spots of its heap.
    assert a[0]["grasp_xy_yaw"] != a[1]["grasp_xy_yaw"]
    assert all(r["steps"] > 0 for r in a)


def test_bin_seeds_are_a_stream_of_their_own() -> None:
    seeds = {table_bin_seed(0, b) for b in range(100)}
    assert len(seeds) == 100 and all(0 <= s < 2**31 for s in seeds)
    assert table_bin_seed(1, 0) != table_bin_seed(0, 0)
    assert np.all(np.array(sorted(seeds)) >= 0)


def test_grasps_per_bin_needs_a_bin_generator_that_moves_the_grasp() -> None:
    with pytest.raises(ParameterError, match="grasps_per_bin"):
        TableSpec(scene="bin", objects="cylinder:3", grasps_per_bin=2)  # dynamic
    with pytest.raises(ParameterError, match="grasps_per_bin"):
        _spec(2).with_overrides(grasps_per_bin=0)
    # Left out of the spec dict at its default: older specs keep their digest.
    assert "grasps_per_bin" not in TableSpec().to_dict()
    assert TableSpec.from_dict(_spec(2).to_dict()) == _spec(2)
