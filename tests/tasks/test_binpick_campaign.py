"""Bin-picking campaigns end to end on tiny bins and tables (real MuJoCo, seconds)."""

from __future__ import annotations

import itertools
import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from simplehands.errors import ParameterError
from simplehands.tasks import binpick as bp
from simplehands.tasks.binpick import CampaignSpec, run_campaign, run_comparison
from simplehands.tasks.binpick.score import decision_outcome

#: A tiny bin table may hold no single-object grasp on some CPU (bins are chaotic): the
#: localizer then warns and never accepts, which these structural tests allow.
pytestmark = [
    pytest.mark.filterwarnings(
        "ignore:the table holds no single-object grasp:simplehands.errors.SimpleHandsWarning"
    ),
    pytest.mark.integration,  # whole campaigns, end to end
]

#: A tiny campaign: 3 parts, 3 trials, 2 attempts each; a 10-grasp table a strategy.
TINY = CampaignSpec(objects="cylinder:3", strategy="plain", trials=3, attempts=2, table_samples=10)


@pytest.fixture(scope="session")
def cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    # One cache for every binpick test module: each table is built once per run.
    return tmp_path_factory.getbasetemp() / "binpick-cache"


@pytest.fixture(scope="module")
def tiny(cache: Path) -> bp.CampaignResult:
    return run_campaign(TINY, cache=cache, workers=0, progress=False)


def test_a_short_campaign_runs_end_to_end(tiny: bp.CampaignResult) -> None:
    s = tiny.summary
    assert s["trials"] == TINY.trials
    assert s["attempts"] == len(tiny.records) >= TINY.trials
    assert sum(s["outcomes"].values()) == s["attempts"]
    assert tiny.table["samples"] == 10 and Path(tiny.table["path"]).is_dir()
    for trial in range(TINY.trials):
        recs = [r for r in tiny.records if r["trial"] == trial]
        # Attempts 1..k within the budget, and a trial ends at its first accept.
        assert [r["attempt"] for r in recs] == list(range(1, len(recs) + 1))
        assert len(recs) <= TINY.attempts
        assert not any(r["accept"] for r in recs[:-1])
        if len(recs) < TINY.attempts:
            assert recs[-1]["accept"]


def test_accounting_matches_the_ground_truth(tiny: bp.CampaignResult) -> None:
    """Every outcome agrees with the simulator's truth, and parts leave the bin
    exactly when a grasp holding them is accepted."""
    recs = tiny.records
    for r in recs:
        if r["status"] == "diverged":
            assert r["outcome"] == "diverged"
            continue
        one_known = r["n_held"] == 1 and r["true_class"] >= 0
        # The pose error against the simulator's pose, within the class tolerances.
        close = (
            "pose_error_mm" in r
            and r["pose_error_mm"] <= 1e3 * TINY.class_position_tol
            and r["pose_error_deg"] <= math.degrees(TINY.class_angle_tol)
        )
        if r["accept"]:
            right = r["n_held"] == 1 and (
                (one_known and r["pose_class"] == r["true_class"]) or close
            )
            assert r["outcome"] == ("true_accept" if right else "false_accept")
            if r["n_held"] == 1:
                assert "pose_error_mm" in r  # an accepted single part is always measured
        else:
            assert r["outcome"] == ("false_reject" if one_known else "correct_reject")
        assert r["outcome"] == decision_outcome(
            r["accept"], r["n_held"], r["true_class"], r["pose_class"], close
        )
        # The truth behind the score is in the record, for offline re-scoring.
        assert ("held_pose" in r) == (r["n_held"] == 1)
        if "held_pose" in r:
            q = np.asarray(r["held_pose"][3:])
            assert len(r["held_pose"]) == 7 and abs(np.linalg.norm(q) - 1.0) < 1e-9
        assert math.isfinite(r["wrist_load"]) and r["wrist_load"] > -0.05
        if r["n_held"] == 0:
            assert r["wrist_load"] < 0.05  # N: nothing held weighs nothing
    for a, b in itertools.pairwise(recs):
        if a["bin"] == b["bin"] and a["bin_state"] == b["bin_state"]:
            taken = a["n_held"] if a["accept"] else 0
            assert b["n_in_bin"] == a["n_in_bin"] - taken


def test_same_seed_same_results(tiny: bp.CampaignResult, cache: Path) -> None:
    again = run_campaign(TINY, cache=cache, workers=0, progress=False)
    assert again.records == tiny.records
    assert again.summary == tiny.summary
    assert not again.table["built_now"]  # the cached table was reused


def test_the_comparison_uses_identical_bins(cache: Path) -> None:
    spec = replace(TINY, trials=6, picks_per_bin=3)  # two bins of three
    res = run_comparison(spec, ("plain", "shake"), cache=cache, workers=0, progress=False)
    first = {
        name: {r["bin"]: r["bin_state"] for r in reversed(r_.records)} for name, r_ in res.items()
    }
    assert first["plain"] == first["shake"]
    assert len(set(first["plain"].values())) == 2  # and the two bins differ
    assert res["plain"].summary["attempts"] > 0 and res["shake"].summary["attempts"] > 0


def test_a_diverged_attempt_is_a_failed_attempt(
    cache: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import simplehands.sim.session as session
    from simplehands.sim.runner import Diverged

    real = session.reach
    calls = {"n": 0}

    def flaky(*args: object, **kw: object) -> None:
        calls["n"] += 1
        if calls["n"] == 1:
            raise Diverged("injected")
        real(*args, **kw)  # type: ignore[arg-type]

    monkeypatch.setattr(session, "reach", flaky)
    res = run_campaign(replace(TINY, trials=1), cache=cache, workers=0, progress=False)
    first = res.records[0]
    assert first["outcome"] == "diverged" and "injected" in first["detail"]
    assert res.summary["outcomes"]["diverged"] == 1
    assert len(res.records) == 2  # the trial went on, on a fresh bin of the same parts
    assert res.records[1]["status"] != "diverged"


def test_ctrl_c_keeps_the_results_so_far(cache: Path) -> None:
    seen: list[dict[str, object]] = []

    def stop_after_two(rec: dict[str, object]) -> None:
        seen.append(rec)
        if len(seen) == 2:
            raise KeyboardInterrupt

    res = run_campaign(TINY, cache=cache, workers=0, progress=False, on_record=stop_after_two)
    assert res.interrupted
    assert len(res.records) == 2 and res.summary["attempts"] == 2


@pytest.mark.parametrize(
    ("kw", "name"),
    [
        ({"objects": "teapot:3"}, "object"),
        ({"strategy": "jiggle"}, "--strategy"),
        ({"objects": "sphere:30"}, "--objects"),
        ({"attempts": 0}, "--attempts"),
        ({"trials": 0}, "--trials"),
        ({"picks_per_bin": 4}, "--picks-per-bin"),
        ({"picks_per_bin": -1}, "--picks-per-bin"),
    ],
)
def test_bad_campaigns_are_refused_before_any_work(kw: dict[str, object], name: str) -> None:
    with pytest.raises(ParameterError) as info:
        CampaignSpec(**{"objects": "cylinder:3", **kw})  # type: ignore[arg-type]
    assert info.value.name == name


@pytest.mark.parametrize(("picks", "per_bin"), [(None, 5), (0, 10), (3, 3), (10, 10)])
def test_bins_serve_picks_per_bin_trials(picks: int | None, per_bin: int) -> None:
    spec = CampaignSpec(objects="cylinder:10", trials=23, picks_per_bin=picks)
    jobs = bp.bin_jobs(spec, Path("unused"))
    assert [j.n_trials for j in jobs[:-1]] == [per_bin] * (len(jobs) - 1)
    assert sum(j.n_trials for j in jobs) == 23
    assert 0 < jobs[-1].n_trials <= per_bin
    assert [j.first_trial for j in jobs] == [b * per_bin for b in range(len(jobs))]


def test_a_bin_that_fits_is_accepted() -> None:
    scene = bp.check_bin("cylinder:10,prism345:8")
    assert sum(n for _, n in scene.objects) == 18
    drop_a, _ = bp.bin_rngs(1, 0)
    drop_b, _ = bp.bin_rngs(1, 0)
    assert np.array_equal(drop_a.random(4), drop_b.random(4))


def test_a_campaign_can_leave_the_wrist_load_out(cache: Path) -> None:
    spec = replace(TINY, use_load=False)
    res = run_campaign(spec, cache=cache, workers=0, progress=False)
    assert res.summary["attempts"] >= spec.trials
    model = bp.Models.of(spec, res.table["path"]).localizer
    hand = bp.campaign_hand(spec)
    assert not model.settings.use_load and model.n_features == hand.n_fingers + 1
    with_load = bp.Models.of(TINY, res.table["path"]).localizer
    assert with_load.settings.use_load and with_load.n_features == hand.n_fingers + 2


class _Constant:
    """A stand-in capture predictor that gives every reading the same P(one held)."""

    def __init__(self, p: float) -> None:
        self.p = p
        self.readings: list[np.ndarray] = []

    def p_one(self, enc: np.ndarray) -> np.ndarray:
        self.readings.append(np.array(enc))
        return np.array([self.p])


def test_regrasp_that_never_gives_up_is_shake_and_sweep(
    tiny: bp.CampaignResult, cache: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """With a predictor that trusts every close, regrasp makes exactly the attempts of
    shake+sweep on the same bins; with one that trusts none, every attempt closes
    1 + MAX_REGRASPS times and the given-up closes cost simulated time."""
    from simplehands.tasks.binpick.strategy import MAX_REGRASPS, REGRASP_THRESHOLD

    sure = _Constant(REGRASP_THRESHOLD)  # P == threshold: lift
    monkeypatch.setattr(bp.Models, "capture", property(lambda self: sure))
    spec = replace(TINY, trials=2)
    res = run_comparison(spec, ("shake+sweep", "regrasp"), cache=cache, workers=0, progress=False)
    ss, rg = res["shake+sweep"].records, res["regrasp"].records
    assert [{**r, "strategy": ""} for r in ss] == [{**r, "strategy": ""} for r in rg]
    assert all(r["closes"] == 1 for r in rg)
    assert len(sure.readings) == len(rg) and all(e.shape == (5,) for e in sure.readings)

    doubt = _Constant(REGRASP_THRESHOLD - 1e-9)
    monkeypatch.setattr(bp.Models, "capture", property(lambda self: doubt))
    again = run_campaign(replace(spec, strategy="regrasp"), cache=cache, workers=0, progress=False)
    ok = [r for r in again.records if r["status"] != "diverged"]
    assert ok and all(r["closes"] == 1 + MAX_REGRASPS for r in ok)
    s = again.summary
    assert s["closes"] == sum(r["closes"] for r in again.records)
    assert s["success_per_close"] == pytest.approx(s["successes"] / s["closes"])
    # Three given-up grasps (open, rise, reach, close) take longer than none.
    assert np.mean([r["sim_time"] for r in ok]) > np.mean([r["sim_time"] for r in ss])


def test_regrasp_learns_its_predictor_from_the_table(cache: Path) -> None:
    spec = replace(TINY, strategy="regrasp", table_kind="strategy", trials=2)
    res = run_campaign(spec, cache=cache, workers=0, progress=False)
    cp = bp.Models.of(spec, res.table["path"]).capture
    # Every row of regrasp's own table is a shake+sweep grasp with its close recorded.
    assert cp.n_samples == spec.table_samples
    from simplehands.tasks.binpick.strategy import MAX_REGRASPS

    assert all(1 <= r["closes"] <= 1 + MAX_REGRASPS for r in res.records)


def test_records_round_trip_through_attempt_record(tiny: bp.CampaignResult) -> None:
    """The frozen record gives back the saved dict: the same keys in the same order."""
    for r, rec in zip(tiny.records, tiny.attempt_records, strict=True):
        back = rec.to_dict()
        assert back == r and list(back) == list(r)
        assert rec.diverged == (r["outcome"] == "diverged")


def test_saved_records_rescore_to_their_outcomes(tiny: bp.CampaignResult) -> None:
    """The score is a pure function of a saved record (an offline re-score)."""
    from simplehands.tasks.binpick.score import rescore

    for r in tiny.records:
        assert rescore(r, TINY.class_position_tol, TINY.class_angle_tol) == r["outcome"]


def test_shared_models_give_the_records_of_fresh_ones(tiny: bp.CampaignResult, cache: Path) -> None:
    """A comparison fits the shared table's models once; a strategy run alone fits its
    own: the records are the same, bit for bit (the determinism of one run)."""
    res = run_comparison(TINY, ("shake", "plain"), cache=cache, workers=0, progress=False)
    assert json.dumps(res["plain"].records) == json.dumps(tiny.records)


def test_the_decider_reads_only_the_hands_sensors(tiny: bp.CampaignResult) -> None:
    """What the decider is given: encoders, actuator and wrist load, never a pose."""
    from simplehands.tasks.binpick.decide import Decider

    model = bp.Models.of(TINY, tiny.table["path"]).localizer

    class Sensors:  # an attempt with no truth in it at all
        def __init__(self, r: dict[str, object]) -> None:
            self.encoders = np.asarray(r["encoders"])
            self.features = np.append(self.encoders, r["actuator"])
            self.load = r["wrist_load"]

        def features_with_load(self) -> np.ndarray:
            return np.append(self.features, self.load)

    for r in tiny.records:
        if r["status"] == "diverged":
            continue
        d = Decider(model).decide(Sensors(r))
        assert (d.accept, d.count, d.pose_class) == (r["accept"], r["count"], r["pose_class"])
