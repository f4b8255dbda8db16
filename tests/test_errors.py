"""The validators name the parameter, the value and what is allowed."""

from __future__ import annotations

import math
from dataclasses import dataclass

import pytest

from simplehands._atomic import atomic_path, write_text_atomic
from simplehands.errors import (
    ParameterError,
    Rule,
    check_fields,
    check_int_range,
    check_positive,
    check_range,
    checked,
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


@dataclass(frozen=True)
class _Spec:
    count: int = checked(Rule("int", 1, 9), 1)
    share: float = checked(Rule("number", 0.0, 1.0, high_open=True), 0.5)
    gap: float = checked(Rule("number", 0.0, low_open=True), 1.0)
    kind: str = checked(Rule("choice", choices=("a", "b")), "a")
    free: float = 0.0  # no rule: never checked

    def __post_init__(self) -> None:
        check_fields(self, "spec.")


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"count": 0}, "spec.count=0 is invalid: expected an integer in [1, 9]"),
        ({"count": True}, "spec.count=True is invalid: expected an integer in [1, 9]"),
        ({"count": 2.0}, "spec.count=2.0 is invalid: expected an integer in [1, 9]"),
        ({"share": 1.0}, "spec.share=1.0 is invalid: expected a number in [0, 1)"),
        ({"share": math.nan}, "spec.share=nan is invalid: expected a number in [0, 1)"),
        ({"gap": 0.0}, "spec.gap=0.0 is invalid: expected a finite number > 0"),
        ({"gap": math.inf}, "spec.gap=inf is invalid: expected a finite number > 0"),
        ({"kind": "c"}, "spec.kind='c' is invalid: expected one of a, b"),
    ],
)
def test_field_rules_name_the_field_value_and_bounds(
    change: dict[str, object], message: str
) -> None:
    with pytest.raises(ParameterError) as err:
        _Spec(**change)  # type: ignore[arg-type]
    assert str(err.value) == message


def test_values_inside_every_rule_pass() -> None:
    assert _Spec(count=9, share=0.0, gap=1e-9, kind="b", free=math.nan).count == 9
