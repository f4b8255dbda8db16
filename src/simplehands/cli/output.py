"""Printing results: a readable summary by default, one JSON object with ``--json``."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import Any

import click


def to_jsonable(obj: Any) -> Any:
    """Convert numpy arrays/scalars, tuples and dataclass-like values to JSON types.

    Non-finite floats become ``null`` so the output is strict JSON.
    """
    if isinstance(obj, Mapping):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [to_jsonable(v) for v in obj]
    if hasattr(obj, "tolist"):  # numpy arrays and scalars
        return to_jsonable(obj.tolist())
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, bool | int | str) or obj is None:
        return obj
    if hasattr(obj, "to_dict"):
        return to_jsonable(obj.to_dict())
    raise TypeError(f"cannot convert {type(obj).__name__} to JSON")


def emit(result: Mapping[str, Any], as_json: bool, summary: str | None = None) -> None:
    """Print ``result`` as one JSON object (``as_json``) or as a readable summary.

    Parameters
    ----------
    result : mapping
        The machine-readable result.
    as_json : bool
        Print one JSON object on stdout.
    summary : str, optional
        Human-readable text; by default ``key: value`` lines of ``result``.
    """
    if as_json:
        click.echo(json.dumps(to_jsonable(result), allow_nan=False))
        return
    if summary is None:
        lines = []
        for key, value in to_jsonable(result).items():
            lines.append(f"{key}: {json.dumps(value)}")
        summary = "\n".join(lines)
    click.echo(summary)


json_option = click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
