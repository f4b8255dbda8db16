"""The CLI's input boundary under generated input: one line and exit 2, or a valid run.

Each property drives a real command with generated option values (and generated
config files), with the work itself replaced by a stub: a value is either refused
before any work, as one ``simplehands: error:`` line with exit code 2, or it reaches
the work as a value inside the documented bounds. Never a traceback, never a NaN or
an out-of-range number passed on.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from simplehands.cli.guard import SEED, FiniteFloat
from simplehands.cli.main import main
from simplehands.errors import ParameterError

SETTINGS = settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)


class Reached(Exception):
    """The stub of the work: the input was accepted."""

    def __init__(self, **kw: Any) -> None:
        super().__init__("reached the work")
        self.kw = kw


def run(capsys: pytest.CaptureFixture[str], argv: list[str]) -> tuple[str, Any]:
    """("refused", stderr) or ("accepted", what reached the work)."""
    try:
        main(argv)
    except Reached as got:
        capsys.readouterr()
        return "accepted", got.kw
    except SystemExit as exc:
        err = capsys.readouterr().err
        assert exc.code == 2, err
        lines = err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("simplehands: error: "), err
        return "refused", lines[0]
    pytest.fail("the command neither refused the input nor reached the work")


#: Text a user might type where a number belongs.
NUMBERISH = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-(2**70), 2**70).map(str),
    st.sampled_from(["nan", "-nan", "inf", "-inf", "1e400", "", " ", "1,5", "0x10", "1_0", "½"]),
    st.text(max_size=8),
)


@given(value=NUMBERISH, low=st.floats(-10, 10), span=st.floats(0, 10))
def test_finite_float_returns_a_finite_value_in_range_or_fails(
    value: str, low: float, span: float
) -> None:
    t = FiniteFloat(low, low + span)
    try:
        v = t.convert(value, None, None)
    except ParameterError as exc:
        assert "expected a finite number in" in str(exc) and "\n" not in str(exc)
        return
    assert math.isfinite(v) and low <= v <= low + span


@given(value=NUMBERISH)
def test_a_seed_is_an_integer_from_0_to_2_63(value: str) -> None:
    try:
        v = SEED.convert(value, None, None)
    except ParameterError as exc:
        assert "expected an integer in [0, " in str(exc)
        return
    assert isinstance(v, int) and 0 <= v < 2**63


# --------------------------------------------------------------------- binpick
BINPICK_NUMBERS = {
    "--trials": (1, 10**6),
    "--attempts": (1, 1000),
    "--seed": (0, 2**63 - 1),
    "--table-samples": (10, 10**7),
    "--threshold": (0.0, 1.0),
    # The parts' and bin's friction (``--friction`` is its old name).
    "--scene-friction": (0.0, 10.0),
    "--hand-friction": (0.0, 10.0),
    "--workers": (0, 512),
}


@pytest.fixture
def no_campaign(monkeypatch: pytest.MonkeyPatch) -> None:
    import simplehands.tasks.binpick as bp

    def stub(spec: Any, strategies: Any, **kw: Any) -> None:
        raise Reached(spec=spec, workers=kw["workers"])

    monkeypatch.setattr(bp, "run_comparison", stub)


@SETTINGS
@given(option=st.sampled_from(sorted(BINPICK_NUMBERS)), value=NUMBERISH)
def test_binpick_numbers_are_bounded_before_any_work(
    no_campaign: None,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    option: str,
    value: str,
) -> None:
    argv = ["binpick", "--objects", "cylinder:3", "--report", str(tmp_path / "r"),
            "--cache", str(tmp_path / "c"), option, value]  # fmt: skip
    outcome, got = run(capsys, argv)
    if outcome == "refused":
        assert f"{option}=" in got
        return
    low, high = BINPICK_NUMBERS[option]
    field = option.lstrip("-").replace("-", "_")
    spec = got["spec"]
    read = {
        "workers": lambda: got["workers"],
        "scene_friction": lambda: spec.friction,
        "hand_friction": lambda: spec.design["hand"]["friction"],
    }
    v = read[field]() if field in read else getattr(spec, field)
    assert v is not None and low <= v <= high
    if isinstance(v, float):
        assert math.isfinite(v)


#: Words of the object grammar, mixed with noise.
OBJECT_WORDS = st.sampled_from(
    ["cylinder", "sphere", "box", "prism345", "teapot", "mesh", "prism", ":", ",", "3", "0",
     "-1", "x", "1e9", "99999999999", " ", "", "nan", "2"]
)  # fmt: skip


@SETTINGS
@given(words=st.lists(OBJECT_WORDS, max_size=6))
def test_the_object_grammar_refuses_in_one_line(
    no_campaign: None, tmp_path: Path, capsys: pytest.CaptureFixture[str], words: list[str]
) -> None:
    text = "".join(words)
    argv = ["binpick", "--objects", text, "--report", str(tmp_path / "r"),
            "--cache", str(tmp_path / "c")]  # fmt: skip
    outcome, got = run(capsys, argv)
    if outcome == "accepted":
        from simplehands.geometry.catalog import parse_object_counts

        parts = parse_object_counts(got["spec"].objects)
        assert parts and all(n >= 1 for _, n in parts)


# ----------------------------------------------------------------- table build
@pytest.fixture
def no_build(monkeypatch: pytest.MonkeyPatch) -> None:
    import simplehands.tables.build as tb

    def stub(spec: Any, out_dir: Any, **kw: Any) -> None:
        raise Reached(spec=spec)

    monkeypatch.setattr(tb, "build_table", stub)


TABLE_NUMBERS = ["--samples", "--seed", "--chunk-size", "--friction", "--radius", "--workers"]


@SETTINGS
@given(option=st.sampled_from(TABLE_NUMBERS), value=NUMBERISH)
def test_table_build_numbers_are_bounded_before_any_work(
    no_build: None, tmp_path: Path, capsys: pytest.CaptureFixture[str], option: str, value: str
) -> None:
    argv = ["table", "build", "--out", str(tmp_path / "t"), "--object", "sphere", option, value]
    outcome, got = run(capsys, argv)
    if outcome == "accepted":
        spec = got["spec"]
        assert spec.samples >= 1 and spec.chunk_size >= 1 and spec.seed >= 0
        assert math.isfinite(spec.friction) and spec.friction >= 0


#: TOML values of every kind, for known and unknown keys.
TOML_VALUES = st.one_of(
    st.integers(-(2**63), 2**63 - 1),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=10),
    st.booleans(),
    st.lists(st.integers(-5, 5), max_size=3),
    st.dictionaries(st.sampled_from(["kind", "radius", "x"]), st.integers(-3, 3), max_size=2),
)
TOML_KEYS = st.sampled_from(
    ["samples", "seed", "chunk_size", "friction", "scene", "objects", "generator", "sampler",
     "hand", "episode", "object_overrides", "samplez", "unknown", "refine"]
)  # fmt: skip


@SETTINGS
@given(doc=st.dictionaries(TOML_KEYS, TOML_VALUES, max_size=4))
def test_a_generated_config_is_refused_in_one_line_or_valid(
    no_build: None, tmp_path: Path, capsys: pytest.CaptureFixture[str], doc: dict[str, Any]
) -> None:
    config = tmp_path / "c.toml"
    config.write_text(tomli_w.dumps(doc))
    outcome, got = run(capsys, ["table", "build", str(config), "--out", str(tmp_path / "t")])
    if outcome == "accepted":
        spec = got["spec"]
        assert spec.samples >= 1 and spec.seed >= 0 and math.isfinite(spec.friction)


@pytest.mark.parametrize(
    "content",
    [b"\xff\xfe\x00", b"samples = [", b"", b"\x00" * 10],
    ids=["not-utf8", "bad-toml", "empty", "nul"],
)
def test_an_unreadable_config_or_hand_file_is_one_line(
    no_build: None, tmp_path: Path, capsys: pytest.CaptureFixture[str], content: bytes
) -> None:
    path = tmp_path / "c.toml"
    path.write_bytes(content)
    outcome, _ = run(capsys, ["table", "build", str(path), "--out", str(tmp_path / "t")])
    assert outcome == "refused" or content == b""
    outcome, _ = run(capsys, ["sim", "grasp", "--hand-file", str(path), "--video",
                              str(tmp_path)])  # fmt: skip
    assert outcome == "refused"


# -------------------------------------------------------------- localize fit
LOCALIZE_NUMBERS = {
    "--neighbors": (1, 1000),
    "--threshold": (0.0, 1.0),
    "--position-tol": (0.0, math.inf),
    "--angle-tol": (0.0, math.inf),
    "--min-class-size": (1, math.inf),
}


@pytest.fixture
def no_fit(monkeypatch: pytest.MonkeyPatch) -> None:
    import simplehands.localize.from_table as ft
    import simplehands.tables.storage as storage

    monkeypatch.setattr(storage, "load", lambda path: (None, None))

    def stub(table: Any, spec: Any, settings: Any) -> None:
        raise Reached(settings=settings)

    monkeypatch.setattr(ft, "fit_table", stub)


@SETTINGS
@given(option=st.sampled_from(sorted(LOCALIZE_NUMBERS)), value=NUMBERISH)
def test_localizer_settings_are_bounded_before_any_work(
    no_fit: None, tmp_path: Path, capsys: pytest.CaptureFixture[str], option: str, value: str
) -> None:
    argv = ["localize", "fit", str(tmp_path), "--out", str(tmp_path / "m.npz"), option, value]
    outcome, got = run(capsys, argv)
    if outcome == "accepted":
        s = got["settings"]
        for opt, (low, high) in LOCALIZE_NUMBERS.items():
            field = {"--neighbors": "n_neighbors"}.get(opt, opt.lstrip("-").replace("-", "_"))
            v = getattr(s, field)
            assert low <= v <= high + 1e-12 and math.isfinite(v), (field, v)


@pytest.mark.parametrize(
    "out", ["folder", "in-a-table", "under-a-file"], ids=lambda s: f"--out-{s}"
)
def test_an_unwritable_model_destination_is_refused_before_the_fit(
    no_fit: None, tmp_path: Path, capsys: pytest.CaptureFixture[str], out: str
) -> None:
    table = tmp_path / "t"
    table.mkdir()
    (table / "part-000000.parquet").write_bytes(b"")
    (tmp_path / "f").write_text("x")
    dest = {
        "folder": tmp_path,
        "in-a-table": table / "m.npz",
        "under-a-file": tmp_path / "f" / "m.npz",
    }[out]
    outcome, line = run(capsys, ["localize", "fit", str(table), "--out", str(dest)])
    assert outcome == "refused" and "--out=" in line


@pytest.mark.parametrize(
    ("extra", "needle"),
    [
        (["--object", "sphere", "--shake"], "--shake="),
        (["--object", "sphere", "--sweep"], "--sweep="),
        (["--scene", "table", "--object", "sphere", "--shake"], "--shake="),
        (["--scheduler", "tcp://127.0.0.1:1", "--workers", "2"], "--workers="),
    ],
)
def test_options_that_would_be_ignored_are_refused(
    no_build: None, tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str],
    needle: str,
) -> None:  # fmt: skip
    outcome, line = run(capsys, ["table", "build", "--out", str(tmp_path / "t"), *extra])
    assert outcome == "refused" and needle in line
