"""A self-contained HTML report of bin-picking campaigns, and the results as JSON.

``report.html`` holds the results table, the plots (embedded as base64 PNG) and a
video of one trial (``trial.mp4`` beside it, linked, so the page stays small);
``results.json`` holds every number and every attempt record.
"""

from __future__ import annotations

import base64
import html
import io
import json
import math
from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from simplehands._atomic import write_text_atomic
from simplehands.errors import SimpleHandsError
from simplehands.tasks.binpick.campaign import CampaignResult
from simplehands.tasks.binpick.jobs import bin_jobs
from simplehands.tasks.binpick.loop import run_bin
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


def _png(fig: Any) -> str:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90)
    import matplotlib.pyplot as plt

    plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode()


#: Frames per simulated second of the trial video (a trial lasts 5-30 s).
VIDEO_FPS = 15.0


def record_video(
    res: CampaignResult, table_path: str, path: Path, fps: float = VIDEO_FPS
) -> Path | None:
    """Re-simulate the campaign's first trial (same seeds, same trial) into an MP4."""
    from simplehands.sim.render import FrameRecorder

    job = replace(bin_jobs(res.spec, Path(table_path))[0], n_trials=1)
    rec = FrameRecorder(width=320, height=240, fps=fps)
    try:
        run_bin(job, recorder=rec)
        return rec.write_video(path)
    finally:
        rec.close()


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
) -> Path:
    """Write ``report.html``, ``results.json`` (and ``trial.mp4``) into ``out_dir``."""
    from simplehands.plots.binpick import plot_decisions, plot_success_by_attempt

    out = Path(out_dir)
    write_results(results, out)
    curves = {name: success_curve(res) for name, res in results.items()}
    figs = [("Trials picked by attempt k", _png(plot_success_by_attempt(curves)))]
    for name, res in results.items():
        recs = [r for r in res.records if r["outcome"] != "diverged"]
        if not recs:
            continue  # an interrupted campaign may have no attempt to plot yet
        enc = np.array([r["encoders"] for r in recs]).reshape(len(recs), -1)
        outcomes = np.array([r["outcome"] for r in recs], dtype=str)
        figs.append(
            (f"{name}: attempts in encoder space", _png(plot_decisions(enc, outcomes, title=name)))
        )
    video_html = ""
    first = next(iter(results.values()), None)
    if video and first is not None and first.records:
        try:
            made = record_video(first, first.table["path"], out / "trial.mp4")
        except Exception as exc:  # rendering is optional: the report says why it is missing
            video_html = f"<p>No video: {html.escape(str(exc).splitlines()[0])}</p>"
        else:
            if made is not None:
                video_html = (
                    f"<h2>The first trial ({html.escape(first.spec.strategy)})</h2>"
                    '<video src="trial.mp4" controls width="480"></video>'
                    '<p><a href="trial.mp4">trial.mp4</a></p>'
                )
    rows = results_table(results)
    table_html = "<table><tr>" + "".join(f"<th>{html.escape(c)}</th>" for c in rows[0]) + "</tr>"
    for r in rows[1:]:
        table_html += "<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>"
    table_html += "</table>"
    if first is not None:
        # The resolved hand, every field (issue 12): which design produced these numbers.
        design = dict(first.spec.design)
        fields = {k: v for k, v in design.items() if k != "hand"} | design.get("hand", {})
        table_html += (
            "<h2>Hand</h2><table>"
            + "".join(
                f"<tr><th>{html.escape(str(k))}</th><td>{html.escape(str(v))}</td></tr>"
                for k, v in fields.items()
            )
            + "</table>"
        )
    body = [
        "<!doctype html><html><head><meta charset='utf-8'>",
        GENERATOR_MARK,
        "<title>simplehands bin picking</title>",
        "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto}"
        "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 8px;"
        "text-align:right}th{background:#eee}</style></head><body>",
        "<h1>Bin picking: reach, grasp, withdraw, classify, retry</h1>",
        f"<p>{html.escape(header)}</p>" if header else "",
        table_html,
        "<p>Success = a true accept (one part, its pose class right). False accepts are "
        "counted over all accepts. Intervals are Wilson 95%.</p>",
        *(f"<h2>{html.escape(t)}</h2><img src='data:image/png;base64,{b}'/>" for t, b in figs),
        video_html,
        "</body></html>",
    ]
    return write_text_atomic(out / "report.html", "\n".join(body))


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
