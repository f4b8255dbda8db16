"""Fixtures of the fault and fuzz suite: tiny tables and a campaign cache, built once."""

from __future__ import annotations

from pathlib import Path

import pytest
from relhelp import CAMPAIGN, run_cli


@pytest.fixture(scope="session")
def campaign_cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A table cache with the tiny campaign's table, built once for the suite."""
    cache = tmp_path_factory.mktemp("rel-cache")
    done = run_cli(
        "binpick", *CAMPAIGN, "--trials", "1", "--cache", str(cache), "--json", cwd=cache
    )
    assert done.returncode == 0, done.stderr
    return cache


@pytest.fixture(scope="session")
def sphere_table(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A 10-grasp single-sphere table in two parts (seconds to build)."""
    from simplehands.tables.build import build_table
    from simplehands.tables.spec import TableSpec

    out = tmp_path_factory.mktemp("rel-tables") / "sphere"
    spec = TableSpec().with_overrides(objects="sphere", samples=10, chunk_size=5)
    build_table(spec, out, workers=0, progress=False)
    return out
