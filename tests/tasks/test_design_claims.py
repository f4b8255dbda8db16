"""Reduced-scale checks of the design study's headline claims (docs/guide/design.md).

Bin outcomes are chaotic and differ across CPUs, so each claim is a bound on a count
over several bins, chosen so that a design at the measured rate fails it with a
probability of about 2 % or less (binomial tails stated beside each bound), while a
regression of capture (a hand that stops holding single parts, or a frictionless
three-finger hand that starts holding them) fails it.
"""

from __future__ import annotations

from simplehands.hands.registry import resolve_hand
from simplehands.tasks.design.evaluate import evaluate_design

#: Six study bins, each grasped plain and after shake+sweep: 12 grasps a design.
SEEDS = range(6)
GRASPS = 2 * len(SEEDS)


def _one_held(design_name: str, **hand: float | int) -> int:
    d = resolve_hand(design_name)
    if hand:
        d = d.with_hand(**hand)
    s = evaluate_design(d, SEEDS)
    return round((s["p_one_plain"] + s["p_one_shake_sweep"]) * len(SEEDS))


def test_a_frictionless_three_finger_hand_rarely_holds_one_part() -> None:
    # Measured: none in the search at friction 0; 1-2 % of grasps pooled over
    # the study's 16 three-finger trials below friction 0.1 (docs/guide/design.md). At
    # a true rate of 5 % the chance of more than 2 of 12 is 2 %.
    assert _one_held("bin", n_fingers=3, friction=0.0) <= 2


def test_the_bin_hand_holds_one_part_in_a_fair_share_of_grasps() -> None:
    # Measured: 65 % of 20 shake+sweep grasps (benchmarks/runs/contacts/
    # depth_bin_dt2ms.json), 13 of 20 on fresh bins (benchmarks/results/
    # design_reference.json); at a true rate of 50 % the chance of fewer than 3 of 12
    # is 2 %.
    assert _one_held("bin") >= 3
