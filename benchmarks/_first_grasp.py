"""A table generator for ``bench_startup.py``: the ``dynamic`` generator, and the wall
clock of its first call written to the file named by ``SIMPLEHANDS_FIRST_GRASP``."""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Any

from simplehands.tables.generators.dynamic import sample as dynamic_sample


def sample(spec: Any, sample_id: int, *, rng: Any) -> dict[str, Any]:
    marker = os.environ.get("SIMPLEHANDS_FIRST_GRASP")
    if marker and not Path(marker).exists():
        Path(marker).write_text(repr(time.time()))
    return dynamic_sample(spec, sample_id, rng=rng)
