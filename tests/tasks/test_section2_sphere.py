"""Figs. 5-7 reproduction: files, numbers and the paper's qualitative claims."""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest

from simplehands.cli.output import to_jsonable
from simplehands.tasks.section2.sphere import reproduce

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def result(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict, Path, float]:  # type: ignore[type-arg]
    out = tmp_path_factory.mktemp("sphere")
    t0 = time.perf_counter()
    numbers = reproduce(out)
    return numbers, out, time.perf_counter() - t0


def test_writes_three_figures(result: tuple[dict, Path, float]) -> None:  # type: ignore[type-arg]
    _, out, seconds = result
    for name in ("fig5.png", "fig6.png", "fig7.png"):
        assert (out / name).read_bytes()[:8] == PNG_MAGIC
    # Part of `make demo`: it must stay quick (~20 s budget; generous for CI).
    assert seconds < 40.0


def test_numbers_are_json_and_match_the_paper(result: tuple[dict, Path, float]) -> None:  # type: ignore[type-arg]
    numbers, _, _ = result
    json.dumps(to_jsonable(numbers), allow_nan=False)
    rc = numbers["crossover_ratio"]
    assert 0.0 < rc["small_offsets_pi_10000"] < 0.2 < rc["small_offsets_pi_10"]
    assert rc["small_offsets_pi_10"] < rc["large_offsets"] < 1.0
    large, small = numbers["large_offsets"], numbers["small_offsets"]
    # Fig. 6: the small and medium spheres are unstable with large offsets.
    assert not large["small"]["stable"] and large["small"]["area"] == 0.0
    assert not large["medium"]["stable"] and large["medium"]["area"] == 0.0
    assert large["large"]["stable"] and large["large"]["barrier"] > 0.0
    # Fig. 7: small offsets stabilize all three and enlarge the large sphere's basin.
    for size in ("small", "medium", "large"):
        assert small[size]["stable"] and small[size]["area"] > 0.0
        assert small[size]["barrier"] > 0.0
    assert small["large"]["area"] > large["large"]["area"]
    assert small["large"]["barrier"] > large["large"]["barrier"]
    cubic = large["medium"]["cubic"]
    assert cubic["amplitude"] > 0.0 and abs(cubic["p"]) < 1e-12
