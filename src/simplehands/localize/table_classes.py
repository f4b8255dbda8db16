"""Pose classes of a grasp table's single-object grasps, for summaries and plots.

``simplehands table info`` reports them and ``simplehands table plot`` colours the
encoder-space scatter by them (Fig. 11b, c). They live here, not in ``tables`` or
``plots``, because finding pose classes is the localization layer's job: the CLI
composes the table summary (``tables``), these classes and the figure (``plots``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pyarrow as pa
from numpy.typing import NDArray

from simplehands.localize.classes import find_pose_classes
from simplehands.localize.features import table_features, table_poses
from simplehands.localize.from_table import object_symmetry
from simplehands.tables.enums import Status
from simplehands.tables.spec import TableSpec

#: Label of a grasp that did not hold exactly one object (``unclassified`` is -1).
NOT_ONE_OBJECT = -2


@dataclass(frozen=True, slots=True)
class TableClasses:
    """Every grasp of a table with its pose class.

    Attributes
    ----------
    encoders : (n, N) float, rad
        The encoders of every grasp.
    labels : (n,) int
        Pose class of every grasp; -1 unclassified, ``NOT_ONE_OBJECT`` (-2) where the
        hand did not hold exactly one object (or the episode diverged, if skipped).
    before : (n, N) float, rad, or None
        The kinematic encoders before refinement (``refine`` tables), else None.
    n_classes : int
    sizes : (n_classes,) int
        Grasps in each class.
    representatives : (n_classes, 7) float
        A pose (m, wxyz quaternion) of each class.
    """

    encoders: NDArray[np.float64]
    labels: NDArray[np.int64]
    before: NDArray[np.float64] | None
    n_classes: int
    sizes: NDArray[np.int64]
    representatives: NDArray[np.float64]


def _before(table: pa.Table) -> NDArray[np.float64] | None:
    if "encoders_before" not in table.column_names:
        return None
    rows = table.column("encoders_before").to_pylist()
    if not all(r is not None for r in rows):
        return None
    return np.asarray(rows, dtype=np.float64)


def table_classes(table: pa.Table, spec: TableSpec, *, skip_diverged: bool = False) -> TableClasses:
    """Pose classes of the grasps of ``table`` that held exactly one object.

    Parameters
    ----------
    table : pyarrow.Table
        A grasp table (``tables.storage.load``).
    spec : TableSpec
        Its spec (the object's symmetry group comes from it).
    skip_diverged : bool
        Leave diverged episodes out of the classes (labelled ``NOT_ONE_OBJECT``).
    """
    single = np.asarray(table.column("n_held").to_pylist()) == 1
    if skip_diverged:
        single &= np.asarray(table.column("status").to_pylist()) != Status.DIVERGED
    labels = np.full(table.num_rows, NOT_ONE_OBJECT, dtype=np.int64)
    enc = table_features(table, use_actuator=False)
    if not np.any(single):
        empty = np.empty((0, 7))
        return TableClasses(enc, labels, _before(table), 0, np.empty(0, np.int64), empty)
    found = find_pose_classes(
        table_poses(table)[single], object_symmetry(spec.objects, spec.object_overrides)
    )
    labels[single] = found.labels
    return TableClasses(
        enc,
        labels,
        _before(table),
        found.n_classes,
        np.asarray(found.sizes, dtype=np.int64),
        np.asarray(found.representatives, dtype=np.float64),
    )


def pose_class_summary(table: pa.Table, spec: TableSpec) -> dict[str, Any]:
    """Pose classes of the single-object grasps and their spread in encoder space.

    The spread of a class is the RMS over fingers of the encoders' standard deviation
    (rad); for refined tables it is given before and after refinement, which shows the
    clusters shrinking (Fig. 11c). Diverged episodes are left out.

    Returns
    -------
    dict
        ``{"count": 0, "classes": []}`` when no grasp held one object, else ``count``,
        ``unclassified`` and ``classes`` (``class``, ``size``, ``representative``,
        ``encoder_mean``, ``encoder_spread`` and, for refined tables,
        ``encoder_spread_before``).
    """
    found = table_classes(table, spec, skip_diverged=True)
    single = found.labels != NOT_ONE_OBJECT
    if not np.any(single):
        return {"count": 0, "classes": []}
    classes = []
    for c in range(found.n_classes):
        sel = found.labels == c
        entry: dict[str, Any] = {
            "class": c,
            "size": int(found.sizes[c]),
            "representative": found.representatives[c].tolist(),
            "encoder_mean": found.encoders[sel].mean(axis=0).tolist(),
            "encoder_spread": float(np.sqrt(np.mean(found.encoders[sel].var(axis=0)))),
        }
        if found.before is not None:
            spread = np.sqrt(np.mean(found.before[sel].var(axis=0)))
            entry["encoder_spread_before"] = float(spread)
        classes.append(entry)
    return {
        "count": found.n_classes,
        "unclassified": int(np.sum(found.labels[single] < 0)),
        "classes": classes,
    }
