"""Click options built from the fields of a frozen spec, so a default lives in one place.

A spec field states its default, its help text and its bounds (a
:class:`~simplehands.errors.Rule`, attached with :func:`~simplehands.errors.checked`);
:func:`field_option` turns the field into a ``click.option`` with that default, that help
and a parameter type with those bounds (:class:`~simplehands.cli.guard.BoundedInt`,
:class:`~simplehands.cli.guard.FiniteFloat`), instead of the CLI repeating each of them.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any, TypeVar

import click

from simplehands.cli.guard import BoundedInt, FiniteFloat
from simplehands.errors import Rule

F = TypeVar("F", bound=Callable[..., Any])

#: Integer options without an upper bound stay exact in JSON and Parquet (int64).
_INT_MAX = 2**63 - 1


def spec_field(spec: type[Any], name: str) -> dataclasses.Field[Any]:
    """The dataclass field ``name`` of ``spec`` (a programming error if it has none)."""
    for f in dataclasses.fields(spec):
        if f.name == name:
            return f
    raise AttributeError(f"{spec.__name__} has no field {name!r}")


def field_default(spec: type[Any], name: str) -> Any:
    """The default value of field ``name`` of ``spec`` (its factory's value if it has one)."""
    f = spec_field(spec, name)
    if f.default_factory is not dataclasses.MISSING:
        return f.default_factory()
    if f.default is dataclasses.MISSING:
        raise AttributeError(f"{spec.__name__}.{name} has no default")
    return f.default


def rule_type(
    rule: Rule | None, to_cli: Callable[[float], float] | None = None, unit: str = ""
) -> BoundedInt | FiniteFloat | None:
    """The click parameter type that checks ``rule`` (``None``: no rule, no type).

    ``to_cli`` maps a bound from the field's unit to the option's (e.g. radians to
    degrees) and ``unit`` names the option's unit in its error messages.
    """
    if rule is None or rule.kind == "choice":
        return None  # choices are checked by the spec, which knows registered names
    if rule.kind == "int":
        low = -_INT_MAX - 1 if rule.low is None else int(rule.low)
        return BoundedInt(low, _INT_MAX if rule.high is None else int(rule.high))
    conv = to_cli or (lambda v: v)
    return FiniteFloat(
        None if rule.low is None else conv(rule.low),
        None if rule.high is None else conv(rule.high),
        low_open=rule.low_open,
        high_open=rule.high_open,
        unit=unit,
    )


def field_option(
    spec: type[Any],
    name: str,
    *decls: str,
    override: bool = False,
    to_cli: Callable[[float], float] | None = None,
    unit: str = "",
    **kwargs: Any,
) -> Callable[[F], F]:
    """A ``click.option`` for field ``name`` of the frozen dataclass ``spec``.

    Parameters
    ----------
    spec : type
        A frozen spec dataclass (``TableSpec``, ``LocalizerSettings``, ...).
    name : str
        The field.
    *decls : str
        The option's names (``"--neighbors"``); default: ``--`` and the field's name
        with dashes. A bool field is a flag.
    override : bool
        The option overrides a value that may also come from elsewhere (a config
        file): its default is ``None`` (not given) and its help shows the field's
        default, the one that applies when neither sets it.
    to_cli : callable, optional
        Maps the field's value and bounds to the option's unit (``math.degrees``).
    unit : str
        The option's unit, appended to the field's help and named in its errors.
    **kwargs
        Passed to ``click.option`` (they win over what the field says).
    """
    f = spec_field(spec, name)
    default = field_default(spec, name)
    if to_cli is not None:
        # Round-off of the unit change (radians(10) in degrees) is not a real default.
        default = float(f"{to_cli(default):.12g}")
    text = f.metadata.get("help") or ""
    if unit and text:
        text = f"{text.rstrip('.')}, {unit}."  # the option's unit, not the field's
    opts: dict[str, Any] = {"help": text or None}
    if isinstance(default, bool):
        opts |= {"is_flag": True, "default": None if override else default}
    else:
        kind = rule_type(f.metadata.get("rule"), to_cli, unit)
        opts |= {"type": kind} if kind is not None else {}
        if override:
            # click shows a text ``show_default`` in parentheses, as a description;
            # the value itself goes into the help as click would show a default.
            shown = f"[default: {_shown(default)}]"
            opts |= {"default": None, "help": f"{text}  {shown}" if text else shown}
        else:
            opts |= {"default": default, "show_default": True}
    names = decls or ("--" + name.replace("_", "-"),)
    return click.option(*names, **(opts | kwargs))


def _shown(default: Any) -> str:
    """The default as ``--help`` shows it (``show_default`` given as text)."""
    return str(default.value if hasattr(default, "value") else default)
