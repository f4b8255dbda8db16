"""What a real hand knows, as features: encoders (and the actuator coordinate)."""

from __future__ import annotations

import numpy as np
import pyarrow as pa
from numpy.typing import NDArray

from simplehands.errors import SimpleHandsError

REQUIRED = ("encoders", "n_held", "final_pose", "status")


def check_columns(table: pa.Table, needed: tuple[str, ...] = REQUIRED) -> None:
    """Raise naming the missing columns if ``table`` lacks any of ``needed``."""
    missing = [c for c in needed if c not in table.column_names]
    if missing:
        raise SimpleHandsError(f"table lacks the column(s) {', '.join(missing)} a localizer needs")


def table_features(
    table: pa.Table, *, use_actuator: bool, use_load: bool = False
) -> NDArray[np.float64]:
    """(n, d) float: encoder values (rad), plus the actuator coordinate (rad) and the
    wrist load (N, last) if asked."""
    check_columns(
        table,
        ("encoders",)
        + (("actuator",) if use_actuator else ())
        + (("wrist_load",) if use_load else ()),
    )
    enc = np.asarray(table.column("encoders").to_pylist(), dtype=np.float64)
    if enc.ndim != 2:
        raise SimpleHandsError("table column encoders has rows of different lengths")
    if use_actuator:
        act = np.asarray(table.column("actuator").to_numpy(zero_copy_only=False), np.float64)
        enc = np.concatenate([enc, act[:, None]], axis=1)
    if use_load:
        load = np.asarray(table.column("wrist_load").to_numpy(zero_copy_only=False), np.float64)
        if not np.all(np.isfinite(load)):
            raise SimpleHandsError(
                "table column wrist_load has missing values (only dynamic tables record it)"
            )
        enc = np.concatenate([enc, load[:, None]], axis=1)
    return enc


def table_poses(table: pa.Table) -> NDArray[np.float64]:
    """(n, 7) float: the held object's final pose, NaN where not exactly one is held."""
    rows = table.column("final_pose").to_pylist()
    return np.array([r if r is not None else [np.nan] * 7 for r in rows], dtype=np.float64)


def perturb(
    features: NDArray[np.float64],
    *,
    noise: float,
    resolution: float,
    rng: np.random.Generator,
) -> NDArray[np.float64]:
    """Encoder readings of a real sensor: Gaussian noise (rad, std), then quantization.

    ``resolution`` is the encoder step (rad; 0 = exact). Applied to every column,
    the actuator's included (it is read by an encoder too).
    """
    out = features + (noise * rng.normal(size=features.shape) if noise > 0 else 0.0)
    if resolution > 0:
        out = np.round(out / resolution) * resolution
    return np.asarray(out, dtype=np.float64)
