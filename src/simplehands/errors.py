"""The project's exceptions and the small validators that raise them.

Every error a user can cause is a :class:`SimpleHandsError`; the CLI turns it into one
line on stderr and exit code 2. Bad parameters name the parameter, the value and what
is allowed (``ParameterError``).
"""

from __future__ import annotations

import math
from dataclasses import MISSING, dataclass, field, fields
from typing import Any


class SimpleHandsError(ValueError):
    """Base class of every error a user of simplehands can cause."""


class SimpleHandsWarning(UserWarning):
    """A result that is valid but weaker than asked for (e.g. a model that never accepts).

    The CLI prints it as one line on stderr; tests that expect it say so with
    ``pytest.warns``.
    """


class ParameterError(SimpleHandsError):
    """A parameter outside its valid range.

    Parameters
    ----------
    name : str
        The parameter, as the user spells it (``"ratio"``, ``"--radius"``).
    value : object
        The offending value.
    allowed : str
        What is allowed, e.g. ``"a finite number in (0, 1]"``.
    """

    def __init__(self, name: str, value: Any, allowed: str) -> None:
        self.name = name
        self.value = value
        self.allowed = allowed
        super().__init__(f"{name}={value!r} is invalid: expected {allowed}")


def check_finite(name: str, value: float) -> float:
    """Return ``value`` as a float, or raise if it is NaN or infinite."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(name, value, "a finite number") from None
    if not math.isfinite(v):
        raise ParameterError(name, value, "a finite number")
    return v


def check_positive(name: str, value: float) -> float:
    """Return ``value`` as a float, or raise unless it is finite and > 0."""
    v = check_finite(name, value)
    if v <= 0.0:
        raise ParameterError(name, value, "a finite number > 0")
    return v


def check_nonnegative(name: str, value: float) -> float:
    """Return ``value`` as a float, or raise unless it is finite and >= 0."""
    v = check_finite(name, value)
    if v < 0.0:
        raise ParameterError(name, value, "a finite number >= 0")
    return v


def check_range(
    name: str,
    value: float,
    low: float,
    high: float,
    *,
    low_open: bool = False,
    high_open: bool = False,
) -> float:
    """Return ``value`` as a float, or raise unless it lies in the given interval."""
    v = check_finite(name, value)
    lo_ok = v > low if low_open else v >= low
    hi_ok = v < high if high_open else v <= high
    if not (lo_ok and hi_ok):
        interval = f"{'(' if low_open else '['}{low:g}, {high:g}{')' if high_open else ']'}"
        raise ParameterError(name, value, f"a finite number in {interval}")
    return v


def check_int_range(name: str, value: int, low: int, high: int | None = None) -> int:
    """Return ``value`` as an int, or raise unless ``low <= value <= high``."""
    if isinstance(value, bool) or not isinstance(value, int | float) or int(value) != value:
        raise ParameterError(name, value, "an integer")
    v = int(value)
    if v < low or (high is not None and v > high):
        allowed = f"an integer >= {low}" if high is None else f"an integer in [{low}, {high}]"
        raise ParameterError(name, value, allowed)
    return v


@dataclass(frozen=True, slots=True)
class Rule:
    """What one field of a spec may hold, checked by :func:`check_fields`.

    Attached to a dataclass field with :func:`checked` (``field(metadata=...)``), so
    that a spec states its bounds beside its fields and one function checks them all
    instead of a ``check_*`` call per field in every ``__post_init__``.

    Parameters
    ----------
    kind : {"int", "number", "choice"}
        An integer (not a bool), a finite number, or one of ``choices``.
    low, high : float or None
        Bounds, inclusive unless ``low_open`` / ``high_open``; ``None``: unbounded.
    choices : tuple of str
        The allowed values of a ``"choice"``.
    allowed : str
        What the error says is allowed; ``""``: written from the bounds.
    """

    kind: str
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    choices: tuple[str, ...] = ()
    allowed: str = ""

    def describe(self) -> str:
        """What is allowed, as the error message says it."""
        if self.allowed:
            return self.allowed
        if self.kind == "choice":
            return f"one of {', '.join(self.choices)}"
        noun = "an integer" if self.kind == "int" else "a number"
        if self.low is not None and self.high is not None:
            lo, hi = ("(" if self.low_open else "["), (")" if self.high_open else "]")
            # Integer bounds in full (1e+08 reads as a float).
            low, high = (
                (f"{self.low:.0f}", f"{self.high:.0f}")
                if self.kind == "int"
                else (f"{self.low:g}", f"{self.high:g}")
            )
            return f"{noun} in {lo}{low}, {high}{hi}"
        if self.low is not None:
            op = ">" if self.low_open else ">="
            noun = "an integer" if self.kind == "int" else "a finite number"
            return f"{noun} {op} {self.low:g}"
        return "a finite number" if self.kind == "number" else noun

    def ok(self, value: Any) -> bool:
        """Whether ``value`` satisfies the rule."""
        if self.kind == "choice":
            return isinstance(value, str) and value in self.choices
        if isinstance(value, bool):
            return False
        if self.kind == "int" and not isinstance(value, int):
            return False
        if not isinstance(value, int | float) or not math.isfinite(value):
            return False
        if self.low is not None and (value <= self.low if self.low_open else value < self.low):
            return False
        return not (
            self.high is not None and (value >= self.high if self.high_open else value > self.high)
        )


def checked(rule: Rule | None, default: Any = MISSING, *, help: str = "", **kwargs: Any) -> Any:
    """A dataclass ``field`` carrying ``rule`` for :func:`check_fields` and its ``help``.

    The help text (one line, what the field means and its unit) is what the CLI's
    option for the field says (``simplehands.cli.fields``); ``rule=None``: unchecked.
    """
    return field(default=default, metadata={"rule": rule, "help": help}, **kwargs)


def check_fields(spec: Any, prefix: str = "") -> None:
    """Raise :class:`ParameterError` for the first field of ``spec`` that breaks its rule.

    The error names the field as ``prefix + name`` (e.g. ``"sampler.kind"``).
    """
    for f in fields(spec):
        rule = f.metadata.get("rule")
        if rule is not None:
            value = getattr(spec, f.name)
            if not rule.ok(value):
                raise ParameterError(prefix + f.name, value, rule.describe())
