"""Progress: a tqdm bar on a terminal, log lines elsewhere, grasp by grasp on Dask."""

from __future__ import annotations

import io
import logging
from pathlib import Path
from typing import ClassVar

import pytest

from simplehands.tables import build as build_module
from simplehands.tables.progress import Progress
from simplehands.tables.spec import TableSpec


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_on_a_terminal_it_is_a_bar_with_an_eta() -> None:
    out = _Terminal()
    with Progress(4, "grasps", stream=out) as bar:
        for _ in range(4):
            bar.update(1)
    text = out.getvalue()
    assert "grasps: 100%" in text and "4/4" in text
    assert "<" in text  # tqdm's [elapsed<remaining] (the ETA)


def test_off_a_terminal_it_logs_lines(caplog: pytest.LogCaptureFixture) -> None:
    out = io.StringIO()
    with caplog.at_level(logging.INFO, logger="simplehands.progress"):
        bar = Progress(3, "trials", stream=out, log_interval=0.0)
        for _ in range(3):
            bar.update(1)
        bar.close()
    assert out.getvalue() == ""  # no bar drawn into a log
    lines = [r.getMessage() for r in caplog.records]
    # One line an update (interval 0), and the end only once.
    assert len(lines) == 3 and lines[-1].startswith("trials: 3/3 (100.0%)")
    assert "eta" in lines[0]


def test_quiet_turns_it_off(caplog: pytest.LogCaptureFixture) -> None:
    pkg = logging.getLogger("simplehands")
    old = pkg.level
    pkg.setLevel(logging.WARNING)  # what `simplehands -q` does
    try:
        out = _Terminal()
        for enabled in (None, True):  # -q wins over a caller that asks for progress
            bar = Progress(2, "x", stream=out, enabled=enabled)
            bar.update(2)
            bar.close()
            assert not bar.enabled and out.getvalue() == ""
    finally:
        pkg.setLevel(old)


class _Recorder(Progress):
    calls: ClassVar[list[int]] = []

    def update(self, n: int = 1) -> None:
        _Recorder.calls.append(n)
        super().update(n)


@pytest.mark.parametrize("workers", [0, 2])
def test_a_build_reports_every_grasp(
    workers: int, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(build_module, "Progress", _Recorder)
    monkeypatch.setenv("SIMPLEHANDS_TEST_SLOW", "0.05")  # seconds a sample
    _Recorder.calls = []
    spec = TableSpec(generator="random_generator:sample", samples=20, chunk_size=10, seed=1)
    build_module.build_table(spec, tmp_path / "t", workers=workers, progress=False)
    assert sum(_Recorder.calls) == 20
    # Grasp by grasp, not once per chunk (2 chunks). On Dask the events of a chunk may
    # trail its result (then its summary counts the rest), so ask for most of them.
    assert _Recorder.calls.count(1) >= (20 if workers == 0 else 10)


def test_off_a_terminal_a_short_job_logs_only_its_end(caplog: pytest.LogCaptureFixture) -> None:
    with (
        caplog.at_level(logging.INFO, logger="simplehands.progress"),
        Progress(5, "figures", stream=io.StringIO(), log_interval=60.0) as bar,
    ):
        bar.update(5)
    lines = [r.getMessage() for r in caplog.records]
    assert len(lines) == 1 and lines[0].startswith("figures: 5/5 (100.0%)")


def test_nothing_to_do_logs_nothing(caplog: pytest.LogCaptureFixture) -> None:
    with caplog.at_level(logging.INFO, logger="simplehands.progress"):
        Progress(0, "grasps", stream=io.StringIO()).close()
    assert caplog.records == []
