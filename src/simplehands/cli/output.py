"""Printing results: a readable summary by default, one JSON object with ``--json``."""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import Any

import click

from simplehands._json import to_jsonable

__all__ = ["emit", "json_option", "to_jsonable"]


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
