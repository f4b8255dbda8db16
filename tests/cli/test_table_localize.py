"""The table and localize commands end to end on small real tables."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from simplehands.cli.main import cli

#: Refined samples per table: ~0.25 s each, built on two workers.
SAMPLES = 60


def invoke(*args: str) -> tuple[int, str]:
    result = CliRunner().invoke(cli, list(args))
    return result.exit_code, result.output


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "simplehands.cli.main", *args],
        capture_output=True,
        text=True,
        check=False,
    )


@pytest.fixture(scope="module")
def tables(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    root = tmp_path_factory.mktemp("tables")
    paths = []
    for seed in (1, 2):
        out = root / f"prism{seed}"
        code, text = invoke(
            *("table", "build", "--object", "prism345", "--scene", "palm"),
            *("--generator", "refine", "--samples", str(SAMPLES), "--chunk-size", "10"),
            *("--seed", str(seed), "--workers", "2", "--out", str(out), "--json"),
        )
        assert code == 0, text
        assert json.loads(text)["samples"] == SAMPLES
        paths.append(out)
    return paths[0], paths[1]


def test_table_info(tables: tuple[Path, Path]) -> None:
    code, text = invoke("table", "info", str(tables[0]), "--json")
    assert code == 0, text
    info = json.loads(text)
    assert info["samples"] == SAMPLES
    assert sum(info["status_counts"].values()) == SAMPLES
    assert sum(info["held_counts"].values()) == SAMPLES
    assert info["objects"] == {"prism345": SAMPLES}
    # Refinement collapses each pose class to (nearly) one point in encoder space.
    classes = info["pose_classes"]["classes"]
    assert classes
    for c in classes:
        assert c["encoder_spread"] < 0.1 * c["encoder_spread_before"]


def test_table_plot(tables: tuple[Path, Path], tmp_path: Path) -> None:
    code, text = invoke("table", "plot", str(tables[0]), "--out", str(tmp_path / "t.png"))
    assert code == 0, text
    assert (tmp_path / "t.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_table_plot_html_is_an_interactive_sensor_space_page(
    tables: tuple[Path, Path], tmp_path: Path
) -> None:
    from simplehands.plots.sensor_space import plot_data

    page = tmp_path / "t.html"
    code, text = invoke(
        *("table", "plot", str(tables[0]), "--out", str(tmp_path / "t.png"), "--html", str(page))
    )
    assert code == 0, text
    traces = plot_data(page.read_text(encoding="utf-8"))
    # Every grasp of the table is one point; every finger is an axis in rad.
    assert sum(len(t["dimensions"][0]["values"]) for t in traces) == SAMPLES
    assert [d["label"] for d in traces[0]["dimensions"]] == [
        f"finger {i} (rad)" for i in range(len(traces[0]["dimensions"]))
    ]


def test_localize_fit_predict_eval_ambiguity(tables: tuple[Path, Path], tmp_path: Path) -> None:
    model = tmp_path / "m.npz"
    code, text = invoke("localize", "fit", str(tables[0]), "--out", str(model), "--json")
    assert code == 0, text
    classes = json.loads(text)["pose_classes"]
    assert classes >= 1
    # Tolerances wider than the hand (10 m, 360 deg): every single grasp is one class.
    loose = tmp_path / "loose.npz"
    code, text = invoke(
        "localize", "fit", str(tables[0]), "--out", str(loose), "--json",
        "--position-tol", "10", "--angle-tol", "360", "--min-class-size", "1",
    )  # fmt: skip
    assert code == 0, text
    assert json.loads(text)["pose_classes"] == 1
    code, text = invoke(
        "localize",
        "eval",
        "--train",
        str(tables[0]),
        "--test",
        str(tables[1]),
        "--json",
        "--plot",
        str(tmp_path / "plots"),
    )
    assert code == 0, text
    result = json.loads(text)
    for key in (
        "singulation_accuracy",
        "pose_class_accuracy",
        "accept_precision",
        "coverage",
        "pose_error_mm_p50",
        "pose_error_deg_p50",
        "confusion",
    ):
        assert key in result
    assert len(list((tmp_path / "plots").glob("*.png"))) == 3
    code, text = invoke("localize", "ambiguity", str(tables[0]), "--json")
    assert code == 0, text
    assert "pairs" in json.loads(text)
    code, text = invoke(
        "localize",
        "predict",
        str(model),
        "--encoders",
        "0.9",
        "--encoders",
        "0.8",
        "--encoders",
        "1.0",
        "--actuator",
        "1.2",
        "--json",
    )
    assert code == 0, text
    assert set(json.loads(text)) >= {"count", "pose_class", "confidence", "accept", "pose"}


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["table", "build", "--samples", "0", "--out", "x"], "samples"),
        (["table", "build", "--scene", "moon", "--out", "x"], "scene"),
        (
            [
                "table",
                "build",
                "--object",
                "teapot",
                "--generator",
                "kinematic",
                "--samples",
                "1",
                "--workers",
                "0",
                "--out",
                "OUT",
            ],
            "object",
        ),
        (["table", "info", "no/such/dir"], "table"),
        (["table", "build", "--design", "moon", "--out", "x"], "--design"),
        (["localize", "fit", "no/such", "--out", "m.npz", "--position-tol", "-1"], "position-tol="),
        (["localize", "ambiguity", "no/such", "--angle-tol", "0"], "--angle-tol="),
        (
            ["localize", "eval", "--train", "a", "--test", "b", "--min-class-size", "0"],
            "--min-class-size=",
        ),
    ],
)
def test_bad_input_one_line_exit_2(args: list[str], needle: str, tmp_path: Path) -> None:
    args = [str(tmp_path / "o") if a == "OUT" else a for a in args]
    proc = run(*args)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.count("\n") == 1 and needle in proc.stderr
    assert "Traceback" not in proc.stderr


def test_predict_wrong_length_exit_2(tables: tuple[Path, Path], tmp_path: Path) -> None:
    model = tmp_path / "m.npz"
    assert invoke("localize", "fit", str(tables[0]), "--out", str(model))[0] == 0
    proc = run("localize", "predict", str(model), "--encoders", "0.9", "--actuator", "1")
    assert proc.returncode == 2 and "--encoders" in proc.stderr
    proc = run("localize", "predict", str(tmp_path / "nope.npz"), "--encoders", "1")
    assert proc.returncode == 2 and "model" in proc.stderr


def test_use_load_needs_a_table_that_recorded_it(tables: tuple[Path, Path], tmp_path: Path) -> None:
    # Refined tables have no wrist load: one line naming the column, exit 2, no model.
    proc = run("localize", "fit", str(tables[0]), "--out", str(tmp_path / "m.npz"), "--use-load")
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert "wrist_load" in proc.stderr and not (tmp_path / "m.npz").exists()


def test_predict_with_the_load(tmp_path: Path) -> None:
    """A dynamic bin table records the load; a model fitted with it asks for --load."""
    from simplehands.geometry import make_object
    from simplehands.tables.storage import load

    out = tmp_path / "bin"
    code, text = invoke(
        *("table", "build", "--objects", "cylinder:3", "--scene", "bin", "--design", "bin"),
        *("--samples", "12", "--chunk-size", "6", "--workers", "0", "--out", str(out), "--json"),
    )
    assert code == 0, text
    table, _ = load(out)
    loads = np.array(table.column("wrist_load").to_pylist(), dtype=float)
    held = np.array(table.column("n_held").to_pylist())
    assert np.all(np.isfinite(loads))
    # Nothing held: no load; k parts held: about k part weights (9.81 m/s^2).
    weight = make_object("cylinder").mass * 9.81
    assert np.all(np.abs(loads[held == 0]) < 0.1 * weight)
    # A settled lift (status ok) hangs the held parts on the wrist; a withdraw that timed
    # out reads the load of a part still moving in the hand.
    settled = np.array(table.column("status").to_pylist()) == "ok"
    ok = (held > 0) & settled
    assert np.all(np.abs(loads[ok] / held[ok] - weight) < 0.1 * weight)
    assert np.any(held == 1), "a 12-grasp bin table of this design holds some single parts"
    model = tmp_path / "m.npz"
    code, text = invoke(
        "localize", "fit", str(out), "--out", str(model), "--use-load", "--min-class-size", "1"
    )
    assert code == 0, text
    enc = [a for v in table.column("encoders").to_pylist()[0] for a in ("--encoders", str(v))]
    act = str(table.column("actuator").to_pylist()[0])
    proc = run("localize", "predict", str(model), *enc, "--actuator", act)
    assert proc.returncode == 2 and "--load" in proc.stderr
    code, text = invoke(
        "localize", "predict", str(model), *enc, "--actuator", act, "--load", str(loads[0]),
        "--json",
    )  # fmt: skip
    assert code == 0, text
    assert json.loads(text)["count"] in (0, 1, 2)
