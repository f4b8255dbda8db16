"""Reproduction of Figs. 4 and 8: files written, numbers behind them right."""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest

from simplehands.cli.output import to_jsonable
from simplehands.tasks.section2 import disk, four_spring

ROUNDOFF = 1e-12
PNG = b"\x89PNG\r\n\x1a\n"


def test_fig4(tmp_path: Path) -> None:
    t0 = time.perf_counter()
    out = disk.reproduce(tmp_path)
    assert time.perf_counter() - t0 < 10.0
    assert (tmp_path / "fig4.png").read_bytes()[:8] == PNG
    two, four = out["two_fingers"], out["four_fingers"]
    assert two["eigenvalues"] == pytest.approx([-2.0, 2.0], abs=ROUNDOFF)
    assert two["potential_min"] == pytest.approx(0.0, abs=ROUNDOFF)
    assert two["potential_max"] == pytest.approx(2.0, abs=ROUNDOFF)
    assert four["max_deviation_from_2ka2"] < ROUNDOFF
    json.dumps(to_jsonable(out), allow_nan=False)


def test_fig8(tmp_path: Path) -> None:
    t0 = time.perf_counter()
    out = four_spring.reproduce(tmp_path)
    assert time.perf_counter() - t0 < 10.0
    assert (tmp_path / "fig8.png").read_bytes()[:8] == PNG
    assert out["palm_radius"] == pytest.approx(1.0 / out["crossover_ratio"])
    # The point of Fig. 8: the medium sphere, marginal with three large-offset
    # springs, is stable with the fourth (motor) spring, all fingers in contact.
    assert out["three_spring_marginal"] is True
    assert out["stable"] is True
    assert out["contact_subset"] == [0, 1, 2]
    assert out["escape_barrier"] > 0.0
    json.dumps(to_jsonable(out), allow_nan=False)
