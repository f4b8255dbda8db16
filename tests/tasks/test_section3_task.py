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
