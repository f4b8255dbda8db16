"""Reproduction of Fig. 9 and the non-isolated case into a folder."""

from __future__ import annotations

import json
import time
from pathlib import Path

from simplehands.cli.output import to_jsonable
from simplehands.tasks.section2.prism import reproduce


def test_reproduce_writes_figures_and_numbers(tmp_path: Path) -> None:
    t0 = time.perf_counter()
    res = reproduce(tmp_path, starts=60)
    assert time.perf_counter() - t0 < 20.0
    for name in ("fig9.png", "fig9_well.png", "nonisolated.png"):
        assert (tmp_path / name).stat().st_size > 10_000
    assert len(res["minima"]) == 6
    assert [len(o) for o in res["orbits"]] == [3, 3]
    assert len(res["mirror_pairs"]) == 3
    well = res["well"]
    assert well["energy"] < well["fig9_level"] < well["barrier_estimate"]
    non = res["nonisolated"]
    assert non["max_abs_null_eigenvalue"] < 1e-12 and non["max_grad_norm"] < 1e-12
    json.dumps(to_jsonable(res), allow_nan=False)
