"""``simplehands demo``: the main job on the default configuration.

The paper's Section 2 figures (about 15 s), then the bin-picking comparison of
Sec. 1.1 — every strategy on the same bins of cylinders — with its HTML report. The
default sizes keep a first run (tables built, on two cores) under five minutes; later
runs reuse the cached tables.
"""

from __future__ import annotations

import os
from pathlib import Path

import click

from simplehands.cli.output import emit, json_option

#: The demo's comparison (small enough for five minutes on two cores).
DEMO_OBJECTS = "cylinder:10"
DEMO_TRIALS = 20
DEMO_ATTEMPTS = 4
DEMO_TABLE_SAMPLES = 300  # one mixed table serves every strategy


@click.command()
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False, path_type=Path),
    default=Path("out"),
    show_default=True,
    help="Folder for the outputs.",
)
@click.option("--workers", type=int, default=2, show_default=True, help="Worker processes.")
@click.option(
    "--cache",
    type=click.Path(file_okay=False, path_type=Path),
    default=None,
    help="Table cache folder (default ~/.cache/simplehands/tables).",
)
@click.option("--no-binpick", is_flag=True, help="Only the Section-2 figures.")
@click.option(
    "--hand",
    "hand_name",
    default="bin",
    show_default=True,
    help="Bin-picking hand: bin, paper-bin, simple or FILE.toml.",
)
@json_option
def demo(
    out_dir: Path,
    workers: int,
    cache: Path | None,
    no_binpick: bool,
    hand_name: str,
    as_json: bool,
) -> None:
    """Reproduce Section 2 into OUT, then compare the bin-picking strategies (OUT/binpick)."""
    if "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY"):
        os.environ["MUJOCO_GL"] = "egl"
    import time

    from simplehands.cli.figures import _summary_text
    from simplehands.errors import ParameterError
    from simplehands.tasks.section2 import reproduce_all

    if workers < 0:
        raise ParameterError("--workers", workers, "an integer >= 0")
    from simplehands.hands.registry import resolve_hand

    resolve_hand(hand_name)  # a bad --hand fails before the figures are made
    t0 = time.perf_counter()
    summary = reproduce_all(out_dir, progress=False if as_json else None)
    text = [_summary_text(summary, out_dir)]
    result: dict[str, object] = {"section2": summary, "section2_seconds": time.perf_counter() - t0}
    if not no_binpick:
        from simplehands.tasks.binpick import CampaignSpec, run_comparison
        from simplehands.tasks.binpick.report import format_table, results_table, write_report
        from simplehands.tasks.binpick.strategy import STRATEGIES

        spec = CampaignSpec(
            hand=hand_name,
            objects=DEMO_OBJECTS,
            trials=DEMO_TRIALS,
            attempts=DEMO_ATTEMPTS,
            table_samples=DEMO_TABLE_SAMPLES,
        )
        t1 = time.perf_counter()
        results = run_comparison(
            spec, STRATEGIES, cache=cache, workers=workers, progress=not as_json
        )
        report = write_report(
            results,
            out_dir / "binpick",
            header=f"simplehands demo: hand {spec.design['name']}, {spec.objects}, "
            f"{spec.trials} trials, budget "
            f"{spec.attempts} attempts, seed {spec.seed}, a training table of "
            f"{spec.table_samples} grasps",
        )
        from simplehands.sim.engine import engine_info

        result["binpick"] = {name: r.summary for name, r in results.items()}
        result["environment"] = engine_info()
        result["binpick_report"] = str(report)
        result["binpick_seconds"] = time.perf_counter() - t1
        text += [
            f"bin picking: {spec.objects}, {spec.trials} trials a strategy, budget "
            f"{spec.attempts} attempts, seed {spec.seed}",
            _hand_note(spec.design["name"]),
            format_table(results_table(results)),
            f"report: {report}",
        ]
    emit(result, as_json, summary="\n".join(text))


def _hand_note(name: str) -> str:
    """Which hand ran, and why the demo's default is not the paper's."""
    if name == "bin":
        return (
            "hand: bin (five fingers, friction 0.7, a wrist-load sensor), not the paper's "
            "three low-friction fingers on encoders only: with that hand (--hand paper-bin) "
            "no design we found captures one part often enough (README, a negative result)"
        )
    return f"hand: {name}"
