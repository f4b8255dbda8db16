"""``simplehands table ...``: grasp tables (build, inspect, plot)."""

from __future__ import annotations

import click

from simplehands.cli.lazy import LazyGroup

COMMANDS: dict[str, tuple[str, str]] = {
    "build": ("simplehands.cli.table_cmds:build", "Build a grasp table (Parquet, Dask)."),
    "info": ("simplehands.cli.table_cmds:info", "Summarize a grasp table."),
    "plot": ("simplehands.cli.table_cmds:plot", "Plot a table in encoder space (Fig. 11)."),
    "import": ("simplehands.cli.table_import:import_", "A measured grasp table from a CSV file."),
}


@click.group(cls=LazyGroup, lazy_commands=COMMANDS)
def table() -> None:
    """Grasp tables: samples of the map from grasp inputs to outcomes (Sec. 3.1)."""
