"""``simplehands sim ...``: JSON results, the exported model, one-line errors."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from simplehands.cli.main import cli
from simplehands.geometry import make_object
from simplehands.hands import SimpleHandSpec
from simplehands.sim.physics import compile_model
from simplehands.sim.scene import SceneSpec, scene_mjcf


def invoke(*args: str) -> dict:  # type: ignore[type-arg]
    result = CliRunner().invoke(cli, ["sim", *args], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    return json.loads(result.output)  # exactly one JSON object


def run(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "simplehands.cli.main", "sim", *args],
        capture_output=True,
        text=True,
        check=False,
        env=env,
    )


def test_grasp_json_has_the_documented_keys() -> None:
    out = invoke("grasp", "--object", "sphere", "--radius", "0.03", "--json")
    for key in ("encoders", "held", "object_poses", "status", "steps", "sim_time", "wall_time"):
        assert key in out
    assert out["status"] == "ok"
    assert out["held"] == [True]
    assert len(out["encoders"]) == 3
    assert len(out["object_poses"][0]) == 7
    assert out["hand"]["palm_radius"] == 0.05
    assert out["hand"]["finger_radius"] == 0.005


def test_palm_scene_three_spring_offsets() -> None:
    out = invoke(
        "grasp",
        "--scene",
        "palm",
        "--radius",
        "0.035",
        "--offset-xy",
        "0.002",
        "0",
        "--coupling",
        "three-spring",
        "--finger-offset",
        "1.5708",
        "--json",
    )
    assert out["hand"]["coupling"] == "three-spring"
    assert out["hand"]["finger_offset"] == 1.5708
    assert out["held"] == [True]
    # The large sphere returns to the centre (Fig. 5, stable side).
    assert abs(out["object_poses"][0][0]) < 1e-3


def test_hand_file_and_flags_that_override_it(tmp_path: Path) -> None:
    path = tmp_path / "hand.toml"
    path.write_text('[hand]\ncoupling = "stall"\nfinger_length = 0.09\n', encoding="utf-8")
    out = invoke("grasp", "--scene", "palm", "--hand-file", str(path), "--json")
    assert (out["hand"]["coupling"], out["hand"]["finger_length"]) == ("stall", 0.09)
    out = invoke(
        "grasp", "--scene", "palm", "--hand-file", str(path), "--coupling", "four-spring", "--json"
    )
    assert (out["hand"]["coupling"], out["hand"]["finger_length"]) == ("four-spring", 0.09)
    bad = tmp_path / "bad.toml"
    bad.write_text("[hand]\nfinger_lenght = 0.09\n", encoding="utf-8")
    proc = run("grasp", "--hand-file", str(bad))
    assert proc.returncode == 2
    assert "finger_lenght" in proc.stderr and proc.stderr.count("\n") == 1


def test_bin_json() -> None:
    out = invoke("bin", "--objects", "cylinder:3", "--seed", "2", "--json")
    assert out["scene"]["kind"] == "bin"
    assert len(out["held"]) == 3
    assert out["status"] in ("ok", "timeout")


def test_export_writes_the_exact_model(tmp_path: Path) -> None:
    path = tmp_path / "scene.xml"
    out = invoke("export", "--radius", "0.025", "--out", str(path), "--json")
    assert out["out"] == str(path)
    expected = scene_mjcf(
        SimpleHandSpec(),
        SceneSpec(kind="table", objects=((make_object("sphere", radius=0.025), 1),)),
    ).xml
    assert path.read_text(encoding="utf-8") == expected
    assert compile_model(path.read_text(encoding="utf-8")).nu == out["nu"]


def test_video_and_frames(tmp_path: Path) -> None:
    video, frames = tmp_path / "g.mp4", tmp_path / "frames"
    out = invoke(
        "grasp", "--scene", "palm", "--video", str(video), "--frames", str(frames), "--json"
    )
    assert video.stat().st_size > 1000
    assert out["frames"] == len(list(frames.glob("frame_*.png"))) > 10


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["grasp", "--radius", "-0.01"], "radius"),
        (["grasp", "--object", "teapot"], "teapot"),
        (["grasp", "--object", "mesh:/no/such/file.stl"], "file.stl"),
        (["bin", "--objects", "cylinder:0"], "cylinder"),
        (["grasp", "--friction", "-1"], "friction"),
    ],
)
def test_bad_input_is_one_line_exit_2(args: list[str], needle: str) -> None:
    proc = run(*args)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.count("\n") == 1
    assert needle in proc.stderr
    assert "Traceback" not in proc.stderr


def test_a_mesh_without_volume_is_one_line_exit_2(tmp_path: Path) -> None:
    import numpy as np
    import trimesh

    path = tmp_path / "flat.stl"
    flat = trimesh.Trimesh(
        vertices=np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0.0]]),
        faces=[[0, 1, 2], [1, 3, 2]],
    )
    flat.export(path)
    proc = run("grasp", "--object", f"mesh:{path}")
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1
    assert "mesh" in proc.stderr


def test_view_without_a_display_is_one_line_exit_2() -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    proc = run("view", env=env)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1
    assert "display" in proc.stderr


def test_bin_runs_the_designs_episode_and_scene() -> None:
    """`sim bin --hand NAME` runs a campaign's grasp: the design's episode settings and
    sensing, the campaigns' bin friction."""
    from simplehands.hands.registry import resolve_hand
    from simplehands.sim import BIN_FRICTION

    out = invoke("bin", "--hand", "paper-bin", "--sweep", "--objects", "cylinder:4", "--json")
    design = resolve_hand("paper-bin")
    assert out["design"]["name"] == "paper-bin"
    assert out["design"]["sensing"] == "encoders"
    assert out["hand"] == design.hand.to_dict()
    assert out["episode"]["sweep"] is True and out["episode"]["shake"] is False
    for key, value in design.episode_overrides().items():
        assert out["episode"][key] == value
    assert out["scene"]["friction"] == BIN_FRICTION
    assert out["n_held"] == sum(out["held"])


def test_fig3_video_of_a_swept_bin_grasp(tmp_path: Path) -> None:
    """Fig. 3 by a command: `--until-held N` tries seeds until a grasp holds N parts and
    records that one (0 here: any bin shows it within a few seeds; the README's
    two-part capture is `--until-held 2`)."""
    video = tmp_path / "fig3.mp4"
    out = invoke(
        "bin", "--hand", "paper-bin", "--sweep", "--objects", "cylinder:6",
        "--until-held", "0", "--max-seeds", "20", "--video", str(video), "--json",
    )  # fmt: skip
    # The recorded rerun of the seed found holds what the search saw.
    assert out["n_held"] == 0
    assert 1 <= out["seeds_tried"] <= 20 and out["seed"] == out["seeds_tried"] - 1
    assert video.stat().st_size > 1000


def test_until_held_that_no_seed_reaches_is_one_line() -> None:
    proc = run("bin", "--objects", "cylinder:2", "--until-held", "3", "--max-seeds", "1")
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.count("\n") == 1 and "--until-held 3" in proc.stderr


def test_bin_contacts_hard_runs_the_hard_profile() -> None:
    """`--contacts hard`: the 1 ms step of the profile, 40 ms control chunks."""
    out = invoke("bin", "--objects", "cylinder:2", "--contacts", "hard", "--json")
    assert out["scene"]["contacts"] == "hard" and out["scene"]["timestep"] == 0.001
    assert out["steps_per_chunk"] == 40
    proc = run("bin", "--contacts", "rigid")
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1


def test_bin_timestep_keeps_the_control_period() -> None:
    """`--timestep 0.001` (harder contacts) keeps the 40 ms control period."""
    out = invoke("bin", "--objects", "cylinder:3", "--timestep", "0.001", "--json")
    assert out["scene"]["timestep"] == 0.001 and out["scene"]["contacts"] == "soft"
    assert out["steps_per_chunk"] * 0.001 == pytest.approx(0.04)
    proc = run("bin", "--timestep", "0.003")
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
