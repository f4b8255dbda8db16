"""Strategies: where and how each attempt is made (no simulation)."""

from __future__ import annotations

import numpy as np
import pytest

from simplehands.errors import ParameterError
from simplehands.tasks.binpick.strategy import (
    HEAP_CANDIDATES,
    MAX_REGRASPS,
    MEMORY,
    REGRASP_THRESHOLD,
    STRATEGIES,
    Observation,
    parse_compare,
    plan_attempt,
    preparation_name,
    regrasp_rule,
    table_plan,
)

LIMIT = 0.016  # m: about the default hand's room in the default bin


@pytest.mark.parametrize("strategy", STRATEGIES)
def test_plans_stay_where_the_hand_fits_and_are_seeded(strategy: str) -> None:
    for seed in range(20):
        a = plan_attempt(strategy, [], LIMIT, rng=np.random.default_rng(seed))
        b = plan_attempt(strategy, [], LIMIT, rng=np.random.default_rng(seed))
        assert a == b
        assert all(abs(v) <= LIMIT for v in a.xy)
        t = table_plan(strategy, LIMIT, rng=np.random.default_rng(seed))
        assert all(abs(v) <= LIMIT for v in t.xy)


def test_the_mixed_table_draws_the_four_paper_preparations_evenly() -> None:
    rng = np.random.default_rng(3)
    plans = [table_plan("mixed", LIMIT, rng=rng) for _ in range(4000)]
    kinds = np.array([2 * p.shake + p.sweep for p in plans])
    share = np.bincount(kinds, minlength=4) / len(plans)
    # Four equal shares of 4000 draws: the standard error is 0.0068; 5 sigma.
    assert np.all(np.abs(share - 0.25) < 0.035)
    # Swept grasps go over the heap (x at its end), the others anywhere.
    assert all(p.xy[0] == -LIMIT for p in plans if p.sweep)
    assert all(abs(v) <= LIMIT for p in plans for v in p.xy)


def test_paper_strategies_prepare_as_named() -> None:
    rng = np.random.default_rng(0)
    prep = {s: plan_attempt(s, [], LIMIT, rng=rng) for s in STRATEGIES[:4]}
    assert (prep["plain"].shake, prep["plain"].sweep) == (False, False)
    assert (prep["shake"].shake, prep["shake"].sweep) == (True, False)
    assert (prep["sweep"].shake, prep["sweep"].sweep) == (False, True)
    assert (prep["shake+sweep"].shake, prep["shake+sweep"].sweep) == (True, True)
    # After a sweep the grasp is over the heap at the -x end of the sweep (by default).
    assert prep["sweep"].xy[0] == -LIMIT and prep["shake+sweep"].xy[0] == -LIMIT
    moved = plan_attempt("sweep", [], LIMIT, rng=rng, heap_x=-0.01)
    assert moved.xy[0] == -0.01


def test_adaptive_sweeps_and_avoids_the_empty_spots_of_the_heap() -> None:
    rng = np.random.default_rng(1)
    hx = -LIMIT + 0.004
    step = 2 * LIMIT / (HEAP_CANDIDATES - 1)
    # Whatever the last reading, it shakes, sweeps and grasps over the heap.
    for count, accepted in ((0, False), (1, False), (2, False), (1, True)):
        plan = plan_attempt(
            "adaptive", [Observation((hx, 0.0), count, accepted, True)], LIMIT, rng=rng, heap_x=hx
        )
        assert (plan.shake, plan.sweep, plan.xy[0]) == (True, True, hx)
    # An empty grasp at one end of the heap: the other end next.
    far = plan_attempt(
        "adaptive", [Observation((hx, LIMIT), 0, False, True)], LIMIT, rng=rng, heap_x=hx
    )
    assert far.xy == (hx, pytest.approx(-LIMIT))
    # Empty grasps at both ends: the middle.
    hist = [Observation((hx, LIMIT), 0, False, True), Observation((hx, -LIMIT), 0, False, True)]
    mid = plan_attempt("adaptive", hist, LIMIT, rng=rng, heap_x=hx)
    assert mid.xy == (hx, pytest.approx(0.0, abs=step))
    # A grasp that held something says nothing against its spot: no memory of it.
    held = [Observation((hx, LIMIT), 1, False, True)]
    spots = {
        plan_attempt("adaptive", held, LIMIT, rng=np.random.default_rng(s), heap_x=hx).xy[1]
        for s in range(40)
    }
    assert max(spots) == pytest.approx(LIMIT)  # any spot of the heap, that one included
    # Only the last MEMORY attempts count.
    old = [Observation((hx, LIMIT), 0, False, True)] + [
        Observation((hx, -LIMIT), 1, True, True)
    ] * MEMORY
    spots = {
        plan_attempt("adaptive", old, LIMIT, rng=np.random.default_rng(s), heap_x=hx).xy[1]
        for s in range(40)
    }
    assert max(spots) == pytest.approx(LIMIT)


def test_compare_lists() -> None:
    assert parse_compare("all") == STRATEGIES
    assert parse_compare("plain, shake") == ("plain", "shake")
    for bad in ("plain,jiggle", "", "plain,plain"):
        with pytest.raises(ParameterError):
            parse_compare(bad)


def test_regrasp_shakes_sweeps_and_may_give_its_grasp_up() -> None:
    rng = np.random.default_rng(5)
    hx = -LIMIT + 0.004
    for _ in range(50):
        p = plan_attempt("regrasp", [], LIMIT, rng=rng, heap_x=hx)
        assert p.shake and p.sweep and p.xy[0] == hx and abs(p.xy[1]) <= LIMIT
        assert p.regrasps == MAX_REGRASPS >= 1
        # Its training grasps are single closes over the heap.
        t = table_plan("regrasp", LIMIT, rng=rng, heap_x=hx)
        assert t.shake and t.sweep and t.xy[0] == hx and t.regrasps == 0
    # No other strategy gives a grasp up.
    for s in STRATEGIES:
        if s != "regrasp":
            assert plan_attempt(s, [], LIMIT, rng=rng).regrasps == 0


def test_preparation_names() -> None:
    assert [preparation_name(a, b) for a in (False, True) for b in (False, True)] == [
        "none",
        "sweep",
        "shake",
        "shake+sweep",
    ]


def test_the_regrasp_rule_lifts_at_the_threshold_and_else_tries_the_heap() -> None:
    class Fixed:
        def __init__(self, p: float) -> None:
            self.p = p

        def p_one(self, enc: np.ndarray) -> np.ndarray:
            return np.array([self.p])

    hx = -LIMIT + 0.004
    enc = np.full(5, 0.5)
    assert regrasp_rule(Fixed(0.6), LIMIT, hx, np.random.default_rng(0), 0.6)(enc) is None
    spots = [
        regrasp_rule(Fixed(0.59), LIMIT, hx, np.random.default_rng(s), 0.6)(enc) for s in range(30)
    ]
    assert all(p is not None and p[0] == hx and abs(p[1]) <= LIMIT for p in spots)
    assert len({p[1] for p in spots if p is not None}) == 30  # blind: random along the heap
    # The default threshold is the strategy's.
    assert regrasp_rule(Fixed(REGRASP_THRESHOLD), LIMIT, hx, np.random.default_rng(0))(enc) is None
