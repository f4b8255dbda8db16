"""The commands of ``simplehands table``."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from simplehands.cli.fields import field_option
from simplehands.cli.guard import FRICTION, WORKERS, FiniteFloat
from simplehands.cli.output import emit, json_option
from simplehands.tables.spec import TableSpec


@click.command()
@click.argument("config", required=False, type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--out",
    "out_dir",
    required=True,
    type=click.Path(path_type=Path),
    help="Table folder (Parquet parts).",
)
@click.option(
    "--workers",
    type=WORKERS,
    default=None,
    help="Local worker processes [default: CPU count]; 0 = in process.",
)
@click.option("--scheduler", default=None, help="Address of an existing Dask scheduler.")
@click.option("--resume", is_flag=True, help="Keep complete parts, build the missing ones.")
@click.option("--object", "object_", default=None, help="Object name (single-object scenes).")
@field_option(TableSpec, "objects", override=True)
@field_option(TableSpec, "scene", override=True)
@field_option(TableSpec, "generator", override=True)
@field_option(TableSpec, "samples", override=True)
@field_option(TableSpec, "seed", override=True)
@field_option(TableSpec, "chunk_size", override=True)
@field_option(TableSpec, "friction", "--scene-friction", "--friction", "friction", override=True)
@click.option(
    "--hand",
    "hand_name",
    default=None,
    help="Hand: simple, bin, paper-bin, FILE.toml, or barrett (the BH8-280 of Sec. 3 on "
    "the table scene; generator barrett-GENERATOR).",
)
@click.option("--hand-friction", type=FRICTION, default=None, help="Hand friction override.")
@click.option(
    "--radius",
    type=FiniteFloat(0.0, 0.5, low_open=True, unit="m"),
    default=None,
    help="Object radius override, m.",
)
@click.option("--design", default=None, help="Hand design: default (Sec. 2) or bin (clutter).")
@click.option("--shake", is_flag=True, help="Shake the bin before each grasp (bin scene).")
@click.option("--sweep", is_flag=True, help="Sweep the bin before each grasp (bin scene).")
@click.option("--quiet", is_flag=True, help="No progress output.")
@json_option
def build(
    config: Path | None,
    out_dir: Path,
    workers: int | None,
    scheduler: str | None,
    resume: bool,
    object_: str | None,
    objects: str | None,
    scene: str | None,
    generator: str | None,
    samples: int | None,
    seed: int | None,
    chunk_size: int | None,
    friction: float | None,
    radius: float | None,
    design: str | None,
    hand_name: str | None,
    hand_friction: float | None,
    shake: bool,
    sweep: bool,
    quiet: bool,
    as_json: bool,
) -> None:
    """Build the grasp table of CONFIG (TOML) and/or the options into OUT."""
    from simplehands.errors import ParameterError
    from simplehands.tables.build import build_table

    if config is not None:
        from simplehands.cli.guard import read_toml

        read_toml("CONFIG", config)  # OSError, non-UTF-8 and bad TOML as one line
    spec = TableSpec.from_toml(config) if config is not None else TableSpec()
    if object_ is not None and objects is not None:
        raise ParameterError("--object", object_, "either --object or --objects, not both")
    overrides = dict(spec.object_overrides)
    if radius is not None:
        overrides["radius"] = radius
    hand, episode, friction, generator, scene = _hand_and_episode(
        spec, design, hand_name, hand_friction, friction, generator, scene
    )
    if shake:
        episode["shake"] = True
    if sweep:
        episode["sweep"] = True
    spec = spec.with_overrides(
        hand=hand,
        episode=episode,
        objects=object_ or objects,
        scene=scene,
        generator=generator,
        samples=samples,
        seed=seed,
        chunk_size=chunk_size,
        friction=friction,
        object_overrides=overrides,
    )
    from simplehands.cli.guard import writable_dir

    _refuse_ignored(spec, shake, sweep, scheduler, workers)
    writable_dir("--out", out_dir.parent)  # its lock and staging folder live there
    report = build_table(
        spec,
        out_dir,
        workers=workers,
        scheduler=scheduler,
        resume=resume,
        progress=not (quiet or as_json),
    )
    emit(report.to_dict() | {"spec_digest": spec.digest}, as_json, summary=_built(report, out_dir))


def _built(report: Any, out_dir: Path) -> str:
    """One line on a finished build."""
    return (
        f"table {out_dir}: {report.samples} samples "
        f"({report.chunks_built} parts built, {report.chunks_kept} kept) "
        f"in {report.seconds:.1f} s; status {report.status_counts}, "
        f"held {dict(sorted(report.held_counts.items()))}"
    )


def _refuse_ignored(
    spec: TableSpec, shake: bool, sweep: bool, scheduler: str | None, workers: int | None
) -> None:
    """Options that would be silently ignored are refused: they say the user meant else."""
    from simplehands.errors import ParameterError

    for flag, given in (("--shake", shake), ("--sweep", sweep)):
        if given and spec.scene != "bin":
            raise ParameterError(flag, True, f"the bin scene (--scene bin), not {spec.scene!r}")
    if scheduler is not None and workers is not None:
        raise ParameterError(
            "--workers", workers, "no --workers with --scheduler (the cluster has its own)"
        )


def _hand_and_episode(
    spec: TableSpec,
    design: str | None,
    hand_name: str | None,
    hand_friction: float | None,
    friction: float | None,
    generator: str | None,
    scene: str | None,
) -> tuple[Any, dict[str, Any], float | None, str | None, str | None]:
    """The table's hand and episode from ``--design`` / ``--hand`` / ``--hand-friction``
    over the config's; with the table friction, generator and scene they imply (a
    design's friction, the Barrett's generators and table scene) where not given."""
    from simplehands.errors import ParameterError

    hand, episode = spec.hand, dict(spec.episode)
    if design is not None:
        from simplehands.tables.designs import design_settings

        hand, design_episode, design_friction = design_settings(design)
        episode = design_episode | episode
        if friction is None:
            friction = design_friction
    from simplehands.cli.sim_barrett import is_barrett

    barrett_hand = is_barrett({"hand_name": hand_name})
    if barrett_hand:
        from dataclasses import replace as _replace

        from simplehands.hands.registry import resolve_hand

        if design is not None:
            raise ParameterError("--design", design, "unset with --hand barrett")
        barrett = resolve_hand(hand_name).hand
        if friction is None:
            friction = barrett.friction  # the table's, as the hand's default
        if hand_friction is not None:
            barrett = _replace(barrett, friction=hand_friction)
        hand = barrett.to_dict()
        generator = "barrett-" + (generator or "dynamic")
        scene = scene or "table"
    elif hand_name is not None:
        from simplehands.hands.registry import resolve_hand

        if design is not None:
            raise ParameterError("--hand", hand_name, "either --hand or --design, not both")
        chosen = resolve_hand(hand_name)
        hand = chosen.hand.to_dict()
        # The design's episode settings where they differ from EpisodeSpec's defaults.
        episode = {
            k: v
            for k, v in chosen.episode_overrides().items()
            if v != {"reach_depth": None, "sweep_grasp_offset": 0.0}[k]
        } | episode
    if hand_friction is not None and not barrett_hand:
        from simplehands.hands import SimpleHandSpec

        hand = SimpleHandSpec.from_dict({**SimpleHandSpec().to_dict(), **hand}).to_dict()
        hand["friction"] = hand_friction
    return hand, episode, friction, generator, scene


@click.command()
@click.argument("table_dir", type=click.Path(path_type=Path))
@json_option
def info(table_dir: Path, as_json: bool) -> None:
    """Summarize the grasp table in TABLE_DIR (counts, spec, pose classes)."""
    from simplehands.localize.table_classes import pose_class_summary
    from simplehands.tables.info import table_info
    from simplehands.tables.storage import load

    summary = table_info(table_dir)
    summary["pose_classes"] = pose_class_summary(*load(table_dir))
    emit(summary, as_json)


@click.command()
@click.argument("table_dir", type=click.Path(path_type=Path))
@click.option(
    "--out",
    "out_file",
    required=True,
    type=click.Path(path_type=Path),
    help="Figure to write: .png, .pdf or .svg.",
)
@click.option(
    "--html",
    "html_file",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Also write an interactive sensor-space page (Plotly, works offline).",
)
def plot(table_dir: Path, out_file: Path, html_file: Path | None) -> None:
    """Scatter the table in encoder space, coloured by final pose class (Fig. 11b);
    a dynamic Barrett table: Fig. 10 (resting poses, outliers, one grasp per cluster)."""
    from simplehands._atomic import check_figure_path
    from simplehands.cli.guard import writable_file
    from simplehands.localize.table_classes import table_classes
    from simplehands.plots.table import plot_table_classes
    from simplehands.tables.storage import load, load_metadata

    check_figure_path(out_file, "--out")
    writable_file("--out", out_file)
    if html_file is not None:
        writable_file("--html", html_file, suffixes=(".html",))
    if load_metadata(table_dir)["spec"].get("generator") == "barrett-dynamic":
        from simplehands.cli.sim_grasp import _prepare_gl

        _prepare_gl()
        from simplehands.tasks.section3 import fig10_file

        fig10_file(table_dir, out_file)
        click.echo(f"wrote {out_file}")
        return

    table, spec = load(table_dir)
    found = table_classes(table, spec)
    title = f"{spec.objects}, {spec.scene} scene, {spec.generator}: {found.n_classes} classes"
    plot_table_classes(found.encoders, found.labels, out_file, before=found.before, title=title)
    click.echo(f"wrote {out_file}")
    if html_file is not None:
        from simplehands.plots.sensor_space import class_names, write_sensor_space_page

        write_sensor_space_page(found.encoders, class_names(found.labels), html_file, title=title)
        click.echo(f"wrote {html_file}")
