"""``simplehands table import FILE.csv``: a measured grasp table (Sec. 3.2)."""

from __future__ import annotations

from pathlib import Path

import click

from simplehands.cli.output import emit, json_option


@click.command(name="import")
@click.argument("csv_file", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--hand", required=True, help="simple, barrett, or a hand .toml file.")
@click.option("--object", "object_", required=True, help="Object name, e.g. mug.")
@click.option("--friction", type=float, default=0.0, show_default=True, help="Friction.")
@click.option(
    "--out", "out_dir", required=True, type=click.Path(path_type=Path), help="Table folder."
)
@json_option
def import_(
    csv_file: Path, hand: str, object_: str, friction: float, out_dir: Path, as_json: bool
) -> None:
    """Validate the measured rows of CSV_FILE and write them as a grasp table (columns
    enc_1..enc_N, optional actuator, n_held, x,y,z,qw,qx,qy,qz and resting_pose)."""
    from simplehands.tables.importer import hand_of, import_measured

    table, spec = import_measured(
        csv_file, out_dir, hand=hand_of(hand), objects=object_, friction=friction
    )
    result = {
        "out_dir": str(out_dir),
        "samples": table.num_rows,
        "provenance": "measured",
        "spec_digest": spec.digest,
    }
    emit(result, as_json, summary=f"table {out_dir}: {table.num_rows} measured grasps")
