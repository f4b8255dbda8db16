"""The validators name the parameter, the value and what is allowed."""

from __future__ import annotations

import math

import pytest

from simplehands._atomic import atomic_path, write_text_atomic
from simplehands.errors import (
    ParameterError,
    check_int_range,
    check_positive,
    check_range,
)


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf, "x"])
def test_check_positive_rejects(bad: object) -> None:
    with pytest.raises(ParameterError, match=r"radius=.* expected a finite number"):
        check_positive("radius", bad)  # type: ignore[arg-type]


def test_check_range_message_names_interval() -> None:
    with pytest.raises(ParameterError, match=r"ratio=1\.5 is invalid: expected .* in \(0, 1\]"):
        check_range("ratio", 1.5, 0.0, 1.0, low_open=True)
    assert check_range("ratio", 1.0, 0.0, 1.0, low_open=True) == 1.0


def test_check_int_range() -> None:
    assert check_int_range("fingers", 3, 1) == 3
    with pytest.raises(ParameterError, match="fingers"):
        check_int_range("fingers", 0, 1)
    with pytest.raises(ParameterError, match="an integer"):
        check_int_range("fingers", 2.5, 1)  # type: ignore[arg-type]


def test_atomic_write_leaves_nothing_on_failure(tmp_path) -> None:  # type: ignore[no-untyped-def]
    target = tmp_path / "out.txt"
    write_text_atomic(target, "first")
    with pytest.raises(RuntimeError), atomic_path(target) as tmp:
        tmp.write_text("half")
        raise RuntimeError("crash")
    assert target.read_text() == "first"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.txt"]
