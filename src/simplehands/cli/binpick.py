"""``simplehands binpick``: a bin-picking campaign, or several strategies side by side."""

from __future__ import annotations

import contextlib
import os
import sys
from pathlib import Path
from typing import Any

import click

from simplehands.cli.guard import FRICTION, SEED, WORKERS, BoundedInt, FiniteFloat
from simplehands.cli.output import emit, json_option

#: Summary keys that ``--json`` gives for every strategy.
JSON_KEYS = (
    "success_per_attempt",
    "ci95",
    "ci95_by_trial",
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
@click.option(
    "--trials", type=BoundedInt(1, 10**6), default=50, show_default=True, help="Parts to pick."
)
@click.option(
    "--attempts",
    type=BoundedInt(1, 1000),
    default=5,
    show_default=True,
    help="Attempt budget a trial.",
)
@click.option("--seed", type=SEED, default=1, show_default=True, help="Seed of bins and choices.")
@click.option(
    "--table-samples",
    type=BoundedInt(10, 10**7),
    default=300,
    show_default=True,
    help="Bin grasps in each strategy's training table.",
)
@click.option(
    "--picks-per-bin",
    type=BoundedInt(0, 10**4),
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
@click.option(
    "--threshold",
    type=FiniteFloat(0.0, 1.0),
    default=0.9,
    show_default=True,
    help="Accept threshold.",
)
@click.option(
    "--hand",
    "hand_name",
    default="bin",
    show_default=True,
    help="Hand design: bin, paper-bin, simple or FILE.toml (spec, episode, sensing).",
)
@click.option(
    "--hand-friction", type=FRICTION, default=None, help="Hand friction [default: the design's]."
)
@click.option(
    "--scene-friction",
    "--friction",
    "friction",
    type=FRICTION,
    default=None,
    help="Friction of the parts and the bin [default: 0.1].",
)
@click.option("--workers", type=WORKERS, default=None, help="Worker processes (default: none).")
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
    help="Write report.html (results, every parameter, every finger, interactive "
    "sensor-space plots), results.json and trial.mp4 into this folder.",
)
@click.option("--no-video", is_flag=True, help="Leave the trial video out of the report.")
@click.option(
    "--video-trial",
    type=BoundedInt(0, 10**6),
    default=None,
    help="Trial (0-based) the report's video shows [default: the first detected failure "
    "(a rejected grasp that held 0 or 2+ parts) and its retry].",
)
@click.option(
    "--resume",
    is_flag=True,
    help="Finish an interrupted campaign from the journal in the report folder.",
)
@json_option
def binpick(as_json: bool, **kw: Any) -> None:
    """Pick parts blindly from a bin: reach, grasp, withdraw, classify, retry (Sec. 1.1)."""
    if "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY"):
        os.environ["MUJOCO_GL"] = "egl"

    from simplehands.cli.guard import is_table_dir, writable_dir
    from simplehands.errors import ParameterError
    from simplehands.tables.storage import exclusive_out_dir
    from simplehands.tasks.binpick import CampaignSpec
    from simplehands.tasks.binpick.report import check_report_dir
    from simplehands.tasks.binpick.strategy import check_strategy, parse_compare

    # Validate everything before any work.
    strategies = (
        parse_compare(kw["compare"])
        if kw["compare"] is not None
        else (check_strategy(kw["strategy"]),)
    )
    if kw["workers"] is not None and kw["workers"] < 0:
        raise ParameterError("--workers", kw["workers"], "an integer >= 0")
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
    _check_video(kw, spec.trials)
    # Every destination, before the first grasp: a campaign is never lost at the end.
    report = kw["report_dir"]
    folder, name = (report, "--report") if report is not None else (PARTIAL, "partial results")
    check_report_dir(name, folder)
    if kw["cache"] is not None:
        if is_table_dir(kw["cache"]):
            raise ParameterError("--cache", str(kw["cache"]), "a cache folder, not a table")
        writable_dir("--cache", kw["cache"])
    created = not folder.exists()
    writable_dir(name, folder)
    # One campaign per report folder: two would append to one journal.
    try:
        with exclusive_out_dir(folder, option=name, who="campaign", tidy=report is None):
            _campaign(kw, as_json, spec, strategies, folder, name, report, created)
    finally:
        _tidy(folder, created)  # only if empty: a journal or results are never removed


def _campaign(
    kw: dict[str, Any],
    as_json: bool,
    spec: Any,
    strategies: tuple[str, ...],
    folder: Path,
    name: str,
    report: Path | None,
    created: bool,
) -> None:
    """Run the campaign journaling into ``folder``, save it, say how it ended."""
    from dataclasses import replace

    from simplehands.errors import SimpleHandsError
    from simplehands.tasks.binpick import run_comparison
    from simplehands.tasks.binpick.journal import Journal, stop_on_signals

    journal = Journal(
        folder,
        {"spec": spec.to_dict(), "strategies": list(strategies)},
        resume=kw["resume"],
    )
    with stop_on_signals() as signals:
        try:
            results = run_comparison(
                replace(spec),
                strategies,
                cache=kw["cache"],
                workers=kw["workers"],
                progress=not as_json,
                journal=journal,
            )
        except KeyboardInterrupt:
            # Stopped before any trial (building or fitting the table): nothing to save.
            journal.close()
            _tidy(folder, created)
            code = 128 + (signals[0] if signals else 2)
            click.echo(
                "simplehands: interrupted before the first trial; no attempt was made "
                "(the table build resumes where it stopped when run again)",
                err=True,
            )
            sys.exit(code)
        interrupted = any(r.interrupted for r in results.values())
        result = _result(results, kw["compare"] is not None)
        journal.close()
        try:
            saved = _save(
                results,
                folder,
                report is not None,
                interrupted,
                video=not kw["no_video"],
                video_trial=kw["video_trial"],
            )
        except OSError as exc:
            raise SimpleHandsError(
                f"{name}={str(folder)!r}: the report could not be written ({exc.strerror}); "
                f"every attempt record is in {journal.path}"
            ) from None
        if not interrupted:
            journal.remove()
            _tidy(folder, created)
        if saved is not None and (report is not None or interrupted):
            result["saved"] = str(saved)
        emit(result, as_json, summary=_summary(results, spec, saved, interrupted))
    if interrupted:
        n = sum(len(r.records) for r in results.values())
        trials = sum(int(r.summary["trials"]) for r in results.values())
        code = 128 + (signals[0] if signals else 2)
        click.echo(
            f"simplehands: interrupted: {n} attempt records ({trials} trials) saved in "
            f"{folder / 'results.json'} and {journal.path}; run the same command with "
            "--resume to finish the campaign",
            err=True,
        )
        sys.exit(code)


#: Where a campaign without ``--report`` keeps its journal (and, if interrupted, the
#: results so far).
PARTIAL = Path("binpick-partial")


def _tidy(folder: Path, created: bool) -> None:
    """Remove the journal folder if this run created it and left nothing in it."""
    if created:
        with contextlib.suppress(OSError):
            folder.rmdir()


def _result(results: dict[str, Any], compare: bool) -> dict[str, Any]:
    def one(res: Any) -> dict[str, Any]:
        return {k: res.summary[k] for k in JSON_KEYS} | {
            "table": res.table,
            "interrupted": res.interrupted,
        }

    from simplehands.sim.engine import engine_info

    first = next(iter(results.values()))
    common = {"spec": first.spec.to_dict(), "environment": engine_info()}
    if compare:
        return common | {"strategies": {name: one(r) for name, r in results.items()}}
    return common | {"strategy": first.spec.strategy} | one(first)


def _check_video(kw: dict[str, Any], trials: int) -> None:
    """``--video-trial`` names a trial of the campaign, for a report with its video."""
    from simplehands.errors import ParameterError
    from simplehands.tasks.binpick.video import check_video_trial

    n = kw["video_trial"]
    if n is None:
        return
    if kw["report_dir"] is None or kw["no_video"]:
        raise ParameterError("--video-trial", n, "a trial of a --report with its video")
    check_video_trial(n, trials)


def _save(
    results: dict[str, Any],
    folder: Path,
    report: bool,
    interrupted: bool,
    *,
    video: bool,
    video_trial: int | None = None,
) -> Path | None:
    """Write the report where asked; after an interrupt without ``--report``, results.json.

    Returns the file written (``None`` when there was nothing to write).
    """
    from simplehands.tasks.binpick.report import write_report, write_results

    if report:
        return write_report(
            results, folder, video=video and not interrupted, video_trial=video_trial
        )
    if interrupted:
        return write_results(results, folder)
    return None


def _summary(results: dict[str, Any], spec: Any, saved: Path | None, interrupted: bool) -> str:
    from simplehands.tasks.binpick.report import format_table, results_table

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
