"""A summary of a grasp table: sizes, statuses, held counts, objects."""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Any

from simplehands.tables.storage import load, load_metadata


def table_info(table_dir: str | Path) -> dict[str, Any]:
    """Counts over a table.

    Returns
    -------
    dict
        ``samples``, ``status_counts``, ``held_counts`` (by number held),
        ``objects`` (by object id), ``success_rate``, ``spec_digest``, ``spec``,
        and the versions that built it. (The pose classes that ``simplehands table
        info`` adds come from :func:`simplehands.localize.table_classes.pose_class_summary`:
        classes are the localization layer's.)
    """
    table, spec = load(table_dir)
    meta = load_metadata(table_dir)
    held = Counter(table.column("n_held").to_pylist())
    n = table.num_rows
    return {
        "samples": n,
        "status_counts": dict(sorted(Counter(table.column("status").to_pylist()).items())),
        "held_counts": {str(k): v for k, v in sorted(held.items())},
        "objects": dict(sorted(Counter(table.column("object").to_pylist()).items())),
        "success_rate": (sum(table.column("success").to_pylist()) / n) if n else 0.0,
        "spec_digest": meta["spec_digest"],
        "spec": spec.to_dict(),
        "versions": {
            k: meta[k] for k in ("simplehands_version", "mujoco_version", "pyarrow_version")
        },
    }
