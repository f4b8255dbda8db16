"""Every file in examples/ builds, and what it builds holds something.

Each example is a table config; a few of its samples (same seed, so the first rows of
the real table) are built and must include grasps that held exactly one object. The
bin example is chaotic: its rate of single-part grasps is measured over the samples
rather than any one grasp asserted.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from simplehands.tables.chunk import generate_chunk
from simplehands.tables.spec import TableSpec

EXAMPLES = sorted((Path(__file__).resolve().parents[1] / "examples").glob("*"))
#: Samples built from each example (its first rows): enough to see its grasps hold.
SAMPLES = {"bin": 16, "other": 20}


def test_the_examples_folder_holds_only_table_configs() -> None:
    assert EXAMPLES, "examples/ is empty"
    for path in EXAMPLES:
        assert path.suffix == ".toml", f"{path.name}: add a test that runs it"
        text = path.read_text(encoding="utf-8")
        assert "simplehands table build " + f"examples/{path.name}" in text, (
            f"{path.name} must say how to run it"
        )


@pytest.mark.integration
@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_an_example_builds_a_table_that_holds_grasps(path: Path) -> None:
    spec = TableSpec.from_toml(path)
    n = SAMPLES["bin" if spec.scene == "bin" else "other"]
    table = generate_chunk(replace(spec, samples=n, chunk_size=n), 0)
    assert table.num_rows == n
    n_held = np.asarray(table.column("n_held").to_pylist())
    status = table.column("status").to_pylist()
    assert status.count("diverged") == 0
    single = int(np.sum(n_held == 1))
    if spec.scene == "bin":
        # 12 of the example's first 20 grasps held one part on the 2-core x86_64
        # development machine. At a rate of 0.6, fewer than 3 of 16 has probability
        # 1.3e-4 (binomial), so another CPU's other trajectories still pass; the
        # Sec. 2 hand this file used before held none.
        assert single >= 3, f"{path.name}: {single} of {n} grasps held one part"
    else:
        assert single >= n // 2, f"{path.name}: {single} of {n} grasps held one object"
