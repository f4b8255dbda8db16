"""``simplehands design search|report``: the hand design study (issue 12)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from simplehands.cli.output import emit, json_option


@click.group()
def design() -> None:
    """Hand design study: multi-objective search over simple hands in the bin."""


@design.command()
@click.option(
    "--out", required=True, type=click.Path(file_okay=False, path_type=Path), help="Study folder."
)
@click.option("--trials", type=int, default=300, show_default=True, help="Complete trials.")
@click.option("--workers", type=int, default=1, show_default=True, help="Local processes.")
@click.option("--scheduler", default=None, help="Address of a Dask scheduler (instead).")
@click.option("--resume", is_flag=True, help="Continue the study in --out.")
@click.option("--seeds", type=int, default=8, show_default=True, help="Bins per strategy.")
@click.option("--objects", default="cylinder:10", show_default=True, help="Parts in the bin.")
@click.option("--scene-friction", type=float, default=None, help="Parts and bin [default 0.1].")
@click.option("--seed", type=int, default=0, show_default=True, help="Sampler seed.")
@json_option
def search(as_json: bool, **kw: Any) -> None:
    """Run (or resume) the study in OUT until TRIALS trials are complete."""
    from simplehands.errors import ParameterError
    from simplehands.tasks.design.study import StudySpec, run_study

    if kw["workers"] is not None and kw["workers"] < 0:
        raise ParameterError("--workers", kw["workers"], "an integer >= 0")
    spec = None
    if not kw["resume"]:
        spec = StudySpec(
            seeds=kw["seeds"],
            objects=kw["objects"],
            scene_friction=kw["scene_friction"],
            sampler_seed=kw["seed"],
        )
    from simplehands.tables.progress import Progress

    bars: list[Progress] = []

    def on_complete(n: int) -> None:
        # The bar starts with the first count, after run_study has checked its input.
        if not bars:
            bars.append(Progress(kw["trials"], "design trials", enabled=False if as_json else None))
        bars[0].update(n - bars[0].done)

    try:
        res = run_study(
            kw["out"],
            trials=kw["trials"],
            spec=spec,
            workers=kw["workers"],
            scheduler=kw["scheduler"],
            resume=kw["resume"],
            on_complete=on_complete,
        )
    finally:
        for bar in bars:
            bar.close()
    emit(res, as_json, summary=f"design study {res['out']}: {res['complete']} complete trials")


@design.command()
@click.argument("out", type=click.Path(file_okay=False, exists=True, path_type=Path))
@json_option
def report(out: Path, as_json: bool) -> None:
    """Write the study's tables, Pareto front, plots and report.html into OUT."""
    from simplehands.tasks.design.results import write_report

    summary = write_report(out)
    best = summary["best_paper_design"]
    line = (
        f"{summary['complete']} trials, {summary['pareto']} on the Pareto front; "
        f"report: {out / 'report.html'}"
    )
    if best:
        line += (
            f"\nbest 3-finger friction<=0.3 design: trial {best['number']} (friction "
            f"{best['friction']:.2f}, P(one) plain {best['p_one_plain']:.2f}, shake+sweep "
            f"{best['p_one_shake_sweep']:.2f}, est. success {best['success_est']:.2f})"
        )
    emit(summary, as_json, summary=line)


@design.command("refine")
@click.argument("out", type=click.Path(file_okay=False, exists=True, path_type=Path))
@click.option("--top", type=int, default=3, show_default=True, help="Designs to re-measure.")
@click.option("--seeds", type=int, default=20, show_default=True, help="Fresh bins a strategy.")
@click.option("--first-seed", type=int, default=1000, show_default=True, help="First fresh bin.")
@click.option("--fingers", type=int, default=3, show_default=True, help="Finger count.")
@click.option("--max-friction", type=float, default=0.3, show_default=True, help="Hand friction.")
@json_option
def refine_cmd(out: Path, as_json: bool, **kw: Any) -> None:
    """Re-measure the study's best designs (FINGERS fingers, friction <= MAX) on fresh bins."""
    from simplehands.errors import ParameterError
    from simplehands.tasks.design.results import refine

    for name in ("top", "seeds"):
        if kw[name] < 1:
            raise ParameterError(f"--{name}", kw[name], "an integer >= 1")
    res = refine(out, **kw)
    lines = [
        f"trial {e['number']}: fresh P(one) plain {e['fresh']['p_one_plain']:.2f}, "
        f"shake+sweep {e['fresh']['p_one_shake_sweep']:.2f}, est. success "
        f"{e['fresh']['success_est']:.2f} (study: {e['study']['success_est']:.2f})"
        for e in res
    ]
    emit({"refined": res}, as_json, summary="\n".join(lines) or "no design fits")


@design.command("generality")
@click.option(
    "--objects",
    "bins",
    multiple=True,
    help="A bin's parts, name:count,... (repeat the option) [default: prism345:8, box:8, "
    "capsule:8 and a mixed bin].",
)
@click.option(
    "--hand",
    "hands",
    multiple=True,
    help="Hand design: a name or FILE.toml (repeat) [default: paper-bin and bin].",
)
@click.option("--train", type=int, default=60, show_default=True, help="Training grasps.")
@click.option("--test", type=int, default=40, show_default=True, help="Held-out grasps.")
@click.option("--seed", type=int, default=1, show_default=True, help="Training table seed.")
@click.option("--workers", type=int, default=1, show_default=True, help="Local processes.")
@click.option(
    "--cache",
    type=click.Path(file_okay=False, path_type=Path),
    default=None,
    help="Table cache folder (default ~/.cache/simplehands/tables).",
)
@json_option
def generality_cmd(bins: tuple[str, ...], hands: tuple[str, ...], as_json: bool, **kw: Any) -> None:
    """Singulation and pose from the encoders only, per bin of parts and hand design."""
    from simplehands.errors import ParameterError
    from simplehands.tasks.design.generality import (
        BINS,
        DESIGNS,
        GeneralitySpec,
        measure_generality,
    )

    if kw["workers"] < 0:
        raise ParameterError("--workers", kw["workers"], "an integer >= 0")
    specs = [
        GeneralitySpec(objects=b, design=h, train=kw["train"], test=kw["test"], seed=kw["seed"])
        for b in bins or BINS
        for h in hands or DESIGNS
    ]  # every spec is checked before the first grasp
    rows = [measure_generality(s, cache=kw["cache"], workers=kw["workers"]) for s in specs]
    emit({"rows": rows}, as_json, summary="\n".join(_generality_line(r) for r in rows))


def _generality_line(r: dict[str, Any]) -> str:
    """One row as text: captured, accepted, right of the accepted, counted right."""

    def frac(c: dict[str, Any]) -> str:
        return f"{c['k']}/{c['n']}"

    return (
        f"{r['objects']} {r['design']}: one part held {frac(r['capture'])}, accepted "
        f"{frac(r['accept'])}, right of accepted {frac(r['right_of_accepted'])}, "
        f"count right {r['singulation_accuracy']:.1%}"
    )
