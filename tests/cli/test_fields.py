"""Options built from spec fields: one default, one help text, one set of bounds."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, fields

import click
import pytest
from click.testing import CliRunner

from simplehands.cli.fields import field_default, field_option
from simplehands.cli.localize_cmds import _settings, fit
from simplehands.cli.main import cli, main
from simplehands.cli.table_cmds import build
from simplehands.errors import ParameterError, Rule, check_fields, checked
from simplehands.localize.settings import LocalizerSettings
from simplehands.tables.spec import TableSpec

#: Option (dest) of ``table build`` -> the TableSpec field it overrides.
TABLE_FIELDS = {
    "objects": "objects",
    "scene": "scene",
    "generator": "generator",
    "samples": "samples",
    "seed": "seed",
    "chunk_size": "chunk_size",
    "friction": "friction",
}
#: Option (dest) of ``localize fit`` -> the LocalizerSettings field it sets.
LOCALIZE_FIELDS = {
    "neighbors": "n_neighbors",
    "threshold": "threshold",
    "position_tol": "position_tol",
    "angle_tol": "angle_tol",
    "use_load": "use_load",
    "min_class_size": "min_class_size",
}


def _options(command: click.Command) -> dict[str, click.Option]:
    return {p.name: p for p in command.params if isinstance(p, click.Option) and p.name}


def _help(*args: str) -> str:
    result = CliRunner().invoke(cli, [*args, "--help"], terminal_width=200)
    assert result.exit_code == 0, result.output
    return " ".join(result.output.split())  # click wraps lines


def _field_help(spec: type, name: str) -> str:
    return str(next(f for f in fields(spec) if f.name == name).metadata["help"]).rstrip(".")


def test_table_build_shows_the_spec_defaults_and_help_and_leaves_the_config_alone() -> None:
    opts, page, spec = _options(build), _help("table", "build"), TableSpec()
    for dest, name in TABLE_FIELDS.items():
        # None: not given, so a CONFIG file's value (or the spec's default) stands.
        assert opts[dest].default is None, dest
        value = getattr(spec, name)
        assert f"{_field_help(TableSpec, name)}" in page, name
        assert f"[default: {value}]" in page, name
        assert str(value) == str(field_default(TableSpec, name)), name


def test_localize_fit_defaults_are_the_settings_defaults() -> None:
    opts, page = _options(fit), _help("localize", "fit")
    for name in LOCALIZE_FIELDS.values():
        assert _field_help(LocalizerSettings, name) in page, name
    defaults = {dest: opts[dest].default for dest in LOCALIZE_FIELDS}
    assert defaults["angle_tol"] == 10.0  # degrees on the command line, radians inside
    assert _settings(**defaults) == LocalizerSettings()


def test_bounds_come_from_the_rule(capsys: pytest.CaptureFixture[str]) -> None:
    def refused(*args: str) -> str:
        with pytest.raises(SystemExit) as exc:
            main(list(args))
        err = capsys.readouterr().err
        assert exc.value.code == 2 and err.count("\n") == 1, err
        return err

    big = refused("table", "build", "--out", "x", "--samples", str(10**8 + 1))
    assert "--samples=100000001 is invalid: expected an integer in [1, 100000000]" in big
    assert "--chunk-size=100001 " in refused(
        "table", "build", "--out", "x", "--chunk-size", "100001"
    )
    # The spec's friction is in [0, 10): 10 is refused by the option already.
    assert "--scene-friction='10' is invalid: expected a finite number in [0, 10)" in refused(
        "table", "build", "--out", "x", "--friction", "10"
    )
    tol = refused("localize", "fit", "t", "--out", "m.npz", "--position-tol", "0")
    assert "--position-tol='0' is invalid: expected a finite number in (0, inf) (m)" in tol


@dataclass(frozen=True)
class _Spec:
    count: int = checked(Rule("int", 1, 9), 3, help="How many.")
    width: float = checked(Rule("number", 0.0, math.pi, low_open=True), 0.5, help="Wide.")
    loud: bool = checked(None, False, help="Shout.")
    plain: int = 7

    def __post_init__(self) -> None:
        check_fields(self)


@pytest.mark.parametrize(
    ("args", "expect"),
    [
        ([], {"count": 3, "width": math.degrees(0.5), "loud": False, "plain": 7}),
        (["--count", "9", "--width", "180", "--loud"], {"count": 9, "width": 180.0, "loud": True}),
    ],
)
def test_field_option_defaults_flags_and_units(args: list[str], expect: dict[str, object]) -> None:
    @click.command()
    @field_option(_Spec, "count")
    @field_option(_Spec, "width", to_cli=math.degrees, unit="deg")
    @field_option(_Spec, "loud")
    @field_option(_Spec, "plain")
    def show(**kw: object) -> None:
        click.echo(json.dumps(kw))

    result = CliRunner().invoke(show, args)
    assert result.exit_code == 0, result.output
    got = json.loads(result.output)
    assert {k: got[k] for k in expect} == pytest.approx(expect)
    with pytest.raises(ParameterError, match=r"--width='181' .* in \(0, 180\] \(deg\)"):
        CliRunner().invoke(show, ["--width", "181"], catch_exceptions=False)
    page = " ".join(CliRunner().invoke(show, ["--help"]).output.split())
    assert "Wide, deg. [default: 28.6478897565]" in page and "How many. [default: 3]" in page
