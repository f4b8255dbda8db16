"""The hand design study: Pareto front, resume after a kill, scores (issue 12, item 1)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from simplehands.hands.registry import resolve_hand
from simplehands.tasks.design.evaluate import K_NEIGHBOURS, loo_accepts, score
from simplehands.tasks.design.results import pareto_mask, refine, trials_table, write_report
from simplehands.tasks.design.space import FLOATS, design_of
from simplehands.tasks.design.study import OBJECTIVES, StudySpec, load_study, run_study

#: A study small enough for a test: two parts, one bin per strategy.
TINY = StudySpec(seeds=1, objects="cylinder:2", population=2)


def _dominated_by_any(v: np.ndarray, i: int) -> bool:
    return any(
        all(v[j, c] >= v[i, c] for c in range(v.shape[1]))
        and any(v[j, c] > v[i, c] for c in range(v.shape[1]))
        for j in range(len(v))
    )


def test_pareto_mask_is_exactly_the_non_dominated_set() -> None:
    rng = np.random.default_rng(3)
    # Ties on purpose: rounded values, a duplicated row.
    v = np.round(rng.uniform(size=(60, 4)), 1)
    v[7] = v[3]
    keep = pareto_mask(v)
    for i in range(len(v)):
        assert keep[i] == (not _dominated_by_any(v, i))
    assert keep.any()


def test_loo_vote_separates_clusters_and_never_sees_itself() -> None:
    rng = np.random.default_rng(0)
    singles = rng.normal(0.0, 0.01, size=(10, 4))
    others = rng.normal(1.0, 0.01, size=(10, 4))
    x = np.vstack([singles, others])
    y = np.r_[np.ones(10, bool), np.zeros(10, bool)]
    acc = loo_accepts(x, y)
    assert acc[:10].all() and not acc[10:].any()
    # A lone single among others is rejected: its own label does not vote.
    y2 = np.zeros(20, bool)
    y2[0] = True
    assert not loo_accepts(x, y2)[0]
    assert not loo_accepts(x[:K_NEIGHBOURS], y[:K_NEIGHBOURS]).any()


def test_score_counts_fractions() -> None:
    from simplehands.geometry import make_object

    cyl = make_object("cylinder")
    rows = []
    for k in range(8):
        n_held = 1 if k % 2 == 0 else (2 if k == 1 else 0)
        rows.append(
            {
                "seed": k // 2,
                "strategy": "plain" if k % 4 < 2 else "shake+sweep",
                "status": "ok",
                "n_held": n_held,
                "encoders": np.full(3, 0.1 * k),
                "actuator": 0.0,
                "wrist_load": 0.27 * n_held,
                "pose": np.array([0, 0, 0.05, 1, 0, 0, 0.0]) if n_held == 1 else np.full(7, np.nan),
                "sim_time": 1.0,
            }
        )
    s = score(rows, cyl, 0.25)
    assert s["p_one_plain"] == 0.5 and s["p_one_shake_sweep"] == 0.5
    assert s["p_two_plain"] == 0.25 and s["friction"] == 0.25
    assert s["n_poses"] == 1.0  # four identical single poses: one class


def test_design_of_maps_every_parameter() -> None:
    params = {p.name: 0.5 * (p.low + p.high) for p in FLOATS} | {
        "n_fingers": 4,
        "coupling": "stall",
    }
    d = design_of(params)
    assert d.hand.n_fingers == 4 and d.hand.coupling == "stall"
    assert d.hand.friction == params["friction"] and d.reach_depth == params["reach_depth"]
    assert d.sensing == "encoders"


def _complete(out: Path) -> int:
    from optuna.trial import TrialState

    return len(load_study(out).get_trials(states=(TrialState.COMPLETE,)))


def test_study_resumes_after_a_kill(tmp_path: Path) -> None:
    out = tmp_path / "study"
    env = dict(os.environ, MUJOCO_GL="egl")
    cmd = [sys.executable, "-c", "from simplehands.cli.main import main; main()"]
    args = ["design", "search", "--out", str(out), "--trials", "50", "--seeds", "1"]
    args += ["--objects", "cylinder:2"]
    proc = subprocess.Popen([*cmd, *args], env=env, stdout=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 240
        while time.monotonic() < deadline:
            if (out / "study.json").exists() and (out / "study.journal").exists():
                try:
                    if _complete(out) >= 1:
                        break
                except Exception:  # the journal is being written: read again
                    pass
            time.sleep(0.5)
        else:
            pytest.fail("no trial completed within 240 s")
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    before = _complete(out)
    assert 1 <= before < 50
    seen: list[int] = []  # the progress hook: counts of complete trials as they change
    res = run_study(out, trials=before + 2, resume=True, on_complete=seen.append)
    assert res["complete"] == before + 2
    assert seen[0] == before and seen[-1] == before + 2 and seen == sorted(set(seen))
    from optuna.trial import TrialState

    assert not load_study(out).get_trials(states=(TrialState.RUNNING,))
    rows = trials_table(out)
    assert len(rows) == before + 2
    summary = write_report(out)
    assert (out / "trials.parquet").exists() and (out / "report.html").exists()
    import matplotlib.image as mpimg

    from simplehands._atomic import FIGURE_DPI

    # The headline figure is 6.4 inches wide: at >= 200 dpi, >= 1280 pixels.
    assert mpimg.imread(out / "headline.png").shape[1] >= 6.4 * FIGURE_DPI
    assert list((out / "front").glob("*.toml"))
    assert summary["pareto"] >= 1
    # Every front TOML resolves as a hand.
    for f in (out / "front").glob("*.toml"):
        assert resolve_hand(f).source == str(f)
    # The report's front is non-dominated in the study's own objective values.
    study = load_study(out)
    vals = np.array(
        [
            [v if d == "maximize" else -v for v, (_, d) in zip(t.values, OBJECTIVES, strict=True)]
            for t in study.get_trials(states=(TrialState.COMPLETE,))
        ]
    )
    keep = pareto_mask(vals)
    assert keep.sum() == summary["pareto"]
    # Refine re-measures a design on fresh bins, with that design's filter.
    n = rows[0]["n_fingers"]
    res = refine(out, top=1, seeds=1, fingers=n, max_friction=1.0)
    assert len(res) == 1 and res[0]["params"]["n_fingers"] == n
    assert res[0]["seeds"] == [1000, 1001] and (out / "refine.json").exists()


def test_bad_study_input(tmp_path: Path) -> None:
    from simplehands.errors import ParameterError, SimpleHandsError

    with pytest.raises(ParameterError, match="--trials"):
        run_study(tmp_path / "a", trials=0)
    with pytest.raises(ParameterError, match="--resume"):
        run_study(tmp_path / "b", trials=1, resume=True)
    with pytest.raises(ParameterError, match="--seeds"):
        StudySpec(seeds=0)
    with pytest.raises(SimpleHandsError, match="no design study"):
        write_report(tmp_path)
