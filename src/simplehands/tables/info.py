"""A summary of a grasp table: sizes, statuses, held counts, objects."""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa

from simplehands.tables.spec import TableSpec
from simplehands.tables.storage import load, load_metadata


def table_info(table_dir: str | Path) -> dict[str, Any]:
    """Counts over a table.

    Returns
    -------
    dict
        ``samples``, ``status_counts``, ``held_counts`` (by number held),
        ``objects`` (by object id), ``success_rate``, ``spec_digest``, ``spec``,
        and the versions that built it.
    """
    table, spec = load(table_dir)
    meta = load_metadata(table_dir)
    clusters = pose_clusters(table, spec)
    held = Counter(table.column("n_held").to_pylist())
    n = table.num_rows
    return {
        "samples": n,
        "status_counts": dict(sorted(Counter(table.column("status").to_pylist()).items())),
        "held_counts": {str(k): v for k, v in sorted(held.items())},
        "objects": dict(sorted(Counter(table.column("object").to_pylist()).items())),
        "success_rate": (sum(table.column("success").to_pylist()) / n) if n else 0.0,
        "pose_classes": clusters,
        "spec_digest": meta["spec_digest"],
        "spec": spec.to_dict(),
        "versions": {
            k: meta[k] for k in ("simplehands_version", "mujoco_version", "pyarrow_version")
        },
    }


def pose_clusters(table: pa.Table, spec: TableSpec) -> dict[str, Any]:
    """Pose classes of the single-object grasps and their spread in encoder space.

    The spread of a class is the RMS over fingers of the encoders' standard deviation
    (rad); for refined tables it is given before and after refinement, which shows the
    clusters shrinking (Fig. 11c).
    """
    from simplehands.localize.classes import find_pose_classes
    from simplehands.localize.features import table_features, table_poses
    from simplehands.localize.from_table import object_symmetry

    held = np.asarray(table.column("n_held").to_pylist()) == 1
    read = np.asarray(table.column("status").to_pylist()) != "diverged"
    single = held & read
    if not np.any(single):
        return {"count": 0, "classes": []}
    found = find_pose_classes(
        table_poses(table)[single], object_symmetry(spec.objects, spec.object_overrides)
    )
    enc = table_features(table, use_actuator=False)[single]
    before = None
    if "encoders_before" in table.column_names:
        rows = table.column("encoders_before").to_pylist()
        if all(r is not None for r in rows):
            before = np.asarray(rows, dtype=np.float64)[single]
    classes = []
    for c in range(found.n_classes):
        sel = found.labels == c
        entry: dict[str, Any] = {
            "class": c,
            "size": int(found.sizes[c]),
            "representative": found.representatives[c].tolist(),
            "encoder_mean": enc[sel].mean(axis=0).tolist(),
            "encoder_spread": float(np.sqrt(np.mean(enc[sel].var(axis=0)))),
        }
        if before is not None:
            entry["encoder_spread_before"] = float(np.sqrt(np.mean(before[sel].var(axis=0))))
        classes.append(entry)
    return {
        "count": found.n_classes,
        "unclassified": int(np.sum(found.labels < 0)),
        "classes": classes,
    }
