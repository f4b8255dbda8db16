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


def test_between_basin_share_splits_the_refined_spread() -> None:
    """One kinematic cluster whose rows went to two wells: all its refined spread lies
    between the wells (share 1); rows that stay in one well give share 0."""
    import numpy as np

    from simplehands.tasks.section3.refined import between_share, label_shrink

    after = np.array([[0.0], [0.0], [1.0], [1.0], [5.0], [5.2]])
    labels = np.array([0, 0, 0, 0, 1, 1])
    two_wells = ["a", "a", "b", "b", "c", "c"]
    assert abs(between_share(labels, two_wells, after) - 1.0 / (1.0 + 0.02)) < 1e-12
    assert between_share(labels, ["a"] * 6, after) == 0.0
    # label_shrink: sqrt(sum n s_before^2 / sum n s_after^2) over the labels; here
    # "u": RMS spread 1.25**0.5 -> 0.5 (4 rows), "s": 1 -> 0.1 (2 rows).
    before = np.array([[0.0], [2.0], [1.0], [3.0], [0.0], [2.0]])
    want = ((4 * 1.25 + 2 * 1.0) / (4 * 0.25 + 2 * 0.01)) ** 0.5
    assert abs(label_shrink(["u"] * 4 + ["s"] * 2, before, after) - want) < 1e-12


#: Bounds for the refined-cluster shrink on 30-sample refine tables of seeds 0-2
#: (measured 5.0x, 8.6x and 8.1x; seeds 3-4: 6.7x and 4.4x; 6.6-13.0x at 60 samples,
#: docs/derivations/barrett-refine.md): every seed, and their geometric mean.
SHRINK_EACH = 3.0
SHRINK_MEAN = 5.0


@pytest.mark.slow
def test_refined_clusters_shrink_and_no_energy_rises(tmp_path: Path) -> None:
    """Fig. 11's done-when as statistics over three seeds (about 30 s of CPU each; 14
    minutes of wall time in one process on the loaded 2-core machine, so two workers)."""
    import math

    from simplehands.tasks.section3 import _build
    from simplehands.tasks.section3.refined import fig11

    shrinks = []
    for seed in (0, 1, 2):
        ref, _ = _build("refine", tmp_path / str(seed), 30, seed, 2)
        summary, _ = fig11(ref, tmp_path)
        assert summary["energy_raised"] == 0
        assert len(summary["refined_clusters"]) >= 2
        shrinks.append(summary["shrink_by_refined_cluster"])
    assert min(shrinks) >= SHRINK_EACH, shrinks
    assert math.exp(sum(math.log(s) for s in shrinks) / 3) >= SHRINK_MEAN, shrinks
