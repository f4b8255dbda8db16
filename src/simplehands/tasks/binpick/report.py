"""A self-contained HTML report of bin-picking campaigns, and the results as JSON.

``report.html`` holds the results table, every parameter of the run (the resolved
:class:`~simplehands.tasks.binpick.spec.CampaignSpec`, the hand's every field), the
plots (base64 PNG at 200 dpi: success by attempt, every finger's encoder by outcome),
an interactive Plotly sensor-space plot per strategy (plotly.js embedded, so the page
works offline) and a video of one trial (``trial.mp4`` beside it, linked, so the
page stays small; by default the first detected failure and its retry);
``results.json`` holds every number and every attempt record.
"""

from __future__ import annotations

import html
import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from simplehands._atomic import write_text_atomic
from simplehands.errors import SimpleHandsError
from simplehands.tasks.binpick.campaign import CampaignResult
from simplehands.tasks.binpick.score import wilson_interval

#: The files a report folder may hold: this module writes them, and nothing else.
REPORT_FILES = ("report.html", "results.json", "trial.mp4", "journal.jsonl")
#: The mark of a report this module wrote (a foreign ``report.html`` is never replaced).
GENERATOR_MARK = '<meta name="generator" content="simplehands binpick">'


def check_report_dir(name: str, path: Path) -> Path:
    """Refuse a report folder that holds anything this module did not write.

    A folder may hold only :data:`REPORT_FILES` (and the hidden temporary files of an
    atomic write): a ``report.html`` without :data:`GENERATOR_MARK`, a
    ``results.json`` that is not a campaign's, any other file, or grasp-table parts
    (a table folder must hold only its parts) are refused, so that no one's files are
    overwritten. Whether it can be written is checked by the CLI before any work.

    Raises
    ------
    SimpleHandsError
        Naming the folder and the file.
    """
    if not path.exists():
        return path
    if not path.is_dir():
        raise SimpleHandsError(f"{name}={str(path)!r} exists and is not a folder")
    try:
        entries = sorted(path.iterdir())
    except OSError as exc:
        raise SimpleHandsError(f"{name}={str(path)!r} cannot be listed ({exc.strerror})") from None
    for entry in entries:
        if entry.name.startswith("part-") and entry.name.endswith(".parquet"):
            raise SimpleHandsError(
                f"{name}={str(path)!r} is a grasp-table folder; a report there would make "
                "the table unreadable (choose another folder)"
            )
    for entry in entries:
        if entry.name.startswith(".") and ".tmp" in entry.name:
            continue  # a temporary file left by a killed atomic write
        if entry.name not in REPORT_FILES or not entry.is_file():
            raise SimpleHandsError(
                f"{name}={str(path)!r} holds {entry.name!r}, which is not a file of a "
                "simplehands report; refusing to write there (choose an empty or new folder)"
            )
        if entry.name in ("report.html", "results.json") and not _ours(entry):
            raise SimpleHandsError(
                f"{name}={str(path)!r} holds a {entry.name} that simplehands did not write; "
                "refusing to overwrite it (choose another folder)"
            )
    return path


def _ours(path: Path) -> bool:
    try:
        with open(path, encoding="utf-8") as fh:
            head = fh.read(4096) if path.suffix == ".html" else fh.read()
    except (OSError, UnicodeDecodeError):
        return False
    if path.suffix == ".html":
        return GENERATOR_MARK in head
    try:
        doc = json.loads(head)
    except ValueError:
        return False
    return (
        isinstance(doc, dict)
        and bool(doc)
        and all(isinstance(v, dict) and "records" in v and "spec" in v for v in doc.values())
    )


#: Columns of the results table: (summary key, heading, format).
TABLE_COLUMNS = (
    ("attempts", "attempts", "{:d}"),
    ("successes", "successes", "{:d}"),
    ("success_per_attempt", "success / attempt", "{:.1%}"),
    ("ci95", "95% CI (Wilson)", "ci"),
    ("ci95_by_trial", "95% CI (by trial)", "ci"),
    ("false_accept_rate", "false accepts / accepts", "{:.1%}"),
    ("attempts_per_success", "attempts / success", "{:.2f}"),
    ("success_per_close", "success / close", "{:.1%}"),
    ("sim_seconds_per_success", "sim s / success", "{:.1f}"),
    ("pose_error_mm_median", "pose err. median (mm)", "{:.2f}"),
    ("pose_error_deg_median", "pose err. median (deg)", "{:.1f}"),
)


def cell(summary: Mapping[str, Any], key: str, fmt: str) -> str:
    """One formatted cell of the results table ('-' for none)."""
    v = summary.get(key)
    if v is None:
        return "-"
    if fmt == "ci":
        return f"[{v[0]:.1%}, {v[1]:.1%}]"
    return fmt.format(v)


def results_table(results: Mapping[str, CampaignResult]) -> list[list[str]]:
    """Rows of text: a heading row, then one per strategy."""
    rows = [["strategy", *(c[1] for c in TABLE_COLUMNS)]]
    for name, res in results.items():
        rows.append([name, *(cell(res.summary, k, f) for k, _, f in TABLE_COLUMNS)])
    return rows


def format_table(rows: list[list[str]]) -> str:
    """Plain-text table with aligned columns."""
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    return "\n".join(
        "  ".join(
            c.ljust(w) if i == 0 else c.rjust(w)
            for i, (c, w) in enumerate(zip(r, widths, strict=True))
        )
        for r in rows
    )


def success_curve(
    res: CampaignResult,
) -> tuple[np.ndarray[Any, Any], np.ndarray[Any, Any], np.ndarray[Any, Any]]:
    """Fraction of trials picked by attempt k = 1..budget, and its Wilson bounds."""
    budget = res.spec.attempts
    trials = max(int(res.summary["trials"]), 1)
    firsts = [r["attempt"] for r in res.records if r["outcome"] == "true_accept"]
    k = np.arange(1, budget + 1)
    picked = np.array([sum(1 for a in firsts if a <= kk) for kk in k])
    ci = np.array([wilson_interval(int(p), trials) for p in picked]).T
    return k, picked / trials, ci


def write_results(results: Mapping[str, CampaignResult], out_dir: str | Path) -> Path:
    """Write ``results.json`` (every number and attempt record) into ``out_dir``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    doc = {name: {**res.to_dict(), "records": list(res.records)} for name, res in results.items()}
    return write_text_atomic(out / "results.json", json.dumps(_jsonable(doc), allow_nan=False))


def write_report(
    results: Mapping[str, CampaignResult],
    out_dir: str | Path,
    *,
    video: bool = True,
    header: str = "",
    video_trial: int | None = None,
) -> Path:
    """Write ``report.html``, ``results.json`` (and ``trial.mp4``) into ``out_dir``.

    ``video_trial``: the trial to film (default: the first detected failure and its
    retry, :mod:`~simplehands.tasks.binpick.video`).
    """
    out = Path(out_dir)
    write_results(results, out)
    first = next(iter(results.values()), None)
    video_html = ""
    if video and first is not None and first.records:
        video_html = _video_html(first, out, video_trial)
    body = [
        "<!doctype html><html><head><meta charset='utf-8'>",
        GENERATOR_MARK,
        "<title>simplehands bin picking</title>",
        "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto}"
        "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 8px;"
        "text-align:right}th{background:#eee}img{max-width:100%}</style></head><body>",
        "<h1>Bin picking: reach, grasp, withdraw, classify, retry</h1>",
        f"<p>{html.escape(header)}</p>" if header else "",
        _table_html(results_table(results)),
        "<p>Success = a true accept (one part, its pose class right). False accepts are "
        "counted over all accepts. Intervals are Wilson 95%.</p>",
        _parameters_html(first) if first is not None else "",
        *_figures_html(results),
        video_html,
        "</body></html>",
    ]
    return write_text_atomic(out / "report.html", "\n".join(body))


def _table_html(rows: list[list[str]]) -> str:
    head = "".join(f"<th>{html.escape(c)}</th>" for c in rows[0])
    cells = ["".join(f"<td>{html.escape(c)}</td>" for c in r) for r in rows[1:]]
    return f"<table><tr>{head}</tr>" + "".join(f"<tr>{c}</tr>" for c in cells) + "</table>"


def parameters(res: CampaignResult) -> dict[str, Any]:
    """Every parameter of the run: the resolved spec's fields (the strategies compared
    share them, but ``strategy``), then the design's, then the hand's, each once."""
    spec = res.spec.to_dict()
    design = dict(spec.pop("design", {}))
    spec.pop("hand", None)
    hand = dict(design.pop("hand", {}))
    return (
        {f"campaign.{k}": v for k, v in spec.items()}
        | {f"design.{k}": v for k, v in design.items()}
        | {f"hand.{k}": v for k, v in hand.items()}
    )


def _parameters_html(res: CampaignResult) -> str:
    rows = "".join(
        f"<tr><th>{html.escape(k)}</th><td style='text-align:left'>"
        f"{html.escape(json.dumps(_jsonable(v)))}</td></tr>"
        for k, v in parameters(res).items()
    )
    return (
        "<h2>Parameters</h2><p>The resolved campaign spec, the hand design and the hand, "
        "every field (SI units, radians).</p>"
        f"<table id='parameters'>{rows}</table>"
    )


def _figures_html(results: Mapping[str, CampaignResult]) -> list[str]:
    """The PNG figures and, per strategy, its interactive sensor-space plot."""
    from simplehands.plots.binpick import plot_decisions, plot_success_by_attempt
    from simplehands.tasks.binpick.figures import plot_fingers, png_base64, sensor_space_html

    curves = {name: success_curve(res) for name, res in results.items()}
    parts = [_img("Trials picked by attempt k", png_base64(plot_success_by_attempt(curves)))]
    plotly_js = True  # plotly.js once a page, with the first plot
    for n, (name, res) in enumerate(results.items()):
        recs = [r for r in res.records if r["outcome"] != "diverged"]
        if not recs:
            continue  # an interrupted campaign may have no attempt to plot yet
        enc = np.array([r["encoders"] for r in recs]).reshape(len(recs), -1)
        outcomes = np.array([r["outcome"] for r in recs], dtype=str)
        parts.append(_img(f"{name}: attempts in encoder space (fingers 0 and 1)",
                          png_base64(plot_decisions(enc, outcomes, title=name))))  # fmt: skip
        parts.append(_img(f"{name}: every finger's encoder by outcome",
                          png_base64(plot_fingers(enc, outcomes, title=name))))  # fmt: skip
        labels = [f"trial {r['trial']}, attempt {r['attempt']}" for r in recs]
        div = sensor_space_html(enc, outcomes, labels, title=f"{name}: sensor space",
                                div_id=f"sensor-space-{n}", include_plotlyjs=plotly_js)  # fmt: skip
        plotly_js = False
        parts.append(f"<h2>{html.escape(name)}: sensor space (interactive)</h2>{div}")
    return parts


def _img(title: str, b64: str) -> str:
    return f"<h2>{html.escape(title)}</h2><img src='data:image/png;base64,{b64}'/>"


def _video_html(res: CampaignResult, out: Path, trial: int | None) -> str:
    from simplehands.tasks.binpick.video import record_video

    try:
        made = record_video(res, res.table["path"], out / "trial.mp4", trial=trial)
    except Exception as exc:  # rendering is optional: the report says why it is missing
        return f"<p>No video: {html.escape(str(exc).splitlines()[0])}</p>"
    same = (
        "its re-simulated records equal the campaign's"
        if made.matches
        else "its re-simulated records differ from the campaign's (another CPU or build?)"
    )
    return (
        f"<h2>Video: {html.escape(made.why)} ({html.escape(res.spec.strategy)})</h2>"
        f"<p>Attempts {', '.join(map(str, made.attempts))} of trial {made.trial}; {same}.</p>"
        '<video src="trial.mp4" controls width="480"></video>'
        '<p><a href="trial.mp4">trial.mp4</a></p>'
    )


def _jsonable(obj: Any) -> Any:
    """Plain JSON types; NaN and inf become None (strict JSON)."""
    if isinstance(obj, Mapping):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray | np.generic):
        return _jsonable(obj.tolist())
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    return obj
