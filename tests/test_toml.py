"""The package's TOML writer against tomllib (reading) and tomli-w (another writer)."""

from __future__ import annotations

import math
import tomllib

import pytest
import tomli_w
from hypothesis import given, settings
from hypothesis import strategies as st

from simplehands._toml import dumps_table
from simplehands.errors import SimpleHandsError
from simplehands.hands.simple_hand import SimpleHandSpec, bin_hand

scalars = st.one_of(
    st.booleans(),
    st.integers(-(2**63), 2**63 - 1),
    st.floats(allow_nan=False),
    st.text(),
)
tables = st.dictionaries(
    st.from_regex(r"[a-z][a-z0-9_]{0,10}", fullmatch=True),
    st.one_of(scalars, st.lists(scalars, max_size=4)),
    max_size=6,
)


@settings(deadline=None)  # timing is not under test; the machine is shared
@given(tables)
def test_what_it_writes_reads_back_as_tomli_w_writes_it(data: dict[str, object]) -> None:
    ours = tomllib.loads(dumps_table("t", data))
    assert ours == tomllib.loads(tomli_w.dumps({"t": data}))
    assert ours == {"t": data}


def test_nan_and_inf_are_written() -> None:
    back = tomllib.loads(dumps_table("t", {"a": math.inf, "b": -math.inf, "c": math.nan}))["t"]
    assert back["a"] == math.inf and back["b"] == -math.inf and math.isnan(back["c"])


def test_hand_specs_round_trip() -> None:
    for hand in (SimpleHandSpec(), bin_hand()):
        assert SimpleHandSpec.from_toml(hand.to_toml()) == hand


def test_what_it_cannot_write_is_an_error() -> None:
    with pytest.raises(SimpleHandsError, match="TOML"):
        dumps_table("t", {"a": {"nested": 1}})
    with pytest.raises(SimpleHandsError, match="key"):
        dumps_table("t", {"a b": 1})
