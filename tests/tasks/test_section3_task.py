"""The Section 3 reproduction runs end to end on tiny tables (slow: minutes)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from simplehands.tasks.section3 import reproduce


@pytest.mark.slow
def test_reproduce_writes_figures_and_numbers(tmp_path: Path) -> None:
    summary = reproduce(tmp_path, samples=12, workers=0, snapshots=False)
    for name in ("fig10.png", "fig11.png", "fig12.png", "section3.json"):
        assert (tmp_path / name).stat().st_size > 0
    doc = json.loads((tmp_path / "section3.json").read_text())
    assert doc["fig11"]["energy_raised"] == 0 == summary["fig11"]["energy_raised"]
    assert set(doc["fig12"]["ambiguity"]) == {"before", "after"}


def test_basin_shrink_groups_by_rest_and_torqueswitch_state() -> None:
    import numpy as np

    from simplehands.tasks.section3 import basin_shrink

    up = {"object_pose_before": [0, 0, 0, 1, 0, 0, 0], "broke_away": [False] * 3}
    inv = {"object_pose_before": [0, 0, 0, 0, 1, 0, 0], "broke_away": [False] * 3}
    tripped = {**up, "broke_away": [False, False, True]}
    records = [up] * 3 + [inv] * 3 + [tripped]
    before = np.array([[0.0], [0.2], [0.4], [1.0], [1.2], [1.4], [9.0]])
    after = np.array([[0.2], [0.21], [0.22], [1.2], [1.21], [1.22], [5.0]])
    out = basin_shrink(records, before, after)
    assert [g["size"] for g in out["basins"]] == [3, 3]  # the lone trip is no basin
    assert abs(out["shrink"] - 20.0) < 1e-9
