"""``simplehands binpick`` and ``demo``: JSON keys, the report, one-line errors."""

from __future__ import annotations

import json
from pathlib import Path

import mujoco
import pytest
from click.testing import CliRunner

from simplehands.cli.main import cli, main

#: A tiny bin table may hold no single-object grasp on some CPU (bins are chaotic): the
#: localizer then warns and never accepts, which these structural tests allow.
pytestmark = pytest.mark.filterwarnings(
    "ignore:the table holds no single-object grasp:simplehands.errors.SimpleHandsWarning"
)

TINY = ("--objects", "cylinder:3", "--trials", "3", "--attempts", "2", "--table-samples", "10")
KEYS = {
    "success_per_attempt",
    "ci95",
    "false_accept_rate",
    "attempts",
    "successes",
    "attempts_per_success",
    "sim_seconds_per_success",
}


@pytest.fixture(scope="session")
def cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    # Shared with tests/tasks/test_binpick.py: the same tiny tables are built once.
    return tmp_path_factory.getbasetemp() / "binpick-cache"


def invoke(*args: str) -> tuple[int, str]:
    result = CliRunner().invoke(cli, list(args))
    return result.exit_code, result.output


def test_json_has_the_results_of_one_strategy(cache: Path) -> None:
    code, out = invoke("binpick", *TINY, "--strategy", "plain", "--cache", str(cache), "--json")
    assert code == 0, out
    doc = json.loads(out)
    assert set(doc) >= KEYS and doc["strategy"] == "plain"
    assert len(doc["ci95"]) == 2 and doc["ci95"][0] <= doc["ci95"][1]
    assert doc["attempts"] >= 3
    # The resolved hand, every field: the default is the bin design with the wrist load.
    design = doc["spec"]["design"]
    assert design["name"] == "bin" and design["sensing"] == "load" and doc["spec"]["use_load"]
    assert design["hand"]["n_fingers"] == 5 and design["reach_depth"] == 0.02
    # Which engine drew the bins (bin outcomes are tied to it: simplehands.sim.engine).
    assert doc["environment"]["mujoco"] == mujoco.__version__


def test_hand_option_resolves_the_design_and_its_sensing(cache: Path) -> None:
    code, out = invoke(
        "binpick", *TINY, "--strategy", "plain", "--hand", "paper-bin", "--hand-friction",
        "0.25", "--scene-friction", "0.1", "--cache", str(cache), "--json",
    )  # fmt: skip
    assert code == 0, out
    spec = json.loads(out)["spec"]
    assert spec["design"]["name"] == "paper-bin" and spec["use_load"] is False
    assert spec["hand"]["n_fingers"] == 3 and spec["hand"]["friction"] == 0.25
    assert spec["design"]["hand"] == spec["hand"] and spec["friction"] == 0.1


def test_compare_reports_every_strategy_and_writes_the_report(cache: Path, tmp_path: Path) -> None:
    rep = tmp_path / "rep"
    # One attempt a trial keeps the video of the first trial short (rendering is slow).
    code, out = invoke(
        "binpick", *TINY, "--attempts", "1", "--compare", "plain,shake", "--cache", str(cache),
        "--report", str(rep), "--json", "--video-trial", "1",
    )  # fmt: skip
    assert code == 0, out
    doc = json.loads(out)
    assert set(doc["strategies"]) == {"plain", "shake"}
    for s in doc["strategies"].values():
        assert set(s) >= KEYS
    page = (rep / "report.html").read_text()
    assert "<table>" in page and "data:image/png;base64," in page
    assert (rep / "trial.mp4").stat().st_size > 0 and 'src="trial.mp4"' in page
    # Every parameter of the run, the resolved hand's every field.
    assert "<h2>Parameters</h2>" in page
    for key in doc["spec"]:
        if key not in ("hand", "design"):
            assert f"<th>campaign.{key}</th>" in page
    for key in doc["spec"]["hand"]:
        assert f"<th>hand.{key}</th>" in page
    # Every finger, and an interactive sensor-space plot a strategy (plotly.js inline).
    for name in ("plain", "shake"):
        assert f"{name}: every finger&#x27;s encoder by outcome" in page
    assert 'id="sensor-space-0"' in page and 'id="sensor-space-1"' in page
    assert "Plotly.newPlot" in page and "cdn.plot.ly/plotly" not in page
    # The video of the trial asked for, re-simulated to the campaign's records.
    assert "of trial 1; its re-simulated records equal the campaign's" in page
    results = json.loads((rep / "results.json").read_text())
    assert len(results["plain"]["records"]) == doc["strategies"]["plain"]["attempts"]


def test_the_readable_summary_is_a_table(cache: Path) -> None:
    code, out = invoke("binpick", *TINY, "--strategy", "plain", "--cache", str(cache))
    assert code == 0, out
    assert "success / attempt" in out and "95% CI (Wilson)" in out
    assert any(line.startswith("plain ") for line in out.splitlines())


@pytest.mark.parametrize(
    ("args", "names"),
    [
        (("--objects", "teapot:3"), "object="),
        (("--strategy", "jiggle"), "--strategy="),
        (("--compare", "plain,jiggle"), "--compare="),
        (("--objects", "sphere:30"), "--objects="),
        (("--objects", "cylinder:100"), "objects="),
        (("--attempts", "0"), "--attempts="),
        (("--workers", "-1"), "--workers="),
        (("--picks-per-bin", "11"), "--picks-per-bin="),
        (("--table-kind", "best"), "--table-kind="),
        (("--video-trial", "1"), "--video-trial="),  # no --report to film into
        (("--trials", "3", "--report", "r", "--video-trial", "3"), "--video-trial="),
        (("--report", "r", "--video-trial", "1", "--no-video"), "--video-trial="),
    ],
)
def test_bad_input_is_one_line_and_exit_2(
    args: tuple[str, ...], names: str, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    with pytest.raises(SystemExit) as info:
        main(["binpick", *args, "--cache", str(tmp_path / "c")])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and names in err
    assert not (tmp_path / "c").exists()  # refused before any work


def test_ctrl_c_prints_and_saves_the_results_so_far(
    cache: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A KeyboardInterrupt in the middle of the trials (as Ctrl-C raises it)."""
    import simplehands.tasks.binpick.campaign as campaign
    from simplehands.tasks.binpick import AttemptRecord, BinJob, Models

    real = campaign.run_bin

    def interrupted(job: BinJob, models: Models, **kw: object) -> list[AttemptRecord]:
        sink = kw["on_record"]
        seen = []

        def stop(rec: AttemptRecord) -> None:
            sink(rec)  # type: ignore[operator]
            seen.append(rec)
            if len(seen) == 2:
                raise KeyboardInterrupt

        return real(job, models, on_record=stop)

    monkeypatch.setattr(campaign, "run_bin", interrupted)
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(
        cli, ["binpick", *TINY, "--strategy", "plain", "--cache", str(cache)]
    )
    assert result.exit_code == 130
    assert "interrupted: the results so far" in result.output
    saved = json.loads((tmp_path / "binpick-partial" / "results.json").read_text())
    assert len(saved["plain"]["records"]) == 2 and saved["plain"]["interrupted"]


@pytest.mark.parametrize("cmd", [("binpick",), ("sim", "bin"), ("sim", "export", "--out", "x.xml")])
def test_unknown_hand_is_one_line_exit_2(
    cmd: tuple[str, ...], capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exc:
        main([*cmd, "--hand", "nope"])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--hand" in err and "paper-bin" in err


def test_sim_bin_json_shows_the_resolved_design() -> None:
    code, out = invoke(
        "sim",
        "bin",
        "--objects",
        "cylinder:2",
        "--hand",
        "bin",
        "--hand-friction",
        "0.5",
        "--scene-friction",
        "0.1",
        "--json",
    )
    assert code == 0, out
    r = json.loads(out)
    assert r["design"]["name"] == "bin" and r["design"]["reach_depth"] == 0.02
    assert r["design"]["hand"]["friction"] == 0.5 and r["hand"]["n_fingers"] == 5
    assert r["scene"]["friction"] == 0.1


@pytest.mark.parametrize("cmd", [("demo", "--no-binpick"), ("table", "build", "--out", "t")])
def test_unknown_hand_elsewhere_is_one_line_exit_2(
    cmd: tuple[str, ...], capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    with pytest.raises(SystemExit) as exc:
        main([*cmd, "--hand", "nope"])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--hand" in err


def test_the_demo_says_which_hand_ran_and_why_not_the_papers() -> None:
    from simplehands.cli.demo import _hand_note

    note = _hand_note("bin")
    assert "five fingers" in note and "--hand paper-bin" in note and "negative result" in note
    assert _hand_note("paper-bin") == "hand: paper-bin"
