"""The commands of ``simplehands localize``."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from simplehands.cli.fields import F, field_option
from simplehands.cli.guard import SEED, BoundedInt, FiniteFloat
from simplehands.cli.output import emit, json_option


def _settings_options() -> list[Callable[[F], F]]:
    """The options of the localizer's hyperparameters, from LocalizerSettings' fields."""
    from simplehands.localize.settings import LocalizerSettings as LS

    return [
        # More than 1000 voting neighbours is a typo, not a setting.
        field_option(LS, "n_neighbors", "--neighbors", type=BoundedInt(1, 1000)),
        field_option(LS, "threshold"),
        field_option(LS, "position_tol", unit="m"),
        field_option(LS, "angle_tol", to_cli=math.degrees, unit="deg"),
        field_option(LS, "use_load"),
        field_option(LS, "min_class_size"),
    ]


settings_options = _settings_options()


def _settings(
    neighbors: int,
    threshold: float,
    position_tol: float,
    angle_tol: float,
    min_class_size: int,
    use_load: bool,
) -> Any:
    import math

    from simplehands.localize.localizer import LocalizerSettings

    return LocalizerSettings(
        n_neighbors=neighbors,
        threshold=threshold,
        position_tol=position_tol,
        angle_tol=math.radians(angle_tol),
        min_class_size=min_class_size,
        use_load=use_load,
    )


def _with(options: list[Callable[[F], F]]) -> Callable[[F], F]:
    """One decorator applying ``options`` in order (as if stacked above the function)."""

    def wrap(fn: F) -> F:
        for opt in reversed(options):
            fn = opt(fn)
        return fn

    return wrap


@click.command()
@click.argument("table_dirs", nargs=-1, required=True, type=click.Path(path_type=Path))
@click.option(
    "--out",
    "out_file",
    required=True,
    type=click.Path(path_type=Path),
    help="Model file to write (.npz).",
)
@_with(settings_options)
@json_option
def fit(table_dirs: tuple[Path, ...], out_file: Path, as_json: bool, **settings: Any) -> None:
    """Fit a localizer on the grasp table(s) in TABLE_DIRS and save it to OUT.

    Several tables (measured and simulated, of one hand and object) are merged."""
    from simplehands.cli.guard import writable_file
    from simplehands.localize.from_table import fit_table
    from simplehands.tables.importer import merge_tables
    from simplehands.tables.storage import load

    st = _settings(**settings)  # validated before any work
    writable_file("--out", out_file)
    table, spec = merge_tables([load(d) for d in table_dirs])
    model = fit_table(table, spec, st)
    model.save(out_file)
    result = {
        "model": str(out_file),
        "samples": int(model.features_.shape[0]),
        "pose_classes": model.n_classes,
        "representatives": model.representatives,
    }
    emit(
        result,
        as_json,
        summary=(
            f"fitted on {result['samples']} grasps: {model.n_classes} pose classes; "
            f"saved {out_file}"
        ),
    )


@click.command()
@click.argument("model_file", type=click.Path(path_type=Path))
@click.option(
    "--encoders",
    type=FiniteFloat(unit="rad"),
    multiple=True,
    help="Encoder value of one finger, rad; repeat once a finger: "
    "--encoders 0.9 --encoders 0.8 --encoders 1.0 (or use --batch FILE.csv).",
)
@click.option(
    "--actuator", type=FiniteFloat(unit="rad"), default=None, help="Actuator coordinate, rad."
)
@click.option(
    "--load", type=FiniteFloat(unit="N"), default=None, help="Wrist load after the withdraw, N."
)
@click.option(
    "--batch",
    "batch_file",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="CSV of grasps (enc_1..enc_N[, actuator]): one prediction per row.",
)
@click.option(
    "--out",
    "out_file",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="With --batch: write the predictions as CSV here (else JSON on stdout).",
)
@json_option
def predict(
    model_file: Path,
    encoders: tuple[float, ...],
    actuator: float | None,
    load: float | None,
    batch_file: Path | None,
    out_file: Path | None,
    as_json: bool,
) -> None:
    """Localize one grasp from its encoder values with the model in MODEL_FILE."""
    from simplehands.errors import ParameterError
    from simplehands.localize.from_table import load_model

    if batch_file is not None:
        if encoders:
            raise ParameterError("--encoders", list(encoders), "unset with --batch")
        from simplehands.cli.guard import writable_file
        from simplehands.localize.batch import predict_batch

        if out_file is not None:
            writable_file("--out", out_file)
        result = predict_batch(load_model(model_file), batch_file, out_file)
        emit(
            result,
            as_json,
            summary=f"{result['rows']} predictions"
            + (f" written to {out_file}" if out_file else ""),
        )
        return
    if not encoders:
        raise ParameterError("--encoders", None, "encoder values, or --batch FILE.csv")
    model = load_model(model_file)
    values = list(encoders)
    if model.settings.use_actuator:
        if actuator is None:
            raise ParameterError(
                "--actuator", None, "the actuator coordinate (rad): this model was fitted with it"
            )
        values.append(actuator)
    if model.settings.use_load:
        if load is None:
            raise ParameterError(
                "--load", None, "the wrist load (N): this model was fitted with it"
            )
        values.append(load)
    n_enc = (
        model.n_features
        - (1 if model.settings.use_actuator else 0)
        - (1 if model.settings.use_load else 0)
    )
    if len(encoders) != n_enc:
        raise ParameterError("--encoders", list(encoders), f"{n_enc} values (one per finger)")
    row = model.localize([values]).row(0)
    emit(row, as_json)


@click.command(name="eval")
@click.option("--train", "train_dir", required=True, type=click.Path(path_type=Path))
@click.option("--test", "test_dir", required=True, type=click.Path(path_type=Path))
@_with(settings_options)
@click.option(
    "--noise",
    type=FiniteFloat(0.0, math.pi, unit="rad"),
    default=0.0,
    show_default=True,
    help="Encoder noise std on the test table, rad.",
)
@click.option(
    "--resolution",
    type=FiniteFloat(0.0, math.pi, unit="rad"),
    default=0.0,
    show_default=True,
    help="Encoder quantization step on the test table, rad.",
)
@click.option("--seed", type=SEED, default=0, show_default=True, help="Seed of the noise.")
@click.option(
    "--plot",
    "plot_dir",
    type=click.Path(path_type=Path),
    default=None,
    help="Folder for the evaluation figures.",
)
@click.option(
    "--plot-format",
    type=click.Choice(["png", "pdf", "svg"]),
    default="png",
    show_default=True,
    help="Format of the --plot figures.",
)
@json_option
def eval_(
    train_dir: Path,
    test_dir: Path,
    noise: float,
    resolution: float,
    seed: int,
    plot_dir: Path | None,
    plot_format: str,
    as_json: bool,
    **settings: Any,
) -> None:
    """Fit on TRAIN, score on TEST (tables of different seeds)."""
    import numpy as np

    from simplehands.errors import check_nonnegative
    from simplehands.localize.evaluate import evaluate
    from simplehands.localize.from_table import check_same_hand, fit_table
    from simplehands.tables.storage import load

    check_nonnegative("--noise", noise)
    check_nonnegative("--resolution", resolution)
    st = _settings(**settings)
    if plot_dir is not None:
        from simplehands.cli.guard import writable_dir

        writable_dir("--plot", plot_dir)
    train, spec = load(train_dir)
    test, _ = load(test_dir)
    model = fit_table(train, spec, st)
    check_same_hand(model, test)
    result = evaluate(
        model, test, noise=noise, resolution=resolution, rng=np.random.default_rng(seed)
    )
    if plot_dir is not None:
        from simplehands.plots.localize import plot_evaluation

        result["plots"] = plot_evaluation(result, plot_dir, fmt=plot_format)
    emit(result, as_json, summary=_eval_text(result))


def _eval_text(r: dict[str, Any]) -> str:
    def pct(x: float | None) -> str:
        return "n/a" if x is None else f"{100 * x:.1f}%"

    def num(x: float | None, unit: str) -> str:
        return "n/a" if x is None else f"{x:.2f} {unit}"

    return "\n".join(
        [
            f"test grasps: {r['samples']}  (threshold {r['threshold']:.2f})",
            f"singulation accuracy: {pct(r['singulation_accuracy'])}",
            f"pose-class accuracy (unflagged classes): {pct(r['pose_class_accuracy'])}",
            f"accepted: {pct(r['coverage'])} of grasps, right {pct(r['accept_precision'])}",
            f"pose error p50: {num(r['pose_error_mm_p50'], 'mm')}, "
            f"{num(r['pose_error_deg_p50'], 'deg')}",
            f"confusion (rows true 0/1/2+, columns predicted): {r['confusion']}",
        ]
    )


@click.command()
@click.argument("table_dir", type=click.Path(path_type=Path))
@_with(settings_options)
@json_option
def ambiguity(table_dir: Path, as_json: bool, **settings: Any) -> None:
    """Pose-class pairs of TABLE_DIR that overlap in encoder space, and how much.

    A continuous (kinematic) table without discrete pose classes is clustered in pose
    space first; the overlaps are then those of the pose clusters."""
    from simplehands.localize.ambiguity import class_overlaps, table_overlaps
    from simplehands.localize.from_table import fit_table
    from simplehands.tables.storage import load

    st = _settings(**settings)
    table, spec = load(table_dir)
    model = fit_table(table, spec, st)
    if model.n_classes >= 2:
        pairs = class_overlaps(model)
        result: dict[str, Any] = {
            "pose_classes": model.n_classes,
            "grouping": "pose classes",
            "pairs": pairs,
        }
    else:
        import numpy as np

        from simplehands.localize.features import table_features, table_poses

        ok = np.asarray(table.column("status").to_pylist()) != "diverged"
        table = table.filter(ok)
        poses = table_poses(table)
        poses[np.asarray(table.column("n_held").to_pylist()) != 1] = np.nan
        labels, pairs = table_overlaps(
            table_features(table, use_actuator=False),
            poses,
            n_neighbors=st.n_neighbors,
            share=st.ambiguity_share,
            position_tol=st.position_tol,
            angle_tol=st.angle_tol,
            min_cluster_size=st.min_class_size,
        )
        result = {
            "pose_classes": int(labels.max() + 1),
            "grouping": "pose clusters (continuous table: poses clustered first)",
            "pairs": pairs,
        }
    lines = [f"{result['pose_classes']} {result['grouping']}; overlapping pairs:"]
    lines += [
        f"  {p['classes'][0]} ~ {p['classes'][1]}: overlap {100 * p['overlap']:.1f}%"
        f"{'  FLAGGED' if p['flagged'] else ''} (example sample {p['example']})"
        for p in result["pairs"]
    ] or ["  none"]
    emit(result, as_json, summary="\n".join(lines))
