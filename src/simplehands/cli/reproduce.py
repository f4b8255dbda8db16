"""``simplehands reproduce``: every figure and number of the paper this project computes."""

from __future__ import annotations

import os
from pathlib import Path

import click

from simplehands.cli.output import emit, json_option


@click.command()
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False, path_type=Path),
    required=True,
    help="Folder for index.html, results.json, section2/ and binpick/.",
)
@click.option(
    "--quick",
    is_flag=True,
    help="A small bin-picking campaign (20 trials, 300-grasp table): minutes, not ~30 min.",
)
@click.option(
    "--workers",
    type=int,
    default=None,
    help="Worker processes for the figures, the training table and the bins "
    "(default: one per CPU; 0: all in this process).",
)
@click.option(
    "--cache", type=click.Path(path_type=Path), default=None, help="Training-table cache folder."
)
@json_option
def reproduce(
    out_dir: Path, quick: bool, workers: int | None, cache: Path | None, as_json: bool
) -> None:
    """Regenerate the paper's Figs. 4-9 and its bin-picking result into OUT/index.html,
    each beside the paper's claim, the command and what departs from the paper."""
    if "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY"):
        os.environ["MUJOCO_GL"] = "egl"
    from simplehands.errors import ParameterError
    from simplehands.tasks.reproduce import reproduce_paper

    if workers is not None and workers < 0:
        raise ParameterError("--workers", workers, "an integer >= 0")
    summary = reproduce_paper(
        out_dir, quick=quick, workers=workers, cache=cache, progress=False if as_json else None
    )
    lines = [
        f"reproduced into {out_dir}/index.html ({'quick' if quick else 'full'}, "
        f"{summary['wall_s']} s)"
    ]
    for name, r in summary["binpick"].items():
        lines.append(f"  {name}: {100 * r['success_per_attempt']:.1f}% per attempt")
    for st in summary["stages"]:
        lines.append(f"  {st['stage']}: {st['wall_s']} s wall, {st['cpu_s']} s CPU")
    emit(summary, as_json, summary="\n".join(lines))
