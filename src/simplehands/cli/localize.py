"""``simplehands localize ...``: singulation and pose from finger encoders."""

from __future__ import annotations

import click

from simplehands.cli.lazy import LazyGroup

COMMANDS: dict[str, tuple[str, str]] = {
    "fit": ("simplehands.cli.localize_cmds:fit", "Fit a localizer on a grasp table."),
    "predict": ("simplehands.cli.localize_cmds:predict", "Localize one grasp's encoders."),
    "eval": ("simplehands.cli.localize_cmds:eval_", "Score a localizer on a held-out table."),
    "clusters": (
        "simplehands.cli.localize_clusters:clusters",
        "Unsupervised clusters in sensor space and their outliers (Fig. 10).",
    ),
    "ambiguity": (
        "simplehands.cli.localize_cmds:ambiguity",
        "Pose classes that overlap in encoder space (Fig. 12).",
    ),
}


@click.group(cls=LazyGroup, lazy_commands=COMMANDS)
def localize() -> None:
    """Tell from the finger encoders whether one object is held, and in which pose."""
