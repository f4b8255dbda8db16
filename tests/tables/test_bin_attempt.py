"""The ``bin_attempt`` generator's preparation mix, as data in the spec (no simulation).

The campaign's strategies plan training grasps with
``tasks.binpick.strategy.table_plan``; the table layer draws them from the spec's
``preparations``. Both must make the same draws from the same generator, or the bin
tables a campaign learns from would change; the rows of whole tables were compared
against the former generators when the generator moved (identical).
"""

from __future__ import annotations

import numpy as np
import pytest

from simplehands.errors import ParameterError
from simplehands.tables.generators.bin_attempt import draw_preparation, draw_spot
from simplehands.tables.spec import PREPARATIONS, TableSpec
from simplehands.tasks.binpick.strategy import STRATEGIES, preparation_name, table_plan
from simplehands.tasks.binpick.tables import TABLE_PREPARATIONS, table_spec

LIMIT, HEAP_X = 0.05, -0.03


@pytest.mark.parametrize("strategy", [*STRATEGIES, "mixed"])
def test_the_spec_mix_draws_what_the_strategy_plans(strategy: str) -> None:
    for seed in range(300):
        a, b = np.random.default_rng(seed), np.random.default_rng(seed)
        plan = table_plan(strategy, LIMIT, rng=a, heap_x=HEAP_X)
        prep = draw_preparation(TABLE_PREPARATIONS[strategy], rng=b)
        xy = draw_spot(prep, LIMIT, HEAP_X, rng=b)
        assert prep == preparation_name(plan.shake, plan.sweep)
        assert xy == plan.xy
        # Both generators are left in the same state: later draws agree too.
        assert a.integers(2**31) == b.integers(2**31)


def test_the_mixed_table_holds_the_four_preparations() -> None:
    spec = table_spec("mixed", objects="cylinder:6", samples=10, seed=0, hand={}, friction=0.3)
    assert spec.generator == "bin_attempt"
    assert spec.preparations == PREPARATIONS
    assert TableSpec.from_dict(spec.to_dict()) == spec


def test_preparations_are_validated() -> None:
    with pytest.raises(ParameterError, match="preparations='stir'"):
        TableSpec(scene="bin", generator="bin_attempt", preparations=("stir",))
    with pytest.raises(ParameterError, match="preparations"):
        TableSpec(scene="bin", generator="bin_attempt")
    with pytest.raises(ParameterError, match="scene='palm'"):
        TableSpec(scene="palm", generator="bin_attempt", preparations=("none",))
    with pytest.raises(ParameterError, match="preparations"):
        TableSpec(scene="bin", generator="dynamic", preparations=("none",))


def test_other_specs_read_and_hash_as_before_the_field() -> None:
    # A spec without preparations leaves the key out, so stored specs and digests of
    # tables built before the field existed are unchanged (resume compares digests).
    spec = TableSpec(objects="sphere", samples=10, seed=3)
    assert "preparations" not in spec.to_dict()
    assert TableSpec.from_dict(spec.to_dict()).digest == spec.digest
