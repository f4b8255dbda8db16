"""``simplehands binpick``: a bin-picking campaign, or several strategies side by side."""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Any

import click

from simplehands.cli.output import emit, json_option

#: Summary keys that ``--json`` gives for every strategy.
JSON_KEYS = (
    "success_per_attempt",
    "ci95",
    "false_accept_rate",
    "attempts",
    "successes",
    "accepts",
    "trials",
    "trial_success_rate",
    "attempts_per_success",
    "closes",
    "success_per_close",
    "sim_seconds_per_success",
    "outcomes",
    "pose_error_mm_median",
    "pose_error_deg_median",
    "success_by_attempt",
)


@click.command()
@click.option("--objects", default="cylinder:10", show_default=True, help="Parts in the bin.")
@click.option("--strategy", default="shake+sweep", show_default=True, help="Strategy to run.")
@click.option(
    "--compare",
    default=None,
    help="Run several strategies on the same bins: 'all' or e.g. 'plain,shake,sweep'.",
)
@click.option("--trials", type=int, default=50, show_default=True, help="Parts to pick.")
@click.option("--attempts", type=int, default=5, show_default=True, help="Attempt budget a trial.")
@click.option("--seed", type=int, default=1, show_default=True, help="Seed of bins and choices.")
@click.option(
    "--table-samples",
    type=int,
    default=300,
    show_default=True,
    help="Bin grasps in each strategy's training table.",
)
@click.option(
    "--picks-per-bin",
    type=int,
    default=None,
    help="Trials a bin serves before a fresh one (default: half its parts; 0: until empty).",
)
@click.option(
    "--table-kind",
    default="mixed",
    show_default=True,
    help="Training table: 'mixed' (one for every strategy) or 'strategy' (its own).",
)
@click.option(
    "--no-load",
    is_flag=True,
    help="Localize from the encoders and actuator only, not the wrist load.",
)
@click.option("--threshold", type=float, default=0.9, show_default=True, help="Accept threshold.")
@click.option(
    "--hand",
    "hand_name",
    default="bin",
    show_default=True,
    help="Hand design: bin, paper-bin, simple or FILE.toml (spec, episode, sensing).",
)
@click.option(
    "--hand-friction", type=float, default=None, help="Hand friction [default: the design's]."
)
@click.option(
    "--scene-friction",
    "--friction",
    "friction",
    type=float,
    default=None,
    help="Friction of the parts and the bin [default: 0.1].",
)
@click.option("--workers", type=int, default=None, help="Worker processes (default: none).")
@click.option(
    "--cache",
    type=click.Path(file_okay=False, path_type=Path),
    default=None,
    help="Table cache folder (default ~/.cache/simplehands/tables).",
)
@click.option(
    "--report",
    "report_dir",
    type=click.Path(file_okay=False, path_type=Path),
    default=None,
    help="Write report.html, results.json and trial.mp4 into this folder.",
)
@click.option("--no-video", is_flag=True, help="Leave the trial video out of the report.")
@json_option
def binpick(as_json: bool, **kw: Any) -> None:
    """Pick parts blindly from a bin: reach, grasp, withdraw, classify, retry (Sec. 1.1)."""
    if "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY"):
        os.environ["MUJOCO_GL"] = "egl"
    from dataclasses import replace

    from simplehands.errors import ParameterError
    from simplehands.tasks.binpick import CampaignSpec, run_comparison
    from simplehands.tasks.binpick_strategy import check_strategy, parse_compare

    # Validate everything before any work.
    strategies = (
        parse_compare(kw["compare"])
        if kw["compare"] is not None
        else (check_strategy(kw["strategy"]),)
    )
    if kw["workers"] is not None and kw["workers"] < 0:
        raise ParameterError("--workers", kw["workers"], "an integer >= 0")
    report = kw["report_dir"]
    if report is not None and report.exists() and not report.is_dir():
        raise ParameterError("--report", str(report), "a folder")
    from simplehands.hands.registry import resolve_hand

    design = resolve_hand(kw["hand_name"])
    if kw["hand_friction"] is not None:
        design = design.with_hand(friction=kw["hand_friction"])
    spec = CampaignSpec(
        hand=design,
        objects=kw["objects"],
        strategy=strategies[0],
        trials=kw["trials"],
        attempts=kw["attempts"],
        seed=kw["seed"],
        table_samples=kw["table_samples"],
        threshold=kw["threshold"],
        friction=kw["friction"],
        picks_per_bin=kw["picks_per_bin"],
        table_kind=kw["table_kind"],
        use_load=False if kw["no_load"] else None,
    )
    results = run_comparison(
        replace(spec), strategies, cache=kw["cache"], workers=kw["workers"], progress=not as_json
    )
    interrupted = any(r.interrupted for r in results.values())
    result = _result(results, kw["compare"] is not None)
    saved = _save(results, report, interrupted, video=not kw["no_video"])
    if saved is not None:
        result["saved"] = str(saved)
    emit(result, as_json, summary=_summary(results, spec, saved, interrupted))
    if interrupted:
        sys.exit(130)


def _result(results: dict[str, Any], compare: bool) -> dict[str, Any]:
    def one(res: Any) -> dict[str, Any]:
        return {k: res.summary[k] for k in JSON_KEYS} | {
            "table": res.table,
            "interrupted": res.interrupted,
        }

    first = next(iter(results.values()))
    common = {"spec": first.spec.to_dict()}
    if compare:
        return common | {"strategies": {name: one(r) for name, r in results.items()}}
    return common | {"strategy": first.spec.strategy} | one(first)


def _save(
    results: dict[str, Any], report: Path | None, interrupted: bool, *, video: bool
) -> Path | None:
    """Write the report where asked; after Ctrl-C without ``--report``, results.json here."""
    from simplehands.tasks.binpick_report import write_report

    if report is not None:
        return write_report(results, report, video=video and not interrupted)
    if interrupted:
        from simplehands.tasks.binpick_report import write_results

        return write_results(results, Path("binpick-partial"))
    return None


def _summary(results: dict[str, Any], spec: Any, saved: Path | None, interrupted: bool) -> str:
    from simplehands.tasks.binpick_report import format_table, results_table

    first = next(iter(results.values()))
    lines = [
        f"bin picking: hand {spec.design['name']} ({spec.design['hand']['n_fingers']} fingers,"
        f" friction {spec.design['hand']['friction']:g}, "
        f"{'wrist load' if spec.use_load else 'encoders only'}), "
        f"{spec.objects}, {spec.trials} trials, budget {spec.attempts} "
        f"attempts, seed {spec.seed}; table {first.table['samples']} grasps "
        f"({first.table['pose_classes']} pose classes)",
        format_table(results_table(results)),
    ]
    if interrupted:
        lines.append("interrupted: the results so far")
    if saved is not None:
        lines.append(f"saved: {saved}")
    return "\n".join(lines)
