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
@click.option(
    "--section",
    type=click.Choice(["2", "3"]),
    default="2",
    show_default=True,
    help="2: Figs. 4-9 (analysis); 3: Figs. 10-12 (Barrett hand and mug, simulated tables).",
)
@click.option(
    "--samples",
    type=int,
    default=60,
    show_default=True,
    help="Section 3: grasps in each table.",
)
@click.option(
    "--workers",
    type=int,
    default=None,
    help="Section 2: worker processes for its four parts (default: one per CPU; 0: none).",
)
@json_option
def figures(
    out_dir: Path, fmt: str, section: str, samples: int, workers: int | None, as_json: bool
) -> None:
    """Write the paper's Figs. 4-9 (or, with --section 3, Figs. 10-12) and the numbers
    behind them into OUT."""
    if section == "3":
        from simplehands.cli.sim_grasp import _prepare_gl
        from simplehands.errors import check_int_range

        check_int_range("--samples", samples, 10)
        _prepare_gl()
        from simplehands.tasks.section3 import reproduce

        summary = reproduce(out_dir, samples=samples)
        emit(summary, as_json, summary=_summary_text(summary, out_dir, "Section 3"))
        return
    from simplehands.tasks.section2 import reproduce_all

    summary = reproduce_all(out_dir, fmt=fmt, progress=False if as_json else None, workers=workers)
    emit(summary, as_json, summary=_summary_text(summary, out_dir))


def _summary_text(summary: dict[str, object], out_dir: Path, name: str = "Section 2") -> str:
    import json

    from simplehands.cli.output import to_jsonable

    lines = [f"{name} reproduced into {out_dir}/ (figures + the JSON of the numbers)"]
    for key, value in summary.items():
        text = json.dumps(to_jsonable(value))
        lines.append(f"  {key}: {text if len(text) < 300 else text[:297] + '...'}")
    return "\n".join(lines)
