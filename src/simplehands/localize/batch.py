"""Batch localization: one prediction per row of a CSV of measured grasps.

The CSV's columns are those of a measured table (``simplehands.tables.importer``):
``enc_1 .. enc_N`` (and ``actuator`` when the model uses it); other columns are ignored
here. Every row is validated before anything is predicted or written.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Any

import numpy as np

from simplehands._atomic import write_text_atomic
from simplehands.errors import ParameterError
from simplehands.localize.localizer import Localizer

#: Columns of the predictions CSV, in order (``pose`` spread over seven columns).
OUT_COLUMNS = (
    "row",
    "count",
    "count_confidence",
    "pose_class",
    "confidence",
    "ambiguous",
    "accept",
    "x",
    "y",
    "z",
    "qw",
    "qx",
    "qy",
    "qz",
)


def batch_features(model: Localizer, path: str | Path) -> np.ndarray:
    """(n, d) features of the CSV's rows for ``model`` (encoders [+ actuator])."""
    from simplehands.tables.importer import read_measured_csv

    if model.settings.use_load:
        raise ParameterError("--batch", str(path), "a model fitted without --use-load")
    n_enc = model.n_features - (1 if model.settings.use_actuator else 0)
    rows = read_measured_csv(path, n_enc)
    feats = []
    for i, r in enumerate(rows, start=2):
        values = list(r["encoders"])
        if model.settings.use_actuator:
            if r["actuator"] is None:
                raise ParameterError(
                    f"{Path(path).name} row {i} column actuator", None, "the actuator (rad)"
                )
            values.append(r["actuator"])
        feats.append(values)
    return np.asarray(feats, dtype=np.float64)


def predict_batch(model: Localizer, path: str | Path, out: str | Path | None) -> dict[str, Any]:
    """Predict every row of ``path``; write a CSV to ``out`` (atomically) if given.

    Returns
    -------
    dict
        ``rows`` (count) and ``predictions`` (one dict a row, as ``predict`` prints).
    """
    pred = model.localize(batch_features(model, path))
    rows = [pred.row(i) for i in range(len(pred.count))]
    if out is not None:
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(OUT_COLUMNS)
        for i, r in enumerate(rows):
            pose = ["" if v is None else repr(v) for v in r["pose"]]
            w.writerow(
                [
                    i,
                    r["count"],
                    repr(r["count_confidence"]),
                    r["pose_class"],
                    repr(r["confidence"]),
                    int(r["ambiguous"]),
                    int(r["accept"]),
                    *pose,
                ]
            )
        write_text_atomic(Path(out), buf.getvalue())
    return {"rows": len(rows), "predictions": rows, "out": None if out is None else str(out)}
