"""Fitting and loading localizers for grasp tables (what the CLI and tasks call)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa

from simplehands.errors import SimpleHandsError
from simplehands.geometry.catalog import parse_object_counts
from simplehands.localize.features import check_columns, table_features, table_poses
from simplehands.localize.localizer import Localizer, LocalizerSettings
from simplehands.tables.enums import Status
from simplehands.tables.spec import TableSpec


def object_symmetry(objects: str, overrides: dict[str, Any]) -> Any:
    """Symmetry group of the table's object (the first kind, for mixed sets)."""
    return parse_object_counts(objects, **overrides)[0][0].symmetry


def model_meta(table: pa.Table, spec: TableSpec) -> dict[str, Any]:
    """What a model records about the table it was fitted on."""
    digests = set(table.column("hand_digest").to_pylist())
    return {
        "hand_digest": sorted(digests)[0] if len(digests) == 1 else sorted(digests),
        "objects": spec.objects,
        "object_overrides": spec.object_overrides,
        "table_digest": spec.digest,
        "n_encoders": len(table.column("encoders")[0].as_py()) if table.num_rows else 0,
    }


def fit_table(
    table: pa.Table, spec: TableSpec, settings: LocalizerSettings | None = None
) -> Localizer:
    """Fit a localizer on the rows of a grasp table that did not diverge."""
    check_columns(table)
    settings = settings or LocalizerSettings()
    if settings.use_actuator and table.column("actuator").null_count == table.num_rows:
        # Tables without an actuator coordinate (the Barrett's motors are read through
        # its seven joint encoders; measured rows may lack it) fit on the encoders alone.
        from dataclasses import replace

        settings = replace(settings, use_actuator=False)
    # Diverged rows have no readings; a settle timeout still leaves encoders to read.
    ok = np.asarray(table.column("status").to_pylist()) != Status.DIVERGED
    table = table.filter(pa.array(ok))
    if table.num_rows == 0:
        raise SimpleHandsError("table has no rows that did not diverge to fit on")
    model = Localizer.from_settings(
        settings, object_symmetry(spec.objects, spec.object_overrides), model_meta(table, spec)
    )
    return model.fit(
        table_features(table, use_actuator=settings.use_actuator, use_load=settings.use_load),
        table.column("n_held").to_pylist(),
        table_poses(table),
    )


def load_model(path: str | Path) -> Localizer:
    """Load a saved localizer, rebuilding its object's symmetry group."""
    return Localizer.load(
        path, lambda meta: object_symmetry(meta["objects"], meta["object_overrides"])
    )


def check_same_hand(model: Localizer, table: pa.Table) -> None:
    """Refuse a table made with a different hand than the model's."""
    digests = sorted(set(table.column("hand_digest").to_pylist()))
    expected = (model.meta or {}).get("hand_digest")
    if digests != ([expected] if isinstance(expected, str) else expected):
        raise SimpleHandsError(
            f"the model was fitted for hand {expected}, but the table is of hand(s) "
            f"{', '.join(map(str, digests))}"
        )
