"""The engine record that campaign results carry and that keys cached tables."""

from __future__ import annotations

import mujoco
import pytest

from simplehands.sim.engine import engine_info
from simplehands.tasks.binpick import tables


def test_engine_info_names_the_engine_that_runs() -> None:
    info = engine_info()
    assert info["mujoco"] == mujoco.__version__
    assert set(info) == {"mujoco", "simplehands", "python", "machine", "cpu"}
    assert all(isinstance(v, str) and v for v in info.values())


def test_a_table_of_another_engine_release_is_another_table(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    tables.code_digest.cache_clear()
    ours = tables.code_digest()
    other = {**engine_info(), "mujoco": "0.0.0"}
    monkeypatch.setattr(tables, "engine_info", lambda: other)
    tables.code_digest.cache_clear()
    try:
        assert tables.code_digest() != ours
    finally:
        monkeypatch.undo()
        tables.code_digest.cache_clear()
    assert tables.code_digest() == ours
