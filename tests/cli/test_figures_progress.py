"""Progress of the long commands (figures, video frames, the design study, tables):
a bar on a terminal (or with ``SIMPLEHANDS_PROGRESS=bar``), nothing with ``--json`` or
``-q``; ``-v``/``-q`` set the level of the ``simplehands`` logger."""

from __future__ import annotations

import io
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import simplehands.tasks.section2 as section2
from simplehands.cli.main import cli
from simplehands.cli.sim_objects import save_recording
from simplehands.sim.render import FrameRecorder
from simplehands.tables.progress import FORCE_ENV

HERE = Path(__file__).resolve().parent


class _Terminal(io.StringIO):
    """A stream that says it is a terminal."""

    def isatty(self) -> bool:
        return True


@pytest.fixture
def one_part(monkeypatch: pytest.MonkeyPatch) -> None:
    # Fig. 4 alone (about a second): the progress code does not depend on the part.
    monkeypatch.setattr(section2, "PARTS", (("disk", "Fig. 4"),))


def test_figures_draw_a_bar_on_a_terminal_and_none_when_off(
    one_part: None, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    for progress, expect in ((None, True), (False, False)):
        term = _Terminal()
        with monkeypatch.context() as patch:  # (undo only this: PARTS stays patched)
            patch.setattr(sys, "stderr", term)
            section2.reproduce_all(tmp_path / str(progress), progress=progress, workers=0)
        assert ("figures: 100%" in term.getvalue() and "1/1" in term.getvalue()) is expect


def test_figures_command_shows_progress_but_not_with_json(
    one_part: None, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv(FORCE_ENV, "bar")
    runner = CliRunner()
    shown = runner.invoke(cli, ["figures", "--out", str(tmp_path / "a"), "--workers", "0"])
    assert shown.exit_code == 0, shown.output
    assert "figures: 100%" in shown.stderr
    quiet = runner.invoke(cli, ["figures", "--out", str(tmp_path / "b"), "--json"])
    assert quiet.exit_code == 0, quiet.output
    assert "figures:" not in quiet.stderr


def test_video_frames_have_a_bar_per_frame(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # Frames made up (no rendering): the bar counts what is written.
    for progress, expect in ((None, True), (False, False)):
        rec = FrameRecorder(width=16, height=8)
        rec.frames = [np.full((8, 16, 3), 40 * i, dtype=np.uint8) for i in range(3)]
        term = _Terminal()
        result: dict[str, object] = {}
        with monkeypatch.context() as patch:
            patch.setattr(sys, "stderr", term)
            save_recording(rec, {"frames_dir": tmp_path / str(progress)}, result, progress=progress)
        assert result["frames"] == 3
        assert ("frames: 100%" in term.getvalue() and "3/3" in term.getvalue()) is expect


def test_the_design_study_reports_each_complete_trial(tmp_path: Path) -> None:
    from simplehands.tasks.design import study

    seen: list[int] = []
    with study._watch(_FakeStudy(seen), seen.append, interval=0.01):
        pass
    assert seen == [0, 5]  # at the start and at the end; changes in between


class _FakeStudy:
    """A study whose trials complete as it is read (5 after the first read)."""

    def __init__(self, seen: list[int]) -> None:
        self.seen = seen

    def get_trials(self, deepcopy: bool, states: object) -> list[int]:
        return [] if not self.seen else list(range(5))


def _build(*flags: str, tmp: Path, name: str) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(HERE.parent / "tables"), env.get("PYTHONPATH", "")])
    env[FORCE_ENV] = "bar"
    cmd = [sys.executable, "-m", "simplehands.cli.main", *flags[:1], "table", "build"]
    cmd += ["--out", str(tmp / name), "--generator", "random_generator:sample"]
    cmd += ["--samples", "20", "--chunk-size", "10", "--workers", "0", *flags[1:]]
    return subprocess.run(cmd, env=env, capture_output=True, text=True, check=False)


def test_quiet_and_json_silence_the_progress_of_a_command(tmp_path: Path) -> None:
    shown = _build("-v", tmp=tmp_path, name="a")
    assert shown.returncode == 0, shown.stderr
    assert "grasps: 100%" in shown.stderr
    for flags, name in ((("-q",), "b"), (("-v", "--json"), "c")):
        proc = _build(*flags, tmp=tmp_path, name=name)
        assert proc.returncode == 0, proc.stderr
        assert "grasps:" not in proc.stderr, flags
