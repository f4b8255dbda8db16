"""``simplehands reproduce``: the paper's figures and numbers regenerated into one page.

Every item of the paper this project computes is run again, and ``index.html`` puts the
paper's claim, what we measured now, the command that measures it alone, and where we
depart from the paper side by side:

- Figs. 4-9 (Section 2), through :func:`simplehands.tasks.section2.reproduce_all`;
- the bin-picking experiment of Sec. 1.1 (Figs. 2-3 and the "close to 50%" claim):
  the paper's four strategies on the same bins, through
  :func:`simplehands.tasks.binpick.run_comparison`, with its report.

``quick`` uses a small campaign (20 trials a strategy, a 300-grasp training table),
which takes minutes; without it the campaign is the measured one of the bin-picking
guide (200 trials, a 4800-grasp table: about half an hour on 2 cores). Figs. 1, 10,
11 (for the Barrett hand and mug), 12 are not reproduced; the page says why.
"""

from __future__ import annotations

import html
import json
import time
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

NOT_REPRODUCED = (
    ("Fig. 1", "a photograph of the pickup tool: nothing to compute."),
    ("Fig. 10", "a grasp table measured with a real Barrett hand and a mug: needs the hand."),
    (
        "Fig. 11",
        "shown for the simple hand and the 3-4-5 prism (simplehands table plot on a refine "
        "table), not for the Barrett hand and mug: the project has no Barrett hand model.",
    ),
    (
        "Fig. 12",
        "the Barrett hand's pose ambiguity against a real experiment; simplehands localize "
        "ambiguity computes pose-class ambiguity for our own tables.",
    ),
)

#: Campaign settings: quick (minutes on 2 cores) and full (the guide's measurement).
CAMPAIGN = {
    True: {"trials": 20, "attempts": 4, "table_samples": 300, "seed": 1},
    False: {"trials": 200, "attempts": 5, "table_samples": 4800, "seed": 2},
}
PAPER_STRATEGIES = ("plain", "shake", "sweep", "shake+sweep")


def reproduce_paper(
    out_dir: str | Path,
    *,
    quick: bool,
    workers: int | None = None,
    cache: str | Path | None = None,
    progress: bool | None = None,
    campaign: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Regenerate the paper's figures and numbers into ``out_dir`` with ``index.html``.

    Parameters
    ----------
    out_dir : path
        Folder for ``section2/``, ``binpick/``, ``results.json`` and ``index.html``.
    quick : bool
        The small campaign (:data:`CAMPAIGN`), minutes instead of half an hour.
    workers : int, optional
        Dask workers for the training table (``None``: every core).
    cache : path, optional
        Training-table cache (default ``~/.cache/simplehands/tables``).
    progress : bool, optional
        Progress bars (``None``: on unless ``simplehands -q``).
    campaign : dict, optional
        Overrides of the campaign settings (``trials``, ``attempts``,
        ``table_samples``, ``seed``, ``objects``), for tests.

    Returns
    -------
    dict
        ``section2`` (the numbers behind Figs. 4-9), ``binpick`` (per strategy:
        success per attempt and its 95 % interval), ``seconds``, ``quick``.
    """
    from simplehands.tasks.binpick import CampaignSpec, run_comparison
    from simplehands.tasks.binpick.report import write_report
    from simplehands.tasks.section2 import reproduce_all

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    section2 = reproduce_all(out / "section2", progress=progress)
    t1 = time.perf_counter()
    settings = {"objects": "cylinder:10", **CAMPAIGN[quick], **(campaign or {})}
    spec = CampaignSpec(**settings)
    results = run_comparison(
        spec, PAPER_STRATEGIES, cache=cache, workers=workers, progress=progress
    )
    write_report(
        results,
        out / "binpick",
        video=False,
        header=f"simplehands reproduce: {spec.objects}, {spec.trials} trials a strategy, "
        f"{spec.attempts} attempts, seed {spec.seed}, a {spec.table_samples}-grasp table",
    )
    binpick = {
        name: {
            "success_per_attempt": res.summary["success_per_attempt"],
            "ci95": res.summary["ci95"],
            "attempts": res.summary["attempts"],
            "false_accept_rate": res.summary["false_accept_rate"],
        }
        for name, res in results.items()
    }
    summary: dict[str, Any] = {
        "quick": quick,
        "campaign": settings,
        "section2": section2,
        "binpick": binpick,
        "seconds": {
            "section2": round(t1 - t0, 1),
            "binpick": round(time.perf_counter() - t1, 1),
        },
    }
    write_text_atomic(
        out / "results.json", json.dumps(to_jsonable(summary), indent=2, allow_nan=False) + "\n"
    )
    write_text_atomic(out / "index.html", page(summary, out))
    return summary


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


def page(summary: dict[str, Any], out: Path) -> str:
    """The HTML page: one row per item, claim beside measurement beside command."""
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
        f"<p>Mode: {mode}; Section 2 took {summary['seconds']['section2']} s, the "
        f"bin-picking campaign {summary['seconds']['binpick']} s. Numbers: "
        "<a href='results.json'>results.json</a>.</p>"
        "<table><tr><th>item</th><th>the paper</th><th>measured now</th>"
        "<th>command</th><th>departure from the paper</th></tr>"
        + "".join(rows)
        + "</table><h2>Not reproduced</h2><ul>"
        + missing
        + "</ul></body></html>\n"
    )
