"""``simplehands demo``: the main job on the default configuration.

Until the bin-picking campaign exists this is the Section-2 reproduction.
"""

from __future__ import annotations

from pathlib import Path

import click

from simplehands.cli.output import json_option


@click.command()
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False, path_type=Path),
    default=Path("out"),
    show_default=True,
    help="Folder for the outputs.",
)
@json_option
@click.pass_context
def demo(ctx: click.Context, out_dir: Path, as_json: bool) -> None:
    """Reproduce the paper's Section 2 into OUT and print the summary."""
    from simplehands.cli.figures import figures

    ctx.invoke(figures, out_dir=out_dir, as_json=as_json)
