"""A generator for testing the table machinery without physics.

It draws every value from the sample's own ``rng`` (so determinism across workers is
a real property of the seeding, not of this function) and can be told to die, to
test resume and killed workers. Importable by Dask workers: multiprocessing gives
spawned workers the parent's ``sys.path``.
"""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Any

import numpy as np


def sample(spec: Any, sample_id: int, *, rng: np.random.Generator) -> dict[str, Any]:
    marker = os.environ.get("SIMPLEHANDS_TEST_DIE_ONCE")
    if marker is not None and sample_id == 25 and not Path(marker).exists():
        Path(marker).touch()
        os._exit(17)  # a hard kill of this worker: no cleanup, no exception
    time.sleep(float(os.environ.get("SIMPLEHANDS_TEST_SLOW", "0")))
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    pose = [*rng.uniform(-0.01, 0.01, size=3).tolist(), *q.tolist()]
    n_held = int(rng.integers(0, 3))
    return {
        "hand_digest": "test",
        "object": "sphere",
        "init_pose": pose,
        "grasp_xy_yaw": [0.0, 0.0, 0.0],
        "friction": 0.0,
        "bin_seed": None,
        "object_count": 1,
        "encoders": rng.uniform(0, 1.5, size=3).tolist(),
        "actuator": float(rng.uniform(0, 1.5)),
        "final_poses": [pose],
        "held": [n_held > 0],
        "n_held": n_held,
        "final_pose": pose if n_held == 1 else None,
        "contacts": [[0.0, 0.0, 0.0]],
        "success": n_held == 1,
        "energy": float(rng.uniform()),
        "status": "ok",
        "steps": 0,
        "sim_time": 0.0,
    }
