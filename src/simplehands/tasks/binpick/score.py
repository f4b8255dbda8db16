"""Scoring bin-picking decisions against the simulator's truth, and the campaign's numbers.

The simulation knows what the hand really holds, so every accept/reject decision of
the localizer is one of four outcomes:

``true_accept``
    Accepted, exactly one part held, and its pose is known: the predicted pose class
    is its true class, or the pose estimate is within the pose-class tolerances of
    the true pose (modulo symmetry). The second clause is the localizer's own
    ``accept_precision`` (``localize.evaluate``): with friction the held poses form
    connected regions (Sec. 2), which the clustering cuts into classes at arbitrary
    seams, and a part estimated within tolerance is placed right whatever side of a
    seam it lies on.
``false_accept``
    Accepted, but the count is wrong, or the pose is wrong (another class and an
    estimate beyond tolerance, or a pose no class covers and an estimate beyond
    tolerance).
``correct_reject``
    Rejected a grasp that was not one part in a recognized pose.
``false_reject``
    Rejected one part in a recognized pose.

A diverged attempt has no reading and no decision: it is a failed attempt, counted
as ``diverged``. Success per attempt is true accepts over all attempts, with a Wilson
score interval (Wilson 1927), which, unlike the normal approximation, stays inside
[0, 1] and is honest at small counts and at rates near 0 or 1.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from enum import StrEnum
from typing import Any

import numpy as np
from numpy.typing import NDArray


class Outcome(StrEnum):
    """The four decision outcomes (module docstring), and ``diverged``: the outcome of
    an attempt without a reading or a decision.

    Each member *is* its string (``Outcome.TRUE_ACCEPT == "true_accept"``); saved
    records hold the plain strings (:meth:`AttemptRecord.to_dict
    <simplehands.tasks.binpick.record.AttemptRecord.to_dict>`).
    """

    TRUE_ACCEPT = "true_accept"
    FALSE_ACCEPT = "false_accept"
    CORRECT_REJECT = "correct_reject"
    FALSE_REJECT = "false_reject"
    DIVERGED = "diverged"


#: Decision outcomes, and the status of an attempt without a decision (plain strings,
#: :class:`Outcome` order).
OUTCOMES = tuple(o.value for o in Outcome)

#: Two-sided 95 % normal quantile.
Z95 = 1.959963984540054


@dataclass(frozen=True, slots=True)
class Score:
    """A decision scored against the truth.

    Attributes
    ----------
    outcome : Outcome
        Not ``diverged``.
    true_class : int
        The held part's pose class (-1: not one part, or a pose no class covers).
    held_pose : (7,) float or None
        The held part's pose in the hand frame (m, wxyz), when one part is held.
    pose_error : (float, float) or None
        An accepted single part's pose error (m, rad), modulo symmetry.
    """

    outcome: Outcome
    true_class: int
    held_pose: list[float] | None
    pose_error: tuple[float, float] | None


def score_attempt(
    model: Any, att: Any, accept: bool, predicted_class: int, pose: NDArray[np.float64]
) -> Score:
    """Score one decision (``accept``, ``predicted_class``, estimated ``pose``) on the
    simulator's truth of attempt ``att``, in the pose classes of the fitted ``model``.

    The right pose is what evaluation counts as one (``localize.within_tolerance``).
    """
    from simplehands.geometry.poses import pose_error
    from simplehands.localize.localizer import assign_classes
    from simplehands.localize.poses import within_tolerance

    true_class = -1
    held = None
    if att.n_held == 1:
        held = att.object_poses[int(np.argmax(att.held))]
        true_class = int(assign_classes(model, held[None, :])[0])
    err = None
    pose_ok = False
    if accept and held is not None and np.all(np.isfinite(pose)):
        d, a = pose_error(pose, held, model.symmetry)
        err = (float(d), float(a))
        s = model.settings
        pose_ok = bool(
            within_tolerance(pose[None, :], held, model.symmetry, s.position_tol, s.angle_tol)[0]
        )
    outcome = decision_outcome(accept, att.n_held, true_class, predicted_class, pose_ok)
    held_list = None if held is None else [float(v) for v in held]
    return Score(outcome, true_class, held_list, err)


def rescore(record: Mapping[str, Any], position_tol: float, angle_tol: float) -> Outcome:
    """The outcome of a saved attempt record, from its own fields (an offline re-score).

    ``position_tol`` (m) and ``angle_tol`` (rad) are the campaign's pose-class
    tolerances; a saved accept's pose error (mm, deg) is compared with them, as
    :func:`score_attempt` compares the error when the record is made.
    """
    if record["outcome"] == Outcome.DIVERGED:
        return Outcome.DIVERGED
    mm, deg = record.get("pose_error_mm"), record.get("pose_error_deg")
    pose_ok = (
        mm is not None
        and deg is not None
        and mm <= 1e3 * position_tol
        and deg <= math.degrees(angle_tol)
    )
    return decision_outcome(
        bool(record["accept"]),
        int(record["n_held"]),
        int(record["true_class"]),
        int(record["pose_class"]),
        pose_ok,
    )


def decision_outcome(
    accept: bool, n_held: int, true_class: int, predicted_class: int, pose_ok: bool = False
) -> Outcome:
    """Which of the four outcomes a decision is (see the module docstring).

    ``pose_ok``: the pose estimate is within the class tolerances of the true pose
    (only meaningful when one part is held).
    """
    one = n_held == 1
    if accept:
        right = one and ((true_class >= 0 and predicted_class == true_class) or pose_ok)
        return Outcome.TRUE_ACCEPT if right else Outcome.FALSE_ACCEPT
    return Outcome.FALSE_REJECT if one and true_class >= 0 else Outcome.CORRECT_REJECT


def wilson_interval(successes: int, trials: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion.

    Returns ``(0, 1)`` for ``trials == 0`` (nothing is known).
    """
    if trials <= 0:
        return (0.0, 1.0)
    p = successes / trials
    z2 = z * z
    denom = 1.0 + z2 / trials
    centre = (p + z2 / (2 * trials)) / denom
    half = z * math.sqrt(p * (1 - p) / trials + z2 / (4 * trials * trials)) / denom
    # At 0 or n successes a bound is exactly 0 or 1 (rounding leaves 1 - 1e-16).
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == trials else min(1.0, centre + half)
    return (low, high)


#: Resamples of the trial bootstrap (its bounds move by about 0.3 points between
#: bootstrap seeds at 20 trials, far less than the interval's width).
BOOTSTRAP_RESAMPLES = 2000


def trial_bootstrap_interval(
    successes: NDArray[np.int_] | list[int], attempts: NDArray[np.int_] | list[int]
) -> tuple[float, float]:
    """95 % interval of success per attempt that treats the trial, not the attempt, as
    the independent unit.

    The attempts of one trial grasp one bin, so they are not independent: a bin that
    defeats one grasp tends to defeat the next, and the Wilson interval on attempts
    (which assumes independent attempts) is then too narrow. This resamples whole trials
    (a percentile bootstrap of the ratio sum(successes) / sum(attempts), ``scipy.stats.
    bootstrap``, a fixed seed so a summary is reproducible). Where every resample gives
    the same ratio (no success, or every attempt a success) it returns the Wilson
    interval of ``sum(successes)`` in ``len(trials)`` trials, the sample size that is
    really independent.

    Parameters
    ----------
    successes, attempts : sequence of int
        Per trial: true accepts, and attempts made.
    """
    from scipy.stats import bootstrap

    s = np.asarray(successes, dtype=float)
    a = np.asarray(attempts, dtype=float)
    n = len(s)
    if n < 2 or a.sum() == 0:
        return (0.0, 1.0)
    if s.sum() == 0 or s.sum() == a.sum():
        return wilson_interval(int(s.sum()), n)

    def ratio(s_: NDArray[Any], a_: NDArray[Any], axis: int = -1) -> NDArray[Any]:
        den = a_.sum(axis=axis)
        return np.where(den > 0, s_.sum(axis=axis) / np.maximum(den, 1), 0.0)

    res = bootstrap(
        (s, a),
        ratio,
        paired=True,
        vectorized=True,
        n_resamples=BOOTSTRAP_RESAMPLES,
        method="percentile",
        random_state=np.random.default_rng(0),
    )
    return (float(res.confidence_interval.low), float(res.confidence_interval.high))


def _ratio(a: float, b: float) -> float | None:
    return a / b if b else None


def summarize(records: Iterable[Mapping[str, Any]], trials: int) -> dict[str, Any]:
    """The campaign's numbers from its attempt records.

    Parameters
    ----------
    records : iterable of mapping
        One per attempt, with ``outcome``, ``sim_time`` (s), ``trial``,
        ``attempt`` (1-based within its trial), optionally ``closes`` (times the hand
        closed in the attempt, default 1) and, for accepted single parts,
        ``pose_error_mm`` / ``pose_error_deg``.
    trials : int
        Trials run (a trial may end without any accept).
    """
    recs = list(records)
    counts = {o: sum(1 for r in recs if r["outcome"] == o) for o in OUTCOMES}
    attempts = len(recs)
    successes = counts[Outcome.TRUE_ACCEPT]
    accepts = successes + counts[Outcome.FALSE_ACCEPT]
    sim_seconds = sum(float(r["sim_time"]) for r in recs)
    # Every close of the hand, given-up ones (a strategy's regrasps) included.
    closes = sum(int(r.get("closes", 1)) for r in recs)
    low, high = wilson_interval(successes, attempts)
    mm = sorted(r["pose_error_mm"] for r in recs if r.get("pose_error_mm") is not None)
    deg = sorted(r["pose_error_deg"] for r in recs if r.get("pose_error_deg") is not None)
    # Success against attempt number: of the trials that reached attempt k, how many
    # succeeded at it (the retry curve of the report).
    by_k: dict[int, list[int]] = {}
    for r in recs:
        by_k.setdefault(int(r["attempt"]), [0, 0])
        by_k[int(r["attempt"])][0] += 1
        by_k[int(r["attempt"])][1] += r["outcome"] == Outcome.TRUE_ACCEPT
    trials_done = len({r["trial"] for r in recs if r["outcome"] == Outcome.TRUE_ACCEPT})
    # Per trial (trials with no attempt count as 0 of 0), for the trial bootstrap.
    per_trial: dict[int, list[int]] = {t: [0, 0] for t in range(trials)}
    for r in recs:
        cell = per_trial.setdefault(int(r["trial"]), [0, 0])
        cell[0] += r["outcome"] == Outcome.TRUE_ACCEPT
        cell[1] += 1
    by_trial = trial_bootstrap_interval(
        [v[0] for v in per_trial.values()], [v[1] for v in per_trial.values()]
    )
    return {
        "trials": trials,
        "attempts": attempts,
        "successes": successes,
        "accepts": accepts,
        "success_per_attempt": _ratio(successes, attempts),
        "ci95": [low, high],
        "ci95_by_trial": list(by_trial),
        "false_accept_rate": _ratio(counts[Outcome.FALSE_ACCEPT], accepts),
        "trial_success_rate": _ratio(trials_done, trials),
        "attempts_per_success": _ratio(attempts, successes),
        "closes": closes,
        "success_per_close": _ratio(successes, closes),
        "sim_seconds": sim_seconds,
        "sim_seconds_per_success": _ratio(sim_seconds, successes),
        "outcomes": counts,
        "pose_error_mm_median": _median(mm),
        "pose_error_deg_median": _median(deg),
        "pose_error_mm_max": mm[-1] if mm else None,
        "pose_error_deg_max": deg[-1] if deg else None,
        "success_by_attempt": {
            str(k): {"attempts": v[0], "successes": v[1]} for k, v in sorted(by_k.items())
        },
    }


def _median(v: list[float]) -> float | None:
    if not v:
        return None
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])
