"""``simplehands figures``: the paper's Figs. 4-9 as PNG, PDF or SVG files and ``summary.json``."""

from __future__ import annotations

from pathlib import Path

import click

from simplehands.cli.output import emit, json_option


@click.command()
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False, path_type=Path),
    required=True,
    help="Folder for the figures and summary.json.",
)
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["png", "pdf", "svg"]),
    default="png",
    show_default=True,
    help="Format of the figures.",
)
@json_option
def figures(out_dir: Path, fmt: str, as_json: bool) -> None:
    """Write the paper's Figs. 4-9 and the numbers behind them into OUT."""
    from simplehands.tasks.section2 import reproduce_all

    summary = reproduce_all(out_dir, fmt=fmt, progress=False if as_json else None)
    emit(summary, as_json, summary=_summary_text(summary, out_dir))


def _summary_text(summary: dict[str, object], out_dir: Path) -> str:
    import json

    from simplehands.cli.output import to_jsonable

    lines = [f"Section 2 reproduced into {out_dir}/ (figures + summary.json)"]
    for key, value in summary.items():
        text = json.dumps(to_jsonable(value))
        lines.append(f"  {key}: {text if len(text) < 300 else text[:297] + '...'}")
    return "\n".join(lines)
