"""Decision scoring and the campaign's statistics, against independent derivations."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from simplehands.tasks.binpick.score import (
    OUTCOMES,
    Z95,
    decision_outcome,
    summarize,
    trial_bootstrap_interval,
    wilson_interval,
)

#: The interval bounds are roots of a quadratic solved two ways in float64.
ROOT_TOL = 1e-9


@pytest.mark.parametrize(("s", "n"), [(0, 10), (3, 10), (10, 10), (45, 200), (1, 1), (130, 200)])
def test_wilson_bounds_are_the_roots_of_the_score_equation(s: int, n: int) -> None:
    """Wilson's interval is {p : |p_hat - p| <= z sqrt(p (1 - p) / n)}: its ends solve
    (n + z^2) p^2 - (2 n p_hat + z^2) p + n p_hat^2 = 0 (numpy.roots, independently)."""
    p_hat = s / n
    roots = np.sort(np.roots([n + Z95**2, -(2 * n * p_hat + Z95**2), n * p_hat**2]).real)
    low, high = wilson_interval(s, n)
    assert low == pytest.approx(max(roots[0], 0.0), abs=ROOT_TOL)
    assert high == pytest.approx(min(roots[1], 1.0), abs=ROOT_TOL)
    assert low <= p_hat <= high


def test_wilson_known_value_and_no_data() -> None:
    # 0 of n: the upper bound is z^2 / (n + z^2) in closed form.
    assert wilson_interval(0, 20)[1] == pytest.approx(Z95**2 / (20 + Z95**2), rel=1e-12)
    assert wilson_interval(0, 0) == (0.0, 1.0)


def test_the_95_quantile() -> None:
    # Phi(z) = 0.975 through the error function.
    assert 0.5 * (1 + math.erf(Z95 / math.sqrt(2))) == pytest.approx(0.975, abs=1e-12)


def test_every_decision_has_the_outcome_its_definition_gives() -> None:
    for accept, n_held, true_class, pred, pose_ok in itertools.product(
        (False, True), (0, 1, 2, 3), (-1, 0, 1), (-1, 0, 1), (False, True)
    ):
        out = decision_outcome(accept, n_held, true_class, pred, pose_ok)
        one_known = n_held == 1 and true_class >= 0
        if accept and n_held == 1 and ((one_known and pred == true_class) or pose_ok):
            assert out == "true_accept"
        elif accept:
            assert out == "false_accept"  # wrong count, or wrong class and pose
        elif one_known:
            assert out == "false_reject"
        else:
            assert out == "correct_reject"


def test_summary_counts_and_ratios() -> None:
    recs = [
        {"trial": 0, "attempt": 1, "outcome": "correct_reject", "sim_time": 2.0},
        {"trial": 0, "attempt": 2, "outcome": "true_accept", "sim_time": 3.0,
         "pose_error_mm": 1.0, "pose_error_deg": 2.0},
        {"trial": 1, "attempt": 1, "outcome": "diverged", "sim_time": 1.0},
        {"trial": 1, "attempt": 2, "outcome": "false_accept", "sim_time": 2.0,
         "pose_error_mm": 5.0, "pose_error_deg": 40.0},
        {"trial": 2, "attempt": 1, "outcome": "true_accept", "sim_time": 4.0,
         "pose_error_mm": 3.0, "pose_error_deg": 4.0},
    ]  # fmt: skip
    s = summarize(recs, trials=3)
    assert s["attempts"] == 5 and s["successes"] == 2 and s["accepts"] == 3
    assert s["success_per_attempt"] == pytest.approx(2 / 5)
    assert s["false_accept_rate"] == pytest.approx(1 / 3)
    assert s["attempts_per_success"] == pytest.approx(5 / 2)
    assert s["sim_seconds_per_success"] == pytest.approx(12.0 / 2)
    assert s["trial_success_rate"] == pytest.approx(2 / 3)
    assert sum(s["outcomes"].values()) == 5 and set(s["outcomes"]) == set(OUTCOMES)
    assert s["pose_error_mm_median"] == pytest.approx(3.0)
    assert s["success_by_attempt"]["1"] == {"attempts": 3, "successes": 1}
    assert s["ci95"] == list(wilson_interval(2, 5))
    # No record says how often the hand closed: once per attempt.
    assert s["closes"] == 5 and s["success_per_close"] == pytest.approx(2 / 5)
    # Grasps given up before the withdraw count as closes, not attempts.
    recs[0]["closes"], recs[4]["closes"] = 3, 2
    s = summarize(recs, trials=3)
    assert s["attempts"] == 5 and s["closes"] == 8
    assert s["success_per_attempt"] == pytest.approx(2 / 5)
    assert s["success_per_close"] == pytest.approx(2 / 8)


def test_summary_of_nothing_has_no_ratios() -> None:
    s = summarize([], trials=0)
    assert s["success_per_attempt"] is None and s["attempts_per_success"] is None
    assert s["closes"] == 0 and s["success_per_close"] is None
    assert s["ci95"] == [0.0, 1.0]


def test_outcome_enum_is_its_string_and_records_save_plain_strings() -> None:
    import json

    from simplehands.tasks.binpick.record import AttemptRecord
    from simplehands.tasks.binpick.score import Outcome

    assert tuple(Outcome) == OUTCOMES
    assert OUTCOMES == ("true_accept", "false_accept", "correct_reject", "false_reject", "diverged")
    assert all(type(o) is str for o in OUTCOMES)
    assert isinstance(decision_outcome(True, 1, 0, 0), Outcome)
    act = dict(strategy="plain", bin=0, trial=0, attempt=1, xy=[0.0, 0.0], shake=False,
               sweep=False, status="ok", detail="", closes=1, bin_state="x", n_in_bin=3,
               n_held=1, encoders=[0.1, 0.2, 0.3], actuator=0.5, wrist_load=0.1)  # fmt: skip
    for outcome in (Outcome.DIVERGED, decision_outcome(False, 0, -1, 0)):
        rec = AttemptRecord(**act, accept=False, outcome=outcome, count=0, sim_time=1.0,
                            pose_class=-1, true_class=-1)  # fmt: skip
        d = rec.to_dict()
        assert type(d["outcome"]) is str and d["outcome"] == outcome.value
        back = AttemptRecord.from_dict(json.loads(json.dumps(d)))
        assert back.outcome is outcome and back.to_dict() == d
    with pytest.raises(ValueError, match="'accepted'"):
        AttemptRecord(**act, accept=True, outcome="accepted", count=1, sim_time=1.0)  # type: ignore[arg-type]


def test_the_trial_bootstrap_is_wider_than_wilson_when_trials_cluster() -> None:
    """Ten trials that succeed at the first attempt and ten that fail all four: 10 of
    50 attempts. Wilson on attempts assumes 50 independent draws; the trials are the
    independent unit, and the resampled ratio ranges with the share of good trials
    (its exact distribution: k good trials of 20 give k / (k + 4 (20 - k)))."""
    succ = [1] * 10 + [0] * 10
    att = [1] * 10 + [4] * 10
    low, high = trial_bootstrap_interval(succ, att)
    w_low, w_high = wilson_interval(10, 50)
    # Exact: r(14) - r(6) = 0.272 against Wilson's 0.218 (1.25x).
    assert high - low > 1.2 * (w_high - w_low)

    # The ratio at the binomial 2.5 % / 97.5 % points of k ~ Bin(20, 0.5) (k = 6, 14)
    # brackets the percentile bounds within one step of k.
    def r(k: int) -> float:
        return k / (k + 4 * (20 - k))

    assert r(5) <= low <= r(7) and r(13) <= high <= r(15)
    assert trial_bootstrap_interval(succ, att) == (low, high)  # seeded: reproducible


def test_the_trial_bootstrap_agrees_with_wilson_for_one_attempt_a_trial() -> None:
    """One attempt a trial: attempts are trials, so both intervals estimate the same
    binomial proportion (the percentile bootstrap is a little narrower at n = 100)."""
    succ = [1] * 30 + [0] * 70
    low, high = trial_bootstrap_interval(succ, [1] * 100)
    w_low, w_high = wilson_interval(30, 100)
    assert abs(low - w_low) < 0.03 and abs(high - w_high) < 0.03


def test_the_trial_bootstrap_of_degenerate_campaigns() -> None:
    # No success in 20 trials: Wilson of 0 in 20 trials, not a zero-width interval.
    assert trial_bootstrap_interval([0] * 20, [4] * 20) == wilson_interval(0, 20)
    assert trial_bootstrap_interval([1] * 5, [1] * 5) == wilson_interval(5, 5)
    assert trial_bootstrap_interval([1], [3]) == (0.0, 1.0)
    assert trial_bootstrap_interval([], []) == (0.0, 1.0)


def test_the_summary_has_the_trial_interval() -> None:
    recs = [
        {"outcome": "true_accept" if t < 3 else "correct_reject", "sim_time": 1.0, "trial": t,
         "attempt": 1}
        for t in range(6)
    ]  # fmt: skip
    summ = summarize(recs, trials=8)  # two trials made no attempt
    succ, att = [1, 1, 1, 0, 0, 0, 0, 0], [1, 1, 1, 1, 1, 1, 0, 0]
    assert summ["ci95_by_trial"] == list(trial_bootstrap_interval(succ, att))
