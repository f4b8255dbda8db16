"""``simplehands reproduce``: the paper's figures and numbers regenerated into one page.

Every item of the paper this project computes is run again, and ``index.html`` puts the
paper's claim, what we measured now, the command that measures it alone, and where we
depart from the paper side by side:

- Figs. 4-9 (Section 2), through :func:`simplehands.tasks.section2.reproduce_all`;
- the bin-picking experiment of Sec. 1.1 (Figs. 2-3 and the "close to 50%" claim):
  the paper's four strategies on the same bins, through
  :func:`simplehands.tasks.binpick.run_campaign`, with its report;
- Figs. 10-12 (Section 3: the Barrett hand and the mug, in simulation), through
  :func:`simplehands.tasks.section3.reproduce`.

``quick`` uses a small campaign (20 trials a strategy, a 300-grasp training table),
which takes minutes; without it the campaign is the measured one of the bin-picking
guide (200 trials, a 4800-grasp table: about half an hour on 2 cores). Fig. 1 (a
photograph) is not reproduced; the page says why.
"""

from __future__ import annotations

import html
import json
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from simplehands._atomic import write_text_atomic
from simplehands._json import to_jsonable


@dataclass(frozen=True, slots=True)
class Item:
    """One row of the page: what the paper claims and how we measure it."""

    name: str
    claim: str
    command: str
    departure: str
    figures: tuple[str, ...] = ()


#: Section 2, in the paper's words (quotes from the paper's text and captions).
SECTION2: dict[str, Item] = {
    "disk": Item(
        "Fig. 4: a disk between compliant point fingers",
        "Two fingers: 'the potential function is a saddle and the grasp is unstable'; "
        "four fingers: 'a constant potential function' (metastable).",
        "simplehands stability disk --fingers 2; simplehands stability disk --fingers 4",
        "None: the analytic model of the paper, checked against closed forms.",
        ("fig4",),
    ),
    "sphere": Item(
        "Figs. 5-7: a sphere on the palm between three line fingers",
        "With large offsets 'the two eigenvalues are equal, and are negative for small "
        "spheres, and positive for large spheres'; the medium sphere (the crossover) is "
        "'unstable, although it is stabilized with small offsets'.",
        "simplehands stability sphere-sweep --plot fig5.png; simplehands stability basin",
        "The paper gives no crossover ratio; ours is computed (r/R at the sign change).",
        ("fig5", "fig6", "fig7"),
    ),
    "four_spring": Item(
        "Fig. 8: the sphere in the four-spring hand",
        "'Fig. 8 plots the potential surface and several contours, for the medium "
        "sphere, where the finger springs are ten times stiffer than the motor spring' "
        "(stiffness 10 and 1, radius one); the paper states no stability result for it.",
        "simplehands stability four-spring --radius 1",
        "None in the model; the contact subsets are enumerated as the paper does.",
        ("fig8",),
    ),
    "prism": Item(
        "Fig. 9 and Sec. 2.3: the 3-4-5 prism",
        "'Three closed contours enclosing isolated potential wells corresponding to "
        "three stable grasps obtained with the prism flat against the palm'; 'at least "
        "three more' flipped over.",
        "simplehands stability prism; simplehands stability nonisolated",
        "None in the model; we also trace a non-isolated path of equilibria (a sliding "
        "rectangle prism), which the paper mentions but does not draw.",
        ("fig9", "fig9_well", "nonisolated"),
    ),
}

BINPICK = Item(
    "Sec. 1.1, Figs. 2-3: blind bin picking",
    "'Shaking the bin, and sweeping the bin with the fingers ... Both behaviors improved "
    "performance, and the two behaviors together brought the success rate close to 50%.'",
    "simplehands binpick --objects cylinder:10 --compare plain,shake,sweep,shake+sweep",
    "Our bin hand has five fingers and a light wrist (the bin design, tuned for capture "
    "in clutter), not the paper's three: the paper does not give its hand's dimensions, "
    "and the three-finger default hand rarely captures a cylinder lying in the bin "
    "(docs/derivations/capture.md). Success is one part held and accepted by the "
    "localizer, per attempt.",
)

#: Section 3, in the paper's words; the tables are simulated (the paper's were measured).
SECTION3: dict[str, Item] = {
    "fig10": Item(
        "Fig. 10: a grasp table of the Barrett hand and a mug",
        "'Three clusters appear in the sensor space ... red points for the upright mug, "
        "green points for the inverted mug, and blue points for the mug on its side'; "
        "outliers where 'one finger landed on the handle' or 'capture failed'.",
        "simplehands table build --hand barrett --object mug --samples 60 --out dyn; "
        "simplehands localize clusters dyn",
        "The table is simulated (a dynamic MuJoCo grasp of a generated BH8-280 and a "
        "parametric mug), not measured; clusters are found without labels (HDBSCAN).",
        ("fig10",),
    ),
    "fig11": Item(
        "Fig. 11: kinematic table and minimum-energy refinement",
        "'(b) kinematic grasp table clustered in sensor space, (c) clusters shrink and "
        "collapse after minimum energy refinement'.",
        "simplehands table build --hand barrett --object mug --generator kinematic "
        "--out kin; ... --generator refine --out ref",
        "The refinement energy is ours (docs/derivations/barrett-refine.md): the paper "
        "does not define it.",
        ("fig11",),
    ),
    "fig12": Item(
        "Fig. 12: pose ambiguity and the predicted pose",
        "'significant pose ambiguity with the kinematic grasp table ... With refinement, "
        "some of the unstable grasps were filtered out, resulting in fairly accurate "
        "pose estimation'.",
        "simplehands figures --section 3 --samples 60 --out s3",
        "Dynamic simulation stands in for the paper's real-world experiment.",
        ("fig12",),
    ),
}

NOT_REPRODUCED = (("Fig. 1", "a photograph of the pickup tool: nothing to compute."),)

#: Grasps in each Section 3 table (dynamic, kinematic, refined): quick and full.
SECTION3_SAMPLES = {True: 60, False: 200}

#: Campaign settings: quick (minutes on 2 cores) and full (the guide's measurement).
CAMPAIGN = {
    True: {"trials": 20, "attempts": 4, "table_samples": 300, "seed": 1},
    False: {"trials": 200, "attempts": 5, "table_samples": 4800, "seed": 2},
}
PAPER_STRATEGIES = ("plain", "shake", "sweep", "shake+sweep")


class StageClock:
    """Wall and CPU time of each stage of a run, CPU time of its worker processes included.

    CPU time is this process's (:func:`time.process_time`) plus that of the child
    processes that ended during the stage (``RUSAGE_CHILDREN``): every pool a stage
    starts is shut down, its workers reaped, before the stage ends.
    """

    def __init__(self) -> None:
        self.stages: list[dict[str, Any]] = []

    @staticmethod
    def _cpu() -> float:
        import resource

        child = resource.getrusage(resource.RUSAGE_CHILDREN)
        return time.process_time() + child.ru_utime + child.ru_stime

    @contextmanager
    def stage(self, name: str) -> Iterator[dict[str, Any]]:
        """Time the block as stage ``name``; the yielded dict may be renamed or annotated."""
        row: dict[str, Any] = {"stage": name}
        t0, c0 = time.perf_counter(), self._cpu()
        try:
            yield row
        finally:
            row["wall_s"] = round(time.perf_counter() - t0, 1)
            row["cpu_s"] = round(self._cpu() - c0, 1)
            self.stages.append(row)


def reproduce_paper(
    out_dir: str | Path,
    *,
    quick: bool,
    workers: int | None = None,
    cache: str | Path | None = None,
    progress: bool | None = None,
    campaign: dict[str, Any] | None = None,
    section3_samples: int | None = None,
) -> dict[str, Any]:
    """Regenerate the paper's figures and numbers into ``out_dir`` with ``index.html``.

    Parameters
    ----------
    out_dir : path
        Folder for ``section2/``, ``binpick/``, ``results.json`` and ``index.html``.
    quick : bool
        The small campaign (:data:`CAMPAIGN`), minutes instead of half an hour.
    workers : int, optional
        Worker processes for the Section 2 parts, the training table and the bins
        (``None``: one per CPU; 0: everything in this process). The jobs are pure
        functions of their seeds, so this changes no result, only the time.
    cache : path, optional
        Training-table cache (default ``~/.cache/simplehands/tables``).
    progress : bool, optional
        Progress bars (``None``: on unless ``simplehands -q``).
    campaign : dict, optional
        Overrides of the campaign settings (``trials``, ``attempts``,
        ``table_samples``, ``seed``, ``objects``), for tests.
    section3_samples : int, optional
        Grasps in each Section 3 table (default :data:`SECTION3_SAMPLES`).

    Returns
    -------
    dict
        ``section2`` (the numbers behind Figs. 4-9), ``section3`` (Figs. 10-12),
        ``binpick`` (per strategy:
        success per attempt and its 95 % interval), ``stages`` (wall and CPU seconds
        of each stage), ``quick``, ``campaign``.
    """
    from simplehands.tables.executor import cpu_count
    from simplehands.tasks.binpick import CampaignSpec
    from simplehands.tasks.section2 import reproduce_all
    from simplehands.tasks.section3 import reproduce as reproduce_section3

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    n = cpu_count() if workers is None else workers
    clock = StageClock()
    t0 = time.perf_counter()
    with clock.stage("Section 2: Figs. 4-9"):
        section2 = reproduce_all(out / "section2", progress=progress, workers=n)
    s3_samples = SECTION3_SAMPLES[quick] if section3_samples is None else section3_samples
    with clock.stage(f"Section 3: Figs. 10-12 ({s3_samples} grasps a table)"):
        section3 = reproduce_section3(out / "section3", samples=s3_samples, workers=n)
    settings = {"objects": "cylinder:10", **CAMPAIGN[quick], **(campaign or {})}
    results = _campaigns(CampaignSpec(**settings), clock, cache, n, progress)
    with clock.stage("bin-picking report and sensor space"):
        sensor = _report(results, out, settings)
    summary: dict[str, Any] = {
        "quick": quick,
        "campaign": settings,
        "workers": n,
        "section2": section2,
        "section3": section3,
        "binpick": {name: _numbers_of(res) for name, res in results.items()},
        "stages": clock.stages,
        "wall_s": round(time.perf_counter() - t0, 1),
    }
    write_text_atomic(
        out / "results.json", json.dumps(to_jsonable(summary), indent=2, allow_nan=False) + "\n"
    )
    write_text_atomic(out / "index.html", page(summary, out, sensor))
    return summary


def _campaigns(
    spec: Any, clock: StageClock, cache: str | Path | None, workers: int, progress: bool | None
) -> dict[str, Any]:
    """The paper's four strategies on the same bins, one timed stage each.

    The training table is shared (``table_kind="mixed"``): the first campaign builds
    it (its stage says so), the others load it from the cache.
    """
    from dataclasses import replace

    from simplehands.tasks.binpick import run_campaign

    results: dict[str, Any] = {}
    for s in PAPER_STRATEGIES:
        with clock.stage(f"bin picking: {s}") as row:
            res = run_campaign(
                replace(spec, strategy=s), cache=cache, workers=workers, progress=progress
            )
            if res.table.get("built_now"):
                row["stage"] += f" (and its {spec.table_samples}-grasp training table)"
        results[s] = res
        if res.interrupted:
            break
    return results


def _report(results: dict[str, Any], out: Path, settings: dict[str, Any]) -> str:
    """Write the campaigns' report; return the sensor-space plot of their attempts."""
    import numpy as np

    from simplehands.plots.sensor_space import sensor_space_html
    from simplehands.tasks.binpick.report import write_report

    write_report(
        results,
        out / "binpick",
        video=False,
        header=f"simplehands reproduce: {settings['objects']}, {settings['trials']} trials a "
        f"strategy, {settings['attempts']} attempts, seed {settings['seed']}, a "
        f"{settings['table_samples']}-grasp table",
    )
    recs = [
        (name, r)
        for name, res in results.items()
        for r in res.records
        if r["outcome"] != "diverged"
    ]
    if not recs:
        return "<p>No attempt to plot.</p>"
    enc = np.array([r["encoders"] for _, r in recs], dtype=float).reshape(len(recs), -1)
    groups = np.array([str(r["outcome"]) for _, r in recs], dtype=str)
    return sensor_space_html(
        enc, groups, title=f"{len(recs)} attempts of the four strategies, by outcome"
    )


def _numbers_of(res: Any) -> dict[str, Any]:
    keys = ("success_per_attempt", "ci95", "attempts", "false_accept_rate")
    return {k: res.summary[k] for k in keys}


def _row(item: Item, measured: str, images: list[str]) -> str:
    imgs = "".join(
        f"<a href='{html.escape(p)}'><img src='{html.escape(p)}' alt='{html.escape(p)}'/></a>"
        for p in images
    )
    return (
        f"<tr><td>{html.escape(item.name)}</td><td>{html.escape(item.claim)}</td>"
        f"<td>{measured}{imgs}</td><td><code>{html.escape(item.command)}</code></td>"
        f"<td>{html.escape(item.departure)}</td></tr>"
    )


def _numbers(part: Any) -> str:
    text = json.dumps(to_jsonable(part), indent=1)
    if len(text) > 1500:
        text = text[:1500] + "\n..."
    return f"<pre>{html.escape(text)}</pre>"


def _stages(summary: dict[str, Any]) -> str:
    rows = "".join(
        f"<tr><td>{html.escape(st['stage'])}</td><td>{st['wall_s']}</td><td>{st['cpu_s']}</td></tr>"
        for st in summary["stages"]
    )
    return (
        f"<h2>Where the time went</h2><p>{summary['workers']} worker process(es). CPU time "
        "counts the workers' too: with the cores to itself a stage's CPU time can reach "
        "the wall time times the workers; far below the wall time, the machine was busy "
        "with other work.</p>"
        "<table><tr><th>stage</th><th>wall (s)</th><th>CPU (s)</th></tr>"
        f"{rows}<tr><td><b>total</b></td><td>{summary['wall_s']}</td>"
        f"<td>{round(sum(st['cpu_s'] for st in summary['stages']), 1)}</td></tr></table>"
    )


def page(summary: dict[str, Any], out: Path, sensor: str = "") -> str:
    """The HTML page: one row per item, claim beside measurement beside command.

    ``sensor`` is an HTML fragment (the interactive sensor-space plot) for its section.
    """
    rows = []
    for key, item in SECTION2.items():
        images = [
            f"section2/{f}.png" for f in item.figures if (out / "section2" / f"{f}.png").exists()
        ]
        rows.append(_row(item, _numbers(summary["section2"].get(key, {})), images))
    lines = [
        f"{html.escape(name)}: {100 * r['success_per_attempt']:.1f}% "
        f"[{100 * r['ci95'][0]:.1f}%, {100 * r['ci95'][1]:.1f}%] over {r['attempts']} attempts"
        for name, r in summary["binpick"].items()
    ]
    settings = html.escape(json.dumps(summary["campaign"]))
    measured = (
        "<p>" + "<br/>".join(lines) + f"</p><p>settings: {settings}; "
        "<a href='binpick/report.html'>the campaign's report</a></p>"
    )
    rows.append(_row(BINPICK, measured, []))
    for key, item in SECTION3.items():
        images = [
            f"section3/{f}.png" for f in item.figures if (out / "section3" / f"{f}.png").exists()
        ]
        rows.append(_row(item, _numbers(summary.get("section3", {}).get(key, {})), images))
    missing = "".join(
        f"<li><b>{html.escape(f)}</b>: {html.escape(why)}</li>" for f, why in NOT_REPRODUCED
    )
    mode = "quick (small campaign)" if summary["quick"] else "full"
    return (
        "<!doctype html><html><head><meta charset='utf-8'/>"
        "<title>simplehands: the paper reproduced</title><style>"
        "body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
        "td,th{border:1px solid #ccc;padding:6px;vertical-align:top;font-size:13px}"
        "img{max-width:360px;display:block;margin:4px 0}pre{font-size:11px}"
        "</style></head><body>"
        "<h1>Generality and Simple Hands, reproduced</h1>"
        f"<p>Mode: {mode}; {summary['wall_s']} s in all (stages below). Numbers: "
        "<a href='results.json'>results.json</a>.</p>"
        "<table><tr><th>item</th><th>the paper</th><th>measured now</th>"
        "<th>command</th><th>departure from the paper</th></tr>"
        + "".join(rows)
        + "</table><h2>Not reproduced</h2><ul>"
        + missing
        + "</ul><h2>Sensor space</h2><p>Every attempt of the campaigns as a point of "
        "finger encoders, coloured by its outcome (zoom, hover, click the legend).</p>"
        + sensor
        + _stages(summary)
        + "</body></html>\n"
    )
