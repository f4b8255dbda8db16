"""Invert every byte of a model file and of a table part in turn; write a JSON tally.

Usage (from the repository root, a few minutes)::

    MUJOCO_GL=egl .venv/bin/python tests/reliability/probe_flips.py flips.json

Each damaged copy is loaded as a user's command would load it. The outcomes:
``refused`` (one :class:`SimpleHandsError` line naming the file), ``identical`` (the
byte was bookkeeping no value depends on: the loaded arrays or rows equal the
original's), ``wrong`` (loaded, but different: served wrong) and ``other`` (any other
exception: a traceback). Only the first two are acceptable. The suite runs the model
exhaustively and every 16th byte of a part; this script runs every byte of both.
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np


def main(out: Path) -> dict[str, Any]:
    from simplehands.errors import SimpleHandsError
    from simplehands.localize.from_table import fit_table, load_model
    from simplehands.tables.build import build_table
    from simplehands.tables.spec import TableSpec
    from simplehands.tables.storage import load

    t0 = time.perf_counter()
    tmp = Path(tempfile.mkdtemp(prefix="simplehands-flips-"))
    src = tmp / "table"
    spec = TableSpec().with_overrides(objects="sphere", samples=10, chunk_size=5)
    build_table(spec, src, workers=0, progress=False)
    model = tmp / "m.npz"
    fit_table(*load(src)).save(model)
    result: dict[str, Any] = {}

    good = model.read_bytes()
    ref = load_model(model)
    tally = {"bytes": len(good), "refused": 0, "identical": 0, "wrong": [], "other": []}
    damaged_path = tmp / "x.npz"
    for i in range(len(good)):
        b = bytearray(good)
        b[i] ^= 0xFF
        damaged_path.write_bytes(bytes(b))
        try:
            fit = load_model(damaged_path)
        except SimpleHandsError:
            tally["refused"] += 1
            continue
        except Exception as exc:
            tally["other"].append(f"{i}: {type(exc).__name__}")
            continue
        names = ("features_", "counts_", "pose_classes_", "poses_", "representatives_")
        same = all(np.array_equal(getattr(fit, n), getattr(ref, n), equal_nan=True) for n in names)
        if same:
            tally["identical"] += 1
        else:
            tally["wrong"].append(i)
    result["model"] = tally

    table = tmp / "t"
    shutil.copytree(src, table)
    part = table / "part-000001.parquet"
    good = part.read_bytes()
    reference = json.dumps(load(src)[0].to_pylist())  # "NaN" == "NaN"
    tally = {"bytes": len(good), "refused": 0, "identical": 0, "wrong": [], "other": []}
    for i in range(len(good)):
        b = bytearray(good)
        b[i] ^= 0xFF
        part.write_bytes(bytes(b))
        try:
            got = load(table)[0]
        except SimpleHandsError:
            tally["refused"] += 1
            continue
        except Exception as exc:
            tally["other"].append(f"{i}: {type(exc).__name__}")
            continue
        if json.dumps(got.to_pylist()) == reference:
            tally["identical"] += 1
        else:
            tally["wrong"].append(i)
    result["part"] = tally
    result["seconds"] = round(time.perf_counter() - t0, 1)
    out.write_text(json.dumps(result, indent=1))
    shutil.rmtree(tmp, ignore_errors=True)
    return result


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    r = main(Path(sys.argv[1] if len(sys.argv) > 1 else "flips.json"))
    for kind in ("model", "part"):
        t = r[kind]
        print(
            f"{kind}: {t['bytes']} bytes flipped: {t['refused']} refused, {t['identical']} "
            f"harmless, {len(t['wrong'])} served wrong, {len(t['other'])} other errors"
        )
