"""``simplehands localize clusters TABLE``: unsupervised clusters in sensor space (Fig. 10)."""

from __future__ import annotations

from pathlib import Path

import click

from simplehands.cli.output import emit, json_option


@click.command()
@click.argument("table_dir", type=click.Path(path_type=Path))
@click.option(
    "--min-cluster-size",
    type=int,
    default=None,
    help="HDBSCAN's smallest cluster [default: max(5, 5 % of the grasps)].",
)
@json_option
def clusters(table_dir: Path, min_cluster_size: int | None, as_json: bool) -> None:
    """Cluster TABLE's encoders without labels; name each cluster's resting pose and
    explain each outlier from the simulator's record."""
    import math

    from simplehands.localize.clusters import cluster_table
    from simplehands.tables.storage import load

    table, _ = load(table_dir)
    report = cluster_table(table, min_cluster_size=min_cluster_size)
    lines = [f"{len(report.clusters)} clusters, {len(report.outliers)} outliers"]
    for c in report.clusters:
        lines.append(
            f"  {c.size:4d} grasps  {c.resting_pose:<9} purity {100 * c.purity:5.1f} %"
            f"  spread {math.degrees(c.spread):.2f} deg"
        )
    for o in report.outliers:
        lines.append(f"  outlier {o.sample_id}: {o.reason}")
    emit(report.to_dict(), as_json, summary="\n".join(lines))
