"""A design study's results: every trial as a table, the Pareto front, the headline.

:func:`trials_table` flattens the study (parameters, objectives, diagnostics; one row
a complete trial); :func:`pareto_mask` is the non-dominated set of the objective
columns, computed here from the table (not taken from optuna) so that a test can check
it; :func:`headline` is the issue's curve: the best estimated success per attempt in
bands of hand friction, for 3 and 5 fingers, from the encoders only and with the wrist
load; :func:`write_report` writes all of it into the study folder.
"""

from __future__ import annotations

import html
import json
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from simplehands.tasks.design.study import OBJECTIVES, load_study, read_spec

if TYPE_CHECKING:
    from optuna.trial import FrozenTrial

#: Hand-friction bands of the headline curve.
FRICTION_BANDS = tuple(round(0.1 * k, 1) for k in range(11))


def trials_table(out: Path) -> list[dict[str, Any]]:
    """One dict per complete trial: ``number``, parameters, objectives and scores."""
    from optuna.trial import TrialState

    study = load_study(out)
    rows = []
    for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)):
        row: dict[str, Any] = {"number": t.number}
        row |= t.params
        row |= {k: v for k, v in t.user_attrs.items()}
        rows.append(row)
    return rows


def _signed(rows: list[dict[str, Any]]) -> NDArray[np.float64]:
    """Objective matrix (n, m) with every column turned into "larger is better"."""
    cols = []
    for name, direction in OBJECTIVES:
        v = np.array([float(r[name]) for r in rows], float)
        cols.append(v if direction == "maximize" else -v)
    return np.stack(cols, axis=1) if rows else np.zeros((0, len(OBJECTIVES)))


def pareto_mask(values: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Non-dominated rows of ``values`` (n, m), every column to be maximized.

    Row i is dominated when some row is >= in every column and > in one.
    """
    v = np.asarray(values, float)
    n = len(v)
    keep = np.ones(n, bool)
    for i in range(n):
        ge = np.all(v >= v[i], axis=1)
        gt = np.any(v > v[i], axis=1)
        keep[i] = not np.any(ge & gt)
    return keep


def headline(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Best estimated success per attempt by hand-friction band and finger count.

    A band [f, f + 0.1) holds the trials with that hand friction; the value is the
    best ``success_est`` (encoders only) and ``success_est_load`` (with the wrist
    load) of its trials with 3 fingers and with 5; None where a band has none. The
    ``mean_*`` entries pool the band's trials (less biased by a few lucky bins).
    """
    out = []
    for lo in FRICTION_BANDS[:-1]:
        hi = lo + 0.1
        entry: dict[str, Any] = {"friction_low": lo, "friction_high": round(hi, 1)}
        for n in (3, 5):
            mine = [r for r in rows if r["n_fingers"] == n and lo <= r["friction"] < hi + 1e-12]
            for key in ("success_est", "success_est_load", "p_one_shake_sweep"):
                vals = [float(r[key]) for r in mine if r.get(key) is not None]
                entry[f"{key}_{n}f"] = max(vals) if vals else None
            # Pooled over the band's trials: all their grasps, not the luckiest trial.
            for key in ("p_one_plain", "p_one_shake_sweep", "p_two_shake_sweep"):
                vals = [float(r[key]) for r in mine if r.get(key) is not None]
                entry[f"mean_{key}_{n}f"] = sum(vals) / len(vals) if vals else None
            entry[f"trials_{n}f"] = len(mine)
        out.append(entry)
    return out


def best_paper_design(rows: list[dict[str, Any]], max_friction: float = 0.3) -> dict[str, Any]:
    """The three-finger, friction <= ``max_friction`` trial with the best estimated
    success from the encoders (ties: higher P(one) after shake+sweep)."""
    mine = [r for r in rows if r["n_fingers"] == 3 and r["friction"] <= max_friction]
    if not mine:
        return {}
    return max(mine, key=lambda r: (r["success_est"], r["p_one_shake_sweep"]))


def write_report(out: Path) -> dict[str, Any]:
    """Write trials.parquet/.csv, pareto.csv, front/*.toml, headline.json, the plots
    (PNG and PDF) and report.html into the study folder ``out``.

    Returns
    -------
    dict
        Counts, the best paper design and the headline rows.
    """
    import pyarrow as pa
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq

    from simplehands._atomic import write_text_atomic
    from simplehands.plots.design import plot_headline, plot_importance, plot_pareto
    from simplehands.tasks.design.space import design_of

    spec = read_spec(out)
    rows = trials_table(out)
    if not rows:
        from simplehands.errors import SimpleHandsError

        raise SimpleHandsError(f"the study in {out} has no complete trial yet")
    front = pareto_mask(_signed(rows))
    for r, f in zip(rows, front, strict=True):
        r["pareto"] = bool(f)
    keys = sorted({k for r in rows for k in r})
    table = pa.table({k: [r.get(k) for r in rows] for k in keys})
    pq.write_table(table, out / "trials.parquet")
    pacsv.write_csv(table, out / "trials.csv")
    pacsv.write_csv(table.filter(pa.array(front)), out / "pareto.csv")
    (out / "front").mkdir(exist_ok=True)
    for r in (r for r in rows if r["pareto"]):
        design = design_of(r, name=f"trial-{r['number']}")
        write_text_atomic(out / "front" / f"trial-{r['number']}.toml", design.to_toml())
    head = headline(rows)
    best = best_paper_design(rows)
    summary = {
        "complete": len(rows),
        "pareto": int(front.sum()),
        "spec": spec.to_dict(),
        "best_paper_design": best,
        "headline": head,
    }
    write_text_atomic(out / "headline.json", json.dumps(summary, indent=1, default=str))
    figs = {
        "pareto": plot_pareto(
            np.array([r["friction"] for r in rows]),
            np.array([r["p_one_shake_sweep"] for r in rows]),
            np.array([r["n_fingers"] for r in rows]),
            front,
        ),
        "headline": plot_headline(head),
        "importance": plot_importance(_importances(out)),
    }
    from simplehands._atomic import save_figure_atomic

    for name, fig in figs.items():
        # At the project's figure resolution (>= 200 dpi), each file written atomically.
        save_figure_atomic(fig, out / f"{name}.png")
        save_figure_atomic(fig, out / f"{name}.pdf")
    _html(out, summary, rows)
    return summary


def _importances(out: Path) -> dict[str, dict[str, float]]:
    """fANOVA importance of each parameter for each objective (empty if too few)."""
    import warnings

    import optuna

    study = load_study(out)
    res: dict[str, dict[str, float]] = {}
    for k, (name, _) in enumerate(OBJECTIVES):
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                res[name] = dict(
                    optuna.importance.get_param_importances(study, target=_objective(k))
                )
        except (RuntimeError, ValueError):
            continue  # fewer trials than the evaluator needs
    return res


def _objective(k: int) -> Callable[[FrozenTrial], float]:
    """The ``k``-th objective value of a finished trial (an importance target)."""

    def target(trial: FrozenTrial) -> float:
        return float(trial.values[k])

    return target


def _html(out: Path, summary: dict[str, Any], rows: list[dict[str, Any]]) -> None:
    from simplehands._atomic import write_text_atomic

    cols = ["number", "n_fingers", "friction", "p_one_plain", "p_one_shake_sweep"]
    cols += ["precision", "coverage", "n_poses", "success_est", "success_est_load"]
    front = [r for r in rows if r["pareto"]]
    front.sort(key=lambda r: -r["success_est"])

    def cell(v: Any) -> str:
        return f"{v:.3g}" if isinstance(v, float) else html.escape(str(v))

    table = "<table><tr>" + "".join(f"<th>{c}</th>" for c in cols) + "</tr>"
    for r in front:
        table += "<tr>" + "".join(f"<td>{cell(r.get(c))}</td>" for c in cols) + "</tr>"
    table += "</table>"
    body = [
        "<!doctype html><html><head><meta charset='utf-8'><title>hand design study</title>",
        "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto}"
        "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 6px}</style>",
        "</head><body><h1>Hand design study</h1>",
        f"<p>{summary['complete']} complete trials, {summary['pareto']} on the Pareto front; "
        f"bins: {html.escape(json.dumps(summary['spec']))}</p>",
        "<h2>Best success per attempt against hand friction</h2><img src='headline.png'/>",
        "<h2>Pareto front</h2><img src='pareto.png'/>",
        table,
        "<h2>Parameter importance</h2><img src='importance.png'/>",
        "<p>Every trial: trials.parquet, trials.csv; front designs: front/*.toml.</p>",
        "</body></html>",
    ]
    write_text_atomic(out / "report.html", "\n".join(body))


def refine(
    out: Path,
    *,
    top: int = 3,
    seeds: int = 20,
    first_seed: int = 1000,
    fingers: int = 3,
    max_friction: float = 0.3,
) -> list[dict[str, Any]]:
    """Measure the study's best ``fingers``-finger, friction <= ``max_friction``
    designs again on fresh bins (``first_seed ..``, disjoint from the study's).

    A study scores each design on a few bins, so its best are biased upward by that
    noise (the winner's curse); the pick of ``paper-bin`` is made on these numbers.
    Writes ``refine.json`` into ``out``.

    Returns
    -------
    list of dict
        Per design: ``number``, the study's scores (``study``), the fresh ones
        (``fresh``) and ``seeds``; best fresh estimated success first.
    """
    from simplehands._atomic import write_text_atomic
    from simplehands.tasks.design.evaluate import evaluate_design
    from simplehands.tasks.design.space import design_of

    spec = read_spec(out)
    rows = [
        r for r in trials_table(out) if r["n_fingers"] == fingers and r["friction"] <= max_friction
    ]
    rows.sort(key=lambda r: (-r["success_est"], -r["p_one_shake_sweep"]))
    fresh = range(first_seed, first_seed + seeds)
    res = []
    for r in rows[:top]:
        design = design_of(r, name=f"trial-{r['number']}")
        again = evaluate_design(
            design, fresh, objects=spec.objects, scene_friction=spec.scene_friction
        )
        res.append(
            {
                "number": r["number"],
                "params": {k: r[k] for k in design_params(r)},
                "study": {k: r[k] for k in ("p_one_plain", "p_one_shake_sweep", "success_est")},
                "fresh": again,
                "seeds": [fresh.start, fresh.stop],
            }
        )
    res.sort(key=lambda e: -e["fresh"]["success_est"])
    write_text_atomic(out / "refine.json", json.dumps(res, indent=1))
    return res


def design_params(row: dict[str, Any]) -> list[str]:
    """The parameter keys of a trial row (those :func:`~.space.suggest` draws)."""
    from simplehands.tasks.design.space import FLOATS

    return ["n_fingers", "coupling", *(p.name for p in FLOATS if p.name in row)]
