"""``simplehands sim ...``: MuJoCo simulation of the simple hand."""

from __future__ import annotations

import click

from simplehands.cli.lazy import LazyGroup

COMMANDS: dict[str, tuple[str, str]] = {
    "grasp": ("simplehands.cli.sim_grasp:grasp", "One blind grasp of a single object."),
    "bin": ("simplehands.cli.sim_grasp:bin_grasp", "One blind grasp in a bin of objects."),
    "export": ("simplehands.cli.sim_grasp:export", "Write the exact MJCF an episode runs."),
    "view": ("simplehands.cli.sim_grasp:view", "Open MuJoCo's interactive viewer."),
}


@click.group(cls=LazyGroup, lazy_commands=COMMANDS)
def sim() -> None:
    """MuJoCo simulation of blind grasps (reach, close, settle, withdraw)."""
